// The output merger: alpha test, depth, stencil, blending, write mask, formats, scissor.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "raster/formats.h"
#include "raster/output_merger.h"
#include "raster_support.h"

namespace fxr::raster {
namespace {

using testing::Mesh;
using testing::Scene;

Mesh quad(float z, int w, int h) {  // full-target quad (two clockwise triangles)
  Mesh m;
  m.screen(0, 0, z, w, h), m.screen(w, 0, z, w, h), m.screen(0, h, z, w, h);
  m.screen(0, h, z, w, h), m.screen(w, 0, z, w, h), m.screen(w, h, z, w, h);
  return m;
}

PixelShader argb(uint32_t c) {  // D3DCOLOR constant
  auto ch = [c](int s) { return static_cast<float>((c >> s) & 0xff) / 255.0f; };
  return testing::constant_shader(ch(16), ch(8), ch(0), ch(24));
}

TEST(OutputMergerTargets, ClearAndReadBack) {  // corpus case 1, test_sanity
  Scene s(64, 48);
  float red[4] = {1, 0, 0, 1};
  s.rt.clear(red);
  EXPECT_EQ(s.pixel(1, 1), 0xff0000u);
  float c[4] = {0, 0xdd / 255.0f, 0xee / 255.0f, 1};
  s.rt.clear(c);
  EXPECT_EQ(s.pixel(63, 47), 0x00ddeeu);
  s.ds.clear(0.25f, 7);
  EXPECT_EQ(s.ds.depth[5], static_cast<uint32_t>(std::lround(0.25 * 16777215.0)));
  EXPECT_EQ(s.ds.stencil[5], 7);
}

TEST(OutputMergerFormats, Unorm8RoundsToNearestAndSaturates) {
  EXPECT_EQ(float_to_unorm8(0.5f), 128);
  EXPECT_EQ(float_to_unorm8(127.49f / 255.0f), 127);
  EXPECT_EQ(float_to_unorm8(-3.0f), 0);
  EXPECT_EQ(float_to_unorm8(7.0f), 255);
  EXPECT_EQ(float_to_unorm8(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(round_to_half(1.0f + 1.0f / 4096), 1.0f);          // below half an ulp (2^-11)
  EXPECT_EQ(round_to_half(1.0f + 3.0f / 2048), 1.0f + 2.0f / 1024);  // tie to even
  EXPECT_EQ(round_to_half(65519.0f), 65504.0f);
  EXPECT_TRUE(std::isinf(round_to_half(65520.0f)));
  EXPECT_EQ(round_to_half(3.0f * 0x1p-25f), 0x1p-23f);  // half subnormals: multiples of 2^-24
  EXPECT_TRUE(std::isnan(round_to_half(std::numeric_limits<float>::quiet_NaN())));
}

TEST(OutputMergerFormats, FloatTargetsAreUnclampedAndHalfRounded) {
  for (ColorFormat f : {ColorFormat::A32B32G32R32F, ColorFormat::A16B16G16R16F}) {
    Scene s(8, 8, f);
    Pipeline p(testing::config());
    s.draw(p, quad(0.5f, 8, 8), testing::constant_shader(2.5f, -1.0f, 1.0f / 3.0f, 1000.1f));
    float c[4];
    s.rt.read(3, 3, c);
    EXPECT_EQ(c[0], 2.5f);
    EXPECT_EQ(c[1], -1.0f);
    EXPECT_EQ(c[2], f == ColorFormat::A16B16G16R16F ? round_to_half(1.0f / 3.0f) : 1.0f / 3.0f);
    EXPECT_EQ(c[3], f == ColorFormat::A16B16G16R16F ? 1000.0f : 1000.1f);
  }
}

TEST(OutputMergerAlphaTest, AllFunctionsAgainstRefOver255) {  // corpus case 7, alphatest_test
  const Cmp funcs[] = {Cmp::Never, Cmp::Less, Cmp::Equal, Cmp::LessEqual,
                       Cmp::Greater, Cmp::NotEqual, Cmp::GreaterEqual, Cmp::Always};
  // Expected green for ALPHAREF 0x90 (alpha < ref), 0x80 (equal), 0x70 (alpha > ref).
  const bool green[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const uint32_t refs[3] = {0x90, 0x80, 0x70};
  Pipeline p(testing::config());
  PixelShader ps = argb(0x8000ff00);
  for (int f = 0; f < 8; ++f) {
    for (int r = 0; r < 3; ++r) {
      Scene s(64, 48);
      float red[4] = {1, 0, 0, 0};
      s.rt.clear(red);
      s.state.alpha_test_enable = true;
      s.state.alpha_func = funcs[f];
      s.state.alpha_ref = refs[r];
      s.draw(p, quad(0.1f, 64, 48), ps);
      EXPECT_EQ(s.pixel(32, 24), green[f][r] ? 0x00ff00u : 0xff0000u) << f << " " << r;
    }
  }
}

TEST(OutputMergerDepth, ZWriteEnableDoesNothingWithoutZEnable) {  // corpus case 9
  Scene s(64, 48);
  float blue[4] = {0, 0, 1, 1};
  s.rt.clear(blue);
  Pipeline p(testing::config());
  s.state.z_enable = false;
  s.draw(p, quad(0.1f, 64, 48), argb(0xffff0000));
  s.state.z_enable = true;
  s.draw(p, quad(0.9f, 64, 48), argb(0xff00ff00));
  EXPECT_EQ(s.pixel(32, 24), 0x00ff00u);
}

TEST(OutputMergerDepth, AllFunctionsAndWriteMask) {
  const Cmp funcs[] = {Cmp::Never, Cmp::Less, Cmp::Equal, Cmp::LessEqual,
                       Cmp::Greater, Cmp::NotEqual, Cmp::GreaterEqual, Cmp::Always};
  const float zs[3] = {0.25f, 0.5f, 0.75f};  // against a stored 0.5
  Pipeline p(testing::config());
  for (int f = 0; f < 8; ++f) {
    for (float z : zs) {
      for (bool write : {false, true}) {
        Scene s(8, 8);
        s.ds.clear(0.5f, 0);
        s.state.z_func = funcs[f];
        s.state.z_write_enable = write;
        s.draw(p, quad(z, 8, 8), testing::constant_shader(1, 1, 1, 1));
        bool pass = compare(funcs[f], z, 0.5f);
        EXPECT_EQ(s.pixel(4, 4), pass ? 0xffffffu : 0u) << f << " " << z;
        EXPECT_EQ(s.ds.depth[4 * 8 + 4], quantize_depth(pass && write ? z : 0.5f, DepthFormat::D24S8));
      }
    }
  }
}

TEST(OutputMergerDepth, BiasSlopeClampAndD32F) {
  Pipeline p(testing::config());
  Scene s(64, 64, ColorFormat::A8R8G8B8, DepthFormat::D32F);
  s.state.depth_bias = 0.125f;
  s.draw(p, quad(0.5f, 64, 64), testing::constant_shader(1, 1, 1, 1));
  EXPECT_EQ(s.ds.read_depth(10, 10), 0.625f);
  s.ds.clear(1.0f, 0);
  s.state.depth_bias = 0.75f;  // clamped to MaxZ
  s.draw(p, quad(0.5f, 64, 64), testing::constant_shader(1, 1, 1, 1));
  EXPECT_EQ(s.ds.read_depth(10, 10), 1.0f);
  // Slope: z goes 0 -> 0.64 across 64 pixels, so max |dz/dx| = 0.01 per pixel.
  s.ds.clear(1.0f, 0);
  s.state.depth_bias = 0.0f;
  s.state.slope_scale_depth_bias = 2.0f;
  s.state.cull_mode = Cull::None;
  Mesh m;
  m.screen(0, 0, 0, 64, 64), m.screen(64, 0, 0.64f, 64, 64), m.screen(0, 64, 0, 64, 64);
  s.draw(p, m, testing::constant_shader(1, 1, 1, 1));
  EXPECT_NEAR(s.ds.read_depth(10, 10), 0.1f + 0.02f, 1e-6f);
}

TEST(OutputMergerStencil, OpsMasksAndTwoSided) {
  struct Case {
    StencilOp op;
    uint8_t before, after;
  };
  const Case cases[] = {{StencilOp::Keep, 5, 5},      {StencilOp::Zero, 5, 0},
                        {StencilOp::Replace, 5, 0x3c}, {StencilOp::IncrSat, 255, 255},
                        {StencilOp::IncrSat, 5, 6},    {StencilOp::DecrSat, 0, 0},
                        {StencilOp::DecrSat, 5, 4},    {StencilOp::Invert, 5, 0xfa},
                        {StencilOp::Incr, 255, 0},     {StencilOp::Decr, 0, 255}};
  Pipeline p(testing::config());
  for (const Case& c : cases) {
    Scene s(8, 8);
    s.ds.clear(0.5f, c.before);
    s.state.stencil_enable = true;
    s.state.stencil_ref = 0x3c;
    s.state.stencil_cw.pass = c.op;
    s.draw(p, quad(0.25f, 8, 8), testing::constant_shader(1, 1, 1, 1));
    EXPECT_EQ(s.ds.stencil[9], c.after) << static_cast<int>(c.op);
  }
  // fail / zfail / pass selection, comparison masks and write mask.
  Scene s(8, 8);
  s.ds.clear(0.5f, 0x12);
  s.state.stencil_enable = true;
  s.state.stencil_ref = 0x22;
  s.state.stencil_mask = 0x0f;  // (0x22 & 0xf) = 2 == (0x12 & 0xf) = 2
  s.state.stencil_cw = StencilFace{StencilOp::Replace, StencilOp::Incr, StencilOp::Invert, Cmp::Equal};
  s.state.stencil_write_mask = 0xf0;
  s.draw(p, quad(0.75f, 8, 8), testing::constant_shader(1, 1, 1, 1));  // depth fails: zfail
  EXPECT_EQ(s.ds.stencil[0], 0x12);  // 0x13 masked to the high nibble: unchanged
  EXPECT_EQ(s.pixel(0, 0), 0u);
  s.draw(p, quad(0.25f, 8, 8), testing::constant_shader(1, 1, 1, 1));  // passes: invert
  EXPECT_EQ(s.ds.stencil[0], 0xe2);
  EXPECT_EQ(s.pixel(0, 0), 0xffffffu);
  s.state.stencil_ref = 0x23;  // now fails: replace, colour and depth untouched
  s.state.stencil_write_mask = 0xff;
  s.ds.clear(1.0f, 0x12);
  float black[4] = {0, 0, 0, 0};
  s.rt.clear(black);
  s.draw(p, quad(0.25f, 8, 8), testing::constant_shader(1, 1, 1, 1));
  EXPECT_EQ(s.ds.stencil[0], 0x23);
  EXPECT_EQ(s.pixel(0, 0), 0u);
  EXPECT_EQ(s.ds.read_depth(0, 0), 1.0f);

  // Two-sided (stencil_cull_test): CCW triangles use the CCW_* state.
  Scene t(8, 8);
  t.state.cull_mode = Cull::None;
  t.state.stencil_enable = true;
  t.state.two_sided_stencil = true;
  t.state.stencil_cw.pass = StencilOp::Incr;
  t.state.stencil_ccw.pass = StencilOp::Decr;
  Mesh m;  // a clockwise triangle in the top-left, a counter-clockwise one bottom-right
  m.screen(0, 0, 0.5f, 8, 8), m.screen(4, 0, 0.5f, 8, 8), m.screen(0, 4, 0.5f, 8, 8);
  m.screen(8, 8, 0.5f, 8, 8), m.screen(8, 4, 0.5f, 8, 8), m.screen(4, 8, 0.5f, 8, 8);
  t.draw(p, m, testing::constant_shader(1, 1, 1, 1));
  EXPECT_EQ(t.ds.stencil[0], 1);
  EXPECT_EQ(t.ds.stencil[7 * 8 + 7], 255);
  t.state.two_sided_stencil = false;  // one-sided: both use the CW state
  t.draw(p, m, testing::constant_shader(1, 1, 1, 1));
  EXPECT_EQ(t.ds.stencil[0], 2);
  EXPECT_EQ(t.ds.stencil[7 * 8 + 7], 0);
}

TEST(OutputMergerBlend, EveryFactorAndOp) {
  const float src[4] = {0.8f, 0.4f, 0.2f, 0.6f};
  const float dst[4] = {0.2f, 0.4f, 0.6f, 0.3f};
  const float bf[4] = {0x40 / 255.0f, 0x80 / 255.0f, 0xc0 / 255.0f, 0x20 / 255.0f};
  auto factor = [&](Blend b, int c) -> float {
    switch (b) {
      case Blend::Zero: return 0;
      case Blend::One: return 1;
      case Blend::SrcColor: return src[c];
      case Blend::InvSrcColor: return 1 - src[c];
      case Blend::SrcAlpha: return src[3];
      case Blend::InvSrcAlpha: return 1 - src[3];
      case Blend::DestAlpha: return dst[3];
      case Blend::InvDestAlpha: return 1 - dst[3];
      case Blend::DestColor: return dst[c];
      case Blend::InvDestColor: return 1 - dst[c];
      case Blend::SrcAlphaSat: return c == 3 ? 1 : std::fmin(src[3], 1 - dst[3]);
      case Blend::BlendFactor: return bf[c];
      case Blend::InvBlendFactor: return 1 - bf[c];
      default: return -1;
    }
  };
  Pipeline p(testing::config());
  PixelShader ps = testing::constant_shader(src[0], src[1], src[2], src[3]);
  for (int sb = 1; sb <= 15; ++sb) {
    for (int db = 1; db <= 15; ++db) {
      for (int op = 1; op <= 5; ++op) {
        Scene s(4, 4, ColorFormat::A32B32G32R32F);
        s.rt.clear(dst);
        s.state.alpha_blend_enable = true;
        s.state.src_blend = static_cast<Blend>(sb);
        s.state.dest_blend = static_cast<Blend>(db);
        s.state.blend_op = static_cast<BlendOp>(op);
        s.state.blend_factor = 0x204080c0;
        s.draw(p, quad(0.5f, 4, 4), ps);
        Blend fsb = static_cast<Blend>(sb), fdb = static_cast<Blend>(db);
        if (fsb == Blend::BothSrcAlpha) fsb = Blend::SrcAlpha, fdb = Blend::InvSrcAlpha;
        if (fsb == Blend::BothInvSrcAlpha) fsb = Blend::InvSrcAlpha, fdb = Blend::SrcAlpha;
        float got[4];
        s.rt.read(1, 1, got);
        for (int c = 0; c < 4; ++c) {
          float fs = factor(fsb, c), fd = factor(fdb, c);
          if (fd < 0 || fs < 0) continue;  // BOTH* as dest blend is not a factor
          float a = src[c] * fs, b = dst[c] * fd, want = 0;
          switch (static_cast<BlendOp>(op)) {
            case BlendOp::Add: want = a + b; break;
            case BlendOp::Subtract: want = a - b; break;
            case BlendOp::RevSubtract: want = b - a; break;
            case BlendOp::Min: want = std::fmin(src[c], dst[c]); break;
            case BlendOp::Max: want = std::fmax(src[c], dst[c]); break;
          }
          EXPECT_FLOAT_EQ(got[c], want) << sb << " " << db << " " << op << " channel " << c;
        }
      }
    }
  }
}

TEST(OutputMergerBlend, SeparateAlphaAndWriteMask) {
  Scene s(4, 4, ColorFormat::A32B32G32R32F);
  float dst[4] = {0.5f, 0.5f, 0.5f, 0.5f};
  s.rt.clear(dst);
  s.state.alpha_blend_enable = true;
  s.state.src_blend = Blend::One;
  s.state.dest_blend = Blend::One;
  s.state.separate_alpha_blend_enable = true;
  s.state.src_blend_alpha = Blend::Zero;
  s.state.dest_blend_alpha = Blend::Zero;
  s.state.color_write_enable = 0x1 | 0x4 | 0x8;  // not green
  Pipeline p(testing::config());
  s.draw(p, quad(0.5f, 4, 4), testing::constant_shader(0.25f, 0.25f, 0.25f, 0.25f));
  float got[4];
  s.rt.read(2, 2, got);
  EXPECT_EQ(got[0], 0.75f);
  EXPECT_EQ(got[1], 0.5f);
  EXPECT_EQ(got[2], 0.75f);
  EXPECT_EQ(got[3], 0.0f);
}

// pixelshader_blending_test (corpus case 17): ONE/ZERO then SRCALPHA/INVSRCALPHA.
TEST(OutputMergerBlend, FloatTargetsBlendLikeNative) {
  for (ColorFormat f : {ColorFormat::A32B32G32R32F, ColorFormat::A16B16G16R16F, ColorFormat::A8R8G8B8}) {
    Scene s(64, 48, f);
    float white[4] = {1, 1, 1, 0};
    s.rt.clear(white);
    Pipeline p(testing::config());
    s.state.alpha_blend_enable = true;
    s.draw(p, quad(0.1f, 64, 48), argb(0x80103000));
    s.state.src_blend = Blend::SrcAlpha;
    s.state.dest_blend = Blend::InvSrcAlpha;
    s.draw(p, quad(0.1f, 64, 48), argb(0x80201000));
    EXPECT_TRUE(testing::color_match(s.pixel(32, 24), 0x00182000u, 1)) << std::hex << s.pixel(32, 24);
  }
}

TEST(OutputMergerBlend, UnormSourceIsSaturatedBeforeBlending) {
  Scene s(4, 4);
  float grey[4] = {0.5f, 0.5f, 0.5f, 1};
  s.rt.clear(grey);
  s.state.alpha_blend_enable = true;
  s.state.src_blend = Blend::SrcAlpha;  // alpha 4 saturates to 1: result is the source
  s.state.dest_blend = Blend::InvSrcAlpha;
  Pipeline p(testing::config());
  s.draw(p, quad(0.5f, 4, 4), testing::constant_shader(2.0f, 0.0f, -1.0f, 4.0f));
  EXPECT_EQ(s.pixel(1, 1), 0xff0000u);
}

TEST(OutputMergerKill, ClipDiscardsAndWritesNoDepth) {  // corpus case 13, texkill_test
  Scene s(640, 480);
  float yellow[4] = {1, 1, 0, 1};
  s.rt.clear(yellow);
  Mesh m(4);  // strip (x, y, z | t0.xyzw)
  m.add(-1, -1, 1, 1, {-0.1f, 0.9f, 0.9f, -0.1f});
  m.add(-1, 1, 1, 1, {-0.1f, 0.9f, -0.1f, 0.9f});
  m.add(1, -1, 0, 1, {0.9f, -0.1f, 0.9f, -0.1f});
  m.add(1, 1, 0, 1, {0.9f, -0.1f, -0.1f, 0.9f});
  s.state.cull_mode = Cull::None;
  PixelShader ps;
  ps.inputs = {testing::varying(0), testing::varying(1), testing::varying(2), testing::varying(3)};
  ps.may_discard = true;
  ps.run = [](PixelBatch& b, unsigned) {
    for (int l = 0; l < 4 * b.num_quads; ++l) {
      bool kill = false;
      for (int c = 0; c < 4; ++c) kill = kill || b.inputs[c * kBatchLanes + l] < 0.0f;
      if (kill) b.live &= ~(uint64_t{1} << l);
      b.color[l] = 0, b.color[kBatchLanes + l] = 0, b.color[2 * kBatchLanes + l] = 1;
      b.color[3 * kBatchLanes + l] = 1;
    }
  };
  Pipeline p(testing::config());
  s.draw(p, m, ps, Topology::TriangleStrip);
  const int yellow_at[][2] = {{63, 46}, {66, 46}, {63, 49}, {578, 46}, {575, 46}, {578, 49},
                              {63, 430}, {63, 433}, {66, 433}, {578, 430}, {578, 433}, {575, 433}};
  const int blue_at[][2] = {{66, 49}, {575, 49}, {66, 430}, {575, 430}};
  for (auto& q : yellow_at) EXPECT_EQ(s.pixel(q[0], q[1]), 0xffff00u) << q[0] << "," << q[1];
  for (auto& q : blue_at) EXPECT_EQ(s.pixel(q[0], q[1]), 0x0000ffu) << q[0] << "," << q[1];
  EXPECT_EQ(s.ds.read_depth(10, 10), 1.0f);  // killed pixels write no depth
  EXPECT_LT(s.ds.read_depth(320, 240), 1.0f);
}

TEST(OutputMergerScissor, LimitsWritesButKeepsHelperDerivatives) {
  Scene s(16, 16);
  s.state.scissor_test_enable = true;
  s.state.scissor = Rect{3, 5, 9, 7};
  Pipeline p(testing::config());
  DrawStats st = s.draw(p, quad(0.5f, 16, 16), testing::constant_shader(1, 1, 1, 1));
  EXPECT_EQ(st.pixels_written, 12u);
  EXPECT_EQ(s.pixel(3, 5), 0xffffffu);
  EXPECT_EQ(s.pixel(8, 6), 0xffffffu);
  EXPECT_EQ(s.pixel(2, 5), 0u);
  EXPECT_EQ(s.pixel(9, 6), 0u);
  EXPECT_EQ(s.pixel(3, 7), 0u);
}

}  // namespace
}  // namespace fxr::raster

namespace fxr::raster {
namespace {

// SRGBWriteEnable: RGB encoded with the exact sRGB curve, alpha stored linearly; with
// blending the destination is decoded first and the blend happens in linear space.
TEST(OutputMergerSrgb, WriteEncodesRgbAndBlendsInLinearSpace) {
  auto encode = [](double x) {  // the exact curve, then unorm8 rounding
    double s = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
    return static_cast<int>(s * 255.0 + 0.5);
  };
  auto decode = [](int v) {
    double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  Scene s(8, 8);
  s.state.srgb_write_enable = true;
  Pipeline p(testing::config());
  s.draw(p, quad(0.5f, 8, 8), testing::constant_shader(0.5f, 0.002f, 1.0f, 0.5f));
  const uint8_t* px = &s.rt.unorm8[(3 * 8 + 3) * 4];
  EXPECT_EQ(px[0], encode(0.5));    // 188, not 128
  EXPECT_EQ(px[1], encode(0.002));  // the linear segment: 12.92 x
  EXPECT_EQ(px[2], 255);
  EXPECT_EQ(px[3], 128);  // alpha is not converted
  // ONE/ONE blend of 0.25 onto that: decode(188) + 0.25, encoded again.
  s.state.alpha_blend_enable = true;
  s.state.src_blend = s.state.dest_blend = Blend::One;
  s.draw(p, quad(0.5f, 8, 8), testing::constant_shader(0.25f, 0.0f, 0.0f, 0.25f));
  EXPECT_EQ(px[0], encode(decode(encode(0.5)) + 0.25));
  EXPECT_EQ(px[3], 128 + 64);
  // Off again: plain unorm8 of the linear value.
  s.state.srgb_write_enable = false;
  s.state.alpha_blend_enable = false;
  s.draw(p, quad(0.5f, 8, 8), testing::constant_shader(0.5f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(px[0], 128);
}

}  // namespace
}  // namespace fxr::raster
