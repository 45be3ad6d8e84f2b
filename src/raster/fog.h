// The fog stage: Direct3D 9's fixed fog blend, applied to colour output 0 right after the
// pixel shader (or the fixed-function pixel stage).
//
// Where it sits (../shared/spec/d3d9-reference.md §3, item 6): after the pixel shader, before
// alpha blending. The list puts the alpha test (item 4) earlier; fog changes RGB only, and the
// alpha test reads only alpha, so applying fog to the shader's output before the output merger
// is the same thing.
//
// What it does (d3d9-reference §2.2, "Fog formulas"):
//   LINEAR f = (end - d) / (end - start)   EXP f = e^-(d density)   EXP2 f = e^-((d density)^2)
//   f is clamped to [0, 1]; colour.rgb = f colour.rgb + (1 - f) FogColor.rgb; alpha untouched.
//   LINEAR with start == end gives f = 0 (fully fogged) for every d: Wine's fog_test
//   (../shared/corpus/d3d9-cases.md case 15, the FOGSTART = FOGEND = 512 scene) shows
//   Windows drivers fog everything then, where the formula would divide by zero.
//
// Which factor:
//   - FogTableMode != NONE (pixel or table fog): f from the pixel's depth. The depth is
//     eye-relative w when the projection is not affine (its fourth column is not (0, 0, 0, 1)),
//     device z otherwise (MS docs "Pixel Fog (Direct3D 9)": "Direct3D checks the fourth column
//     of the projection matrix. If the coefficients are [0,0,0,1] (for an affine projection)
//     the system will use z-based depth values for fog"; w is recovered as 1/RHW). Both are
//     interpolated varyings the host appends (append_fog_varyings): w alone, perspective-correct
//     (which gives the true w), or clip z and w, whose ratio is the screen-linear z.
//   - otherwise (vertex fog): f is an interpolated per-vertex factor, clamped per pixel: the
//     vertex shader's FOG output (oFog), or the fixed-function vertex stage's factor.
//   - none at all for shader model 3 (vs_3_0 / ps_3_0 have no fixed fog: HLSL shader-model-3).
//
// Determinism: the stage is scalar code, one lane at a time, the same on every raster kernel
// build and thread count (no per-ISA fast path, so there is no twin to keep in step).
#pragma once

#include <cstdint>
#include <vector>

#include "raster/pipeline.h"
#include "raster/raster_state.h"

namespace fxr::raster {

// The fog factor of distance d (1: no fog, 0: fully fogged), clamped to [0, 1]; NaN gives 0.
// FogMode::None gives 1.
float fog_factor(FogMode mode, float d, float start, float end, float density);

enum class FogSource : uint8_t {
  Off,     // no fog blend
  Vertex,  // one varying: the interpolated per-vertex factor
  PixelZ,  // two varyings: clip z and clip w (d = z / w)
  PixelW,  // one varying: clip w (d = w)
};

struct FogPlan {
  FogSource source = FogSource::Off;
  FogMode mode = FogMode::None;  // the table mode, for the pixel sources
  float start = 0.0f, end = 1.0f, density = 1.0f;
  float color[3] = {0, 0, 0};  // FogColor r g b in [0, 1]
  int varyings() const {
    return source == FogSource::PixelZ ? 2 : source == FogSource::Off ? 0 : 1;
  }
};

// The draw's fog stage. `shader_model_3`: the vertex or the pixel shader is a 3_0 profile
// (then no fog). `projection_affine`: the projection's fourth column is (0, 0, 0, 1).
FogPlan make_fog_plan(const FogState& state, bool shader_model_3, bool projection_affine);

// Whether a row-vector (D3D) projection matrix m[row][col] is affine (fourth column 0, 0, 0, 1).
bool projection_is_affine(const float m[4][4]);

// Appends the plan's pixel-fog varyings (clip z and w, or w) to every vertex of `sv`, from
// sv->position; returns the index of the first. Nothing is appended for Off and Vertex.
uint32_t append_fog_varyings(const FogPlan& plan, ShadedVertices* sv);

// The fog blend over lanes [0, lanes) of a shader batch: `in` holds the plan's interpolated
// varyings (plan.varyings() planes of kBatchLanes floats), `color` the r, g, b, a planes.
void apply_fog(const FogPlan& plan, const float* const in[2], float* color, int lanes);

}  // namespace fxr::raster
