// What the tile rasterizer computes per lane for a run of quads of one triangle, once the
// quads are known: depth (interpolated z plus bias, and as the buffer stores it), the early
// depth test, and the pixel shader inputs (perspective-correct barycentrics, then every
// input's value), written into the batch's SoA planes.
//
// The *_scalar functions are the reference, quad by quad; the others run the build of
// interpolate_isa.cpp chosen by `isa` (SoA over all lanes of the run, so the lane loops
// vectorize). Both evaluate the same float operations in the same order (-ffp-contract=off),
// so they give identical bits; tests/raster_interpolate_test.cpp compares them.
#pragma once

#include <cstddef>

#include "interp/isa.h"
#include "raster/output_merger.h"
#include "raster/pipeline.h"
#include "raster/setup.h"

namespace fxr::raster {

struct QuadRun {
  const TriangleSetup* triangle = nullptr;
  const int* quad_x = nullptr;  // quad q's top-left pixel: (quad_x[q], quad_y[q])
  const int* quad_y = nullptr;
  int first = 0, end = 0;  // quads [first, end) of the batch
  const PixelInput* inputs = nullptr;
  size_t num_inputs = 0;
  // The triangle's inputs: value = (a0 + b1 d1) + b2 d2 (d1 = d2 = 0 for constants).
  const float* a0 = nullptr;
  const float* d1 = nullptr;
  const float* d2 = nullptr;
  bool need_barycentrics = false;  // some input is Varying (else b1 = b2 = 0 is never read)
  float* out = nullptr;            // [num_inputs][kBatchLanes]: lanes 4 first .. 4 end - 1
};

void interpolate_quads(interp::Isa isa, const QuadRun& run);
void interpolate_quads_scalar(const QuadRun& run);

// z[l] = ((z0 + l1 dz1) + l2 dz2) + depth_offset and zq[l] = stored_depth(z[l]) for the lanes
// of quads [run.first, run.end) (run.inputs and the planes are not read). om.depth_stencil
// must be set.
void quad_depths(interp::Isa isa, const OutputMergerPlan& om, const QuadRun& run, float* z,
                 uint32_t* zq);
void quad_depths_scalar(const OutputMergerPlan& om, const QuadRun& run, float* z, uint32_t* zq);

// The early depth test (no write) of quads [first, end) against the depth buffer: clears the
// bits of `live` (bit 4q + i: lane i of quad q) whose zq fails om.depth_func. Only lanes whose
// bit is set read the buffer. The scalar twin calls om.depth_quad quad by quad.
void early_depth_test(interp::Isa isa, const OutputMergerPlan& om, const int* quad_x,
                      const int* quad_y, int first, int end, const uint32_t* zq, uint64_t* live);
void early_depth_test_scalar(const OutputMergerPlan& om, const int* quad_x, const int* quad_y,
                             int first, int end, const uint32_t* zq, uint64_t* live);

// Quads of several triangles (a dense mesh's triangles make a quad or two each): quad q has
// its own triangle and inputs. The same per-lane values as a QuadRun of each quad alone; the
// *_scalar twins are exactly that, the ISA builds spread every triangle's planes over its
// lanes first, so the lane loops run over the whole batch at once.
struct MixedRun {
  const TriangleSetup* const* triangle = nullptr;  // quad q's triangle
  const float* const* params = nullptr;  // quad q's triangle's a0, d1, d2: [3][num_inputs]
  const int* quad_x = nullptr;
  const int* quad_y = nullptr;
  int first = 0, end = 0;
  const PixelInput* inputs = nullptr;
  size_t num_inputs = 0;
  bool need_barycentrics = false;
  float* out = nullptr;
};

void interpolate_mixed(interp::Isa isa, const MixedRun& run);
void interpolate_mixed_scalar(const MixedRun& run);
void quad_depths_mixed(interp::Isa isa, const OutputMergerPlan& om, const MixedRun& run, float* z,
                       uint32_t* zq);
void quad_depths_mixed_scalar(const OutputMergerPlan& om, const MixedRun& run, float* z,
                              uint32_t* zq);

#define FXR_DECLARE_ISA(ns)                                                                        \
  namespace ns {                                                                                   \
  void interpolate_quads(const QuadRun& run);                                                      \
  void quad_depths(const OutputMergerPlan& om, const QuadRun& run, float* z, uint32_t* zq);        \
  void interpolate_mixed(const MixedRun& run);                                                     \
  void quad_depths_mixed(const OutputMergerPlan& om, const MixedRun& run, float* z, uint32_t* zq); \
  void early_depth_test(const OutputMergerPlan& om, const int* quad_x, const int* quad_y,          \
                        int first, int end, const uint32_t* zq, uint64_t* live);                   \
  }
FXR_DECLARE_ISA(generic)
FXR_DECLARE_ISA(sse4)
FXR_DECLARE_ISA(avx2)
FXR_DECLARE_ISA(avx512)
#undef FXR_DECLARE_ISA

}  // namespace fxr::raster
