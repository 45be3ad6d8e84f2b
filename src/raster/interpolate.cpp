#include "raster/interpolate.h"

namespace fxr::raster {

void interpolate_quads(interp::Isa isa, const QuadRun& run) {
  switch (isa) {
    case interp::Isa::Scalar:
      interpolate_quads_scalar(run);
      return;
    case interp::Isa::Sse4:
      sse4::interpolate_quads(run);
      return;
    case interp::Isa::Avx2:
      avx2::interpolate_quads(run);
      return;
    case interp::Isa::Avx512:
      avx512::interpolate_quads(run);
      return;
    case interp::Isa::Generic:
      break;
  }
  generic::interpolate_quads(run);
}

void quad_depths(interp::Isa isa, const OutputMergerPlan& om, const QuadRun& run, float* z,
                 uint32_t* zq) {
  switch (isa) {
    case interp::Isa::Scalar:
      quad_depths_scalar(om, run, z, zq);
      return;
    case interp::Isa::Sse4:
      sse4::quad_depths(om, run, z, zq);
      return;
    case interp::Isa::Avx2:
      avx2::quad_depths(om, run, z, zq);
      return;
    case interp::Isa::Avx512:
      avx512::quad_depths(om, run, z, zq);
      return;
    case interp::Isa::Generic:
      break;
  }
  generic::quad_depths(om, run, z, zq);
}

void early_depth_test(interp::Isa isa, const OutputMergerPlan& om, const int* quad_x,
                      const int* quad_y, int first, int end, const uint32_t* zq, uint64_t* live) {
  switch (isa) {
    case interp::Isa::Scalar:
      early_depth_test_scalar(om, quad_x, quad_y, first, end, zq, live);
      return;
    case interp::Isa::Sse4:
      sse4::early_depth_test(om, quad_x, quad_y, first, end, zq, live);
      return;
    case interp::Isa::Avx2:
      avx2::early_depth_test(om, quad_x, quad_y, first, end, zq, live);
      return;
    case interp::Isa::Avx512:
      avx512::early_depth_test(om, quad_x, quad_y, first, end, zq, live);
      return;
    case interp::Isa::Generic:
      break;
  }
  generic::early_depth_test(om, quad_x, quad_y, first, end, zq, live);
}

void depth_key_range(interp::Isa isa, const DepthStencil& ds, int x0, int y0, int x1, int y1,
                     uint32_t* lo, uint32_t* hi) {
  switch (isa) {
    case interp::Isa::Scalar:
      depth_key_range_scalar(ds, x0, y0, x1, y1, lo, hi);
      return;
    case interp::Isa::Sse4:
      sse4::depth_key_range(ds, x0, y0, x1, y1, lo, hi);
      return;
    case interp::Isa::Avx2:
      avx2::depth_key_range(ds, x0, y0, x1, y1, lo, hi);
      return;
    case interp::Isa::Avx512:
      avx512::depth_key_range(ds, x0, y0, x1, y1, lo, hi);
      return;
    case interp::Isa::Generic:
      break;
  }
  generic::depth_key_range(ds, x0, y0, x1, y1, lo, hi);
}

void interpolate_mixed(interp::Isa isa, const MixedRun& run) {
  switch (isa) {
    case interp::Isa::Scalar:
      interpolate_mixed_scalar(run);
      return;
    case interp::Isa::Sse4:
      sse4::interpolate_mixed(run);
      return;
    case interp::Isa::Avx2:
      avx2::interpolate_mixed(run);
      return;
    case interp::Isa::Avx512:
      avx512::interpolate_mixed(run);
      return;
    case interp::Isa::Generic:
      break;
  }
  generic::interpolate_mixed(run);
}

void quad_depths_mixed(interp::Isa isa, const OutputMergerPlan& om, const MixedRun& run, float* z,
                       uint32_t* zq) {
  switch (isa) {
    case interp::Isa::Scalar:
      quad_depths_mixed_scalar(om, run, z, zq);
      return;
    case interp::Isa::Sse4:
      sse4::quad_depths_mixed(om, run, z, zq);
      return;
    case interp::Isa::Avx2:
      avx2::quad_depths_mixed(om, run, z, zq);
      return;
    case interp::Isa::Avx512:
      avx512::quad_depths_mixed(om, run, z, zq);
      return;
    case interp::Isa::Generic:
      break;
  }
  generic::quad_depths_mixed(om, run, z, zq);
}

namespace {

// Quad q of a mixed run as a run of its own.
QuadRun single_quad(const MixedRun& run, int q) {
  QuadRun r;
  r.triangle = run.triangle[q];
  r.quad_x = run.quad_x;
  r.quad_y = run.quad_y;
  r.first = q;
  r.end = q + 1;
  r.inputs = run.inputs;
  r.num_inputs = run.num_inputs;
  if (run.params) {  // the depth kernels are given no inputs
    r.a0 = run.params[q];
    r.d1 = run.params[q] + run.num_inputs;
    r.d2 = run.params[q] + 2 * run.num_inputs;
  }
  r.need_barycentrics = run.need_barycentrics;
  r.out = run.out;
  return r;
}

}  // namespace

void interpolate_mixed_scalar(const MixedRun& run) {
  for (int q = run.first; q < run.end; ++q) interpolate_quads_scalar(single_quad(run, q));
}

void quad_depths_mixed_scalar(const OutputMergerPlan& om, const MixedRun& run, float* z,
                              uint32_t* zq) {
  for (int q = run.first; q < run.end; ++q) quad_depths_scalar(om, single_quad(run, q), z, zq);
}

void quad_depths_scalar(const OutputMergerPlan& om, const QuadRun& run, float* z, uint32_t* zq) {
  const TriangleSetup& t = *run.triangle;
  for (int q = run.first; q < run.end; ++q) {
    const int qx = run.quad_x[q], qy = run.quad_y[q];
    for (int l = 0; l < 4; ++l) {
      float dx = static_cast<float>((qx + (l & 1)) * kSubpixelOne - t.x0);
      float dy = static_cast<float>((qy + (l >> 1)) * kSubpixelOne - t.y0);
      float l1 = t.l1x * dx + t.l1y * dy;
      float l2 = t.l2x * dx + t.l2y * dy;
      z[4 * q + l] = ((t.z0 + l1 * t.dz1) + l2 * t.dz2) + t.depth_offset;
    }
    stored_depth4(om, z + 4 * q, zq + 4 * q);
  }
}

void early_depth_test_scalar(const OutputMergerPlan& om, const int* quad_x, const int* quad_y,
                             int first, int end, const uint32_t* zq, uint64_t* live) {
  DepthStencil& ds = *om.depth_stencil;
  for (int q = first; q < end; ++q) {
    const unsigned mask = static_cast<unsigned>(*live >> (4 * q)) & 0xfu;
    if (mask == 0) continue;
    uint32_t* row0 = ds.depth.data() +
                     static_cast<size_t>(quad_y[q]) * static_cast<size_t>(ds.width) +
                     static_cast<size_t>(quad_x[q]);
    uint32_t* const rows[2] = {
        row0, quad_y[q] + 1 < ds.height ? row0 + ds.width : row0};  // row 1 unused then
    const unsigned pass = om.depth_quad(rows, zq + 4 * q, mask, false);
    *live &= ~(uint64_t{mask & ~pass} << (4 * q));
  }
}

void depth_key_range_scalar(const DepthStencil& ds, int x0, int y0, int x1, int y1, uint32_t* lo,
                            uint32_t* hi) {
  const bool d32f = ds.format == DepthFormat::D32F;
  uint32_t min_key = ~uint32_t{0}, max_key = 0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const uint32_t k = depth_order_key(
          ds.depth[static_cast<size_t>(y) * static_cast<size_t>(ds.width) + static_cast<size_t>(x)],
          d32f);
      min_key = k < min_key ? k : min_key;
      max_key = k > max_key ? k : max_key;
    }
  }
  *lo = min_key;
  *hi = max_key;
}

