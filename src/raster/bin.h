// Binning: each chunk of a draw's triangles is sorted into the tiles its triangles touch, in
// submission order. A tile then walks chunk 0, 1, ... and within each its list, which is the
// draw's primitive order, however the triangles were split into chunks.
#pragma once

#include <cstdint>
#include <vector>

#include "raster/front_end.h"

namespace fxr::raster {

struct TileGrid {
  int tile_size = 64;
  int columns = 0, rows = 0;
  int count() const { return columns * rows; }
  Rect tile_rect(int tile) const {
    int tx = tile % columns, ty = tile / columns;
    return Rect{tx * tile_size, ty * tile_size, (tx + 1) * tile_size, (ty + 1) * tile_size};
  }
};

struct BinnedChunk {
  // The chunk's triangles in submission order, the clipped vertices' varyings and the counts.
  TriangleBatch batch;
  // Tile t's triangles: indices into batch.triangles, increasing. A setup record is ~200
  // bytes and most triangles of a dense mesh touch one tile, so an index is written instead
  // of a copy; a tile still reads its triangles forward through the chunk's array.
  std::vector<std::vector<uint32_t>> tiles;
};

// Prepares chunk for a draw on `grid` (keeping the memory of earlier draws).
void begin_binning(const TileGrid& grid, BinnedChunk* chunk);

// Appends each triangle batch.triangles[first..] of the chunk to the tiles it touches,
// skipping tiles that one of its edges rejects entirely (exact edge functions at the tile's
// corners).
void bin_triangles(const TileGrid& grid, size_t first, BinnedChunk* chunk);

// Largest value of the edge function k of t over the pixels of r (inclusive bounds).
inline int64_t edge_max(const TriangleSetup& t, int k, int x0, int y0, int x1, int y1) {
  int64_t ex = t.edge_dx[k], ey = t.edge_dy[k];
  return t.edge_c[k] + ex * (ex > 0 ? x1 : x0) + ey * (ey > 0 ? y1 : y0);
}
inline int64_t edge_min(const TriangleSetup& t, int k, int x0, int y0, int x1, int y1) {
  int64_t ex = t.edge_dx[k], ey = t.edge_dy[k];
  return t.edge_c[k] + ex * (ex > 0 ? x0 : x1) + ey * (ey > 0 ? y0 : y1);
}

}  // namespace fxr::raster
