// The tracing API (include/fxr/trace.h) over the recorders in src/trace/.
#include <fxr/trace.h>

#include <cstdio>
#include <cstring>

#include "api/api_internal.h"
#include "scene/image_io.h"
#include "trace/pixel_history.h"
#include "trace/shader_debug.h"
#include "trace/stages.h"
#include "trace/vertex_trace.h"

namespace fxr {

using api_detail::error_status;

const char* fragment_fate_name(FragmentFate fate) {
  switch (fate) {
    case FragmentFate::Written:
      return "written";
    case FragmentFate::OutsideTriangle:
      return "outside-triangle";
    case FragmentFate::FillRule:
      return "fill-rule";
    case FragmentFate::Clipped:
      return "clipped";
    case FragmentFate::Culled:
      return "culled";
    case FragmentFate::Discarded:
      return "discarded";
    case FragmentFate::AlphaTest:
      return "alpha-test";
    case FragmentFate::Stencil:
      return "stencil";
    case FragmentFate::Depth:
      return "depth";
    case FragmentFate::ColorMask:
      return "color-mask";
  }
  return "?";
}

namespace {

Status check_no_trace(const Renderer& r) {
  if (r.impl()->trace) return error_status("E6004", "a trace is already running on this renderer");
  return {};
}

}  // namespace

Status begin_pixel_history(Renderer& renderer, int x, int y) {
  if (Status s = check_no_trace(renderer); !s) return s;
  if (x < 0 || y < 0 || x >= renderer.width() || y >= renderer.height())
    return error_status("E6004", "pixel " + std::to_string(x) + "," + std::to_string(y) +
                                     " is outside the " + std::to_string(renderer.width()) + "x" +
                                     std::to_string(renderer.height()) + " target");
  auto rec = std::make_unique<trace::PixelHistoryRecorder>(x, y);
  renderer.impl()->renderer->set_trace(rec.get());
  renderer.impl()->trace = std::move(rec);
  return {};
}

Result<PixelHistory> end_pixel_history(Renderer& renderer) {
  auto* rec = dynamic_cast<trace::PixelHistoryRecorder*>(renderer.impl()->trace.get());
  if (!rec)
    return Result<PixelHistory>::failure(
        error_status("E6004", "no pixel history was begun on this renderer"));
  host::Renderer& hr = *renderer.impl()->renderer;
  PixelHistory h = rec->finish(hr.target(), hr.depth());
  hr.set_trace(nullptr);
  renderer.impl()->trace.reset();
  return Result<PixelHistory>(std::move(h));
}

Status begin_vertex_trace(Renderer& renderer, uint32_t vertex) {
  if (Status s = check_no_trace(renderer); !s) return s;
  auto rec = std::make_unique<trace::VertexRecorder>(vertex);
  renderer.impl()->renderer->set_trace(rec.get());
  renderer.impl()->trace = std::move(rec);
  return {};
}

Result<std::vector<VertexTrace>> end_vertex_trace(Renderer& renderer) {
  auto* rec = dynamic_cast<trace::VertexRecorder*>(renderer.impl()->trace.get());
  if (!rec)
    return Result<std::vector<VertexTrace>>::failure(
        error_status("E6004", "no vertex trace was begun on this renderer"));
  std::vector<VertexTrace> t = rec->finish();
  renderer.impl()->renderer->set_trace(nullptr);
  renderer.impl()->trace.reset();
  return Result<std::vector<VertexTrace>>(std::move(t));
}

Status begin_pixel_debug(Renderer& renderer, int x, int y) {
  if (Status s = check_no_trace(renderer); !s) return s;
  if (x < 0 || y < 0 || x >= renderer.width() || y >= renderer.height())
    return error_status(
        "E6004", "pixel " + std::to_string(x) + "," + std::to_string(y) + " is outside the target");
  auto rec = std::make_unique<trace::ShaderDebugRecorder>(trace::ShaderDebugRecorder::pixel(x, y));
  renderer.impl()->renderer->set_trace(rec.get());
  renderer.impl()->trace = std::move(rec);
  return {};
}

Status begin_vertex_debug(Renderer& renderer, uint32_t vertex) {
  if (Status s = check_no_trace(renderer); !s) return s;
  auto rec =
      std::make_unique<trace::ShaderDebugRecorder>(trace::ShaderDebugRecorder::vertex(vertex));
  renderer.impl()->renderer->set_trace(rec.get());
  renderer.impl()->trace = std::move(rec);
  return {};
}

Result<std::vector<ShaderDebug>> end_shader_debug(Renderer& renderer) {
  auto* rec = dynamic_cast<trace::ShaderDebugRecorder*>(renderer.impl()->trace.get());
  if (!rec)
    return Result<std::vector<ShaderDebug>>::failure(
        error_status("E6004", "no shader debug was begun on this renderer"));
  std::vector<ShaderDebug> runs = rec->finish();
  renderer.impl()->renderer->set_trace(nullptr);
  renderer.impl()->trace.reset();
  return Result<std::vector<ShaderDebug>>(std::move(runs));
}

Status begin_stage_capture(Renderer& renderer) {
  if (Status s = check_no_trace(renderer); !s) return s;
  auto rec = std::make_unique<trace::StageRecorder>(renderer.width(), renderer.height());
  renderer.impl()->renderer->set_trace(rec.get());
  renderer.impl()->trace = std::move(rec);
  return {};
}

Result<std::vector<StageImage>> end_stage_capture(Renderer& renderer) {
  auto* rec = dynamic_cast<trace::StageRecorder*>(renderer.impl()->trace.get());
  if (!rec)
    return Result<std::vector<StageImage>>::failure(
        error_status("E6004", "no stage capture was begun on this renderer"));
  host::Renderer& hr = *renderer.impl()->renderer;
  std::vector<StageImage> images = rec->finish(hr.target(), hr.depth(), hr.settings().clear_depth);
  hr.set_trace(nullptr);
  renderer.impl()->trace.reset();
  return Result<std::vector<StageImage>>(std::move(images));
}

Status write_stage_image(const StageImage& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
    return error_status("E6004", "stage image '" + image.name + "' has no pixels of its size");
  std::string err = scene::write_image_u8(path, image.width, image.height, 4, image.rgba.data());
  if (!err.empty()) return error_status("E6005", "cannot write '" + path + "': " + err);
  return {};
}

namespace {

// Floats with 9 significant digits: they read back to the same bits.
std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  std::string s = buf;
  if (s == "nan" || s == "-nan" || s == "inf" || s == "-inf") return "\"" + s + "\"";
  return s;
}

template <size_t N>
std::string nums(const std::array<float, N>& a) {
  std::string s = "[";
  for (size_t i = 0; i < N; ++i) s += (i ? ", " : "") + num(a[i]);
  return s + "]";
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
      continue;
    }
    o += c;
  }
  return o + "\"";
}

