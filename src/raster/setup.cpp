#include "raster/setup.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace fxr::raster {

SetupParams make_setup_params(const RasterState& state, const Viewport& vp, Rect rect,
                              bool d3d10_pixel_centers) {
  SetupParams p;
  p.vp_x = static_cast<float>(vp.x);
  p.vp_y = static_cast<float>(vp.y);
  p.half_w = static_cast<float>(vp.width) * 0.5f;
  p.half_h = static_cast<float>(vp.height) * 0.5f;
  p.min_z = vp.min_z;
  p.max_z = vp.max_z <= vp.min_z ? vp.min_z + 0.001f : vp.max_z;
  p.rect = rect;
  p.cull = state.cull_mode;
  p.depth_bias = state.depth_bias;
  p.slope_scale = state.slope_scale_depth_bias;
  p.d3d10_pixel_centers = d3d10_pixel_centers;
  p.empty_if_uncovered = state.fill_mode == FillMode::Solid;
  return p;
}

bool snap_vertex(const SetupParams& p, const float* pos, SnappedVertex* s) {
  float xn = pos[0] / pos[3], yn = pos[1] / pos[3], zn = pos[2] / pos[3];
  float xs = p.vp_x + (xn + 1.0f) * p.half_w;
  float ys = p.vp_y + (1.0f - yn) * p.half_h;
  float fx = xs * static_cast<float>(kSubpixelOne), fy = ys * static_cast<float>(kSubpixelOne);
  constexpr float kLimit = static_cast<float>(kMaxFixed);
  if (!(std::fabs(fx) <= kLimit) || !(std::fabs(fy) <= kLimit)) return false;
  s->x = static_cast<int32_t>(std::lrintf(fx));  // round to nearest (even) under fxr's MXCSR
  s->y = static_cast<int32_t>(std::lrintf(fy));
  if (p.d3d10_pixel_centers) {  // samples at (i + 0.5, j + 0.5): move the triangle instead
    s->x -= kSubpixelOne / 2;
    s->y -= kSubpixelOne / 2;
  }
  s->z = p.min_z + zn * (p.max_z - p.min_z);
  s->w = pos[3];
  return true;
}

namespace {

using Snapped = SnappedVertex;

int32_t ceil_div256(int32_t v) {
  return (v + (kSubpixelOne - 1)) >> kSubpixelBits;
}

}  // namespace

SetupResult setup_triangle(const SetupParams& p, const float* const pos[3], const uint32_t ref[3],
                           uint32_t flat, uint32_t primitive, TriangleSetup* t) {
  Snapped v[3];
  for (int i = 0; i < 3; ++i) {
    if (!snap_vertex(p, pos[i], &v[i])) return SetupResult::Empty;
  }
  return setup_snapped_triangle(p, v, ref, flat, primitive, t);
}

