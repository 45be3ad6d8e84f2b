// The rasterization pipeline, from clip-space vertices to pixels.
//
//   shaded vertices --(assemble, clip near/far/user planes + guard band, divide, viewport,
//   snap 16.8, cull, setup)--> triangles --(bin by tile, submission order)--> tiles
//   --(thread pool: rasterize tile, 2x2 quads, batches of quads)--> pixel shader
//   --(scissor, alpha test, stencil/depth, blend, colour mask)--> targets
//
// Conventions (../shared/spec/RULES.md; the file that implements each is in brackets):
//   - Pixel (i, j) samples screen point (i, j) (D3D9); PipelineConfig::d3d10_pixel_centers
//     samples (i + 0.5, j + 0.5) by moving the geometry half a pixel [setup].
//   - Clip exactly against w > 0, near z >= 0, far z <= w and enabled user planes; x/y against a
//     guard band far off screen; new vertices from the inside vertex [clip]. Non-finite
//     positions drop the primitive [front_end].
//   - Snap to 16.8 (round to nearest even); cull and cover with exact int64 edge functions and
//     the D3D10 top-left rule; front = clockwise with y down; zero area is culled [setup].
//   - Points: one-pixel squares (one sample). Lines: one pixel per major-axis sample column,
//     j = floor(y + 1/2), first vertex drawn, last excluded. Wireframe: the original edges.
//     No depth bias on points and lines [setup, front_end].
//   - Inputs: perspective-correct a0 + b1 (a1 - a0) + b2 (a2 - a0) at the sample, helpers
//     extrapolate; screen z linear; Flat = first vertex; VPOS integer; VFace +-1 [tile].
//   - Output merger: kill, scissor, alpha test (saturated alpha for unorm targets vs
//     AlphaRef / 255), stencil, depth (clamped to [MinZ, MaxZ], D24 = round(z (2^24 - 1))),
//     blend in float, write mask, store (unorm: saturate, (uint8)(x 255 + 0.5), NaN -> 0;
//     A16 rounded to half) [output_merger, formats].
//
// Determinism: every pixel is owned by exactly one tile, and a tile is processed by one
// worker in primitive order, so results are identical for any thread count and tile size.
// Pixel shader batches may mix quads of different triangles of the same draw; the output
// merger then walks the batch's quads in primitive order. Early depth rejection is used only
// when it cannot change the result (monotone depth function, no shader depth, no discard,
// no alpha test, no stencil, and the depth buffer only ever moving towards the tested
// direction, which holds within a draw whose depth writes happen only on passing).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "interp/isa.h"
#include "raster/raster_state.h"
#include "raster/targets.h"

