// interpolate_quads compiled once per ISA (CMake defines FXR_ISA to the namespace): the
// expressions of interpolate_quads_scalar (interpolate.cpp) evaluated lane by lane over the
// whole run in structure-of-arrays form, one loop per quantity, so each loop vectorizes.
#include <bit>
#include <cstdint>
#include <cstring>

#include "raster/formats.h"
#include "raster/interpolate.h"

#ifndef FXR_ISA
#error "interpolate_isa.cpp is compiled per ISA with FXR_ISA defined"
#endif

namespace fxr::raster::FXR_ISA {

namespace {

// Each kernel below is built twice from one body: for any run of quads [first, end), and for
// the whole batch (0, kBatchQuads), the common case of a triangle covering an 8x8 block, where
// every lane loop has a constant trip count (no remainder loops, no bound checks).
#define FXR_INLINE [[gnu::always_inline]] inline

// Pixel coordinates of the lanes of quads [first, end).
FXR_INLINE void lane_pixels(const QuadRun& run, int first, int end, int32_t* px, int32_t* py) {
  for (int q = first; q < end; ++q) {
    const int qx = run.quad_x[q], qy = run.quad_y[q];
    px[4 * q] = qx, px[4 * q + 1] = qx + 1, px[4 * q + 2] = qx, px[4 * q + 3] = qx + 1;
    py[4 * q] = qy, py[4 * q + 1] = qy, py[4 * q + 2] = qy + 1, py[4 * q + 3] = qy + 1;
  }
}

// Bits l of lanes [lo, hi) where pass(zq[l], stored[l]) (compared as the format stores them).
// The compares go to bytes (that loop vectorizes; accumulating bits directly does not), then
// eight bytes of 0/1 become eight bits with one multiply.
template <typename Pred>
FXR_INLINE uint64_t depth_pass_bits(const uint32_t* zq, const uint32_t* stored, int lo, int hi,
                                    bool d32f, Pred pass) {
  alignas(64) uint8_t ok[kBatchLanes] = {};
  if (d32f) {
    for (int l = lo; l < hi; ++l)
      ok[l] = pass(std::bit_cast<float>(zq[l]), std::bit_cast<float>(stored[l]));
  } else {
    for (int l = lo; l < hi; ++l) ok[l] = pass(zq[l], stored[l]);
  }
  uint64_t bits = 0;
  for (int c = lo & ~7; c < hi; c += 8) {
    uint64_t bytes;
    std::memcpy(&bytes, ok + c, 8);
    bits |= ((bytes * 0x0102040810204080ull) >> 56) << c;  // byte i (0 or 1) to bit i
  }
  return bits;
}

// zq[l] = stored_depth(z[l]) for lanes [lo, hi): stored_depth4's expressions.
FXR_INLINE void store_depths(const OutputMergerPlan& om, const float* z, uint32_t* zq, int lo, int hi) {
  const float min_z = om.min_z, max_z = om.max_z;
  if (om.depth_stencil->format == DepthFormat::D32F) {  // stored_depth4's expressions
    for (int l = lo; l < hi; ++l) {
      float c = z[l] > min_z ? z[l] : min_z;
      c = c < max_z ? c : max_z;
      zq[l] = std::bit_cast<uint32_t>(c);
    }
    return;
  }
  for (int l = lo; l < hi; ++l) {
    float c = z[l] > min_z ? z[l] : min_z;
    c = c < max_z ? c : max_z;
    c = c > 0.0f ? c : 0.0f;
    c = c < 1.0f ? c : 1.0f;
    double d = static_cast<double>(c) * static_cast<double>(kD24Max) + 0.5;
    zq[l] = static_cast<uint32_t>(static_cast<int32_t>(d));
  }
}

template <bool kFull>
FXR_INLINE void quad_depths_impl(const OutputMergerPlan& om, const QuadRun& run, float* z,
                                 uint32_t* zq) {
  const TriangleSetup& t = *run.triangle;
  const int first = kFull ? 0 : run.first, end = kFull ? kBatchQuads : run.end;
  const int lo = 4 * first, hi = 4 * end;
  alignas(64) int32_t px[kBatchLanes], py[kBatchLanes];
  lane_pixels(run, first, end, px, py);
  const int32_t x0 = t.x0, y0 = t.y0;
  const float l1x = t.l1x, l1y = t.l1y, l2x = t.l2x, l2y = t.l2y;
  const float z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2, offset = t.depth_offset;
  for (int l = lo; l < hi; ++l) {
    float dx = static_cast<float>(px[l] * kSubpixelOne - x0);
    float dy = static_cast<float>(py[l] * kSubpixelOne - y0);
    float l1 = l1x * dx + l1y * dy;
    float l2 = l2x * dx + l2y * dy;
    z[l] = ((z0 + l1 * dz1) + l2 * dz2) + offset;
  }
  store_depths(om, z, zq, lo, hi);
}

template <bool kFull>
FXR_INLINE void early_depth_test_impl(const OutputMergerPlan& om, const int* quad_x,
                                      const int* quad_y, int first, int end, const uint32_t* zq,
                                      uint64_t* live) {
  if constexpr (kFull) first = 0, end = kBatchQuads;
  const DepthStencil& ds = *om.depth_stencil;
  alignas(64) uint32_t stored[kBatchLanes];
  // The buffer's values of the live lanes (others 0, or whatever is stored when the quad lies
  // inside the buffer: a dead lane's result is masked off, and reading its two rows whole has
  // no branch per lane).
  for (int q = first; q < end; ++q) {
    const unsigned mask = static_cast<unsigned>(*live >> (4 * q)) & 0xfu;
    const uint32_t* row0 = ds.depth.data() +
                           static_cast<size_t>(quad_y[q]) * static_cast<size_t>(ds.width) +
                           static_cast<size_t>(quad_x[q]);
    if (quad_x[q] + 1 < ds.width && quad_y[q] + 1 < ds.height) {
      std::memcpy(stored + 4 * q, row0, 8);
      std::memcpy(stored + 4 * q + 2, row0 + ds.width, 8);
      continue;
    }
    for (int i = 0; i < 4; ++i) {
      stored[4 * q + i] = mask >> i & 1u ? row0[(i >> 1) * ds.width + (i & 1)] : 0u;
    }
  }
  const int lo = 4 * first, hi = 4 * end;
  const bool d32f = ds.format == DepthFormat::D32F;
  uint64_t pass = ~uint64_t{0};
  switch (om.depth_func) {
    case Cmp::Never:
      pass = 0;
      break;
    case Cmp::Less:
      pass = depth_pass_bits(zq, stored, lo, hi, d32f, [](auto a, auto b) { return a < b; });
      break;
    case Cmp::Equal:
      pass = depth_pass_bits(zq, stored, lo, hi, d32f, [](auto a, auto b) { return a == b; });
      break;
    case Cmp::LessEqual:
      pass = depth_pass_bits(zq, stored, lo, hi, d32f, [](auto a, auto b) { return a <= b; });
      break;
    case Cmp::Greater:
      pass = depth_pass_bits(zq, stored, lo, hi, d32f, [](auto a, auto b) { return a > b; });
      break;
    case Cmp::NotEqual:
      pass = depth_pass_bits(zq, stored, lo, hi, d32f, [](auto a, auto b) { return a != b; });
      break;
    case Cmp::GreaterEqual:
      pass = depth_pass_bits(zq, stored, lo, hi, d32f, [](auto a, auto b) { return a >= b; });
      break;
    case Cmp::Always:
      break;
  }
  const uint64_t run_bits = (hi - lo == 64 ? ~uint64_t{0} : ((uint64_t{1} << (hi - lo)) - 1)) << lo;
  *live &= pass | ~run_bits;
}

template <bool kFull>
FXR_INLINE void interpolate_quads_impl(const QuadRun& run) {
  const TriangleSetup& t = *run.triangle;
  const int first = kFull ? 0 : run.first, end = kFull ? kBatchQuads : run.end;
  const int lo = 4 * first, hi = 4 * end;
  alignas(64) int32_t px[kBatchLanes], py[kBatchLanes];
  alignas(64) float dx[kBatchLanes], dy[kBatchLanes], b1[kBatchLanes], b2[kBatchLanes];
  lane_pixels(run, first, end, px, py);
  for (size_t i = 0; i < run.num_inputs; ++i) {
    float* out = run.out + i * kBatchLanes;
    switch (run.inputs[i].source) {
      case InputSource::VPosX:
        for (int l = lo; l < hi; ++l) out[l] = static_cast<float>(px[l]);
        break;
      case InputSource::VPosY:
        for (int l = lo; l < hi; ++l) out[l] = static_cast<float>(py[l]);
        break;
      case InputSource::Varying:
        break;  // below, once the barycentrics are known
      default: {
        const float a = run.a0[i];
        for (int l = lo; l < hi; ++l) out[l] = a;
        break;
      }
    }
  }
  if (!run.need_barycentrics) return;
  const int32_t x0 = t.x0, y0 = t.y0;
  for (int l = lo; l < hi; ++l) {
    dx[l] = static_cast<float>(px[l] * kSubpixelOne - x0);
    dy[l] = static_cast<float>(py[l] * kSubpixelOne - y0);
  }
  const float p1x = t.p1x, p1y = t.p1y, p2x = t.p2x, p2y = t.p2y;
  const float q0 = t.q0, qx = t.qx, qy = t.qy;
  if (qx == 0.0f && qy == 0.0f && q0 != 0.0f) {
    // A triangle at constant w (a wall or layer facing the camera): qx dx + qy dy is a signed
    // zero for every lane (dx, dy are finite integers), and q0 plus a zero is q0 exactly when
    // q0 is not itself zero, so every lane's 1 / (...) is this one quotient: one division for
    // the run instead of one per lane, the same bits.
    const float r = 1.0f / q0;
    for (int l = lo; l < hi; ++l) {
      b1[l] = (p1x * dx[l] + p1y * dy[l]) * r;
      b2[l] = (p2x * dx[l] + p2y * dy[l]) * r;
    }
  } else {
    for (int l = lo; l < hi; ++l) {
      float f1 = p1x * dx[l] + p1y * dy[l];
      float f2 = p2x * dx[l] + p2y * dy[l];
      float r = 1.0f / (q0 + (qx * dx[l] + qy * dy[l]));
      b1[l] = f1 * r;
      b2[l] = f2 * r;
    }
  }
  for (size_t i = 0; i < run.num_inputs; ++i) {
    if (run.inputs[i].source != InputSource::Varying) continue;
    float* out = run.out + i * kBatchLanes;
    const float a = run.a0[i], d1 = run.d1[i], d2 = run.d2[i];
    for (int l = lo; l < hi; ++l) out[l] = (a + b1[l] * d1) + b2[l] * d2;
  }
}

}  // namespace

#undef FXR_INLINE

// The mixed runs (interpolate.h): quads of several triangles, each lane with its own quad's
// triangle and inputs.
// Quad by quad, its triangle's values held in registers over its four lanes: spreading them
// over lane arrays first took a dozen scalar stores per quad and field, and the vector loads
// that followed stalled on them.
void quad_depths_mixed(const OutputMergerPlan& om, const MixedRun& run, float* z, uint32_t* zq) {
  const int lo = 4 * run.first, hi = 4 * run.end;
  for (int q = run.first; q < run.end; ++q) {
    const TriangleSetup& t = *run.triangle[q];
    const int qx = run.quad_x[q], qy = run.quad_y[q];
    const float l1x = t.l1x, l1y = t.l1y, l2x = t.l2x, l2y = t.l2y;
    const float z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2, offset = t.depth_offset;
    for (int i = 0; i < 4; ++i) {
      const float dx = static_cast<float>((qx + (i & 1)) * kSubpixelOne - t.x0);
      const float dy = static_cast<float>((qy + (i >> 1)) * kSubpixelOne - t.y0);
      const float l1 = l1x * dx + l1y * dy;
      const float l2 = l2x * dx + l2y * dy;
      z[4 * q + i] = ((z0 + l1 * dz1) + l2 * dz2) + offset;
    }
  }
  store_depths(om, z, zq, lo, hi);
}

void interpolate_mixed(const MixedRun& run) {
  alignas(64) float b1[kBatchLanes], b2[kBatchLanes];
  for (size_t i = 0; i < run.num_inputs; ++i) {
    float* out = run.out + i * kBatchLanes;
    switch (run.inputs[i].source) {
      case InputSource::VPosX:
        for (int q = run.first; q < run.end; ++q) {
          for (int k = 0; k < 4; ++k) out[4 * q + k] = static_cast<float>(run.quad_x[q] + (k & 1));
        }
        break;
      case InputSource::VPosY:
        for (int q = run.first; q < run.end; ++q) {
          for (int k = 0; k < 4; ++k) out[4 * q + k] = static_cast<float>(run.quad_y[q] + (k >> 1));
        }
        break;
      case InputSource::Varying:
        break;  // below, once the barycentrics are known
      default:
        for (int q = run.first; q < run.end; ++q) {
          for (int k = 0; k < 4; ++k) out[4 * q + k] = run.params[q][i];
        }
        break;
    }
  }
  if (!run.need_barycentrics) return;
  // Quad by quad, as quad_depths_mixed: each quad's triangle in registers over its four lanes.
  for (int q = run.first; q < run.end; ++q) {
    const TriangleSetup& t = *run.triangle[q];
    const int x = run.quad_x[q], y = run.quad_y[q];
    const float p1x = t.p1x, p1y = t.p1y, p2x = t.p2x, p2y = t.p2y;
    const float q0 = t.q0, qx = t.qx, qy = t.qy;
    for (int k = 0; k < 4; ++k) {
      const float dx = static_cast<float>((x + (k & 1)) * kSubpixelOne - t.x0);
      const float dy = static_cast<float>((y + (k >> 1)) * kSubpixelOne - t.y0);
      const float f1 = p1x * dx + p1y * dy;
      const float f2 = p2x * dx + p2y * dy;
      const float r = 1.0f / (q0 + (qx * dx + qy * dy));
      b1[4 * q + k] = f1 * r;
      b2[4 * q + k] = f2 * r;
    }
  }
  const size_t n = run.num_inputs;
  for (size_t i = 0; i < n; ++i) {
    if (run.inputs[i].source != InputSource::Varying) continue;
    float* out = run.out + i * kBatchLanes;
    for (int q = run.first; q < run.end; ++q) {
      const float* p = run.params[q];
      const float a = p[i], d1 = p[n + i], d2 = p[2 * n + i];
      for (int k = 0; k < 4; ++k) out[4 * q + k] = (a + b1[4 * q + k] * d1) + b2[4 * q + k] * d2;
    }
  }
}


void quad_depths(const OutputMergerPlan& om, const QuadRun& run, float* z, uint32_t* zq) {
  if (run.first == 0 && run.end == kBatchQuads) {
    quad_depths_impl<true>(om, run, z, zq);
  } else {
    quad_depths_impl<false>(om, run, z, zq);
  }
}

void early_depth_test(const OutputMergerPlan& om, const int* quad_x, const int* quad_y, int first,
                      int end, const uint32_t* zq, uint64_t* live) {
  if (first == 0 && end == kBatchQuads) {
    early_depth_test_impl<true>(om, quad_x, quad_y, first, end, zq, live);
  } else {
    early_depth_test_impl<false>(om, quad_x, quad_y, first, end, zq, live);
  }
}

// Per-lane minima and maxima over each row (the loop vectorizes: integer min and max are exact
// and associative, so the order does not matter), then over the lanes.
void depth_key_range(const DepthStencil& ds, int x0, int y0, int x1, int y1, uint32_t* lo,
                     uint32_t* hi) {
  const bool d32f = ds.format == DepthFormat::D32F;
  constexpr int kW = 16;
  uint32_t mn[kW], mx[kW];
  for (int i = 0; i < kW; ++i) mn[i] = ~uint32_t{0}, mx[i] = 0;
  const int n = x1 - x0 + 1;
  for (int y = y0; y <= y1; ++y) {
    const uint32_t* row = ds.depth.data() + static_cast<size_t>(y) * static_cast<size_t>(ds.width) +
                          static_cast<size_t>(x0);
    int x = 0;
    for (; x + kW <= n; x += kW) {
      for (int i = 0; i < kW; ++i) {
        const uint32_t k = depth_order_key(row[x + i], d32f);
        mn[i] = k < mn[i] ? k : mn[i];
        mx[i] = k > mx[i] ? k : mx[i];
      }
    }
    for (; x < n; ++x) {
      const uint32_t k = depth_order_key(row[x], d32f);
      mn[0] = k < mn[0] ? k : mn[0];
      mx[0] = k > mx[0] ? k : mx[0];
    }
  }
  uint32_t min_key = mn[0], max_key = mx[0];
  for (int i = 1; i < kW; ++i) {
    min_key = mn[i] < min_key ? mn[i] : min_key;
    max_key = mx[i] > max_key ? mx[i] : max_key;
  }
  *lo = min_key;
  *hi = max_key;
}

void interpolate_quads(const QuadRun& run) {
  if (run.first == 0 && run.end == kBatchQuads) {
    interpolate_quads_impl<true>(run);
  } else {
    interpolate_quads_impl<false>(run);
  }
}

}  // namespace fxr::raster::FXR_ISA
