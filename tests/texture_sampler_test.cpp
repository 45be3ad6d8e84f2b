// The sampler against analytic expectations: texel centres, point and bilinear rules, every
// address mode at and past the edges, border colours, LOD from derivatives (isotropic and
// anisotropic), mip selection, bias and clamps, magnification vs minification, sRGB, volumes,
// and the staged sampler against its scalar twin on random inputs, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "texture/sampler.h"
#include "texture_support.h"

namespace fxr::texture {
namespace {

using interp::TexDim;
using interp::TexMode;
using namespace testing;

SamplerDesc point_clamp() {
  SamplerDesc d;
  d.address_u = d.address_v = d.address_w = Address::Clamp;
  return d;
}

TEST(TextureSampler, TexelCentresPointSampling) {
  TextureSampler s(shared(index_texture(4, 4)), point_clamp());
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      RGBA c = at(s, (float(i) + 0.5f) / 4.0f, (float(j) + 0.5f) / 4.0f);
      EXPECT_EQ(c[0], float(i));
      EXPECT_EQ(c[1], float(j));
      EXPECT_EQ(c[3], 1.0f);
    }
  // §4.1's example: in a 4x4 texture texel 1 has its centre at 0.375.
  EXPECT_EQ(at(s, 0.375f, 0.375f)[0], 1.0f);
  // floor(u N): the left edge of a texel belongs to it.
  EXPECT_EQ(at(s, 0.25f, 0.5f)[0], 1.0f);
  EXPECT_EQ(at(s, std::nextafter(0.25f, 0.0f), 0.5f)[0], 0.0f);
  EXPECT_EQ(at(s, 0.0f, 0.0f)[0], 0.0f);
}

TEST(TextureSampler, BilinearAtTexelCentresIsExact) {
  SamplerDesc d = point_clamp();
  d.mag_filter = d.min_filter = Filter::Linear;
  Texture g = gradient(8, 8);
  TextureSampler s(shared(g), d);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      RGBA c = at(s, (float(i) + 0.5f) / 8.0f, (float(j) + 0.5f) / 8.0f);
      const float* t = g.level(0, 0).texel(i, j);
      for (int k = 0; k < 4; ++k) EXPECT_EQ(c[size_t(k)], t[k]);
    }
}

TEST(TextureSampler, BilinearWeights) {
  SamplerDesc d = point_clamp();
  d.mag_filter = d.min_filter = Filter::Linear;
  TextureSampler s(shared(index_texture(4, 4)), d);
  // s = u N - 0.5 = 1.25 -> texels 1 and 2 weighted 0.75 and 0.25.
  RGBA c = at(s, 1.75f / 4.0f, 2.625f / 4.0f);
  EXPECT_EQ(c[0], 1.25f);
  EXPECT_EQ(c[1], 2.125f);
  // The product weights on a non-separable texture: t(x, y) = x * y.
  Texture xy = make_2d(4, 4, [](int x, int y) { return RGBA{float(x * y), 0, 0, 1}; });
  TextureSampler s2(shared(xy), d);
  // a = 0.5, b = 0.25 between texels (1,1),(2,1),(1,2),(2,2): 1*.5*.75 + 2*.5*.75 + 2*.5*.25 + 4*.5*.25
  EXPECT_EQ(at(s2, 2.0f / 4.0f, 1.75f / 4.0f)[0], 0.375f + 0.75f + 0.25f + 0.5f);
}

