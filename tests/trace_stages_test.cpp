// The stages of one frame (include/fxr/trace.h, `fxr stages`), one vertex (`fxr trace-vertex`)
// and stepping through shaders (`fxr debug`): what each shows is what the render computed.
#include <fxr/trace.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "cli_support.h"

namespace {

const char* kEffect = R"(
float4x4 WVP : WorldViewProjection;
struct VOut { float4 p : POSITION; float4 c : COLOR0; float2 uv : TEXCOORD0; };
VOut VS(float4 p : POSITION, float4 c : COLOR0) {
  VOut o;
  o.p = float4(p.xyz, 1) * (1 + p.z);
  o.c = c;
  o.uv = p.xy;
  return o;
}
float4 PS(float4 c : COLOR0, float2 uv : TEXCOORD0) : COLOR {
  float d = ddx(uv.x) * 100;
  return float4(c.rgb * saturate(uv.x + 1), d);
}
float4 PSCut(float4 c : COLOR0) : COLOR { clip(c.g - 0.5); return c; }
technique T { pass P { CullMode = CCW; VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 PS(); } }
technique Cut { pass P { CullMode = None; VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 PSCut(); } }
)";

constexpr int kSize = 32;

fxr::Effect effect() {
  auto e = fxr::Effect::from_string("stages.fx", kEffect);
  EXPECT_TRUE(e) << e.status().text;
  return std::move(e.value());
}

// Two overlapping triangles, one counter-clockwise (culled by CCW) and one crossing the near
// plane (clipped); one green enough to survive PSCut, one not.
fxr::Mesh scene() {
  std::vector<float> p = {
      -1,    -1,    0.5f,  -1,    1,    0.5f, 1,    -1,    0.5f,   // lower-left half, front
      -0.5f, -0.5f, -0.4f, -0.5f, 1,    0.3f, 1,    -0.5f, 0.3f,   // crosses z = 0, front
      0.5f,  0.5f,  0.2f,  0.9f,  0.5f, 0.2f, 0.5f, 0.9f,  0.2f};  // counter-clockwise
  std::vector<float> c = {1, 0.8f, 0, 1,    1, 0.8f, 0, 1, 1, 0.8f, 0, 1, 0, 0.2f, 1, 1, 0, 0.2f,
                          1, 1,    0, 0.2f, 1, 1,    1, 1, 1, 1,    1, 1, 1, 1,    1, 1, 1, 1};
  auto m = fxr::Mesh::from_streams({{"POSITION", 3, p}, {"COLOR0", 4, c}});
  EXPECT_TRUE(m) << m.status().text;
  return m.value();
}

fxr::Renderer renderer() {
  fxr::RenderOptions o;
  o.width = o.height = kSize;
  o.threads = 2;
  o.tile_size = 8;
  auto r = fxr::Renderer::create(o);
  EXPECT_TRUE(r) << r.status().text;
  return std::move(r.value());
}

const fxr::StageImage& stage(const std::vector<fxr::StageImage>& s, const std::string& name) {
  for (const fxr::StageImage& i : s)
    if (i.name == name) return i;
  ADD_FAILURE() << "no stage " << name;
  return s.front();
}

bool white(const fxr::StageImage& s, int x, int y) {
  const uint8_t* p = &s.rgba[(size_t(y) * size_t(s.width) + size_t(x)) * 4];
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

bool same_bits(float a, float b) {
  return std::memcmp(&a, &b, 4) == 0;
}

}  // namespace

