// Render-path robustness: the inputs the render fuzz target (fuzz/fx_render_fuzz.cpp) once
// broke (tests/data/fuzz_render_regressions/), drawn as the target draws them, and the script
// command budget. Each draw must end with an image or with error diagnostics, never a
// crash, a hang or a sanitizer report.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../fuzz/render_input.h"

namespace fs = std::filesystem;

namespace {

using Outcome = fxr::fuzz::RenderOutcome;

// Exactly as the fuzz target draws (fuzz/render_input.h); a failed draw says why.
Outcome render_like_the_fuzzer(const std::string& source) {
  Outcome o = fxr::fuzz::render_input(source);
  EXPECT_EQ(o.silent_failures, 0) << "a draw failed without an error diagnostic\n" << o.diagnostics;
  return o;
}

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(RenderFuzzRegression, EveryKeptInputRendersOrFailsWithDiagnostics) {
  const fs::path dir = fs::path(FXR_SOURCE_DIR) / "tests/data/fuzz_render_regressions";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename() == "README.md") continue;
    const Outcome o = render_like_the_fuzzer(read(e.path()));
    EXPECT_TRUE(o.loaded || o.diagnostics.find("error") != std::string::npos) << e.path();
    ++n;
  }
  EXPECT_GT(n, 0);
  std::printf("[ fuzz     ] %d kept inputs rendered\n", n);
}

// Three nested LoopByCount loops of 4096: each within the per-loop limit, together 6.9e10
// iterations. The run stops at the script's command budget (2^20) with E6041 instead of
// running for hours.
TEST(RenderFuzzRegression, NestedLoopsStopAtTheCommandBudget) {
  const fs::path file =
      fs::path(FXR_SOURCE_DIR) / "tests/data/fuzz_render_regressions/nested_loops_by_count.fx";
  const auto start = std::chrono::steady_clock::now();
  const Outcome o = render_like_the_fuzzer(read(file));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(o.loaded) << o.diagnostics;
  EXPECT_EQ(o.failed, 1) << o.diagnostics;
  EXPECT_NE(o.diagnostics.find("error E6041"), std::string::npos) << o.diagnostics;
  EXPECT_NE(o.diagnostics.find("runs more than 1048576 commands"), std::string::npos)
      << o.diagnostics;
  EXPECT_LT(seconds, 30.0);
  // One loop of 4096 is still allowed.
  std::string single = read(file);
  const std::string nested =
      "LoopByCount=Many; LoopByCount=Many; LoopByCount=Many; Clear=Color; LoopEnd=; LoopEnd=; "
      "LoopEnd=;";
  const size_t at = single.find(nested);
  ASSERT_NE(at, std::string::npos);
  single.replace(at, nested.size(), "LoopByCount=Many; Clear=Color; LoopEnd=;");
  const Outcome one = render_like_the_fuzzer(single);
  EXPECT_EQ(one.failed, 0) << one.diagnostics;
}

// Render targets are bounded in all (1 GiB) as well as each (16384): a 4 GiB target is E6040
// before anything is allocated. A MipLevels beyond int's range is the full chain.
TEST(RenderFuzzRegression, RenderTargetsAreBoundedTogetherAndMipLevelsClamp) {
  const fs::path file =
      fs::path(FXR_SOURCE_DIR) /
      "tests/data/fuzz_render_regressions/render_target_too_large_with_huge_miplevels.fx";
  std::string text = read(file);
  const Outcome big = render_like_the_fuzzer(text);
  ASSERT_TRUE(big.loaded) << big.diagnostics;
  EXPECT_EQ(big.failed, 1);
  EXPECT_NE(big.diagnostics.find("error E6040"), std::string::npos) << big.diagnostics;
  EXPECT_NE(big.diagnostics.find("need more than 1 GiB together"), std::string::npos)
      << big.diagnostics;
  const std::string big_decl = "{16384, 16384}";
  text.replace(text.find(big_decl), big_decl.size(), "{8, 8}");
  const Outcome small = render_like_the_fuzzer(text);
  EXPECT_EQ(small.failed, 0) << small.diagnostics;
}