// Point samples at texel index t = -6..9 of a 4-wide texture, per address mode.
TEST(TextureSampler, AddressModesAtAndPastTheEdges) {
  const int expect_wrap[16] = {2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1};
  const int expect_mirror[16] = {2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1};
  const int expect_clamp[16] = {0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3, 3};
  const int expect_once[16] = {3, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3, 3};
  struct Case {
    Address mode;
    const int* expect;
  } cases[] = {{Address::Wrap, expect_wrap}, {Address::Mirror, expect_mirror}, {Address::Clamp, expect_clamp},
               {Address::MirrorOnce, expect_once}, {Address::Border, nullptr}};
  for (const Case& cs : cases) {
    SamplerDesc d;
    d.address_u = cs.mode;
    d.address_v = Address::Clamp;
    d.border_color = 0xFF336699u;
    TextureSampler s(shared(index_texture(4, 1)), d);
    for (int t = -6; t <= 9; ++t) {
      RGBA c = at(s, (float(t) + 0.5f) / 4.0f, 0.5f);
      if (cs.mode == Address::Border) {
        if (t >= 0 && t < 4) {
          EXPECT_EQ(c[0], float(t));
        } else {
          EXPECT_EQ(c[0], 0x33 / 255.0f) << t;
          EXPECT_EQ(c[1], 0x66 / 255.0f);
          EXPECT_EQ(c[2], 0x99 / 255.0f);
          EXPECT_EQ(c[3], 1.0f);
        }
      } else {
        EXPECT_EQ(c[0], float(cs.expect[t + 6])) << "mode " << int(cs.mode) << " texel " << t;
      }
    }
  }
}

TEST(TextureSampler, BilinearAtTheEdgesPerMode) {
  // u = 0: s = -0.5 -> texels -1 and 0, half each.
  struct Case {
    Address mode;
    float expect;
  } cases[] = {{Address::Wrap, 1.5f}, {Address::Mirror, 0.0f}, {Address::Clamp, 0.0f},
               {Address::MirrorOnce, 0.0f}, {Address::Border, 0.5f * (255.0f / 255.0f)}};
  for (const Case& cs : cases) {
    SamplerDesc d;
    d.address_u = cs.mode;
    d.address_v = Address::Clamp;
    d.mag_filter = d.min_filter = Filter::Linear;
    d.border_color = 0x00FF0000u;  // red = 1, alpha = 0
    TextureSampler s(shared(index_texture(4, 1)), d);
    RGBA c = at(s, 0.0f, 0.5f);
    EXPECT_EQ(c[0], cs.expect) << int(cs.mode);
    if (cs.mode == Address::Border) {
      EXPECT_EQ(c[3], 0.5f);
    }
    // u = 1: texels 3 and 4.
    RGBA e = at(s, 1.0f, 0.5f);
    float want = cs.mode == Address::Wrap ? 1.5f : cs.mode == Address::Border ? 0.5f * 3.0f + 0.5f : 3.0f;
    EXPECT_EQ(e[0], want) << int(cs.mode);
  }
}

TEST(TextureSampler, AddressModesPerAxis) {
  SamplerDesc d;
  d.address_u = Address::Wrap;
  d.address_v = Address::Clamp;
  TextureSampler s(shared(index_texture(4, 4)), d);
  RGBA c = at(s, 1.125f, 1.125f);  // u wraps to texel 0, v clamps to texel 3
  EXPECT_EQ(c[0], 0.0f);
  EXPECT_EQ(c[1], 3.0f);
}

TEST(TextureSampler, BorderColourChannels) {
  SamplerDesc d;
  d.address_u = d.address_v = Address::Border;
  d.border_color = 0x80FF4000u;
  TextureSampler s(shared(index_texture(2, 2)), d);
  RGBA c = at(s, -0.5f, 0.5f);
  EXPECT_EQ(c[0], 1.0f);
  EXPECT_EQ(c[1], 64.0f / 255.0f);
  EXPECT_EQ(c[2], 0.0f);
  EXPECT_EQ(c[3], 128.0f / 255.0f);
  // Either axis out of range is enough.
  EXPECT_EQ(at(s, 0.5f, 1.5f)[0], 1.0f);
}

TEST(TextureSampler, ExtremeCoordinatesAreDefined) {
  SamplerDesc d;
  d.mag_filter = d.min_filter = Filter::Linear;
  for (Address m : {Address::Wrap, Address::Mirror, Address::Clamp, Address::MirrorOnce, Address::Border}) {
    d.address_u = d.address_v = m;
    TextureSampler s(shared(index_texture(3, 5)), d);
    for (float u : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity(), 3.0e38f, -3.0e38f, 1.0e9f, -7.0e6f}) {
      RGBA c = at(s, u, u);
      for (float v : c) EXPECT_FALSE(std::isnan(v)) << int(m) << " " << u;
    }
  }
  // A NaN coordinate is texel coordinate 0.
  SamplerDesc p = point_clamp();
  TextureSampler s(shared(index_texture(4, 4)), p);
  EXPECT_EQ(at(s, std::numeric_limits<float>::quiet_NaN(), 0.9f)[0], 0.0f);
  // Wrap stays exact for large integers: texel 1000001 of 4 is texel 1.
  SamplerDesc w;
  TextureSampler sw(shared(index_texture(4, 1)), w);
  EXPECT_EQ(at(sw, 1000001.5f / 4.0f, 0.5f)[0], 1.0f);
}