std::string depth_word(uint32_t w, bool d32f) {
  if (!d32f) return std::to_string(w);
  float f;
  std::memcpy(&f, &w, 4);
  return num(f);
}

std::string text_history(const PixelHistory& h) {
  std::string o = "pixel " + std::to_string(h.x) + "," + std::to_string(h.y) + ": " +
                  std::to_string(h.fragments.size()) + " fragment(s)\n";
  int n = 0;
  for (const Fragment& f : h.fragments) {
    o += "\n#" + std::to_string(n++) + " draw " + std::to_string(f.draw) + " pass " +
         std::to_string(f.pass) + " '" + f.pass_name + "' triangle " + std::to_string(f.primitive);
    if (f.clipped) o += " (clipped, piece " + std::to_string(f.piece) + ")";
    o += std::string(f.front ? " front" : " back") + "\n";
    o += "  fate: " + std::string(fragment_fate_name(f.fate)) + " — " + f.reason + "\n";
    if (f.has_edges)
      o += "  edge functions: " + std::to_string(f.edges[0]) + " " + std::to_string(f.edges[1]) +
           " " + std::to_string(f.edges[2]) + " (>= 0 inside)\n";
    if (!f.shaded) continue;
    o += "  barycentrics: " + nums(f.barycentrics) + "\n  inputs:";
    for (const NamedValue& v : f.inputs) o += " " + v.name + "=" + num(v.value);
    o += "\n  shader COLOR0: " + nums(f.shader_color) + "\n";
    o += std::string("  depth") + (f.shader_depth ? " (shader DEPTH)" : " (interpolated + bias)") +
         ": " + num(f.depth) + "\n";
    if (f.fate == FragmentFate::Discarded) continue;
    if (f.alpha_test)
      o += std::string("  alpha test: ") + (f.alpha_passed ? "pass" : "fail") + "\n";
    if (f.stencil_test)
      o += std::string("  stencil test: ") + (f.stencil_passed ? "pass" : "fail") + ", stencil " +
           std::to_string(f.stencil_before) + " -> " + std::to_string(f.stencil_after) + "\n";
    if (f.depth_test)
      o += std::string("  depth test: ") + (f.depth_passed ? "pass" : "fail") + ", new " +
           depth_word(f.depth_stored, h.d32f) + ", buffer " + depth_word(f.depth_before, h.d32f) +
           " -> " + depth_word(f.depth_after, h.d32f) + "\n";
    if (f.blend) o += "  blend: " + f.blend_equation + ", src " + nums(f.blend_source) + "\n";
    o += "  target: " + nums(f.color_before) + " -> " + nums(f.color_after) + "\n";
  }
  o += "\nfinal: colour " + nums(h.final_color) + ", depth " + depth_word(h.final_depth, h.d32f) +
       ", stencil " + std::to_string(h.final_stencil) + "\n";
  return o;
}

