// One input of the render fuzz target, drawn the way the target draws it, shared by
// fuzz/fx_render_fuzz.cpp and tests/render_fuzz_regression_test.cpp so that the regression
// test replays exactly what the fuzzer ran: the effect loaded from a folder that does not
// exist (no #include or texture file is ever read), the Script global's technique choice,
// then every technique drawn through host::Renderer on an 8x8 target, one thread, a sphere
// of 24 triangles. Nothing is caught: errors must come back as diagnostics.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "fx/effect.h"
#include "host/renderer.h"
#include "host/script.h"
#include "scene/mesh.h"

namespace fxr::fuzz {

struct RenderOutcome {
  bool loaded = false;
  int draws = 0;
  int failed = 0;           // draws that returned false
  int silent_failures = 0;  // ... without a new error diagnostic: always a bug
  std::string diagnostics;  // formatted
};

inline RenderOutcome render_input(const std::string& text) {
  RenderOutcome o;
  fx::EffectOptions opts;
  opts.preprocess.defines = {{"FUZZ", "1"}};
  fx::Diagnostics diags;
  std::shared_ptr<fx::SourceManager> sm;
  auto effect = fx::Effect::load_text("/nonexistent/fuzz.fx", text, opts, diags, &sm);
  o.loaded = effect != nullptr;
  if (effect) {
    host::RenderSettings settings;
    settings.width = settings.height = 8;
    settings.threads = 1;
    settings.tile_size = 8;
    host::Renderer renderer(settings);
    const scene::Mesh sphere = scene::make_sphere(1.0f, 6, 4);
    const std::vector<host::DrawItem> items = {host::DrawItem{&sphere}};
    const host::Camera camera = host::default_camera(settings.width, settings.height);
    (void)host::script_technique(*effect, diags);
    for (const fx::TechniqueModel& t : effect->techniques()) {
      renderer.clear();
      const size_t errors_before = diags.error_count();
      ++o.draws;
      if (!renderer.draw(*effect, t, items, camera, diags)) {
        ++o.failed;
        if (diags.error_count() == errors_before) ++o.silent_failures;
      }
    }
  }
  if (sm) o.diagnostics = diags.format(*sm);
  return o;
}

}  // namespace fxr::fuzz