void interpolate_quads_scalar(const QuadRun& run) {
  const TriangleSetup& t = *run.triangle;
  for (int q = run.first; q < run.end; ++q) {
    const int qx = run.quad_x[q], qy = run.quad_y[q];
    float dx[4], dy[4];
    for (int l = 0; l < 4; ++l) {
      dx[l] = static_cast<float>((qx + (l & 1)) * kSubpixelOne - t.x0);
      dy[l] = static_cast<float>((qy + (l >> 1)) * kSubpixelOne - t.y0);
    }
    float b1[4] = {}, b2[4] = {};
    if (run.need_barycentrics) {
      for (int l = 0; l < 4; ++l) {
        float f1 = t.p1x * dx[l] + t.p1y * dy[l];
        float f2 = t.p2x * dx[l] + t.p2y * dy[l];
        float r = 1.0f / (t.q0 + (t.qx * dx[l] + t.qy * dy[l]));
        b1[l] = f1 * r;
        b2[l] = f2 * r;
      }
    }
    for (size_t i = 0; i < run.num_inputs; ++i) {
      float* out = run.out + i * kBatchLanes + 4 * q;
      switch (run.inputs[i].source) {
        case InputSource::VPosX:
          for (int l = 0; l < 4; ++l) out[l] = static_cast<float>(qx + (l & 1));
          break;
        case InputSource::VPosY:
          for (int l = 0; l < 4; ++l) out[l] = static_cast<float>(qy + (l >> 1));
          break;
        case InputSource::Varying: {
          const float a = run.a0[i], d1 = run.d1[i], d2 = run.d2[i];
          for (int l = 0; l < 4; ++l) out[l] = (a + b1[l] * d1) + b2[l] * d2;
          break;
        }
        default:
          for (int l = 0; l < 4; ++l) out[l] = run.a0[i];
          break;
      }
    }
  }
}

}  // namespace fxr::raster
