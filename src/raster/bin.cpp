#include "raster/bin.h"

#include <algorithm>

namespace fxr::raster {

void begin_binning(const TileGrid& grid, BinnedChunk* chunk) {
  chunk->batch.clear();
  chunk->tiles.resize(static_cast<size_t>(grid.count()));
  for (std::vector<uint32_t>& t : chunk->tiles) t.clear();
}

void bin_triangles(const TileGrid& grid, size_t first, BinnedChunk* chunk) {
  const int ts = grid.tile_size;
  const std::vector<TriangleSetup>& tris = chunk->batch.triangles;
  for (size_t i = first; i < tris.size(); ++i) {
    const TriangleSetup& t = tris[i];
    const uint32_t index = static_cast<uint32_t>(i);
    int tx0 = t.min_x / ts, tx1 = t.max_x / ts, ty0 = t.min_y / ts, ty1 = t.max_y / ts;
    if (tx0 == tx1 && ty0 == ty1) {
      chunk->tiles[static_cast<size_t>(ty0 * grid.columns + tx0)].push_back(index);
      continue;
    }
    for (int ty = ty0; ty <= ty1; ++ty) {
      for (int tx = tx0; tx <= tx1; ++tx) {
        int x0 = std::max(tx * ts, t.min_x), x1 = std::min(tx * ts + ts - 1, t.max_x);
        int y0 = std::max(ty * ts, t.min_y), y1 = std::min(ty * ts + ts - 1, t.max_y);
        bool outside = false;
        for (int k = 0; k < 3; ++k) outside = outside || edge_max(t, k, x0, y0, x1, y1) < 0;
        if (!outside) chunk->tiles[static_cast<size_t>(ty * grid.columns + tx)].push_back(index);
      }
    }
  }
}

}  // namespace fxr::raster
