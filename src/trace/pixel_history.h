// Pixel history: every fragment of the traced draws that reached one pixel, in draw order,
// with the values the pipeline computed for it, and for each one that left no colour the
// reason. A FrameTrace (host/frame_trace.h) the renderer reports to while the frame is drawn.
#pragma once

#include <fxr/trace.h>

#include <mutex>
#include <vector>

#include "host/frame_trace.h"
#include "raster/clip.h"

namespace fxr::trace {

class PixelHistoryRecorder : public host::FrameTrace {
 public:
  PixelHistoryRecorder(int x, int y);
  raster::Rect merge_filter() const override { return raster::Rect{x_, y_, x_ + 1, y_ + 1}; }
  void begin_draw(const host::TracedDraw& draw) override;
  void end_draw() override;
  void triangle(const raster::TriangleEvent& e) override;
  void batch(const raster::BatchEvent& e) override;
  void merged(const raster::BatchEvent& batch, const raster::MergeEvent& e) override;
  // The history, with the pixel's final stored values.
  PixelHistory finish(const raster::RenderTarget& target, const raster::DepthStencil& depth);

 private:
  // A triangle of the current draw that concerns the pixel.
  struct Candidate {
    uint32_t primitive = 0;
    int piece = 0;
    uint32_t outcodes = 0;
    raster::TriangleFate fate = raster::TriangleFate::Drawn;
    bool covered = false;           // Drawn: covers() at the pixel
    bool unclipped_covers = false;  // clipped primitives: the unclipped triangle covers it
    bool back = false;              // Culled: counter-clockwise on screen
    bool no_area = false;           // Culled: zero area on screen
    std::array<int64_t, 3> edges{};
    std::array<bool, 3> top_left{};
    uint32_t ref[3] = {};
  };
  struct Record {
    Fragment fragment;
    uint32_t ref[3] = {};  // the set-up triangle's vertex references (shaded fragments)
    int lane = -1;         // waiting for merged()
  };
  Fragment base_fragment(uint32_t primitive) const;
  void explain_merge(Record* r, const raster::MergeEvent& e) const;

  int x_, y_;
  std::mutex mutex_;  // triangle() comes from several workers
  host::TracedDraw draw_;
  std::vector<std::string> input_names_;
  raster::OutputMergerPlan plan_;
  raster::SetupParams setup_;
  raster::RasterState state_;
  std::vector<Candidate> candidates_;
  std::vector<Record> records_;  // shaded fragments of the current draw, in merge order
  std::vector<Fragment> history_;
};

}  // namespace fxr::trace