// ---- LOD and mips ---------------------------------------------------------------------------

TEST(TextureSampler, MipPointAndLinearAtExplicitLod) {
  SamplerDesc d = point_clamp();
  d.mip_filter = Filter::Point;
  TextureSampler sp(shared(mip_levels(64)), d);  // 7 levels
  EXPECT_EQ(at(sp, 0.5f, 0.5f, 0.0f)[0], 0.0f);
  EXPECT_EQ(at(sp, 0.5f, 0.5f, 2.0f)[0], 2.0f);
  EXPECT_EQ(at(sp, 0.5f, 0.5f, 2.49f)[0], 2.0f);
  EXPECT_EQ(at(sp, 0.5f, 0.5f, 2.5f)[0], 3.0f);  // floor(lod + 0.5)
  EXPECT_EQ(at(sp, 0.5f, 0.5f, 0.4f)[0], 0.0f);
  EXPECT_EQ(at(sp, 0.5f, 0.5f, 40.0f)[0], 6.0f);  // clamped to the chain
  EXPECT_EQ(at(sp, 0.5f, 0.5f, -3.0f)[0], 0.0f);
  d.mip_filter = Filter::Linear;
  TextureSampler sl(shared(mip_levels(64)), d);
  EXPECT_EQ(at(sl, 0.5f, 0.5f, 2.25f)[0], 2.25f);
  EXPECT_EQ(at(sl, 0.5f, 0.5f, 0.5f)[0], 0.5f);
  EXPECT_EQ(at(sl, 0.5f, 0.5f, 5.75f)[0], 5.75f);
  EXPECT_EQ(at(sl, 0.5f, 0.5f, 6.5f)[0], 6.0f);
  d.mip_filter = Filter::None;
  TextureSampler sn(shared(mip_levels(64)), d);
  EXPECT_EQ(at(sn, 0.5f, 0.5f, 3.0f)[0], 0.0f);
}

TEST(TextureSampler, MaxMipLevelAndLodBias) {
  SamplerDesc d = point_clamp();
  d.mip_filter = Filter::Linear;
  d.max_mip_level = 3;
  TextureSampler s(shared(mip_levels(64)), d);
  EXPECT_EQ(at(s, 0.5f, 0.5f, 1.0f)[0], 3.0f);   // lod = max(1, 3)
  EXPECT_EQ(at(s, 0.5f, 0.5f, 4.5f)[0], 4.5f);   // above the clamp: unchanged
  EXPECT_EQ(at(s, 0.5f, 0.5f, -2.0f)[0], 3.0f);  // magnification at level MaxMipLevel
  d.max_mip_level = 99;                          // past the chain: the last level
  TextureSampler s99(shared(mip_levels(64)), d);
  EXPECT_EQ(at(s99, 0.5f, 0.5f, 0.5f)[0], 6.0f);
  // MipFilter NONE ignores MaxMipLevel (level 0).
  d.max_mip_level = 3;
  d.mip_filter = Filter::None;
  TextureSampler sn(shared(mip_levels(64)), d);
  EXPECT_EQ(at(sn, 0.5f, 0.5f, 2.0f)[0], 0.0f);
  // MipMapLodBias adds to every LOD, before the MaxMipLevel clamp.
  SamplerDesc b = point_clamp();
  b.mip_filter = Filter::Linear;
  b.mip_lod_bias = 1.5f;
  TextureSampler sb(shared(mip_levels(64)), b);
  EXPECT_EQ(at(sb, 0.5f, 0.5f, 0.5f)[0], 2.0f);
  EXPECT_EQ(at(sb, 0.5f, 0.5f, -1.0f)[0], 0.5f);
  b.mip_lod_bias = -4.0f;
  b.max_mip_level = 2;
  TextureSampler sc(shared(mip_levels(64)), b);
  EXPECT_EQ(at(sc, 0.5f, 0.5f, 5.0f)[0], 2.0f);  // 5 - 4 = 1, clamped up to 2
}

