// Pixel history (include/fxr/trace.h): the traced values are the rendered ones, bit for bit,
// for random pixels of scenes with blending, discard, depth rejection and clipped triangles;
// and each rejection reason is reported for a scene built to produce it.
#include <fxr/trace.h>
#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace {

// Positions are given in clip space; w = 1 + z makes the interpolation perspective-correct
// while z/w = z keeps depth easy to reason about.
const char* kEffect = R"(
struct VOut { float4 p : POSITION; float4 c : COLOR0; float2 uv : TEXCOORD0; };
VOut VS(float4 p : POSITION, float4 c : COLOR0) {
  VOut o;
  o.p = float4(p.xyz, 1) * (1 + p.z);
  o.c = c;
  o.uv = p.xy;
  return o;
}
float4 PS(float4 c : COLOR0, float2 uv : TEXCOORD0) : COLOR { return c + float4(uv * 0.25, 0, 0); }
float4 PSCut(float4 c : COLOR0, float2 uv : TEXCOORD0) : COLOR { clip(c.g - 0.5); return c; }
float4 PSKill(float4 c : COLOR0) : COLOR { clip(-1); return c; }
#define SHADERS VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 PS();
technique Mixed { pass P { CullMode = None; SHADERS } }
technique Blend { pass P { CullMode = None; ZEnable = false; AlphaBlendEnable = true; SrcBlend = SrcAlpha; DestBlend = InvSrcAlpha; SHADERS } }
technique Cut { pass P { CullMode = None; VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 PSCut(); } }
technique TwoPass {
  pass A { CullMode = None; SHADERS }
  pass B { CullMode = None; ZFunc = Less; AlphaBlendEnable = true; SrcBlend = One; DestBlend = One; SHADERS }
}
technique Culled { pass P { CullMode = CCW; SHADERS } }
technique Kill { pass P { CullMode = None; VertexShader = compile vs_3_0 VS(); PixelShader = compile ps_3_0 PSKill(); } }
technique AlphaTest { pass P { CullMode = None; AlphaTestEnable = true; AlphaFunc = Greater; AlphaRef = 128; SHADERS } }
technique Stencil { pass P { CullMode = None; StencilEnable = true; StencilFunc = Never; SHADERS } }
technique Mask { pass P { CullMode = None; ColorWriteEnable = 0; SHADERS } }
)";

constexpr int kSize = 32;

fxr::Effect effect() {
  auto e = fxr::Effect::from_string("trace.fx", kEffect);
  EXPECT_TRUE(e) << e.status().text;
  return std::move(e.value());
}

fxr::Mesh mesh(const std::vector<float>& xyz, const std::vector<float>& rgba) {
  auto m = fxr::Mesh::from_streams({{"POSITION", 3, xyz}, {"COLOR0", 4, rgba}});
  EXPECT_TRUE(m) << m.status().text;
  return m.value();
}

// Triangles at random places, partly off screen and partly in front of the near plane or
// behind the far plane (so some are clipped), with random colours and alphas.
fxr::Mesh soup(unsigned seed, int triangles) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> xy(-1.3f, 1.3f), z(-0.3f, 1.2f), c(0.0f, 1.0f);
  std::vector<float> p, col;
  for (int i = 0; i < 3 * triangles; ++i) {
    p.insert(p.end(), {xy(rng), xy(rng), z(rng)});
    col.insert(col.end(), {c(rng), c(rng), c(rng), c(rng)});
  }
  return mesh(p, col);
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

std::vector<uint8_t> render(fxr::Effect& e, const std::string& tech, const fxr::Mesh& m) {
  fxr::Renderer r = renderer();
  fxr::Status s = r.draw(e, tech, m, fxr::identity(), fxr::Camera{});
  EXPECT_TRUE(s) << s.text;
  return r.rgba8();
}

fxr::PixelHistory history(fxr::Effect& e, const std::string& tech, const fxr::Mesh& m, int x, int y,
                          std::vector<uint8_t>* image = nullptr) {
  fxr::Renderer r = renderer();
  EXPECT_TRUE(fxr::begin_pixel_history(r, x, y));
  fxr::Status s = r.draw(e, tech, m, fxr::identity(), fxr::Camera{});
  EXPECT_TRUE(s) << s.text;
  auto h = fxr::end_pixel_history(r);
  EXPECT_TRUE(h) << h.status().text;
  if (image) *image = r.rgba8();
  return h.value();
}

bool same_bits(float a, float b) {
  return std::memcmp(&a, &b, 4) == 0;
}