std::string json_history(const PixelHistory& h) {
  std::string o = "{\n  \"x\": " + std::to_string(h.x) + ", \"y\": " + std::to_string(h.y) +
                  ", \"depth_format\": " + (h.d32f ? "\"D32F\"" : "\"D24S8\"") +
                  ",\n  \"fragments\": [";
  for (size_t i = 0; i < h.fragments.size(); ++i) {
    const Fragment& f = h.fragments[i];
    o += std::string(i ? "," : "") + "\n    {\"draw\": " + std::to_string(f.draw) +
         ", \"pass\": " + std::to_string(f.pass) + ", \"pass_name\": " + json_string(f.pass_name) +
         ", \"triangle\": " + std::to_string(f.primitive) +
         ", \"piece\": " + std::to_string(f.piece) +
         ", \"clipped\": " + (f.clipped ? "true" : "false") +
         ", \"front\": " + (f.front ? "true" : "false") + ",\n     \"fate\": \"" +
         fragment_fate_name(f.fate) + "\", \"reason\": " + json_string(f.reason);
    if (f.has_edges)
      o += ", \"edges\": [" + std::to_string(f.edges[0]) + ", " + std::to_string(f.edges[1]) +
           ", " + std::to_string(f.edges[2]) + "]";
    if (f.shaded) {
      o += ",\n     \"barycentrics\": " + nums(f.barycentrics) + ", \"inputs\": {";
      for (size_t k = 0; k < f.inputs.size(); ++k)
        o += (k ? ", " : "") + json_string(f.inputs[k].name) + ": " + num(f.inputs[k].value);
      o += "},\n     \"shader_color\": " + nums(f.shader_color) + ", \"depth\": " + num(f.depth) +
           ", \"shader_depth\": " + (f.shader_depth ? "true" : "false");
      if (f.fate != FragmentFate::Discarded) {
        o += ",\n     \"alpha_test\": " +
             std::string(f.alpha_test ? (f.alpha_passed ? "\"pass\"" : "\"fail\"") : "null") +
             ", \"stencil_test\": " +
             (f.stencil_test ? (f.stencil_passed ? "\"pass\"" : "\"fail\"") : "null") +
             ", \"depth_test\": " +
             (f.depth_test ? (f.depth_passed ? "\"pass\"" : "\"fail\"") : "null") +
             ", \"depth_stored\": " + depth_word(f.depth_stored, h.d32f) +
             ", \"depth_before\": " + depth_word(f.depth_before, h.d32f) +
             ", \"depth_after\": " + depth_word(f.depth_after, h.d32f) +
             ", \"stencil_before\": " + std::to_string(f.stencil_before) +
             ", \"stencil_after\": " + std::to_string(f.stencil_after) +
             ",\n     \"blend\": " + (f.blend ? json_string(f.blend_equation) : "null") +
             ", \"blend_source\": " + nums(f.blend_source) +
             ", \"color_before\": " + nums(f.color_before) +
             ", \"color_after\": " + nums(f.color_after) +
             ", \"write_mask\": " + std::to_string(f.write_mask);
      }
    }
    o += "}";
  }
  o += "\n  ],\n  \"final\": {\"color\": " + nums(h.final_color) +
       ", \"depth\": " + depth_word(h.final_depth, h.d32f) +
       ", \"stencil\": " + std::to_string(h.final_stencil) + "}\n}\n";
  return o;
}

