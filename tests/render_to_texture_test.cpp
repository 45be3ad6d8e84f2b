// Render-to-texture (issue 5): DXSAS 0.8 scripts (host/script.h), render-target textures
// (host/render_targets.h) and the colour formats they may have (raster/targets.h), through the
// public API; ../shared/corpus/d3d9-cases.md case 17; the NVIDIA corpus's scripted effects.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cli_support.h"
#include "fxr/fxr.h"
#include "raster/formats.h"
#include "raster/targets.h"

namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  explicit TempDir(const char* name) : path(fs::temp_directory_path() / name) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

fxr::Mesh any_mesh() {
  auto m = fxr::primitive("quad");
  EXPECT_TRUE(m) << m.status().text;
  return m.value();
}

fxr::Renderer make_renderer(int w, int h, unsigned threads = 0, int tile = 64) {
  fxr::RenderOptions o;
  o.width = w;
  o.height = h;
  o.threads = threads;
  o.tile_size = tile;
  auto r = fxr::Renderer::create(o);
  EXPECT_TRUE(r) << r.status().text;
  return std::move(r.value());
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// Two passes: the first writes (x, y, 128) / 255 into a 16x16 texture at each pixel (VPOS),
// the second draws the main target reading the texture mirrored in x. A pixel that read
// anything but the written contents (stale, another level, the wrong texel) differs.
TEST(RenderToTexture, TwoPassEffectRendersIntoATextureThenSamplesIt) {
  const char* kEffect = R"(
texture Target : RENDERCOLORTARGET < float2 Dimensions = {16, 16}; string Format = "A8R8G8B8"; >;
sampler TargetSampler = sampler_state { Texture = <Target>; MinFilter = Point; MagFilter = Point;
  MipFilter = None; AddressU = Clamp; AddressV = Clamp; };
float4 VS(float3 p : POSITION) : POSITION { return float4(p, 1); }
float4 Write(float2 vpos : VPOS) : COLOR { return float4(vpos.x / 255, vpos.y / 255, 128.0 / 255, 1); }
float4 Read(float2 vpos : VPOS) : COLOR {
  return tex2D(TargetSampler, float2((15 - vpos.x + 0.5) / 16, (vpos.y + 0.5) / 16));
}
technique Main < string Script = "RenderColorTarget0=Target; Pass=Write; RenderColorTarget0=; Pass=Read;"; > {
  pass Write < string Script = "Draw=Buffer;"; > { CullMode = None; ZEnable = false;
    VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 Write(); }
  pass Read < string Script = "Draw=Buffer;"; > {
    VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 Read(); }
}
)";
  auto e = fxr::Effect::from_string("two_pass.fx", kEffect);
  ASSERT_TRUE(e) << e.status().text;
  fxr::Renderer r = make_renderer(16, 16);
  fxr::Status s = r.draw(e.value(), "", any_mesh(), fxr::identity(), fxr::Camera{});
  ASSERT_TRUE(s) << s.text;
  const std::vector<uint8_t> px = r.rgba8();
  int mismatches = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const uint8_t* c = &px[size_t(y * 16 + x) * 4];
      if (c[0] != 15 - x || c[1] != y || c[2] != 128 || c[3] != 255) ++mismatches;
    }
  EXPECT_EQ(mismatches, 0);
  // The texture keeps what the first pass wrote, unmirrored.
  auto target = fxr::render_target_pixels(r, "Target");
  ASSERT_TRUE(target) << target.status().text;
  EXPECT_EQ(target.value()[(3 * 16 + 5) * 4 + 0], 5.0f / 255.0f);
  EXPECT_EQ(target.value()[(3 * 16 + 5) * 4 + 1], 3.0f / 255.0f);
}

// MipLevels = 0: the levels below 0 are the box filter of what was drawn. A 2x2 target with
// one white texel reads 0.25 at level 1; with MipLevels = 1 level 1 does not exist and the
// same fetch reads level 0's texel (clamped to the last level).
TEST(RenderToTexture, MipLevelsAreRebuiltFromTheDrawnLevel) {
  const char* kEffect = R"(
texture Target : RENDERCOLORTARGET < float2 Dimensions = {2, 2}; int MipLevels = LEVELS; >;
sampler TargetSampler = sampler_state { Texture = <Target>; MinFilter = Point; MagFilter = Point;
  MipFilter = Point; AddressU = Clamp; AddressV = Clamp; };
float4 VS(float3 p : POSITION) : POSITION { return float4(p, 1); }
float4 Write(float2 vpos : VPOS) : COLOR { return vpos.x + vpos.y == 0 ? 1 : 0; }
float4 Read() : COLOR { return tex2Dlod(TargetSampler, float4(0.25, 0.25, 0, 1)); }
technique Main < string Script = "RenderColorTarget0=Target; Pass=Write; RenderColorTarget0=; Pass=Read;"; > {
  pass Write < string Script = "Draw=Buffer;"; > { CullMode = None; ZEnable = false;
    VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 Write(); }
  pass Read < string Script = "Draw=Buffer;"; > {
    VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 Read(); }
}
)";
  for (int levels : {0, 1}) {
    auto e =
        fxr::Effect::from_string("mips.fx", replace_all(kEffect, "LEVELS", std::to_string(levels)));
    ASSERT_TRUE(e) << e.status().text;
    fxr::Renderer r = make_renderer(4, 4);
    fxr::Status s = r.draw(e.value(), "Main", any_mesh(), fxr::identity(), fxr::Camera{});
    ASSERT_TRUE(s) << s.text;
    EXPECT_EQ(fxr::render_targets(r)[0].mip_levels, levels == 0 ? 2 : 1);
    EXPECT_EQ(r.rgba8()[0], levels == 0 ? 64 : 255) << "MipLevels " << levels;  // 0.25 -> 64
  }
}

