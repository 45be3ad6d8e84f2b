// The host side of the double-precision reference draw (issue 9's error reference): the
// vertex shader evaluated again in double (interp::DoubleMachine), its varyings and clip w
// handed with a double pixel shader to raster::reference_draw_double. One thread; slow by
// design. The float vertex stage has run already: its positions give the coverage.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "fx/lower.h"
#include "interp/sampler.h"
#include "raster/pipeline.h"

namespace fxr::host {

struct ReferenceDraw {
  const raster::DrawCall* call = nullptr;  // with the float vertex stage's vertices
  const fx::LoweredShader* vs = nullptr;
  const fx::LoweredShader* ps = nullptr;
  uint32_t vertex_count = 0;
  // Vertex shader input scalar `input` of draw vertex `vertex` (as the float stage fetched it).
  std::function<float(size_t input, size_t vertex)> vertex_input;
  int position_first = -1;  // the vertex shader's output scalar of POSITION.x
  // Per vertex shader output entry: (first varying, count), first < 0 for POSITION.
  std::vector<std::pair<int, int>> varying_of_output;
  int color_first = -1, color_count = 0;  // the pixel shader's COLOR0 output scalars
  const interp::Sampler* const* vs_samplers = nullptr;
  const interp::Sampler* const* ps_samplers = nullptr;
  bool d3d10_pixel_centers = false;
};

raster::DrawStats draw_double_reference(const ReferenceDraw& d);

}  // namespace fxr::host
