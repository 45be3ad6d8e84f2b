// The precision modes of issue 9 at the interpreter: the double-precision reference
// interpreter (DoubleMachine, libm) against the float machine, the Fast approximations against
// that reference within the bounds opcodes.def states, and the rewrite that selects them.
// (Bit-identity of the fast ops across ISAs is InterpTwin's: its random programs use every op.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "interp/approximate.h"
#include "interp/machine.h"
#include "interp/machine_double.h"
#include "raster/pipeline.h"

using namespace fxr::interp;

namespace {

// The largest |float op - double reference| over `samples` inputs in [lo, hi] (second operand
// `b`), relative to max(|reference|, floor).
double worst_relative(Op op, float lo, float hi, float b, double floor, int samples = 20000) {
  Program p;
  p.input_regs = {0};
  p.constants = {{1, b}};
  p.num_regs = 3;
  p.code = {Instr{op, 2, 0, 1, 0}};
  p.output_regs = {2};
  p.finalize();
  Machine m;
  DoubleMachine dm;
  double worst = 0;
  alignas(64) float in[kMaxLanes];
  double din[kMaxLanes];
  const float* ptr = in;
  const double* dptr = din;
  for (int s = 0; s < samples; s += kMaxLanes) {
    for (int l = 0; l < kMaxLanes; ++l) {
      in[l] = lo + (hi - lo) * float(s + l) / float(samples);
      din[l] = in[l];
    }
    uint64_t live = ~uint64_t(0);
    m.run(p, &ptr, kMaxLanes, &live);
    dm.run(p, &dptr, kMaxLanes, &live);
    for (int l = 0; l < kMaxLanes; ++l) {
      double want = dm.output(p, 0)[l];
      if (!std::isfinite(want)) continue;
      worst = std::max(
          worst, std::fabs(double(m.output(p, 0)[l]) - want) / std::max(std::fabs(want), floor));
    }
  }
  return worst;
}

}  // namespace

TEST(InterpDouble, ExactFloatOpsAgreeWithTheDoubleReference) {
  fxr::raster::set_thread_float_environment();
  const double f = 1.0 / (1 << 23);  // one float ulp at 1, relative
  EXPECT_LE(worst_relative(Op::exp, -20.0f, 20.0f, 0.0f, 0.0), 4 * f);
  EXPECT_LE(worst_relative(Op::log, 1e-3f, 1e3f, 0.0f, 1.0), 2 * f);
  EXPECT_LE(worst_relative(Op::pow, 1e-3f, 1.0f, 30.0f, 1e-30), 64 * f);  // exponent error times 30
  EXPECT_LE(worst_relative(Op::nrmrsq, 1e-6f, 1e6f, 0.0f, 0.0), 1.5 * f);
  EXPECT_LE(worst_relative(Op::sin, -100.0f, 100.0f, 0.0f, 1.0), 2 * f);
  EXPECT_LE(worst_relative(Op::mul, -4.0f, 4.0f, 3.1f, 1e-30), 0.5 * f);
}

TEST(InterpDouble, RulesThatAreSemanticsHoldInDouble) {
  EXPECT_EQ(double_lane_op(Op::div, 0.0, 0.0, 0.0), 0.0);  // D3D9: 0 / 0 = 0
  EXPECT_TRUE(std::isinf(double_lane_op(Op::div, 1.0, 0.0, 0.0)));
  EXPECT_EQ(double_lane_op(Op::pow, 0.0, 0.0, 0.0), 1.0);
  EXPECT_EQ(double_lane_op(Op::pow, -2.0, 2.0, 0.0), 4.0);  // 2^(b log2|a|)
  EXPECT_EQ(double_lane_op(Op::nrmrsq, 0.0, 0.0, 0.0), 0.0);
  EXPECT_EQ(double_lane_op(Op::sat, std::nan(""), 0.0, 0.0), 0.0);
  EXPECT_EQ(double_lane_op(Op::round, 2.5, 0.0, 0.0), 2.0);  // half to even
  EXPECT_EQ(double_lane_op(Op::cmp, -0.0, 1.0, 2.0), 1.0);   // -0 >= 0
}

