#include "raster/tile.h"

#include <algorithm>
#include <bit>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "raster/coverage.h"
#include "raster/interpolate.h"
#include "raster/trace.h"

namespace fxr::raster {

void TileScratch::prepare(const PixelShader& ps) {
  prepare(ps.inputs.size(), ps.num_targets);
}

void TileScratch::prepare(size_t n, int num_targets) {
  inputs.assign(n * kBatchLanes, 0.0f);
  color.assign(static_cast<size_t>(4 * std::max(num_targets, 1)) * kBatchLanes, 0.0f);
  depth.assign(kBatchLanes, 0.0f);
  params.assign(3 * n * (kBatchQuads + 1), 0.0f);
  num_quads = 0;
  live = 0;
  stats = DrawStats{};
  depth_range = DepthRange{};
}

namespace {

// Bits of a quad's lanes (bit i = lane i: x + (i & 1), y + (i >> 1)) inside [x0,x1]x[y0,y1].
unsigned rect_mask(int qx, int qy, int x0, int x1, int y0, int y1) {
  unsigned cols = (qx >= x0 ? 0x5u : 0u) | (qx + 1 <= x1 ? 0xau : 0u);
  unsigned rows = (qy >= y0 ? 0x3u : 0u) | (qy + 1 <= y1 ? 0xcu : 0u);
  return cols & rows;
}

class TileRasterizer {
 public:
  TileRasterizer(const TileContext& ctx, unsigned worker, TileScratch* s)
      : ctx_(ctx), ps_(*ctx.call->pixel_shader), worker_(worker), s_(*s) {
    const OutputMergerPlan& om = ctx.om;
    const Cmp f = om.depth_func;
    // Trivial accept needs a buffer that stays as it is for the whole draw on this tile (no
    // depth write) and a depth function that an upper or lower bound decides.
    hiz_ = ctx.shortcuts && ctx.need_z && om.early_depth && !om.depth_write &&
           (f == Cmp::Less || f == Cmp::LessEqual || f == Cmp::Greater || f == Cmp::GreaterEqual);
    // The merge of the direct and batched paths reads neither z nor zq of early tested lanes
    // when depth is not written (MergeBatch::depth_tested); merge_batch_scalar's merge_pixel
    // tests again with z, so there the depths are still computed.
    skip_z_ = hiz_ && (om.direct || om.batched);
  }

  void triangle(const TriangleSetup& t, const TriangleBatch& batch, const Rect& tile);
  void flush();

 private:
  void begin_triangle(const TriangleSetup& t, const TriangleBatch& batch);
  void block(int x0, int y0, int x1, int y1, bool full);
  void line(int x0, int y0, int x1, int y1);
  void cover(int x0, int y0, int x1, int y1);
  const float* triangle_params();
  void emit(int qx, int qy, unsigned mask);
  void batch_full();
  [[gnu::noinline]] void emit_block(int qx0, int qy0);
  [[gnu::noinline]] bool trivially_passes(const TriangleSetup& t, int x0, int y0, int x1, int y1);
  void finish_pending();
  void finish_pending_mixed();
  void finish_pending_one_triangle();
  void early_test_pending();
  int compact_run(int first, int end);
  uint64_t traced_merge(const MergeBatch& m, uint64_t shader_live);

