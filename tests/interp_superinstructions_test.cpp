// Superinstructions (interp/superinstructions.h): the planner fuses the dot-product and
// normalize sequences the compiler emits and refuses the ones whose register reuse would change
// a result; every ISA running the fused steps matches the scalar twin (which never fuses) bit
// for bit, on programs built from those sequences with registers reused at random.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "interp/machine.h"
#include "interp/superinstructions.h"
#include "raster/pipeline.h"

using namespace fxr::interp;

namespace {

uint32_t canonical(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return f != f ? 0x7fc00000u : u;
}

// normalize(v0, v1, v2) into r3, r4, r5 as the lowering emits it (t = s = r3).
std::vector<Instr> normalize_code() {
  return {Instr{Op::mul, 3, 0, 0, 0},    Instr{Op::mad, 3, 1, 1, 3}, Instr{Op::mad, 3, 2, 2, 3},
          Instr{Op::nrmrsq, 3, 3, 0, 0}, Instr{Op::mul, 4, 0, 3, 0}, Instr{Op::mul, 5, 1, 3, 0},
          Instr{Op::mul, 3, 2, 3, 0}};
}

Program program(std::vector<Instr> code, uint32_t regs) {
  Program p;
  p.input_regs = {0, 1, 2};
  p.num_regs = regs;
  p.code = std::move(code);
  for (uint16_t r = 3; r < regs; ++r) p.output_regs.push_back(r);
  p.finalize();
  return p;
}

}  // namespace

TEST(InterpSuperinstructions, PlannerFusesDotsAndNormalizesOnlyWhereExact) {
  std::vector<Step> s = plan_steps(program(normalize_code(), 6));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].kind, StepKind::Norm3);
  EXPECT_EQ(s[0].count, 7);
  // The Fast precision's normalize fuses too.
  std::vector<Instr> f = normalize_code();
  f[3].op = Op::nrmrsq_fast;
  s = plan_steps(program(f, 6));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].kind, StepKind::Norm3Fast);
  // A mad reading the partial sum as a factor: not a dot product.
  s = plan_steps(program({Instr{Op::mul, 3, 0, 1, 0}, Instr{Op::mad, 3, 3, 2, 3}}, 4));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].kind, StepKind::Single);
  // A 4-term dot product, then a lone mul.
  s = plan_steps(
      program({Instr{Op::mul, 3, 0, 1, 0}, Instr{Op::mad, 3, 1, 2, 3}, Instr{Op::mad, 3, 2, 2, 3},
               Instr{Op::mad, 3, 0, 0, 3}, Instr{Op::mul, 4, 3, 3, 0}},
              5));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].kind, StepKind::Dot);
  EXPECT_EQ(s[0].count, 4);
  // A normalize whose second mul reads the first one's result: the dot is fused, the rest not.
  std::vector<Instr> c = normalize_code();
  c[5] = Instr{Op::mul, 5, 4, 3, 0};
  s = plan_steps(program(c, 6));
  EXPECT_EQ(s[0].kind, StepKind::Dot);
  EXPECT_EQ(s.size(), 5u);
  // The first mul overwriting s, which the later muls still read: not fused as a normalize.
  c = normalize_code();
  c[3] = Instr{Op::nrmrsq, 4, 3, 0, 0};
  c[4] = Instr{Op::mul, 4, 0, 4, 0};
  c[5] = Instr{Op::mul, 5, 1, 4, 0};
  c[6] = Instr{Op::mul, 3, 2, 4, 0};
  s = plan_steps(program(c, 6));
  EXPECT_EQ(s[0].kind, StepKind::Dot);
}

TEST(InterpSuperinstructions, EveryIsaMatchesTheScalarTwinOnFusedSequences) {
  fxr::raster::set_thread_float_environment();
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> reg(0, 9), coin(0, 3);
  std::uniform_real_distribution<float> value(-3.0f, 3.0f);
  int fused = 0, compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Registers 0-2 inputs, 3-9 temporaries (all written first by movs); then sequences of
    // normalizes and dot products over random registers, some fusible, some not.
    std::vector<Instr> code;
    for (uint16_t r = 3; r < 10; ++r) code.push_back(Instr{Op::mov, r, uint16_t(r % 3), 0, 0});
    auto any = [&] { return uint16_t(reg(rng)); };
    auto temp = [&] { return uint16_t(3 + reg(rng) % 7); };
    for (int k = 0; k < 6; ++k) {
      uint16_t t = temp(), s = coin(rng) ? t : temp();
      code.push_back(Instr{Op::mul, t, any(), any(), 0});
      code.push_back(Instr{Op::mad, t, any(), any(), coin(rng) ? t : any()});
      code.push_back(Instr{Op::mad, t, any(), any(), t});
      if (coin(rng) == 0) continue;  // a dot product alone
      code.push_back(
          Instr{coin(rng) & 1 ? Op::nrmrsq : Op::nrmrsq_fast, s, coin(rng) ? t : any(), 0, 0});
      for (int m = 0; m < 3; ++m) {
        uint16_t x = any();
        code.push_back(coin(rng) & 1 ? Instr{Op::mul, temp(), x, s, 0}
                                     : Instr{Op::mul, temp(), s, x, 0});
      }
    }
    Program p = program(code, 10);
    ASSERT_EQ(p.verify(), "");
    for (const Step& st : plan_steps(p)) fused += st.kind != StepKind::Single;
    alignas(64) float in[3][kMaxLanes];
    const float* ptrs[3] = {in[0], in[1], in[2]};
    for (auto& row : in)
      for (float& f : row) f = coin(rng) == 0 ? 0.0f : value(rng);
    for (int lanes : {kMaxLanes, 20}) {
      Machine twin(Isa::Scalar);
      uint64_t live_twin = ~uint64_t(0);
      twin.run(p, ptrs, lanes, &live_twin);
      for (Isa isa : {Isa::Generic, Isa::Sse4, Isa::Avx2, Isa::Avx512}) {
        if (!isa_supported(isa)) continue;
        Machine m(isa);
        uint64_t live = ~uint64_t(0);
        m.run(p, ptrs, lanes, &live);
        for (size_t o = 0; o < p.output_regs.size(); ++o)
          for (int l = 0; l < lanes; ++l)
            ASSERT_EQ(canonical(m.output(p, o)[l]), canonical(twin.output(p, o)[l]))
                << isa_name(isa) << " trial " << trial << " output " << o << " lane " << l << "\n"
                << p.disassemble();
        ++compared;
      }
    }
  }
  EXPECT_GT(fused, 1000);
  EXPECT_GT(compared, 800);
}
