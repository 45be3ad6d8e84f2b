// The public API (include/fxr/fxr.h): every function, including its errors on bad input.
#include <fxr/fxr.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace {

const char* kEffect = R"(
float4x4 WVP : WorldViewProjection;
float4 Colour : Diffuse < string UIName = "Colour"; > = {1, 0.5, 0.25, 1};
float4 VS(float4 p : POSITION) : POSITION { return mul(p, WVP); }
float4 PS() : COLOR { return Colour; }
technique T { pass P { CullMode = None; VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
technique U { pass Q { CullMode = None; ZEnable = false; VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
)";

fxr::Mesh triangle() {
  auto m = fxr::Mesh::from_streams({{"POSITION", 3, {-0.5f, -0.5f, 0.5f, 0.0f, 0.5f, 0.5f, 0.5f, -0.5f, 0.5f}}});
  EXPECT_TRUE(m) << m.status().text;
  return m.value();
}

}  // namespace

TEST(Api, EffectFromStringListsParametersAndTechniques) {
  auto e = fxr::Effect::from_string("api.fx", kEffect);
  ASSERT_TRUE(e) << e.status().text;
  auto params = e->parameters();
  ASSERT_EQ(params.size(), 2u);
  EXPECT_EQ(params[1].name, "Colour");
  EXPECT_EQ(params[1].semantic, "Diffuse");
  EXPECT_EQ(params[1].type, "float4");
  EXPECT_EQ(params[1].value, (std::vector<float>{1, 0.5f, 0.25f, 1}));
  ASSERT_EQ(params[1].annotations.size(), 1u);
  EXPECT_EQ(params[1].annotations[0].text, "Colour");
  auto techs = e->techniques();
  ASSERT_EQ(techs.size(), 2u);
  EXPECT_EQ(techs[0].name, "T");
  EXPECT_EQ(techs[0].passes[0].pixel_shader, "ps_2_0 PS");
}

TEST(Api, EffectErrorsAreValuesWithLocations) {
  auto e = fxr::Effect::from_string("broken.fx", "float4 x = ;\n");
  ASSERT_FALSE(e);
  ASSERT_FALSE(e.status().diagnostics.empty());
  const fxr::Diagnostic& d = e.status().diagnostics[0];
  EXPECT_EQ(d.file, "broken.fx");
  EXPECT_EQ(d.line, 1);
  EXPECT_EQ(d.column, 12);
  EXPECT_EQ(d.code, "E2002");
  EXPECT_NE(e.status().text.find("broken.fx:1:12: error E2002"), std::string::npos);
  auto missing = fxr::Effect::from_file("/nonexistent/x.fx");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.status().diagnostics[0].code, "E6001");
}

TEST(Api, SetBySemanticAndNameChecksTypes) {
  auto e = fxr::Effect::from_string("api.fx", kEffect);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->set("Colour", {0, 1, 0, 1}));
  EXPECT_EQ(e->parameters()[1].value, (std::vector<float>{0, 1, 0, 1}));
  EXPECT_TRUE(e->set_by_semantic("diffuse", {0, 0, 1, 1}));
  EXPECT_EQ(e->parameters()[1].value, (std::vector<float>{0, 0, 1, 1}));
  fxr::Status bad = e->set("Colour", {1, 2});
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.diagnostics[0].code, "E6011");
  EXPECT_EQ(e->set("Nope", {1}).diagnostics[0].code, "E6010");
  EXPECT_EQ(e->set_by_semantic("Nothing", {1}).diagnostics[0].code, "E6010");
}

TEST(Api, DumpGivesBytecodeAndIrOrErrors) {
  auto e = fxr::Effect::from_string("api.fx", kEffect);
  ASSERT_TRUE(e);
  auto bc = e->dump("T", "P", "bytecode");
  ASSERT_TRUE(bc) << bc.status().text;
  EXPECT_NE(bc.value().find("ps_2_0 PS()"), std::string::npos);
  auto ir = e->dump("T", "", "ir");
  ASSERT_TRUE(ir);
  EXPECT_NE(ir.value().find("dce:"), std::string::npos);
  EXPECT_EQ(e->dump("X", "", "ir").status().diagnostics[0].code, "E4008");
  EXPECT_EQ(e->dump("T", "Z", "ir").status().diagnostics[0].code, "E4008");
  EXPECT_EQ(e->dump("T", "", "asm").status().diagnostics[0].code, "E6004");
}

