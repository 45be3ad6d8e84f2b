// Render-target textures of an effect (DXSAS 0.8 scripting, d3d9-reference.md §6.3): texture
// parameters with the semantic RENDERCOLORTARGET or RENDERDEPTHSTENCILTARGET that a Script
// renders into and samplers then read.
//
// A declaration's annotations (names compared case-insensitively):
//   Dimensions = {w, h}        the size in pixels (float2 or int2), or
//   ViewportRatio = {rx, ry}   the size as a fraction of the host's viewport: floor(r * size),
//                              at least 1 (absent both: the viewport's size);
//   Format = "A8R8G8B8"        a D3DFORMAT name, with or without D3DFMT_, any letter case;
//                              colour: A8R8G8B8, A8B8G8R8, X8R8G8B8, X8B8G8R8, L8, A16B16G16R16,
//                              G16R16, A16B16G16R16F, R16F, G16R16F, A32B32G32R32F, R32F,
//                              G32R32F (absent: A8R8G8B8); depth: D24S8, D24X8 (stored as D24S8,
//                              its stencil unused), D32F, D32F_LOCKABLE (absent: D24S8);
//   MipLevels / Levels = n     levels of the texture samplers see (absent: 1; 0: the full
//                              chain). Level 0 is the target's contents; the levels below it
//                              are rebuilt with the box filter after every write (as
//                              D3DUSAGE_AUTOGENMIPMAP does).
// Errors (E6040, at the parameter or the annotation): an unknown or wrong-kind format, a
// size that is not positive or beyond 16384, a MipLevels that is negative or not a number,
// targets that together need more than 1 GiB (counted at 16 bytes a colour pixel and 5 a
// depth pixel: an effect cannot make the renderer allocate without bound).
//
// Samplers read a colour target's contents as a texture (formats fill missing channels as
// Direct3D 9 samples them: targets.h), as they were when the draw began: a pass that samples
// the target it draws into reads the contents from before that draw (Direct3D 9 leaves it
// undefined; this way it is deterministic). Depth targets are not textures here: a sampler naming
// one has no texture (W6020 says so).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fx/effect.h"
#include "raster/targets.h"
#include "texture/texture.h"

namespace fxr::host {

// D3DFORMAT names (see above); false for a name that is no format of that kind.
bool parse_color_format(const std::string& name, raster::ColorFormat* out);
bool parse_depth_format(const std::string& name, raster::DepthFormat* out);

struct RenderTargetTexture {
  const fx::Parameter* param = nullptr;
  bool is_depth = false;
  std::string format;  // the declared format's name (canonical spelling)
  int width = 0, height = 0;
  int mip_levels = 1;          // levels of the sampled texture (full chain resolved)
  raster::RenderTarget color;  // colour targets
  raster::DepthStencil depth;  // depth targets
  // The texture samplers see (colour targets); rebuilt from `color` when `written`.
  std::shared_ptr<const texture::Texture> texture;
  bool written = true;
};

class EffectRenderTargets {
 public:
  // Every render-target parameter of `effect` for a viewport_width x viewport_height host
  // viewport; false with diagnostics (E6040) when a declaration is bad.
  bool create(const fx::Effect& effect, int viewport_width, int viewport_height,
              fx::Diagnostics& diags);
  uint64_t effect_serial() const { return serial_; }
  // The target a script names (a parameter name, case-sensitive as HLSL names are); null: none.
  RenderTargetTexture* find(const std::string& name);
  std::vector<RenderTargetTexture>& all() { return targets_; }
  const std::vector<RenderTargetTexture>& all() const { return targets_; }
  // The textures samplers read, by parameter: each colour target's current contents.
  const std::map<const fx::VarDecl*, std::shared_ptr<const texture::Texture>>& textures();

 private:
  uint64_t serial_ = 0;
  std::vector<RenderTargetTexture> targets_;
  std::map<const fx::VarDecl*, std::shared_ptr<const texture::Texture>> textures_;
};

// Whether a parameter is a render-target declaration (by semantic).
bool is_render_target_parameter(const fx::Parameter& p);

// A colour target's stored contents as a texture of `levels` levels (0: full chain).
std::shared_ptr<const texture::Texture> texture_of_target(const raster::RenderTarget& rt,
                                                          int levels, const std::string& format);

}  // namespace fxr::host
