#include "raster/tile.h"

#include <algorithm>

#include "raster/trace.h"

namespace fxr::raster {

void TileScratch::prepare(const PixelShader& ps) {
  const size_t n = ps.inputs.size();
  inputs.assign(n * kBatchLanes, 0.0f);
  color.assign(static_cast<size_t>(4 * std::max(ps.num_targets, 1)) * kBatchLanes, 0.0f);
  depth.assign(kBatchLanes, 0.0f);
  a0.assign(n, 0.0f);
  d1.assign(n, 0.0f);
  d2.assign(n, 0.0f);
  num_quads = 0;
  live = 0;
  stats = DrawStats{};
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
      : ctx_(ctx), ps_(*ctx.call->pixel_shader), worker_(worker), s_(*s) {}

  void triangle(const TriangleSetup& t, const TriangleBatch& batch, const Rect& tile);
  void flush();

 private:
  void begin_triangle(const TriangleSetup& t, const TriangleBatch& batch);
  void block(int x0, int y0, int x1, int y1, bool full);
  void line(int x0, int y0, int x1, int y1);
  void emit(int qx, int qy, unsigned mask);
  uint64_t traced_merge(const MergeBatch& m, uint64_t shader_live);

  const TileContext& ctx_;
  const PixelShader& ps_;
  unsigned worker_;
  TileScratch& s_;
  const TriangleSetup* t_ = nullptr;
};

void TileRasterizer::begin_triangle(const TriangleSetup& t, const TriangleBatch& batch) {
  t_ = &t;
  const DrawCall& call = *ctx_.call;
  const uint32_t nv = call.vertices->num_varyings;
  const float* v0 = vertex_varyings(call, batch, t.vertex[0]);
  const float* v1 = vertex_varyings(call, batch, t.vertex[1]);
  const float* v2 = vertex_varyings(call, batch, t.vertex[2]);
  const float* vf = vertex_varyings(call, batch, t.flat_vertex);
  for (size_t i = 0; i < ps_.inputs.size(); ++i) {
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
      case InputSource::VFace: a = t.front ? 1.0f : -1.0f; break;
      case InputSource::Constant: a = in.constant; break;
      case InputSource::VPosX:
      case InputSource::VPosY: break;
    }
    s_.a0[i] = a, s_.d1[i] = d1, s_.d2[i] = d2;
  }
}

void TileRasterizer::emit(int qx, int qy, unsigned mask) {
  const TriangleSetup& t = *t_;
  const int q = s_.num_quads;
  float dx[4], dy[4];
  for (int l = 0; l < 4; ++l) {
    dx[l] = static_cast<float>((qx + (l & 1)) * kSubpixelOne - t.x0);
    dy[l] = static_cast<float>((qy + (l >> 1)) * kSubpixelOne - t.y0);
  }
  if (ctx_.need_z) {
    float* z = s_.z + 4 * q;
    uint32_t* zq = s_.zq + 4 * q;
    for (int l = 0; l < 4; ++l) {
      float l1 = t.l1x * dx[l] + t.l1y * dy[l];
      float l2 = t.l2x * dx[l] + t.l2y * dy[l];
      z[l] = ((t.z0 + l1 * t.dz1) + l2 * t.dz2) + t.depth_offset;
    }
    stored_depth4(ctx_.om, z, zq);
    if (ctx_.om.early_depth) {
      DepthStencil& ds = *ctx_.om.depth_stencil;
      uint32_t* row0 = ds.depth.data() + static_cast<size_t>(qy) * static_cast<size_t>(ds.width) +
                       static_cast<size_t>(qx);
      uint32_t* const rows[2] = {row0, qy + 1 < ds.height ? row0 + ds.width : row0};  // row 1 unused then
      mask = ctx_.om.depth_quad(rows, zq, mask, false);
      if (mask == 0) return;
    }
  }
  float b1[4] = {}, b2[4] = {};
  if (ctx_.need_barycentrics) {
    for (int l = 0; l < 4; ++l) {
      float f1 = t.p1x * dx[l] + t.p1y * dy[l];
      float f2 = t.p2x * dx[l] + t.p2y * dy[l];
      float r = 1.0f / (t.q0 + (t.qx * dx[l] + t.qy * dy[l]));
      b1[l] = f1 * r;
      b2[l] = f2 * r;
    }
  }
  const size_t n = ps_.inputs.size();
  for (size_t i = 0; i < n; ++i) {
    float* out = s_.inputs.data() + i * kBatchLanes + 4 * q;
    switch (ps_.inputs[i].source) {
      case InputSource::VPosX:
        for (int l = 0; l < 4; ++l) out[l] = static_cast<float>(qx + (l & 1));
        break;
      case InputSource::VPosY:
        for (int l = 0; l < 4; ++l) out[l] = static_cast<float>(qy + (l >> 1));
        break;
      case InputSource::Varying: {
        const float a = s_.a0[i], d1 = s_.d1[i], d2 = s_.d2[i];
        for (int l = 0; l < 4; ++l) out[l] = (a + b1[l] * d1) + b2[l] * d2;
        break;
      }
      default:
        for (int l = 0; l < 4; ++l) out[l] = s_.a0[i];
        break;
    }
  }
  s_.quad_x[q] = qx;
  s_.quad_y[q] = qy;
  s_.quad_front[q] = t.front;
  s_.quad_triangle[q] = t_;
  s_.live |= uint64_t{mask} << (4 * q);
  if (++s_.num_quads == kBatchQuads) flush();
}

