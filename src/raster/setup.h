// Triangle setup: perspective divide, viewport, snap to 16.8, cull, edge functions and the
// interpolation planes. Everything later stages need is computed here, once per triangle.
//
// Fixed point: positions are integers in 1/256 pixel ("16.8"), in a frame where the sample of
// pixel (i, j) is the point (256 i, 256 j) (D3D9 centres; the D3D10 option moves the triangle
// by half a pixel instead of the samples).
//
//   EdgeFn  E(X, Y) = A X + B Y + C,  A = yi - yj, B = xj - xi: cross(vj - vi, P - vi)
//   Triangles are made clockwise on screen (y down), so E >= 0 inside for all three edges.
//   Top-left rule (D3D10): a top edge is horizontal with the triangle below (A = 0, B > 0), a
//   left edge is non-horizontal with the triangle to its right (A > 0). A sample on an edge is
//   covered only if the edge is top or left: other edges get C - 1, so "covered" is always
//   E >= 0 with integers, with no special case for samples on two edges.
//   Range: |x|, |y| < 2^23 after the guard band, so |A|, |B| < 2^24 and |E| < 2^49.
#pragma once

#include <cstdint>

#include "raster/raster_state.h"

namespace fxr::raster {

inline constexpr int kSubpixelBits = 8;
inline constexpr int32_t kSubpixelOne = 1 << kSubpixelBits;
inline constexpr int32_t kMaxFixed = (1 << 23) - 1;  // |16.8| bound checked after snapping

// Varyings of a triangle vertex: the draw's vertex `index`, or when kClippedVertexBit is set
// the clipped vertex `index & ~bit` of the setup chunk that produced the triangle.
inline constexpr uint32_t kClippedVertexBit = 0x80000000u;

// Points and lines go through the same setup record and interpolation planes as triangles;
// only their coverage differs (see covers()).
//   Point: a one-pixel square around the vertex (D3D10), which under the top-left rule always
//   covers exactly one sample: the box min_x, min_y. Attributes are the vertex's.
//   Line: for an x-major line (|dx| >= |dy|) one pixel per sample column i, from the first
//   vertex's column (included) to the second's (excluded, so strips light shared endpoints
//   once): j = floor(y(i) + 1/2), y(i) the line's y at x = i (exact integers: see line_*).
//   y-major lines swap the roles. Attributes interpolate along the major axis.
enum class PrimitiveKind : uint8_t { Triangle, Line, Point };

struct TriangleSetup {
  // Coverage at pixel (px, py): E_k = edge_dx[k] px + edge_dy[k] py + edge_c[k] >= 0, all k.
  int64_t edge_dx[3], edge_dy[3], edge_c[3];
  int32_t min_x, min_y, max_x, max_y;  // inclusive pixel box, inside the draw rectangle
  int32_t x0, y0;                      // fixed position of vertex 0: origin of the planes
  // With dx = 256 px - x0, dy = 256 py - y0 (exact in float):
  //   screen barycentrics  l1 = l1x dx + l1y dy,  l2 = l2x dx + l2y dy
  //   perspective          f1 = p1x dx + p1y dy,  f2 = p2x dx + p2y dy,  D = q0 + (qx dx + qy dy)
  //                        b1 = f1 / D, b2 = f2 / D       (q = 1/w, scaled so max q = 1)
  //   screen z             z = (z0 + l1 dz1) + l2 dz2     (linear in screen space)
  float l1x, l1y, l2x, l2y;
  float p1x, p1y, p2x, p2y, qx, qy, q0;
  float z0, dz1, dz2;
  float depth_offset;    // DepthBias + SlopeScaleDepthBias * max(|dz/dx|, |dz/dy|)
  uint32_t vertex[3];    // varyings of the (reordered) vertices
  uint32_t flat_vertex;  // first vertex of the original primitive (FLAT / Flat inputs)
  uint32_t primitive;    // index of the original primitive in the draw
  bool front;            // clockwise on screen (points and lines: true)
  PrimitiveKind kind;
  // Lines: the minor pixel of major coordinate m in [line_first, line_last] is
  // floor((line_c + m line_step) / line_d), line_d > 0; x_major tells which axis is major.
  bool x_major;
  int32_t line_first, line_last;
  int64_t line_c, line_step, line_d;
};

struct SetupParams {
  float vp_x = 0, vp_y = 0, half_w = 0, half_h = 0, min_z = 0, max_z = 1;  // max_z fixed up
  Rect rect;  // pixels that may be written (viewport, target, scissor), right/bottom exclusive
  Cull cull = Cull::CCW;
  float depth_bias = 0, slope_scale = 0;
  bool d3d10_pixel_centers = false;
  // Solid fill: a triangle whose box is at most kEmptyTestBox pixels square and covers none
  // of their samples is Empty, found before the interpolation planes are made (meshes of
  // pixel-sized triangles have many: on a 1M-triangle sphere at 1024x1024 one drawn triangle
  // in eight, nearly all in boxes up to 3x3). Not for point and wireframe fill, whose points
  // and edges may light pixels the solid triangle does not cover.
  bool empty_if_uncovered = false;
};

inline constexpr int kEmptyTestBox = 3;

SetupParams make_setup_params(const RasterState& state, const Viewport& vp, Rect rect,
                              bool d3d10_pixel_centers);

enum class SetupResult : uint8_t { Drawn, Culled, Empty };

// A vertex after the perspective divide, the viewport and snapping: x, y in 16.8 in the frame
// described above (D3D10 centres already applied), z the viewport depth, w the clip w.
struct SnappedVertex {
  int32_t x, y;
  float z, w;
};

// Twice the signed screen area of snapped vertices v[0..2] (> 0: clockwise with y down), and
// whether setup_snapped_triangle culls a triangle of that area. Inline so that the front end
// can drop culled triangles (half of a closed mesh, and most zero-area ones of a dense mesh)
// before calling setup; setup uses the same two functions, so the result is the same.
inline int64_t snapped_area2(const SnappedVertex v[3]) {
  return int64_t{v[1].x - v[0].x} * (v[2].y - v[0].y) -
         int64_t{v[1].y - v[0].y} * (v[2].x - v[0].x);
}
inline bool culled_area2(const SetupParams& p, int64_t e) {
  if (e == 0) return true;
  const bool front = e > 0;
  return (front && p.cull == Cull::CW) || (!front && p.cull == Cull::CCW);
}

// Divide, viewport, snap. False when the result is not finite or outside 16.8 (which the
// guard band prevents for any input that passed clipping; this is the last line of defence).
bool snap_vertex(const SetupParams& params, const float* pos, SnappedVertex* out);

// Sets up the triangle with clip-space positions pos[0..2]; ref[] and flat are stored for the
// varyings. Culled: removed by the cull mode (or zero area). Empty: no pixel can be covered.
SetupResult setup_triangle(const SetupParams& params, const float* const pos[3],
                           const uint32_t ref[3], uint32_t flat, uint32_t primitive,
                           TriangleSetup* out);

// setup_triangle after its snap_vertex calls: the same result for vertices snap_vertex
// produced (the caller returns Empty itself when one of them failed to snap).
SetupResult setup_snapped_triangle(const SetupParams& params, const SnappedVertex snapped[3],
                                   const uint32_t ref[3], uint32_t flat, uint32_t primitive,
                                   TriangleSetup* out);

// Sets up a line between clip-space positions pos[0], pos[1] (ref: their varyings);
// depth_offset is given (wireframe edges take their triangle's, lines none), as is facing.
SetupResult setup_line(const SetupParams& params, const float* const pos[2], const uint32_t ref[2],
                       uint32_t flat, uint32_t primitive, float depth_offset, bool front,
                       TriangleSetup* out);

// Sets up a point at clip-space position pos.
SetupResult setup_point(const SetupParams& params, const float* pos, uint32_t ref,
                        uint32_t primitive, bool front, TriangleSetup* out);

inline int64_t floor_div(int64_t n, int64_t d) {  // d > 0
  int64_t q = n / d;
  return (n % d != 0 && n < 0) ? q - 1 : q;
}

// The minor-axis pixel a line lights at major coordinate m (inside its range).
inline int64_t line_minor(const TriangleSetup& t, int m) {
  return floor_div(t.line_c + t.line_step * m, t.line_d);
}

// Pixel coverage of a set-up primitive, as the rasterizers test it.
inline bool covers(const TriangleSetup& t, int px, int py) {
  if (t.kind == PrimitiveKind::Point) return px == t.min_x && py == t.min_y;
  if (t.kind == PrimitiveKind::Line) {
    int major = t.x_major ? px : py, minor = t.x_major ? py : px;
    return major >= t.line_first && major <= t.line_last && line_minor(t, major) == minor;
  }
  int64_t acc = 0;
  for (int k = 0; k < 3; ++k) acc |= t.edge_dx[k] * px + t.edge_dy[k] * py + t.edge_c[k];
  return acc >= 0;
}

}  // namespace fxr::raster
