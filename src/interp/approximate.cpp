#include "interp/approximate.h"

namespace fxr::interp {

int approximate_transcendentals(Program* p) {
  int changed = 0;
  for (Instr& in : p->code) {
    Op fast = in.op;
    switch (in.op) {
      case Op::nrmrsq:
        fast = Op::nrmrsq_fast;
        break;
      case Op::exp:
        fast = Op::exp_fast;
        break;
      case Op::log:
        fast = Op::log_fast;
        break;
      case Op::pow:
        fast = Op::pow_fast;
        break;
      default:
        break;
    }
    if (fast != in.op) {
      in.op = fast;
      ++changed;
    }
  }
  p->finalize();
  return changed;
}

}  // namespace fxr::interp
