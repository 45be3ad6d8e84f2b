// The minimal fixed-function pipeline: what a pass with neither VertexShader nor PixelShader
// draws (Direct3D 9 with no shaders bound). A pass with a vertex shader and no pixel shader
// uses the pixel stage below on the shader's COLOR0, COLOR1, TEXCOORDn and FOG outputs
// (host/renderer.cpp); a pixel shader without a vertex shader is an error (not implemented).
//
// Vertex stage: POSITION times WorldTransform[0] * ViewTransform * ProjectionTransform (row
// vectors, D3D's order). Lighting TRUE lights the vertex (host/fixed_function_lighting.h);
// Lighting FALSE passes the vertex diffuse (COLOR0, default opaque white) and specular
// (COLOR1, default 0: the defaults the D3D Mobile lighting docs list, Vcd 0xFFFFFFFF and Vcs
// 0) through, saturated as D3DCOLORs are. Vertex fog (FogTableMode NONE):
// FogVertexMode's formula of the eye-space z (or the eye distance with RangeFogEnable), or the
// specular alpha when FogVertexMode is NONE. Pre-transformed vertices (D3DFVF_XYZRHW) are
// given in screen space with RHW; they are turned into clip space (w = 1 / RHW, so the
// rasterizer's divide and viewport map them back to the same screen point) and their vertex
// fog factor is always the specular alpha (they are not transformed, so there is no eye z).
//
// Pixel stage: the texture stages up to the first with ColorOp DISABLE, CURRENT starting as
// the diffuse colour, every stage result saturated. Operations: DISABLE, SELECTARG1/2,
// MODULATE(2X/4X), ADD, ADDSIGNED(2X), SUBTRACT, ADDSMOOTH, BLENDDIFFUSEALPHA,
// BLENDFACTORALPHA, BLENDCURRENTALPHA, the four MODULATE..._ADD... colour operations,
// MULTIPLYADD and LERP (arg0 first), with the D3DTEXTUREOP formulas; arguments DIFFUSE,
// CURRENT, TFACTOR, SPECULAR, TEXTURE with the COMPLEMENT and ALPHAREPLICATE modifiers (TEMP,
// CONSTANT and the texture-alpha, bump and dot-product operations are errors). TEXTURE is the
// 2D texture `Texture[i] = <T>` binds to the stage, sampled with the pass's sampler states
// `MinFilter[i]`... (D3D9 defaults otherwise) at the coordinate set TexCoordIndex[i] (its
// low bits; generated coordinates and texture transforms are errors). A stage whose
// operation reads TEXTURE with no texture bound passes CURRENT through (fxr's reading: a
// stage with nothing to sample is skipped; so the default stage 0, MODULATE of TEXTURE and
// CURRENT, gives the diffuse colour). Then SpecularEnable adds the specular RGB, then
// fog (raster/fog.h).
#pragma once

#include <cstdint>
#include <vector>

#include "fx/effect.h"
#include "host/fixed_function_lighting.h"
#include "raster/fog.h"
#include "raster/pipeline.h"
#include "scene/d3dx_math.h"
#include "texture/sampler.h"

