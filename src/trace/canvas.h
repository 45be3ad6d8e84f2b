// A small RGBA8 drawing surface for the stage images: lines, dots and filled pixels.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace fxr::trace {

struct Rgba {
  uint8_t r = 0, g = 0, b = 0, a = 255;
};

class Canvas {
 public:
  Canvas(int w, int h, Rgba background) : w_(w), h_(h), px_(size_t(w) * size_t(h) * 4) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) set(x, y, background);
  }
  int width() const { return w_; }
  int height() const { return h_; }
  const std::vector<uint8_t>& pixels() const { return px_; }
  std::vector<uint8_t>& pixels() { return px_; }

  void set(int x, int y, Rgba c) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
    uint8_t* p = &px_[(size_t(y) * size_t(w_) + size_t(x)) * 4];
    p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = c.a;
  }
  // A one-pixel line (DDA), clipped to the canvas; long lines far outside are skipped.
  void line(double x0, double y0, double x1, double y1, Rgba c) {
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1))
      return;
    const double lim = 8.0 * std::max(w_, h_);
    if (std::fabs(x0) > lim || std::fabs(x1) > lim || std::fabs(y0) > lim || std::fabs(y1) > lim)
      return;
    const double n = std::max({std::fabs(x1 - x0), std::fabs(y1 - y0), 1.0});
    for (int i = 0; i <= int(n); ++i) {
      const double t = double(i) / n;
      set(int(std::floor(x0 + (x1 - x0) * t)), int(std::floor(y0 + (y1 - y0) * t)), c);
    }
  }
  void dot(double cx, double cy, double radius, Rgba c, bool filled = true) {
    const int r = int(std::ceil(radius));
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const double d = std::sqrt(double(dx * dx + dy * dy));
        if (d <= radius && (filled || d >= radius - 1.2))
          set(int(std::floor(cx)) + dx, int(std::floor(cy)) + dy, c);
      }
    }
  }

 private:
  int w_, h_;
  std::vector<uint8_t> px_;
};

}  // namespace fxr::trace
