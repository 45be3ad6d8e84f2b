// The Fast precision (issue 9): a program's transcendental ops replaced by the approximations
// of lane_ops.inc (nrmrsq -> nrmrsq_fast, exp -> exp_fast, log -> log_fast, pow -> pow_fast).
// Every interpreter runs the result with identical bits, as for any program; only the
// distance to the exact rules grows (bench/report measures it).
#pragma once

#include "interp/program.h"

namespace fxr::interp {

// Rewrites `p` in place and gives it a fresh uid. Returns how many instructions changed.
int approximate_transcendentals(Program* p);

}  // namespace fxr::interp