TEST(InterpDouble, DerivativesAndKillWorkOnQuads) {
  Program p;
  p.input_regs = {0};
  p.num_regs = 3;
  p.code = {Instr{Op::dsx, 1, 0, 0, 0}, Instr{Op::dsy, 2, 0, 0, 0}, Instr{Op::kill, 0, 1, 0, 0}};
  p.output_regs = {1, 2};
  p.finalize();
  ASSERT_EQ(p.verify(), "");
  // Quad TL, TR, BL, BR = 1, 2, 5, 7: ddx rows 1 and 2, ddy columns 4 and 5.
  const double in[8] = {1, 2, 5, 7, 3, 3, 3, 3};
  const double* ptr = in;
  DoubleMachine m;
  uint64_t live = 0xff;
  m.run(p, &ptr, 8, &live);
  EXPECT_EQ(m.output(p, 0)[0], 1.0);
  EXPECT_EQ(m.output(p, 0)[3], 2.0);
  EXPECT_EQ(m.output(p, 1)[1], 5.0);
  EXPECT_EQ(m.output(p, 1)[2], 4.0);
  EXPECT_EQ(live, 0xf0u);  // the first quad's ddx is non-zero: killed; the second's is 0
}

TEST(InterpFast, ApproximationsStayWithinTheirStatedBounds) {
  fxr::raster::set_thread_float_environment();
  const double nr = worst_relative(Op::nrmrsq_fast, 1e-6f, 1e6f, 0.0f, 0.0);
  const double ex = worst_relative(Op::exp_fast, -20.0f, 20.0f, 0.0f, 0.0);
  const double lg = worst_relative(Op::log_fast, 1e-3f, 1e3f, 0.0f, 1.0);  // absolute near 0
  const double pw = worst_relative(Op::pow_fast, 1e-3f, 1.0f, 30.0f, 1e-30);
  std::printf(
      "[ figures  ] fast ops, worst relative error: nrmrsq %.2g exp2 %.2g log2 %.2g pow(x,30) "
      "%.2g\n",
      nr, ex, lg, pw);
  EXPECT_LE(nr, 5e-6);
  EXPECT_LE(ex, 4e-6);
  EXPECT_LE(lg, 6e-6 + 2.0 / (1 << 23));
  EXPECT_LE(pw, 30 * 6e-6 * 0.7 + 1e-5);  // log2's error times the exponent, through exp2
  // Special values as the exact ops have them.
  Program p;
  p.input_regs = {0};
  p.num_regs = 5;
  p.code = {Instr{Op::nrmrsq_fast, 1, 0, 0, 0}, Instr{Op::log_fast, 2, 0, 0, 0},
            Instr{Op::exp_fast, 3, 0, 0, 0}, Instr{Op::pow_fast, 4, 0, 0, 0}};
  p.output_regs = {1, 2, 3, 4};
  p.finalize();
  alignas(64) float in[kMaxLanes] = {0.0f, INFINITY, -1.0f, NAN};
  const float* ptr = in;
  Machine m;
  uint64_t live = ~uint64_t(0);
  m.run(p, &ptr, kMaxLanes, &live);
  EXPECT_EQ(m.output(p, 0)[0], 0.0f);  // normalize(0) = 0
  EXPECT_EQ(m.output(p, 0)[1], 0.0f);
  EXPECT_EQ(m.output(p, 0)[2], 0.0f);
  EXPECT_EQ(m.output(p, 1)[0], -INFINITY);
  EXPECT_EQ(m.output(p, 1)[1], INFINITY);
  EXPECT_TRUE(std::isnan(m.output(p, 1)[2]));
  EXPECT_EQ(m.output(p, 2)[1], INFINITY);
  EXPECT_EQ(m.output(p, 3)[0], 1.0f);  // pow(0, 0) = 1
}

TEST(InterpFast, RewriteReplacesExactlyTheTranscendentals) {
  Program p;
  p.input_regs = {0};
  p.num_regs = 6;
  p.code = {Instr{Op::nrmrsq, 1, 0, 0, 0}, Instr{Op::pow, 2, 0, 1, 0}, Instr{Op::exp, 3, 0, 0, 0},
            Instr{Op::log, 4, 0, 0, 0}, Instr{Op::rsq, 5, 0, 0, 0}};
  p.output_regs = {2, 3, 4, 5};
  p.finalize();
  const uint64_t uid = p.uid;
  EXPECT_EQ(approximate_transcendentals(&p), 4);
  EXPECT_EQ(p.code[0].op, Op::nrmrsq_fast);
  EXPECT_EQ(p.code[1].op, Op::pow_fast);
  EXPECT_EQ(p.code[2].op, Op::exp_fast);
  EXPECT_EQ(p.code[3].op, Op::log_fast);
  EXPECT_EQ(p.code[4].op, Op::rsq);  // rsq keeps its inf/NaN rules: not approximated
  EXPECT_NE(p.uid, uid);             // machines rebind
  EXPECT_EQ(p.verify(), "");
}
