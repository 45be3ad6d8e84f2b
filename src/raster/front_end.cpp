#include "raster/front_end.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "raster/trace.h"

namespace fxr::raster {

uint32_t triangle_count(Topology topology, uint32_t n) {
  switch (topology) {
    case Topology::TriangleList: return n / 3;
    case Topology::TriangleStrip:
    case Topology::TriangleFan: return n >= 3 ? n - 2 : 0;
    default: return 0;
  }
}

uint32_t primitive_count(Topology topology, uint32_t n) {
  switch (topology) {
    case Topology::PointList: return n;
    case Topology::LineList: return n / 2;
    case Topology::LineStrip: return n >= 2 ? n - 1 : 0;
    default: return triangle_count(topology, n);
  }
}

void triangle_vertices(Topology topology, uint32_t i, uint32_t out[3]) {
  switch (topology) {
    case Topology::TriangleStrip:
      out[0] = i;
      out[1] = (i & 1) ? i + 2 : i + 1;
      out[2] = (i & 1) ? i + 1 : i + 2;
      return;
    case Topology::TriangleFan:
      out[0] = i + 1;
      out[1] = i + 2;
      out[2] = 0;
      return;
    default:
      out[0] = 3 * i;
      out[1] = 3 * i + 1;
      out[2] = 3 * i + 2;
      return;
  }
}

FrontEnd make_front_end(const DrawCall& call, Rect rect, bool d3d10_pixel_centers) {
  FrontEnd fe;
  fe.call = &call;
  fe.planes = make_clip_planes(*call.state, call.viewport);
  fe.setup = make_setup_params(*call.state, call.viewport, rect, d3d10_pixel_centers);
  fe.trace = call.trace;
  return fe;
}

namespace {

bool finite4(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]);
}

}  // namespace

void prepare_vertex_cache(const DrawCall& call, VertexCache* cache) {
  cache->vertex.resize(call.vertices->count);
}

void cache_vertices(const FrontEnd& fe, uint32_t first, uint32_t last, VertexCache* cache) {
  const float* position = fe.call->vertices->position.data();
  for (uint32_t v = first; v < last; ++v) {
    const float* pos = position + 4 * size_t{v};
    CachedVertex& c = cache->vertex[v];
    c.outcode = clip_outcode(fe.planes, pos);
    c.snapped_ok = snap_vertex(fe.setup, pos, &c.snapped) ? 1 : 0;
    c.finite = finite4(pos) ? 1 : 0;
  }
}

namespace {

// Largest render target side the guard band (clip.h) leaves room for.
constexpr int kMaxTargetSize = 16384;

Rect intersect(Rect a, Rect b) {
  return Rect{std::max(a.left, b.left), std::max(a.top, b.top), std::min(a.right, b.right),
              std::min(a.bottom, b.bottom)};
}

void count(SetupResult r, DrawStats* s) {
  if (r == SetupResult::Drawn) ++s->triangles_drawn;
  if (r == SetupResult::Culled) ++s->triangles_culled;
}

}  // namespace

bool drawable(const DrawCall& call) {
  if (!call.state || !call.vertices || !call.pixel_shader || !call.pixel_shader->run || !call.target) {
    return false;
  }
  const ShadedVertices& v = *call.vertices;
  if (v.num_varyings > static_cast<uint32_t>(kMaxVaryings)) return false;
  if (v.position.size() < 4 * size_t{v.count}) return false;
  if (v.varyings.size() < size_t{v.num_varyings} * v.count) return false;
  return call.viewport.width > 0 && call.viewport.height > 0;
}

Rect draw_rect(const DrawCall& call) {
  const Viewport& vp = call.viewport;
  Rect r{vp.x, vp.y, vp.x + vp.width, vp.y + vp.height};
  r = intersect(r, Rect{0, 0, std::min(call.target->width, kMaxTargetSize),
                        std::min(call.target->height, kMaxTargetSize)});
  if (call.depth_stencil) {
    r = intersect(r, Rect{0, 0, call.depth_stencil->width, call.depth_stencil->height});
  }
  if (call.state->scissor_test_enable) r = intersect(r, call.state->scissor);
  return r;
}

