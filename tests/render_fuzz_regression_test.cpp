// Render-path robustness: the inputs the render fuzz target (fuzz/fx_render_fuzz.cpp) once
// broke (tests/data/fuzz_render_regressions/), drawn as the target draws them, and the script
// command budget. Each draw must end with an image or with error diagnostics, never a
// crash, a hang or a sanitizer report.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fx/effect.h"
#include "host/renderer.h"
#include "scene/mesh.h"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  bool loaded = false;
  int draws = 0, failed = 0;
  std::string text;  // the diagnostics
};

// As the fuzz target: 8x8, one thread, a sphere of 24 triangles, every technique.
Outcome render_like_the_fuzzer(const std::string& source) {
  Outcome o;
  fxr::fx::Diagnostics diags;
  std::shared_ptr<fxr::fx::SourceManager> sm;
  auto fx = fxr::fx::Effect::load_text("/nonexistent/fuzz.fx", source, fxr::fx::EffectOptions{},
                                       diags, &sm);
  o.loaded = fx != nullptr;
  if (fx) {
    fxr::host::RenderSettings settings;
    settings.width = settings.height = 8;
    settings.threads = 1;
    settings.tile_size = 8;
    fxr::host::Renderer renderer(settings);
    const fxr::scene::Mesh sphere = fxr::scene::make_sphere(1.0f, 6, 4);
    const std::vector<fxr::host::DrawItem> items = {fxr::host::DrawItem{&sphere}};
    for (const fxr::fx::TechniqueModel& t : fx->techniques()) {
      renderer.clear();
      const size_t errors_before = diags.error_count();
      const bool ok = renderer.draw(*fx, t, items, fxr::host::default_camera(8, 8), diags);
      ++o.draws;
      if (!ok) {
        ++o.failed;
        // A failed draw says why.
        EXPECT_GT(diags.error_count(), errors_before) << "technique " << t.name;
      }
    }
  }
  o.text = diags.format(*sm);
  return o;
}

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(RenderFuzzRegression, EveryKeptInputRendersOrFailsWithDiagnostics) {
  const fs::path dir = fs::path(FXR_SOURCE_DIR) / "tests/data/fuzz_render_regressions";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename() == "README.md") continue;
    const Outcome o = render_like_the_fuzzer(read(e.path()));
    EXPECT_TRUE(o.loaded || o.text.find("error") != std::string::npos) << e.path();
    ++n;
  }
  EXPECT_GT(n, 0);
  std::printf("[ fuzz     ] %d kept inputs rendered\n", n);
}

// Three nested LoopByCount loops of 4096: each within the per-loop limit, together 6.9e10
// iterations. The run stops at the script's command budget (2^20) with E6041 instead of
// running for hours.
TEST(RenderFuzzRegression, NestedLoopsStopAtTheCommandBudget) {
  const fs::path file =
      fs::path(FXR_SOURCE_DIR) / "tests/data/fuzz_render_regressions/nested_loops_by_count.fx";
  const auto start = std::chrono::steady_clock::now();
  const Outcome o = render_like_the_fuzzer(read(file));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(o.loaded) << o.text;
  EXPECT_EQ(o.failed, 1) << o.text;
  EXPECT_NE(o.text.find("error E6041"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("runs more than 1048576 commands"), std::string::npos) << o.text;
  EXPECT_LT(seconds, 30.0);
  // One loop of 4096 is still allowed.
  std::string single = read(file);
  const std::string nested =
      "LoopByCount=Many; LoopByCount=Many; LoopByCount=Many; Clear=Color; LoopEnd=; LoopEnd=; "
      "LoopEnd=;";
  const size_t at = single.find(nested);
  ASSERT_NE(at, std::string::npos);
  single.replace(at, nested.size(), "LoopByCount=Many; Clear=Color; LoopEnd=;");
  const Outcome one = render_like_the_fuzzer(single);
  EXPECT_EQ(one.failed, 0) << one.text;
}

// Render targets are bounded in all (1 GiB) as well as each (16384): a 4 GiB target is E6040
// before anything is allocated. A MipLevels beyond int's range is the full chain.
TEST(RenderFuzzRegression, RenderTargetsAreBoundedTogetherAndMipLevelsClamp) {
  const fs::path file =
      fs::path(FXR_SOURCE_DIR) /
      "tests/data/fuzz_render_regressions/render_target_too_large_with_huge_miplevels.fx";
  std::string text = read(file);
  const Outcome big = render_like_the_fuzzer(text);
  ASSERT_TRUE(big.loaded) << big.text;
  EXPECT_EQ(big.failed, 1);
  EXPECT_NE(big.text.find("error E6040"), std::string::npos) << big.text;
  EXPECT_NE(big.text.find("need more than 1 GiB together"), std::string::npos) << big.text;
  const std::string big_decl = "{16384, 16384}";
  text.replace(text.find(big_decl), big_decl.size(), "{8, 8}");
  const Outcome small = render_like_the_fuzzer(text);
  EXPECT_EQ(small.failed, 0) << small.text;
}
