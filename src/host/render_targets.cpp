#include "host/render_targets.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "raster/formats.h"

namespace fxr::host {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string without_prefix(const std::string& name) {
  std::string u = upper(name);
  return u.rfind("D3DFMT_", 0) == 0 ? u.substr(7) : u;
}

constexpr int kMaxTargetSize = 16384;
// What all of an effect's targets may occupy together (16384 x 16384 float targets are 4 GiB
// each: a bound per target alone does not bound the allocation).
constexpr double kMaxTargetBytes = double(1u << 30);

const fx::AnnotationValue* first_annotation(const fx::Parameter& p,
                                            std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (const fx::AnnotationValue* a = p.annotation(n)) return a;
  return nullptr;
}

}  // namespace

bool parse_color_format(const std::string& name, raster::ColorFormat* out) {
  const std::string u = without_prefix(name);
  // Channel order in memory does not matter here: targets hold r g b a by meaning.
  const std::string canonical = u == "A8B8G8R8" ? "A8R8G8B8" : u == "X8B8G8R8" ? "X8R8G8B8" : u;
  for (int i = 0; i < raster::kColorFormatCount; ++i) {
    auto f = static_cast<raster::ColorFormat>(i);
    if (canonical == raster::color_format_info(f).name) {
      *out = f;
      return true;
    }
  }
  return false;
}

bool parse_depth_format(const std::string& name, raster::DepthFormat* out) {
  const std::string u = without_prefix(name);
  if (u == "D24S8" || u == "D24X8") {
    *out = raster::DepthFormat::D24S8;
    return true;
  }
  if (u == "D32F" || u == "D32F_LOCKABLE") {
    *out = raster::DepthFormat::D32F;
    return true;
  }
  return false;
}

bool is_render_target_parameter(const fx::Parameter& p) {
  const std::string s = upper(p.semantic);
  return s == "RENDERCOLORTARGET" || s == "RENDERDEPTHSTENCILTARGET";
}

std::shared_ptr<const texture::Texture> texture_of_target(const raster::RenderTarget& rt,
                                                          int levels, const std::string& format) {
  auto t = std::make_shared<texture::Texture>();
  t->type = texture::TextureType::Tex2D;
  t->format = format;
  t->srgb_readable = raster::color_format_info(rt.format).bytes;
  texture::MipLevel level;
  level.width = rt.width;
  level.height = rt.height;
  level.texels.resize(size_t(rt.width) * size_t(rt.height) * 4);
  for (int y = 0; y < rt.height; ++y)
    for (int x = 0; x < rt.width; ++x) rt.read(x, y, level.texel(x, y));
  t->faces.resize(1);
  t->faces[0].push_back(std::move(level));
  const int full = texture::full_chain_length(rt.width, rt.height, 1);
  const int want = levels <= 0 ? full : std::min(levels, full);
  if (want > 1) {
    texture::generate_mips(&t->faces[0]);
    t->faces[0].resize(size_t(want));
  }
  return t;
}