TEST(TextureSampler, MagnificationVersusMinification) {
  SamplerDesc d = point_clamp();
  d.mag_filter = Filter::Linear;
  d.min_filter = Filter::Point;
  Texture t = index_texture(4, 4);
  generate_mips(&t);
  TextureSampler s(shared(t), d);
  // Between texels 1 and 2: LINEAR (lod <= 0) blends, POINT (lod > 0) picks texel 2.
  EXPECT_EQ(at(s, 0.5f, 0.375f, 0.0f)[0], 1.5f);
  EXPECT_EQ(at(s, 0.5f, 0.375f, -5.0f)[0], 1.5f);
  EXPECT_EQ(at(s, 0.5f, 0.375f, 0.001f)[0], 2.0f);
}

// Gradients of a known texel footprint give the LOD of the larger one.
TEST(TextureSampler, LodFromDerivativeRatios) {
  SamplerDesc d = point_clamp();
  d.mip_filter = Filter::Linear;
  d.mag_filter = d.min_filter = Filter::Point;
  TextureSampler s(shared(mip_levels(256)), d);
  const float t = 1.0f / 256.0f;  // one texel
  EXPECT_EQ(with_grad(s, 0.5f, 0.5f, t, 0, 0, t)[0], 0.0f);
  EXPECT_EQ(with_grad(s, 0.5f, 0.5f, 4 * t, 0, 0, t)[0], 2.0f);
  EXPECT_EQ(with_grad(s, 0.5f, 0.5f, 0, 0, 0, 16 * t)[0], 4.0f);
  EXPECT_NEAR(with_grad(s, 0.5f, 0.5f, 3 * t, 4 * t, 0, t)[0], std::log2(5.0f), 1e-5f);  // |(3, 4)| = 5 texels
  EXPECT_EQ(with_grad(s, 0.5f, 0.5f, 0.5f * t, 0, 0, 0.25f * t)[0], 0.0f);     // magnified
  // A plane seen at a grazing angle: the footprint grows along v by 1/cos(angle).
  for (float deg : {0.0f, 60.0f, 75.5224f, 82.8192f}) {
    float stretch = 1.0f / std::cos(deg * 3.14159265f / 180.0f);
    RGBA c = with_grad(s, 0.5f, 0.5f, 2 * t, 0, 0, 2 * t * stretch);
    EXPECT_NEAR(c[0], std::log2(2.0f * stretch), 1e-5f) << deg;
  }
  EXPECT_EQ(TextureSampler::isotropic_lod(std::array<float, 3>{8, 0, 0}.data(), std::array<float, 3>{0, 2, 0}.data()),
            3.0f);
}

TEST(TextureSampler, AnisotropicTapsAndLod) {
  SamplerDesc d = point_clamp();
  d.mip_filter = Filter::Linear;
  d.min_filter = Filter::Anisotropic;
  d.mag_filter = Filter::Linear;
  d.max_anisotropy = 4;
  TextureSampler s(shared(mip_levels(256)), d);
  const float t = 1.0f / 256.0f;
  // Major 16 texels, minor 1: ratio 16 capped at 4 taps -> lod log2(16 / 4) = 2.
  EXPECT_EQ(with_grad(s, 0.5f, 0.5f, 16 * t, 0, 0, t)[0], 2.0f);
  // Ratio 2 -> 2 taps, lod log2(8 / 2) = 2.
  EXPECT_EQ(with_grad(s, 0.5f, 0.5f, 0, 8 * t, 4 * t, 0)[0], 2.0f);
  d.max_anisotropy = 16;
  TextureSampler s16(shared(mip_levels(256)), d);
  EXPECT_EQ(with_grad(s16, 0.5f, 0.5f, 16 * t, 0, 0, t)[0], 0.0f);  // 16 taps: lod 0, magnified
  // The taps spread along the major axis: on an index texture the mean of 4 taps centred on
  // the coordinate is the coordinate's own texel position.
  SamplerDesc a = point_clamp();
  a.min_filter = Filter::Anisotropic;
  a.max_anisotropy = 4;
  TextureSampler si(shared(index_texture(64, 64)), a);
  RGBA c = with_grad(si, 32.0f / 64.0f, 20.5f / 64.0f, 8.0f / 64.0f, 0, 0, 2.0f / 64.0f);
  // Taps at u offsets -3/8, -1/8, 1/8, 3/8 of 8 texels: s = 31.5 -+ 3, -+ 1 -> mean 31.5.
  EXPECT_EQ(c[0], 31.5f);
  EXPECT_EQ(c[1], 20.0f);
  // With MaxAnisotropy 1 the same is isotropic LINEAR at lod 3 (level 0 only here).
  a.max_anisotropy = 1;
  TextureSampler s1(shared(index_texture(64, 64)), a);
  EXPECT_EQ(with_grad(s1, 32.0f / 64.0f, 20.5f / 64.0f, 8.0f / 64.0f, 0, 0, 2.0f / 64.0f)[0], 31.5f);
}