SetupResult setup_snapped_triangle(const SetupParams& p, const SnappedVertex snapped[3],
                                   const uint32_t ref[3], uint32_t flat, uint32_t primitive,
                                   TriangleSetup* t) {
  Snapped v[3] = {snapped[0], snapped[1], snapped[2]};
  uint32_t r[3] = {ref[0], ref[1], ref[2]};
  int64_t e = snapped_area2(v);
  if (culled_area2(p, e)) return SetupResult::Culled;
  const bool front = e > 0;  // clockwise with y down
  if (!front) {  // make it clockwise; vertex 0 stays the interpolation anchor
    std::swap(v[1], v[2]);
    std::swap(r[1], r[2]);
    e = -e;
  }

  int32_t min_xf = std::min({v[0].x, v[1].x, v[2].x}), max_xf = std::max({v[0].x, v[1].x, v[2].x});
  int32_t min_yf = std::min({v[0].y, v[1].y, v[2].y}), max_yf = std::max({v[0].y, v[1].y, v[2].y});
  t->min_x = std::max(ceil_div256(min_xf), p.rect.left);
  t->min_y = std::max(ceil_div256(min_yf), p.rect.top);
  t->max_x = std::min(max_xf >> kSubpixelBits, p.rect.right - 1);
  t->max_y = std::min(max_yf >> kSubpixelBits, p.rect.bottom - 1);
  if (t->min_x > t->max_x || t->min_y > t->max_y) return SetupResult::Empty;

  for (int k = 0; k < 3; ++k) {
    const Snapped& a = v[k];
    const Snapped& b = v[k == 2 ? 0 : k + 1];
    int64_t A = int64_t{a.y} - b.y, B = int64_t{b.x} - a.x;
    int64_t C = -(A * a.x + B * a.y);
    bool top_left = A > 0 || (A == 0 && B > 0);
    t->edge_dx[k] = A * kSubpixelOne;
    t->edge_dy[k] = B * kSubpixelOne;
    t->edge_c[k] = top_left ? C : C - 1;
  }
  if (p.empty_if_uncovered && t->max_x - t->min_x < kEmptyTestBox &&
      t->max_y - t->min_y < kEmptyTestBox) {
    bool any = false;  // the rasterizer's exact test (covers()) on the box's samples
    for (int py = t->min_y; py <= t->max_y && !any; ++py) {
      for (int px = t->min_x; px <= t->max_x && !any; ++px) {
        int64_t acc = 0;
        for (int k = 0; k < 3; ++k) acc |= t->edge_dx[k] * px + t->edge_dy[k] * py + t->edge_c[k];
        any = acc >= 0;
      }
    }
    if (!any) return SetupResult::Empty;
  }

  t->x0 = v[0].x;
  t->y0 = v[0].y;
  double de = static_cast<double>(e);
  double l1x = static_cast<double>(v[2].y - v[0].y) / de,
         l1y = static_cast<double>(v[0].x - v[2].x) / de;
  double l2x = static_cast<double>(v[0].y - v[1].y) / de,
         l2y = static_cast<double>(v[1].x - v[0].x) / de;
  t->l1x = static_cast<float>(l1x), t->l1y = static_cast<float>(l1y);
  t->l2x = static_cast<float>(l2x), t->l2y = static_cast<float>(l2y);

  double q[3];
  for (int i = 0; i < 3; ++i) q[i] = 1.0 / static_cast<double>(v[i].w);
  double qmax = std::max({q[0], q[1], q[2]});
  for (double& qi : q) qi /= qmax;  // ratios are all that matter; keeps D near 1
  t->p1x = static_cast<float>(l1x * q[1]), t->p1y = static_cast<float>(l1y * q[1]);
  t->p2x = static_cast<float>(l2x * q[2]), t->p2y = static_cast<float>(l2y * q[2]);
  t->qx = static_cast<float>(l1x * (q[1] - q[0]) + l2x * (q[2] - q[0]));
  t->qy = static_cast<float>(l1y * (q[1] - q[0]) + l2y * (q[2] - q[0]));
  t->q0 = static_cast<float>(q[0]);

  t->z0 = v[0].z;
  t->dz1 = v[1].z - v[0].z;
  t->dz2 = v[2].z - v[0].z;
  float slope_x = static_cast<float>(256.0 * (l1x * t->dz1 + l2x * t->dz2));
  float slope_y = static_cast<float>(256.0 * (l1y * t->dz1 + l2y * t->dz2));
  t->depth_offset = p.depth_bias + p.slope_scale * std::max(std::fabs(slope_x), std::fabs(slope_y));

  for (int i = 0; i < 3; ++i) t->vertex[i] = r[i];
  t->flat_vertex = flat;
  t->primitive = primitive;
  t->front = front;
  t->kind = PrimitiveKind::Triangle;
  t->x_major = false;
  t->line_first = t->line_last = 0;
  t->line_c = t->line_step = 0;
  t->line_d = 1;
  return SetupResult::Drawn;
}

namespace {

// Interpolation planes that vary along one axis only (a line's major axis) or not at all.
void set_axis_planes(TriangleSetup* t, const Snapped& a, const Snapped& b, bool x_major,
                     double inv_len) {
  double q0 = 1.0 / static_cast<double>(a.w), q1 = 1.0 / static_cast<double>(b.w);
  double qmax = std::max(q0, q1);
  q0 /= qmax, q1 /= qmax;
  double lx = x_major ? inv_len : 0.0, ly = x_major ? 0.0 : inv_len;
  t->x0 = a.x, t->y0 = a.y;
  t->l1x = static_cast<float>(lx), t->l1y = static_cast<float>(ly);
  t->l2x = t->l2y = 0.0f;
  t->p1x = static_cast<float>(lx * q1), t->p1y = static_cast<float>(ly * q1);
  t->p2x = t->p2y = 0.0f;
  t->qx = static_cast<float>(lx * (q1 - q0)), t->qy = static_cast<float>(ly * (q1 - q0));
  t->q0 = static_cast<float>(q0);
  t->z0 = a.z;
  t->dz1 = b.z - a.z;
  t->dz2 = 0.0f;
  for (int k = 0; k < 3; ++k) t->edge_dx[k] = t->edge_dy[k] = t->edge_c[k] = 0;
}

}  // namespace

