#include "trace/stages.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "raster/formats.h"
#include "raster/front_end.h"
#include "trace/canvas.h"

namespace fxr::trace {

using raster::kBatchLanes;

namespace {

constexpr Rgba kBackground{24, 24, 32, 255};
constexpr Rgba kWire{190, 190, 200, 255};
constexpr Rgba kInside{90, 220, 110, 255};
constexpr Rgba kOutside{240, 80, 70, 255};
constexpr Rgba kNew{250, 210, 60, 255};
constexpr Rgba kFrame{120, 150, 255, 255};

// Guard band planes are not clip tests the user sees: only w, near, far and user planes.
uint32_t visible_planes(const raster::RasterState& s) {
  int n = 1;
  if (s.clipping) {
    n += 2;
    for (int i = 0; i < 6; ++i) n += (s.clip_plane_enable >> i) & 1;
  }
  return (1u << n) - 1;
}

}  // namespace

StageRecorder::StageRecorder(int width, int height)
    : w_(width),
      h_(height),
      fragments_(size_t(width) * size_t(height), 0),
      shader_(size_t(width) * size_t(height) * 4, 0.0f),
      shaded_(size_t(width) * size_t(height), 0) {}

void StageRecorder::begin_draw(const host::TracedDraw& d) {
  const raster::DrawCall& call = *d.call;
  setup_ = raster::make_setup_params(*call.state, call.viewport, raster::draw_rect(call),
                                     d.d3d10_pixel_centers);
  const raster::ClipPlanes planes = raster::make_clip_planes(*call.state, call.viewport);
  const uint32_t shown = visible_planes(*call.state);
  Draw out;
  if (d.object_positions)
    out.object.assign(d.object_positions, d.object_positions + 3 * size_t(d.vertex_count));
  out.clip = call.vertices->position;
  for (uint32_t v = 0; v < call.vertices->count; ++v)
    out.outcode.push_back(raster::clip_outcode(planes, &out.clip[4 * size_t(v)]) & shown);
  if (d.indices && !d.indices->empty()) {
    out.indices = *d.indices;
  } else {
    for (uint32_t v = 0; v < d.vertex_count; ++v) out.indices.push_back(v);
  }
  out.cull = call.state->cull_mode;
  std::lock_guard<std::mutex> lock(mutex_);
  draws_.push_back(std::move(out));
}

void StageRecorder::triangle(const raster::TriangleEvent& e) {
  Piece p;
  p.primitive = e.primitive;
  p.piece = e.piece;
  p.fate = e.fate;
  if (e.position[0]) {
    p.has_screen = true;
    for (int i = 0; i < 3; ++i) {
      raster::SnappedVertex s;
      if (!raster::snap_vertex(setup_, e.position[i], &s)) {
        p.has_screen = false;
        break;
      }
      // The snapped position in pixels, in the frame where pixel (i, j) samples (i, j).
      p.sx[i] = double(s.x) / raster::kSubpixelOne;
      p.sy[i] = double(s.y) / raster::kSubpixelOne;
      p.made_by_clipper[i] = (e.ref[i] & raster::kClippedVertexBit) != 0;
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  p.draw = int(draws_.size()) - 1;
  pieces_.push_back(p);
}

void StageRecorder::batch(const raster::BatchEvent& e) {
  for (int q = 0; q < e.num_quads; ++q) {
    for (int i = 0; i < 4; ++i) {
      const int lane = 4 * q + i;
      const int x = e.quad_x[q] + (i & 1), y = e.quad_y[q] + (i >> 1);
      if (!(e.covered >> lane & 1u) || x >= w_ || y >= h_) continue;
      const size_t at = size_t(y) * size_t(w_) + size_t(x);
      ++fragments_[at];
      if (!(e.live >> lane & 1u)) continue;
      for (int c = 0; c < 4; ++c)
        shader_[at * 4 + size_t(c)] = e.color[size_t(c) * kBatchLanes + size_t(lane)];
      shaded_[at] = 1;
    }
  }
}

namespace {

uint8_t to8(float v) {
  v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
  return uint8_t(v * 255.0f + 0.5f);
}

StageImage make(const std::string& name, const std::string& title, const std::string& section,
                const std::string& caption, Canvas&& c) {
  StageImage s;
  s.name = name;
  s.title = title;
  // The tutorial (../shared/seed) section that explains the stage.
  static const std::pair<const char*, const char*> kSections[] = {
      {"2.2", "2.2 Transformations, Homogeneous Coordinates"},
      {"2.3", "2.3 Back Face Culling, z-Buffer"},
      {"2.4", "2.4 Real-Time Render Pipeline"},
      {"3.4", "3.4 Phong Illumination Model in the Pixel Shader, Phong Interpolation"},
  };
  s.section = section;
  for (const auto& [number, full] : kSections)
    if (section == number) s.section = full;
  s.caption = caption;
  s.width = c.width();
  s.height = c.height();
  s.rgba = std::move(c.pixels());
  return s;
}

// Maps a 2D box to the canvas with a margin, keeping the aspect ratio.
struct Fit {
  double scale = 1, ox = 0, oy = 0;
  Fit(double x0, double y0, double x1, double y1, int w, int h, double margin) {
    const double sx = (w - 2 * margin) / std::max(x1 - x0, 1e-9),
                 sy = (h - 2 * margin) / std::max(y1 - y0, 1e-9);
    scale = std::min(sx, sy);
    ox = w / 2.0 - scale * (x0 + x1) / 2.0;
    oy = h / 2.0 + scale * (y0 + y1) / 2.0;  // y up
  }
  double x(double v) const { return ox + scale * v; }
  double y(double v) const { return oy - scale * v; }
};

Rgba heat(uint32_t n) {
  switch (n) {
    case 0:
      return Rgba{0, 0, 0, 255};
    case 1:
      return Rgba{40, 70, 220, 255};
    case 2:
      return Rgba{40, 200, 80, 255};
    case 3:
      return Rgba{240, 220, 40, 255};
    default:
      return Rgba{240, 50, 40, 255};
  }
}

}  // namespace

std::vector<StageImage> StageRecorder::finish(const raster::RenderTarget& target,
                                              const raster::DepthStencil& depth,
                                              float clear_depth) {
  std::vector<StageImage> out;
  const int w = w_, h = h_;

  {  // 1. object space
    Canvas c(w, h, kBackground);
    double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
    for (const Draw& d : draws_)
      for (size_t v = 0; 3 * v + 2 < d.object.size(); ++v) {
        x0 = std::min(x0, double(d.object[3 * v])), x1 = std::max(x1, double(d.object[3 * v]));
        y0 = std::min(y0, double(d.object[3 * v + 1])),
        y1 = std::max(y1, double(d.object[3 * v + 1]));
      }
    if (x0 <= x1) {
      const Fit f(x0, y0, x1, y1, w, h, 0.08 * w);
      for (const Draw& d : draws_) {
        if (d.object.empty()) continue;
        for (size_t t = 0; t + 2 < d.indices.size(); t += 3)
          for (int k = 0; k < 3; ++k) {
            const uint32_t a = d.indices[t + size_t(k)], b = d.indices[t + size_t((k + 1) % 3)];
            if (3 * size_t(std::max(a, b)) + 2 >= d.object.size()) continue;
            c.line(f.x(d.object[3 * a]), f.y(d.object[3 * a + 1]), f.x(d.object[3 * b]),
                   f.y(d.object[3 * b + 1]), kWire);
          }
      }
    }
    out.push_back(make(
        "01-object-space", "Object space", "2.2",
        "The mesh as the vertex shader receives it: positions in object space, seen from the front "
        "(x to the right, y up), before World, View and Projection are applied.",
        std::move(c)));
  }

  {  // 2. clip space, drawn at (x/w, y/w) with the clip square
    Canvas c(w, h, kBackground);
    const Fit f(-2, -2, 2, 2, w, h, 0);
    c.line(f.x(-1), f.y(-1), f.x(1), f.y(-1), kFrame);
    c.line(f.x(1), f.y(-1), f.x(1), f.y(1), kFrame);
    c.line(f.x(1), f.y(1), f.x(-1), f.y(1), kFrame);
    c.line(f.x(-1), f.y(1), f.x(-1), f.y(-1), kFrame);
    for (const Draw& d : draws_) {
      auto ndc = [&](uint32_t v, double* x, double* y) {
        const float* p = &d.clip[4 * size_t(v)];
        if (!(p[3] > 0.0f)) return false;
        *x = double(p[0] / p[3]), *y = double(p[1] / p[3]);
        return true;
      };
      for (size_t t = 0; t + 2 < d.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
          double ax, ay, bx, by;
          const uint32_t a = d.indices[t + size_t(k)], b = d.indices[t + size_t((k + 1) % 3)];
          if (4 * size_t(std::max(a, b)) + 3 >= d.clip.size()) continue;
          if (ndc(a, &ax, &ay) && ndc(b, &bx, &by))
            c.line(f.x(ax), f.y(ay), f.x(bx), f.y(by), Rgba{110, 110, 125, 255});
        }
      for (size_t v = 0; 4 * v + 3 < d.clip.size(); ++v) {
        double x, y;
        if (ndc(uint32_t(v), &x, &y)) c.dot(f.x(x), f.y(y), 1.5, d.outcode[v] ? kOutside : kInside);
      }
    }
    out.push_back(make("02-clip-space", "After the vertex shader: clip space", "2.2",
                       "Each vertex's clip-space position (x, y, z, w) from the vertex shader, "
                       "drawn at (x/w, y/w): "
                       "the blue square is the clip volume -w <= x, y <= w, green vertices are "
                       "inside every clip plane "
                       "(w > 0, 0 <= z <= w), red ones outside at least one.",
                       std::move(c)));
  }

  auto screen_wire = [&](Canvas& c, const Piece& p, Rgba colour) {
    for (int k = 0; k < 3; ++k) {
      const int j = (k + 1) % 3;
      c.line(p.sx[k], p.sy[k], p.sx[j], p.sy[j], colour);
    }
  };

  {  // 3. after clipping
    Canvas c(w, h, kBackground);
    int made = 0;
    for (const Piece& p : pieces_)
      if (p.has_screen) screen_wire(c, p, kWire);
    for (const Piece& p : pieces_)
      for (int k = 0; p.has_screen && k < 3; ++k)
        if (p.made_by_clipper[k]) c.dot(p.sx[k], p.sy[k], 3.5, kNew, false), ++made;
    out.push_back(
        make("03-clipped", "After clipping, in screen space", "2.4",
             "The triangles after clipping, divided by w, mapped to the viewport and snapped to "
             "1/256 pixel; "
             "yellow circles mark vertices the clipper made where a triangle crossed a clip plane" +
                 std::string(made ? "." : " (none in this frame: nothing crossed a clip plane)."),
             std::move(c)));
  }

  {  // 4. after culling
    Canvas c(w, h, kBackground);
    for (const Piece& p : pieces_)
      if (p.has_screen && p.fate == raster::TriangleFate::Culled) screen_wire(c, p, Rgba{150, 55, 50, 255});
    for (const Piece& p : pieces_)
      if (p.has_screen && p.fate == raster::TriangleFate::Drawn) screen_wire(c, p, kInside);
    out.push_back(make("04-culled", "After culling", "2.3",
                       "Back face culling: green triangles are kept, red ones were removed because "
                       "their winding on "
                       "screen is the one CullMode culls (or they have no area).",
                       std::move(c)));
  }

  {  // 5. the pixel grid with sample points, magnified around an edge of the geometry
    int cx = w / 2, cy = h / 2;
    for (int x = 0; x < w; ++x)
      if (fragments_[size_t(cy) * size_t(w) + size_t(x)]) {
        cx = x;
        break;
      }
    const int cells = 16;
    const int gx0 = std::clamp(cx - cells / 2, 0, std::max(0, w - cells)),
              gy0 = std::clamp(cy - cells / 2, 0, std::max(0, h - cells));
    const double s = double(std::min(w, h)) / cells;
    Canvas c(w, h, kBackground);
    auto X = [&](double px) {
      return (px - gx0 + 0.5) * s;
    };  // pixel (i, j) is the cell around its sample
    auto Y = [&](double py) { return (py - gy0 + 0.5) * s; };
    for (int i = 0; i <= cells; ++i) {
      c.line(i * s, 0, i * s, h - 1, Rgba{60, 60, 75, 255});
      c.line(0, i * s, w - 1, i * s, Rgba{60, 60, 75, 255});
    }
    for (const Piece& p : pieces_) {
      if (!p.has_screen || p.fate != raster::TriangleFate::Drawn) continue;
      for (int k = 0; k < 3; ++k) {
        const int j = (k + 1) % 3;
        c.line(X(p.sx[k]), Y(p.sy[k]), X(p.sx[j]), Y(p.sy[j]), kFrame);
      }
    }
    for (int j = 0; j < cells && gy0 + j < h; ++j)
      for (int i = 0; i < cells && gx0 + i < w; ++i) {
        const bool covered = fragments_[size_t(gy0 + j) * size_t(w) + size_t(gx0 + i)] != 0;
        c.dot(X(gx0 + i), Y(gy0 + j), s * 0.14,
              covered ? Rgba{255, 255, 255, 255} : Rgba{110, 110, 120, 255}, covered);
      }
    out.push_back(make("05-raster-grid", "Rasterization: pixels and sample points", "2.4",
                       "A 16 x 16 pixel window around pixel (" + std::to_string(gx0) + ", " +
                           std::to_string(gy0) +
                           ") magnified: grid cells are pixels, dots their sample points (filled "
                           "white when a triangle "
                           "covers the sample under the top-left rule, grey when none does) and "
                           "blue lines the snapped "
                           "triangle edges.",
                       std::move(c)));
  }

  {  // 6. coverage
    Canvas c(w, h, Rgba{0, 0, 0, 255});
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (fragments_[size_t(y) * size_t(w) + size_t(x)]) c.set(x, y, Rgba{255, 255, 255, 255});
    out.push_back(make(
        "06-coverage", "Coverage", "2.4",
        "Coverage: white pixels have their sample covered by at least one triangle, so the pixel "
        "shader runs for them; black pixels are covered by none.",
        std::move(c)));
  }

  {  // 7. depth, normalised over the written pixels
    Canvas c(w, h, Rgba{0, 0, 0, 255});
    const uint32_t cleared = raster::quantize_depth(clear_depth, depth.format);
    float lo = std::numeric_limits<float>::max(), hi = -lo;
    for (int y = 0; y < std::min(h, depth.height); ++y)
      for (int x = 0; x < std::min(w, depth.width); ++x) {
        const size_t i = size_t(y) * size_t(depth.width) + size_t(x);
        if (depth.depth[i] == cleared) continue;
        const float z = depth.read_depth(x, y);
        lo = std::min(lo, z), hi = std::max(hi, z);
      }
    for (int y = 0; y < std::min(h, depth.height); ++y)
      for (int x = 0; x < std::min(w, depth.width); ++x) {
        const size_t i = size_t(y) * size_t(depth.width) + size_t(x);
        if (depth.depth[i] == cleared) continue;
        const float t = hi > lo ? (depth.read_depth(x, y) - lo) / (hi - lo) : 0.0f;
        const uint8_t g = to8(1.0f - 0.8f * t);
        c.set(x, y, Rgba{g, g, g, 255});
      }
    out.push_back(make("07-depth", "The depth buffer", "2.3",
                       "The z-buffer after the frame, normalised over the pixels that were "
                       "written: the nearest depth "
                       "is white, the farthest dark grey; black pixels keep the cleared depth.",
                       std::move(c)));
  }

  {  // 8. overdraw
    Canvas c(w, h, Rgba{0, 0, 0, 255});
    uint32_t most = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const uint32_t n = fragments_[size_t(y) * size_t(w) + size_t(x)];
        most = std::max(most, n);
        c.set(x, y, heat(n));
      }
    out.push_back(make("08-overdraw", "Overdraw", "2.3",
                       "Overdraw: how many fragments reached each pixel, every triangle and pass "
                       "counted (black 0, "
                       "blue 1, green 2, yellow 3, red 4 or more; at most " +
                           std::to_string(most) + " here).",
                       std::move(c)));
  }

  {  // 9. pixel shader output before blending
    Canvas c(w, h, Rgba{0, 0, 0, 255});
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const size_t i = size_t(y) * size_t(w) + size_t(x);
        if (!shaded_[i]) {  // a checkerboard, so that black output and no output differ
          const uint8_t g = ((x >> 3) + (y >> 3)) & 1 ? 70 : 45;
          c.set(x, y, Rgba{g, g, uint8_t(g + 15), 255});
          continue;
        }
        c.set(x, y,
              Rgba{to8(shader_[4 * i]), to8(shader_[4 * i + 1]), to8(shader_[4 * i + 2]), 255});
      }
    out.push_back(make("09-pixel-shader", "Pixel shader output", "3.4",
                       "The pixel shader's colour before the depth test and blending: at each "
                       "pixel, the last fragment "
                       "the shader computed (a grey checkerboard where none ran).",
                       std::move(c)));
  }

  {  // 10. final
    Canvas c(w, h, Rgba{0, 0, 0, 255});
    for (int y = 0; y < std::min(h, target.height); ++y)
      for (int x = 0; x < std::min(w, target.width); ++x) {
        float px[4];
        target.read(x, y, px);
        c.set(x, y, Rgba{to8(px[0]), to8(px[1]), to8(px[2]), 255});
      }
    out.push_back(make("10-final", "The final image", "2.4",
                       "The frame buffer: the fragments that passed the depth test, written or "
                       "blended over what was "
                       "there.",
                       std::move(c)));
  }
  return out;
}

}  // namespace fxr::trace
