// The trace hook seen from the host renderer: the pipeline's (raster/trace.h) plus what only
// the host knows — which draw and pass is running, the names of the shaders' inputs and
// outputs, the mesh before the vertex shader and the vertex shader's results.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fx/effect.h"
#include "interp/sampler.h"
#include "raster/trace.h"

namespace fxr::host {

struct TracedDraw {
  int draw = 0;  // draw call (mesh x pass) since the trace began
  int item = 0, pass = 0;
  std::string pass_name;
  const raster::DrawCall* call = nullptr;  // its state, viewport, vertices and targets
  bool d3d10_pixel_centers = false;
  // The mesh as the vertex shader reads it: object-space positions (3 floats per vertex) and
  // the index list (empty: non-indexed).
  const float* object_positions = nullptr;
  uint32_t vertex_count = 0;
  const std::vector<uint32_t>* indices = nullptr;
  // Vertex shader input scalar i of vertex v, exactly as it was fetched.
  std::function<float(uint32_t v, size_t i)> vertex_input;
  std::vector<std::string> vertex_input_names;  // per input scalar, "NORMAL0.y"
  std::vector<std::string> varying_names;       // per ShadedVertices varying, "TEXCOORD1.x"
  std::vector<std::string> pixel_input_names;   // per pixel shader input scalar
  const fx::LoweredShader* vertex_shader = nullptr;
  const fx::LoweredShader* pixel_shader = nullptr;
  const interp::Sampler* const* vertex_samplers = nullptr;  // the shaders' bound samplers
  const interp::Sampler* const* pixel_samplers = nullptr;
  const fx::SourceManager* sources = nullptr;  // the effect's files (for source lines)
};

class FrameTrace : public raster::PipelineTrace {
 public:
  // Before each draw is handed to the pipeline (after the vertex shader ran) and after it.
  virtual void begin_draw(const TracedDraw&) {}
  virtual void end_draw() {}
};

}  // namespace fxr::host
