#include "raster/targets.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "raster/formats.h"

namespace fxr::raster {

namespace {
size_t pixel_count(int w, int h) {
  return w > 0 && h > 0 ? static_cast<size_t>(w) * static_cast<size_t>(h) : 0;
}

// Fills `bytes` bytes at dst with copies of the `unit`-byte pattern already at dst: memcpy of
// the filled part onto the next, doubling, so a frame's clear runs at memcpy speed (an element
// loop here was a few per cent of a light frame).
void fill_repeating(uint8_t* dst, size_t unit, size_t bytes) {
  if (bytes < unit) return;
  size_t filled = unit;
  while (filled < bytes) {
    const size_t n = std::min(filled, bytes - filled);
    std::memcpy(dst + filled, dst, n);
    filled += n;
  }
}
}  // namespace

RenderTarget::RenderTarget(int w, int h, ColorFormat f) : width(w), height(h), format(f) {
  size_t n = pixel_count(w, h) * 4;
  // Channels the format lacks hold what Direct3D 9 reads for them (1) from the start.
  const ColorFormatInfo& info = color_format_info(f);
  if (info.bytes) {
    unorm8.assign(n, 0);
    for (size_t i = 0; i < n; ++i)
      if (!(info.channels & (1u << (i & 3))) && !(info.luminance && (i & 3) < 3)) unorm8[i] = 255;
  } else {
    floats.assign(n, 0.0f);
    for (size_t i = 0; i < n; ++i)
      if (!(info.channels & (1u << (i & 3)))) floats[i] = 1.0f;
  }
}

void RenderTarget::clear(const float rgba[4]) {
  clear_rows(rgba, 0, height);
}

void RenderTarget::clear_rows(const float rgba[4], int y0, int y1) {
  y0 = std::max(y0, 0);
  y1 = std::min(y1, height);
  if (y0 >= y1 || width <= 0) return;
  const size_t first = static_cast<size_t>(y0) * static_cast<size_t>(width);
  const size_t count = static_cast<size_t>(y1 - y0) * static_cast<size_t>(width);
  const ColorFormatInfo& info = color_format_info(format);
  float src[4];
  for (int c = 0; c < 4; ++c) src[c] = rgba[c];
  if (info.luminance) src[1] = src[2] = src[0];  // L takes the clear colour's red
  if (info.bytes) {
    uint8_t v[4];
    for (int c = 0; c < 4; ++c) {
      const bool kept = (info.channels & (1u << c)) || (info.luminance && c < 3);
      v[c] = kept ? float_to_unorm8(src[c]) : uint8_t{255};
    }
    uint8_t* dst = unorm8.data() + first * 4;
    std::memcpy(dst, v, 4);
    fill_repeating(dst, 4, count * 4);
    return;
  }
  float v[4];
  for (int c = 0; c < 4; ++c)
    v[c] = info.channels & (1u << c) ? store_float_channel(info.store, src[c]) : 1.0f;
  uint8_t* dst = reinterpret_cast<uint8_t*>(floats.data() + first * 4);
  std::memcpy(dst, v, sizeof v);
  fill_repeating(dst, sizeof v, count * sizeof v);
}

void RenderTarget::read(int x, int y, float rgba[4]) const {
  size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4;
  const bool bytes = color_format_info(format).bytes;
  for (int c = 0; c < 4; ++c) rgba[c] = bytes ? unorm8_to_float(unorm8[i + c]) : floats[i + c];
}

DepthStencil::DepthStencil(int w, int h, DepthFormat f) : width(w), height(h), format(f) {
  depth.assign(pixel_count(w, h), 0);
  stencil.assign(pixel_count(w, h), 0);
}

void DepthStencil::clear(float z, uint8_t s) {
  clear_rows(z, s, 0, height);
}

void DepthStencil::clear_rows(float z, uint8_t s, int y0, int y1) {
  y0 = std::max(y0, 0);
  y1 = std::min(y1, height);
  if (y0 >= y1 || width <= 0) return;
  const size_t first = static_cast<size_t>(y0) * static_cast<size_t>(width);
  const size_t count = static_cast<size_t>(y1 - y0) * static_cast<size_t>(width);
  depth[first] = quantize_depth(z, format);
  fill_repeating(reinterpret_cast<uint8_t*>(depth.data() + first), sizeof(uint32_t),
                 count * sizeof(uint32_t));
  std::memset(stencil.data() + first, s, count);
}

float DepthStencil::read_depth(int x, int y) const {
  return depth_to_float(depth[static_cast<size_t>(y) * static_cast<size_t>(width) +
                              static_cast<size_t>(x)],
                        format);
}

}  // namespace fxr::raster
