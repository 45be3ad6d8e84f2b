#include "raster/coverage.h"

namespace fxr::raster {

// Quad by quad: the three edges at the quad's top-left pixel, then one step right, down and
// diagonally for the other three lanes.
void block_quad_masks_scalar(const TriangleSetup& t, int bx, int by, int x0, int y0, int x1, int y1,
                             uint8_t masks[16]) {
  const int64_t ex0 = t.edge_dx[0], ex1 = t.edge_dx[1], ex2 = t.edge_dx[2];
  const int64_t ey0 = t.edge_dy[0], ey1 = t.edge_dy[1], ey2 = t.edge_dy[2];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const int qx = bx + 2 * c, qy = by + 2 * r;
      const int64_t e0 = t.edge_c[0] + ex0 * qx + ey0 * qy;
      const int64_t e1 = t.edge_c[1] + ex1 * qx + ey1 * qy;
      const int64_t e2 = t.edge_c[2] + ex2 * qx + ey2 * qy;
      const int64_t c0 = e0 | e1 | e2;
      const int64_t c1 = (e0 + ex0) | (e1 + ex1) | (e2 + ex2);
      const int64_t c2 = (e0 + ey0) | (e1 + ey1) | (e2 + ey2);
      const int64_t c3 = (e0 + ex0 + ey0) | (e1 + ex1 + ey1) | (e2 + ex2 + ey2);
      unsigned m =
          (c0 >= 0 ? 1u : 0u) | (c1 >= 0 ? 2u : 0u) | (c2 >= 0 ? 4u : 0u) | (c3 >= 0 ? 8u : 0u);
      for (int i = 0; i < 4; ++i) {
        const int px = qx + (i & 1), py = qy + (i >> 1);
        if (px < x0 || px > x1 || py < y0 || py > y1) m &= ~(1u << i);
      }
      masks[4 * r + c] = static_cast<uint8_t>(m);
    }
  }
}

void block_quad_masks(interp::Isa isa, const TriangleSetup& t, int bx, int by, int x0, int y0,
                      int x1, int y1, uint8_t masks[16]) {
  switch (isa) {
    case interp::Isa::Scalar:
      block_quad_masks_scalar(t, bx, by, x0, y0, x1, y1, masks);
      return;
    case interp::Isa::Sse4:
      sse4::block_quad_masks(t, bx, by, x0, y0, x1, y1, masks);
      return;
    case interp::Isa::Avx2:
      avx2::block_quad_masks(t, bx, by, x0, y0, x1, y1, masks);
      return;
    case interp::Isa::Avx512:
      avx512::block_quad_masks(t, bx, by, x0, y0, x1, y1, masks);
      return;
    case interp::Isa::Generic:
      break;
  }
  generic::block_quad_masks(t, bx, by, x0, y0, x1, y1, masks);
}

}  // namespace fxr::raster
