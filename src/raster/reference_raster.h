// The scalar reference rasterizer: the simplest correct implementation of the same rules,
// kept as a first-class twin of the binned pipeline. Same front end (front_end.h) and the
// same output merger per pixel; then one triangle at a time, every quad of its bounding box,
// coverage by evaluating the edge functions directly at each pixel, interpolation one pixel
// at a time, one shader call per quad, no early depth rejection, one thread.
// Tests require the fast pipeline to match it bit for bit.
#pragma once

#include <functional>
#include <vector>

#include "raster/pipeline.h"

namespace fxr::raster {

DrawStats reference_draw(const DrawCall& call, const PipelineConfig& config);

// ---- the double-precision reference (issue 9: the error figures' reference) ----------------
// The draw's varyings and clip w per vertex as the vertex shader computed them in double.
struct DoubleVertices {
  std::vector<double> w;         // one per draw vertex
  std::vector<double> varyings;  // num_varyings per draw vertex, vertex-major (as ShadedVertices)
};
// The pixel shader in double over one quad: inputs [num_inputs][4], lane l the pixel
// (qx + (l & 1), qy + (l >> 1)); writes colour output 0 to color [4][4] (r, g, b, a planes).
using DoublePixelShader = std::function<void(const double* inputs, double* color)>;

// reference_draw with the arithmetic after coverage in double: perspective-correct
// barycentrics from the exact 16.8 vertex positions and the double 1/w, varyings interpolated
// in double, the pixel shader in double, blending in double, one rounding at the store.
// What stays as in the float draw, on purpose: coverage (exact integers already), and the
// decisions the float pixel shader and depth make (kill, alpha test, depth/stencil test, which
// surface is visible): `call.pixel_shader` is still run per quad for them, so the reference
// differs from the float image only where the float arithmetic rounds a colour differently,
// not where a sub-ulp depth difference would swap two surfaces. Vertices made by the clipper
// interpolate from the float varyings (the peers' scenes clip nothing).
DrawStats reference_draw_double(const DrawCall& call, const PipelineConfig& config,
                                const DoubleVertices& vertices, const DoublePixelShader& shader);

}  // namespace fxr::raster