TEST(TraceStages, ImagesShowWhatTheRenderComputed) {
  fxr::Effect e = effect();
  const fxr::Mesh m = scene();
  fxr::Renderer plain = renderer();
  ASSERT_TRUE(plain.draw(e, "T", m, fxr::identity(), fxr::Camera{}));
  fxr::Renderer r = renderer();
  ASSERT_TRUE(fxr::begin_stage_capture(r));
  EXPECT_FALSE(fxr::begin_stage_capture(r));  // one trace at a time
  ASSERT_TRUE(r.draw(e, "T", m, fxr::identity(), fxr::Camera{}));
  auto stages = fxr::end_stage_capture(r);
  ASSERT_TRUE(stages) << stages.status().text;
  EXPECT_FALSE(fxr::end_stage_capture(r));
  EXPECT_EQ(r.rgba8(), plain.rgba8());
  const std::vector<fxr::StageImage>& s = stages.value();
  ASSERT_EQ(s.size(), 10u);
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s[i].name.substr(0, 2), (i < 9 ? "0" : "") + std::to_string(i + 1));
    EXPECT_EQ(s[i].rgba.size(), size_t(kSize) * kSize * 4);
    EXPECT_FALSE(s[i].caption.empty());
    EXPECT_FALSE(s[i].section.empty());
  }
  // Coverage is white exactly where the final image differs from the clear colour (an opaque
  // draw of colours unlike the clear colour), and the final stage is the image.
  const std::vector<uint8_t> image = plain.rgba8();
  const fxr::StageImage& coverage = stage(s, "06-coverage");
  const fxr::StageImage& final_image = stage(s, "10-final");
  const fxr::StageImage& depth = stage(s, "07-depth");
  int covered = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const size_t i = (size_t(y) * kSize + size_t(x)) * 4;
      const bool drawn = image[i] != 32 || image[i + 1] != 32 || image[i + 2] != 64;
      EXPECT_EQ(white(coverage, x, y), drawn) << x << "," << y;
      for (int c = 0; c < 3; ++c) EXPECT_EQ(final_image.rgba[i + size_t(c)], image[i + size_t(c)]);
      const bool has_depth = depth.rgba[i] != 0;
      EXPECT_EQ(has_depth, drawn);
      covered += drawn;
    }
  EXPECT_GT(covered, 100);
  // The clipper made vertices (the second triangle crosses z = 0), and one triangle was culled.
  EXPECT_EQ(stage(s, "03-clipped").caption.find("none in this frame"), std::string::npos);
  const fxr::StageImage& culled = stage(s, "04-culled");
  bool red = false;
  for (size_t i = 0; i < culled.rgba.size(); i += 4)
    red = red || (culled.rgba[i] == 150 && culled.rgba[i + 1] == 55);
  EXPECT_TRUE(red);
  // Overdraw: where the two front triangles overlap, two fragments.
  const fxr::StageImage& over = stage(s, "08-overdraw");
  const uint8_t* p =
      &over.rgba[(size_t(12) * kSize + 10) * 4];  // inside both, clear of the clipped corner
  EXPECT_EQ(p[1], 200);                           // green: 2
  EXPECT_FALSE(fxr::write_stage_image(fxr::StageImage{}, "/tmp/never.png"));
}

TEST(TraceStages, VertexTraceIsTheVertexShadersResult) {
  fxr::Effect e = effect();
  const fxr::Mesh m = scene();
  fxr::Renderer r = renderer();
  ASSERT_TRUE(fxr::begin_vertex_trace(r, 3));
  ASSERT_TRUE(r.draw(e, "T", m, fxr::identity(), fxr::Camera{}));
  auto t = fxr::end_vertex_trace(r);
  ASSERT_TRUE(t) << t.status().text;
  ASSERT_EQ(t.value().size(), 1u);
  const fxr::VertexTrace& v = t.value()[0];
  // Vertex 3 is (-0.5, -0.5, -0.4): clip = (p, 1) * 0.6, outside the near plane.
  const float s = 1.0f + -0.4f;
  EXPECT_TRUE(same_bits(v.clip[0], -0.5f * s));
  EXPECT_TRUE(same_bits(v.clip[2], -0.4f * s));
  EXPECT_TRUE(same_bits(v.clip[3], s));
  EXPECT_FALSE(v.inside);
  bool near_out = false;
  for (const fxr::ClipTest& c : v.clip_tests)
    near_out = near_out || (c.plane == "near z >= 0" && !c.inside);
  EXPECT_TRUE(near_out);
  ASSERT_TRUE(v.projected);
  EXPECT_TRUE(same_bits(v.ndc[0], v.clip[0] / v.clip[3]));
  // x = (ndc + 1) * 16 pixels, in 1/256 pixel.
  EXPECT_EQ(v.fixed_x, int32_t(std::lrint((v.ndc[0] + 1.0f) * 16.0f * 256.0f)));
  ASSERT_GE(v.inputs.size(), 4u);
  EXPECT_EQ(v.inputs[0].name, "POSITION0.x");
  EXPECT_EQ(v.inputs[0].value, -0.5f);
  EXPECT_NE(
      fxr::format_vertex_trace(t.value(), fxr::DescribeFormat::Json).find("\"inside\": false"),
      std::string::npos);
  EXPECT_FALSE(fxr::end_vertex_trace(r));
}