// ScriptExternal draws the host's scene (the mesh, with fxr's own material) into the current
// target; the effect then processes it (here: inverts it onto the host's target).
TEST(RenderToTexture, ScriptExternalDrawsTheHostScene) {
  const char* kEffect = R"(
float Script : STANDARDSGLOBAL < string ScriptClass = "scene"; string ScriptOrder = "postprocess";
  string Script = "Technique=Main;"; > = 0.8;
texture Scene : RENDERCOLORTARGET < string Format = "X8R8G8B8"; >;
texture Depth : RENDERDEPTHSTENCILTARGET;
sampler SceneSampler = sampler_state { Texture = <Scene>; MinFilter = Point; MagFilter = Point; };
float4 Black = {0, 0, 0, 0};
float2 Size : VIEWPORTPIXELSIZE;
struct V { float4 pos : POSITION; float2 uv : TEXCOORD0; };
V VS(float3 p : POSITION, float2 uv : TEXCOORD0) { V o; o.pos = float4(p, 1); o.uv = uv + 0.5 / Size; return o; }
float4 Invert(V i) : COLOR { return 1 - tex2D(SceneSampler, i.uv); }
technique Main < string Script = "RenderColorTarget0=Scene; RenderDepthStencilTarget=Depth; ClearSetColor=Black;"
    "Clear=Color; Clear=Depth; ScriptExternal=color; Pass=Post;"; > {
  pass Post < string Script = "RenderColorTarget0=; RenderDepthStencilTarget=; Draw=Buffer;"; > {
    CullMode = None; ZEnable = false; VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 Invert(); }
}
)";
  auto e = fxr::Effect::from_string("external.fx", kEffect);
  ASSERT_TRUE(e) << e.status().text;
  auto sphere = fxr::primitive("sphere");
  ASSERT_TRUE(sphere);
  fxr::Renderer r = make_renderer(64, 64);
  fxr::Status s =
      r.draw(e.value(), "", sphere.value(), fxr::identity(), fxr::Camera::default_for(64, 64));
  ASSERT_TRUE(s) << s.text;
  auto scene = fxr::render_target_pixels(r, "Scene");
  ASSERT_TRUE(scene);
  const std::vector<uint8_t> px = r.rgba8();
  // The corner: the scene's black background, inverted to white. The centre: the sphere, lit.
  EXPECT_EQ(scene.value()[0], 0.0f);
  EXPECT_EQ(px[0], 255);
  const size_t centre = size_t(32 * 64 + 32);
  EXPECT_GT(scene.value()[centre * 4], 0.1f);
  for (int c = 0; c < 3; ++c) {
    const int inverted = int((1.0f - scene.value()[centre * 4 + size_t(c)]) * 255.0f + 0.5f);
    EXPECT_LE(std::abs(int(px[centre * 4 + size_t(c)]) - inverted), 1) << c;
  }
}