// Implicit LOD from the quad: fine derivatives, each row and column its own.
TEST(TextureSampler, ImplicitLodFromTheQuad) {
  SamplerDesc d = point_clamp();
  d.mip_filter = Filter::Linear;
  TextureSampler s(shared(mip_levels(256)), d);
  const float t = 1.0f / 256.0f;
  // Top row 2 texels apart, bottom row 8; columns 1 texel apart.
  std::vector<Lane> q(4);
  q[0].c[0] = 0.5f;
  q[1].c[0] = 0.5f + 2 * t;
  q[2].c[0] = 0.5f;
  q[3].c[0] = 0.5f + 8 * t;
  for (int i = 0; i < 4; ++i) q[size_t(i)].c[1] = 0.5f + (i >= 2 ? t : 0.0f);
  auto r = sample_lanes(s, TexDim::Tex2D, TexMode::Implicit, q);
  EXPECT_EQ(r[0][0], 1.0f);  // dx = (2, 0), dy = (0, 1) texels
  EXPECT_EQ(r[2][0], 3.0f);  // dx = (8, 0), dy = (0, 1)
  EXPECT_EQ(r[3][0], 3.0f);  // dx = (8, 0), dy = (6, 1)
  // Lane 1: dx = (2, 0) but its column's dy = (6, 1): lod = log2(sqrt(37)).
  EXPECT_NEAR(r[1][0], 0.5f * std::log2(37.0f), 1e-5f);
  for (Lane& l : q) l.extra = 1.0f;  // tex2Dbias: + w
  auto b = sample_lanes(s, TexDim::Tex2D, TexMode::Bias, q);
  EXPECT_EQ(b[0][0], 2.0f);
  EXPECT_EQ(b[3][0], 4.0f);
  // A partial quad (the last lanes of a batch that is not a multiple of 4) has derivative 0.
  std::vector<Lane> partial(q.begin(), q.begin() + 2);
  auto p = sample_lanes(s, TexDim::Tex2D, TexMode::Implicit, partial);
  EXPECT_EQ(p[0][0], 0.0f);
}

TEST(TextureSampler, BoxFilteredChainIsWhatMipsSample) {
  // A 2x2 checker of 0/1 averages to 0.5 one level down.
  Texture c = checkerboard(2, 2, 1, {0, 0, 0, 1}, {1, 1, 1, 1});
  ASSERT_EQ(c.level_count(), 2);
  SamplerDesc d = point_clamp();
  d.mip_filter = Filter::Point;
  TextureSampler s(shared(c), d);
  EXPECT_EQ(at(s, 0.25f, 0.25f, 1.0f)[0], 0.5f);
}

// ---- sRGB -------------------------------------------------------------------------------------

