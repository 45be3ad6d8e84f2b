// Setup's early Empty for small solid triangles (SetupParams::empty_if_uncovered): a
// triangle inside a kEmptyTestBox (3x3) pixel box that covers none of its samples is Empty, one
// covering a sample is Drawn and covers it, and without the flag (point and wireframe fill) both
// are Drawn as before.
#include <gtest/gtest.h>

#include <random>

#include "raster/setup.h"

namespace fxr::raster {
namespace {

// A triangle given in 16.8 screen positions (the viewport is 64x64 at the origin, so clip x =
// sx / 32 - 1 and y = 1 - sy / 32 map exactly).
SetupResult setup_at(const SetupParams& p, const float xy[3][2], TriangleSetup* t) {
  float pos[3][4];
  for (int i = 0; i < 3; ++i) {
    pos[i][0] = xy[i][0] / 32.0f - 1.0f;
    pos[i][1] = 1.0f - xy[i][1] / 32.0f;
    pos[i][2] = 0.5f;
    pos[i][3] = 1.0f;
  }
  const float* const pp[3] = {pos[0], pos[1], pos[2]};
  const uint32_t ref[3] = {0, 1, 2};
  return setup_triangle(p, pp, ref, 0, 0, t);
}

SetupParams params(FillMode fill) {
  RasterState state;
  state.cull_mode = Cull::None;
  state.fill_mode = fill;
  Viewport vp;
  vp.width = 64;
  vp.height = 64;
  return make_setup_params(state, vp, Rect{0, 0, 64, 64}, false);
}

TEST(RasterSetupSmall, UncoveredSmallTriangleIsEmptyOnlyForSolidFill) {
  // A sliver below-left of the sample (10, 10) (x + y < 20 at every vertex) whose box is that
  // one sample: it covers nothing.
  const float between[3][2] = {{9.5f, 10.4f}, {10.4f, 9.5f}, {10.45f, 9.5f}};
  // Around the sample (10, 10).
  const float around[3][2] = {{9.6f, 9.6f}, {10.6f, 9.7f}, {9.8f, 10.7f}};
  TriangleSetup t;
  EXPECT_EQ(setup_at(params(FillMode::Solid), between, &t), SetupResult::Empty);
  EXPECT_EQ(setup_at(params(FillMode::Wireframe), between, &t), SetupResult::Drawn);
  EXPECT_EQ(setup_at(params(FillMode::Point), between, &t), SetupResult::Drawn);
  ASSERT_EQ(setup_at(params(FillMode::Solid), around, &t), SetupResult::Drawn);
  EXPECT_TRUE(covers(t, 10, 10));
}

// On random small triangles: Empty with the flag exactly when the flagless setup's triangle
// covers no sample of its box; otherwise the two setups are the same.
TEST(RasterSetupSmall, EmptyExactlyWhenNoSampleIsCovered) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const SetupParams solid = params(FillMode::Solid), plain = params(FillMode::Wireframe);
  int empty = 0, drawn = 0, wide = 0;
  for (int i = 0; i < 20000; ++i) {
    const float cx = 8 + 40 * u(rng), cy = 8 + 40 * u(rng), r = 0.2f + 1.6f * u(rng);
    float xy[3][2];
    for (auto& v : xy) v[0] = cx + r * (2 * u(rng) - 1), v[1] = cy + r * (2 * u(rng) - 1);
    TriangleSetup a, b;
    const SetupResult ra = setup_at(solid, xy, &a), rb = setup_at(plain, xy, &b);
    if (rb != SetupResult::Drawn) {
      EXPECT_EQ(ra, rb);
      continue;
    }
    bool any = false;
    for (int y = b.min_y; y <= b.max_y; ++y)
      for (int x = b.min_x; x <= b.max_x; ++x) any = any || covers(b, x, y);
    const bool small = b.max_x - b.min_x < kEmptyTestBox && b.max_y - b.min_y < kEmptyTestBox;
    wide += small && !any && (b.max_x - b.min_x == 2 || b.max_y - b.min_y == 2) ? 1 : 0;
    EXPECT_EQ(ra, small && !any ? SetupResult::Empty : SetupResult::Drawn) << i;
    if (ra == SetupResult::Drawn) {
      EXPECT_EQ(a.edge_c[0], b.edge_c[0]);
      EXPECT_EQ(a.min_x, b.min_x);
      EXPECT_EQ(a.l1x, b.l1x);
      ++drawn;
    } else {
      ++empty;
    }
  }
  EXPECT_GT(empty, 1000);
  EXPECT_GT(drawn, 1000);
  EXPECT_GT(wide, 100);  // uncovered triangles three pixels wide or high
}

}  // namespace
}  // namespace fxr::raster