TEST(Api, MeshFromStreamsValidates) {
  EXPECT_EQ(fxr::Mesh::from_streams({{"POSITION", 3, {0, 0, 0, 1}}}).status().diagnostics[0].code, "E6012");
  EXPECT_EQ(fxr::Mesh::from_streams({{"POSITION", 5, {0, 0, 0, 0, 0}}}).status().diagnostics[0].code, "E6012");
  EXPECT_EQ(fxr::Mesh::from_streams({{"NORMAL", 3, {0, 0, 1}}}).status().diagnostics[0].code, "E6012");
  EXPECT_EQ(fxr::Mesh::from_streams({{"POSITION", 3, {0, 0, 0}}, {"NORMAL", 3, {0, 0, 1, 0, 0, 1}}})
                .status().diagnostics[0].code, "E6012");
  EXPECT_EQ(fxr::Mesh::from_streams({{"POSITION", 3, {0, 0, 0, 1, 0, 0, 0, 1, 0}}}, {0, 1, 5}).status().diagnostics[0].code,
            "E6012");
  EXPECT_EQ(fxr::Mesh::from_streams({{"FOG", 1, {0}}}).status().diagnostics[0].code, "E6003");
  auto ok = fxr::Mesh::from_streams({{"POSITION", 3, {0, 0, 0, 1, 0, 0, 0, 1, 0}}, {"TEXCOORD0", 2, {0, 0, 1, 0, 0, 1}}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->vertex_count(), 3u);
  EXPECT_EQ(ok->triangle_count(), 1u);
}

TEST(Api, PrimitivesAndScenes) {
  auto s = fxr::primitive("sphere");
  ASSERT_TRUE(s);
  EXPECT_GT(s->triangle_count(), 100u);
  EXPECT_EQ(fxr::primitive("dodecahedron").status().diagnostics[0].code, "E6004");
  auto missing = fxr::load_scene("/nonexistent/scene.glb");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.status().diagnostics[0].code, "E6001");
}

TEST(Api, RendererDrawsAndReadsBackPixelsAndDepth) {
  auto e = fxr::Effect::from_string("api.fx", kEffect);
  ASSERT_TRUE(e);
  fxr::RenderOptions o;
  o.width = 64;
  o.height = 48;
  auto r = fxr::Renderer::create(o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->width(), 64);
  EXPECT_EQ(r->height(), 48);
  fxr::Camera cam;  // identity: positions are clip space
  fxr::DrawTimings t;
  fxr::Status s = r->draw(e.value(), "T", triangle(), fxr::identity(), cam, &t);
  ASSERT_TRUE(s) << s.text;
  EXPECT_EQ(t.triangles, 1u);
  auto px = r->rgba8();
  ASSERT_EQ(px.size(), 64u * 48u * 4u);
  const uint8_t* c = &px[(24 * 64 + 32) * 4];
  EXPECT_EQ(c[0], 255);
  EXPECT_EQ(c[1], 128);
  EXPECT_EQ(c[2], 64);
  const uint8_t* corner = &px[0];
  EXPECT_EQ(corner[0], 32);  // the clear colour
  EXPECT_EQ(corner[2], 64);
  auto depth = r->depth();
  EXPECT_NEAR(depth[24 * 64 + 32], 0.5f, 1e-6f);
  EXPECT_EQ(depth[0], 1.0f);
  auto f = r->rgba_float();
  EXPECT_FLOAT_EQ(f[(24 * 64 + 32) * 4 + 0], 1.0f);
  r->clear();
  EXPECT_EQ(r->rgba8()[(24 * 64 + 32) * 4], 32);
  EXPECT_EQ(r->draw(e.value(), "Nope", triangle(), fxr::identity(), cam).diagnostics[0].code, "E4008");
}

TEST(Api, RendererOptionsAreChecked) {
  fxr::RenderOptions o;
  o.width = 0;
  EXPECT_EQ(fxr::Renderer::create(o).status().diagnostics[0].code, "E6004");
  o.width = 16;
  o.tile_size = 12;
  EXPECT_EQ(fxr::Renderer::create(o).status().diagnostics[0].code, "E6004");
  o.tile_size = 16;
  o.float_target = true;
  o.depth_d32f = true;
  auto r = fxr::Renderer::create(o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->rgba_float().size(), 16u * 512u * 4u);
  EXPECT_TRUE(fxr::simd_supported(fxr::Simd::Scalar));
  EXPECT_STREQ(fxr::simd_name(fxr::Simd::Scalar), "scalar");
}