  const TileContext& ctx_;
  const PixelShader& ps_;
  unsigned worker_;
  TileScratch& s_;
  const TriangleSetup* t_ = nullptr;
  int pending_first_ = 0;    // the batch's quads from here on are not yet interpolated
  int slots_used_ = 0;       // parameter slots of their triangles
  int slot_ = 0;             // t_'s slot
  bool slot_taken_ = false;  // t_ has a pending quad (so slot_ is among the used ones)
  bool hiz_ = false;         // trivial depth accept applies to the draw (see trivially_passes)
  bool skip_z_ = false;      // and quads so accepted need no depths
  // t_ when every pixel of it passes the early depth test (trivially_passes), else null: a run
  // of its quads alone skips the test (and with skip_z_ the depths).
  const TriangleSetup* trivial_ = nullptr;
};

void TileRasterizer::begin_triangle(const TriangleSetup& t, const TriangleBatch& batch) {
  t_ = &t;
  const DrawCall& call = *ctx_.call;
  const uint32_t nv = call.vertices->num_varyings;
  const float* v0 = vertex_varyings(call, batch, t.vertex[0]);
  const float* v1 = vertex_varyings(call, batch, t.vertex[1]);
  const float* v2 = vertex_varyings(call, batch, t.vertex[2]);
  const float* vf = vertex_varyings(call, batch, t.flat_vertex);
  const size_t n = ps_.inputs.size();
  slot_ = slots_used_;
  slot_taken_ = false;
  float* p = s_.params.data() + static_cast<size_t>(slot_) * 3 * n;
  for (size_t i = 0; i < n; ++i) {
    const PixelInput& in = ps_.inputs[i];
    float a = 0.0f, d1 = 0.0f, d2 = 0.0f;
    bool has = in.varying < nv;  // a varying the vertex stage did not produce reads as 0
    switch (in.source) {
      case InputSource::Varying:
        if (has) a = v0[in.varying], d1 = v1[in.varying] - a, d2 = v2[in.varying] - a;
        break;
      case InputSource::Flat:
        if (has) a = vf[in.varying];
        break;
      case InputSource::VFace:
        a = t.front ? 1.0f : -1.0f;
        break;
      case InputSource::Constant:
        a = in.constant;
        break;
      case InputSource::VPosX:
      case InputSource::VPosY:
        break;
    }
    p[i] = a, p[n + i] = d1, p[2 * n + i] = d2;
  }
}

// t_'s parameter slot for a quad it makes; the first such quad takes the slot.
inline const float* TileRasterizer::triangle_params() {
  if (!slot_taken_) {
    slot_taken_ = true;
    ++slots_used_;
  }
  return s_.params.data() + static_cast<size_t>(slot_) * 3 * ps_.inputs.size();
}

// Quads are only recorded here; their depth, the early depth test and the inputs are
// computed for all pending quads at once (finish_pending), whichever triangles made them.
inline void TileRasterizer::emit(int qx, int qy, unsigned mask) {
  const int q = s_.num_quads;
  s_.quad_x[q] = qx;
  s_.quad_y[q] = qy;
  s_.quad_front[q] = t_->front;
  s_.quad_triangle[q] = t_;
  s_.quad_params[q] = triangle_params();
  s_.live |= uint64_t{mask} << (4 * q);
  if (++s_.num_quads == kBatchQuads) batch_full();
}

// Out of line so that emit, called per quad, stays small enough to inline.
[[gnu::noinline]] void TileRasterizer::batch_full() {
  finish_pending();
  if (s_.num_quads == kBatchQuads) flush();  // else early depth rejected some: keep filling
}

// 16 emit calls of a whole aligned 8x8 block on an empty batch, in one go: the same quads in
// the same order (rows of four quads, top to bottom), all lanes covered; the 16th emit's
// finish_pending and flush follow.
void TileRasterizer::emit_block(int qx0, int qy0) {
  const float* params = triangle_params();
  const TriangleSetup* t = t_;
  const bool front = t->front;
  for (int q = 0; q < kBatchQuads; ++q) {
    s_.quad_x[q] = qx0 + 2 * (q & 3);
    s_.quad_y[q] = qy0 + 2 * (q >> 2);
    s_.quad_front[q] = front;
    s_.quad_triangle[q] = t;
    s_.quad_params[q] = params;
  }
  s_.live = ~uint64_t{0};
  s_.num_quads = kBatchQuads;
  batch_full();
}

// Whether every pixel of t in [x0, x1] x [y0, y1] (inside the tile) passes the early depth
// test against the buffer as it is now, which with hiz_ (no depth write) it stays for the draw.
//
// Exactness. A lane's depth is z = ((z0 + l1 dz1) + l2 dz2) + offset in float, with
// l1 = l1x dx + l1y dy, l2 = l2x dx + l2y dy and dx, dy integers (exact in float when
// |dx|, |dy| <= 2^24, checked). Each of the six float operations of a term rounds by a factor
// (1 + d), |d| <= 2^-24, so the computed z differs from the exact real value of the same
// expression by at most g S, g = 6 2^-24 / (1 - 6 2^-24) < 2^-21, S = |z0| + |dz1| (|l1x dx| +
// |l1y dy|) + |dz2| (|l2x dx| + |l2y dy|) + |offset|, plus underflow: each product's absolute
// error <= 2^-149, amplified at most by 2 (1 + |dz1| + |dz2|). Inputs are checked finite and
// the sums kept <= 2^100, so nothing overflows and z is never NaN. The exact value is affine in
// (dx, dy) and S convex, so exact +- (2^-20 S + 2^-120 (1 + |dz1| + |dz2|)) evaluated at the
// region's corners (in double, whose own rounding is far below the margin) bounds every lane's
// z. The bound rounded outward to float, clamped and quantized by the same monotonic
// expressions as store_depths bounds every lane's zq; it is compared with the least (or
// greatest) stored value of the region. A NaN in a D32F buffer fails every test: not trivial.
bool TileRasterizer::trivially_passes(const TriangleSetup& t, int x0, int y0, int x1, int y1) {
  const OutputMergerPlan& om = ctx_.om;
  const DepthStencil& ds = *om.depth_stencil;
  if (x0 < 0 || y0 < 0 || x1 >= ds.width || y1 >= ds.height) return false;
  const float in[] = {t.z0, t.dz1, t.dz2, t.depth_offset, t.l1x, t.l1y, t.l2x, t.l2y};
  for (const float v : in) {
    if (!std::isfinite(v)) return false;
  }
  constexpr double kBig = 0x1p100, kMaxD = 0x1p24;
  const double z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2, offset = t.depth_offset;
  const double l1x = t.l1x, l1y = t.l1y, l2x = t.l2x, l2y = t.l2y;
  const double tiny = 0x1p-120 * (1.0 + std::fabs(dz1) + std::fabs(dz2));
  double zmax = -HUGE_VAL, zmin = HUGE_VAL;
  for (int c = 0; c < 4; ++c) {
    const double dx = static_cast<double>(int64_t{c & 1 ? x1 : x0} * kSubpixelOne - t.x0);
    const double dy = static_cast<double>(int64_t{c & 2 ? y1 : y0} * kSubpixelOne - t.y0);
    if (std::fabs(dx) > kMaxD || std::fabs(dy) > kMaxD) return false;
    const double a1 = std::fabs(l1x * dx) + std::fabs(l1y * dy);
    const double a2 = std::fabs(l2x * dx) + std::fabs(l2y * dy);
    const double s = std::fabs(z0) + std::fabs(dz1) * a1 + std::fabs(dz2) * a2 + std::fabs(offset);
    if (!(a1 <= kBig && a2 <= kBig && s <= kBig)) return false;
    const double exact =
        ((z0 + (l1x * dx + l1y * dy) * dz1) + (l2x * dx + l2y * dy) * dz2) + offset;
    const double err = 0x1p-20 * s + tiny;
    zmax = std::max(zmax, exact + err);
    zmin = std::min(zmin, exact - err);
  }
  float hi = static_cast<float>(zmax), lo = static_cast<float>(zmin);
  if (static_cast<double>(hi) < zmax) hi = std::nextafter(hi, HUGE_VALF);
  if (static_cast<double>(lo) > zmin) lo = std::nextafter(lo, -HUGE_VALF);
  const float zs[4] = {hi, lo, hi, lo};
  uint32_t zq[4];
  stored_depth4(om, zs, zq);  // store_depths' expressions (the tests compare the two)
  TileScratch::DepthRange& r = s_.depth_range;
  if (!(r.ds == &ds && r.x0 == x0 && r.y0 == y0 && r.x1 == x1 && r.y1 == y1)) {
    depth_key_range(om.isa, ds, x0, y0, x1, y1, &r.lo, &r.hi);
    r.ds = &ds;
    r.x0 = x0, r.y0 = y0, r.x1 = x1, r.y1 = y1;
  }
  const uint32_t range_lo = r.lo, range_hi = r.hi;
  const bool d32f = ds.format == DepthFormat::D32F;
  if (d32f) {
    // No NaN stored: every key within the infinities'. Then the float order of the values is
    // the keys' order (up to -0 = +0, which the float compares below handle).
    if (range_lo < depth_order_key(0xff800000u, true) ||
        range_hi > depth_order_key(0x7f800000u, true)) {
      return false;
    }
    auto value = [](uint32_t key) {  // depth_order_key inverted
      return std::bit_cast<float>(key & 0x80000000u ? key ^ 0x80000000u : ~key);
    };
    const float zhi = std::bit_cast<float>(zq[0]), zlo = std::bit_cast<float>(zq[1]);
    const float smin = value(range_lo), smax = value(range_hi);
    switch (om.depth_func) {
      case Cmp::Less:
        return zhi < smin;
      case Cmp::LessEqual:
        return zhi <= smin;
      case Cmp::Greater:
        return zlo > smax;
      case Cmp::GreaterEqual:
        return zlo >= smax;
      default:
        return false;
    }
  }
  switch (om.depth_func) {  // D24: integers, compared as the early test compares them
    case Cmp::Less:
      return zq[0] < range_lo;
    case Cmp::LessEqual:
      return zq[0] <= range_lo;
    case Cmp::Greater:
      return zq[1] > range_hi;
    case Cmp::GreaterEqual:
      return zq[1] >= range_hi;
    default:
      return false;
  }
}

// finish_pending's two ways (depth, early depth test, inputs of quads [pending_first_, end)).
// Both run the early depth test here after their depths: it drops the quads with no lane left
// and leaves the new end in s_.num_quads.
void TileRasterizer::early_test_pending() {
  if (!ctx_.om.early_depth) return;
  early_depth_test(ctx_.om.isa, ctx_.om, s_.quad_x, s_.quad_y, pending_first_, s_.num_quads, s_.zq,
                   &s_.live);
  s_.num_quads = compact_run(pending_first_, s_.num_quads);
}

void TileRasterizer::finish_pending_mixed() {
  const interp::Isa isa = ctx_.om.isa;
  MixedRun run;
  run.triangle = s_.quad_triangle;
  run.params = s_.quad_params;
  run.quad_x = s_.quad_x;
  run.quad_y = s_.quad_y;
  run.first = pending_first_;
  run.end = s_.num_quads;
  run.inputs = ps_.inputs.data();
  run.num_inputs = ps_.inputs.size();
  run.need_barycentrics = ctx_.need_barycentrics;
  run.out = s_.inputs.data();
  if (ctx_.need_z) {
    quad_depths_mixed(isa, ctx_.om, run, s_.z, s_.zq);
    early_test_pending();
    run.end = s_.num_quads;
  }
  if (run.end > run.first) interpolate_mixed(isa, run);
}

void TileRasterizer::finish_pending_one_triangle() {
  const interp::Isa isa = ctx_.om.isa;
  const size_t n = ps_.inputs.size();
  const float* params = s_.quad_params[pending_first_];  // a0, d1, d2
  QuadRun run;
  run.triangle = s_.quad_triangle[pending_first_];
  run.quad_x = s_.quad_x;
  run.quad_y = s_.quad_y;
  run.first = pending_first_;
  run.end = s_.num_quads;
  run.inputs = ps_.inputs.data();
  run.num_inputs = n;
  run.a0 = params;
  run.d1 = params + n;
  run.d2 = params + 2 * n;
  run.need_barycentrics = ctx_.need_barycentrics;
  run.out = s_.inputs.data();
  if (ctx_.need_z) {
    // A trivially passing triangle (trivially_passes): the test would keep every lane.
    const bool trivial = run.triangle == trivial_;
    if (!(trivial && skip_z_)) quad_depths(isa, ctx_.om, run, s_.z, s_.zq);
    if (trivial) {
      s_.stats.quads_depth_trivial += static_cast<uint64_t>(run.end - run.first);
    } else {
      early_test_pending();
    }
    run.end = s_.num_quads;
  }
  if (run.end > run.first) interpolate_quads(isa, run);
}

// The pending quads: depth, early depth test (a quad with no lane left is dropped from the
// batch, so it is never shaded), inputs. Testing here sees the same depth buffer as testing
// each quad as it is made would: no batch is merged in between. So the batches hold the same
// quads as a triangle-by-triangle walk, and each lane's values depend only on its triangle.
void TileRasterizer::finish_pending() {
  if (pending_first_ < s_.num_quads) {
    // Quads of one triangle (a large triangle fills whole batches) take the per-triangle
    // kernels, whose full-batch builds run loops of constant trip count; quads of several take
    // the mixed kernels, which gather each quad's triangle. Both evaluate the same expressions
    // per lane, so the choice changes no bit (RasterInterpolateMixed compares them).
    const int first = pending_first_;
    bool one_triangle = true;
    for (int q = first + 1; q < s_.num_quads && one_triangle; ++q) {
      one_triangle = s_.quad_triangle[q] == s_.quad_triangle[first] &&
                     s_.quad_params[q] == s_.quad_params[first];
    }
    if (one_triangle) {
      finish_pending_one_triangle();
    } else {
      finish_pending_mixed();
    }
    pending_first_ = s_.num_quads;
  }
  // No quad is pending: t_'s inputs move to slot 0 for the quads it may still make.
  const size_t n3 = 3 * ps_.inputs.size();
  if (slot_ != 0) {
    std::copy_n(s_.params.data() + static_cast<size_t>(slot_) * n3, n3, s_.params.data());
  }
  slot_ = 0;
  slots_used_ = 0;
  slot_taken_ = false;
}

// Removes the quads of [first, end) without live lanes, keeping the others' order; returns
// the new end.
int TileRasterizer::compact_run(int first, int end) {
  const uint64_t live = s_.live;
  int to = first;
  for (int q = first; q < end; ++q) {
    const unsigned m = static_cast<unsigned>(live >> (4 * q)) & 0xfu;
    if (m == 0) continue;
    if (to != q) {
      s_.quad_x[to] = s_.quad_x[q];
      s_.quad_y[to] = s_.quad_y[q];
      s_.quad_front[to] = s_.quad_front[q];
      s_.quad_triangle[to] = s_.quad_triangle[q];
      s_.quad_params[to] = s_.quad_params[q];
      for (int i = 0; i < 4; ++i) {
        s_.z[4 * to + i] = s_.z[4 * q + i];
        s_.zq[4 * to + i] = s_.zq[4 * q + i];
      }
      s_.live = (s_.live & ~(uint64_t{0xf} << (4 * to))) | uint64_t{m} << (4 * to);
    }
    ++to;
  }
  if (to < end) {  // the lanes past the new end hold no quad
    const int lanes = 4 * to;
    s_.live &= lanes == 64 ? ~uint64_t{0} : (uint64_t{1} << lanes) - 1;
  }
  return to;
}

void TileRasterizer::flush() {
  finish_pending();
  pending_first_ = 0;
  const int nq = s_.num_quads;
  if (nq == 0) return;
  PixelBatch b;
  b.num_quads = nq;
  b.inputs = s_.inputs.data();
  b.color = s_.color.data();
  b.depth = ps_.writes_depth ? s_.depth.data() : nullptr;
  b.live = s_.live;
  ps_.run(b, worker_);
  MergeBatch m;
  m.num_quads = nq;
  m.x = s_.quad_x;
  m.y = s_.quad_y;
  m.front = s_.quad_front;
  m.live = b.live & s_.live;  // a shader may only clear bits
  m.color = s_.color.data();
  m.z = ps_.writes_depth ? s_.depth.data() : s_.z;
  m.zq = ctx_.need_z ? s_.zq : nullptr;
  m.depth_tested = ctx_.om.early_depth && !ctx_.om.depth_write;
  m.early_tested = ctx_.om.early_depth;
  if (ctx_.shortcuts && s_.quad_triangle[0]->kind == PrimitiveKind::Triangle) {
    // Quads of one triangle are at distinct positions.
    const TriangleSetup* const t = s_.quad_triangle[0];
    int q = 1;
    while (q < nq && s_.quad_triangle[q] == t) ++q;
    m.distinct = q == nq;
  }
  s_.stats.quads_shaded += static_cast<uint64_t>(nq);
  if (ctx_.trace) {
    s_.stats.pixels_written += traced_merge(m, b.live);
  } else {
    s_.stats.pixels_written += merge_batch(ctx_.om, m);
  }
  s_.num_quads = 0;
  s_.live = 0;
}

// The trace's view of the batch, then the traced merge (trace.h).
uint64_t TileRasterizer::traced_merge(const MergeBatch& m, uint64_t shader_live) {
  BatchEvent e;
  e.num_quads = m.num_quads;
  e.quad_x = m.x;
  e.quad_y = m.y;
  e.quad_triangle = s_.quad_triangle;
  e.covered = s_.live;
  e.live = shader_live & s_.live;
  e.inputs = s_.inputs.data();
  e.num_inputs = ps_.inputs.size();
  e.color = m.color;
  e.depth = m.z;
  e.shader_depth = ps_.writes_depth;
  ctx_.trace->batch(e);
  return merge_batch_traced(ctx_.om, m, e, *ctx_.trace);
}

// A block is at most 8x8 pixels (cover's kBlock), so at most 4x4 quads. In a partial block the
// coverage masks of all its quads are computed first, with the edge values in registers, and
// only then emitted in the same order: emit is a call that may write anything through s_, so
// edge tests interleaved with it reloaded the triangle's edges and spilled the running values
// at every quad.
void TileRasterizer::block(int x0, int y0, int x1, int y1, bool full) {
  const TriangleSetup& t = *t_;
  const int qx0 = x0 & ~1, qy0 = y0 & ~1;
  if (full && s_.num_quads == 0 && ctx_.shortcuts && (x0 & 7) == 0 && (y0 & 7) == 0 &&
      x1 == x0 + 7 && y1 == y0 + 7) {
    emit_block(x0, y0);
    return;
  }
  if (full) {
    for (int qy = qy0; qy <= y1; qy += 2)
      for (int qx = qx0; qx <= x1; qx += 2) emit(qx, qy, rect_mask(qx, qy, x0, x1, y0, y1));
    return;
  }
  if ((x1 - x0 + 1) * (y1 - y0 + 1) > 16) {
    // A larger part of a block: every pixel's edge values at once (coverage.h); the same masks
    // as the quad-by-quad test below, which stays for the small parts of small triangles.
    uint8_t block_masks[16];
    const int bx = x0 & ~7, by = y0 & ~7;
    block_quad_masks(ctx_.om.isa, t, bx, by, x0, y0, x1, y1, block_masks);
    // Walked by bit, so the emit loop has no data-dependent branch; one byte compare (the
    // loop over the 16 masks was a tenth of the rasterizer's time on a dense mesh).
    unsigned nonzero = 0;
#if defined(__SSE2__)
    const __m128i masks = _mm_loadu_si128(reinterpret_cast<const __m128i*>(block_masks));
    nonzero =
        ~static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(masks, _mm_setzero_si128()))) &
        0xffffu;
#else
    for (int q = 0; q < 16; ++q) nonzero |= (block_masks[q] != 0 ? 1u : 0u) << q;
#endif
    for (; nonzero; nonzero &= nonzero - 1) {
      const int q = __builtin_ctz(nonzero);
      emit(bx + 2 * (q & 3), by + 2 * (q >> 2), block_masks[q]);
    }
    return;
  }
  const int64_t ex0 = t.edge_dx[0], ex1 = t.edge_dx[1], ex2 = t.edge_dx[2];
  const int64_t ey0 = t.edge_dy[0], ey1 = t.edge_dy[1], ey2 = t.edge_dy[2];
  const int64_t exy0 = ex0 + ey0, exy1 = ex1 + ey1, exy2 = ex2 + ey2;
  unsigned masks[16];
  int n = 0;
  for (int qy = qy0; qy <= y1; qy += 2) {
    int64_t e0 = t.edge_c[0] + ex0 * qx0 + ey0 * qy;
    int64_t e1 = t.edge_c[1] + ex1 * qx0 + ey1 * qy;
    int64_t e2 = t.edge_c[2] + ex2 * qx0 + ey2 * qy;
    for (int qx = qx0; qx <= x1; qx += 2) {
      const int64_t c0 = e0 | e1 | e2;
      const int64_t c1 = (e0 + ex0) | (e1 + ex1) | (e2 + ex2);
      const int64_t c2 = (e0 + ey0) | (e1 + ey1) | (e2 + ey2);
      const int64_t c3 = (e0 + exy0) | (e1 + exy1) | (e2 + exy2);
      const unsigned m =
          (c0 >= 0 ? 1u : 0u) | (c1 >= 0 ? 2u : 0u) | (c2 >= 0 ? 4u : 0u) | (c3 >= 0 ? 8u : 0u);
      masks[n++] = m & rect_mask(qx, qy, x0, x1, y0, y1);
      e0 += 2 * ex0, e1 += 2 * ex1, e2 += 2 * ex2;
    }
  }
  n = 0;
  for (int qy = qy0; qy <= y1; qy += 2) {
    for (int qx = qx0; qx <= x1; qx += 2) {
      const unsigned m = masks[n++];
      if (m) emit(qx, qy, m);
    }
  }
}

