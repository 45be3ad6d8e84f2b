// The per-ISA kernels for runs of quads of several triangles (interpolate_mixed,
// quad_depths_mixed) against their scalar twins, which run each quad as a QuadRun of its own
// through interpolate_quads_scalar / quad_depths_scalar: random perspective triangles, each
// quad of the batch with its own triangle and inputs, identical bits on every build the CPU
// runs.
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

// Up to kBatchQuads random drawn triangles on a w x h viewport (perspective, depth bias).
std::vector<TriangleSetup> random_triangles(std::mt19937& rng, int w, int h, float min_z,
                                            float max_z) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto sym = [&] { return 2.0f * unit(rng) - 1.0f; };
  RasterState state;
  state.cull_mode = Cull::None;
  Viewport vp;
  vp.width = w;
  vp.height = h;
  vp.min_z = min_z;
  vp.max_z = max_z;
  const SetupParams params = make_setup_params(state, vp, Rect{0, 0, w, h}, false);
  std::vector<TriangleSetup> tris;
  const size_t want = 1 + rng() % kBatchQuads;
  while (tris.size() < want) {
    float pos[3][4];
    for (auto& p : pos) {
      const float pw = 0.1f + 4.0f * unit(rng);
      p[0] = 1.2f * sym() * pw, p[1] = 1.2f * sym() * pw, p[2] = (1.4f * unit(rng) - 0.2f) * pw;
      p[3] = pw;
    }
    const float* const pp[3] = {pos[0], pos[1], pos[2]};
    const uint32_t ref[3] = {0, 1, 2};
    TriangleSetup t;
    if (setup_triangle(params, pp, ref, 0, 0, &t) != SetupResult::Drawn) continue;
    t.depth_offset = rng() % 3 == 0 ? 0.01f * sym() : 0.0f;
    tris.push_back(t);
  }
  return tris;
}

TEST(RasterInterpolateMixed, KernelsEqualScalarTwinBitForBit) {
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto sym = [&] { return 2.0f * unit(rng) - 1.0f; };
  constexpr InputSource kSources[] = {
      InputSource::Varying, InputSource::Varying, InputSource::Flat,    InputSource::VPosX,
      InputSource::VPosY,   InputSource::VFace,   InputSource::Constant};
  int compared = 0, varyings = 0;
  for (int iter = 0; iter < 2000; ++iter) {
    const std::vector<TriangleSetup> tris = random_triangles(rng, 1024, 768, 0.0f, 1.0f);
    const size_t n = 1 + rng() % 12;
    std::vector<PixelInput> inputs(n);
    bool need_b = false;
    for (size_t i = 0; i < n; ++i) {
      inputs[i].source = kSources[rng() % std::size(kSources)];
      need_b = need_b || inputs[i].source == InputSource::Varying;
    }
    // Each triangle's a0, d1, d2 (constants do not vary).
    std::vector<float> params(tris.size() * 3 * n);
    for (size_t k = 0; k < tris.size(); ++k) {
      for (size_t i = 0; i < n; ++i) {
        const bool varies = inputs[i].source == InputSource::Varying;
        params[k * 3 * n + i] = 100.0f * sym();
        params[k * 3 * n + n + i] = varies ? 100.0f * sym() : 0.0f;
        params[k * 3 * n + 2 * n + i] = varies ? 100.0f * sym() : 0.0f;
      }
    }
    const TriangleSetup* quad_tri[kBatchQuads];
    const float* quad_params[kBatchQuads];
    int qx[kBatchQuads], qy[kBatchQuads];
    for (int q = 0; q < kBatchQuads; ++q) {  // near its triangle, sometimes far outside
      const size_t k = rng() % tris.size();
      quad_tri[q] = &tris[k];
      quad_params[q] = params.data() + k * 3 * n;
      const int spread = rng() % 4 == 0 ? 2000 : 64;
      qx[q] = (tris[k].min_x + static_cast<int>(rng() % spread) - spread / 4) & ~1;
      qy[q] = (tris[k].min_y + static_cast<int>(rng() % spread) - spread / 4) & ~1;
    }
    MixedRun run;
    run.triangle = quad_tri;
    run.params = quad_params;
    run.quad_x = qx;
    run.quad_y = qy;
    run.first = static_cast<int>(rng() % kBatchQuads);
    run.end = run.first + 1 + static_cast<int>(rng() % (kBatchQuads - run.first));
    run.inputs = inputs.data();
    run.num_inputs = n;
    run.need_barycentrics = need_b;
    std::vector<float> want(n * kBatchLanes, -7.0f);
    run.out = want.data();
    interpolate_mixed_scalar(run);
    for (interp::Isa isa : kIsas) {
      if (!interp::isa_supported(isa)) continue;
      std::vector<float> got(n * kBatchLanes, -7.0f);  // lanes outside the run stay untouched
      run.out = got.data();
      interpolate_mixed(isa, run);
      ASSERT_EQ(0, std::memcmp(want.data(), got.data(), want.size() * sizeof(float)))
          << "iteration " << iter << " isa " << interp::isa_name(isa);
      ++compared;
    }
    varyings += need_b ? 1 : 0;
  }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(varyings, 1000);
}

