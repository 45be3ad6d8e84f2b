#include "interp/superinstructions.h"

namespace fxr::interp {

namespace {

// Length (2..4) of a dot product chain at i: mul t, a, b followed by mad t, x, y, t whose x, y
// are not t (they would read the partial sum) -- 0 when there is none.
int dot_length(const std::vector<Instr>& code, size_t i) {
  if (code[i].op != Op::mul) return 0;
  const uint16_t t = code[i].d;
  int n = 1;
  while (n < 4 && i + size_t(n) < code.size()) {
    const Instr& m = code[i + size_t(n)];
    if (m.op != Op::mad || m.d != t || m.c != t || m.a == t || m.b == t) break;
    ++n;
  }
  return n >= 2 ? n : 0;
}

// Whether code[i..i+3] after a 3-term dot into t is nrmrsq s, t and three muls by s:
// mul o_k, x_k, s (or s, x_k) where x_k is neither t, s nor an earlier o_j, and only the last
// o may be s (the earlier muls still read s). Then every value is read before it is replaced.
bool is_norm3_tail(const std::vector<Instr>& code, size_t i, uint16_t t) {
  if (i + 4 > code.size()) return false;
  const Instr& r = code[i];
  if ((r.op != Op::nrmrsq && r.op != Op::nrmrsq_fast) || r.a != t) return false;
  const uint16_t s = r.d;
  uint16_t outs[3];
  for (int k = 0; k < 3; ++k) {
    const Instr& m = code[i + 1 + size_t(k)];
    if (m.op != Op::mul) return false;
    const bool s_second = m.b == s;
    if (!s_second && m.a != s) return false;
    const uint16_t x = s_second ? m.a : m.b;
    if (x == t || x == s) return false;
    for (int j = 0; j < k; ++j)
      if (x == outs[j]) return false;
    if (k < 2 && m.d == s) return false;
    outs[k] = m.d;
  }
  return true;
}

}  // namespace

std::vector<Step> plan_steps(const Program& p) {
  std::vector<Step> steps;
  const std::vector<Instr>& code = p.code;
  size_t i = 0;
  while (i < code.size()) {
    Step s;
    s.first = uint32_t(i);
    const int n = dot_length(code, i);
    if (n == 3 && is_norm3_tail(code, i + 3, code[i].d)) {
      s.kind = code[i + 3].op == Op::nrmrsq ? StepKind::Norm3 : StepKind::Norm3Fast;
      s.count = 7;
    } else if (n >= 2) {
      s.kind = StepKind::Dot;
      s.count = uint8_t(n);
    }
    steps.push_back(s);
    i += s.count;
  }
  return steps;
}

}  // namespace fxr::interp
