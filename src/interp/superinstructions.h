// Superinstructions: sequences of the bytecode that the SIMD machines run as one dispatch,
// keeping the intermediate values in vector registers instead of storing and reloading a
// register of 64 lanes per instruction. Profiling fill and phong_ps showed the dot products
// and normalizes (`mul; mad; mad` and that plus `nrmrsq; mul; mul; mul`) are over a third of
// their pixel shaders' instructions.
//
// A superinstruction computes exactly the float operations of the instructions it covers, in
// their order and with their operands, and leaves every register they write with its final
// value; so results are bit-identical to running the instructions one by one (the scalar twin
// never fuses; tests compare). The planner fuses only where that is plainly so: see the
// conditions in superinstructions.cpp.
#pragma once

#include <cstdint>
#include <vector>

#include "interp/program.h"

namespace fxr::interp {

enum class StepKind : uint8_t {
  Single,     // code[first] alone
  Dot,        // mul t, a, b; then count - 1 times: mad t, x, y, t   (count 2..4)
  Norm3,      // a 3-term Dot into t; nrmrsq s, t; mul o0..o2, (x_k, s) in either order
  Norm3Fast,  // the same with nrmrsq_fast (the Fast precision)
};

struct Step {
  uint32_t first = 0;  // index of the first instruction in Program::code
  uint8_t count = 1;   // instructions covered
  StepKind kind = StepKind::Single;
};

// The steps of `p` in order, covering every instruction once.
std::vector<Step> plan_steps(const Program& p);

}  // namespace fxr::interp
