// One vertex through the vertex stage and the front end: its shader inputs and outputs, the
// clip tests, NDC and the snapped screen position, computed by the pipeline's own functions
// (clip_outcode, snap_vertex) on the vertex shader's own results.
#pragma once

#include <fxr/trace.h>

#include <vector>

#include "host/frame_trace.h"

namespace fxr::trace {

class VertexRecorder : public host::FrameTrace {
 public:
  explicit VertexRecorder(uint32_t vertex) : vertex_(vertex) {}
  void begin_draw(const host::TracedDraw& draw) override;
  std::vector<VertexTrace> finish() { return std::move(traces_); }

 private:
  uint32_t vertex_;
  std::vector<VertexTrace> traces_;
};

}  // namespace fxr::trace