bool EffectRenderTargets::create(const fx::Effect& effect, int vw, int vh, fx::Diagnostics& diags) {
  serial_ = effect.serial();
  targets_.clear();
  textures_.clear();
  bool ok = true;
  double bytes = 0;  // of the targets so far (kMaxTargetBytes)
  for (const fx::Parameter& p : effect.parameters()) {
    if (!is_render_target_parameter(p)) continue;
    RenderTargetTexture t;
    t.param = &p;
    t.is_depth = upper(p.semantic) == "RENDERDEPTHSTENCILTARGET";
    auto bad = [&](const fx::AnnotationValue* a, const std::string& why) {
      diags.error("E6040", a ? a->loc : p.decl->loc, "render target '" + p.name + "': " + why);
      ok = false;
    };
    // Size: Dimensions, else ViewportRatio, else the viewport.
    double w = vw, h = vh;
    if (const fx::AnnotationValue* d = first_annotation(p, {"Dimensions"})) {
      if (d->numbers.size() < 2) {
        bad(d, "Dimensions needs two numbers (width, height)");
        continue;
      }
      w = d->numbers[0];
      h = d->numbers[1];
    } else if (const fx::AnnotationValue* r = first_annotation(p, {"ViewportRatio"})) {
      if (r->numbers.empty()) {
        bad(r, "ViewportRatio needs one or two numbers");
        continue;
      }
      const double rx = r->numbers[0], ry = r->numbers.size() > 1 ? r->numbers[1] : rx;
      w = std::max(1.0, std::floor(rx * vw));
      h = std::max(1.0, std::floor(ry * vh));
    } else if (const fx::AnnotationValue* aw = first_annotation(p, {"Width"})) {
      w = aw->numbers.empty() ? 0.0 : aw->numbers[0];
      const fx::AnnotationValue* ah = first_annotation(p, {"Height"});
      h = ah && !ah->numbers.empty() ? ah->numbers[0] : w;
    }
    if (!(w >= 1 && h >= 1 && w <= kMaxTargetSize && h <= kMaxTargetSize)) {
      bad(first_annotation(p, {"Dimensions", "ViewportRatio", "Width"}),
          "size " + std::to_string(w) + " x " + std::to_string(h) + " is not within 1.." +
              std::to_string(kMaxTargetSize));
      continue;
    }
    t.width = int(w);
    t.height = int(h);
    bytes += w * h * (t.is_depth ? 5.0 : 16.0);
    if (bytes > kMaxTargetBytes) {
      bad(first_annotation(p, {"Dimensions", "ViewportRatio", "Width"}),
          "the effect's render targets need more than 1 GiB together (this one is " +
              std::to_string(t.width) + " x " + std::to_string(t.height) + ")");
      return false;
    }
    const fx::AnnotationValue* fmt = first_annotation(p, {"Format"});
    const std::string fmt_name = fmt ? fmt->text : "";
    if (t.is_depth) {
      raster::DepthFormat df = raster::DepthFormat::D24S8;
      if (fmt && !parse_depth_format(fmt_name, &df)) {
        const bool shadow = without_prefix(fmt_name).find("SHADOWMAP") != std::string::npos;
        bad(fmt,
            "'" + fmt_name + "' is not a depth format this renderer has (D24S8, D24X8, D32F)" +
                (shadow
                     ? std::string(
                           "; shadow-map depth textures (sampled with a hardware depth comparison) "
                           "are not implemented")
                     : std::string()));
        continue;
      }
      t.format = df == raster::DepthFormat::D32F ? "D32F"
                 : fmt                           ? without_prefix(fmt_name)
                                                 : "D24S8";
      t.depth = raster::DepthStencil(t.width, t.height, df);
      t.depth.clear(1.0f, 0);
    } else {
      raster::ColorFormat cf = raster::ColorFormat::A8R8G8B8;
      if (fmt && !parse_color_format(fmt_name, &cf)) {
        bad(fmt, "'" + fmt_name +
                     "' is not a colour format this renderer has (A8R8G8B8, X8R8G8B8, L8, "
                     "A16B16G16R16, G16R16, "
                     "A16B16G16R16F, R16F, G16R16F, A32B32G32R32F, R32F, G32R32F)");
        continue;
      }
      t.format = raster::color_format_info(cf).name;
      t.color = raster::RenderTarget(t.width, t.height, cf);
      const fx::AnnotationValue* levels = first_annotation(p, {"MipLevels", "Levels"});
      const double level_count = levels && !levels->numbers.empty() ? levels->numbers[0] : 1.0;
      // Compared as a double: int() of a NaN or of 1e30 is undefined behaviour.
      if (!(level_count >= 0)) {
        bad(levels, "MipLevels must be 0 (the full chain) or more");
        continue;
      }
      t.mip_levels = int(std::min(level_count, 64.0));
      const int full = texture::full_chain_length(t.width, t.height, 1);
      if (t.mip_levels == 0 || t.mip_levels > full) t.mip_levels = full;
    }
    targets_.push_back(std::move(t));
  }
  return ok;
}

RenderTargetTexture* EffectRenderTargets::find(const std::string& name) {
  for (RenderTargetTexture& t : targets_)
    if (t.param->name == name) return &t;
  return nullptr;
}

const std::map<const fx::VarDecl*, std::shared_ptr<const texture::Texture>>&
EffectRenderTargets::textures() {
  for (RenderTargetTexture& t : targets_) {
    if (t.is_depth || !t.written) continue;
    t.texture = texture_of_target(t.color, t.mip_levels, t.format);
    t.written = false;
    textures_[t.param->decl] = t.texture;
  }
  return textures_;
}

}  // namespace fxr::host