TEST(Api, WriteImageIsAtomicAndReportsErrors) {
  fxr::RenderOptions o;
  o.width = 8;
  o.height = 8;
  auto r = fxr::Renderer::create(o);
  ASSERT_TRUE(r);
  auto dir = std::filesystem::temp_directory_path() / "fxr_api_test";
  std::filesystem::create_directories(dir);
  EXPECT_TRUE(r->write_image((dir / "a.png").string()));
  EXPECT_TRUE(std::filesystem::exists(dir / "a.png"));
  fxr::Status bad = r->write_image("/nonexistent/dir/x.png");
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.diagnostics[0].code, "E6005");
  std::filesystem::remove_all(dir);
}

TEST(Api, MatrixHelpersFollowD3dx) {
  fxr::Matrix m = fxr::multiply(fxr::scaling(2, 3, 4), fxr::translation(1, 2, 3));
  EXPECT_EQ(m[0], 2.0f);
  EXPECT_EQ(m[5], 3.0f);
  EXPECT_EQ(m[12], 1.0f);  // translation in the last row
  EXPECT_EQ(m[14], 3.0f);
  fxr::Camera c = fxr::Camera::default_for(512, 512);
  EXPECT_EQ(c.view[14], 3.0f);  // eye at z = -3: -dot(z, eye) = 3
  EXPECT_EQ(c.projection[11], 1.0f);
  fxr::Matrix rx = fxr::rotation_x(1.5707963f);
  EXPECT_NEAR(rx[6], 1.0f, 1e-6f);
  fxr::Matrix ry = fxr::rotation_y(0.0f);
  EXPECT_EQ(ry, fxr::identity());
  fxr::Matrix la = fxr::look_at_lh({0, 0, -3}, {0, 0, 0}, {0, 1, 0});
  EXPECT_EQ(la, c.view);
  fxr::Matrix p = fxr::perspective_fov_lh(0.785398163f, 1.0f, 0.1f, 100.0f);
  EXPECT_EQ(p, c.projection);
  fxr::set_float_environment();
}

namespace {

// Layers as blend.fx draws them, plus a second pass that tests depth against what the first
// wrote, and a fixed-function pass between shader passes (drawn at once, in order).
const char* kLayers = R"(
float4x4 WVP : WorldViewProjection;
float4 LayerColor = {1, 1, 1, 0.25};
float Shift = 0;
struct V { float4 p : POSITION; float2 uv : TEXCOORD0; };
V VS(float4 p : POSITION, float2 uv : TEXCOORD0) { V o; o.p = mul(p, WVP); o.p.x += Shift * o.p.w; o.uv = uv; return o; }
float4 PS(float2 uv : TEXCOORD0) : COLOR { return float4(LayerColor.rgb * (0.5 + 0.5 * uv.x), LayerColor.a); }
float4 Flat() : COLOR { return float4(0.1, 0.9, 0.2, 0.5); }
technique Blend { pass P0 { ZEnable = TRUE; ZWriteEnable = FALSE; ZFunc = LESSEQUAL; CullMode = NONE;
  AlphaBlendEnable = TRUE; SrcBlend = SRCALPHA; DestBlend = INVSRCALPHA;
  VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
technique Mixed {
  pass P0 { ZEnable = TRUE; ZWriteEnable = TRUE; ZFunc = LESS; CullMode = NONE; AlphaBlendEnable = TRUE;
    SrcBlend = SRCALPHA; DestBlend = INVSRCALPHA; VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); }
  pass P1 { ZFunc = LESSEQUAL; SrcBlend = ONE; DestBlend = ONE; VertexShader = compile vs_2_0 VS();
    PixelShader = compile ps_2_0 Flat(); }
  pass P2 { ZFunc = LESSEQUAL; VertexShader = NULL; PixelShader = NULL; ColorOp[0] = SELECTARG1;
    ColorArg1[0] = DIFFUSE; AlphaOp[0] = SELECTARG1; AlphaArg1[0] = DIFFUSE; }
}
)";

struct Layer {
  fxr::Matrix world;
  std::vector<float> colour, shift;
};

std::vector<Layer> layers(int n) {
  std::vector<Layer> out;
  for (int i = 0; i < n; ++i) {
    const float t = float(i) / float(n);
    const float z = 0.5f - 0.4f * t;
    out.push_back(
        {fxr::multiply(fxr::scaling(0.6f + 0.3f * t, 0.5f + 0.4f * t, 1.0f),
                       fxr::translation(0.0f, 0.0f, z)),
         {0.5f + 0.5f * std::cos(6.2831853f * t), 0.25f + 0.5f * t, 1.0f - t, 0.2f + 0.6f * t},
         {0.3f * t - 0.15f}});
  }
  return out;
}

struct Frame {
  std::vector<uint8_t> rgba;
  std::vector<float> depth;
};

// The layers drawn with Effect::set between draws, or in one draw with per-item parameters.
Frame draw_layers(const std::string& technique, int n, bool items, unsigned threads, int tile) {
  auto e = fxr::Effect::from_string("layers.fx", kLayers);
  EXPECT_TRUE(e) << e.status().text;
  fxr::RenderOptions o;
  o.width = 96;
  o.height = 80;
  o.threads = threads;
  o.tile_size = tile;
  auto r = fxr::Renderer::create(o);
  EXPECT_TRUE(r) << r.status().text;
  auto quad = fxr::primitive("quad");
  EXPECT_TRUE(quad) << quad.status().text;
  const fxr::Camera cam = fxr::Camera::default_for(o.width, o.height);
  const std::vector<Layer> ls = layers(n);
  if (items) {
    std::vector<fxr::DrawItem> list;
    for (const Layer& l : ls)
      list.push_back({&quad.value(), l.world, {{"LayerColor", l.colour}, {"Shift", l.shift}}});
    fxr::Status st = r->draw(e.value(), technique, list, cam);
    EXPECT_TRUE(st) << st.text;
    // The effect's own values are back.
    for (const fxr::ParameterInfo& p : e->parameters()) {
      if (p.name == "LayerColor") {
        EXPECT_EQ(p.value, (std::vector<float>{1, 1, 1, 0.25f}));
      }
    }
  } else {
    for (const Layer& l : ls) {
      EXPECT_TRUE(e->set("LayerColor", l.colour));
      EXPECT_TRUE(e->set("Shift", l.shift));
      fxr::Status st = r->draw(e.value(), technique, quad.value(), l.world, cam);
      EXPECT_TRUE(st) << st.text;
    }
  }
  return Frame{r->rgba8(), r->depth()};
}

}  // namespace