// Renderer::draw over several meshes: a plain technique gives the bytes of one draw per mesh;
// a scripted one runs once, so ScriptExternal draws both meshes (one draw per mesh would
// clear the scene texture again and keep only the last).
TEST(RenderToTexture, SeveralMeshesInOneDraw) {
  auto left = fxr::primitive("sphere"), right = fxr::primitive("sphere");
  ASSERT_TRUE(left && right);
  left->world = fxr::multiply(fxr::scaling(0.4f, 0.4f, 0.4f), fxr::translation(-0.7f, 0, 0));
  right->world = fxr::multiply(fxr::scaling(0.4f, 0.4f, 0.4f), fxr::translation(0.7f, 0, 0));
  const std::vector<fxr::Mesh> meshes = {left.value(), right.value()};
  const fxr::Camera cam = fxr::Camera::default_for(64, 32);
  auto plain = fxr::Effect::from_string("plain.fx", R"(
float4x4 Wvp : WORLDVIEWPROJECTION;
float4 VS(float3 p : POSITION) : POSITION { return mul(float4(p, 1), Wvp); }
float4 PS() : COLOR { return float4(0.2, 0.3, 0.4, 0.5); }
technique T { pass { SrcBlend = One; DestBlend = One; AlphaBlendEnable = true;
  VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
)");
  ASSERT_TRUE(plain) << plain.status().text;
  fxr::Renderer one = make_renderer(64, 32), each = make_renderer(64, 32);
  ASSERT_TRUE(one.draw(plain.value(), "", meshes, cam));
  for (const fxr::Mesh& m : meshes) ASSERT_TRUE(each.draw(plain.value(), "", m, m.world, cam));
  EXPECT_EQ(one.rgba8(), each.rgba8());

  auto post = fxr::Effect::from_string("post.fx", R"(
texture Scene : RENDERCOLORTARGET;
sampler SceneSampler = sampler_state { Texture = <Scene>; MinFilter = Point; MagFilter = Point; };
float4 Black = {0, 0, 0, 0};
float2 Size : VIEWPORTPIXELSIZE;
struct V { float4 pos : POSITION; float2 uv : TEXCOORD0; };
V VS(float3 p : POSITION, float2 uv : TEXCOORD0) { V o; o.pos = float4(p, 1); o.uv = uv + 0.5 / Size; return o; }
float4 Copy(V i) : COLOR { return tex2D(SceneSampler, i.uv); }
technique Main < string Script = "RenderColorTarget0=Scene; ClearSetColor=Black; Clear=Color; Clear=Depth;"
    "ScriptExternal=color; RenderColorTarget0=; Pass=Post;"; > {
  pass Post < string Script = "Draw=Buffer;"; > { CullMode = None; ZEnable = false;
    VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 Copy(); } }
)");
  ASSERT_TRUE(post) << post.status().text;
  fxr::Renderer r = make_renderer(64, 32);
  ASSERT_TRUE(r.draw(post.value(), "", meshes, cam));
  const std::vector<uint8_t> px = r.rgba8();
  auto lit = [&](int x) { return px[size_t(16 * 64 + x) * 4] > 0; };
  EXPECT_TRUE(lit(32 - 9)) << "the left sphere";  // x = -0.7 of a half-width of 2.49 at z = 0
  EXPECT_TRUE(lit(32 + 9)) << "the right sphere";
  EXPECT_FALSE(lit(32)) << "between them";
}

// d3d9-cases.md case 17, second half (pixelshader_blending_test): clear the target texture
// to 0x00ffffff, a full-screen quad 0x80103000 with ONE/ZERO, a full-screen quad 0x80201000
// with SRCALPHA/INVSRCALPHA, then the texture on the centre quad (-0.5..0.5). Probe the
// centre, tolerance 1, for every colour format targets can have.
TEST(RenderToTexture, Case17BlendingIntoEveryFormatThenSampling) {
  const char* kEffect = R"(
texture Target : RENDERCOLORTARGET < float2 Dimensions = {64, 48}; string Format = "FORMAT"; >;
sampler TargetSampler = sampler_state { Texture = <Target>; MinFilter = Point; MagFilter = Point;
  MipFilter = None; AddressU = Clamp; AddressV = Clamp; };
float4 ClearColor = {1, 1, 1, 0};
float4 First = {0x10 / 255.0, 0x30 / 255.0, 0, 0x80 / 255.0};
float4 Second = {0x20 / 255.0, 0x10 / 255.0, 0, 0x80 / 255.0};
struct V { float4 pos : POSITION; float2 uv : TEXCOORD0; };
V Full(float3 p : POSITION, float2 uv : TEXCOORD0) { V o; o.pos = float4(p, 1); o.uv = uv; return o; }
V Centre(float3 p : POSITION, float2 uv : TEXCOORD0) { V o; o.pos = float4(p.xy * 0.5, 0, 1); o.uv = uv; return o; }
float4 Constant(uniform float4 c) : COLOR { return c; }
float4 Show(V i) : COLOR { return tex2D(TargetSampler, i.uv); }
technique Main < string Script = "RenderColorTarget0=Target; ClearSetColor=ClearColor; Clear=Color;"
                                 "Pass=First; Pass=Second; RenderColorTarget0=; Pass=Show;"; > {
  pass First < string Script = "Draw=Buffer;"; > { CullMode = None; ZEnable = false;
    AlphaBlendEnable = true; SrcBlend = One; DestBlend = Zero;
    VertexShader = compile vs_2_0 Full(); PixelShader = compile ps_2_0 Constant(First); }
  pass Second < string Script = "Draw=Buffer;"; > { SrcBlend = SrcAlpha; DestBlend = InvSrcAlpha;
    VertexShader = compile vs_2_0 Full(); PixelShader = compile ps_2_0 Constant(Second); }
  pass Show < string Script = "Draw=Buffer;"; > { AlphaBlendEnable = false;
    VertexShader = compile vs_2_0 Centre(); PixelShader = compile ps_2_0 Show(); }
}
)";
  struct Case {
    const char* format;
    uint32_t expected;  // 0x00RRGGBB at (320, 240) of 640x480; here the centre of 64x48
  };
  const Case kCases[] = {
      {"A32B32G32R32F", 0x00182000},
      {"A16B16G16R16F", 0x00182000},
      {"R32F", 0x0018ffff},
      {"R16F", 0x0018ffff},
      {"G32R32F", 0x001820ff},
      {"G16R16F", 0x001820ff},
      {"G16R16", 0x001820ff},
      {"L8", 0x00181818},
      // Formats case 17 does not list, with what their channels give by the same rules.
      {"A8R8G8B8", 0x00182000},
      {"X8R8G8B8", 0x00182000},
      {"A16B16G16R16", 0x00182000},
  };
  int probes = 0;
  for (const Case& c : kCases) {
    auto e = fxr::Effect::from_string("case17.fx", replace_all(kEffect, "FORMAT", c.format));
    ASSERT_TRUE(e) << e.status().text;
    fxr::Renderer r = make_renderer(64, 48);
    fxr::Status s = r.draw(e.value(), "Main", any_mesh(), fxr::identity(), fxr::Camera{});
    ASSERT_TRUE(s) << c.format << ": " << s.text;
    const std::vector<uint8_t> px = r.rgba8();
    const uint8_t* p = &px[size_t(24 * 64 + 32) * 4];
    for (int ch = 0; ch < 3; ++ch) {
      const int want = int((c.expected >> (16 - 8 * ch)) & 0xff);
      EXPECT_LE(std::abs(int(p[ch]) - want), 1)
          << c.format << " channel "
          << "RGB"[ch] << " = " << int(p[ch]) << ", expected " << want;
      ++probes;
    }
    // Outside the centre quad the target keeps the host's clear colour.
    EXPECT_EQ(px[0], 32) << c.format;
  }
  EXPECT_EQ(probes, 33);
}

// Case 17, first half (float_texture_test): a 1x1 R32F texture holding 0.0 reads (0, 1, 1, 1),
// probed 0x0000ffff. Once from a DDS file, once as an R32F render target cleared to 0.
TEST(RenderToTexture, Case17R32FTextureReadsZeroOneOne) {
  TempDir dir("fxr_rtt_r32f");
  // DDS: magic, 124-byte header (caps, height 1, width 1, pitch 4), pixel format FOURCC 114
  // (D3DFMT_R32F), one float 0.0.
  uint32_t header[32] = {};
  header[0] = 0x20534444;  // "DDS "
  header[1] = 124;
  header[2] = 0x1 | 0x2 | 0x4 | 0x1000;  // CAPS, HEIGHT, WIDTH, PIXELFORMAT
  header[3] = 1;
  header[4] = 1;
  header[5] = 4;
  header[19] = 32;   // pixel format size
  header[20] = 0x4;  // DDPF_FOURCC
  header[21] = 114;
  header[27] = 0x1000;  // DDSCAPS_TEXTURE
  const float zero = 0.0f;
  {
    std::ofstream f(dir.path / "r32f.dds", std::ios::binary);
    f.write(reinterpret_cast<const char*>(header), sizeof header);
    f.write(reinterpret_cast<const char*>(&zero), sizeof zero);
  }
  const char* kEffect = R"(
texture FileTexture < string ResourceName = "r32f.dds"; >;
texture Target : RENDERCOLORTARGET < float2 Dimensions = {1, 1}; string Format = "R32F"; >;
sampler FileSampler = sampler_state { Texture = <FileTexture>; MinFilter = Point; MagFilter = Point; };
sampler TargetSampler = sampler_state { Texture = <Target>; MinFilter = Point; MagFilter = Point; };
float4 Zero = {0, 0, 0, 0};
struct V { float4 pos : POSITION; float2 uv : TEXCOORD0; };
V Full(float3 p : POSITION, float2 uv : TEXCOORD0) { V o; o.pos = float4(p, 1); o.uv = uv; return o; }
float4 Sample(V i, uniform sampler2D s) : COLOR { return tex2D(s, i.uv); }
technique FromFile { pass { CullMode = None;
  VertexShader = compile vs_2_0 Full(); PixelShader = compile ps_2_0 Sample(FileSampler); } }
technique FromTarget < string Script = "RenderColorTarget0=Target; ClearSetColor=Zero; Clear=Color;"
                                       "RenderColorTarget0=; Pass=P;"; > {
  pass P < string Script = "Draw=Buffer;"; > { CullMode = None;
    VertexShader = compile vs_2_0 Full(); PixelShader = compile ps_2_0 Sample(TargetSampler); } }
)";
  const fs::path fx_path = dir.path / "r32f.fx";
  {
    std::ofstream f(fx_path);
    f << kEffect;
  }
  auto e = fxr::Effect::from_file(fx_path.string());
  ASSERT_TRUE(e) << e.status().text;
  for (const char* tech : {"FromFile", "FromTarget"}) {
    fxr::Renderer r = make_renderer(64, 48);
    fxr::Status s = r.draw(e.value(), tech, any_mesh(), fxr::identity(), fxr::Camera{});
    ASSERT_TRUE(s) << tech << ": " << s.text;
    const std::vector<uint8_t> px = r.rgba8();
    const uint8_t* p = &px[size_t(24 * 64 + 32) * 4];
    EXPECT_EQ(p[0], 0x00) << tech;
    EXPECT_EQ(p[1], 0xff) << tech;
    EXPECT_EQ(p[2], 0xff) << tech;
    EXPECT_EQ(p[3], 0xff) << tech;
  }
}

