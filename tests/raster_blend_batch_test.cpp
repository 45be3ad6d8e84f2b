// The batched output merger (blend_batch.cpp) against its scalar twin (merge_pixel through
// merge_batch_scalar): random states, colours, depths and batches whose quads repeat
// positions, identical bytes required.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "raster/output_merger.h"

namespace fxr::raster {
namespace {

constexpr Blend kFactors[] = {Blend::Zero,          Blend::One,          Blend::SrcColor,
                              Blend::InvSrcColor,   Blend::SrcAlpha,     Blend::InvSrcAlpha,
                              Blend::DestAlpha,     Blend::InvDestAlpha, Blend::DestColor,
                              Blend::InvDestColor,  Blend::SrcAlphaSat,  Blend::BlendFactor,
                              Blend::InvBlendFactor};
constexpr BlendOp kOps[] = {BlendOp::Add, BlendOp::Subtract, BlendOp::RevSubtract, BlendOp::Min,
                            BlendOp::Max};
constexpr Cmp kCmps[] = {Cmp::Never,   Cmp::Less,     Cmp::Equal,        Cmp::LessEqual,
                         Cmp::Greater, Cmp::NotEqual, Cmp::GreaterEqual, Cmp::Always};

constexpr interp::Isa kIsas[] = {interp::Isa::Generic, interp::Isa::Sse4, interp::Isa::Avx2,
                                 interp::Isa::Avx512};

template <typename T, size_t N>
T pick(std::mt19937& rng, const T (&list)[N]) {
  return list[std::uniform_int_distribution<size_t>(0, N - 1)(rng)];
}

struct Targets {
  RenderTarget rt;
  DepthStencil ds;
};

// Random states and batches on a width x height target. `full`: batches of kBatchQuads quads at
// distinct positions inside the target, mostly with every lane live (the kernel's full-batch
// build); otherwise 1..kBatchQuads quads at few positions, so that repeats are common.
// `block`: full batches that are 8x8 blocks as large triangles give them (is_block, whose rows
// the kernel reads and writes whole) at 8-aligned origins, some past the target's edge.
void check_random_batches(uint32_t seed, bool full, int width, int height, int iterations,
                          bool block = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto colour = [&] {  // mostly [0,1], sometimes out of range or NaN
    int k = std::uniform_int_distribution<int>(0, 19)(rng);
    if (k == 0) return std::numeric_limits<float>::quiet_NaN();
    if (k == 1) return -unit(rng);
    if (k == 2) return 1.0f + 3.0f * unit(rng);
    if (k == 3) return static_cast<float>(std::uniform_int_distribution<int>(0, 255)(rng)) / 255.0f;
    return unit(rng);
  };
  int batched_states = 0;
  for (int iter = 0; iter < iterations; ++iter) {
    const DepthFormat format = iter % 2 ? DepthFormat::D32F : DepthFormat::D24S8;
    Targets a{RenderTarget(width, height, ColorFormat::A8R8G8B8),
              DepthStencil(width, height, format)};
    for (auto& byte : a.rt.unorm8) byte = static_cast<uint8_t>(rng());
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        float z = unit(rng);
        a.ds.depth[static_cast<size_t>(y * width + x)] =
            format == DepthFormat::D32F ? std::bit_cast<uint32_t>(z) : quantize_depth(z, format);
      }
    }
    Targets b = a;

    OutputMergerPlan p;
    p.unorm = true;
    p.blend = rng() % 4 != 0;
    p.src = pick(rng, kFactors), p.dest = pick(rng, kFactors);
    p.src_alpha = pick(rng, kFactors), p.dest_alpha = pick(rng, kFactors);
    p.op = pick(rng, kOps), p.op_alpha = pick(rng, kOps);
    for (float& f : p.blend_factor) f = static_cast<float>(rng() % 256) / 255.0f;
    p.srgb_write = rng() % 4 == 0;
    p.write_mask = rng() % 3 == 0 ? static_cast<uint32_t>(rng() % 16) : 0xfu;
    if (rng() % 4 == 0) {  // "over" on every channel, which the kernel evaluates in one loop
      p.blend = true;
      p.src = p.src_alpha = Blend::SrcAlpha;
      p.dest = p.dest_alpha = Blend::InvSrcAlpha;
      p.op = p.op_alpha = BlendOp::Add;
      p.srgb_write = rng() % 4 == 0;
      p.write_mask = rng() % 4 == 0 ? static_cast<uint32_t>(rng() % 16) : 0xfu;
    }
    p.alpha_test = rng() % 3 == 0;
    p.alpha_func = pick(rng, kCmps);
    p.alpha_ref = static_cast<float>(rng() % 256) / 255.0f;
    p.depth_test = rng() % 2 == 0;
    p.depth_write = p.depth_test && rng() % 2 == 0;
    p.depth_func = pick(rng, kCmps);
    if (p.depth_test) p.depth_quad = depth_quad_function(p.depth_func, format);
    p.batched = true;

