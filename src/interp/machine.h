// The interpreter: runs a Program over a batch of lanes (up to kMaxLanes).
//
// The SIMD machine executes each instruction over all lanes with a loop the compiler
// vectorises for the ISA of its translation unit (machine_isa.cpp is built once per ISA);
// the scalar twin (Isa::Scalar) runs the same program one lane at a time. Both use the same
// lane functions (lane_ops.inc, op_semantics.inc) and so produce identical bits; tests check.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "interp/isa.h"
#include "interp/program.h"
#include "interp/superinstructions.h"

namespace fxr::interp {

inline constexpr int kMaxLanes = 64;
inline constexpr int kLaneChunk = 16;  // lanes are processed in chunks of this many

// Per-worker interpreter state: the register file and the constants of the last program.
class Machine {
 public:
  explicit Machine(Isa isa = best_isa());
  Isa isa() const { return isa_; }
  // Runs `p` over `lanes` lanes (rounded up to a multiple of kLaneChunk, at most kMaxLanes).
  // inputs[i] points to kMaxLanes floats for input scalar i. `live` holds one bit per lane;
  // kill clears bits. After the run, output(i) points to output scalar i's lanes.
  // samplers[i] serves texture slot i (null or missing: the unbound sampler, (0, 0, 0, 1)).
  void run(const Program& p, const float* const* inputs, int lanes, uint64_t* live,
           const Sampler* const* samplers = nullptr);
  const float* output(const Program& p, size_t i) const { return regs_[p.output_regs[i]]; }
  // Single steps (the debugger): begin_steps binds `p` and the inputs as run() does; step(pc)
  // executes instruction pc alone over `lanes` lanes with the scalar twin's code for it (the
  // same lane functions, so the same bits as any machine); reg(r) is register r's lanes.
  void begin_steps(const Program& p, const float* const* inputs);
  void step(const Program& p, size_t pc, int lanes, uint64_t* live, const Sampler* const* samplers = nullptr);
  const float* reg(uint16_t r) const { return regs_[r]; }

 private:
  void bind(const Program& p);
  Isa isa_;
  uint64_t bound_uid_ = 0;
  std::vector<float, std::allocator<float>> storage_;
  std::vector<float*> regs_;
  float* base_ = nullptr;
  std::vector<Step> steps_;  // the bound program as the SIMD machines run it
};

// Entry points of the per-ISA kernels (machine_isa.cpp).
#define FXR_DECLARE_ISA(ns)                                                                   \
  namespace ns {                                                                              \
  void run_program(const Program& p, const Step* steps, size_t num_steps, float* const* regs, \
                   int lanes, uint64_t* live, const Sampler* const* samplers);                \
  }
FXR_DECLARE_ISA(generic)
FXR_DECLARE_ISA(sse4)
FXR_DECLARE_ISA(avx2)
FXR_DECLARE_ISA(avx512)
#undef FXR_DECLARE_ISA
void run_program_scalar(const Program& p, float* const* regs, int lanes, uint64_t* live,
                        const Sampler* const* samplers);
// One instruction of the scalar twin over n lanes (a multiple of kLaneChunk).
void run_instruction_scalar(const Program& p, const Instr& in, float* const* regs, int n, uint64_t* live,
                            const Sampler* const* samplers);
// The texture instruction, shared by every interpreter (it is one call over all lanes).
void run_texture(const Program& p, const Instr& in, float* const* regs, int lanes,
                 const Sampler* const* samplers);

}  // namespace fxr::interp