namespace fxr::host {

struct TextureStage {  // D3DTOP / D3DTA values, D3D9's defaults past stage 0
  uint32_t color_op = 1, color_arg0 = 1, color_arg1 = 2, color_arg2 = 1;
  uint32_t alpha_op = 1, alpha_arg0 = 1, alpha_arg1 = 2, alpha_arg2 = 1;
  uint32_t texcoord_index = 0;             // D3DTSS_TEXCOORDINDEX (the stage number by default)
  uint32_t texture_transform_flags = 0;    // D3DTSS_TEXTURETRANSFORMFLAGS (DISABLE)
  const fx::Parameter* texture = nullptr;  // Texture[i] (null: none bound)
  texture::SamplerDesc sampler;            // the pass's sampler states [i]
};

// The fixed-function device state. Like RasterState it persists from pass to pass of a
// technique. The transforms start as the host's (the draw item's world, the camera's view and
// projection: what an application would have set with SetTransform) and effect states
// override them.
struct FixedFunctionState {
  scene::Mat4 world = scene::Mat4::identity();
  scene::Mat4 view = scene::Mat4::identity();
  scene::Mat4 projection = scene::Mat4::identity();
  bool projection_set = false;  // ProjectionTransform was set by an effect state
  bool lighting = true;         // D3D9's default: vertices lit (host/fixed_function_lighting.h)
  FfpLighting light;            // lights, material and the lighting render states
  bool specular_enable = false;
  uint32_t texture_factor = 0xffffffff;  // D3DRS_TEXTUREFACTOR
  TextureStage stages[8];
  FixedFunctionState() {
    stages[0].color_op = 4;  // MODULATE
    stages[0].alpha_op = 2;  // SELECTARG1
    for (uint32_t i = 0; i < 8; ++i) stages[i].texcoord_index = i;
  }
};

// The fixed-function states of `pass` applied on top of `s`.
void apply_fixed_function_states(const fx::PassModel& pass, FixedFunctionState* s);

// Vertices as the fixed-function vertex stage reads them. Untransformed: `position` has 3
// floats per vertex (x y z). Pre-transformed: 4 (screen x, y, z, RHW). Colours have 4 floats
// per vertex (r g b a in [0, 1]) or are null (defaults: diffuse 1 1 1 1, specular 0 0 0 0).
struct FixedFunctionVertices {
  uint32_t count = 0;
  const float* position = nullptr;
  bool pretransformed = false;
  const float* diffuse = nullptr;
  const float* specular = nullptr;
  const float* normal = nullptr;   // 3 floats per vertex (lighting), null: (0, 0, 0)
  const float* texcoords[8] = {};  // TEXCOORDn, 2 floats per vertex (null: (0, 0))
};

// The samplers of the stages' textures (null: no texture on that stage). Not owned.
struct FixedFunctionSamplers {
  const interp::Sampler* stage[8] = {};
};

// Layout of the fixed-function stage's varyings: diffuse r g b a, specular r g b a, then (u, v)
// of every stage that samples a texture, then the fog varyings (raster/fog.h says how many).
inline constexpr uint32_t kFfpDiffuse = 0, kFfpSpecular = 4;
struct FixedFunctionLayout {
  uint32_t texcoord[8] = {};  // first of stage i's (u, v) when samplers.stage[i]
  uint32_t fog = 8;           // first fog varying
};
FixedFunctionLayout fixed_function_layout(const FixedFunctionSamplers& samplers);

// The per-vertex fog factor of the fixed-function vertex stage (fog.h's Vertex source): eye_z
// the eye-space z, eye_distance the eye-space length, specular_alpha the vertex's.
float fixed_function_vertex_fog(const raster::FogState& fog, bool pretransformed, float eye_z,
                                float eye_distance, float specular_alpha);

// The fixed-function vertex stage: clip-space positions and the varyings above.
raster::ShadedVertices fixed_function_vertex_stage(const FixedFunctionVertices& in,
                                                   const FixedFunctionState& s,
                                                   const raster::RasterState& state,
                                                   const raster::FogPlan& fog,
                                                   const raster::Viewport& viewport,
                                                   const FixedFunctionSamplers& samplers = {});

// Checks that the state is one this path implements; false with an E9005 error at `loc`.
bool check_fixed_function_state(const FixedFunctionState& s, fx::SourceLoc loc,
                                fx::Diagnostics& diags);

// The texture stages and the specular add over one pixel (stage arithmetic as D3D9 defines it,
// every stage result saturated): diffuse and specular in, colour out (before fog).
// `texels[i]` is stage i's sampled texture colour, or null when no texture is bound there.
void fixed_function_pixel(const FixedFunctionState& s, const float diffuse[4],
                          const float specular[4], float out[4],
                          const float* const texels[8] = nullptr);

// The fixed-function pixel stage as a pixel shader for the rasterizer, fog included.
raster::PixelShader fixed_function_pixel_stage(const FixedFunctionState& s,
                                               const raster::RasterState& state,
                                               const raster::FogPlan& fog,
                                               const FixedFunctionSamplers& samplers = {});

// The fog plan of a fixed-function draw: pixel fog from w when the projection is not affine.
raster::FogPlan fixed_function_fog_plan(const FixedFunctionState& s,
                                        const raster::RasterState& state);

// A whole fixed-function draw (triangle list) through `pipeline`. False (and E9005 in
// `diags`) when the state needs something this path does not implement.
struct FixedFunctionDraw {
  const FixedFunctionState* ffp = nullptr;
  const raster::RasterState* state = nullptr;
  FixedFunctionVertices vertices;
  FixedFunctionSamplers samplers;
  const uint32_t* indices = nullptr;  // null: non-indexed
  uint32_t index_count = 0;
  raster::Viewport viewport;
  raster::RenderTarget* target = nullptr;
  raster::DepthStencil* depth_stencil = nullptr;
};
bool draw_fixed_function(raster::Pipeline& pipeline, const FixedFunctionDraw& d, fx::SourceLoc loc,
                         fx::Diagnostics& diags, raster::DrawStats* stats);

}  // namespace fxr::host