// The stored values of every format: a clear and a drawn pixel read back as Direct3D 9
// samples them, rounded as the format rounds (round to nearest for UNORM, half for 16F).
TEST(RenderToTexture, FormatsStoreAndFillChannels) {
  using fxr::raster::ColorFormat;
  const float colour[4] = {0.3f, 0.6f, 0.9f, 0.25f};
  struct Case {
    ColorFormat format;
    float expected[4];
  };
  const float h3 = fxr::raster::round_to_half(0.3f), h6 = fxr::raster::round_to_half(0.6f);
  const float u3 = float(uint32_t(0.3f * 65535.0f + 0.5f)) / 65535.0f,
              u6 = float(uint32_t(0.6f * 65535.0f + 0.5f)) / 65535.0f;
  const float b3 = 77.0f / 255.0f;  // round(0.3 * 255) = 77 (76.5 + 0.5)
  const Case kCases[] = {
      {ColorFormat::R32F, {0.3f, 1, 1, 1}},
      {ColorFormat::G32R32F, {0.3f, 0.6f, 1, 1}},
      {ColorFormat::R16F, {h3, 1, 1, 1}},
      {ColorFormat::G16R16F, {h3, h6, 1, 1}},
      {ColorFormat::G16R16, {u3, u6, 1, 1}},
      {ColorFormat::L8, {b3, b3, b3, 1}},
      {ColorFormat::X8R8G8B8, {b3, 153.0f / 255.0f, 230.0f / 255.0f, 1}},
  };
  for (const Case& c : kCases) {
    fxr::raster::RenderTarget rt(2, 1, c.format);
    rt.clear(colour);
    float got[4];
    rt.read(1, 0, got);
    for (int ch = 0; ch < 4; ++ch)
      EXPECT_EQ(got[ch], c.expected[ch])
          << fxr::raster::color_format_info(c.format).name << " channel " << ch;
  }
  // A UNORM16 value above 1 saturates; a float one does not.
  const float big[4] = {2.5f, -1.0f, 0, 0};
  fxr::raster::RenderTarget unorm(1, 1, ColorFormat::G16R16), flt(1, 1, ColorFormat::G32R32F);
  unorm.clear(big);
  flt.clear(big);
  float a[4], b[4];
  unorm.read(0, 0, a);
  flt.read(0, 0, b);
  EXPECT_EQ(a[0], 1.0f);
  EXPECT_EQ(a[1], 0.0f);
  EXPECT_EQ(b[0], 2.5f);
  EXPECT_EQ(b[1], -1.0f);
}

