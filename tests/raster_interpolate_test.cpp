// The per-ISA interpolation kernel (interpolate_isa.cpp) against its scalar twin
// (interpolate_quads_scalar): random triangles with perspective, random input sources and
// runs of quads anywhere in a batch, identical bits required on every build the CPU runs.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <iterator>
#include <random>
#include <vector>

#include "raster/interpolate.h"
#include "raster/setup.h"

namespace fxr::raster {
namespace {

constexpr interp::Isa kIsas[] = {interp::Isa::Generic, interp::Isa::Sse4, interp::Isa::Avx2,
                                 interp::Isa::Avx512};

TEST(RasterInterpolate, KernelsEqualScalarTwinBitForBit) {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto sym = [&] { return 2.0f * unit(rng) - 1.0f; };
  RasterState state;
  state.cull_mode = Cull::None;
  Viewport vp;
  vp.width = 1024;
  vp.height = 768;
  const SetupParams params = make_setup_params(state, vp, Rect{0, 0, 1024, 768}, false);
  constexpr InputSource kSources[] = {
      InputSource::Varying, InputSource::Varying, InputSource::Flat,    InputSource::VPosX,
      InputSource::VPosY,   InputSource::VFace,   InputSource::Constant};
  int compared = 0, varyings = 0, constant_w = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    float pos[3][4];
    const float common_w = 0.1f + 4.0f * unit(rng);  // every third triangle: a constant-w one
    for (auto& p : pos) {
      const float w = iter % 3 == 0 ? common_w : 0.1f + 4.0f * unit(rng);
      p[0] = 1.2f * sym() * w, p[1] = 1.2f * sym() * w, p[2] = unit(rng) * w, p[3] = w;
    }
    const float* const pp[3] = {pos[0], pos[1], pos[2]};
    const uint32_t ref[3] = {0, 1, 2};
    TriangleSetup t;
    if (setup_triangle(params, pp, ref, 0, 0, &t) != SetupResult::Drawn) continue;
    constant_w += t.qx == 0.0f && t.qy == 0.0f ? 1 : 0;  // the kernels' one-division path
    const size_t n = 1 + rng() % 12;
    std::vector<PixelInput> inputs(n);
    std::vector<float> a0(n), d1(n), d2(n);
    bool need_b = false;
    for (size_t i = 0; i < n; ++i) {
      inputs[i].source = kSources[rng() % std::size(kSources)];
      need_b = need_b || inputs[i].source == InputSource::Varying;
      a0[i] = 100.0f * sym();
      const bool varies = inputs[i].source == InputSource::Varying;
      d1[i] = varies ? 100.0f * sym() : 0.0f;
      d2[i] = varies ? 100.0f * sym() : 0.0f;
    }
    int qx[kBatchQuads], qy[kBatchQuads];
    for (int q = 0; q < kBatchQuads; ++q) {  // near the triangle, sometimes far outside (helpers)
      const int spread = rng() % 4 == 0 ? 2000 : 64;
      qx[q] = (t.min_x + static_cast<int>(rng() % spread) - spread / 4) & ~1;
      qy[q] = (t.min_y + static_cast<int>(rng() % spread) - spread / 4) & ~1;
    }
    QuadRun run;
    run.triangle = &t;
    run.quad_x = qx;
    run.quad_y = qy;
    run.first = static_cast<int>(rng() % kBatchQuads);
    run.end = run.first + 1 + static_cast<int>(rng() % (kBatchQuads - run.first));
    if (rng() % 4 == 0) run.first = 0, run.end = kBatchQuads;  // the kernels' full-batch build
    run.inputs = inputs.data();
    run.num_inputs = n;
    run.a0 = a0.data();
    run.d1 = d1.data();
    run.d2 = d2.data();
    run.need_barycentrics = need_b;
    std::vector<float> want(n * kBatchLanes, -7.0f);
    run.out = want.data();
    interpolate_quads_scalar(run);
    for (interp::Isa isa : kIsas) {
      if (!interp::isa_supported(isa)) continue;
      std::vector<float> got(n * kBatchLanes, -7.0f);  // lanes outside the run stay untouched
      run.out = got.data();
      interpolate_quads(isa, run);
      ASSERT_EQ(0, std::memcmp(want.data(), got.data(), want.size() * sizeof(float)))
          << "iteration " << iter << " isa " << interp::isa_name(isa);
      ++compared;
    }
    varyings += need_b ? 1 : 0;
  }
  EXPECT_GT(compared, 3000);  // most triangles are drawn, each compared on every build
  EXPECT_GT(varyings, 1000);
  EXPECT_GT(constant_w, 500);
}

// Depth of the lanes and the early depth test against their twins (stored_depth4 and
// depth_quad quad by quad): random triangles, both formats, every comparison, partial quads
// at the buffer's odd right and bottom edges.
TEST(RasterInterpolate, DepthKernelsEqualScalarTwinsBitForBit) {
  std::mt19937 rng(1214);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto sym = [&] { return 2.0f * unit(rng) - 1.0f; };
  constexpr int kW = 37, kH = 29;
  constexpr Cmp kCmps[] = {Cmp::Never,   Cmp::Less,     Cmp::Equal,        Cmp::LessEqual,
                           Cmp::Greater, Cmp::NotEqual, Cmp::GreaterEqual, Cmp::Always};
  RasterState state;
  state.cull_mode = Cull::None;
  state.depth_bias = 0.0f;
  Viewport vp;
  vp.width = kW;
  vp.height = kH;
  int compared = 0, rejected = 0, passed = 0, equal = 0;
  for (int iter = 0; iter < 2000; ++iter) {
    const DepthFormat format = iter % 2 ? DepthFormat::D32F : DepthFormat::D24S8;
    DepthStencil ds(kW, kH, format);
    for (uint32_t& d : ds.depth) {
      float z = unit(rng);
      d = format == DepthFormat::D32F ? std::bit_cast<uint32_t>(z) : quantize_depth(z, format);
    }
    vp.min_z = iter % 5 == 0 ? 0.25f * unit(rng) : 0.0f;
    vp.max_z = iter % 5 == 0 ? 1.0f - 0.25f * unit(rng) : 1.0f;
    const SetupParams params = make_setup_params(state, vp, Rect{0, 0, kW, kH}, false);
    float pos[3][4];
    for (auto& p : pos) {
      const float w = 0.2f + 3.0f * unit(rng);
      p[0] = 1.1f * sym() * w, p[1] = 1.1f * sym() * w, p[2] = (1.4f * unit(rng) - 0.2f) * w,
      p[3] = w;
    }
    const float* const pp[3] = {pos[0], pos[1], pos[2]};
    const uint32_t ref[3] = {0, 1, 2};
    TriangleSetup t;
    if (setup_triangle(params, pp, ref, 0, 0, &t) != SetupResult::Drawn) continue;
    t.depth_offset = iter % 3 == 0 ? 0.01f * sym() : 0.0f;
    OutputMergerPlan om;
    om.depth_stencil = &ds;
    om.depth_test = true;
    om.depth_func = kCmps[rng() % std::size(kCmps)];
    om.depth_quad = depth_quad_function(om.depth_func, format);
    om.min_z = params.min_z;
    om.max_z = params.max_z;
    int qx[kBatchQuads], qy[kBatchQuads];
    uint64_t live = 0;
    for (int q = 0; q < kBatchQuads; ++q) {
      qx[q] = static_cast<int>(rng() % ((kW + 1) / 2)) * 2;
      qy[q] = static_cast<int>(rng() % ((kH + 1) / 2)) * 2;
      unsigned m = rng() % 3 == 0 ? 0xfu : static_cast<unsigned>(rng() & 0xf);
      if (qx[q] + 1 >= kW) m &= 0x5u;  // lanes outside the buffer are never covered
      if (qy[q] + 1 >= kH) m &= 0x3u;
      live |= uint64_t{m} << (4 * q);
    }
    QuadRun run;
    run.triangle = &t;
    run.quad_x = qx;
    run.quad_y = qy;
    run.first = static_cast<int>(rng() % kBatchQuads);
    run.end = run.first + 1 + static_cast<int>(rng() % (kBatchQuads - run.first));
    if (rng() % 4 == 0) run.first = 0, run.end = kBatchQuads;  // the kernels' full-batch build
    float want_z[kBatchLanes] = {}, got_z[kBatchLanes] = {};
    uint32_t want_zq[kBatchLanes] = {}, got_zq[kBatchLanes] = {};
    quad_depths_scalar(om, run, want_z, want_zq);
    for (int l = 4 * run.first; l < 4 * run.end; ++l) {  // equal depths, for Equal, LessEqual...
      const int x = qx[l / 4] + (l & 1), y = qy[l / 4] + (l >> 1 & 1);
      if (x < kW && y < kH && rng() % 4 == 0)
        ds.depth[static_cast<size_t>(y * kW + x)] = want_zq[l];
    }
    uint64_t want_live = live;
    early_depth_test_scalar(om, qx, qy, run.first, run.end, want_zq, &want_live);
    rejected += std::popcount(live & ~want_live);
    for (int l = 4 * run.first; l < 4 * run.end; ++l) {
      const int x = qx[l / 4] + (l & 1), y = qy[l / 4] + (l >> 1 & 1);
      equal += (live >> l & 1) && ds.depth[static_cast<size_t>(y * kW + x)] == want_zq[l] ? 1 : 0;
    }
    passed += std::popcount(want_live);
    for (interp::Isa isa : kIsas) {
      if (!interp::isa_supported(isa)) continue;
      std::memset(got_z, 0, sizeof got_z);
      std::memset(got_zq, 0, sizeof got_zq);
      quad_depths(isa, om, run, got_z, got_zq);
      ASSERT_EQ(0, std::memcmp(want_z, got_z, sizeof got_z))
          << "iteration " << iter << " isa " << interp::isa_name(isa);
      ASSERT_EQ(0, std::memcmp(want_zq, got_zq, sizeof got_zq))
          << "iteration " << iter << " isa " << interp::isa_name(isa);
      uint64_t got_live = live;
      early_depth_test(isa, om, qx, qy, run.first, run.end, got_zq, &got_live);
      ASSERT_EQ(want_live, got_live) << "iteration " << iter << " isa " << interp::isa_name(isa);
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(rejected, 10000);  // both outcomes happen often
  EXPECT_GT(passed, 10000);
  EXPECT_GT(equal, 2000);
}

// The twin itself against the formula it implements, on one hand-made case: a screen-space
// (w = 1) triangle, where the barycentrics are affine and exact at the vertices.
TEST(RasterInterpolate, ScalarTwinGivesVertexValuesAtVertices) {
  RasterState state;
  state.cull_mode = Cull::None;
  Viewport vp;
  vp.width = 64;
  vp.height = 64;
  const SetupParams params = make_setup_params(state, vp, Rect{0, 0, 64, 64}, false);
  // Pixels (0,0), (32,0), (0,32) in clip space for a 64x64 viewport.
  float pos[3][4] = {
      {-1.0f, 1.0f, 0.5f, 1.0f}, {0.0f, 1.0f, 0.5f, 1.0f}, {-1.0f, 0.0f, 0.5f, 1.0f}};
  const float* const pp[3] = {pos[0], pos[1], pos[2]};
  const uint32_t ref[3] = {0, 1, 2};
  TriangleSetup t;
  ASSERT_EQ(setup_triangle(params, pp, ref, 0, 0, &t), SetupResult::Drawn);
  const PixelInput in[3] = {{InputSource::Varying, 0, 0.0f},
                            {InputSource::VPosX, 0, 0.0f},
                            {InputSource::VPosY, 0, 0.0f}};
  // Vertex values 10, 20, 30, ordered as setup reordered the vertices.
  float value[3];
  for (int k = 0; k < 3; ++k) value[k] = 10.0f * static_cast<float>(t.vertex[k] + 1);
  const float a0[3] = {value[0], 0, 0}, d1[3] = {value[1] - value[0], 0, 0},
              d2[3] = {value[2] - value[0], 0, 0};
  int qx[kBatchQuads] = {0, 32, 0}, qy[kBatchQuads] = {0, 0, 32};
  QuadRun run;
  run.triangle = &t;
  run.quad_x = qx;
  run.quad_y = qy;
  run.first = 0;
  run.end = 3;
  run.inputs = in;
  run.num_inputs = 3;
  run.a0 = a0;
  run.d1 = d1;
  run.d2 = d2;
  run.need_barycentrics = true;
  std::vector<float> out(3 * kBatchLanes, 0.0f);
  run.out = out.data();
  interpolate_quads_scalar(run);
  EXPECT_NEAR(out[0], 10.0f, 1e-4f);                  // lane 0 of quad 0: pixel (0, 0)
  EXPECT_NEAR(out[4], 20.0f, 1e-4f);                  // quad 1, pixel (32, 0)
  EXPECT_NEAR(out[8], 30.0f, 1e-4f);                  // quad 2, pixel (0, 32)
  EXPECT_NEAR(out[1], 10.0f + 10.0f / 32.0f, 1e-4f);  // (1, 0): one pixel towards vertex 1
  EXPECT_EQ(out[kBatchLanes + 5], 33.0f);             // VPOS x of quad 1's top-right lane
  EXPECT_EQ(out[2 * kBatchLanes + 10], 33.0f);        // VPOS y of quad 2's bottom-left lane
}

}  // namespace
}  // namespace fxr::raster