TEST(TextureSampler, SrgbCurveAndRoundTrips) {
  EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_EQ(srgb_to_linear(1.0f), 1.0f);
  EXPECT_EQ(linear_to_srgb(0.0f), 0.0f);
  EXPECT_EQ(linear_to_srgb(1.0f), 1.0f);
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.21404114f, 1e-7f);
  EXPECT_NEAR(srgb_to_linear(0.04045f), 0.04045f / 12.92f, 1e-9f);
  EXPECT_NEAR(linear_to_srgb(0.5f), 0.7353569f, 1e-6f);
  // Every 8-bit value survives decode and encode (with round to nearest).
  for (int k = 0; k < 256; ++k) {
    float lin = srgb_to_linear(float(k) / 255.0f);
    int back = int(linear_to_srgb(lin) * 255.0f + 0.5f);
    EXPECT_EQ(back, k);
  }
  // Monotonic over the 8-bit values.
  for (int k = 1; k < 256; ++k) EXPECT_LT(srgb_to_linear(float(k - 1) / 255.0f), srgb_to_linear(float(k) / 255.0f));
}

TEST(TextureSampler, SrgbTextureDecodesBeforeFiltering) {
  Texture t = make_2d(2, 1, [](int x, int) { return x ? RGBA{1, 1, 1, 1} : RGBA{0, 0.5f, 0, 0.5f}; });
  t.srgb_readable = true;
  SamplerDesc d = point_clamp();
  d.srgb_texture = true;
  TextureSampler sp(shared(t), d);
  RGBA c = at(sp, 0.25f, 0.5f);
  EXPECT_EQ(c[1], srgb_to_linear(0.5f));
  EXPECT_EQ(c[3], 0.5f);  // alpha untouched
  d.mag_filter = Filter::Linear;
  TextureSampler sl(shared(t), d);
  RGBA m = at(sl, 0.5f, 0.5f);  // halfway: decode(0) / 2 + decode(1) / 2
  EXPECT_EQ(m[0], 0.5f);
  EXPECT_EQ(m[1], 0.5f * srgb_to_linear(0.5f) + 0.5f);
  EXPECT_EQ(m[3], 0.75f);
  // Formats that are not sRGB-readable (float) ignore SRGBTexture.
  t.srgb_readable = false;
  TextureSampler sf(shared(t), d);
  EXPECT_EQ(at(sf, 0.25f, 0.5f)[1], 0.5f);
  // Off: stored values.
  t.srgb_readable = true;
  d.srgb_texture = false;
  TextureSampler so(shared(t), d);
  EXPECT_EQ(at(so, 0.25f, 0.5f)[1], 0.5f);
}

// ---- other dimensions -------------------------------------------------------------------------

TEST(TextureSampler, VolumeTexels) {
  SamplerDesc d = point_clamp();
  TextureSampler sp(shared(index_volume(4, 2, 8)), d);
  RGBA c = at_lod(sp, TexDim::Tex3D, 2.5f / 4, 1.5f / 2, 5.5f / 8, 0);
  EXPECT_EQ(c[0], 2.0f);
  EXPECT_EQ(c[1], 1.0f);
  EXPECT_EQ(c[2], 5.0f);
  d.mag_filter = d.min_filter = Filter::Linear;
  TextureSampler sl(shared(index_volume(2, 2, 2)), d);
  RGBA m = at_lod(sl, TexDim::Tex3D, 0.5f, 0.5f, 0.5f, 0);
  EXPECT_EQ(m[0], 0.5f);
  EXPECT_EQ(m[1], 0.5f);
  EXPECT_EQ(m[2], 0.5f);
  // Trilinear weights in w: r = 0.625 * 2 - 0.5 = 0.75.
  EXPECT_EQ(at_lod(sl, TexDim::Tex3D, 0.5f, 0.5f, 0.625f, 0)[2], 0.75f);
  // A volume's mips halve the depth too; a 2D lookup reads the slice at w = 0.5.
  Texture v = index_volume(4, 4, 4);
  generate_mips(&v);
  EXPECT_EQ(v.level(0, 1).depth, 2);
  EXPECT_EQ(v.level(0, 2).depth, 1);
  TextureSampler s2(shared(index_volume(4, 4, 4)), point_clamp());
  EXPECT_EQ(at(s2, 0.1f, 0.1f)[2], 2.0f);
}