// A down-sampling chain through targets of three sizes (ViewportRatio) with blending and a
// LoopByCount: the same bytes for 1, 2 and 3 threads and two tile sizes, in the image and in
// every target.
TEST(RenderToTexture, SameBytesForAnyThreadCountAndTileSize) {
  const char* kEffect = R"(
float Script : STANDARDSGLOBAL < string Script = "Technique=Main;"; > = 0.8;
float2 ScreenSize : VIEWPORTPIXELSIZE;
float Passes = 3;
texture Scene : RENDERCOLORTARGET < float2 ViewportRatio = {1, 1}; string Format = "A16B16G16R16F"; >;
texture Half : RENDERCOLORTARGET < float2 ViewportRatio = {0.5, 0.5}; string Format = "A8R8G8B8"; >;
texture Depth : RENDERDEPTHSTENCILTARGET < float2 ViewportRatio = {1, 1}; string Format = "D24S8"; >;
sampler SceneSampler = sampler_state { Texture = <Scene>; MinFilter = Linear; MagFilter = Linear; AddressU = Clamp; AddressV = Clamp; };
sampler HalfSampler = sampler_state { Texture = <Half>; MinFilter = Linear; MagFilter = Linear; AddressU = Clamp; AddressV = Clamp; };
float4 Black = {0, 0, 0, 0};
float OneDepth = 1;
float4x4 Wvp : WORLDVIEWPROJECTION;
struct V { float4 pos : POSITION; float2 uv : TEXCOORD0; };
V Mesh(float3 p : POSITION, float2 uv : TEXCOORD0) { V o; o.pos = mul(float4(p, 1), Wvp); o.uv = uv; return o; }
V Quad(float3 p : POSITION, float2 uv : TEXCOORD0) { V o; o.pos = float4(p, 1); o.uv = uv + 0.5 / ScreenSize; return o; }
float4 Pattern(V i) : COLOR { return float4(frac(i.uv * 7.3), 0.5, 0.7); }
float4 Blur(V i, uniform sampler2D s) : COLOR {
  float2 d = 1.5 / ScreenSize;
  return (tex2D(s, i.uv + d) + tex2D(s, i.uv - d) + tex2D(s, i.uv + d.yx) + tex2D(s, i.uv - d.yx)) * 0.25;
}
technique Main < string Script = "RenderColorTarget0=Scene; RenderDepthStencilTarget=Depth; ClearSetColor=Black;"
    "ClearSetDepth=OneDepth; Clear=Color; Clear=Depth; Pass=Draw; RenderDepthStencilTarget=;"
    "LoopByCount=Passes; Pass=Down; LoopEnd=; RenderColorTarget0=; Pass=Up;"; > {
  pass Draw { CullMode = None; VertexShader = compile vs_3_0 Mesh(); PixelShader = compile ps_3_0 Pattern(); }
  pass Down < string Script = "RenderColorTarget0=Half; Draw=Buffer;"; > { ZEnable = false;
    AlphaBlendEnable = true; SrcBlend = SrcAlpha; DestBlend = InvSrcAlpha;
    VertexShader = compile vs_3_0 Quad(); PixelShader = compile ps_3_0 Blur(SceneSampler); }
  pass Up < string Script = "Draw=Buffer;"; > { AlphaBlendEnable = false;
    VertexShader = compile vs_3_0 Quad(); PixelShader = compile ps_3_0 Blur(HalfSampler); }
}
)";
  auto e = fxr::Effect::from_string("chain.fx", kEffect);
  ASSERT_TRUE(e) << e.status().text;
  auto mesh = fxr::primitive("torus");
  ASSERT_TRUE(mesh);
  std::vector<uint8_t> first_image;
  std::map<std::string, std::vector<float>> first_targets;
  int runs = 0;
  for (unsigned threads : {1u, 2u, 3u})
    for (int tile : {16, 64}) {
      fxr::Renderer r = make_renderer(96, 64, threads, tile);
      fxr::Status s =
          r.draw(e.value(), "", mesh.value(), fxr::identity(), fxr::Camera::default_for(96, 64));
      ASSERT_TRUE(s) << s.text;
      const std::vector<uint8_t> image = r.rgba8();
      std::map<std::string, std::vector<float>> targets;
      for (const fxr::RenderTargetInfo& t : fxr::render_targets(r))
        targets[t.name] = fxr::render_target_pixels(r, t.name).value();
      ASSERT_EQ(targets.size(), 3u);
      EXPECT_EQ(targets["Half"].size(), size_t(48 * 32 * 4));
      if (runs++ == 0) {
        first_image = image;
        first_targets = targets;
        // Something was drawn: the image is not the clear colour everywhere.
        EXPECT_NE(std::count(image.begin(), image.end(), uint8_t(32)), long(image.size() / 2));
        continue;
      }
      EXPECT_EQ(image, first_image) << threads << " threads, tile " << tile;
      for (auto& [name, px] : targets)
        EXPECT_TRUE(std::memcmp(px.data(), first_targets[name].data(), px.size() * 4) == 0)
            << name << ", " << threads << " threads";
    }
}

