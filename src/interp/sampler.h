// The sampler interface the interpreter's texture instructions call.
//
// A texture instruction samples all lanes of a batch at once: coordinates arrive as SoA
// arrays of the batch's lanes (quad layout: lane 4q+0 top-left, +1 top-right, +2 bottom-left,
// +3 bottom-right), and the sampler writes four SoA result arrays. Implicit derivatives
// (tex2D in a pixel shader) are taken inside the sampler from the quad's lanes, so helper
// lanes matter and must hold extrapolated coordinates; in a vertex shader (no quads) only
// the explicit-LOD forms are allowed.
#pragma once

#include <cstdint>

namespace fxr::interp {

enum class TexDim : uint8_t { Tex1D, Tex2D, Tex3D, Cube };

enum class TexMode : uint8_t {
  Implicit,  // LOD from the quad's derivatives of the coordinates (pixel shaders)
  Bias,      // implicit LOD + `extra` (tex2Dbias: the coordinate's w)
  Lod,       // LOD = `extra` (tex2Dlod: the coordinate's w)
  Grad,      // LOD from explicit gradients (ddx in gx, ddy in gy)
  // A texel fetch (the D3D10 method `Load`): the coordinates are texel indices (integers held
  // as floats, truncated toward zero), `extra` the mip level. No filtering, no address mode,
  // no sampler state: a texel outside the level, or a level outside the chain, reads
  // (0, 0, 0, 0), as D3D10 defines an out-of-range Load.
  Fetch,
};

struct TexRequest {
  TexDim dim = TexDim::Tex2D;
  TexMode mode = TexMode::Implicit;
  int lanes = 0;                      // multiple of 4
  const float* coord[3] = {};         // u, v, w (w: 3D / cube only)
  const float* extra = nullptr;       // bias or LOD per lane (Bias / Lod)
  const float* gx[3] = {};            // Grad: d(coord)/dx per lane
  const float* gy[3] = {};            // Grad: d(coord)/dy per lane
  float* out[4] = {};                 // r, g, b, a per lane
};

class Sampler {
 public:
  virtual ~Sampler() = default;
  // Must be thread-safe (called concurrently from workers) and deterministic: the same
  // coordinates give the same bits regardless of the lane or batch they arrive in.
  virtual void sample(const TexRequest& req) const = 0;
};

}  // namespace fxr::interp
