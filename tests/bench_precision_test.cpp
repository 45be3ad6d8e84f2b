// Issue 9's measurement tools: the double-precision reference draw against the float render
// (they must agree within one 8-bit level on the peers' shaders), the Fast precision's error,
// and bench/image_error, the error metric bench/report tabulates, against values made here.
#include <fxr/fxr.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cli_support.h"
#include "scene/image_io.h"

namespace fs = std::filesystem;

namespace {

const std::string kPeers = std::string(FXR_SHARED_DIR) + "/peers";

struct Difference {
  int max = 0;           // largest channel difference in levels
  size_t differing = 0;  // pixels with some channel different
  size_t covered = 0;    // pixels not of the clear colour in a
};

Difference difference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  Difference d;
  for (size_t p = 0; p + 3 < a.size(); p += 4) {
    int m = 0;
    for (int c = 0; c < 4; ++c)
      m = std::max(m, std::abs(int(a[p + size_t(c)]) - int(b[p + size_t(c)])));
    d.max = std::max(d.max, m);
    d.differing += m > 0 ? 1 : 0;
    d.covered += (a[p] != 32 || a[p + 1] != 32 || a[p + 2] != 64) ? 1 : 0;
  }
  return d;
}

// The peers' scene `effect` on `mesh` (identity world, default camera) at 160x160.
std::vector<uint8_t> render(const std::string& effect_file, const std::string& mesh_file,
                            const fxr::Matrix& world, fxr::Precision precision) {
  auto effect = fxr::Effect::from_file(kPeers + "/shaders/hlsl/" + effect_file);
  EXPECT_TRUE(effect) << effect.status().text;
  auto scene = fxr::load_scene(kPeers + "/scenes/" + mesh_file);
  EXPECT_TRUE(scene && !scene->empty());
  if (!effect || !scene || scene->empty()) return {};
  fxr::RenderOptions o;
  o.width = o.height = 160;
  o.threads = 2;
  o.precision = precision;
  auto r = fxr::Renderer::create(o);
  EXPECT_TRUE(r);
  fxr::Status st =
      r->draw(effect.value(), "", scene->front(), world, fxr::Camera::default_for(160, 160));
  EXPECT_TRUE(st) << st.text;
  return r->rgba8();
}

// The peers' effects and meshes are read from ../shared; without it these tests skip, as the
// other tests of ../shared do.
bool have_peers() {
  return fs::is_directory(kPeers + "/shaders/hlsl");
}

}  // namespace

TEST(BenchPrecision, DoubleReferenceAgreesWithTheFloatRenderWithinOneLevel) {
  if (!have_peers()) GTEST_SKIP() << "no peers folder at " << kPeers;
  // phong_ps on the sphere and fill's quad (4 pow, 8 normalize per pixel): the float render
  // is within one level of the double reference, at few pixels, and coverage is the same
  // (a coverage difference would be a difference of many levels against the background).
  const float h = 5.0f * std::tan(22.5f * 3.14159265f / 180.0f) * 1.05f;
  const fxr::Matrix fill_world =
      fxr::multiply(fxr::scaling(h, h, 1.0f), fxr::translation(0.0f, 0.0f, 2.0f));
  struct Case {
    const char* effect;
    const char* mesh;
    fxr::Matrix world;
  } cases[] = {{"phong_ps.fx", "sphere.glb", fxr::identity()}, {"fill.fx", "quad.glb", fill_world}};
  for (const Case& c : cases) {
    auto exact = render(c.effect, c.mesh, c.world, fxr::Precision::Exact);
    auto ref = render(c.effect, c.mesh, c.world, fxr::Precision::DoubleReference);
    auto fast = render(c.effect, c.mesh, c.world, fxr::Precision::Fast);
    Difference e = difference(exact, ref), f = difference(fast, ref);
    std::printf(
        "[ figures  ] %s: exact vs double max %d, %zu of %zu covered pixels differ; fast max %d, "
        "%zu\n",
        c.effect, e.max, e.differing, e.covered, f.max, f.differing);
    EXPECT_GT(e.covered, 5000u) << c.effect;
    EXPECT_LE(e.max, 1) << c.effect;
    EXPECT_LE(e.differing, e.covered / 100) << c.effect;
    EXPECT_LE(f.max, 2) << c.effect;
  }
}

TEST(BenchError, ImageErrorGivesLevelsPerChannelAndDifferingPixels) {
  fs::path dir = fs::temp_directory_path() / ("fxr_bench_error_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fxr::scene::Image a;
  a.width = 5;
  a.height = 4;
  a.channels = 3;
  a.pixels.assign(5 * 4 * 3, 100.0f / 255.0f);
  fxr::scene::Image b = a;
  b.pixels[(1 * 5 + 2) * 3 + 1] = 101.0f / 255.0f;  // pixel (2, 1): G one level up
  b.pixels[(3 * 5 + 4) * 3 + 0] = 97.0f / 255.0f;   // pixel (4, 3): R three down, B two up
  b.pixels[(3 * 5 + 4) * 3 + 2] = 102.0f / 255.0f;
  const std::string pa = (dir / "a.png").string(), pb = (dir / "b.png").string();
  ASSERT_EQ(fxr::scene::write_image_float(pa, a, 8), "");
  ASSERT_EQ(fxr::scene::write_image_float(pb, b, 8), "");
  const fs::path log = dir / "out.txt";
  const std::string cmd = std::string(FXR_SOURCE_DIR) + "/bench/image_error " + FXR_BINARY + " " +
                          pa + " " + pb + " > " + log.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(log);
  std::string out((std::istreambuf_iterator<char>(in)), {});
  // max R G B, mean R G B (levels over 20 pixels), pixels differing
  EXPECT_EQ(out, "3 1 2 0.1500 0.0500 0.1000 2\n");
  // Unreadable input: a message and status 1, nothing on stdout.
  const std::string bad = std::string(FXR_SOURCE_DIR) + "/bench/image_error " + FXR_BINARY + " " +
                          pa + " /nonexistent.png > " + log.string() + " 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  std::ifstream in2(log);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in2)), {}), "");
  fs::remove_all(dir);
}

TEST(BenchError, BenchRejectsUnknownPrecisionAndDepthFormat) {
  if (!have_peers()) GTEST_SKIP() << "no peers folder at " << kPeers;
  const std::string peers = " --peers " + kPeers + " --size 64x64 --frames 1 --warmup 0";
  fxr_cli_test::CommandResult r =
      fxr_cli_test::run_fxr("bench --scene fill --precision half" + peers);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("error E6004: bad --precision 'half' (exact, fast or double)"),
            std::string::npos)
      << r.output;
  r = fxr_cli_test::run_fxr("bench --scene fill --depth-format d16" + peers);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bad --depth-format 'd16'"), std::string::npos) << r.output;
  r = fxr_cli_test::run_fxr("bench --scene fill --precision fast --depth-format d32f" + peers);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(" precision=fast depth=d32f mpix_s="), std::string::npos) << r.output;
}