// A line inside [x0,x1]x[y0,y1]: one pixel per major coordinate; the two pixels of a pair of
// major coordinates share a quad when their minor pixels fall in the same quad row.
void TileRasterizer::line(int x0, int y0, int x1, int y1) {
  const TriangleSetup& t = *t_;
  const int lo = t.x_major ? x0 : y0, hi = t.x_major ? x1 : y1;
  const int mlo = t.x_major ? y0 : x0, mhi = t.x_major ? y1 : x1;
  for (int m = lo & ~1; m <= hi; m += 2) {
    int minor[2];
    bool lit[2];
    for (int k = 0; k < 2; ++k) {
      int mm = m + k;
      lit[k] = mm >= lo && mm <= hi;
      minor[k] = lit[k] ? static_cast<int>(line_minor(t, mm)) : 0;
      lit[k] = lit[k] && minor[k] >= mlo && minor[k] <= mhi;
    }
    // Lane of major offset k and minor pixel n: x-major (k, n & 1), y-major (n & 1, k).
    auto bit = [&](int k, int n) {
      return t.x_major ? 1u << (k + 2 * (n & 1)) : 1u << ((n & 1) + 2 * k);
    };
    auto quad = [&](int n, unsigned mask) {
      if (t.x_major) {
        emit(m, n & ~1, mask);
      } else {
        emit(n & ~1, m, mask);
      }
    };
    if (lit[0] && lit[1] && (minor[0] & ~1) == (minor[1] & ~1)) {
      quad(minor[0], bit(0, minor[0]) | bit(1, minor[1]));
      continue;
    }
    for (int k = 0; k < 2; ++k) {
      if (lit[k]) quad(minor[k], bit(k, minor[k]));
    }
  }
}