TEST(Api, DrawItemsWithParametersMatchSeparateDraws) {
  for (const char* technique : {"Blend", "Mixed"}) {
    const Frame one = draw_layers(technique, 16, false, 1, 64);
    for (unsigned threads : {1u, 2u}) {
      for (int tile : {16, 64}) {
        const Frame many = draw_layers(technique, 16, true, threads, tile);
        EXPECT_EQ(many.rgba, one.rgba) << technique << " threads " << threads << " tile " << tile;
        EXPECT_EQ(many.depth, one.depth) << technique << " threads " << threads << " tile " << tile;
      }
    }
  }
  // More items than the renderer queues and distinct values for more shaders than its compile
  // cache keeps (it is cleared while earlier items still wait to be rasterized).
  const Frame one = draw_layers("Blend", 300, false, 2, 64);
  const Frame many = draw_layers("Blend", 300, true, 2, 64);
  EXPECT_EQ(many.rgba, one.rgba);
  const Frame empty = draw_layers("Blend", 0, true, 2, 64);
  EXPECT_NE(empty.rgba, one.rgba);
}

TEST(Api, DrawItemsCheckTheirParameters) {
  auto e = fxr::Effect::from_string("layers.fx", kLayers);
  ASSERT_TRUE(e) << e.status().text;
  auto r = fxr::Renderer::create({});
  ASSERT_TRUE(r);
  auto quad = fxr::primitive("quad");
  ASSERT_TRUE(quad);
  const fxr::Camera cam = fxr::Camera::default_for(512, 512);
  fxr::Status st =
      r->draw(e.value(), "", {fxr::DrawItem{&quad.value(), fxr::identity(), {{"Nope", {1}}}}}, cam);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.diagnostics[0].code, "E6010");
  st = r->draw(e.value(), "",
               {fxr::DrawItem{&quad.value(), fxr::identity(), {{"LayerColor", {1, 2}}}}}, cam);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.diagnostics[0].code, "E6011");
  st = r->draw(e.value(), "", {fxr::DrawItem{nullptr, fxr::identity(), {}}}, cam);
  ASSERT_FALSE(st);
  EXPECT_EQ(r->rgba8(), fxr::Renderer::create({}).value().rgba8());  // nothing was drawn
}