namespace {

// Appends clipped vertices' varyings; returns the reference of the first one.
uint32_t add_clipped(TriangleBatch* out, const float* vertices, int n, int nv) {
  uint32_t base = static_cast<uint32_t>(out->clipped_varyings.size() / (nv > 0 ? nv : 1));
  if (nv > 0) {
    for (int i = 0; i < n; ++i) {
      const float* p = vertices + i * kClipStride + 4;
      out->clipped_varyings.insert(out->clipped_varyings.end(), p, p + nv);
    }
  }
  return base | kClippedVertexBit;
}

uint32_t clipped_ref(uint32_t base, int i) { return base + static_cast<uint32_t>(i); }

// Loads vertex v (position and varyings) in the clipper's layout.
void load_vertex(const ShadedVertices& sv, uint32_t v, float* dst) {
  std::memcpy(dst, &sv.position[4 * size_t{v}], 4 * sizeof(float));
  if (sv.num_varyings > 0) {
    std::memcpy(dst + 4, &sv.varyings[size_t{v} * sv.num_varyings], sv.num_varyings * sizeof(float));
  }
}

// A line from draw vertices a to b (clipped if needed).
void emit_line(const FrontEnd& fe, uint32_t a, uint32_t b, uint32_t flat, uint32_t prim,
               float depth_offset, bool front, TriangleBatch* out) {
  const ShadedVertices& sv = *fe.call->vertices;
  const int nv = static_cast<int>(sv.num_varyings);
  const float* pos[2] = {&sv.position[4 * size_t{a}], &sv.position[4 * size_t{b}]};
  uint32_t oc0 = clip_outcode(fe.planes, pos[0]), oc1 = clip_outcode(fe.planes, pos[1]);
  if (oc0 & oc1) return;
  TriangleSetup t;
  uint32_t ref[2] = {a, b};
  if ((oc0 | oc1) == 0) {
    if (setup_line(fe.setup, pos, ref, flat, prim, depth_offset, front, &t) == SetupResult::Drawn) {
      out->triangles.push_back(t);
    }
    return;
  }
  float in[2][kClipStride], seg[2 * kClipStride];
  load_vertex(sv, a, in[0]);
  load_vertex(sv, b, in[1]);
  const float* ins[2] = {in[0], in[1]};
  if (!clip_line(fe.planes, oc0 | oc1, ins, nv, seg)) return;
  uint32_t base = add_clipped(out, seg, 2, nv);
  ref[0] = base, ref[1] = clipped_ref(base, 1);
  const float* cpos[2] = {seg, seg + kClipStride};
  if (setup_line(fe.setup, cpos, ref, flat, prim, depth_offset, front, &t) == SetupResult::Drawn) {
    out->triangles.push_back(t);
  }
}

void emit_point(const FrontEnd& fe, uint32_t v, uint32_t prim, bool front, TriangleBatch* out) {
  const float* pos = &fe.call->vertices->position[4 * size_t{v}];
  if (clip_outcode(fe.planes, pos) != 0) return;  // points are clipped by their centre
  TriangleSetup t;
  if (setup_point(fe.setup, pos, v, prim, front, &t) == SetupResult::Drawn) out->triangles.push_back(t);
}

// Vertex indices of primitive `prim` (count = 1, 2 or 3), false if one is out of range.
bool fetch(const DrawCall& call, uint32_t prim, uint32_t* v, int* count) {
  uint32_t slot[3];
  switch (call.topology) {
    case Topology::PointList: slot[0] = prim, *count = 1; break;
    case Topology::LineList: slot[0] = 2 * prim, slot[1] = 2 * prim + 1, *count = 2; break;
    case Topology::LineStrip: slot[0] = prim, slot[1] = prim + 1, *count = 2; break;
    default: triangle_vertices(call.topology, prim, slot), *count = 3; break;
  }
  for (int i = 0; i < *count; ++i) {
    v[i] = call.indices ? call.indices[slot[i]] : slot[i];
    if (v[i] >= call.vertices->count) return false;
  }
  return true;
}

TriangleFate fate_of(SetupResult r) {
  return r == SetupResult::Drawn ? TriangleFate::Drawn : r == SetupResult::Culled ? TriangleFate::Culled : TriangleFate::Empty;
}

// Tells the trace what became of (a piece of) primitive `prim` (trace.h).
void report(const FrontEnd& fe, uint32_t prim, const uint32_t v[3], uint32_t outcodes, int piece,
            const float* const pos[3], const uint32_t ref[3], TriangleFate fate, const TriangleSetup* t) {
  const ShadedVertices& sv = *fe.call->vertices;
  TriangleEvent e;
  e.primitive = prim;
  for (int i = 0; i < 3; ++i) {
    e.draw_vertex[i] = v[i];
    e.original[i] = &sv.position[4 * size_t{v[i]}];
    if (pos) e.position[i] = pos[i], e.ref[i] = ref[i];
  }
  e.outcodes = outcodes;
  e.piece = piece;
  e.fate = fate;
  e.setup = fate == TriangleFate::Drawn ? t : nullptr;
  fe.trace->triangle(e);
}

// One solid triangle of draw vertices v[0..2]: clip, set up, append.
void process_triangle(const FrontEnd& fe, uint32_t prim, const uint32_t v[3], TriangleBatch* out) {
  const ShadedVertices& sv = *fe.call->vertices;
  const int nv = static_cast<int>(sv.num_varyings);
  const float* pos[3] = {&sv.position[4 * size_t{v[0]}], &sv.position[4 * size_t{v[1]}],
                         &sv.position[4 * size_t{v[2]}]};
  const CachedVertex* cv[3] = {};
  if (fe.vertex_cache) {
    for (int i = 0; i < 3; ++i) cv[i] = &fe.vertex_cache->vertex[v[i]];
  }
  uint32_t oc[3];
  for (int i = 0; i < 3; ++i) oc[i] = cv[i] ? cv[i]->outcode : clip_outcode(fe.planes, pos[i]);
  TriangleSetup t;
  if ((oc[0] | oc[1] | oc[2]) == 0) {
    SetupResult r;
    if (!cv[0]) {
      r = setup_triangle(fe.setup, pos, v, v[0], prim, &t);
    } else if (cv[0]->snapped_ok && cv[1]->snapped_ok && cv[2]->snapped_ok) {
      const SnappedVertex snapped[3] = {cv[0]->snapped, cv[1]->snapped, cv[2]->snapped};
      r = culled_area2(fe.setup, snapped_area2(snapped))
              ? SetupResult::Culled  // as setup_snapped_triangle would say, without the call
              : setup_snapped_triangle(fe.setup, snapped, v, v[0], prim, &t);
    } else {
      r = SetupResult::Empty;  // as setup_triangle when a vertex does not snap
    }
    count(r, &out->stats);
    if (fe.trace) report(fe, prim, v, 0, 0, pos, v, fate_of(r), &t);
    if (r == SetupResult::Drawn) out->triangles.push_back(t);
    return;
  }
  ++out->stats.triangles_clipped;
  const uint32_t outcodes = oc[0] | oc[1] | oc[2];
  if (oc[0] & oc[1] & oc[2]) {  // all outside one plane
    if (fe.trace) report(fe, prim, v, outcodes, 0, nullptr, nullptr, TriangleFate::ClippedAway, nullptr);
    return;
  }
  float clip_in[3][kClipStride];
  float polygon[kMaxClipVertices * kClipStride];
  const float* in[3];
  for (int i = 0; i < 3; ++i) {
    load_vertex(sv, v[i], clip_in[i]);
    in[i] = clip_in[i];
  }
  int n = clip_triangle(fe.planes, oc[0] | oc[1] | oc[2], in, nv, polygon);
  if (n < 3) {
    if (fe.trace) report(fe, prim, v, outcodes, 0, nullptr, nullptr, TriangleFate::ClippedAway, nullptr);
    return;
  }
  const uint32_t base = add_clipped(out, polygon, n, nv);
  for (int i = 1; i + 1 < n; ++i) {  // fan from the polygon's first vertex
    const float* tri_pos[3] = {polygon, polygon + i * kClipStride, polygon + (i + 1) * kClipStride};
    uint32_t ref[3] = {base, clipped_ref(base, i), clipped_ref(base, i + 1)};
    SetupResult r = setup_triangle(fe.setup, tri_pos, ref, v[0], prim, &t);
    if (fe.trace) report(fe, prim, v, outcodes, i - 1, tri_pos, ref, fate_of(r), &t);
    if (r == SetupResult::Drawn) {
      ++out->stats.triangles_drawn;
      out->triangles.push_back(t);
    }
  }
}

// process_primitives for a solid, untraced, indexed triangle list with the vertex cache: the
// triangles the cache shows to be culled (finite, inside every plane, snapped, culled by
// facing or zero area: most of a dense closed mesh) are counted here, the others go to
// process_triangle, which would find the same.
void process_cached_list(const FrontEnd& fe, uint32_t first, uint32_t last, TriangleBatch* out) {
  const DrawCall& call = *fe.call;
  const uint32_t nv = call.vertices->count;
  const CachedVertex* cache = fe.vertex_cache->vertex.data();
  for (uint32_t prim = first; prim < last; ++prim) {
    const uint32_t v[3] = {call.indices[3 * prim], call.indices[3 * prim + 1],
                           call.indices[3 * prim + 2]};
    if (v[0] >= nv || v[1] >= nv || v[2] >= nv) continue;  // an index past the vertex buffer
    ++out->stats.triangles_in;
    const CachedVertex &a = cache[v[0]], &b = cache[v[1]], &c = cache[v[2]];
    if (!(a.finite && b.finite && c.finite)) {
      ++out->stats.triangles_culled;  // NaN/inf positions: dropped (D3D11 15.4)
      continue;
    }
    if ((a.outcode | b.outcode | c.outcode) == 0 && a.snapped_ok && b.snapped_ok && c.snapped_ok) {
      const SnappedVertex snapped[3] = {a.snapped, b.snapped, c.snapped};
      if (culled_area2(fe.setup, snapped_area2(snapped))) {
        ++out->stats.triangles_culled;
        continue;
      }
    }
    process_triangle(fe, prim, v, out);
  }
}

}  // namespace