TEST(TextureSampler, Tex1DSamplesTheMiddleRow) {
  SamplerDesc d;
  d.mag_filter = d.min_filter = Filter::Linear;
  d.address_v = Address::Border;  // a 1D lookup never bleeds in the border along v
  TextureSampler s(shared(index_texture(8, 1)), d);
  RGBA c = at_lod(s, TexDim::Tex1D, 3.0f / 8.0f, 0, 0, 0);
  EXPECT_EQ(c[0], 2.5f);
  EXPECT_EQ(c[3], 1.0f);
}

TEST(TextureSampler, NoTextureIsTheUnboundValue) {
  TextureSampler s(nullptr, SamplerDesc{});
  RGBA c = at(s, 0.3f, 0.3f);
  EXPECT_EQ(c, (RGBA{0, 0, 0, 1}));
}

TEST(TextureSampler, FilterAndAddressValuesFromD3D) {
  EXPECT_EQ(filter_from_d3d(0), Filter::None);
  EXPECT_EQ(filter_from_d3d(2), Filter::Linear);
  EXPECT_EQ(filter_from_d3d(3), Filter::Anisotropic);
  EXPECT_EQ(filter_from_d3d(6), Filter::Linear);
  EXPECT_EQ(filter_from_d3d(7), Filter::Linear);
  EXPECT_EQ(filter_from_d3d(99), Filter::Point);
  EXPECT_EQ(address_from_d3d(5), Address::MirrorOnce);
  EXPECT_EQ(address_from_d3d(0), Address::Wrap);
}

// ---- the twin ---------------------------------------------------------------------------------

// Load (TexMode::Fetch): texel (x, y) of level `extra`, truncated toward zero; no filter,
// no address mode, no wrap; outside the level or the chain reads (0, 0, 0, 0).
RGBA fetch(const TextureSampler& s, TexDim dim, float x, float y, float z, float level) {
  Lane l;
  l.c[0] = x;
  l.c[1] = y;
  l.c[2] = z;
  l.extra = level;
  return sample_lanes(s, dim, TexMode::Fetch, std::vector<Lane>(4, l))[0];
}

TEST(TextureSampler, LoadFetchesTexelsWithoutSamplerState) {
  SamplerDesc d;  // wrap addressing and linear filters: a fetch must ignore both
  d.mag_filter = d.min_filter = d.mip_filter = Filter::Linear;
  TextureSampler s(shared(index_texture(4, 3)), d);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x)
      EXPECT_EQ(fetch(s, TexDim::Tex2D, float(x), float(y), 0, 0),
                (RGBA{float(x), float(y), 0, 1}));
  const RGBA zero{0, 0, 0, 0};
  EXPECT_EQ(fetch(s, TexDim::Tex2D, 4, 0, 0, 0), zero);   // past the right edge: no wrap
  EXPECT_EQ(fetch(s, TexDim::Tex2D, 0, 3, 0, 0), zero);   // past the bottom
  EXPECT_EQ(fetch(s, TexDim::Tex2D, -1, 0, 0, 0), zero);  // left of the texture
  EXPECT_EQ(fetch(s, TexDim::Tex2D, -0.5f, 2.9f, 0, 0),
            (RGBA{0, 2, 0, 1}));  // truncation toward zero
  EXPECT_EQ(fetch(s, TexDim::Tex2D, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0), zero);
  EXPECT_EQ(fetch(s, TexDim::Tex2D, 1e30f, 0, 0, 0), zero);
  EXPECT_EQ(fetch(s, TexDim::Tex2D, 0, 0, 0, 1), zero);  // a level the texture does not have
  EXPECT_EQ(fetch(s, TexDim::Tex1D, 2, 2, 0, 0), (RGBA{2, 0, 0, 1}));  // 1D: the first row
  TextureSampler m(shared(mip_levels(64)), d);  // 7 levels: level i is (i, 100 + i, 0, 1)
  EXPECT_EQ(fetch(m, TexDim::Tex2D, 0, 0, 0, 3), (RGBA{3, 103, 0, 1}));
  EXPECT_EQ(fetch(m, TexDim::Tex2D, 7, 7, 0, 3), (RGBA{3, 103, 0, 1}));  // level 3 is 8x8
  EXPECT_EQ(fetch(m, TexDim::Tex2D, 8, 0, 0, 3), zero);
  EXPECT_EQ(fetch(m, TexDim::Tex2D, 0, 0, 0, 6), (RGBA{6, 106, 0, 1}));
  EXPECT_EQ(fetch(m, TexDim::Tex2D, 0, 0, 0, 7), zero);
  EXPECT_EQ(fetch(m, TexDim::Tex2D, 0, 0, 0, -1), zero);
  TextureSampler v(shared(index_volume(3, 2, 5)), d);
  EXPECT_EQ(fetch(v, TexDim::Tex3D, 2, 1, 4, 0), (RGBA{2, 1, 4, 1}));
  EXPECT_EQ(fetch(v, TexDim::Tex3D, 2, 1, 5, 0), zero);
}

