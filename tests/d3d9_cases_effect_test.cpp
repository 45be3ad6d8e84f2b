// Cases of ../shared/corpus/d3d9-cases.md that need the whole effect path (compiler, vertex
// stage, rasterizer, output merger), checked through the public API. The raster-level cases
// are in tests/raster_*_test.cpp, each marked with its case number.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "fxr/fxr.h"

namespace {

// A full-screen quad in clip space (the identity camera passes positions through).
fxr::Mesh fullscreen_quad(float z) {
  auto m = fxr::Mesh::from_streams({{"POSITION", 3, {-1, -1, z, -1, 1, z, 1, -1, z, 1, 1, z}}},
                                   {0, 1, 2, 2, 1, 3});
  EXPECT_TRUE(m) << m.status().text;
  return m.value();
}

// Case 19 (test_color_clamping): a vertex shader writes COLOR0 = COLOR1 = 2.0 and the pixel
// shader outputs (COLOR0 + COLOR1) * 0.25. COLOR varyings are saturated for shader model 2
// and not for 3: 0x7f7f7f (within 1) against 0xffffff.
TEST(D3D9Cases, ColorVaryingsAreSaturatedBelowShaderModel3) {
  const char* kEffect = R"(
float4 Two = {1, 1, 1, 1};
struct V { float4 pos : POSITION; float4 c0 : COLOR0; float4 c1 : COLOR1; };
V VS(float4 p : POSITION) { V o; o.pos = p; o.c0 = Two + Two; o.c1 = Two + Two; return o; }
float4 PS(float4 c0 : COLOR0, float4 c1 : COLOR1) : COLOR { return (c0 + c1) * 0.25; }
technique SM2 { pass { CullMode = NONE; ZEnable = FALSE;
  VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
technique SM3 { pass { CullMode = NONE; ZEnable = FALSE;
  VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 PS(); } }
)";
  auto e = fxr::Effect::from_string("color_clamping.fx", kEffect);
  ASSERT_TRUE(e) << e.status().text;
  fxr::RenderOptions o;
  o.width = 64;
  o.height = 48;
  for (const char* tech : {"SM2", "SM3"}) {
    auto r = fxr::Renderer::create(o);
    ASSERT_TRUE(r);
    fxr::Camera cam;
    fxr::Status s = r->draw(e.value(), tech, fullscreen_quad(0.1f), fxr::identity(), cam);
    ASSERT_TRUE(s) << s.text;
    const std::vector<uint8_t> px = r->rgba8();  // a copy: keep it alive
    const uint8_t* c = &px[(24 * 64 + 32) * 4];
    for (int ch = 0; ch < 3; ++ch) {
      if (std::string(tech) == "SM2") {
        EXPECT_LE(std::abs(c[ch] - 0x7f), 1) << tech << " channel " << ch << " = " << int(c[ch]);
      } else {
        EXPECT_EQ(c[ch], 0xff) << tech << " channel " << ch;
      }
    }
  }
}

// SRGBWriteEnable set by an effect's pass reaches the output merger: linear 0.5 is stored as
// sRGB 188 (the exact curve), alpha as 128.
TEST(D3D9Cases, SrgbWriteEnableFromAPass) {
  const char* kEffect = R"(
float4 VS(float4 p : POSITION) : POSITION { return p; }
float4 PS() : COLOR { return float4(0.5, 0.5, 0.5, 0.5); }
technique Linear { pass { CullMode = NONE;
  VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
technique Srgb { pass { CullMode = NONE; SRGBWriteEnable = TRUE;
  VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
)";
  auto e = fxr::Effect::from_string("srgb_write.fx", kEffect);
  ASSERT_TRUE(e) << e.status().text;
  fxr::RenderOptions o;
  o.width = 16;
  o.height = 16;
  const int expected[2] = {128, 188};
  int i = 0;
  for (const char* tech : {"Linear", "Srgb"}) {
    auto r = fxr::Renderer::create(o);
    ASSERT_TRUE(r);
    fxr::Camera cam;
    ASSERT_TRUE(r->draw(e.value(), tech, fullscreen_quad(0.5f), fxr::identity(), cam));
    const std::vector<uint8_t> px = r->rgba8();
    const uint8_t* c = &px[(8 * 16 + 8) * 4];
    EXPECT_EQ(c[0], expected[i]) << tech;
    EXPECT_EQ(c[3], 128) << tech;
    ++i;
  }
}

}  // namespace
