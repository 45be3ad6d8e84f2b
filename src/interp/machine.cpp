#include "interp/machine.h"

#include <atomic>
#include <cstring>

namespace fxr::interp {

static const OpInfo kOps[] = {
#define FXR_OP(name, n, meaning) {#name, n, meaning},
#include "interp/opcodes.def"
#undef FXR_OP
};

const OpInfo& op_info(Op op) {
  return kOps[int(op)];
}

void Program::finalize() {
  static std::atomic<uint64_t> next{1};
  uid = next.fetch_add(1);
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::Scalar:
      return "scalar";
    case Isa::Generic:
      return "generic";
    case Isa::Sse4:
      return "sse4";
    case Isa::Avx2:
      return "avx2";
    case Isa::Avx512:
      return "avx512";
  }
  return "?";
}

bool parse_isa(const std::string& s, Isa* out) {
  for (Isa i : {Isa::Scalar, Isa::Generic, Isa::Sse4, Isa::Avx2, Isa::Avx512}) {
    if (s == isa_name(i)) {
      *out = i;
      return true;
    }
  }
  return false;
}

bool isa_supported(Isa isa) {
  __builtin_cpu_init();
  switch (isa) {
    case Isa::Scalar:
    case Isa::Generic:
      return true;
    case Isa::Sse4:
      return __builtin_cpu_supports("sse4.2");
    case Isa::Avx2:
      return __builtin_cpu_supports("avx2");
    case Isa::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  }
  return false;
}

Isa best_isa() {
  for (Isa i : {Isa::Avx512, Isa::Avx2, Isa::Sse4})
    if (isa_supported(i)) return i;
  return Isa::Generic;
}

Machine::Machine(Isa isa) : isa_(isa_supported(isa) ? isa : best_isa()) {}

void Machine::bind(const Program& p) {
  // One 64-byte-aligned slot of kMaxLanes floats per register.
  storage_.assign(size_t(p.num_regs) * kMaxLanes + 16, 0.0f);
  uintptr_t addr = reinterpret_cast<uintptr_t>(storage_.data());
  base_ = reinterpret_cast<float*>((addr + 63) & ~uintptr_t(63));
  regs_.resize(p.num_regs);
  for (uint32_t r = 0; r < p.num_regs; ++r) regs_[r] = base_ + size_t(r) * kMaxLanes;
  for (const Program::Constant& c : p.constants) {
    float* dst = regs_[c.reg];
    for (int l = 0; l < kMaxLanes; ++l) dst[l] = c.value;
  }
  steps_ = plan_steps(p);
  bound_uid_ = p.uid;
}

void run_texture(const Program& p, const Instr& in, float* const* R, int lanes,
                 const Sampler* const* samplers) {
  const TexOperands& t = p.textures[in.a];
  const Sampler* s = (samplers && t.sampler < p.num_samplers) ? samplers[t.sampler] : nullptr;
  if (!s) {  // the unbound sampler: (0, 0, 0, 1)
    for (int c = 0; c < 4; ++c)
      for (int l = 0; l < lanes; ++l) R[in.d + c][l] = c == 3 ? 1.0f : 0.0f;
    return;
  }
  TexRequest req;
  req.dim = t.dim;
  req.mode = t.mode;
  req.lanes = lanes;
  for (int i = 0; i < 3; ++i) {
    req.coord[i] = t.coord[i] == kNoReg ? nullptr : R[t.coord[i]];
    req.gx[i] = t.gx[i] == kNoReg ? nullptr : R[t.gx[i]];
    req.gy[i] = t.gy[i] == kNoReg ? nullptr : R[t.gy[i]];
  }
  req.extra = t.extra == kNoReg ? nullptr : R[t.extra];
  for (int c = 0; c < 4; ++c) req.out[c] = R[in.d + c];
  s->sample(req);
}

void Machine::begin_steps(const Program& p, const float* const* inputs) {
  if (bound_uid_ != p.uid || regs_.size() != p.num_regs) bind(p);
  for (size_t i = 0; i < p.input_regs.size(); ++i) regs_[p.input_regs[i]] = const_cast<float*>(inputs[i]);
}

void Machine::step(const Program& p, size_t pc, int lanes, uint64_t* live, const Sampler* const* samplers) {
  if (pc >= p.code.size()) return;
  if (lanes > kMaxLanes) lanes = kMaxLanes;
  const int n = (lanes + kLaneChunk - 1) / kLaneChunk * kLaneChunk;
  run_instruction_scalar(p, p.code[pc], regs_.data(), n, live, samplers);
}

void Machine::run(const Program& p, const float* const* inputs, int lanes, uint64_t* live,
                  const Sampler* const* samplers) {
  if (bound_uid_ != p.uid || regs_.size() != p.num_regs) bind(p);
  // Inputs are read in place from the caller's arrays (no copy).
  for (size_t i = 0; i < p.input_regs.size(); ++i)
    regs_[p.input_regs[i]] = const_cast<float*>(inputs[i]);
  if (lanes > kMaxLanes) lanes = kMaxLanes;
  switch (isa_) {
    case Isa::Scalar:
      run_program_scalar(p, regs_.data(), lanes, live, samplers);
      break;
    case Isa::Generic:
      generic::run_program(p, steps_.data(), steps_.size(), regs_.data(), lanes, live, samplers);
      break;
    case Isa::Sse4:
      sse4::run_program(p, steps_.data(), steps_.size(), regs_.data(), lanes, live, samplers);
      break;
    case Isa::Avx2:
      avx2::run_program(p, steps_.data(), steps_.size(), regs_.data(), lanes, live, samplers);
      break;
    case Isa::Avx512:
      avx512::run_program(p, steps_.data(), steps_.size(), regs_.data(), lanes, live, samplers);
      break;
  }
}

}  // namespace fxr::interp