std::string named(const std::vector<NamedValue>& v, bool json) {
  std::string o = json ? "{" : "";
  for (size_t i = 0; i < v.size(); ++i) {
    if (json)
      o += (i ? ", " : "") + json_string(v[i].name) + ": " + num(v[i].value);
    else
      o += "    " + v[i].name + " = " + num(v[i].value) + "\n";
  }
  return json ? o + "}" : o;
}

std::string fixed_pixels(int32_t f) {  // 16.8 as pixels, exact
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.8g", double(f) / 256.0);
  return buf;
}

}  // namespace

std::string format_vertex_trace(const std::vector<VertexTrace>& traces, DescribeFormat format) {
  const bool json = format == DescribeFormat::Json;
  std::string o = json ? "[" : "";
  for (size_t n = 0; n < traces.size(); ++n) {
    const VertexTrace& t = traces[n];
    if (json) {
      o += std::string(n ? "," : "") + "\n  {\"draw\": " + std::to_string(t.draw) +
           ", \"pass\": " + std::to_string(t.pass) +
           ", \"pass_name\": " + json_string(t.pass_name) +
           ", \"vertex\": " + std::to_string(t.vertex) +
           ",\n   \"inputs\": " + named(t.inputs, true) +
           ",\n   \"outputs\": " + named(t.outputs, true) + ",\n   \"clip\": " + nums(t.clip) +
           ", \"clip_tests\": [";
      for (size_t i = 0; i < t.clip_tests.size(); ++i)
        o += std::string(i ? ", " : "") + "{\"plane\": " + json_string(t.clip_tests[i].plane) +
             ", \"distance\": " + num(t.clip_tests[i].distance) +
             ", \"inside\": " + (t.clip_tests[i].inside ? "true" : "false") + "}";
      o += std::string("], \"inside\": ") + (t.inside ? "true" : "false") +
           ", \"projected\": " + (t.projected ? "true" : "false");
      if (t.projected)
        o += ", \"ndc\": " + nums(t.ndc) + ", \"fixed\": [" + std::to_string(t.fixed_x) + ", " +
             std::to_string(t.fixed_y) + "], \"screen\": [" + fixed_pixels(t.fixed_x) + ", " +
             fixed_pixels(t.fixed_y) + ", " + num(t.screen_z) + "]";
      o += "}";
      continue;
    }
    o += "vertex " + std::to_string(t.vertex) + ", draw " + std::to_string(t.draw) + " pass " +
         std::to_string(t.pass) + " '" + t.pass_name + "'\n  vertex shader inputs:\n" +
         named(t.inputs, false) + "  vertex shader outputs (those the pixel shader reads):\n" +
         named(t.outputs, false) + "  clip space: " + nums(t.clip) + "\n  clip tests:\n";
    for (const ClipTest& c : t.clip_tests)
      o += "    " + c.plane + ": distance " + num(c.distance) +
           (c.inside ? ", inside\n" : ", OUTSIDE\n");
    o += std::string("  ") + (t.inside ? "inside every plane: no clipping for this vertex\n"
                                       : "outside a plane: its triangles are clipped\n");
    if (t.projected) {
      o += "  NDC (x/w, y/w, z/w): " + nums(t.ndc) + "\n  screen, snapped to 1/256 pixel: x " +
           fixed_pixels(t.fixed_x) + " (" + std::to_string(t.fixed_x) + "/256), y " +
           fixed_pixels(t.fixed_y) + " (" + std::to_string(t.fixed_y) + "/256), z " +
           num(t.screen_z) + "\n";
    } else {
      o += "  not projected: w <= 0 (behind the eye) or outside the 16.8 range\n";
    }
    o += "\n";
  }
  return json ? o + "\n]\n" : o;
}

