// The pipeline's one trace hook. A DrawCall may carry a PipelineTrace; then the front end
// reports every triangle it sets up (or why it sets up none), each tile reports every pixel
// shader batch (quads, coverage, inputs, outputs), and the pixels the trace names in
// merge_filter() go through the output merger one fragment at a time with their stored values
// reported before and after. With a null pointer (the normal render) the pipeline checks it
// once per triangle and once per shader batch and does nothing else.
//
// Every value a trace sees is the one the pipeline computes: the events point at the
// pipeline's own arrays, and the traced merge is merge_batch on one-quad (or one-lane)
// sub-batches, in the same order (pixels are independent in the output merger, so merging a
// lane alone gives the same result). The one difference: early depth rejection is off while a
// trace is on, so that every covered pixel reaches the shader; it is used only when it cannot
// change a pixel (pipeline.h), and the tests compare the traced image with the normal one.
#pragma once

#include <cstddef>
#include <cstdint>

#include "raster/output_merger.h"
#include "raster/pipeline.h"
#include "raster/setup.h"

namespace fxr::raster {

enum class TriangleFate : uint8_t {
  Drawn,        // set up and binned
  Culled,       // the cull mode's winding, or zero area (setup.h)
  Empty,        // covers no sample inside the draw rectangle
  ClippedAway,  // nothing left after clipping
  NonFinite,    // a position is NaN or infinite: the primitive is dropped
};

// One triangle of a primitive as the front end leaves it. A clipped primitive gives one event
// per triangle of its clipped polygon (piece 0, 1, ...) or one ClippedAway event.
struct TriangleEvent {
  uint32_t primitive = 0;
  uint32_t draw_vertex[3] = {};   // the primitive's vertices in the draw
  const float* original[3] = {};  // their clip-space positions
  uint32_t outcodes = 0;          // planes (clip.h order) some vertex is outside; 0: unclipped
  int piece = 0;
  const float* position[3] = {};  // clip space of this triangle (null: ClippedAway, NonFinite)
  uint32_t ref[3] = {};           // vertex references (kClippedVertexBit: made by the clipper)
  TriangleFate fate = TriangleFate::Drawn;
  const TriangleSetup* setup = nullptr;  // Drawn: the set-up triangle
};

// One pixel shader batch of a tile, after the shader ran and before the output merger.
struct BatchEvent {
  int num_quads = 0;
  const int* quad_x = nullptr;
  const int* quad_y = nullptr;
  const TriangleSetup* const* quad_triangle = nullptr;
  uint64_t covered = 0;           // lanes the rasterizer covered (the others are helper lanes)
  uint64_t live = 0;              // covered lanes the shader did not kill
  const float* inputs = nullptr;  // [num_inputs][kBatchLanes], as the shader read them
  size_t num_inputs = 0;
  const float* color = nullptr;  // [4][kBatchLanes]: colour output 0
  const float* depth = nullptr;  // [kBatchLanes]: the depth the output merger tests
  bool shader_depth = false;     // depth is the shader's output (else interpolated + bias)
};

// A pixel's stored values: colour as merge_pixel reads it (unorm8 / 255 or the float), the
// depth buffer's word (D24 integer or D32F bits) and the stencil byte.
struct StoredPixel {
  float color[4] = {};
  uint32_t depth = 0;
  uint8_t stencil = 0;
};

// One fragment of a traced pixel through the output merger.
struct MergeEvent {
  int lane = 0;  // in the batch
  int x = 0, y = 0;
  StoredPixel before, after;
  bool written = false;  // merge_pixel's result: the tests passed and colour was stored
};

class PipelineTrace {
 public:
  virtual ~PipelineTrace() = default;
  // Pixels merged one fragment at a time and reported through merged() (empty: none).
  virtual Rect merge_filter() const { return {}; }
  // Called from the front end's workers, concurrently.
  virtual void triangle(const TriangleEvent&) {}
  // Called by the worker of a tile: one tile's batches in order, tiles concurrently.
  virtual void batch(const BatchEvent&) {}
  // After batch(), for each fragment in merge_filter(), in merge order.
  virtual void merged(const BatchEvent&, const MergeEvent&) {}
};

// A pixel's stored values (x, y inside the target).
StoredPixel read_stored_pixel(const OutputMergerPlan& plan, int x, int y);

// merge_batch with a trace: quad by quad in order, each fragment inside the trace's filter
// merged alone and reported. Returns pixels written, as merge_batch.
uint64_t merge_batch_traced(const OutputMergerPlan& plan, const MergeBatch& batch,
                            const BatchEvent& event, PipelineTrace& trace);

}  // namespace fxr::raster
