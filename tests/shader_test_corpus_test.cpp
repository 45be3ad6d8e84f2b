// The .shader_test runner: small files written here (allocation rules, probes, skips), and the
// vkd3d corpus in ../shared (skipped when absent): the pass count must not drop below the
// recorded one, and every failing block must be on tests/data/shader_test_known_failures.txt
// with its reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "host/shader_test.h"

using fxr::host::BlockStatus;
using fxr::host::run_shader_test_text;
using fxr::host::ShaderTestOptions;
using fxr::host::ShaderTestResult;

namespace {

std::string failures(const ShaderTestResult& r) {
  std::string s;
  for (const auto& b : r.blocks)
    if (b.status != BlockStatus::Passed) s += "line " + std::to_string(b.line) + " [" + b.section + "]: " + b.message + "\n";
  return s;
}

}  // namespace

TEST(ShaderTestRunner, UniformsFollowFxcAllocation) {
  // `b` (2 registers used) is placed before `a` (1 register); `c` is reserved at c5 whole;
  // `m` only has its first column read, so it takes one register.
  const char* text = R"(
[pixel shader]
float4 a;
float4 b[2];
float4 c : register(c5);
float4x4 m;
float4 main() : sv_target { return a + b[1] + c + m[0][0]; }

[test]
uniform 0 float4 0 0 0 0
uniform 4 float4 1 2 3 4
uniform 8 float4 0.5 0.5 0.5 0.5
uniform 12 float4 100 0 0 0
uniform 20 float4 10 20 30 40
draw quad
probe (0, 0) rgba (111.5, 122.5, 133.5, 144.5)
probe (639, 479) rgba (111.5, 122.5, 133.5, 144.5)
)";
  ShaderTestResult r = run_shader_test_text("alloc.shader_test", text, ShaderTestOptions{});
  EXPECT_EQ(r.count(BlockStatus::Passed), 2) << failures(r);
}

TEST(ShaderTestRunner, FailingProbeReportsExpectedAndGot) {
  const char* text = R"(
[pixel shader]
float4 main() : sv_target { return float4(0.25, 0.5, 0.75, 1.0); }

[test]
draw quad
probe (10, 10) rgba (0.25, 0.5, 0.75, 1.0)
probe (20, 20) rgba (0.25, 0.5, 0.7, 1.0) 2
)";
  ShaderTestResult r = run_shader_test_text("probe.shader_test", text, ShaderTestOptions{});
  ASSERT_EQ(r.blocks.size(), 2u);
  EXPECT_EQ(r.blocks[1].status, BlockStatus::Failed);
  EXPECT_NE(r.blocks[1].message.find("expected (0.25, 0.5, 0.699999988, 1) got (0.25, 0.5, 0.75, 1) at (20, 20)"),
            std::string::npos)
      << r.blocks[1].message;
  EXPECT_NE(fxr::host::shader_test_summary(r).find("1 passed, 1 failed, 0 skipped"), std::string::npos);
}

TEST(ShaderTestRunner, RequireRangesConditionsAndFailBlocks) {
  const char* text = R"(
[require]
shader model >= 4.0

[pixel shader]
float4 main() : sv_target { return 1; }

[test]
draw quad
probe (0, 0) rgba (1, 1, 1, 1)

[require]
shader model >= 3.0

[pixel shader fail(sm<3)]
float4 main(float4 p : vpos) : sv_target { return float4(p.xy, 0, 1); }

[test]
draw quad
if(sm<3) probe (0, 0) rgba (9, 9, 9, 9)
todo(sm>=3) probe (5, 7) rgba (5, 7, 0, 1)

[pixel shader fail]
float4 main() : sv_target { return undeclared; }
)";
  ShaderTestResult r = run_shader_test_text("require.shader_test", text, ShaderTestOptions{});
  ASSERT_EQ(r.blocks.size(), 5u) << failures(r);
  EXPECT_EQ(r.blocks[0].status, BlockStatus::Skipped);
  EXPECT_EQ(r.blocks[0].message, "needs shader model >= 4.0");
  EXPECT_EQ(r.blocks[1].status, BlockStatus::Skipped);
  EXPECT_EQ(r.blocks[2].status, BlockStatus::Passed) << r.blocks[2].message;  // runs at 3.0
  EXPECT_EQ(r.blocks[3].status, BlockStatus::Passed) << r.blocks[3].message;
  EXPECT_EQ(r.blocks[4].status, BlockStatus::Passed) << r.blocks[4].message;  // rejected
}

TEST(ShaderTestRunner, TexturesAndSamplerStates) {
  const char* text = R"(
[sampler 0]
filter linear linear linear
address clamp clamp clamp

[srv 0]
size (2d, 2, 2)
0.0 0.0 0.0 0.0     0.0 0.0 0.0 0.0
0.0 0.0 0.0 0.0     1.0 0.0 1.0 0.0

[pixel shader]
sampler s;
float4 main() : sv_target { return tex2D(s, float2(0.5, 0.5)); }

[test]
draw quad
probe (0, 0) rgba (0.25, 0, 0.25, 0)

[sampler 0]
filter point point point
address wrap wrap wrap

[test]
draw quad
probe (0, 0) rgba (1, 0, 1, 0)
)";
  ShaderTestResult r = run_shader_test_text("tex.shader_test", text, ShaderTestOptions{});
  EXPECT_EQ(r.count(BlockStatus::Passed), 3) << failures(r);
}