    MergeBatch batch;
    batch.num_quads = full ? kBatchQuads : std::uniform_int_distribution<int>(1, kBatchQuads)(rng);
    int xs[kBatchQuads], ys[kBatchQuads];
    bool front[kBatchQuads];
    alignas(64) float color[4 * kBatchLanes];
    alignas(64) float z[kBatchLanes];
    std::vector<int> positions;  // full: distinct quad positions inside the target
    if (full) {
      for (int p = 0; p < (width / 2) * (height / 2); ++p) positions.push_back(p);
      std::shuffle(positions.begin(), positions.end(), rng);
    }
    const int block_x = 8 * static_cast<int>(rng() % static_cast<unsigned>((width + 7) / 8));
    const int block_y = 8 * static_cast<int>(rng() % static_cast<unsigned>((height + 7) / 8));
    for (int q = 0; q < batch.num_quads; ++q) {  // few positions: repeats are common
      if (block) {
        xs[q] = block_x + 2 * (q & 3);
        ys[q] = block_y + 2 * (q >> 2);
      } else if (full) {
        xs[q] = 2 * (positions[static_cast<size_t>(q)] % (width / 2));
        ys[q] = 2 * (positions[static_cast<size_t>(q)] / (width / 2));
      } else {
        xs[q] = 2 * static_cast<int>(rng() % (width / 2));
        ys[q] = 2 * static_cast<int>(rng() % ((height + 1) / 2));
      }
      front[q] = rng() % 2 == 0;
    }
    for (float& c : color) c = colour();
    for (float& d : z) d = unit(rng) * 1.2f - 0.1f;  // some outside [0,1]: clamped
    uint64_t live = 0;
    for (int q = 0; q < batch.num_quads; ++q) {
      for (int i = 0; i < 4; ++i) {
        bool inside = xs[q] + (i & 1) < width && ys[q] + (i >> 1) < height;
        if (inside && (full ? rng() % 400 != 0 : rng() % 5 != 0))
          live |= uint64_t{1} << (4 * q + i);
      }
    }
    batch.x = xs, batch.y = ys, batch.front = front, batch.live = live;
    batch.color = color, batch.z = z;
    batch.distinct = full && iter % 3 != 0;  // the positions are distinct: may say so

    OutputMergerPlan pb = p;
    pb.target = &b.rt, pb.depth_stencil = &b.ds;
    const uint64_t written_scalar = merge_batch_scalar(pb, batch);
    for (interp::Isa isa : kIsas) {  // every build of the kernel this CPU runs
      if (!interp::isa_supported(isa)) continue;
      Targets fast = a;
      OutputMergerPlan pa = p;
      pa.isa = isa;
      pa.target = &fast.rt, pa.depth_stencil = &fast.ds;
      const uint64_t written_fast = merge_batch_blend(pa, batch);
      ASSERT_EQ(written_fast, written_scalar)
          << "iteration " << iter << " " << interp::isa_name(isa);
      ASSERT_EQ(fast.rt.unorm8, b.rt.unorm8)
          << "iteration " << iter << " " << interp::isa_name(isa);
      ASSERT_EQ(fast.ds.depth, b.ds.depth) << "iteration " << iter << " " << interp::isa_name(isa);
      ++batched_states;
    }
  }
  EXPECT_GE(batched_states, iterations);
}

TEST(OutputMergerBatched, EqualsMergePixelOnRandomStatesAndBatches) {
  check_random_batches(20261213, false, 10, 9, 4000);  // odd height: the last row has one line
}

TEST(OutputMergerBatched, FullBatchesEqualMergePixel) {
  check_random_batches(20261221, true, 16, 12, 3000);
  check_random_batches(7, true, 10, 8, 1000);  // every quad position of the target used
}

TEST(OutputMergerBatched, BlockBatchesEqualMergePixel) {
  check_random_batches(20261222, true, 16, 16, 2000, true);  // every block inside
  check_random_batches(11, true, 20, 12, 2000, true);        // some past the right or bottom edge
}

TEST(OutputMergerBatched, Unorm8ToFloatWithoutDivisionIsExact) {
  for (uint32_t v = 0; v < 256; ++v) {
    EXPECT_EQ(std::bit_cast<uint32_t>(unorm8_to_float_mul(v)),
              std::bit_cast<uint32_t>(unorm8_to_float(static_cast<uint8_t>(v))))
        << v;
  }
}

TEST(OutputMergerBatched, PlanChoosesTheBatchedPathOnlyWithoutStencilOnUnorm8) {
  RenderTarget rt(4, 4, ColorFormat::A8R8G8B8);
  RenderTarget rf(4, 4, ColorFormat::A32B32G32R32F);
  DepthStencil ds(4, 4, DepthFormat::D24S8);
  RasterState state;
  state.alpha_blend_enable = true;
  PixelShader ps;
  DrawCall call;
  call.state = &state;
  call.pixel_shader = &ps;
  call.target = &rt;
  call.depth_stencil = &ds;
  EXPECT_TRUE(make_output_merger_plan(call).batched);
  state.stencil_enable = true;
  EXPECT_FALSE(make_output_merger_plan(call).batched);
  state.stencil_enable = false;
  call.target = &rf;
  EXPECT_FALSE(make_output_merger_plan(call).batched);
  call.target = &rt;
  state.alpha_blend_enable = false;
  EXPECT_FALSE(make_output_merger_plan(call).batched);  // the direct path instead
  EXPECT_TRUE(make_output_merger_plan(call).direct);
}

}  // namespace
}  // namespace fxr::raster