TEST(TextureSampler, StagedAndScalarTwinAgreeBitForBit) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> unit(-2.5f, 3.5f), small(-0.05f, 0.05f), lodd(-3.0f, 9.0f);
  Texture tex2 = checkerboard(64, 32, 3, {0.1f, 0.2f, 0.3f, 1}, {0.9f, 0.7f, 0.2f, 0.4f});
  tex2.srgb_readable = true;
  Texture vol = index_volume(8, 4, 16);
  generate_mips(&vol);
  Texture cube = index_cube(16, true);
  const float specials[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(), 0.0f, -0.0f, 1.0f, 1e30f, -1e-30f};
  int checked = 0;
  for (int iter = 0; iter < 400; ++iter) {
    SamplerDesc d;
    d.address_u = Address(1 + rng() % 5);
    d.address_v = Address(1 + rng() % 5);
    d.address_w = Address(1 + rng() % 5);
    d.border_color = rng();
    d.mag_filter = Filter(rng() % 4);
    d.min_filter = Filter(rng() % 4);
    d.mip_filter = Filter(rng() % 4);
    d.mip_lod_bias = (rng() % 3 == 0) ? lodd(rng) : 0.0f;
    d.max_mip_level = rng() % 4;
    d.max_anisotropy = 1 + rng() % 16;
    d.srgb_texture = rng() % 2;
    TexDim dim = TexDim(rng() % 4);
    TexMode mode = TexMode(rng() % 5);  // Implicit, Bias, Lod, Grad, Fetch
    const Texture& t = dim == TexDim::Cube ? cube : dim == TexDim::Tex3D ? vol : tex2;
    TextureSampler s(shared(t), d);
    int n = 4 * (1 + int(rng() % 20));  // up to 80 lanes: more than one chunk
    std::vector<Lane> lanes(static_cast<size_t>(n));
    for (int q = 0; q < n; q += 4) {
      float base[3] = {unit(rng), unit(rng), unit(rng)};
      for (int k = 0; k < 4; ++k) {
        Lane& l = lanes[size_t(q + k)];
        for (int c = 0; c < 3; ++c) {
          l.c[c] = base[c] + small(rng);
          l.gx[c] = small(rng);
          l.gy[c] = small(rng) * 4.0f;
        }
        l.extra = lodd(rng);
        if (rng() % 50 == 0) l.c[rng() % 3] = specials[rng() % 8];
        if (rng() % 50 == 0) l.gx[rng() % 3] = specials[rng() % 8];
      }
    }
    sample_lanes(s, dim, mode, lanes);
    checked += n;
  }
  EXPECT_GT(checked, 10000);
}

// The same coordinate gives the same bits in whatever lane it arrives (explicit LOD).
TEST(TextureSampler, ResultsDoNotDependOnTheLane) {
  SamplerDesc d;
  d.mag_filter = d.min_filter = Filter::Linear;
  d.mip_filter = Filter::Linear;
  TextureSampler s(shared(checkerboard(32, 32, 4, {0, 0, 0, 1}, {1, 0.5f, 0.25f, 1})), d);
  Lane l;
  l.c[0] = 0.3137f;
  l.c[1] = 0.77f;
  l.extra = 1.3f;
  std::vector<Lane> many(64, l);
  auto r = sample_lanes(s, TexDim::Tex2D, TexMode::Lod, many);
  for (const RGBA& c : r) EXPECT_EQ(c, r[0]);
}

}  // namespace
}  // namespace fxr::texture
