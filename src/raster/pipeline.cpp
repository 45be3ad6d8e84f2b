// Pipeline::draw: the front end and binning run as one task per chunk of primitives, then
// rasterization as one task per tile. Both stages keep their memory between draws.
#include "raster/pipeline.h"

#include <algorithm>

#include "raster/bin.h"
#include "raster/front_end.h"
#include "raster/thread_pool.h"
#include "raster/tile.h"

namespace fxr::raster {

namespace {

constexpr uint32_t kMinChunkTriangles = 4096;
constexpr uint32_t kStagingTriangles = 256;
constexpr uint32_t kMinVertexTask = 16384;
// Bounds on what a multi-draw call keeps binned before running a tile pass: entries in the
// tiles' lists (with setup copies of about 200 bytes each, some 400 MB) and draws. Running the pass
// earlier never changes results (each pass finishes its draws on every pixel before the next pass
// starts); a single draw is never split.
constexpr size_t kMaxPendingBinned = size_t{1} << 21;
constexpr size_t kMaxPendingDraws = 256;

}  // namespace

// One draw binned and waiting for the tile pass.
struct Pipeline::BinnedDraw {
  std::vector<BinnedChunk> chunks;
  size_t num_chunks = 0;
  TileContext ctx;
};

struct Pipeline::DrawScratch {
  VertexCache vertex_cache;
  std::vector<BinnedDraw> draws;  // [0, pending) are binned; the rest keep memory for later
  size_t pending = 0;
  size_t pending_binned = 0;  // triangle copies in the pending draws' tile lists
  size_t max_inputs = 0;      // over the pending draws' pixel shaders (TileScratch sizes)
  int max_targets = 1;
  std::vector<TileScratch> workers;
};

Pipeline::Pipeline(PipelineConfig config)
    : config_(config),
      pool_(std::make_unique<ThreadPool>(config.threads)),
      scratch_(std::make_unique<DrawScratch>()) {
  if (config_.tile_size < 8 || config_.tile_size % 8 != 0) config_.tile_size = 64;
  scratch_->workers.resize(pool_->size());
}

Pipeline::~Pipeline() = default;

unsigned Pipeline::threads() const { return pool_->size(); }

void Pipeline::parallel_for(size_t n, const std::function<void(size_t, unsigned)>& fn) {
  pool_->parallel_for(n, fn);
}

DrawStats Pipeline::draw(const DrawCall& call) {
  return draw(std::span<const DrawCall>(&call, 1));
}

DrawStats Pipeline::draw(std::span<const DrawCall> calls) {
  DrawStats stats;
  // One grid for every draw of the call, covering all their rectangles: a tile index then
  // names the same pixels in every draw's bins. For a single draw it is that draw's grid.
  TileGrid grid;
  grid.tile_size = config_.tile_size;
  for (const DrawCall& call : calls) {
    if (!drawable(call)) continue;
    const Rect rect = draw_rect(call);
    if (rect.left >= rect.right || rect.top >= rect.bottom) continue;
    grid.columns = std::max(grid.columns, (rect.right + grid.tile_size - 1) / grid.tile_size);
    grid.rows = std::max(grid.rows, (rect.bottom + grid.tile_size - 1) / grid.tile_size);
  }
  DrawScratch& s = *scratch_;
  for (const DrawCall& call : calls) {
    if (call.trace && s.pending > 0) stats += run_tiles(grid);
    bin_draw(call, grid, &stats);
    if (call.trace || s.pending_binned > kMaxPendingBinned || s.pending >= kMaxPendingDraws)
      stats += run_tiles(grid);
  }
  stats += run_tiles(grid);
  return stats;
}

void Pipeline::bin_draw(const DrawCall& call, const TileGrid& grid, DrawStats* stats) {
  if (!drawable(call)) return;
  const uint32_t n_tris = primitive_count(call.topology, call.index_count);
  if (n_tris == 0) return;
  const Rect rect = draw_rect(call);
  if (rect.left >= rect.right || rect.top >= rect.bottom) return;

  FrontEnd fe = make_front_end(call, rect, config_.d3d10_pixel_centers);
  if (triangle_count(call.topology, call.index_count) > 0) {  // triangles share vertices
    VertexCache& cache = scratch_->vertex_cache;              // used only while binning this draw
    prepare_vertex_cache(call, &cache);
    const uint32_t nv = call.vertices->count;
    const uint32_t per_task = std::max(kMinVertexTask, (nv + 4 * threads() - 1) / (4 * threads()));
    pool_->parallel_for((nv + per_task - 1) / per_task, [&](size_t task, unsigned) {
      const uint32_t first = static_cast<uint32_t>(task) * per_task;
      cache_vertices(fe, first, std::min(nv, first + per_task), &cache);
    });
    fe.vertex_cache = &cache;
  }

  DrawScratch& s = *scratch_;
  if (s.draws.size() <= s.pending) s.draws.resize(s.pending + 1);
  BinnedDraw& d = s.draws[s.pending];
  const uint32_t per_chunk =
      std::max(kMinChunkTriangles, (n_tris + 4 * threads() - 1) / (4 * threads()));
  const size_t num_chunks = (n_tris + per_chunk - 1) / per_chunk;
  std::vector<BinnedChunk>& chunks = d.chunks;
  if (chunks.size() < num_chunks) chunks.resize(num_chunks);
  pool_->parallel_for(num_chunks, [&](size_t c, unsigned) {
    BinnedChunk& chunk = chunks[c];
    begin_binning(grid, &chunk);
    const uint32_t first = static_cast<uint32_t>(c) * per_chunk;
    const uint32_t last = std::min(n_tris, first + per_chunk);
    for (uint32_t a = first; a < last; a += kStagingTriangles) {  // binned while in cache
      const size_t binned = chunk.batch.triangles.size();
      process_primitives(fe, a, std::min(last, a + kStagingTriangles), &chunk.batch);
      bin_triangles(grid, binned, &chunk);
    }
  });
  size_t binned = 0;
  for (size_t c = 0; c < num_chunks; ++c) {
    *stats += chunks[c].batch.stats;
    for (const auto& t : chunks[c].tiles) binned += t.size();  // whatever a tile list holds
  }
  if (binned == 0) return;  // nothing reaches a tile: the slot stays free

  TileContext& ctx = d.ctx;
  ctx = TileContext{};
  ctx.call = &call;
  ctx.om = make_output_merger_plan(call);
  ctx.om.isa = config_.isa;
  ctx.trace = call.trace;
  if (call.trace) ctx.om.early_depth = false;  // every covered pixel reaches the trace (trace.h)
  ctx.grid = grid;
  ctx.chunks = chunks.data();
  ctx.num_chunks = num_chunks;
  for (const PixelInput& in : call.pixel_shader->inputs) {
    ctx.need_barycentrics = ctx.need_barycentrics || in.source == InputSource::Varying;
  }
  ctx.need_z = ctx.om.depth_test && !call.pixel_shader->writes_depth;
  ctx.shortcuts = config_.raster_shortcuts;
  d.num_chunks = num_chunks;
  s.max_inputs = std::max(s.max_inputs, call.pixel_shader->inputs.size());
  s.max_targets = std::max(s.max_targets, call.pixel_shader->num_targets);
  s.pending_binned += binned;
  ++s.pending;
}

DrawStats Pipeline::run_tiles(const TileGrid& grid) {
  DrawStats stats;
  DrawScratch& s = *scratch_;
  if (s.pending == 0) return stats;
  for (TileScratch& w : s.workers) w.prepare(s.max_inputs, s.max_targets);
  const size_t n = s.pending;
  pool_->parallel_for(static_cast<size_t>(grid.count()), [&](size_t tile, unsigned worker) {
    const RenderTarget* target = nullptr;
    const DepthStencil* depth = nullptr;
    for (size_t i = 0; i < n; ++i) {
      const TileContext& ctx = s.draws[i].ctx;
      // The tile's part of the targets is fetched once: later draws on the same targets find
      // it in cache.
      const bool prefetch = ctx.om.target != target || ctx.om.depth_stencil != depth;
      if (rasterize_tile(ctx, static_cast<int>(tile), worker, &s.workers[worker], prefetch)) {
        target = ctx.om.target;
        depth = ctx.om.depth_stencil;
      }
    }
  });
  for (const TileScratch& w : s.workers) stats += w.stats;
  s.pending = 0;
  s.pending_binned = 0;
  s.max_inputs = 0;
  s.max_targets = 1;
  return stats;
}

}  // namespace fxr::raster