// The history's values against the rendered pixel and against each other.
void check_history(const fxr::PixelHistory& h, const std::vector<uint8_t>& image,
                   const std::string& what) {
  SCOPED_TRACE(what + " pixel " + std::to_string(h.x) + "," + std::to_string(h.y));
  const size_t at = (size_t(h.y) * kSize + size_t(h.x)) * 4;
  for (int c = 0; c < 4; ++c)
    EXPECT_EQ(h.final_color[size_t(c)], float(image[at + size_t(c)]) / 255.0f);
  const float clear[4] = {32.0f / 255.0f, 32.0f / 255.0f, 64.0f / 255.0f, 1.0f};
  std::array<float, 4> colour = {float(uint8_t(clear[0] * 255 + 0.5f)) / 255,
                                 float(uint8_t(clear[1] * 255 + 0.5f)) / 255,
                                 float(uint8_t(clear[2] * 255 + 0.5f)) / 255, 1.0f};
  bool any_merged = false;
  uint32_t depth = 0;
  for (const fxr::Fragment& f : h.fragments) {
    EXPECT_EQ(f.reason.find("bug"), std::string::npos) << f.reason;
    if (!f.shaded || f.fate == fxr::FragmentFate::Discarded) continue;
    // Each fragment sees what the one before it left.
    for (int c = 0; c < 4; ++c)
      EXPECT_TRUE(same_bits(f.color_before[size_t(c)], colour[size_t(c)]))
          << "fragment of triangle " << f.primitive;
    if (any_merged && f.depth_test) {
      EXPECT_EQ(f.depth_before, depth);
    }
    colour = f.color_after;
    depth = f.depth_after;
    any_merged = true;
    const bool passed = f.fate == fxr::FragmentFate::Written;
    if (!passed) {
      for (int c = 0; c < 4; ++c)
        EXPECT_TRUE(same_bits(f.color_after[size_t(c)], f.color_before[size_t(c)]));
    } else if (!f.blend) {  // stored = the shader's colour, saturated and quantised
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ(f.color_after[size_t(c)],
                  float(uint8_t(f.blend_source[size_t(c)] * 255.0f + 0.5f)) / 255.0f);
    }
    if (f.depth_test && f.depth_passed) {
      EXPECT_EQ(f.depth_after, f.depth_stored);
    }
    EXPECT_NEAR(f.barycentrics[0] + f.barycentrics[1] + f.barycentrics[2], 1.0f, 1e-5f);
  }
  for (int c = 0; c < 4; ++c) EXPECT_TRUE(same_bits(colour[size_t(c)], h.final_color[size_t(c)]));
  if (any_merged) {
    EXPECT_EQ(depth, h.final_depth);
  }
}

void check_random_pixels(const std::string& tech, unsigned seed) {
  fxr::Effect e = effect();
  const fxr::Mesh m = soup(seed, 24);
  const std::vector<uint8_t> image = render(e, tech, m);
  std::mt19937 rng(seed * 7 + 1);
  std::uniform_int_distribution<int> coord(0, kSize - 1);
  int with_fragments = 0;
  for (int i = 0; i < 24; ++i) {
    const int x = coord(rng), y = coord(rng);
    std::vector<uint8_t> traced;
    const fxr::PixelHistory h = history(e, tech, m, x, y, &traced);
    EXPECT_EQ(traced, image) << "the image drawn under a trace differs";
    check_history(h, image, tech);
    with_fragments += h.fragments.empty() ? 0 : 1;
  }
  EXPECT_GT(with_fragments, 8);
}

}  // namespace

TEST(TracePixel, RandomPixelsOfAnOpaqueDepthTestedSceneWithClippedTriangles) {
  check_random_pixels("Mixed", 1);
}
TEST(TracePixel, RandomPixelsOfABlendedScene) {
  check_random_pixels("Blend", 2);
}
TEST(TracePixel, RandomPixelsOfASceneWithDiscard) {
  check_random_pixels("Cut", 3);
}
TEST(TracePixel, RandomPixelsOfTwoPassesWithDepthRejectionAndAdditiveBlend) {
  check_random_pixels("TwoPass", 4);
}

TEST(TracePixel, InputsAndOutputsAreTheShadersOwn) {
  fxr::Effect e = effect();
  const fxr::Mesh m = soup(5, 24);
  const std::vector<uint8_t> image = render(e, "Mixed", m);
  int seen = 0;
  for (int y = 0; y < kSize; y += 5) {
    for (int x = 0; x < kSize; x += 5) {
      const fxr::PixelHistory h = history(e, "Mixed", m, x, y);
      check_history(h, image, "Mixed");
      for (const fxr::Fragment& f : h.fragments) {
        if (!f.shaded) continue;
        ++seen;
        ASSERT_EQ(f.inputs.size(), 6u);  // COLOR0.xyzw, TEXCOORD0.xy
        EXPECT_EQ(f.inputs[0].name, "COLOR0.x");
        EXPECT_EQ(f.inputs[4].name, "TEXCOORD0.x");
        // PS: colour + (uv * 0.25, 0, 0), computed as the interpreter does (no FMA).
        const float r = f.inputs[0].value + f.inputs[4].value * 0.25f;
        EXPECT_TRUE(same_bits(f.shader_color[0], r));
        EXPECT_TRUE(same_bits(f.shader_color[3], f.inputs[3].value));
      }
    }
  }
  EXPECT_GT(seen, 20);
}