TEST(RasterInterpolateMixed, DepthKernelEqualsScalarTwinBitForBit) {
  std::mt19937 rng(1221);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  constexpr int kW = 37, kH = 29;
  int compared = 0;
  for (int iter = 0; iter < 2000; ++iter) {
    const DepthFormat format = iter % 2 ? DepthFormat::D32F : DepthFormat::D24S8;
    DepthStencil ds(kW, kH, format);
    const float min_z = iter % 5 == 0 ? 0.25f * unit(rng) : 0.0f;
    const float max_z = iter % 5 == 0 ? 1.0f - 0.25f * unit(rng) : 1.0f;
    const std::vector<TriangleSetup> tris = random_triangles(rng, kW, kH, min_z, max_z);
    OutputMergerPlan om;
    om.depth_stencil = &ds;
    om.depth_test = true;
    om.min_z = min_z;
    om.max_z = max_z;
    const TriangleSetup* quad_tri[kBatchQuads];
    int qx[kBatchQuads], qy[kBatchQuads];
    for (int q = 0; q < kBatchQuads; ++q) {
      quad_tri[q] = &tris[rng() % tris.size()];
      qx[q] = static_cast<int>(rng() % ((kW + 1) / 2)) * 2;
      qy[q] = static_cast<int>(rng() % ((kH + 1) / 2)) * 2;
    }
    MixedRun run;
    run.triangle = quad_tri;
    run.quad_x = qx;
    run.quad_y = qy;
    run.first = static_cast<int>(rng() % kBatchQuads);
    run.end = run.first + 1 + static_cast<int>(rng() % (kBatchQuads - run.first));
    alignas(64) float want_z[kBatchLanes];
    alignas(64) uint32_t want_zq[kBatchLanes];
    std::fill(std::begin(want_z), std::end(want_z), -7.0f);
    std::fill(std::begin(want_zq), std::end(want_zq), 7u);
    quad_depths_mixed_scalar(om, run, want_z, want_zq);
    for (interp::Isa isa : kIsas) {
      if (!interp::isa_supported(isa)) continue;
      alignas(64) float got_z[kBatchLanes];
      alignas(64) uint32_t got_zq[kBatchLanes];
      std::fill(std::begin(got_z), std::end(got_z), -7.0f);
      std::fill(std::begin(got_zq), std::end(got_zq), 7u);
      quad_depths_mixed(isa, om, run, got_z, got_zq);
      ASSERT_EQ(0, std::memcmp(want_z, got_z, sizeof(want_z)))
          << "iteration " << iter << " isa " << interp::isa_name(isa);
      ASSERT_EQ(0, std::memcmp(want_zq, got_zq, sizeof(want_zq)))
          << "iteration " << iter << " isa " << interp::isa_name(isa);
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
}

}  // namespace
}  // namespace fxr::raster