void TileRasterizer::triangle(const TriangleSetup& t, const TriangleBatch& batch,
                              const Rect& tile) {
  const int x0 = std::max(t.min_x, tile.left), x1 = std::min(t.max_x, tile.right - 1);
  const int y0 = std::max(t.min_y, tile.top), y1 = std::min(t.max_y, tile.bottom - 1);
  if (x0 > x1 || y0 > y1) return;
  begin_triangle(t, batch);
  // Large triangles only: the bound costs a few dozen operations and a scan of the region.
  constexpr int kMinTrivialPixels = 256;
  trivial_ = hiz_ && t.kind == PrimitiveKind::Triangle &&
                     (x1 - x0 + 1) * (y1 - y0 + 1) >= kMinTrivialPixels &&
                     trivially_passes(t, x0, y0, x1, y1)
                 ? &t
                 : nullptr;
  if (t.kind == PrimitiveKind::Point) {
    emit(x0 & ~1, y0 & ~1, 1u << ((x0 & 1) + 2 * (y0 & 1)));
  } else if (t.kind == PrimitiveKind::Line) {
    line(x0, y0, x1, y1);
  } else {
    cover(x0, y0, x1, y1);
  }
}

void TileRasterizer::cover(int x0, int y0, int x1, int y1) {
  const TriangleSetup& t = *t_;
  constexpr int kBlock = 8;
  for (int by = y0 & ~(kBlock - 1); by <= y1; by += kBlock) {
    const int by0 = std::max(by, y0), by1 = std::min(by + kBlock - 1, y1);
    for (int bx = x0 & ~(kBlock - 1); bx <= x1; bx += kBlock) {
      const int bx0 = std::max(bx, x0), bx1 = std::min(bx + kBlock - 1, x1);
      bool full = true, empty = false;
      for (int k = 0; k < 3 && !empty; ++k) {
        empty = edge_max(t, k, bx0, by0, bx1, by1) < 0;
        full = full && edge_min(t, k, bx0, by0, bx1, by1) >= 0;
      }
      if (!empty) block(bx0, by0, bx1, by1, full);
    }
  }
}

}  // namespace