TEST(ShaderTestRunner, RegisterReservationsAreCheckedAsFxcDoes) {
  // At shader model 1-3 two variables read from overlapping reserved c registers are an
  // error (reserved but unread overlaps are not); register(banana) is no register;
  // register(c) is c0 and trailing letters after the number are ignored; a sampler needs
  // an s or t register.
  const char* text = R"(
[pixel shader fail]
float a : register(c0);
float b : register(c0);
float4 main() : sv_target { return a + b; }

[pixel shader]
float4 a[2] : register(c3);
float4 b : register(c4);
float4 main() : sv_target { return a[0] + b; }

[pixel shader fail]
float a : register(banana);
float4 main() : sv_target { return a; }

[pixel shader fail]
sampler s : register(banana);
float4 main() : sv_target { return tex2D(s, float2(0, 0)); }

[pixel shader]
float a : register(c);
float b : register(c1manymanyletters);
float4 main() : sv_target { return float4(a, b, 0, 0); }

[test]
uniform 0 float4 1.0 0.0 0.0 0.0
uniform 4 float4 2.0 0.0 0.0 0.0
draw quad
probe (0, 0) rgba (1.0, 2.0, 0.0, 0.0)
)";
  ShaderTestResult r = run_shader_test_text("reservations.shader_test", text, ShaderTestOptions{});
  ASSERT_EQ(r.blocks.size(), 6u) << failures(r);
  EXPECT_EQ(r.count(BlockStatus::Passed), 6) << failures(r);
}

TEST(ShaderTestRunner, HalfUniformsNeedBackcompat) {
  // fxc below shader model 6 rejects a half uniform, unless in backward-compatibility mode
  // (`options: backcompat`, fxc /Gec); half locals are fine either way.
  const char* text = R"(
[pixel shader fail]
uniform half h;
float4 main() : sv_target { return 0; }

[pixel shader]
float4 var;
float4 main() : sv_target { half4 r = var + 0.5; return r; }

[test]
uniform 0 float4 1.0 2.0 3.0 4.0
draw quad
probe (0, 0) rgba (1.5, 2.5, 3.5, 4.5)

[require]
options: backcompat

[pixel shader]
uniform half h;
float4 main() : sv_target { return h; }

[test]
uniform 0 float 10.0
draw quad
probe (0, 0) rgba (10.0, 10.0, 10.0, 10.0)
)";
  ShaderTestResult r = run_shader_test_text("half.shader_test", text, ShaderTestOptions{});
  ASSERT_EQ(r.blocks.size(), 5u) << failures(r);
  EXPECT_EQ(r.count(BlockStatus::Passed), 5) << failures(r);
}

// ---- the corpus ---------------------------------------------------------------------------------
TEST(ShaderTestCorpus, PassCountAndKnownFailures) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(FXR_SHARED_DIR) / "corpus/vkd3d/tests/hlsl";
  if (!fs::exists(dir)) GTEST_SKIP() << "the vkd3d corpus is absent (" << dir << "); nothing to run";
  // Known failures: "<file>:<line> <reason>"; the recorded pass count: "passed <N>".
  std::ifstream kf(fs::path(FXR_SOURCE_DIR) / "tests/data/shader_test_known_failures.txt");
  ASSERT_TRUE(kf) << "tests/data/shader_test_known_failures.txt is missing";
  std::map<std::string, std::string> known;
  int recorded = -1;
  for (std::string line; std::getline(kf, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("passed ", 0) == 0) {
      recorded = std::stoi(line.substr(7));
      continue;
    }
    size_t sp = line.find(' ');
    known[line.substr(0, sp)] = sp == std::string::npos ? "" : line.substr(sp + 1);
  }
  ASSERT_GE(recorded, 0) << "no 'passed N' line in the known-failures list";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".shader_test") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  int passed = 0, failed = 0, skipped = 0;
  int texture[3] = {};  // blocks whose shaders declare samplers or textures: passed, failed, skipped
  std::set<std::string> failing;
  for (const fs::path& f : files) {
    ShaderTestResult r = fxr::host::run_shader_test_file(f.string(), ShaderTestOptions{});
    for (const auto& b : r.blocks) {
      std::string key = f.filename().string() + ":" + std::to_string(b.line);
      if (b.status == BlockStatus::Passed) ++passed;
      if (b.status == BlockStatus::Skipped) ++skipped;
      if (b.uses_textures) ++texture[b.status == BlockStatus::Passed ? 0 : b.status == BlockStatus::Failed ? 1 : 2];
      if (b.status != BlockStatus::Failed) continue;
      ++failed;
      failing.insert(key);
      if (!known.count(key)) ADD_FAILURE() << key << " [" << b.section << "] fails and is not a known failure: " << b.message;
    }
  }
  for (const auto& [key, reason] : known)
    if (!failing.count(key)) std::printf("[ note     ] known failure %s now passes (%s): remove it from the list\n", key.c_str(), reason.c_str());
  std::printf("[ figures  ] vkd3d corpus at SM2/3: %d passed, %d failed, %d skipped (%.1f%% of %d runnable)\n", passed,
              failed, skipped, 100.0 * passed / std::max(1, passed + failed), passed + failed);
  std::printf("[ figures  ] texture blocks: %d passed, %d failed, %d skipped\n", texture[0], texture[1], texture[2]);
  EXPECT_GE(passed, recorded) << "the pass count dropped below the recorded " << recorded;
}
