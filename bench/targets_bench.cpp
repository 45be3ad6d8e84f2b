// Clearing a frame's targets (Google Benchmark): the colour and depth-stencil clears a frame
// starts with, at the peer scenes' 1024x1024, so a change to the clear is timed on its own.
#include <benchmark/benchmark.h>

#include "raster/targets.h"

namespace {

void BM_ClearFrame(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  fxr::raster::RenderTarget rt(size, size, fxr::raster::ColorFormat::A8R8G8B8);
  fxr::raster::DepthStencil ds(size, size, fxr::raster::DepthFormat::D24S8);
  const float rgba[4] = {0.25f, 0.5f, 0.75f, 1.0f};
  for (auto _ : state) {
    rt.clear(rgba);
    ds.clear(1.0f, 0);
    benchmark::DoNotOptimize(rt.unorm8.data());
    benchmark::DoNotOptimize(ds.depth.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * size * size * 9);
}
BENCHMARK(BM_ClearFrame)->Arg(1024)->Unit(benchmark::kMicrosecond);

}  // namespace