// Scripts that cannot run are errors with the file, line and column of the Script annotation
// and the command; hints FX Composer used for its scene are warnings.
TEST(RenderToTexture, ScriptErrorsNameTheCommand) {
  const char* kEffect = R"(
texture Target : RENDERCOLORTARGET < float2 Dimensions = {8, 8}; >;
texture Depth : RENDERDEPTHSTENCILTARGET < float2 Dimensions = {8, 8}; >;
float Many = 4096;
float Index = 0;
float4 VS(float3 p : POSITION) : POSITION { return float4(p, 1); }
float4 PS() : COLOR { return 1; }
technique T < string Script = "SCRIPT"; > {
  pass P < string Script = "PASSSCRIPT"; > { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); }
}
)";
  struct Case {
    const char* script;
    const char* pass_script;
    const char* code;  // "" : draws; W...: draws with that warning
    const char* words;
  };
  const Case kCases[] = {
      {"Pass=P;", "Draw=Buffer;", "", ""},
      {"Frobnicate=1; Pass=P;", "Draw=Buffer;", "E6041", "'Frobnicate=1': unknown command"},
      {"RenderColorTarget0=Nope; Pass=P;", "Draw=Buffer;", "E6042",
       "'Nope' is no RENDERCOLORTARGET"},
      {"RenderColorTarget0=Depth; Pass=P;", "Draw=Buffer;", "E6042", "is no RENDERCOLORTARGET"},
      {"RenderDepthStencilTarget=Target; Pass=P;", "Draw=Buffer;", "E6042",
       "is no RENDERDEPTHSTENCILTARGET"},
      {"Pass=Q;", "Draw=Buffer;", "E6042", "has no pass 'Q'"},
      {"Draw=Buffer;", "Draw=Buffer;", "E6041", "Draw is a pass script's command"},
      {"Pass=P;", "Pass=P;", "E6041", "Pass is a technique script's command"},
      {"Pass=P;", "Draw=Triangles;", "E6042", "Draw takes Geometry, Scene or Buffer"},
      {"Clear=Everything; Pass=P;", "Draw=Buffer;", "E6042", "Clear takes Color, Depth or Stencil"},
      {"ClearSetColor=Missing; Pass=P;", "Draw=Buffer;", "E6042", "no numeric parameter"},
      {"RenderColorTarget1=Target; Pass=P;", "Draw=Buffer;", "E9006", "multiple render targets"},
      {"LoopByCount=Missing; Pass=P;", "Draw=Buffer;", "E6041", "LoopByCount without LoopEnd"},
      {"LoopEnd=; Pass=P;", "Draw=Buffer;", "E6041", "LoopEnd without LoopByCount"},
      {"LoopByCount=Many; LoopByCount=Many; LoopByCount=Many; Clear=Color; LoopEnd=; LoopEnd=; "
       "LoopEnd=;",
       "Draw=Buffer;", "E6041", "more than 1048576 commands"},
      {"LoopByCount=Many; LoopGetIndex=Index; LoopEnd=; Pass=P;", "Draw=Buffer;", "", ""},
      {"Pass P;", "Draw=Buffer;", "E6041", "has no '='"},
      {"RenderPort=light0; Pass=P;", "Draw=Buffer;", "W6040", "is ignored"},
  };
  for (const Case& c : kCases) {
    std::string text = replace_all(replace_all(kEffect, "PASSSCRIPT", c.pass_script), "\"SCRIPT\"",
                                   std::string("\"") + c.script + "\"");
    auto e = fxr::Effect::from_string("script.fx", text);
    ASSERT_TRUE(e) << e.status().text;
    fxr::Renderer r = make_renderer(8, 8);
    fxr::Status s = r.draw(e.value(), "T", any_mesh(), fxr::identity(), fxr::Camera{});
    const std::string code = c.code;
    if (code.empty() || code[0] == 'W') {
      EXPECT_TRUE(s) << c.script << " / " << c.pass_script << ": " << s.text;
      if (!code.empty()) {
        EXPECT_NE(s.text.find("warning " + code), std::string::npos) << s.text;
      }
      EXPECT_EQ(r.rgba8()[0], 255) << c.script;  // the quad was drawn
      continue;
    }
    EXPECT_FALSE(s) << c.script;
    EXPECT_NE(s.text.find("error " + code), std::string::npos) << c.script << ": " << s.text;
    EXPECT_NE(s.text.find(c.words), std::string::npos) << c.script << ": " << s.text;
    // At the Script annotation: a technique script on line 8, a pass script on line 9.
    const bool in_pass = std::string(c.script) == "Pass=P;";
    EXPECT_NE(s.text.find(in_pass ? "script.fx:9:" : "script.fx:8:"), std::string::npos) << s.text;
  }
}

// Bad render-target declarations are E6040 at the annotation (fxr::render_targets and draws).
TEST(RenderToTexture, BadDeclarationsAreErrors) {
  struct Case {
    const char* declaration;
    const char* words;
  };
  const Case kCases[] = {
      {"texture T : RENDERCOLORTARGET < string Format = \"DXT1\"; >;",
       "'DXT1' is not a colour format"},
      {"texture T : RENDERDEPTHSTENCILTARGET < string Format = \"A8R8G8B8\"; >;",
       "not a depth format"},
      {"texture T : RENDERDEPTHSTENCILTARGET < string Format = \"D24S8_SHADOWMAP\"; >;",
       "shadow-map depth textures"},
      {"texture T : RENDERCOLORTARGET < float2 Dimensions = {0, 8}; >;", "is not within 1..16384"},
      {"texture T : RENDERCOLORTARGET < float2 Dimensions = {8, 100000}; >;",
       "is not within 1..16384"},
      {"texture T : RENDERCOLORTARGET < float Dimensions = 8; >;", "Dimensions needs two numbers"},
      {"texture T : RENDERCOLORTARGET < int MipLevels = -1; >;", "MipLevels must be 0"},
  };
  for (const Case& c : kCases) {
    std::string text = std::string(c.declaration) + R"(
float4 VS(float3 p : POSITION) : POSITION { return float4(p, 1); }
float4 PS() : COLOR { return 1; }
technique T { pass P < string Script = "Draw=Buffer;"; > { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
)";
    auto e = fxr::Effect::from_string("decl.fx", text);
    ASSERT_TRUE(e) << e.status().text;
    auto listed = fxr::render_targets(e.value(), 64, 64);
    EXPECT_FALSE(listed) << c.declaration;
    EXPECT_NE(listed.status().text.find("decl.fx:1:"), std::string::npos) << listed.status().text;
    EXPECT_NE(listed.status().text.find("error E6040"), std::string::npos) << listed.status().text;
    EXPECT_NE(listed.status().text.find(c.words), std::string::npos) << listed.status().text;
    fxr::Renderer r = make_renderer(8, 8);
    EXPECT_FALSE(r.draw(e.value(), "T", any_mesh(), fxr::identity(), fxr::Camera{}))
        << c.declaration;
  }
}

// The public listing, sizes from Dimensions / ViewportRatio / the viewport, formats by any
// spelling, mip levels; pixels and images of a renderer's targets; an unknown name.
TEST(RenderToTexture, PublicApiListsReadsAndWritesTargets) {
  const char* kEffect = R"(
float Script : STANDARDSGLOBAL < string Script = "Technique=Sel?First:Second;"; > = 0.8;
int Sel = 1;
texture A : RENDERCOLORTARGET < float2 Dimensions = {30, 20}; string Format = "d3dfmt_r32f"; >;
texture B : RenderColorTarget < float2 ViewportRatio = {0.25, 0.5}; string Format = "X8B8G8R8"; int MipLevels = 0; >;
texture C : RENDERCOLORTARGET;
texture D : RENDERDEPTHSTENCILTARGET < string Format = "D24X8"; >;
float4 Green = {0, 1, 0, 1};
float4 VS(float3 p : POSITION) : POSITION { return float4(p, 1); }
float4 PS(uniform float v) : COLOR { return v; }
technique First { pass P < string Script = "Draw=Buffer;"; > { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(0.25); } }
technique Second < string Script = "RenderColorTarget0=B; ClearSetColor=Green; Clear=Color; RenderColorTarget0=; Pass=P;"; > {
  pass P < string Script = "Draw=Buffer;"; > { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(0.75); } }
)";
  auto e = fxr::Effect::from_string("api.fx", kEffect);
  ASSERT_TRUE(e) << e.status().text;
  auto listed = fxr::render_targets(e.value(), 200, 100);
  ASSERT_TRUE(listed) << listed.status().text;
  ASSERT_EQ(listed->size(), 4u);
  const std::vector<fxr::RenderTargetInfo>& t = listed.value();
  EXPECT_EQ(t[0].name, "A");
  EXPECT_EQ(t[0].format, "R32F");
  EXPECT_EQ(t[0].width, 30);
  EXPECT_EQ(t[0].height, 20);
  EXPECT_EQ(t[1].format, "X8R8G8B8");
  EXPECT_EQ(t[1].width, 50);
  EXPECT_EQ(t[1].height, 50);
  EXPECT_EQ(t[1].mip_levels, 6);  // 50 -> 25 -> 12 -> 6 -> 3 -> 1
  EXPECT_EQ(t[2].format, "A8R8G8B8");
  EXPECT_EQ(t[2].width, 200);
  EXPECT_TRUE(t[3].depth);
  EXPECT_EQ(t[3].format, "D24X8");

  fxr::Renderer r = make_renderer(200, 100);
  EXPECT_TRUE(fxr::render_targets(r).empty());
  EXPECT_FALSE(fxr::render_target_pixels(r, "B"));
  // "" takes the technique the global script chooses: Sel = 1 picks Second.
  fxr::Status s = r.draw(e.value(), "", any_mesh(), fxr::identity(), fxr::Camera{});
  ASSERT_TRUE(s) << s.text;
  EXPECT_EQ(r.rgba8()[0], 191);  // 0.75, not First's 0.25
  ASSERT_EQ(fxr::render_targets(r).size(), 4u);
  auto b = fxr::render_target_pixels(r, "B");
  ASSERT_TRUE(b) << b.status().text;
  EXPECT_EQ(b.value()[0], 0.0f);
  EXPECT_EQ(b.value()[1], 1.0f);
  EXPECT_EQ(b.value()[3], 1.0f);  // X8: alpha reads 1
  auto missing = fxr::render_target_pixels(r, "Nope");
  EXPECT_FALSE(missing);
  EXPECT_NE(missing.status().text.find("E6042"), std::string::npos);
  EXPECT_NE(missing.status().text.find("A, B, C, D"), std::string::npos) << missing.status().text;

  TempDir dir("fxr_rtt_api");
  const std::string png = (dir.path / "b.png").string();
  ASSERT_TRUE(fxr::write_render_target_image(r, "B", png));
  auto same = fxr::compare_images(png, png);
  ASSERT_TRUE(same) << same.status().text;
  EXPECT_EQ(same->width, 50);
  EXPECT_EQ(same->height, 50);
  EXPECT_FALSE(fxr::write_render_target_image(r, "B", (dir.path / "b.png").string(), 12));
  EXPECT_FALSE(fxr::write_render_target_image(r, "Nope", (dir.path / "n.png").string()));
  EXPECT_FALSE(fs::exists(dir.path / "n.png"));
  EXPECT_FALSE(
      fxr::write_render_target_image(r, "B", (dir.path / "no" / "such" / "b.png").string()));
}

