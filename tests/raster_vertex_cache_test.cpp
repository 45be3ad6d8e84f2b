// The front end with the per-vertex cache (outcodes and snapped positions computed once per
// vertex, as Pipeline::draw does) against the front end computing them per triangle (as the
// reference rasterizers do): the same triangles, field for field, on random indexed meshes
// with vertices behind the eye, past the guard band, beyond 16.8 and not finite.
#include <gtest/gtest.h>

#include <bit>
#include <limits>
#include <random>
#include <vector>

#include "raster/front_end.h"

namespace fxr::raster {
namespace {

void expect_same(const TriangleSetup& a, const TriangleSetup& b, size_t i) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.edge_dx[k], b.edge_dx[k]) << i;
    EXPECT_EQ(a.edge_dy[k], b.edge_dy[k]) << i;
    EXPECT_EQ(a.edge_c[k], b.edge_c[k]) << i;
    EXPECT_EQ(a.vertex[k], b.vertex[k]) << i;
  }
  EXPECT_EQ(a.min_x, b.min_x) << i;
  EXPECT_EQ(a.min_y, b.min_y) << i;
  EXPECT_EQ(a.max_x, b.max_x) << i;
  EXPECT_EQ(a.max_y, b.max_y) << i;
  EXPECT_EQ(a.x0, b.x0) << i;
  EXPECT_EQ(a.y0, b.y0) << i;
  const float fa[] = {a.l1x, a.l1y, a.l2x, a.l2y, a.p1x, a.p1y, a.p2x,         a.p2y,
                      a.qx,  a.qy,  a.q0,  a.z0,  a.dz1, a.dz2, a.depth_offset};
  const float fb[] = {b.l1x, b.l1y, b.l2x, b.l2y, b.p1x, b.p1y, b.p2x,         b.p2y,
                      b.qx,  b.qy,  b.q0,  b.z0,  b.dz1, b.dz2, b.depth_offset};
  for (size_t k = 0; k < std::size(fa); ++k)
    EXPECT_EQ(std::bit_cast<uint32_t>(fa[k]), std::bit_cast<uint32_t>(fb[k]))
        << i << " field " << k;
  EXPECT_EQ(a.flat_vertex, b.flat_vertex) << i;
  EXPECT_EQ(a.primitive, b.primitive) << i;
  EXPECT_EQ(a.front, b.front) << i;
}

TEST(RasterVertexCache, SameTrianglesAsPerTriangleFrontEnd) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int compared = 0, clipped = 0;
  for (int iter = 0; iter < 40; ++iter) {
    ShadedVertices sv;
    sv.num_varyings = 2;
    sv.count = 300;
    for (uint32_t v = 0; v < sv.count; ++v) {
      const int kind = static_cast<int>(rng() % 10);
      float w = kind == 0 ? -unit(rng) : 0.05f + 3.0f * unit(rng);  // some behind the eye
      float range = kind == 1 ? 1e5f : kind == 2 ? 1e9f : 1.3f;     // guard band, beyond 16.8
      sv.position.insert(sv.position.end(),
                         {range * (2 * unit(rng) - 1) * w, range * (2 * unit(rng) - 1) * w,
                          (1.2f * unit(rng) - 0.1f) * w, w});
      if (kind == 3 && rng() % 2) {  // a non-finite component: the triangles using it drop
        const float bad[] = {std::numeric_limits<float>::quiet_NaN(),
                             std::numeric_limits<float>::infinity()};
        sv.position[4 * v + rng() % 4] = bad[rng() % 2];
      }
      sv.varyings.insert(sv.varyings.end(), {unit(rng), unit(rng)});
    }
    std::vector<uint32_t> indices(3 * 500);
    for (uint32_t& i : indices) i = static_cast<uint32_t>(rng() % sv.count);
    RasterState state;
    state.cull_mode = iter % 3 == 0 ? Cull::None : Cull::CCW;
    state.depth_bias = iter % 4 == 0 ? 0.001f : 0.0f;
    state.slope_scale_depth_bias = iter % 4 == 0 ? 0.5f : 0.0f;
    RenderTarget rt(640, 480, ColorFormat::A8R8G8B8);
    PixelShader ps;
    DrawCall call;
    call.state = &state;
    call.viewport = Viewport{0, 0, 640, 480, 0.0f, 1.0f};
    call.topology = iter % 2 ? Topology::TriangleList : Topology::TriangleStrip;
    call.indices = indices.data();
    call.index_count = static_cast<uint32_t>(indices.size());
    call.vertices = &sv;
    call.pixel_shader = &ps;
    call.target = &rt;
    const Rect rect{0, 0, 640, 480};
    FrontEnd plain = make_front_end(call, rect, iter % 5 == 0);
    VertexCache cache;
    prepare_vertex_cache(call, &cache);
    cache_vertices(plain, 0, 120, &cache);  // in two ranges, as the pipeline's tasks do
    cache_vertices(plain, 120, sv.count, &cache);
    FrontEnd cached = plain;
    cached.vertex_cache = &cache;
    const uint32_t n = primitive_count(call.topology, call.index_count);
    TriangleBatch want, got;
    process_primitives(plain, 0, n, &want);
    process_primitives(cached, 0, n, &got);
    ASSERT_EQ(want.triangles.size(), got.triangles.size()) << iter;
    for (size_t i = 0; i < want.triangles.size(); ++i)
      expect_same(want.triangles[i], got.triangles[i], i);
    EXPECT_EQ(want.clipped_varyings, got.clipped_varyings);
    EXPECT_EQ(want.stats.triangles_in, got.stats.triangles_in);
    EXPECT_EQ(want.stats.triangles_drawn, got.stats.triangles_drawn);
    EXPECT_EQ(want.stats.triangles_culled, got.stats.triangles_culled);
    EXPECT_EQ(want.stats.triangles_clipped, got.stats.triangles_clipped);
    compared += static_cast<int>(want.triangles.size());
    clipped += static_cast<int>(want.stats.triangles_clipped);
  }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(clipped, 1000);
}

}  // namespace
}  // namespace fxr::raster
