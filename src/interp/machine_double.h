// The double-precision reference interpreter: the same Program evaluated with every register
// a double and every transcendental taken from libm in double (exp2, log2, sin, cos, atan2,
// sqrt). It is not a twin of the float machines (they must not be compared bit for bit with
// it); it is the high-precision reference that issue 9's error figures are measured against.
// Why libm and not fxr's lane polynomials widened: a reference has to be independent of the
// approximations it measures, and libm's double functions are accurate to about one double
// ulp, far below the float error being measured (2^-24 relative).
//
// Rules kept from the float machines because they are semantics, not precision: D3D9's
// 0 / 0 = 0, pow(x, 0) = 1 and pow(x, y) = 2^(y log2|x|), normalize(0) = 0 (nrmrsq), saturate
// mapping NaN to 0, fine derivatives within the 2x2 quad, kill. Texture instructions call the
// float sampler with the coordinates rounded to float (textures are float data anyway).
#pragma once

#include <cstdint>
#include <vector>

#include "interp/program.h"

namespace fxr::interp {

class DoubleMachine {
 public:
  // Runs `p` over `lanes` lanes (at most kMaxLanes; a multiple of 4 when the program takes
  // derivatives): inputs[i] points to `lanes` doubles for input scalar i. Constants are the
  // program's float constants widened. `live`: one bit per lane; kill clears bits.
  void run(const Program& p, const double* const* inputs, int lanes, uint64_t* live,
           const Sampler* const* samplers = nullptr);
  // Output scalar i's lanes after run().
  const double* output(const Program& p, size_t i) const {
    return regs_.data() + size_t(p.output_regs[i]) * size_t(lanes_);
  }

 private:
  std::vector<double> regs_;  // [num_regs][lanes_]
  int lanes_ = 0;
};

// One lane-wise op in double (not dsx, dsy, kill or tex): exposed for the tests.
double double_lane_op(Op op, double a, double b, double c);

}  // namespace fxr::interp