void process_primitives(const FrontEnd& fe, uint32_t first, uint32_t last, TriangleBatch* out) {
  const DrawCall& call = *fe.call;
  const ShadedVertices& sv = *call.vertices;
  const FillMode fill = call.state->fill_mode;
  if (fe.vertex_cache && !fe.trace && fill == FillMode::Solid && call.indices &&
      call.topology == Topology::TriangleList) {
    process_cached_list(fe, first, last, out);
    return;
  }
  for (uint32_t prim = first; prim < last; ++prim) {
    uint32_t v[3];
    int count = 0;
    if (!fetch(call, prim, v, &count)) continue;  // an index past the vertex buffer
    bool finite = true;
    if (count == 3 && fe.vertex_cache) {  // the cache is made for triangle draws only
      for (int i = 0; i < 3; ++i) finite = finite && fe.vertex_cache->vertex[v[i]].finite;
    } else {
      for (int i = 0; i < count; ++i) finite = finite && finite4(&sv.position[4 * size_t{v[i]}]);
    }
    if (count == 3) {
      ++out->stats.triangles_in;
      if (!finite) {
        ++out->stats.triangles_culled;  // NaN/inf positions: dropped (D3D11 15.4)
        if (fe.trace) report(fe, prim, v, 0, 0, nullptr, nullptr, TriangleFate::NonFinite, nullptr);
        continue;
      }
      if (fill == FillMode::Solid) {
        process_triangle(fe, prim, v, out);
        continue;
      }
      // Point and wireframe fill: culled and facing as the solid triangle would be. The solid
      // setup is made in `out` only to read that, then dropped again. (A triangle covering
      // no sample at all, whose edges might still light pixels, is not drawn either.)
      const size_t n_tris = out->triangles.size(), n_vars = out->clipped_varyings.size();
      const DrawStats before = out->stats;
      process_triangle(fe, prim, v, out);
      if (out->triangles.size() == n_tris) continue;
      const bool front = out->triangles[n_tris].front;
      const float offset = out->triangles[n_tris].depth_offset;
      out->triangles.resize(n_tris);
      out->clipped_varyings.resize(n_vars);
      out->stats = before;
      ++out->stats.triangles_drawn;
      for (int i = 0; i < 3; ++i) {
        if (fill == FillMode::Point) {
          emit_point(fe, v[i], prim, front, out);
        } else {
          emit_line(fe, v[i], v[(i + 1) % 3], v[0], prim, offset, front, out);
        }
      }
      continue;
    }
    if (!finite) continue;
    if (count == 2) {
      emit_line(fe, v[0], v[1], v[0], prim, 0.0f, true, out);
    } else {
      emit_point(fe, v[0], prim, true, out);
    }
  }
}

}  // namespace fxr::raster
