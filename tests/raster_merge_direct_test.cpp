// The output merger's direct path (merge_direct_isa.cpp) against its scalar twin (merge_pixel
// through merge_batch_scalar): random colours, depths and batches on every ISA, identical
// bytes required -- including batches that the early depth test already passed, where the
// direct path skips the late test unless a pixel is covered twice.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "raster/output_merger.h"

namespace fxr::raster {
namespace {

constexpr interp::Isa kIsas[] = {interp::Isa::Generic, interp::Isa::Sse4, interp::Isa::Avx2,
                                 interp::Isa::Avx512};
constexpr Cmp kCmps[] = {Cmp::Never,   Cmp::Less,     Cmp::Equal,        Cmp::LessEqual,
                         Cmp::Greater, Cmp::NotEqual, Cmp::GreaterEqual, Cmp::Always};
constexpr Cmp kMonotone[] = {Cmp::Less, Cmp::LessEqual, Cmp::Greater, Cmp::GreaterEqual};

struct Targets {
  RenderTarget rt;
  DepthStencil ds;
};

TEST(OutputMergerDirect, EqualsMergePixelOnRandomBatches) {
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto colour = [&] {  // mostly [0,1], sometimes out of range or NaN
    int k = std::uniform_int_distribution<int>(0, 19)(rng);
    if (k == 0) return std::numeric_limits<float>::quiet_NaN();
    if (k == 1) return -unit(rng);
    if (k == 2) return 1.0f + 3.0f * unit(rng);
    return unit(rng);
  };
  constexpr int kW = 12, kH = 9;  // odd height: the last quad row has one line
  int early_write_only = 0, early_covered_twice = 0, compared = 0, whole_blocks = 0;
  for (int iter = 0; iter < 6000; ++iter) {
    const DepthFormat format = iter % 2 ? DepthFormat::D32F : DepthFormat::D24S8;
    Targets a{RenderTarget(kW, kH, ColorFormat::A8R8G8B8), DepthStencil(kW, kH, format)};
    for (auto& byte : a.rt.unorm8) byte = static_cast<uint8_t>(rng());
    OutputMergerPlan p;
    p.unorm = true;
    p.write_mask = 0xf;
    p.direct = true;
    p.target = &a.rt;
    p.depth_stencil = &a.ds;
    for (uint32_t& d : a.ds.depth) d = stored_depth(p, unit(rng));
    // A third of the batches as the rasterizer gives them with early depth: a monotone
    // function, depth written, and only lanes that pass against the buffer before the batch.
    const bool early = iter % 3 == 0;
    p.depth_test = early || rng() % 3 != 0;
    p.depth_write = early || (p.depth_test && rng() % 2 == 0);
    p.depth_func = early ? kMonotone[rng() % 4] : kCmps[rng() % 8];
    if (p.depth_test) p.depth_quad = depth_quad_function(p.depth_func, format);

    MergeBatch batch;
    // A quarter of the batches are 8x8 blocks as large triangles give them (is_block, whose
    // rows the kernel writes whole), one of four origins of which only (0, 0) is inside.
    const bool block = iter % 4 == 1;
    batch.num_quads = block ? kBatchQuads : std::uniform_int_distribution<int>(1, kBatchQuads)(rng);
    int xs[kBatchQuads], ys[kBatchQuads];
    bool front[kBatchQuads] = {};
    alignas(64) float color[4 * kBatchLanes];
    alignas(64) float z[kBatchLanes];
    alignas(64) uint32_t zq[kBatchLanes];
    // Some batches spread over the target (positions rarely repeat), others crowd 2x2 quads.
    const int spread = rng() % 2 ? kW / 2 : 2;
    const int block_x = 8 * static_cast<int>(rng() % 2), block_y = 8 * static_cast<int>(rng() % 2);
    for (int q = 0; q < batch.num_quads; ++q) {
      xs[q] = block ? block_x + 2 * (q & 3)
                    : 2 * static_cast<int>(rng() % static_cast<unsigned>(spread));
      ys[q] = block ? block_y + 2 * (q >> 2) : 2 * static_cast<int>(rng() % ((kH + 1) / 2));
    }
    for (float& c : color) c = colour();
    for (int l = 0; l < kBatchLanes; ++l) {
      z[l] = block ? 0.1f + 0.8f * unit(rng) : unit(rng) * 1.2f - 0.1f;  // some outside [0,1]
      zq[l] = stored_depth(p, z[l]);
    }
    if (block && early) {  // every lane passes: the buffer at the far end of the function
      const bool less = p.depth_func == Cmp::Less || p.depth_func == Cmp::LessEqual;
      for (uint32_t& d : a.ds.depth) d = stored_depth(p, less ? 1.0f : 0.0f);
    }
    // Blocks have every lane covered but for one batch in four.
    const unsigned drop = block ? (iter % 16 == 1 ? 8u : 1u << 30) : 4u;
    uint64_t live = 0;
    for (int q = 0; q < batch.num_quads; ++q) {
      for (int i = 0; i < 4; ++i) {
        const int x = xs[q] + (i & 1), y = ys[q] + (i >> 1);
        bool on = x < kW && y < kH && rng() % drop != 0;
        if (on && early)
          on = depth_compare(p, zq[4 * q + i], a.ds.depth[static_cast<size_t>(y * kW + x)]);
        if (on) live |= uint64_t{1} << (4 * q + i);
      }
    }
    // Bits past the batch's quads mean nothing (merge_pixel's loop never reads them): some
    // batches carry stray ones, which no path may write or count.
    uint64_t stray = 0;
    if (batch.num_quads < kBatchQuads && iter % 7 == 3)
      stray = ~uint64_t{0} << (4 * batch.num_quads);
    batch.x = xs, batch.y = ys, batch.front = front, batch.live = live | stray;
    batch.color = color, batch.z = z, batch.zq = zq;
    batch.early_tested = early;
    bool distinct = true;  // no repeated position: every other such batch says so
    for (int q = 0; q < batch.num_quads; ++q)
      for (int k = 0; k < q; ++k) distinct = distinct && (xs[k] != xs[q] || ys[k] != ys[q]);
    batch.distinct = distinct && (iter / 3) % 2 == 0;
    if (early) {
      bool twice = false;
      for (int q = 0; q < batch.num_quads; ++q)
        for (int k = 0; k < q; ++k)
          twice = twice || (xs[k] == xs[q] && ys[k] == ys[q] &&
                            ((live >> (4 * k)) & (live >> (4 * q)) & 0xf));
      ++(twice ? early_covered_twice : early_write_only);
    }

    if (block && live == ~uint64_t{0} && block_x == 0 && block_y == 0) ++whole_blocks;
    Targets b = a;
    OutputMergerPlan pb = p;
    pb.target = &b.rt, pb.depth_stencil = &b.ds;
    const uint64_t written_scalar = merge_batch_scalar(pb, batch);
    for (interp::Isa isa : kIsas) {
      if (!interp::isa_supported(isa)) continue;
      Targets fast = a;
      OutputMergerPlan pa = p;
      pa.isa = isa;
      pa.target = &fast.rt, pa.depth_stencil = &fast.ds;
      const uint64_t written_fast = merge_batch_direct(pa, batch);
      ASSERT_EQ(written_fast, written_scalar)
          << "iteration " << iter << " " << interp::isa_name(isa);
      ASSERT_EQ(fast.rt.unorm8, b.rt.unorm8)
          << "iteration " << iter << " " << interp::isa_name(isa);
      ASSERT_EQ(fast.ds.depth, b.ds.depth) << "iteration " << iter << " " << interp::isa_name(isa);
      ++compared;
    }
  }
  // Both early-depth cases were drawn often enough to matter, and whole blocks inside.
  EXPECT_GE(whole_blocks, 200);
  EXPECT_GE(early_write_only, 300);
  EXPECT_GE(early_covered_twice, 300);
  EXPECT_GE(compared, 6000);
}

}  // namespace
}  // namespace fxr::raster