namespace fxr::raster {

inline constexpr int kQuadLanes = 4;
inline constexpr int kBatchQuads = 16;
inline constexpr int kBatchLanes = kQuadLanes * kBatchQuads;  // 64 pixels per shader call
inline constexpr int kMaxVaryings = 64;                        // scalar components per vertex

// Output of the vertex stage: per vertex a clip-space position and `num_varyings` scalars.
struct ShadedVertices {
  uint32_t count = 0;
  uint32_t num_varyings = 0;
  std::vector<float> position;  // 4 * count: x y z w
  std::vector<float> varyings;  // num_varyings * count, vertex-major
};

// Where pixel shader input scalar i comes from.
enum class InputSource : uint8_t {
  Varying,    // interpolated vertex varying `varying` (perspective-correct)
  Flat,       // vertex varying `varying` of the first vertex (ShadeMode FLAT on COLORn)
  VPosX,      // pixel x (D3D9: integer pixel position)
  VPosY,
  VFace,      // +1 front (clockwise), -1 back
  Constant,   // `constant` (a component the vertex shader did not write: 0, or 1 for w)
};
struct PixelInput {
  InputSource source = InputSource::Varying;
  uint16_t varying = 0;
  float constant = 0.0f;
};

// One call of the pixel shader over up to kBatchQuads quads. Lane 4q+0 is the top-left pixel
// of quad q, +1 top-right, +2 bottom-left, +3 bottom-right (ddx = lane1 - lane0, ddy = lane2 -
// lane0). Lanes of quads beyond `num_quads` hold unspecified values and must be ignored.
struct PixelBatch {
  int num_quads = 0;
  const float* inputs = nullptr;  // [num_inputs][kBatchLanes] SoA
  float* color = nullptr;         // [4 * num_targets][kBatchLanes] SoA (r, g, b, a planes)
  float* depth = nullptr;         // [kBatchLanes] when the shader writes depth, else null
  // In: bit l set when lane l is covered (helper lanes are 0). The shader clears the bits of
  // lanes it kills (discard / clip); it must not set bits.
  uint64_t live = 0;
};

struct PixelShader {
  std::vector<PixelInput> inputs;  // one per scalar the shader reads
  int num_targets = 1;
  bool writes_depth = false;
  bool may_discard = false;
  // Called from worker threads; `worker` is 0..threads-1 (scratch space per worker).
  std::function<void(PixelBatch& batch, unsigned worker)> run;
};

class PipelineTrace;  // trace.h

struct DrawCall {
  const RasterState* state = nullptr;
  Viewport viewport;
  Topology topology = Topology::TriangleList;
  const uint32_t* indices = nullptr;  // null: non-indexed (vertex i is i)
  uint32_t index_count = 0;           // or vertex count when non-indexed
  const ShadedVertices* vertices = nullptr;
  const PixelShader* pixel_shader = nullptr;
  RenderTarget* target = nullptr;
  DepthStencil* depth_stencil = nullptr;  // may be null: depth and stencil tests off
  PipelineTrace* trace = nullptr;         // null: no tracing (trace.h)
};

struct PipelineConfig {
  unsigned threads = 0;  // 0: hardware concurrency
  int tile_size = 64;    // pixels, a positive multiple of 8
  bool d3d10_pixel_centers = false;  // sample at (i + 0.5, j + 0.5) instead of (i, j)
  interp::Isa isa = interp::best_isa();  // the raster kernels' build (same bits on every one)
  // The tile rasterizer's shortcuts (trivial depth accept, whole blocks): false only for the
  // tests that compare them with the plain paths (the same bits either way).
  bool raster_shortcuts = true;
};

struct DrawStats {
  uint64_t triangles_in = 0, triangles_clipped = 0, triangles_culled = 0, triangles_drawn = 0;
  uint64_t quads_shaded = 0, pixels_written = 0;
  // Quads whose early depth test the tile rasterizer skipped because their triangle passes it
  // everywhere (tile.cpp, trivially_passes); they are shaded and merged as if tested.
  uint64_t quads_depth_trivial = 0;
  // Sums of draws (the pipeline's chunks and workers, the host's passes).
  DrawStats& operator+=(const DrawStats& s) {
    triangles_in += s.triangles_in;
    triangles_clipped += s.triangles_clipped;
    triangles_culled += s.triangles_culled;
    triangles_drawn += s.triangles_drawn;
    quads_shaded += s.quads_shaded;
    pixels_written += s.pixels_written;
    quads_depth_trivial += s.quads_depth_trivial;
    return *this;
  }
};

class ThreadPool;
struct TileGrid;  // bin.h

class Pipeline {
 public:
  explicit Pipeline(PipelineConfig config);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  unsigned threads() const;
  // Runs fn(task, worker) for task in [0, n) on the pool, returning when all are done.
  // Every worker thread runs with denormals flushed to zero (FTZ and DAZ set explicitly).
  void parallel_for(size_t n, const std::function<void(size_t task, unsigned worker)>& fn);
  // Draws; returns counts of what happened.
  DrawStats draw(const DrawCall& call);
  // Draws `calls` in order, with the same results as drawing them one by one, but in as few
  // tile passes as memory allows: every draw's triangles are binned first, then each tile
  // runs draw 0's triangles, draw 1's, ... while its part of the targets stays in cache
  // (many draws over the same pixels stream the targets once instead of once per draw).
  // Each pixel is owned by one tile, so it still sees draws and primitives in submission
  // order. A draw with a trace is drawn in a tile pass of its own (its events are bracketed
  // by the host's begin_draw/end_draw). The caller must not submit together a draw that
  // samples a texture another draw of `calls` renders to: the pipeline cannot see that.
  // Returns the sums of the draws' counts.
  DrawStats draw(std::span<const DrawCall> calls);

 private:
  struct DrawScratch;  // per-draw memory kept between draws (pipeline.cpp)
  struct BinnedDraw;

  // Front end and binning of one draw onto `grid` into the next pending slot.
  void bin_draw(const DrawCall& call, const TileGrid& grid, DrawStats* stats);
  // The tile pass over the pending draws (then none is pending).
  DrawStats run_tiles(const TileGrid& grid);

  PipelineConfig config_;
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<DrawScratch> scratch_;
};

// Sets the float environment every fxr thread runs with: round to nearest, FTZ and DAZ on.
void set_thread_float_environment();

}  // namespace fxr::raster