void TileRasterizer::flush() {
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

void TileRasterizer::block(int x0, int y0, int x1, int y1, bool full) {
  const TriangleSetup& t = *t_;
  const int qx0 = x0 & ~1, qy0 = y0 & ~1;
  for (int qy = qy0; qy <= y1; qy += 2) {
    if (full) {
      for (int qx = qx0; qx <= x1; qx += 2) emit(qx, qy, rect_mask(qx, qy, x0, x1, y0, y1));
      continue;
    }
    int64_t e[3];
    for (int k = 0; k < 3; ++k) e[k] = t.edge_c[k] + t.edge_dx[k] * qx0 + t.edge_dy[k] * qy;
    for (int qx = qx0; qx <= x1; qx += 2) {
      const int64_t* ex = t.edge_dx;
      const int64_t* ey = t.edge_dy;
      int64_t c0 = e[0] | e[1] | e[2];
      int64_t c1 = (e[0] + ex[0]) | (e[1] + ex[1]) | (e[2] + ex[2]);
      int64_t c2 = (e[0] + ey[0]) | (e[1] + ey[1]) | (e[2] + ey[2]);
      int64_t c3 = (e[0] + ex[0] + ey[0]) | (e[1] + ex[1] + ey[1]) | (e[2] + ex[2] + ey[2]);
      unsigned m = (c0 >= 0 ? 1u : 0u) | (c1 >= 0 ? 2u : 0u) | (c2 >= 0 ? 4u : 0u) | (c3 >= 0 ? 8u : 0u);
      m &= rect_mask(qx, qy, x0, x1, y0, y1);
      if (m) emit(qx, qy, m);
      for (int k = 0; k < 3; ++k) e[k] += 2 * ex[k];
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
    auto bit = [&](int k, int n) { return t.x_major ? 1u << (k + 2 * (n & 1)) : 1u << ((n & 1) + 2 * k); };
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

void TileRasterizer::triangle(const TriangleSetup& t, const TriangleBatch& batch, const Rect& tile) {
  const int x0 = std::max(t.min_x, tile.left), x1 = std::min(t.max_x, tile.right - 1);
  const int y0 = std::max(t.min_y, tile.top), y1 = std::min(t.max_y, tile.bottom - 1);
  if (x0 > x1 || y0 > y1) return;
  begin_triangle(t, batch);
  if (t.kind == PrimitiveKind::Point) {
    emit(x0 & ~1, y0 & ~1, 1u << ((x0 & 1) + 2 * (y0 & 1)));
    return;
  }
  if (t.kind == PrimitiveKind::Line) {
    line(x0, y0, x1, y1);
    return;
  }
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
  const size_t bpp = rt.format == ColorFormat::A8R8G8B8 ? 4 : 16;
  const uint8_t* color = rt.format == ColorFormat::A8R8G8B8
                             ? rt.unorm8.data()
                             : reinterpret_cast<const uint8_t*>(rt.floats.data());
  const DepthStencil* ds = om.depth_test || om.stencil ? om.depth_stencil : nullptr;
  for (int y = rect.top; y < y1; ++y) {
    const size_t row = static_cast<size_t>(y) * static_cast<size_t>(rt.width);
    const uint8_t* c = color + (row + static_cast<size_t>(x0)) * bpp;
    for (size_t b = 0; b < static_cast<size_t>(x1 - x0) * bpp; b += 64) __builtin_prefetch(c + b, 1, 3);
    if (ds && y < ds->height && x0 < ds->width) {
      const size_t drow = static_cast<size_t>(y) * static_cast<size_t>(ds->width) + static_cast<size_t>(x0);
      const int n = std::min(x1, ds->width) - x0;
      const uint8_t* d = reinterpret_cast<const uint8_t*>(ds->depth.data() + drow);
      for (size_t b = 0; b < static_cast<size_t>(n) * 4; b += 64) __builtin_prefetch(d + b, 1, 3);
      if (om.stencil) __builtin_prefetch(ds->stencil.data() + drow, 1, 3);
    }
  }
}

}  // namespace

void rasterize_tile(const TileContext& ctx, int tile, unsigned worker, TileScratch* scratch) {
  TileRasterizer r(ctx, worker, scratch);
  const Rect rect = ctx.grid.tile_rect(tile);
  bool any = false;
  for (size_t c = 0; c < ctx.num_chunks && !any; ++c) any = !ctx.chunks[c].tiles[static_cast<size_t>(tile)].empty();
  if (!any) return;
  prefetch_tile(ctx, rect);
  for (size_t c = 0; c < ctx.num_chunks; ++c) {
    const BinnedChunk& chunk = ctx.chunks[c];
    for (const TriangleSetup& t : chunk.tiles[static_cast<size_t>(tile)]) {
      r.triangle(t, chunk.batch, rect);
    }
  }
  r.flush();
}

}  // namespace fxr::raster
