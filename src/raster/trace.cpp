#include "raster/trace.h"

#include "raster/formats.h"

namespace fxr::raster {

StoredPixel read_stored_pixel(const OutputMergerPlan& plan, int x, int y) {
  StoredPixel s;
  plan.target->read(x, y, s.color);
  if (const DepthStencil* ds = plan.depth_stencil; ds && x < ds->width && y < ds->height) {
    const size_t i =
        static_cast<size_t>(y) * static_cast<size_t>(ds->width) + static_cast<size_t>(x);
    s.depth = ds->depth[i];
    s.stencil = ds->stencil[i];
  }
  return s;
}

namespace {

// The part of batch b made of quad q's lanes in `mask`: the same arrays, offset to the quad.
MergeBatch sub_batch(const MergeBatch& b, int q, unsigned mask) {
  MergeBatch s = b;
  s.num_quads = 1;
  s.x = b.x + q;
  s.y = b.y + q;
  s.front = b.front + q;
  s.live = mask;
  s.color = b.color + 4 * q;
  s.z = b.z + 4 * q;
  s.zq = b.zq ? b.zq + 4 * q : nullptr;
  return s;
}

}  // namespace

uint64_t merge_batch_traced(const OutputMergerPlan& plan, const MergeBatch& b,
                            const BatchEvent& event, PipelineTrace& trace) {
  const Rect f = trace.merge_filter();
  uint64_t written = 0;
  for (int q = 0; q < b.num_quads; ++q) {
    const unsigned live = static_cast<unsigned>(b.live >> (4 * q)) & 0xfu;
    if (!live) continue;
    unsigned traced = 0;
    for (int i = 0; i < 4; ++i) {
      const int x = b.x[q] + (i & 1), y = b.y[q] + (i >> 1);
      if ((live & (1u << i)) && x >= f.left && x < f.right && y >= f.top && y < f.bottom)
        traced |= 1u << i;
    }
    if (live & ~traced) written += merge_batch(plan, sub_batch(b, q, live & ~traced));
    for (int i = 0; i < 4; ++i) {
      if (!(traced & (1u << i))) continue;
      MergeEvent e;
      e.lane = 4 * q + i;
      e.x = b.x[q] + (i & 1);
      e.y = b.y[q] + (i >> 1);
      e.before = read_stored_pixel(plan, e.x, e.y);
      const uint64_t n = merge_batch(plan, sub_batch(b, q, 1u << i));
      e.after = read_stored_pixel(plan, e.x, e.y);
      e.written = n != 0;
      written += n;
      trace.merged(event, e);
    }
  }
  return written;
}

}  // namespace fxr::raster
