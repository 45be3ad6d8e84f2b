#include "trace/vertex_trace.h"

#include "raster/clip.h"
#include "raster/front_end.h"

namespace fxr::trace {

namespace {

// Plane names in make_clip_planes's order.
std::vector<std::string> plane_names(const raster::RasterState& s) {
  std::vector<std::string> n = {"w > 0"};
  if (s.clipping) {
    n.push_back("near z >= 0");
    n.push_back("far z <= w");
    for (int i = 0; i < 6; ++i)
      if (s.clip_plane_enable & (1u << i)) n.push_back("user plane " + std::to_string(i));
  }
  for (const char* g : {"left", "right", "top", "bottom"})
    n.push_back(std::string("guard band ") + g);
  return n;
}

}  // namespace

void VertexRecorder::begin_draw(const host::TracedDraw& d) {
  const raster::DrawCall& call = *d.call;
  const raster::ShadedVertices& sv = *call.vertices;
  if (vertex_ >= sv.count) return;
  VertexTrace t;
  t.draw = d.draw;
  t.pass = d.pass;
  t.pass_name = d.pass_name;
  t.vertex = vertex_;
  for (size_t i = 0; i < d.vertex_input_names.size(); ++i)
    if (!d.vertex_input_names[i].empty())
      t.inputs.push_back(NamedValue{d.vertex_input_names[i], d.vertex_input(vertex_, i)});
  const float* pos = &sv.position[4 * size_t(vertex_)];
  for (int c = 0; c < 4; ++c) {
    t.clip[size_t(c)] = pos[c];
    t.outputs.push_back(NamedValue{std::string("POSITION0.") + "xyzw"[c], pos[c]});
  }
  for (uint32_t k = 0; k < sv.num_varyings; ++k)
    t.outputs.push_back(
        NamedValue{k < d.varying_names.size() ? d.varying_names[k] : "varying" + std::to_string(k),
                   sv.varyings[size_t(vertex_) * sv.num_varyings + k]});
  const raster::ClipPlanes planes = raster::make_clip_planes(*call.state, call.viewport);
  const uint32_t outcode = raster::clip_outcode(planes, pos);
  const std::vector<std::string> names = plane_names(*call.state);
  for (int i = 0; i < planes.count; ++i) {
    ClipTest ct;
    ct.plane = size_t(i) < names.size() ? names[size_t(i)] : "plane " + std::to_string(i);
    ct.distance = i == 0 ? pos[3] : raster::plane_distance(planes.plane[i], pos);
    ct.inside = !(outcode & (1u << i));
    t.clip_tests.push_back(ct);
  }
  t.inside = outcode == 0;
  const raster::SetupParams setup = raster::make_setup_params(
      *call.state, call.viewport, raster::draw_rect(call), d.d3d10_pixel_centers);
  raster::SnappedVertex s;
  if (!(outcode & 1u) && raster::snap_vertex(setup, pos, &s)) {
    t.projected = true;
    t.ndc = {pos[0] / pos[3], pos[1] / pos[3], pos[2] / pos[3]};  // as snap_vertex divides
    t.fixed_x = s.x;
    t.fixed_y = s.y;
    t.screen_z = s.z;
  }
  traces_.push_back(std::move(t));
}

}  // namespace fxr::trace