// Every NVIDIA corpus effect with a Script annotation, drawn on a teapot at 128x128. Texture
// files the corpus does not ship are replaced by a generated 2D image where the parameter is
// 2D; what still fails is counted by reason, so that a regression in scripting shows.
TEST(RenderToTexture, NvidiaCorpusScriptedEffectsRender) {
  const fs::path corpus = fs::path(FXR_SHARED_DIR) / "corpus/fx/wild/nvidia";
  if (!fs::exists(corpus)) GTEST_SKIP() << "no corpus at " << corpus;
  TempDir dir("fxr_rtt_corpus");
  // A stand-in texture: a rendered gradient written as PNG.
  const std::string stand_in = (dir.path / "stand_in.png").string();
  {
    auto e = fxr::Effect::from_string("gradient.fx", R"(
struct V { float4 pos : POSITION; float2 uv : TEXCOORD0; };
V VS(float3 p : POSITION, float2 uv : TEXCOORD0) { V o; o.pos = float4(p, 1); o.uv = uv; return o; }
float4 PS(V i) : COLOR { return float4(i.uv, 1 - i.uv.x, 1); }
technique T { pass { CullMode = None; VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
)");
    ASSERT_TRUE(e);
    fxr::Renderer r = make_renderer(64, 64);
    ASSERT_TRUE(r.draw(e.value(), "T", any_mesh(), fxr::identity(), fxr::Camera{}));
    ASSERT_TRUE(r.write_image(stand_in));
  }
  // A stand-in cube map: DDS, six 4x4 A8R8G8B8 faces, each its own colour.
  const std::string stand_in_cube = (dir.path / "stand_in_cube.dds").string();
  {
    uint32_t header[32] = {};
    header[0] = 0x20534444;  // "DDS "
    header[1] = 124;
    header[2] = 0x1 | 0x2 | 0x4 | 0x8 | 0x1000;  // CAPS, HEIGHT, WIDTH, PITCH, PIXELFORMAT
    header[3] = header[4] = 4;
    header[5] = 16;
    header[19] = 32;
    header[20] = 0x40 | 0x1;  // DDPF_RGB | DDPF_ALPHAPIXELS
    header[22] = 32;
    header[23] = 0x00ff0000;
    header[24] = 0x0000ff00;
    header[25] = 0x000000ff;
    header[26] = 0xff000000;
    header[27] = 0x1000 | 0x8;    // TEXTURE | COMPLEX
    header[28] = 0x200 | 0xfc00;  // CUBEMAP and all six faces
    std::ofstream f(stand_in_cube, std::ios::binary);
    f.write(reinterpret_cast<const char*>(header), sizeof header);
    const uint32_t colours[6] = {0xff804040, 0xff408040, 0xff404080,
                                 0xff808040, 0xff408080, 0xff804080};
    for (uint32_t c : colours)
      for (int i = 0; i < 16; ++i) f.write(reinterpret_cast<const char*>(&c), 4);
  }
  auto teapot = fxr::primitive("teapot");
  ASSERT_TRUE(teapot);
  int scripted = 0, rendered = 0, varied_images = 0;
  std::string uniform_list;
  std::map<std::string, int> failures;  // error code -> effects
  std::string failed_list;
  for (const auto& entry : fs::directory_iterator(corpus)) {
    if (entry.path().extension() != ".fx") continue;
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("Script") == std::string::npos) continue;
    auto e = fxr::Effect::from_file(entry.path().string());
    ASSERT_TRUE(e) << entry.path() << ": " << e.status().text;
    bool has_script = false;
    for (const fxr::TechniqueInfo& t : e->techniques())
      for (const fxr::AnnotationInfo& a : t.annotations) has_script |= a.name == "Script";
    for (const fxr::ParameterInfo& p : e->parameters())
      for (const fxr::AnnotationInfo& a : p.annotations) has_script |= a.name == "Script";
    if (!has_script) continue;
    ++scripted;
    for (const fxr::ParameterInfo& p : e->parameters()) {
      if (p.type.rfind("texture", 0) != 0 || p.type == "texture3D") continue;
      for (const fxr::AnnotationInfo& a : p.annotations) {
        if (a.name != "ResourceName" || a.text.empty()) continue;
        std::string rel = a.text;
        std::replace(rel.begin(), rel.end(), '\\', '/');
        if (fs::exists(corpus / rel)) continue;
        std::string type = p.type == "textureCUBE" ? "Cube" : "2D";
        for (const fxr::AnnotationInfo& k : p.annotations)
          if (k.name == "ResourceType" || k.name == "TextureType") type = k.text;
        if (type == "2D" || type == "Cube" || type == "CUBE") {
          EXPECT_TRUE(e->set_texture_file(p.name, type == "2D" ? stand_in : stand_in_cube));
        }
      }
    }
    fxr::Renderer r = make_renderer(128, 128);
    fxr::Status s =
        r.draw(e.value(), "", teapot.value(), fxr::identity(), fxr::Camera::default_for(128, 128));
    if (s) {
      ++rendered;
      // Drawn, not just cleared: the image has more than one colour.
      const std::vector<uint8_t> px = r.rgba8();
      bool varied = false;
      for (size_t i = 4; i < px.size() && !varied; i += 4)
        varied = std::memcmp(&px[i], &px[0], 3) != 0;
      if (varied) {
        ++varied_images;
      } else {
        uniform_list += " " + entry.path().filename().string();
      }
      continue;
    }
    std::string code = "?", message;
    for (const fxr::Diagnostic& d : s.diagnostics)
      if (d.severity == fxr::Severity::Error) {
        code = d.code;
        message = d.message;
        break;
      }
    ++failures[code];
    failed_list += "\n  " + entry.path().filename().string() + " " + code + ": " + message;
  }
  // Measured: 43 scripted effects; 40 render (post_deepMask and post_toonShadow have passes
  // with a vertex shader and the fixed-function pixel stage). The rest, each with a clear
  // error: shadow-map depth formats (D24S8_SHADOWMAP, E6040: 2), multiple render targets
  // (E9006: 1).
  EXPECT_EQ(scripted, 43);
  EXPECT_GE(rendered, 40) << "failed:" << failed_list;
  // All but paint_brush.fx (it paints where a mouse drags; without one it shows its clear).
  EXPECT_GE(varied_images, 39) << "one colour:" << uniform_list;
  EXPECT_LE(failures["E6040"], 2);
  EXPECT_EQ(failures["E9005"], 0);
  EXPECT_LE(failures["E9006"], 1);
  for (const auto& [code, n] : failures)
    EXPECT_TRUE(code == "E6040" || code == "E9005" || code == "E9006")
        << code << " x" << n << ":" << failed_list;
  std::printf(
      "[ corpus ] %d scripted, %d rendered, %d of them not one colour (uniform:%s); failed:%s\n",
      scripted, rendered, varied_images, uniform_list.c_str(), failed_list.c_str());
}

// The command line: `fxr info` lists the render targets, `fxr render --dump-targets DIR` writes
// each one as DIR/NAME.png next to the image.
TEST(RenderToTexture, CliListsAndDumpsTargets) {
  const fs::path bloom = fs::path(FXR_SHARED_DIR) / "corpus/fx/wild/nvidia/post_bloom.fx";
  if (!fs::exists(bloom)) GTEST_SKIP() << "no corpus at " << bloom;
  auto info = fxr_cli_test::run_fxr("info " + bloom.string());
  EXPECT_EQ(info.status, 0) << info.output;
  EXPECT_NE(info.output.find("render targets (for a 512x512 viewport):"), std::string::npos)
      << info.output;
  EXPECT_NE(info.output.find("gDownsampleTex: colour A8R8G8B8 128x128, 1 level(s)"),
            std::string::npos);
  EXPECT_NE(info.output.find("gDepthBuffer: depth D24S8 512x512"), std::string::npos);
  TempDir dir("fxr_rtt_cli");
  const fs::path out = dir.path / "targets";
  auto render =
      fxr_cli_test::run_fxr("render " + bloom.string() + " --primitive teapot --size 64x64 -o " +
                            (dir.path / "bloom.png").string() + " --dump-targets " + out.string());
  EXPECT_EQ(render.status, 0) << render.output;
  for (const char* name : {"gSceneTexture", "gDepthBuffer", "gDownsampleTex", "gHBlurTex",
                           "gFinalBlurTex", "gDownDepthBuffer"})
    EXPECT_TRUE(fs::exists(out / (std::string(name) + ".png"))) << name;
  auto small = fxr::compare_images((out / "gFinalBlurTex.png").string(),
                                   (out / "gFinalBlurTex.png").string());
  ASSERT_TRUE(small) << small.status().text;
  EXPECT_EQ(small->width, 16);  // a quarter of 64
}

}  // namespace
