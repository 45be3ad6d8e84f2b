// The scalar twin of the SIMD interpreter: the same program, one lane at a time, with the
// same lane functions. It exists to be obviously correct and to be compared against.
#include <cstdint>
#include <cstring>

#include "interp/machine.h"

namespace fxr::interp {

namespace scalar_twin {
#include "interp/lane_ops.inc"
}  // namespace scalar_twin

void run_instruction_scalar(const Program& p, const Instr& in, float* const* R, int n, uint64_t* live,
                            const Sampler* const* samplers) {
  using namespace scalar_twin;
  {
    if (in.op == Op::tex) {  // one call over the batch, as in the SIMD machine
      run_texture(p, in, R, n, samplers);
      return;
    }
    for (int l = 0; l < n; ++l) {
      const float A = R[in.a][l];
      const float B = R[in.b][l];
      const float C = R[in.c][l];
      (void)B;
      (void)C;
      switch (in.op) {
#define FXR_LANE_OP(name, expr) \
  case Op::name:                \
    R[in.d][l] = (expr);        \
    break;
#include "interp/op_semantics.inc"
#undef FXR_LANE_OP
        case Op::dsx: {
          int q = l & ~3, row = l & 2;
          R[in.d][l] = R[in.a][q + row + 1] - R[in.a][q + row];
          break;
        }
        case Op::dsy: {
          int q = l & ~3, col = l & 1;
          R[in.d][l] = R[in.a][q + 2 + col] - R[in.a][q + col];
          break;
        }
        case Op::kill:
          if (A != 0.0f) *live &= ~(uint64_t(1) << l);
          break;
        case Op::tex:
        case Op::Count:
          break;
      }
    }
  }
}

void run_program_scalar(const Program& p, float* const* R, int lanes, uint64_t* live,
                        const Sampler* const* samplers) {
  const int n = (lanes + kLaneChunk - 1) / kLaneChunk * kLaneChunk;
  // Instruction by instruction, lane by lane: no vector loop, no chunking. Derivatives read
  // neighbouring lanes of their source, which verify() guarantees is not their destination.
  for (const Instr& in : p.code) run_instruction_scalar(p, in, R, n, live, samplers);
}

}  // namespace fxr::interp
