#include "trace/pixel_history.h"

#include <algorithm>
#include <cstdio>

#include "raster/front_end.h"
#include "trace/names.h"

namespace fxr::trace {

using raster::kBatchLanes;

PixelHistoryRecorder::PixelHistoryRecorder(int x, int y) : x_(x), y_(y) {}

void PixelHistoryRecorder::begin_draw(const host::TracedDraw& draw) {
  draw_ = draw;
  input_names_ = draw.pixel_input_names;
  const raster::DrawCall& call = *draw.call;
  state_ = *call.state;
  plan_ = raster::make_output_merger_plan(call);
  setup_ = raster::make_setup_params(state_, call.viewport, raster::draw_rect(call),
                                     draw.d3d10_pixel_centers);
  candidates_.clear();
  records_.clear();
}

namespace {

// Whether the sample of pixel (x, y) lies inside the triangle of snapped vertices v, either
// winding, edges included (an explanation for triangles that were never set up).
bool sample_inside(const raster::SnappedVertex v[3], int x, int y, const raster::SetupParams& p) {
  const int64_t px = int64_t{x} * raster::kSubpixelOne, py = int64_t{y} * raster::kSubpixelOne;
  (void)p;
  int pos = 0, neg = 0;
  for (int k = 0; k < 3; ++k) {
    const raster::SnappedVertex& a = v[k];
    const raster::SnappedVertex& b = v[(k + 1) % 3];
    const int64_t e = (int64_t{b.x} - a.x) * (py - a.y) - (int64_t{b.y} - a.y) * (px - a.x);
    pos += e >= 0;
    neg += e <= 0;
  }
  return pos == 3 || neg == 3;
}

bool snap3(const raster::SetupParams& p, const float* const pos[3], raster::SnappedVertex out[3]) {
  for (int i = 0; i < 3; ++i)
    if (!pos[i] || !raster::snap_vertex(p, pos[i], &out[i])) return false;
  return true;
}

}  // namespace

void PixelHistoryRecorder::triangle(const raster::TriangleEvent& e) {
  Candidate c;
  c.primitive = e.primitive;
  c.piece = e.piece;
  c.outcodes = e.outcodes;
  c.fate = e.fate;
  for (int i = 0; i < 3; ++i) c.ref[i] = e.ref[i];
  bool keep = false;
  if (e.fate == raster::TriangleFate::Drawn) {
    const raster::TriangleSetup& t = *e.setup;
    if (x_ >= t.min_x && x_ <= t.max_x && y_ >= t.min_y && y_ <= t.max_y) {
      keep = true;
      c.covered = raster::covers(t, x_, y_);
      for (int k = 0; k < 3; ++k) {
        c.edges[size_t(k)] = t.edge_dx[k] * x_ + t.edge_dy[k] * y_ + t.edge_c[k];
        const int64_t a = t.edge_dx[k], b = t.edge_dy[k];
        c.top_left[size_t(k)] = a > 0 || (a == 0 && b > 0);
      }
      for (int i = 0; i < 3; ++i) c.ref[i] = t.vertex[i];
    }
  } else if (e.fate == raster::TriangleFate::Culled) {
    raster::SnappedVertex v[3];
    if (snap3(setup_, e.position, v) && sample_inside(v, x_, y_, setup_)) {
      const int64_t area = int64_t{v[1].x - v[0].x} * (v[2].y - v[0].y) -
                           int64_t{v[1].y - v[0].y} * (v[2].x - v[0].x);
      keep = true;
      c.back = area < 0;
      c.no_area = area == 0;
    }
  }
  if (e.outcodes != 0) {  // does the triangle before clipping cover the sample?
    raster::SnappedVertex v[3];
    const float* orig[3] = {e.original[0], e.original[1], e.original[2]};
    bool in_front = orig[0][3] > 0.0f && orig[1][3] > 0.0f && orig[2][3] > 0.0f;
    c.unclipped_covers = in_front && snap3(setup_, orig, v) && sample_inside(v, x_, y_, setup_);
    keep = keep || c.unclipped_covers;
  }
  if (!keep) return;
  std::lock_guard<std::mutex> lock(mutex_);
  candidates_.push_back(c);
}

Fragment PixelHistoryRecorder::base_fragment(uint32_t primitive) const {
  Fragment f;
  f.draw = draw_.draw;
  f.pass = draw_.pass;
  f.pass_name = draw_.pass_name;
  f.primitive = primitive;
  f.write_mask = plan_.write_mask;
  return f;
}

void PixelHistoryRecorder::batch(const raster::BatchEvent& e) {
  for (int q = 0; q < e.num_quads; ++q) {
    const int dx = x_ - e.quad_x[q], dy = y_ - e.quad_y[q];
    if (dx < 0 || dx > 1 || dy < 0 || dy > 1) continue;
    const int lane = 4 * q + dx + 2 * dy;
    if (!(e.covered >> lane & 1u)) continue;  // a helper lane here
    const raster::TriangleSetup& t = *e.quad_triangle[q];
    Record r;
    r.fragment = base_fragment(t.primitive);
    Fragment& f = r.fragment;
    f.front = t.front;
    f.shaded = true;
    f.has_edges = t.kind == raster::PrimitiveKind::Triangle;
    for (int k = 0; k < 3; ++k)
      f.edges[size_t(k)] = t.edge_dx[k] * x_ + t.edge_dy[k] * y_ + t.edge_c[k];
    // The barycentrics as the tile rasterizer computes them (tile.cpp, emit).
    const float fx = static_cast<float>(x_ * raster::kSubpixelOne - t.x0);
    const float fy = static_cast<float>(y_ * raster::kSubpixelOne - t.y0);
    const float f1 = t.p1x * fx + t.p1y * fy, f2 = t.p2x * fx + t.p2y * fy;
    const float rcp = 1.0f / (t.q0 + (t.qx * fx + t.qy * fy));
    const float b1 = f1 * rcp, b2 = f2 * rcp;
    f.barycentrics = {(1.0f - b1) - b2, b1, b2};
    for (size_t i = 0; i < e.num_inputs; ++i) {
      f.inputs.push_back(
          NamedValue{i < input_names_.size() ? input_names_[i] : "input" + std::to_string(i),
                     e.inputs[i * kBatchLanes + size_t(lane)]});
    }
    for (int c = 0; c < 4; ++c)
      f.shader_color[size_t(c)] = e.color[size_t(c) * kBatchLanes + size_t(lane)];
    f.shader_depth = e.shader_depth;
    f.depth = e.depth[lane];
    for (int i = 0; i < 3; ++i) r.ref[i] = t.vertex[i];
    if (!(e.live >> lane & 1u)) {
      f.fate = FragmentFate::Discarded;
      f.reason = "the pixel shader discarded it (discard, clip or texkill)";
    } else {
      r.lane = lane;
    }
    records_.push_back(std::move(r));
  }
}

void PixelHistoryRecorder::merged(const raster::BatchEvent&, const raster::MergeEvent& e) {
  for (auto it = records_.rbegin(); it != records_.rend(); ++it) {
    if (it->lane == e.lane) {
      explain_merge(&*it, e);
      it->lane = -1;
      return;
    }
  }
}

namespace {

float saturate(float x) {
  float s = x > 0.0f ? x : 0.0f;
  return s < 1.0f ? s : 1.0f;
}

// A float with 9 significant digits (it reads back to the same bits).
std::string num9(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

// The tests merge_pixel makes, with the functions it makes them with (output_merger.h), on the
// values stored before this fragment; the stored values after are the merge's own.
void PixelHistoryRecorder::explain_merge(Record* r, const raster::MergeEvent& e) const {
  Fragment& f = r->fragment;
  const raster::OutputMergerPlan& p = plan_;
  float s[4];
  for (int c = 0; c < 4; ++c)
    s[c] = p.unorm ? saturate(f.shader_color[size_t(c)]) : f.shader_color[size_t(c)];
  for (int c = 0; c < 4; ++c) {
    f.blend_source[size_t(c)] = s[c];
    f.color_before[size_t(c)] = e.before.color[c];
    f.color_after[size_t(c)] = e.after.color[c];
  }
  f.depth_before = e.before.depth;
  f.depth_after = e.after.depth;
  f.stencil_before = e.before.stencil;
  f.stencil_after = e.after.stencil;
  f.blend = p.blend;
  if (p.blend) f.blend_equation = blend_equation(p);
  bool ok = true;
  f.alpha_test = p.alpha_test;
  if (p.alpha_test) {
    f.alpha_passed = raster::compare(p.alpha_func, s[3], p.alpha_ref);
    if (!f.alpha_passed) {
      f.fate = FragmentFate::AlphaTest;
      f.reason = "alpha test failed: alpha " + num9(s[3]) + " " + cmp_name(p.alpha_func) +
                 " AlphaRef/255 = " + num9(p.alpha_ref) + " is false";
    }
    ok = f.alpha_passed;
  }
  if (ok && (p.depth_test || p.stencil)) {
    if (p.depth_test) {
      f.depth_test = true;
      f.depth_stored = raster::stored_depth(p, f.depth);
      f.depth_passed = raster::depth_compare(p, f.depth_stored, e.before.depth);
    }
    if (p.stencil) {
      const raster::StencilFace& face = p.two_sided && !f.front ? p.stencil_ccw : p.stencil_cw;
      f.stencil_test = true;
      f.stencil_passed =
          raster::compare(face.func, static_cast<float>(p.stencil_ref & p.stencil_mask),
                          static_cast<float>(e.before.stencil & p.stencil_mask));
      if (!f.stencil_passed) {
        f.fate = FragmentFate::Stencil;
        f.reason = "stencil test failed: (ref " + std::to_string(p.stencil_ref) + " & mask) " +
                   cmp_name(face.func) + " (stored " + std::to_string(e.before.stencil) +
                   " & mask) is false, mask " + std::to_string(p.stencil_mask);
        f.depth_test = false;  // not reached
        ok = false;
      }
    }
    if (ok && p.depth_test && !f.depth_passed) {
      f.fate = FragmentFate::Depth;
      f.reason = "depth test failed: new " + std::to_string(f.depth_stored) + " " +
                 cmp_name(p.depth_func) + " stored " + std::to_string(e.before.depth) + " is false";
      ok = false;
    }
  }
  if (ok) {
    if (p.write_mask == 0) {
      f.fate = FragmentFate::ColorMask;
      f.reason = "passed every test, but ColorWriteEnable is 0: no colour stored";
    } else {
      f.fate = FragmentFate::Written;
      f.reason = p.blend ? "passed; blended into the target" : "passed; colour stored";
    }
  }
  if (ok != e.written)
    f.reason += " (the output merger disagrees: this is a bug, please report it)";
}

void PixelHistoryRecorder::end_draw() {
  std::vector<Fragment> out;
  // Primitives with a set-up piece covering the pixel.
  std::vector<uint32_t> covering;
  for (const Candidate& c : candidates_)
    if (c.fate == raster::TriangleFate::Drawn && c.covered) covering.push_back(c.primitive);
  std::vector<uint32_t> clipped_reported;
  for (const Candidate& c : candidates_) {
    const bool covered_by_piece =
        std::find(covering.begin(), covering.end(), c.primitive) != covering.end();
    if (c.unclipped_covers && !covered_by_piece) {  // clipping removed the sample
      if (std::find(clipped_reported.begin(), clipped_reported.end(), c.primitive) !=
          clipped_reported.end())
        continue;
      clipped_reported.push_back(c.primitive);
      Fragment f = base_fragment(c.primitive);
      f.clipped = true;
      f.fate = FragmentFate::Clipped;
      f.reason = "the unclipped triangle covers the sample, but the part over it is outside " +
                 clip_plane_names(state_, c.outcodes);
      out.push_back(f);
      continue;
    }
    if (c.fate == raster::TriangleFate::Drawn && !c.covered) {
      Fragment f = base_fragment(c.primitive);
      f.piece = c.piece;
      f.clipped = c.outcodes != 0;
      f.has_edges = true;
      f.edges = {c.edges[0], c.edges[1], c.edges[2]};
      bool fill_rule = true;
      for (int k = 0; k < 3; ++k)
        if (c.edges[size_t(k)] < 0)
          fill_rule = fill_rule && !c.top_left[size_t(k)] && c.edges[size_t(k)] == -1;
      f.fate = fill_rule ? FragmentFate::FillRule : FragmentFate::OutsideTriangle;
      f.reason = fill_rule ? "the sample lies exactly on an edge that is neither top nor left "
                             "(top-left fill rule)"
                           : "the sample is outside the triangle (a negative edge function), "
                             "inside its bounding box";
      out.push_back(f);
    } else if (c.fate == raster::TriangleFate::Culled) {
      Fragment f = base_fragment(c.primitive);
      f.piece = c.piece;
      f.clipped = c.outcodes != 0;
      f.front = !c.back;
      f.fate = FragmentFate::Culled;
      f.reason =
          c.no_area
              ? std::string("the triangle has no area on screen (zero-area triangles are culled)")
              : std::string(c.back ? "counter-clockwise" : "clockwise") +
                    " on screen, and CullMode = " + cull_name(state_.cull_mode) +
                    " culls that winding";
      out.push_back(f);
    }
  }
  // Shaded fragments: which piece they belong to.
  for (Record& r : records_) {
    for (const Candidate& c : candidates_) {
      if (c.fate == raster::TriangleFate::Drawn && c.primitive == r.fragment.primitive &&
          c.ref[0] == r.ref[0] && c.ref[1] == r.ref[1] && c.ref[2] == r.ref[2]) {
        r.fragment.piece = c.piece;
        r.fragment.clipped = c.outcodes != 0;
      }
    }
    out.push_back(std::move(r.fragment));
  }
  std::stable_sort(out.begin(), out.end(), [](const Fragment& a, const Fragment& b) {
    return a.primitive != b.primitive ? a.primitive < b.primitive : a.piece < b.piece;
  });
  for (Fragment& f : out) history_.push_back(std::move(f));
  candidates_.clear();
  records_.clear();
  draw_ = host::TracedDraw{};
}

PixelHistory PixelHistoryRecorder::finish(const raster::RenderTarget& target,
                                          const raster::DepthStencil& depth) {
  PixelHistory h;
  h.x = x_;
  h.y = y_;
  h.d32f = depth.format == raster::DepthFormat::D32F;
  h.fragments = std::move(history_);
  float c[4];
  target.read(x_, y_, c);
  for (int i = 0; i < 4; ++i) h.final_color[size_t(i)] = c[i];
  if (x_ < depth.width && y_ < depth.height) {
    const size_t i = size_t(y_) * size_t(depth.width) + size_t(x_);
    h.final_depth = depth.depth[i];
    h.final_stencil = depth.stencil[i];
  }
  return h;
}

}  // namespace fxr::trace
