// Primitive assembly and the geometry front end: assemble -> drop non-finite -> clip ->
// set up. Shared by the binning pipeline and the scalar reference, so both see exactly the
// same triangles (the front end is arithmetic on a few vertices; what differs between the
// two rasterizers is everything per pixel).
#pragma once

#include <cstdint>
#include <vector>

#include "raster/clip.h"
#include "raster/pipeline.h"
#include "raster/setup.h"

namespace fxr::raster {

// Number of triangles a triangle topology yields from n vertices (0 for lines/points).
uint32_t triangle_count(Topology topology, uint32_t n);
// Number of primitives (points, lines or triangles) of any topology.
uint32_t primitive_count(Topology topology, uint32_t n);

// Vertex positions (in the index stream) of triangle i, in the winding the topology defines:
// lists (3i, 3i+1, 3i+2); strips (i, i+1, i+2) for even i and (i, i+2, i+1) for odd i; fans
// (i+1, i+2, 0). The first vertex is the one FLAT shading takes (D3D9's "first vertex").
void triangle_vertices(Topology topology, uint32_t i, uint32_t out[3]);

// Whether the draw can be drawn at all: state, vertices, shader and target present, at most
// kMaxVaryings varyings, buffers as large as their counts say, a non-empty viewport.
bool drawable(const DrawCall& call);

// The pixels a draw may touch: viewport, render target (and depth buffer), scissor if enabled.
Rect draw_rect(const DrawCall& call);

// What the front end needs of each draw vertex, computed once per vertex instead of once per
// triangle using it (about six in a closed mesh): whether the position is finite, the clip
// outcode and the snapped position. One record per vertex, so a triangle's vertex costs one
// cache miss instead of one per array (and none on the positions).
struct CachedVertex {
  SnappedVertex snapped;
  uint32_t outcode;
  uint8_t snapped_ok;  // snap_vertex's result
  uint8_t finite;      // all four position components are finite
};
struct VertexCache {
  std::vector<CachedVertex> vertex;
};

struct FrontEnd {
  const DrawCall* call = nullptr;
  ClipPlanes planes;
  SetupParams setup;
  PipelineTrace* trace = nullptr;  // the draw's (trace.h)
  // Filled by cache_vertices for every draw vertex, or null: computed per triangle (the
  // reference rasterizer's way; the results are the same).
  const VertexCache* vertex_cache = nullptr;
};

FrontEnd make_front_end(const DrawCall& call, Rect rect, bool d3d10_pixel_centers);

// Sizes `cache` for the draw's vertices (cache_vertices then fills ranges of it).
void prepare_vertex_cache(const DrawCall& call, VertexCache* cache);
// clip_outcode and snap_vertex of draw vertices [first, last).
void cache_vertices(const FrontEnd& fe, uint32_t first, uint32_t last, VertexCache* cache);

// The triangles made from some primitives of a draw, with the varyings of the vertices the
// clipper created (num_varyings floats each, addressed by kClippedVertexBit references).
struct TriangleBatch {
  std::vector<TriangleSetup> triangles;
  std::vector<float> clipped_varyings;
  DrawStats stats;
  void clear() {
    triangles.clear();
    clipped_varyings.clear();
    stats = DrawStats{};
  }
};

// Appends the set-up primitives [first, last) of the draw to out: triangles (or, with
// FillMode Point / Wireframe, the points / edges of the triangles that are not culled, where
// a wireframe draws only the original triangle's edges, clipped), lines or points.
void process_primitives(const FrontEnd& fe, uint32_t first, uint32_t last, TriangleBatch* out);

// The varyings of vertex reference `ref` of a triangle in `batch`.
inline const float* vertex_varyings(const DrawCall& call, const TriangleBatch& batch,
                                    uint32_t ref) {
  const uint32_t nv = call.vertices->num_varyings;
  if (ref & kClippedVertexBit) {
    return batch.clipped_varyings.data() + static_cast<size_t>(ref & ~kClippedVertexBit) * nv;
  }
  return call.vertices->varyings.data() + static_cast<size_t>(ref) * nv;
}

}  // namespace fxr::raster
