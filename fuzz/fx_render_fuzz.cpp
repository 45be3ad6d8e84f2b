// libFuzzer target for the render path: the effect is loaded (front end), then every
// technique is drawn through host::Renderer, which lowers each pass's shaders to bytecode,
// runs DXSAS Scripts (render-target textures, clears, LoopByCount, Draw=Buffer,
// ScriptExternal), the fixed-function vertex and pixel stages, fog, texture fill functions and
// the rasterizer. Work per input is kept small: an 8x8 target, one thread, a sphere of 24
// triangles. Errors must come back as diagnostics; nothing is caught here.
//
// Build and run (clang; seed corpus = the external .fx corpus and the examples; new inputs go
// to the first folder; -max_total_time in seconds):
//   cmake -S . -B /tmp/b/fuzz-render -DCMAKE_CXX_COMPILER=clang++ -DFXR_FUZZ=ON \
//     -DFXR_BUILD_TESTS=OFF -DFXR_BUILD_BENCH=OFF && \
//   cmake --build /tmp/b/fuzz-render --target fxr_fuzz_render -j2 && \
//   mkdir -p /tmp/fxr_fuzz_corpus_render && /tmp/b/fuzz-render/fxr_fuzz_render \
//     -max_total_time=1800 -dict=fuzz/fx.dict -max_len=16384 -timeout=10 -rss_limit_mb=2048 \
//     /tmp/fxr_fuzz_corpus_render ../shared/corpus/fx examples
// A crashing input is written as ./crash-<sha1> (a hang as ./timeout-<sha1>); keep it in
// tests/data/fuzz_render_regressions/ (tests/render_fuzz_regression_test.cpp renders every
// file there).
#include <cstddef>
#include <cstdint>
#include <string>

#include "render_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fxr::fuzz::RenderOutcome o =
      fxr::fuzz::render_input(std::string(reinterpret_cast<const char*>(data), size));
  // A failed draw must say why: a false without a new error is a bug, reported as a crash.
  if (o.silent_failures > 0) __builtin_trap();
  return 0;
}
