// Coverage of one 8x8 block by a triangle's edge functions, as masks of its 16 quads.
//
// The tile rasterizer walks a triangle in blocks of 8x8 pixels aligned to multiples of 8;
// blocks the triangle covers fully or not at all are found from the edges' extremes, and only
// partial blocks test every pixel. That test is here: the scalar twin evaluates the edges quad
// by quad, the ISA builds (coverage_isa.cpp) a row of eight pixels per vector. Edge values are
// exact integers in both, so the masks are identical (tests/raster_coverage_test.cpp).
#pragma once

#include <cstdint>

#include "interp/isa.h"
#include "raster/setup.h"

namespace fxr::raster {

// masks[4 r + c] = the lanes (bit i: pixel (x + (i & 1), y + (i >> 1))) of the quad at
// (x, y) = (bx + 2c, by + 2r) that triangle t covers (E_k >= 0 for its three edges) and that
// lie inside [x0, x1] x [y0, y1]. bx, by are multiples of 8 and the rectangle lies inside the
// block [bx, bx + 7] x [by, by + 7]. The triangle's edge values at the block's pixels must be
// those of a triangle whose box reaches the block (|E| < 2^49, setup.h).
void block_quad_masks(interp::Isa isa, const TriangleSetup& t, int bx, int by, int x0, int y0,
                      int x1, int y1, uint8_t masks[16]);
void block_quad_masks_scalar(const TriangleSetup& t, int bx, int by, int x0, int y0, int x1, int y1,
                             uint8_t masks[16]);

#define FXR_DECLARE_ISA(ns)                                                                     \
  namespace ns {                                                                                \
  void block_quad_masks(const TriangleSetup& t, int bx, int by, int x0, int y0, int x1, int y1, \
                        uint8_t masks[16]);                                                     \
  }
FXR_DECLARE_ISA(generic)
FXR_DECLARE_ISA(sse4)
FXR_DECLARE_ISA(avx2)
FXR_DECLARE_ISA(avx512)
#undef FXR_DECLARE_ISA

}  // namespace fxr::raster