SetupResult setup_line(const SetupParams& p, const float* const pos[2], const uint32_t ref[2],
                       uint32_t flat, uint32_t primitive, float depth_offset, bool front,
                       TriangleSetup* t) {
  Snapped a, b;
  if (!snap_vertex(p, pos[0], &a) || !snap_vertex(p, pos[1], &b)) return SetupResult::Empty;
  const int64_t dx = int64_t{b.x} - a.x, dy = int64_t{b.y} - a.y;
  if (dx == 0 && dy == 0) return SetupResult::Culled;
  const bool x_major = (dx < 0 ? -dx : dx) >= (dy < 0 ? -dy : dy);
  // Major coordinates (fixed) of the ends, and the minor ones.
  const int64_t ma = x_major ? a.x : a.y, mb = x_major ? b.x : b.y;
  const int64_t na = x_major ? a.y : a.x;
  const int64_t dmaj = x_major ? dx : dy, dmin = x_major ? dy : dx;
  // Sample columns m with m*256 in [ma, mb) going up, (mb, ma] going down.
  int64_t first, last;
  if (dmaj > 0) {
    first = floor_div(ma + kSubpixelOne - 1, kSubpixelOne);
    last = floor_div(mb + kSubpixelOne - 1, kSubpixelOne) - 1;
  } else {
    first = floor_div(mb, kSubpixelOne) + 1;
    last = floor_div(ma, kSubpixelOne);
  }
  // minor(m) = floor((na + dmin (256 m - ma) / dmaj + 128) / 256), as one fraction.
  int64_t c = (na + kSubpixelOne / 2) * dmaj - ma * dmin, step = int64_t{kSubpixelOne} * dmin;
  int64_t d = int64_t{kSubpixelOne} * dmaj;
  if (d < 0) c = -c, step = -step, d = -d;
  const Rect& r = p.rect;
  const int64_t lo = x_major ? r.left : r.top, hi = (x_major ? r.right : r.bottom) - 1;
  first = std::max(first, lo);
  last = std::min(last, hi);
  if (first > last) return SetupResult::Empty;
  t->kind = PrimitiveKind::Line;
  t->x_major = x_major;
  t->line_first = static_cast<int32_t>(first);
  t->line_last = static_cast<int32_t>(last);
  t->line_c = c, t->line_step = step, t->line_d = d;
  const int64_t m0 = floor_div(c + step * first, d), m1 = floor_div(c + step * last, d);
  const int64_t mlo = std::max<int64_t>(std::min(m0, m1), x_major ? r.top : r.left);
  const int64_t mhi = std::min<int64_t>(std::max(m0, m1), (x_major ? r.bottom : r.right) - 1);
  if (mlo > mhi) return SetupResult::Empty;
  t->min_x = static_cast<int32_t>(x_major ? first : mlo),
  t->max_x = static_cast<int32_t>(x_major ? last : mhi);
  t->min_y = static_cast<int32_t>(x_major ? mlo : first),
  t->max_y = static_cast<int32_t>(x_major ? mhi : last);
  set_axis_planes(t, a, b, x_major, 1.0 / static_cast<double>(dmaj));
  t->depth_offset = depth_offset;
  t->vertex[0] = ref[0], t->vertex[1] = ref[1], t->vertex[2] = ref[1];
  t->flat_vertex = flat;
  t->primitive = primitive;
  t->front = front;
  return SetupResult::Drawn;
}

SetupResult setup_point(const SetupParams& p, const float* pos, uint32_t ref, uint32_t primitive,
                        bool front, TriangleSetup* t) {
  Snapped a;
  if (!snap_vertex(p, pos, &a)) return SetupResult::Empty;
  // The sample inside [x - 1/2, x + 1/2): left and top edges included.
  const int32_t px = ceil_div256(a.x - kSubpixelOne / 2), py = ceil_div256(a.y - kSubpixelOne / 2);
  const Rect& r = p.rect;
  if (px < r.left || px >= r.right || py < r.top || py >= r.bottom) return SetupResult::Empty;
  t->kind = PrimitiveKind::Point;
  t->min_x = t->max_x = px;
  t->min_y = t->max_y = py;
  set_axis_planes(t, a, a, true, 0.0);
  t->x_major = true;
  t->line_first = t->line_last = 0;
  t->line_c = t->line_step = 0;
  t->line_d = 1;
  t->depth_offset = 0.0f;
  t->vertex[0] = t->vertex[1] = t->vertex[2] = ref;
  t->flat_vertex = ref;
  t->primitive = primitive;
  t->front = front;
  return SetupResult::Drawn;
}

}  // namespace fxr::raster
