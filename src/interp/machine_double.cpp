#include "interp/machine_double.h"

#include <cmath>

#include "interp/machine.h"

namespace fxr::interp {

double double_lane_op(Op op, double a, double b, double c) {
  switch (op) {
    case Op::mov:
      return a;
    case Op::add:
      return a + b;
    case Op::sub:
      return a - b;
    case Op::mul:
      return a * b;
    case Op::div:
      return (a == 0.0 && !(b != 0.0)) ? 0.0 : a / b;
    case Op::mad:
      return a * b + c;
    case Op::min:
      return a < b ? a : b;
    case Op::max:
      return a > b ? a : b;
    case Op::neg:
      return -a;
    case Op::abs:
      return std::fabs(a);
    case Op::sat: {
      double t = a > 0.0 ? a : 0.0;
      return t < 1.0 ? t : 1.0;
    }
    case Op::rcp:
      return 1.0 / a;
    case Op::rsq:
      return 1.0 / std::sqrt(a);
    case Op::nrmrsq:
    case Op::nrmrsq_fast:
      return a > 0.0 && !std::isinf(a) ? 1.0 / std::sqrt(a) : 0.0;
    case Op::sqrt:
      return std::sqrt(a);
    case Op::exp:
    case Op::exp_fast:
      return std::exp2(a);
    case Op::log:
    case Op::log_fast:
      return std::log2(a);
    case Op::pow:
    case Op::pow_fast:
      return b == 0.0 ? 1.0 : std::exp2(b * std::log2(std::fabs(a)));
    case Op::frc:
      return a - std::floor(a);
    case Op::floor:
      return std::floor(a);
    case Op::ceil:
      return std::ceil(a);
    case Op::trunc:
      return std::trunc(a);
    case Op::round:
      return std::nearbyint(a);  // round half to even (the default rounding mode)
    case Op::sin:
      return std::sin(a);
    case Op::cos:
      return std::cos(a);
    case Op::atan2:
      return std::atan2(a, b);
    case Op::slt:
      return a < b ? 1.0 : 0.0;
    case Op::sge:
      return a >= b ? 1.0 : 0.0;
    case Op::seq:
      return a == b ? 1.0 : 0.0;
    case Op::sne:
      return a != b ? 1.0 : 0.0;
    case Op::sel:
      return a != 0.0 ? b : c;
    case Op::cmp:
      return a >= 0.0 ? b : c;
    case Op::land:
      return (a != 0.0 && b != 0.0) ? 1.0 : 0.0;
    case Op::lor:
      return (a != 0.0 || b != 0.0) ? 1.0 : 0.0;
    case Op::lnot:
      return a == 0.0 ? 1.0 : 0.0;
    case Op::isnan:
      return std::isnan(a) ? 1.0 : 0.0;
    case Op::isinf:
      return std::isinf(a) ? 1.0 : 0.0;
    case Op::sign:
      return a > 0.0 ? 1.0 : (a < 0.0 ? -1.0 : 0.0);
    case Op::dsx:
    case Op::dsy:
    case Op::kill:
    case Op::tex:
    case Op::Count:
      break;
  }
  return 0.0;
}

void DoubleMachine::run(const Program& p, const double* const* inputs, int lanes, uint64_t* live,
                        const Sampler* const* samplers) {
  if (lanes > kMaxLanes) lanes = kMaxLanes;
  lanes_ = lanes;
  const size_t n = size_t(lanes);
  regs_.assign(size_t(p.num_regs) * n, 0.0);
  auto reg = [&](uint16_t r) { return regs_.data() + size_t(r) * n; };
  for (size_t i = 0; i < p.input_regs.size(); ++i)
    for (size_t l = 0; l < n; ++l) reg(p.input_regs[i])[l] = inputs[i][l];
  for (const Program::Constant& c : p.constants)
    for (size_t l = 0; l < n; ++l) reg(c.reg)[l] = double(c.value);
  for (const Instr& in : p.code) {
    double* d = reg(in.d);
    const double* a = reg(in.a);
    switch (in.op) {
      case Op::dsx:
        for (size_t l = 0; l < n; ++l) {
          size_t q = l & ~size_t(3), row = l & 2;
          d[l] = a[q + row + 1] - a[q + row];
        }
        break;
      case Op::dsy:
        for (size_t l = 0; l < n; ++l) {
          size_t q = l & ~size_t(3), col = l & 1;
          d[l] = a[q + 2 + col] - a[q + col];
        }
        break;
      case Op::kill:
        for (size_t l = 0; l < n; ++l)
          if (a[l] != 0.0) *live &= ~(uint64_t(1) << l);
        break;
      case Op::tex: {
        // The float sampler on float coordinates: a texture's texels are float data, and the
        // filter weights' precision is the sampler's (not the interpreter's) business.
        std::vector<float> scratch(size_t(p.num_regs) * kMaxLanes, 0.0f);
        std::vector<float*> fregs(p.num_regs);
        for (uint32_t r = 0; r < p.num_regs; ++r) {
          fregs[r] = scratch.data() + size_t(r) * kMaxLanes;
          for (size_t l = 0; l < n; ++l) fregs[r][l] = float(reg(uint16_t(r))[l]);
        }
        run_texture(p, in, fregs.data(), (lanes + 3) / 4 * 4, samplers);
        for (int c = 0; c < 4; ++c)
          for (size_t l = 0; l < n; ++l) reg(uint16_t(in.d + c))[l] = double(fregs[in.d + c][l]);
        break;
      }
      default: {
        const double* b = reg(in.b);
        const double* c = reg(in.c);
        for (size_t l = 0; l < n; ++l) d[l] = double_lane_op(in.op, a[l], b[l], c[l]);
        break;
      }
    }
  }
}

}  // namespace fxr::interp
