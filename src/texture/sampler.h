// The texture sampler: Direct3D 9 sampler states over a Texture, serving the interpreter's
// texture instructions (interp::Sampler).
//
// The rules, in the order they apply (../shared/spec/RULES.md "Textures", d3d9-reference.md
// §2.4 and §4; choices where D3D9 is silent are marked [choice]):
// 1. Coordinates. tex1D samples v = 0.5 [choice: the centre of a 1-texel-high texture; its
//    dv/dx = dv/dy = 0]. Cube coordinates select a face (below). A NaN texel coordinate is
//    taken as 0 [choice], and texel coordinates are clamped to +-2^60 before the integer part
//    is taken, so every finite or infinite input gives a defined texel.
// 2. Derivatives. Implicit and Bias: fine differences in the 2x2 quad (lanes 4q..4q+3 are TL,
//    TR, BL, BR; each row its own ddx, each column its own ddy — the interpreter's dsx/dsy).
//    Grad: the given ddx/ddy. Scaled by the level-0 size (width, height, depth).
//    Cube maps: the direction's derivatives are projected onto the lane's major face,
//    d(sc/ma) = (dsc ma - sc dma) / ma^2, times 0.5 face size (FS11 §7.18.11).
// 3. LOD. Isotropic: lod = 0.5 log2(max(|dX|^2, |dY|^2)) (the larger derivative length in
//    texels). Anisotropic (MinFilter ANISOTROPIC, MaxAnisotropy > 1, 1D/2D only: volumes and
//    cubes filter isotropically [choice, FS11 §7.18.13]): n = the smallest integer >= the
//    axis ratio |major| / |minor|, at most MaxAnisotropy; lod = log2(|major| / n).
//    Bias mode adds the coordinate's w; Lod mode takes lod = w. Then lod += MipMapLodBias.
// 4. Magnification or minification (the D3D9 reference device, texldl page): lod <= 0 (or
//    NaN) uses MagFilter at level MaxMipLevel; else MinFilter with lod = max(lod, MaxMipLevel).
// 5. Mip levels. MipFilter NONE: level 0 only, MaxMipLevel ignored [choice, as Wine; the
//    ambiguity register's item 13]. POINT: level floor(lod + 0.5). LINEAR (and any other
//    value): levels floor(lod) and floor(lod) + 1 blended by frac(lod) as
//    c0 * (1 - f) + c1 * f. Levels are clamped to the chain.
// 6. Filters on a level. POINT: texel floor(u N). LINEAR: s = u N - 0.5, texels floor(s) and
//    floor(s) + 1 weighted 1 - frac(s), frac(s), combined as (t00 (1-a) + t10 a)(1-b) +
//    (t01 (1-a) + t11 a) b (and the same again in w for volumes). ANISOTROPIC: n LINEAR taps
//    at the coordinate + ((2i + 1 - n) / 2n) * d(major axis), i = 0..n-1, summed in order and
//    divided by n. As MagFilter, ANISOTROPIC is LINEAR. NONE as Min/MagFilter is POINT, and
//    PYRAMIDALQUAD / GAUSSIANQUAD / CONVOLUTIONMONO are LINEAR [choice]. Weights are used in
//    full float precision (hardware quantises them to >= 8 bits; this is the ideal).
// 7. Addressing, per texel index t of N (FS11 §7.18.9): WRAP t mod N; MIRROR reflect with
//    period 2N; CLAMP clamp to [0, N-1]; MIRRORONCE t < 0 -> -t - 1, then clamp; BORDER the
//    BorderColor (D3DCOLOR, each channel / 255, not sRGB-decoded) when any index is outside.
//    Cube faces always clamp to the face (no filtering across faces, RULES.md).
// 8. Cube faces: the component of largest magnitude, ties Z then Y then X; its sign picks +/-
//    (>= 0 is +, so -0 is +). Face coordinates (sc, tc) per §4.3; u = 0.5 (sc / ma) + 0.5,
//    v = 0.5 (tc / ma) + 0.5. The zero vector samples the centre of +Z [choice].
// 9. SRGBTexture: RGB of sRGB-readable formats (UNORM of <= 8 bits per channel, DXT) is
//    decoded with the exact curve before filtering; alpha never; ignored for 16-bit and float
//    formats [choice: D3D9 hardware does not report SRGBREAD for them].
// 10. Type mismatch (D3D9's debug runtime rejects it; results are defined, not D3D9's):
//    tex2D on a cube map samples face +X; texCUBE on a 2D texture samples it on every face;
//    tex3D on a 2D texture has depth 1; tex1D/tex2D on a volume sample w = 0.5.
// Results are bit-identical between sample() (stages over lanes) and sample_reference() (one
// lane at a time), whatever lanes the coordinates arrive in.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "interp/sampler.h"
#include "texture/texture.h"

namespace fxr::texture {

// D3DTEXTUREFILTERTYPE and D3DTEXTUREADDRESS values.
enum class Filter : uint8_t { None = 0, Point = 1, Linear = 2, Anisotropic = 3 };
enum class Address : uint8_t { Wrap = 1, Mirror = 2, Clamp = 3, Border = 4, MirrorOnce = 5 };

// The sampler states of d3d9-reference.md §2.4, with their device defaults.
struct SamplerDesc {
  Address address_u = Address::Wrap, address_v = Address::Wrap, address_w = Address::Wrap;
  uint32_t border_color = 0;  // D3DCOLOR 0xAARRGGBB
  Filter mag_filter = Filter::Point, min_filter = Filter::Point, mip_filter = Filter::None;
  float mip_lod_bias = 0.0f;
  uint32_t max_mip_level = 0;   // index of the most detailed level allowed
  uint32_t max_anisotropy = 1;  // 1..16 (values outside are clamped)
  bool srgb_texture = false;
};
// A D3DTEXTUREFILTERTYPE value as the sampler uses it (NONE/POINT/LINEAR/ANISOTROPIC kept,
// the quad and convolution filters as LINEAR, unknown values as POINT).
Filter filter_from_d3d(uint32_t v);
Address address_from_d3d(uint32_t v);  // unknown values: WRAP

class TextureSampler final : public interp::Sampler {
 public:
  // `tex` may be sRGB-decoded already (then SRGBTexture costs nothing here); a null texture
  // samples (0, 0, 0, 1) like an unbound sampler.
  TextureSampler(std::shared_ptr<const Texture> tex, const SamplerDesc& desc);
  void sample(const interp::TexRequest& req) const override;
  // The scalar twin: every lane on its own, written for reading, not for speed.
  void sample_reference(const interp::TexRequest& req) const;
  const SamplerDesc& desc() const { return desc_; }
  const Texture* texture() const { return tex_.get(); }

  // The LOD the sampler would use for one lane given texel-space derivatives (rules 3-4
  // before clamping; for tests): lod of the larger length and the anisotropic tap count.
  static float isotropic_lod(const float dx[3], const float dy[3]);

 private:
  void fetch(const interp::TexRequest& req) const;  // TexMode::Fetch (Load)

  std::shared_ptr<const Texture> tex_;
  struct View {  // a level as the staged sampler reads it (sampler_common.h's LevelView)
    const float* texels;
    int w, h, d;
    float fw, fh, fd;
  };
  std::vector<View> views_;  // [face * levels + level]
  SamplerDesc desc_;
  float border_[4];
  unsigned aniso_;
};

}  // namespace fxr::texture
