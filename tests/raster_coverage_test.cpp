// block_quad_masks: the per-ISA row-vector kernels against the quad-by-quad scalar twin and
// against each pixel's edge functions evaluated on their own, on random triangles (small and
// large, far outside the viewport too), random 8x8 blocks of their boxes and random
// rectangles inside those blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "raster/coverage.h"

namespace fxr::raster {
namespace {

constexpr interp::Isa kIsas[] = {interp::Isa::Generic, interp::Isa::Sse4, interp::Isa::Avx2,
                                 interp::Isa::Avx512};

bool covers_pixel(const TriangleSetup& t, int px, int py) {
  for (int k = 0; k < 3; ++k) {
    if (t.edge_dx[k] * px + t.edge_dy[k] * py + t.edge_c[k] < 0) return false;
  }
  return true;
}

TEST(RasterCoverage, BlockMasksEqualScalarTwinAndEdgeFunctions) {
  std::mt19937 rng(7321);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  RasterState state;
  state.cull_mode = Cull::None;
  Viewport vp;
  vp.width = 1024;
  vp.height = 768;
  const SetupParams params = make_setup_params(state, vp, Rect{0, 0, 1024, 768}, false);
  int blocks = 0, partial_blocks = 0, isa_runs = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    // Spreads from a few pixels to many viewports, so edge coefficients span small to huge.
    const float spread = iter % 3 == 0 ? 0.02f : (iter % 3 == 1 ? 1.0f : 8.0f);
    float pos[3][4];
    const float cx = 2.0f * unit(rng) - 1.0f, cy = 2.0f * unit(rng) - 1.0f;
    for (auto& p : pos) {
      p[0] = cx + spread * (2.0f * unit(rng) - 1.0f);
      p[1] = cy + spread * (2.0f * unit(rng) - 1.0f);
      p[2] = 0.5f, p[3] = 1.0f;
    }
    const float* const pp[3] = {pos[0], pos[1], pos[2]};
    const uint32_t ref[3] = {0, 1, 2};
    TriangleSetup t;
    if (setup_triangle(params, pp, ref, 0, 0, &t) != SetupResult::Drawn) continue;
    for (int b = 0; b < 8; ++b) {
      const int bx = (t.min_x + static_cast<int>(rng() % (t.max_x - t.min_x + 1))) & ~7;
      const int by = (t.min_y + static_cast<int>(rng() % (t.max_y - t.min_y + 1))) & ~7;
      int x0 = std::max(bx, t.min_x), x1 = std::min(bx + 7, t.max_x);
      int y0 = std::max(by, t.min_y), y1 = std::min(by + 7, t.max_y);
      if (rng() % 4 == 0) x0 = std::min(x1, x0 + static_cast<int>(rng() % 3));
      if (rng() % 4 == 0) y1 = std::max(y0, y1 - static_cast<int>(rng() % 3));
      uint8_t twin[16];
      block_quad_masks_scalar(t, bx, by, x0, y0, x1, y1, twin);
      int covered = 0;
      for (int q = 0; q < 16; ++q) {
        for (int i = 0; i < 4; ++i) {
          const int px = bx + 2 * (q & 3) + (i & 1), py = by + 2 * (q >> 2) + (i >> 1);
          const bool in = px >= x0 && px <= x1 && py >= y0 && py <= y1 && covers_pixel(t, px, py);
          ASSERT_EQ((twin[q] >> i & 1) != 0, in) << "iter " << iter << " quad " << q;
          covered += in ? 1 : 0;
        }
      }
      ++blocks;
      partial_blocks += covered > 0 && covered < (x1 - x0 + 1) * (y1 - y0 + 1) ? 1 : 0;
      for (interp::Isa isa : kIsas) {
        if (!interp::isa_supported(isa)) continue;
        uint8_t masks[16];
        block_quad_masks(isa, t, bx, by, x0, y0, x1, y1, masks);
        for (int q = 0; q < 16; ++q)
          ASSERT_EQ(masks[q], twin[q])
              << interp::isa_name(isa) << " iter " << iter << " quad " << q;
        ++isa_runs;
      }
    }
  }
  EXPECT_GT(blocks, 10000);
  EXPECT_GT(partial_blocks, 2000);  // the edges cross the blocks, not only full or empty ones
  EXPECT_GT(isa_runs, blocks);
}

}  // namespace
}  // namespace fxr::raster