TEST(TraceStages, DebugStepsGiveTheRendersValues) {
  fxr::Effect e = effect();
  const fxr::Mesh m = scene();
  for (const char* tech : {"T", "Cut"}) {
    for (int y = 2; y < kSize; y += 6) {
      for (int x = 1; x < kSize; x += 6) {
        fxr::Renderer r = renderer();
        ASSERT_TRUE(fxr::begin_pixel_debug(r, x, y));
        ASSERT_TRUE(r.draw(e, tech, m, fxr::identity(), fxr::Camera{}));
        auto runs = fxr::end_shader_debug(r);
        ASSERT_TRUE(runs);
        for (const fxr::ShaderDebug& d : runs.value()) {
          EXPECT_TRUE(d.matches_render) << tech << " " << x << "," << y;
          EXPECT_FALSE(d.steps.empty());
          EXPECT_EQ(d.helper_lanes >> d.lane & 1u, 0u);
        }
      }
    }
  }
  fxr::Renderer r = renderer();
  ASSERT_TRUE(fxr::begin_vertex_debug(r, 4));
  ASSERT_TRUE(r.draw(e, "T", m, fxr::identity(), fxr::Camera{}));
  auto runs = fxr::end_shader_debug(r);
  ASSERT_TRUE(runs);
  ASSERT_EQ(runs.value().size(), 1u);
  EXPECT_TRUE(runs.value()[0].matches_render);
  const std::string text = fxr::format_shader_debug(runs.value(), fxr::DescribeFormat::Text);
  EXPECT_NE(text.find("stages.fx:"), std::string::npos) << text;
  EXPECT_NE(text.find("bit for bit"), std::string::npos);
}

TEST(TraceStages, CommandsWriteImagesPagesAndTraces) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("fxr_stages_" + std::to_string(::getpid()));
  const std::string fx = std::string(FXR_SOURCE_DIR) + "/examples/phong_pixel.fx";
  auto r = fxr_cli_test::run_fxr("stages " + fx + " --size 96x96 -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(dir / "index.html");
  const std::string html((std::istreambuf_iterator<char>(in)), {});
  size_t last = 0;
  for (const char* name :
       {"01-object-space", "02-clip-space", "03-clipped", "04-culled", "05-raster-grid",
        "06-coverage", "07-depth", "08-overdraw", "09-pixel-shader", "10-final"}) {
    EXPECT_TRUE(fs::exists(dir / (std::string(name) + ".png"))) << name;
    const size_t at = html.find(std::string("src=\"") + name + ".png\"");
    ASSERT_NE(at, std::string::npos) << name;
    EXPECT_GT(at, last) << name << " out of order";
    last = at;
  }
  EXPECT_NE(html.find("Tutorial section 2.3 Back Face Culling, z-Buffer"), std::string::npos);
  fs::remove_all(dir);

  auto px = fxr_cli_test::run_fxr("pixel " + fx + " --size 64x64 --at 32,32 --json");
  ASSERT_EQ(px.status, 0) << px.output;
  EXPECT_NE(px.output.find("\"fate\": \"written\""), std::string::npos) << px.output;
  EXPECT_EQ(fxr_cli_test::run_fxr("pixel " + fx + " --size 64x64 --at 64,0").status, 2);
  EXPECT_EQ(fxr_cli_test::run_fxr("pixel " + fx + " --at 3").status, 2);
  auto tv = fxr_cli_test::run_fxr("trace-vertex " + fx + " --size 64x64 --vertex 5");
  ASSERT_EQ(tv.status, 0) << tv.output;
  EXPECT_NE(tv.output.find("clip tests:"), std::string::npos);
  EXPECT_EQ(fxr_cli_test::run_fxr("trace-vertex " + fx + " --vertex 99999999").status, 2);
  auto dbg = fxr_cli_test::run_fxr("debug " + fx + " --size 64x64 --at 32,32");
  ASSERT_EQ(dbg.status, 0) << dbg.output;
  EXPECT_NE(dbg.output.find("phong_pixel.fx:"), std::string::npos);
  EXPECT_NE(dbg.output.find("bit for bit"), std::string::npos);
  EXPECT_EQ(fxr_cli_test::run_fxr("debug " + fx + " --at 1,1 --vertex 2").status, 2);
}
