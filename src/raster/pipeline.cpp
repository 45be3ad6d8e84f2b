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

}  // namespace

struct Pipeline::DrawScratch {
  VertexCache vertex_cache;
  std::vector<BinnedChunk> chunks;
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
  DrawStats stats;
  if (!drawable(call)) return stats;
  const uint32_t n_tris = primitive_count(call.topology, call.index_count);
  if (n_tris == 0) return stats;
  const Rect rect = draw_rect(call);
  if (rect.left >= rect.right || rect.top >= rect.bottom) return stats;

  FrontEnd fe = make_front_end(call, rect, config_.d3d10_pixel_centers);
  if (triangle_count(call.topology, call.index_count) > 0) {  // triangles share vertices
    VertexCache& cache = scratch_->vertex_cache;
    prepare_vertex_cache(call, &cache);
    const uint32_t nv = call.vertices->count;
    const uint32_t per_task = std::max(kMinVertexTask, (nv + 4 * threads() - 1) / (4 * threads()));
    pool_->parallel_for((nv + per_task - 1) / per_task, [&](size_t task, unsigned) {
      const uint32_t first = static_cast<uint32_t>(task) * per_task;
      cache_vertices(fe, first, std::min(nv, first + per_task), &cache);
    });
    fe.vertex_cache = &cache;
  }
  TileGrid grid;
  grid.tile_size = config_.tile_size;
  grid.columns = (rect.right + grid.tile_size - 1) / grid.tile_size;
  grid.rows = (rect.bottom + grid.tile_size - 1) / grid.tile_size;

  const uint32_t per_chunk =
      std::max(kMinChunkTriangles, (n_tris + 4 * threads() - 1) / (4 * threads()));
  const size_t num_chunks = (n_tris + per_chunk - 1) / per_chunk;
  std::vector<BinnedChunk>& chunks = scratch_->chunks;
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

  TileContext ctx;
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
  for (TileScratch& w : scratch_->workers) w.prepare(*call.pixel_shader);
  pool_->parallel_for(static_cast<size_t>(grid.count()), [&](size_t tile, unsigned worker) {
    rasterize_tile(ctx, static_cast<int>(tile), worker, &scratch_->workers[worker]);
  });

  for (size_t c = 0; c < num_chunks; ++c) stats += chunks[c].batch.stats;
  for (const TileScratch& w : scratch_->workers) stats += w.stats;
  return stats;
}

}  // namespace fxr::raster