namespace {

// A triangle covering the whole 32x32 target, clockwise on screen, at depth z.
std::vector<float> full_screen(float z) {
  return {-1, -1, z, -1, 3, z, 3, -1, z};
}
std::vector<float> colours(int n, float r, float g, float b, float a) {
  std::vector<float> c;
  for (int i = 0; i < n; ++i) c.insert(c.end(), {r, g, b, a});
  return c;
}

const fxr::Fragment* first_with(const fxr::PixelHistory& h, fxr::FragmentFate fate) {
  for (const fxr::Fragment& f : h.fragments)
    if (f.fate == fate) return &f;
  return nullptr;
}

void expect_reason(const std::string& tech, const fxr::Mesh& m, int x, int y,
                   fxr::FragmentFate fate) {
  fxr::Effect e = effect();
  const std::vector<uint8_t> image = render(e, tech, m);
  const fxr::PixelHistory h = history(e, tech, m, x, y);
  check_history(h, image, tech);
  const fxr::Fragment* f = first_with(h, fate);
  ASSERT_NE(f, nullptr) << fxr::format_pixel_history(h, fxr::DescribeFormat::Text);
  EXPECT_FALSE(f->reason.empty());
  EXPECT_NE(fxr::format_pixel_history(h, fxr::DescribeFormat::Json)
                .find(std::string("\"fate\": \"") + fxr::fragment_fate_name(fate) + "\""),
            std::string::npos);
}

}  // namespace

TEST(TracePixel, ReportsOutsideTheTriangle) {
  // Screen (0,32), (0,0), (32,32): the lower-left half; pixel (24, 4) is in its box, not in it.
  expect_reason("Mixed", mesh({-1, -1, 0.5f, -1, 1, 0.5f, 1, -1, 0.5f}, colours(3, 1, 0, 0, 1)), 24,
                4, fxr::FragmentFate::OutsideTriangle);
}

TEST(TracePixel, ReportsTheTopLeftFillRule) {
  // Screen (0,0), (16,0), (16,32): the edge x = 16 is a right edge; sample (16, 5) lies on it.
  expect_reason("Mixed", mesh({-1, 1, 0.5f, 0, 1, 0.5f, 0, -1, 0.5f}, colours(3, 1, 0, 0, 1)), 16,
                5, fxr::FragmentFate::FillRule);
}

TEST(TracePixel, ReportsClipping) {
  // The first vertex is in front of the near plane (z < 0): the corner at (0, 32) is cut off.
  expect_reason("Mixed", mesh({-1, -1, -0.5f, -1, 3, 0.5f, 3, -1, 0.5f}, colours(3, 1, 0, 0, 1)), 1,
                30, fxr::FragmentFate::Clipped);
}

TEST(TracePixel, ReportsCulling) {
  expect_reason("Culled", mesh({-1, -1, 0.5f, 3, -1, 0.5f, -1, 3, 0.5f}, colours(3, 1, 0, 0, 1)), 5,
                5, fxr::FragmentFate::Culled);
}

TEST(TracePixel, ReportsShaderDiscard) {
  expect_reason("Kill", mesh(full_screen(0.5f), colours(3, 1, 0, 0, 1)), 7, 9,
                fxr::FragmentFate::Discarded);
}

TEST(TracePixel, ReportsTheAlphaTest) {
  expect_reason("AlphaTest", mesh(full_screen(0.5f), colours(3, 1, 0, 0, 0.25f)), 7, 9,
                fxr::FragmentFate::AlphaTest);
}

TEST(TracePixel, ReportsTheStencilTest) {
  expect_reason("Stencil", mesh(full_screen(0.5f), colours(3, 1, 0, 0, 1)), 7, 9,
                fxr::FragmentFate::Stencil);
}

TEST(TracePixel, ReportsTheDepthTest) {
  std::vector<float> p = full_screen(0.2f), far = full_screen(0.6f);
  p.insert(p.end(), far.begin(), far.end());
  expect_reason("Mixed", mesh(p, colours(6, 1, 0, 0, 1)), 7, 9, fxr::FragmentFate::Depth);
}

TEST(TracePixel, ReportsTheColourMask) {
  expect_reason("Mask", mesh(full_screen(0.5f), colours(3, 1, 0, 0, 1)), 7, 9,
                fxr::FragmentFate::ColorMask);
}

TEST(TracePixel, ErrorsOnBadUse) {
  fxr::Renderer r = renderer();
  EXPECT_EQ(fxr::begin_pixel_history(r, kSize, 0).diagnostics[0].code, "E6004");
  EXPECT_EQ(fxr::begin_pixel_history(r, -1, 0).diagnostics[0].code, "E6004");
  EXPECT_FALSE(fxr::end_pixel_history(r));
  EXPECT_TRUE(fxr::begin_pixel_history(r, 1, 1));
  EXPECT_FALSE(fxr::begin_pixel_history(r, 2, 2));  // one trace at a time
  EXPECT_TRUE(fxr::end_pixel_history(r));
  EXPECT_FALSE(fxr::end_pixel_history(r));
}
