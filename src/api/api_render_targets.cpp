// The public render-to-texture calls (fxr.h "render-to-texture"): the render targets of an
// effect and of a renderer's last scripted draw, their pixels and images.
#include <fxr/fxr.h>

#include "api/api_internal.h"
#include "host/render_targets.h"
#include "scene/image_io.h"

namespace fxr {

using api_detail::error_status;
using api_detail::make_status;

namespace {

RenderTargetInfo info_of(const host::RenderTargetTexture& t) {
  RenderTargetInfo i;
  i.name = t.param->name;
  i.depth = t.is_depth;
  i.format = t.format;
  i.width = t.width;
  i.height = t.height;
  i.mip_levels = t.is_depth ? 1 : t.mip_levels;
  return i;
}

const host::RenderTargetTexture* find_target(const Renderer& renderer, const std::string& name) {
  const host::EffectRenderTargets* targets = renderer.impl()->renderer->render_targets();
  if (!targets) return nullptr;
  for (const host::RenderTargetTexture& t : targets->all())
    if (t.param->name == name) return &t;
  return nullptr;
}

Status unknown_target(const Renderer& renderer, const std::string& name) {
  std::string names;
  for (const RenderTargetInfo& i : render_targets(renderer))
    names += (names.empty() ? "" : ", ") + i.name;
  return error_status("E6042", "no render target named '" + name + "'" +
                                   (names.empty() ? " (no scripted effect has been drawn)"
                                                  : " (there are: " + names + ")"));
}

}  // namespace

Result<std::vector<RenderTargetInfo>> render_targets(const Effect& effect, int width, int height) {
  host::EffectRenderTargets targets;
  fx::Diagnostics d;
  if (!targets.create(*effect.impl()->fx, width, height, d))
    return Result<std::vector<RenderTargetInfo>>::failure(make_status(d, effect.impl()->sm.get()));
  std::vector<RenderTargetInfo> out;
  for (const host::RenderTargetTexture& t : targets.all()) out.push_back(info_of(t));
  return Result<std::vector<RenderTargetInfo>>(std::move(out));
}

std::vector<RenderTargetInfo> render_targets(const Renderer& renderer) {
  std::vector<RenderTargetInfo> out;
  if (const host::EffectRenderTargets* targets = renderer.impl()->renderer->render_targets())
    for (const host::RenderTargetTexture& t : targets->all()) out.push_back(info_of(t));
  return out;
}

Result<std::vector<float>> render_target_pixels(const Renderer& renderer, const std::string& name) {
  const host::RenderTargetTexture* t = find_target(renderer, name);
  if (!t) return Result<std::vector<float>>::failure(unknown_target(renderer, name));
  std::vector<float> out(size_t(t->width) * size_t(t->height) * 4);
  for (int y = 0; y < t->height; ++y)
    for (int x = 0; x < t->width; ++x) {
      float* px = &out[(size_t(y) * size_t(t->width) + size_t(x)) * 4];
      if (t->is_depth) {
        px[0] = px[1] = px[2] = px[3] = t->depth.read_depth(x, y);
      } else {
        t->color.read(x, y, px);
      }
    }
  return Result<std::vector<float>>(std::move(out));
}

Status write_render_target_image(const Renderer& renderer, const std::string& name,
                                 const std::string& path, int bits) {
  const host::RenderTargetTexture* t = find_target(renderer, name);
  if (!t) return unknown_target(renderer, name);
  const bool exr = path.size() >= 4 && (path.substr(path.size() - 4) == ".exr" ||
                                        path.substr(path.size() - 4) == ".EXR");
  if (exr ? (bits != 16 && bits != 32) : (bits != 8 && bits != 16))
    return error_status("E6004", "cannot write '" + path + "' with " + std::to_string(bits) +
                                     " bits per channel (" + (exr ? "EXR: 16 or 32" : "8 or 16") +
                                     ")");
  Result<std::vector<float>> px = render_target_pixels(renderer, name);
  const size_t n = size_t(t->width) * size_t(t->height);
  std::string err;
  if (bits == 8) {
    std::vector<uint8_t> rgb(n * 3);
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        float v = px.value()[i * 4 + size_t(c)];
        v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;  // NaN -> 0
        rgb[i * 3 + size_t(c)] = uint8_t(v * 255.0f + 0.5f);
      }
    err = scene::write_image_u8(path, t->width, t->height, 3, rgb.data());
  } else {
    scene::Image img;
    img.width = t->width;
    img.height = t->height;
    img.channels = 3;
    img.pixels.resize(n * 3);
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) img.pixels[i * 3 + size_t(c)] = px.value()[i * 4 + size_t(c)];
    err = scene::write_image_float(path, img, bits);
  }
  if (!err.empty()) return error_status("E6005", err);
  return {};
}

}  // namespace fxr