std::string format_shader_debug(const std::vector<ShaderDebug>& runs, DescribeFormat format) {
  const bool json = format == DescribeFormat::Json;
  std::string o = json ? "[" : "";
  for (size_t n = 0; n < runs.size(); ++n) {
    const ShaderDebug& r = runs[n];
    std::string helpers;
    for (int l = 0; l < 4; ++l)
      if (r.helper_lanes >> l & 1u) helpers += (helpers.empty() ? "" : ", ") + std::to_string(l);
    if (json) {
      o += std::string(n ? "," : "") + "\n  {\"stage\": \"" + r.stage +
           "\", \"draw\": " + std::to_string(r.draw) + ", \"pass\": " + std::to_string(r.pass) +
           ", \"pass_name\": " + json_string(r.pass_name) +
           (r.stage == "pixel" ? ", \"triangle\": " : ", \"vertex\": ") +
           std::to_string(r.primitive) + ", \"x\": " + std::to_string(r.x) +
           ", \"y\": " + std::to_string(r.y) + ", \"lane\": " + std::to_string(r.lane) +
           ", \"helper_lanes\": [" + helpers + "], \"killed\": " + (r.killed ? "true" : "false") +
           ", \"matches_render\": " + (r.matches_render ? "true" : "false") + ",\n   \"steps\": [";
      for (size_t i = 0; i < r.steps.size(); ++i) {
        const DebugStep& s = r.steps[i];
        o += std::string(i ? "," : "") + "\n    {\"pc\": " + std::to_string(s.pc) +
             ", \"instruction\": " + json_string(s.instruction) +
             ", \"reads\": " + named(s.reads, true) + ", \"writes\": " + named(s.writes, true);
        if (!s.quad.empty()) o += ", \"quad\": " + nums(s.quad[0]);
        if (s.killed) o += ", \"killed\": true";
        o += "}";
      }
      o += "],\n   \"outputs\": " + named(r.outputs, true) + "}";
      continue;
    }
    if (r.stage == "pixel") {
      o += "pixel shader at pixel " + std::to_string(r.x) + "," + std::to_string(r.y) +
           ", triangle " + std::to_string(r.primitive);
      o += ", draw " + std::to_string(r.draw) + " pass " + std::to_string(r.pass) + " '" +
           r.pass_name + "'; quad lane " + std::to_string(r.lane) +
           " of 0 1 / 2 3, helper lanes: " + (helpers.empty() ? "none" : helpers) + "\n";
    } else {
      o += "vertex shader for vertex " + std::to_string(r.primitive) + ", draw " +
           std::to_string(r.draw) + " pass " + std::to_string(r.pass) + " '" + r.pass_name + "'\n";
    }
    for (const DebugStep& s : r.steps) {
      o += s.instruction + "\n";
      std::string io;
      for (const NamedValue& v : s.reads)
        io += (io.empty() ? "        reads " : ", ") + v.name + "=" + num(v.value);
      if (!s.quad.empty()) io += "  (quad " + nums(s.quad[0]) + ")";
      std::string w;
      for (const NamedValue& v : s.writes)
        w += (w.empty() ? "writes " : ", ") + v.name + "=" + num(v.value);
      if (!w.empty()) io += (io.empty() ? "        " : "; ") + w;
      if (s.killed) io += (io.empty() ? "        " : "; ") + std::string("KILLS this lane");
      if (!io.empty()) o += io + "\n";
    }
    o += "outputs:";
    for (const NamedValue& v : r.outputs) o += " " + v.name + "=" + num(v.value);
    o += std::string("\n") + (r.killed ? "the lane was killed\n" : "") +
         (r.matches_render ? "the outputs equal the render's, bit for bit\n\n"
                           : "THE OUTPUTS DIFFER FROM THE RENDER'S\n\n");
  }
  return json ? o + "\n]\n" : o;
}

std::string format_pixel_history(const PixelHistory& h, DescribeFormat format) {
  return format == DescribeFormat::Json ? json_history(h) : text_history(h);
}

}  // namespace fxr
