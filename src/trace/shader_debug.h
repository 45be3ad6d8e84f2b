// Stepping through a shader: the pixel shader of the fragments that reach one pixel (with
// their quads, helper lanes included, so derivatives are the render's) or the vertex shader of
// one vertex, one instruction at a time on the interpreter's own lane state
// (Machine::begin_steps / step), recording what each instruction reads and writes.
#pragma once

#include <fxr/trace.h>

#include <vector>

#include "host/frame_trace.h"

namespace fxr::trace {

class ShaderDebugRecorder : public host::FrameTrace {
 public:
  static ShaderDebugRecorder pixel(int x, int y) { return ShaderDebugRecorder(true, x, y, 0); }
  static ShaderDebugRecorder vertex(uint32_t v) { return ShaderDebugRecorder(false, 0, 0, v); }
  void begin_draw(const host::TracedDraw& draw) override;
  void end_draw() override { draw_ = host::TracedDraw{}; }
  void batch(const raster::BatchEvent& e) override;
  std::vector<ShaderDebug> finish() { return std::move(runs_); }

 private:
  ShaderDebugRecorder(bool pixel, int x, int y, uint32_t v)
      : pixel_(pixel), x_(x), y_(y), vertex_(v) {}
  bool pixel_;
  int x_, y_;
  uint32_t vertex_;
  host::TracedDraw draw_;
  std::vector<ShaderDebug> runs_;
};

}  // namespace fxr::trace