namespace {

// Starts loading the tile's part of the targets: the rasterizer walks the tile in 8x8 blocks,
// rows of 32 bytes at the target's stride, which the hardware prefetcher does not follow, and
// waiting for each line on demand was most of the output merger's time.
void prefetch_tile(const TileContext& ctx, const Rect& rect) {
  const OutputMergerPlan& om = ctx.om;
  const RenderTarget& rt = *om.target;
  const int x0 = rect.left, x1 = std::min(rect.right, rt.width);
  const int y1 = std::min(rect.bottom, rt.height);
  if (x0 >= x1) return;
  const size_t bpp = om.unorm ? 4 : 16;
  const uint8_t* color = om.unorm
                             ? rt.unorm8.data()
                             : reinterpret_cast<const uint8_t*>(rt.floats.data());
  const DepthStencil* ds = om.depth_test || om.stencil ? om.depth_stencil : nullptr;
  for (int y = rect.top; y < y1; ++y) {
    const size_t row = static_cast<size_t>(y) * static_cast<size_t>(rt.width);
    const uint8_t* c = color + (row + static_cast<size_t>(x0)) * bpp;
    for (size_t b = 0; b < static_cast<size_t>(x1 - x0) * bpp; b += 64)
      __builtin_prefetch(c + b, 1, 3);
    if (ds && y < ds->height && x0 < ds->width) {
      const size_t drow =
          static_cast<size_t>(y) * static_cast<size_t>(ds->width) + static_cast<size_t>(x0);
      const int n = std::min(x1, ds->width) - x0;
      const uint8_t* d = reinterpret_cast<const uint8_t*>(ds->depth.data() + drow);
      for (size_t b = 0; b < static_cast<size_t>(n) * 4; b += 64) __builtin_prefetch(d + b, 1, 3);
      if (om.stencil) __builtin_prefetch(ds->stencil.data() + drow, 1, 3);
    }
  }
}

}  // namespace

bool rasterize_tile(const TileContext& ctx, int tile, unsigned worker, TileScratch* scratch,
                    bool prefetch) {
  TileRasterizer r(ctx, worker, scratch);
  const Rect rect = ctx.grid.tile_rect(tile);
  bool any = false;
  for (size_t c = 0; c < ctx.num_chunks && !any; ++c)
    any = !ctx.chunks[c].tiles[static_cast<size_t>(tile)].empty();
  if (!any) return false;
  if (prefetch) prefetch_tile(ctx, rect);
  for (size_t c = 0; c < ctx.num_chunks; ++c) {
    const BinnedChunk& chunk = ctx.chunks[c];
    for (const uint32_t i : chunk.tiles[static_cast<size_t>(tile)]) {
      r.triangle(chunk.batch.triangles[i], chunk.batch, rect);
    }
  }
  r.flush();
  // The buffer may have changed: the next draw of the tile pass scans it again.
  if (ctx.om.depth_write) scratch->depth_range.ds = nullptr;
  return true;
}

}  // namespace fxr::raster
