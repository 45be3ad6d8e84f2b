// The instruction sets fxr's kernels are compiled for (files named *_isa.cpp, one build per
// ISA, chosen at run time). Results are identical on every one: the kernels use IEEE
// operations only, without FMA contraction, so the choice changes speed, never bits.
#pragma once

#include <cstdint>
#include <string>

namespace fxr::interp {

// Scalar: the interpreter's one-lane-at-a-time twin (other kernels use their generic build).
enum class Isa : uint8_t { Scalar, Generic, Sse4, Avx2, Avx512 };
const char* isa_name(Isa isa);
bool parse_isa(const std::string& s, Isa* out);  // "scalar", "generic", "sse4", "avx2", "avx512"
bool isa_supported(Isa isa);                     // does this CPU run it?
Isa best_isa();                                  // the widest supported

}  // namespace fxr::interp
