// The textures of an effect and the samplers that read them.
//
// Where a texture parameter's texels come from, first match wins:
//   1. `--texture NAME=FILE` (NAME = the texture parameter, or a sampler whose Texture state
//      names it): FILE as given, wherever it is.
//   2. The annotation `string ResourceName` (DXSAS 0.8), `SasResourceAddress` (DXSAS 1.0) or
//      `Name` (EffectEdit), a path relative to the .fx file's folder; backslashes are folder
//      separators and a name that differs only in letter case is found (Windows-authored
//      effects). The resolved file must lie inside that folder (symbolic links resolved):
//      textures are never read from anywhere else.
//   3. The annotation `string Function` (D3DXFillTextureTX / EffectEdit): an HLSL function of
//      the effect evaluated per texel of every level, `float4 F(float2 uv : POSITION,
//      float2 texel : PSIZE) : COLOR` (2D: uv the texel centre; cube: POSITION is the float3
//      direction of the texel centre, major component +-1, PSIZE (2/size) per component;
//      volume: float3 texel centre). Size from `Dimensions` (1 to 3 numbers) or
//      `Width`/`Height`/`Depth` (default 256, volumes 32), levels from `MipLevels`/`Levels`
//      (0 or absent: the full chain). Values are stored as A8R8G8B8 (clamped, rounded to
//      8 bits) unless `Format` names a float format (a name ending in F).
//   4. Nothing: the parameter has no texture and its samplers return (0, 0, 0, 1); a warning
//      (W6020) says so when a pass samples it.
// The texture type comes from the parameter type (texture2D / texture3D / textureCUBE) or the
// `ResourceType` / `TextureType` annotation ("2D", "3D", "Volume", "Cube"); a file of another
// type is an error (E6022). Sampler states come from the sampler's `sampler_state { }` with
// the state table (values naming parameters take their current values).
//
// Errors name the parameter and the path: E6020 the file is missing or unreadable, E6021 it
// lies outside the allowed folder, E6022 the type does not match, E6023 a --texture NAME
// matches no texture parameter or sampler, E6024 a fill function fails to compile or run.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fx/effect.h"
#include "texture/sampler.h"
#include "texture/texture.h"

namespace fxr::texture {

struct TextureOverride {
  std::string name, path;
};
// "NAME=FILE"; false when there is no '=' or either side is empty.
bool parse_texture_override(const std::string& arg, TextureOverride* out);

// A sampler variable's states and the texture parameter its Texture state names.
struct ResolvedSampler {
  SamplerDesc desc;
  const fx::Parameter* texture = nullptr;
};
ResolvedSampler resolve_sampler(const fx::Effect& effect, const fx::VarDecl* sampler);

// The sampler objects of one compiled shader: table[i] serves texture slot i (null: unbound).
struct BoundSamplers {
  std::vector<std::unique_ptr<TextureSampler>> owned;
  std::vector<const interp::Sampler*> table;
  const interp::Sampler* const* data() const { return table.empty() ? nullptr : table.data(); }
};

class EffectTextures {
 public:
  // Reads every texture parameter's texels (see above). `effect_path` is the .fx file (its
  // folder is the one allowed root); empty for an effect loaded from memory (then only
  // overrides and fill functions). Returns null when an error was reported.
  static std::shared_ptr<EffectTextures> load(const fx::Effect& effect, const std::string& effect_path,
                                              const std::vector<TextureOverride>& overrides,
                                              fx::Diagnostics& diags);
  // E6023 for every override NAME that is no texture parameter or sampler of the effect.
  static bool check_overrides(const fx::Effect& effect, const std::vector<TextureOverride>& overrides,
                              fx::Diagnostics& diags);

  // The texture of a texture parameter (null: none).
  std::shared_ptr<const Texture> texture(const fx::Parameter* p) const;
  void set(const fx::Parameter* p, std::shared_ptr<const Texture> t);
  // Where the texels of a parameter came from ("file", "function", "" if none).
  std::string source(const fx::Parameter* p) const;

  // Textures written by rendering (render targets), by texture parameter; they take the
  // place of the parameter's own texture.
  using Written = std::map<const fx::VarDecl*, std::shared_ptr<const Texture>>;
  // Builds the samplers of a compiled shader with the states' current values. Warns once per
  // texture parameter that has no texture (W6020).
  void bind(const fx::Effect& effect, const fx::LoweredShader& shader, BoundSamplers* out,
            fx::Diagnostics* warnings = nullptr, const Written* written = nullptr) const;

 private:
  struct Entry {
    std::shared_ptr<const Texture> tex;
    std::string source;
  };
  std::map<const fx::VarDecl*, Entry> by_decl_;
  mutable std::mutex mu_;
  mutable std::map<const Texture*, std::shared_ptr<const Texture>> srgb_;  // decoded copies
  mutable std::vector<const fx::VarDecl*> warned_;
};

// Evaluates a fill function (rule 3 above) into `out`; false with diagnostics on failure.
bool fill_from_function(const fx::Effect& effect, const fx::Parameter& param, const std::string& function,
                        TextureType type, Texture* out, fx::Diagnostics& diags);

}  // namespace fxr::texture
