#include "host/fixed_function.h"

#include <cmath>
#include <cstring>
#include <string>

#include "fx/state_table.h"

namespace fxr::host {

using raster::FogSource;
using raster::kBatchLanes;

namespace {

// D3DTEXTUREOP and D3DTA values (d3d9-reference §2; src/fx/state_table.cpp).
enum : uint32_t {
  kTopDisable = 1,
  kTopSelectArg1 = 2,
  kTopSelectArg2 = 3,
  kTopModulate = 4,
  kTopModulate2x = 5,
  kTopModulate4x = 6,
  kTopAdd = 7,
  kTopAddSigned = 8,
  kTopAddSigned2x = 9,
  kTopSubtract = 10,
  kTopAddSmooth = 11,
  kTopBlendDiffuseAlpha = 12,
  kTopBlendFactorAlpha = 14,
  kTopBlendCurrentAlpha = 16,
  kTopModulateAlphaAddColor = 18,
  kTopModulateColorAddAlpha = 19,
  kTopModulateInvAlphaAddColor = 20,
  kTopModulateInvColorAddAlpha = 21,
  kTopMultiplyAdd = 25,
  kTopLerp = 26,
};
enum : uint32_t {
  kTaDiffuse = 0,
  kTaCurrent = 1,
  kTaTexture = 2,
  kTaTFactor = 3,
  kTaSpecular = 4,
  kTaSelectMask = 0xf,
  kTaComplement = 0x10,
  kTaAlphaReplicate = 0x20,
};

float saturate(float f) {
  if (!(f > 0.0f)) return 0.0f;
  return f < 1.0f ? f : 1.0f;
}

scene::Mat4 matrix_of(const fx::StateValue& sv) {
  const std::vector<float>& n = sv.reference ? sv.reference->value : sv.numbers;
  scene::Mat4 m = scene::Mat4::identity();
  if (n.size() < 16) return m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = n[size_t(r * 4 + c)];
  return m;
}

// The four "colour only" operations combine a colour with an alpha: not alpha operations.
bool colour_only(uint32_t op) {
  return op >= kTopModulateAlphaAddColor && op <= kTopModulateInvColorAddAlpha;
}
bool op_supported(uint32_t op, bool alpha) {
  switch (op) {
    case kTopDisable:
    case kTopSelectArg1:
    case kTopSelectArg2:
    case kTopModulate:
    case kTopModulate2x:
    case kTopModulate4x:
    case kTopAdd:
    case kTopAddSigned:
    case kTopAddSigned2x:
    case kTopSubtract:
    case kTopAddSmooth:
    case kTopBlendDiffuseAlpha:
    case kTopBlendFactorAlpha:
    case kTopBlendCurrentAlpha:
    case kTopMultiplyAdd:
    case kTopLerp:
      return true;
    default:
      return !alpha && colour_only(op);
  }
}
bool arg_supported(uint32_t a) {
  uint32_t s = a & kTaSelectMask;
  return (a & ~(kTaSelectMask | kTaComplement | kTaAlphaReplicate)) == 0 &&
         (s == kTaDiffuse || s == kTaCurrent || s == kTaTexture || s == kTaTFactor ||
          s == kTaSpecular);
}
bool reads_arg0(uint32_t op) {
  return op == kTopMultiplyAdd || op == kTopLerp;
}
bool reads_arg1(uint32_t op) {
  return op != kTopDisable && op != kTopSelectArg2;
}
bool reads_arg2(uint32_t op) {
  return op != kTopDisable && op != kTopSelectArg1;
}
bool is_texture(uint32_t a) {
  return (a & kTaSelectMask) == kTaTexture;
}
bool reads_texture(uint32_t op, uint32_t a0, uint32_t a1, uint32_t a2) {
  return (reads_arg0(op) && is_texture(a0)) || (reads_arg1(op) && is_texture(a1)) ||
         (reads_arg2(op) && is_texture(a2));
}

// The registers a stage's arguments read.
struct StageInputs {
  const float* diffuse;
  const float* specular;
  const float* tfactor;
  const float* current;
  const float* texture;  // the stage's texel, null when no texture is bound
};

// Argument `a`, all four channels (TEXTURE only when the stage has a texture:
// fixed_function_pixel).
void stage_arg(uint32_t a, const StageInputs& in, float out[4]) {
  const float* src = in.current;
  switch (a & kTaSelectMask) {
    case kTaDiffuse:
      src = in.diffuse;
      break;
    case kTaTFactor:
      src = in.tfactor;
      break;
    case kTaSpecular:
      src = in.specular;
      break;
    case kTaTexture:
      src = in.texture ? in.texture : in.current;
      break;
    default:
      break;  // CURRENT
  }
  for (int c = 0; c < 4; ++c) out[c] = (a & kTaAlphaReplicate) ? src[3] : src[c];
  if (a & kTaComplement)
    for (int c = 0; c < 4; ++c) out[c] = 1.0f - out[c];
}

// One channel c of operation `op` (D3DTEXTUREOP), saturated; a0, a1, a2 are the arguments'
// four channels (the colour-only operations read the alpha of arg1).
float stage_op(uint32_t op, const float a0[4], const float a1[4], const float a2[4],
               const StageInputs& in, int c) {
  auto blend = [&](float alpha) { return a1[c] * alpha + a2[c] * (1.0f - alpha); };
  switch (op) {
    case kTopSelectArg1:
      return saturate(a1[c]);
    case kTopSelectArg2:
      return saturate(a2[c]);
    case kTopModulate:
      return saturate(a1[c] * a2[c]);
    case kTopModulate2x:
      return saturate(a1[c] * a2[c] * 2.0f);
    case kTopModulate4x:
      return saturate(a1[c] * a2[c] * 4.0f);
    case kTopAdd:
      return saturate(a1[c] + a2[c]);
    case kTopAddSigned:
      return saturate(a1[c] + a2[c] - 0.5f);
    case kTopAddSigned2x:
      return saturate((a1[c] + a2[c] - 0.5f) * 2.0f);
    case kTopSubtract:
      return saturate(a1[c] - a2[c]);
    case kTopAddSmooth:
      return saturate(a1[c] + a2[c] - a1[c] * a2[c]);
    case kTopBlendDiffuseAlpha:
      return saturate(blend(in.diffuse[3]));
    case kTopBlendFactorAlpha:
      return saturate(blend(in.tfactor[3]));
    case kTopBlendCurrentAlpha:
      return saturate(blend(in.current[3]));
    case kTopModulateAlphaAddColor:
      return saturate(a1[c] + a1[3] * a2[c]);
    case kTopModulateColorAddAlpha:
      return saturate(a1[c] * a2[c] + a1[3]);
    case kTopModulateInvAlphaAddColor:
      return saturate((1.0f - a1[3]) * a2[c] + a1[c]);
    case kTopModulateInvColorAddAlpha:
      return saturate((1.0f - a1[c]) * a2[c] + a1[3]);
    case kTopMultiplyAdd:
      return saturate(a0[c] + a1[c] * a2[c]);
    case kTopLerp:
      return saturate(a0[c] * a1[c] + (1.0f - a0[c]) * a2[c]);
    default:
      return in.current[c];  // DISABLE
  }
}

}  // namespace

void apply_fixed_function_states(const fx::PassModel& pass, FixedFunctionState* s) {
  using fx::StateClass;
  for (const fx::StateValue& sv : pass.states) {
    const fx::StateInfo& info = *sv.info;
    apply_lighting_state(sv, &s->light);
    if (info.cls == StateClass::Render) {
      if (info.d3d_id == 137) s->lighting = sv.value != 0;
      if (info.d3d_id == 29) s->specular_enable = sv.value != 0;
      if (info.d3d_id == 60) s->texture_factor = sv.value;
    } else if (info.cls == StateClass::Transform) {
      if (info.d3d_id == 256 && sv.index == 0) s->world = matrix_of(sv);
      if (info.d3d_id == 2) s->view = matrix_of(sv);
      if (info.d3d_id == 3) {
        s->projection = matrix_of(sv);
        s->projection_set = true;
      }
    } else if (info.cls == StateClass::TextureStage && sv.index >= 0 && sv.index < 8) {
      TextureStage& t = s->stages[sv.index];
      switch (info.d3d_id) {
        case 1:
          t.color_op = sv.value;
          break;
        case 2:
          t.color_arg1 = sv.value;
          break;
        case 3:
          t.color_arg2 = sv.value;
          break;
        case 4:
          t.alpha_op = sv.value;
          break;
        case 5:
          t.alpha_arg1 = sv.value;
          break;
        case 6:
          t.alpha_arg2 = sv.value;
          break;
        case 26:
          t.color_arg0 = sv.value;
          break;
        case 27:
          t.alpha_arg0 = sv.value;
          break;
        case 11:
          t.texcoord_index = sv.value;
          break;
        case 24:
          t.texture_transform_flags = sv.value;
          break;
        default:
          break;  // the other stage states do not affect stage 0's arithmetic here
      }
    } else if (info.cls == StateClass::Other && std::string(info.name) == "Texture" &&
               sv.index >= 0 && sv.index < 8) {
      s->stages[sv.index].texture = sv.reference;
    } else if (info.cls == StateClass::Sampler && sv.index >= 0 && sv.index < 8) {
      texture::SamplerDesc& d = s->stages[sv.index].sampler;
      const uint32_t u = sv.value;
      switch (info.d3d_id) {  // D3DSAMPLERSTATETYPE, as texture/effect_textures.cpp reads them
        case 1:
          d.address_u = texture::address_from_d3d(u);
          break;
        case 2:
          d.address_v = texture::address_from_d3d(u);
          break;
        case 3:
          d.address_w = texture::address_from_d3d(u);
          break;
        case 4:
          d.border_color = u;
          break;
        case 5:
          d.mag_filter = texture::filter_from_d3d(u);
          break;
        case 6:
          d.min_filter = texture::filter_from_d3d(u);
          break;
        case 7:
          d.mip_filter = texture::filter_from_d3d(u);
          break;
        case 8:
          std::memcpy(&d.mip_lod_bias, &u, 4);
          break;
        case 9:
          d.max_mip_level = u;
          break;
        case 10:
          d.max_anisotropy = u;
          break;
        case 11:
          d.srgb_texture = u != 0;
          break;
        default:
          break;
      }
    }
  }
}

bool check_fixed_function_state(const FixedFunctionState& s, fx::SourceLoc loc,
                                fx::Diagnostics& diags) {
  auto fail = [&](const std::string& what) {
    diags.error("E9005", loc, what);
    return false;
  };
  // Stages run up to the first with ColorOp DISABLE (D3D9: it disables the stages after it).
  for (int i = 0; i < 8 && s.stages[i].color_op != kTopDisable; ++i) {
    const TextureStage& t = s.stages[i];
    const std::string stage = " on stage " + std::to_string(i) + " is not implemented";
    if (!op_supported(t.color_op, false))
      return fail("fixed-function texture operation " + std::to_string(t.color_op) + stage);
    if (!op_supported(t.alpha_op, true))
      return fail("fixed-function texture alpha operation " + std::to_string(t.alpha_op) + stage);
    for (uint32_t a :
         {t.color_arg0, t.color_arg1, t.color_arg2, t.alpha_arg0, t.alpha_arg1, t.alpha_arg2})
      if (!arg_supported(a))
        return fail("fixed-function texture argument " + std::to_string(a) + stage);
    if (!t.texture) continue;
    if (t.texcoord_index > 7)
      return fail("fixed-function texture coordinate generation (TexCoordIndex " +
                  std::to_string(t.texcoord_index) + ")" + stage);
    if (t.texture_transform_flags != 0)
      return fail("fixed-function texture transforms (TextureTransformFlags)" + stage);
    if (t.sampler.srgb_texture) return fail("SRGBTexture in a fixed-function sampler" + stage);
  }
  return true;
}

FixedFunctionLayout fixed_function_layout(const FixedFunctionSamplers& samplers) {
  FixedFunctionLayout l;
  for (int i = 0; i < 8; ++i)
    if (samplers.stage[i]) {
      l.texcoord[i] = l.fog;
      l.fog += 2;
    }
  return l;
}

void fixed_function_pixel(const FixedFunctionState& s, const float diffuse[4],
                          const float specular[4], float out[4], const float* const texels[8]) {
  float tfactor[4];
  for (int c = 0; c < 3; ++c)
    tfactor[c] = float((s.texture_factor >> (16 - 8 * c)) & 0xff) / 255.0f;
  tfactor[3] = float(s.texture_factor >> 24) / 255.0f;
  float current[4] = {diffuse[0], diffuse[1], diffuse[2], diffuse[3]};  // CURRENT at stage 0
  for (int i = 0; i < 8 && s.stages[i].color_op != kTopDisable; ++i) {
    const TextureStage& t = s.stages[i];
    const float* texel = texels ? texels[i] : nullptr;
    const StageInputs in{diffuse, specular, tfactor, current, texel};
    float result[4] = {current[0], current[1], current[2], current[3]};
    float a0[4], a1[4], a2[4];
    // An operation reading the (unbound) texture passes CURRENT through (fixed_function.h).
    if (texel || !reads_texture(t.color_op, t.color_arg0, t.color_arg1, t.color_arg2)) {
      stage_arg(t.color_arg0, in, a0);
      stage_arg(t.color_arg1, in, a1);
      stage_arg(t.color_arg2, in, a2);
      for (int c = 0; c < 3; ++c) result[c] = stage_op(t.color_op, a0, a1, a2, in, c);
    }
    if (t.alpha_op != kTopDisable &&
        (texel || !reads_texture(t.alpha_op, t.alpha_arg0, t.alpha_arg1, t.alpha_arg2))) {
      stage_arg(t.alpha_arg0, in, a0);
      stage_arg(t.alpha_arg1, in, a1);
      stage_arg(t.alpha_arg2, in, a2);
      result[3] = stage_op(t.alpha_op, a0, a1, a2, in, 3);
    }
    for (int c = 0; c < 4; ++c) current[c] = result[c];
  }
  for (int c = 0; c < 4; ++c) out[c] = current[c];
  if (s.specular_enable)
    for (int c = 0; c < 3; ++c) out[c] = saturate(out[c] + specular[c]);
}

float fixed_function_vertex_fog(const raster::FogState& fog, bool pretransformed, float eye_z,
                                float eye_distance, float specular_alpha) {
  if (pretransformed || fog.vertex_mode == raster::FogMode::None) return saturate(specular_alpha);
  float d = fog.range ? eye_distance : eye_z;
  return raster::fog_factor(fog.vertex_mode, d, fog.start, fog.end, fog.density);
}

raster::FogPlan fixed_function_fog_plan(const FixedFunctionState& s,
                                        const raster::RasterState& state) {
  return raster::make_fog_plan(state.fog, false, raster::projection_is_affine(s.projection.m));
}

raster::ShadedVertices fixed_function_vertex_stage(const FixedFunctionVertices& in,
                                                   const FixedFunctionState& s,
                                                   const raster::RasterState& state,
                                                   const raster::FogPlan& fog,
                                                   const raster::Viewport& viewport,
                                                   const FixedFunctionSamplers& samplers) {
  const FixedFunctionLayout layout = fixed_function_layout(samplers);
  raster::ShadedVertices sv;
  sv.count = in.count;
  const bool vertex_fog = fog.source == FogSource::Vertex;
  sv.num_varyings = layout.fog + (vertex_fog ? 1u : 0u);
  sv.position.assign(size_t(in.count) * 4, 0.0f);
  sv.varyings.assign(size_t(in.count) * sv.num_varyings, 0.0f);
  const scene::Mat4 world_view = s.world * s.view;
  const bool lit = s.lighting && !in.pretransformed;  // XYZRHW vertices are lit already
  LightingFrame frame;
  if (lit) frame = prepare_lighting(s.light, s.world, s.view);
  for (size_t v = 0; v < in.count; ++v) {
    float* pos = &sv.position[v * 4];
    float* out = &sv.varyings[v * sv.num_varyings];
    float eye_z = 0.0f, eye_distance = 0.0f;
    if (in.pretransformed) {
      // Screen (x, y, z, RHW) back to clip space: the rasterizer divides by w = 1 / RHW and
      // maps xs = X + (ndc.x + 1) W / 2, ys = Y + (1 - ndc.y) H / 2 (d3d9-cases conventions).
      const float* p = &in.position[v * 4];
      float w = 1.0f / p[3];
      float ndc_x = (p[0] - float(viewport.x)) * 2.0f / float(viewport.width) - 1.0f;
      float ndc_y = 1.0f - (p[1] - float(viewport.y)) * 2.0f / float(viewport.height);
      pos[0] = ndc_x * w;
      pos[1] = ndc_y * w;
      pos[2] = p[2] * w;
      pos[3] = w;
    } else {
      const float* p = &in.position[v * 3];
      scene::Vec4 eye = scene::transform(scene::Vec4{p[0], p[1], p[2], 1.0f}, world_view);
      scene::Vec4 clip = scene::transform(eye, s.projection);
      pos[0] = clip.x;
      pos[1] = clip.y;
      pos[2] = clip.z;
      pos[3] = clip.w;
      eye_z = eye.z;
      eye_distance = std::sqrt(eye.x * eye.x + eye.y * eye.y + eye.z * eye.z);
    }
    float diffuse[4], specular[4];
    for (int c = 0; c < 4; ++c) {
      diffuse[c] = in.diffuse ? saturate(in.diffuse[v * 4 + size_t(c)]) : 1.0f;
      specular[c] = in.specular ? saturate(in.specular[v * 4 + size_t(c)]) : 0.0f;
    }
    const float vertex_specular_alpha = specular[3];  // the fog factor of FogVertexMode NONE
    if (lit) {
      LitVertexInput li;
      li.position = &in.position[v * 3];
      li.normal = in.normal ? &in.normal[v * 3] : nullptr;
      li.diffuse = in.diffuse ? diffuse : nullptr;
      li.specular = in.specular ? specular : nullptr;
      float lit_diffuse[4], lit_specular[4];
      light_vertex(s.light, frame, s.specular_enable, li, lit_diffuse, lit_specular);
      for (int c = 0; c < 4; ++c) {
        diffuse[c] = lit_diffuse[c];
        specular[c] = lit_specular[c];
      }
    }
    for (int c = 0; c < 4; ++c) {
      out[kFfpDiffuse + uint32_t(c)] = diffuse[c];
      out[kFfpSpecular + uint32_t(c)] = specular[c];
    }
    for (int i = 0; i < 8; ++i) {
      if (!samplers.stage[i]) continue;
      const float* uv = in.texcoords[s.stages[i].texcoord_index & 7];
      out[layout.texcoord[i]] = uv ? uv[v * 2] : 0.0f;
      out[layout.texcoord[i] + 1] = uv ? uv[v * 2 + 1] : 0.0f;
    }
    if (vertex_fog)
      out[layout.fog] = fixed_function_vertex_fog(state.fog, in.pretransformed, eye_z, eye_distance,
                                                  vertex_specular_alpha);
  }
  raster::append_fog_varyings(fog, &sv);  // pixel fog: clip z and w (or w) after the rest
  return sv;
}

raster::PixelShader fixed_function_pixel_stage(const FixedFunctionState& s,
                                               const raster::RasterState& state,
                                               const raster::FogPlan& fog,
                                               const FixedFunctionSamplers& samplers) {
  const FixedFunctionLayout layout = fixed_function_layout(samplers);
  raster::PixelShader ps;
  const bool flat = state.shade_mode == raster::ShadeMode::Flat;  // colours only
  for (uint32_t i = 0; i < kFfpSpecular + 4; ++i) {
    raster::PixelInput in;
    in.source = flat ? raster::InputSource::Flat : raster::InputSource::Varying;
    in.varying = uint16_t(i);
    ps.inputs.push_back(in);
  }
  for (uint32_t i = kFfpSpecular + 4; i < layout.fog + uint32_t(fog.varyings()); ++i) {
    raster::PixelInput in;  // texture coordinates and fog: interpolated, also when FLAT
    in.varying = uint16_t(i);
    ps.inputs.push_back(in);
  }
  ps.num_targets = 1;
  ps.run = [s, fog, samplers, layout](raster::PixelBatch& b, unsigned) {
    const int lanes = b.num_quads * 4;
    // Each textured stage samples the whole batch at once (implicit LOD from the quads).
    alignas(64) float texels[8][4][kBatchLanes];
    for (int i = 0; i < 8; ++i) {
      if (!samplers.stage[i]) continue;
      interp::TexRequest req;
      req.dim = interp::TexDim::Tex2D;
      req.mode = interp::TexMode::Implicit;
      req.lanes = lanes;
      req.coord[0] = b.inputs + size_t(layout.texcoord[i]) * kBatchLanes;
      req.coord[1] = b.inputs + size_t(layout.texcoord[i] + 1) * kBatchLanes;
      for (int c = 0; c < 4; ++c) req.out[c] = texels[i][c];
      samplers.stage[i]->sample(req);
    }
    for (int l = 0; l < lanes; ++l) {
      float diffuse[4], specular[4], out[4], texel[8][4];
      const float* texel_of[8] = {};
      for (int c = 0; c < 4; ++c) {
        // Saturated: vertex shader COLOR outputs reach the fixed-function stage clamped, as
        // they reach pixel shaders below 3_0 (fixed-function vertex colours already are).
        diffuse[c] =
            saturate(b.inputs[size_t(kFfpDiffuse + uint32_t(c)) * kBatchLanes + size_t(l)]);
        specular[c] =
            saturate(b.inputs[size_t(kFfpSpecular + uint32_t(c)) * kBatchLanes + size_t(l)]);
      }
      for (int i = 0; i < 8; ++i) {
        if (!samplers.stage[i]) continue;
        for (int c = 0; c < 4; ++c) texel[i][c] = texels[i][c][l];
        texel_of[i] = texel[i];
      }
      fixed_function_pixel(s, diffuse, specular, out, texel_of);
      for (int c = 0; c < 4; ++c) b.color[size_t(c) * kBatchLanes + size_t(l)] = out[c];
    }
    if (fog.source == FogSource::Off) return;
    const float* fog_in[2] = {
        b.inputs + size_t(layout.fog) * kBatchLanes,
        fog.varyings() > 1 ? b.inputs + size_t(layout.fog + 1) * kBatchLanes : nullptr};
    raster::apply_fog(fog, fog_in, b.color, lanes);
  };
  return ps;
}

bool draw_fixed_function(raster::Pipeline& pipeline, const FixedFunctionDraw& d, fx::SourceLoc loc,
                         fx::Diagnostics& diags, raster::DrawStats* stats) {
  if (!check_fixed_function_state(*d.ffp, loc, diags)) return false;
  const raster::FogPlan fog = fixed_function_fog_plan(*d.ffp, *d.state);
  raster::ShadedVertices sv =
      fixed_function_vertex_stage(d.vertices, *d.ffp, *d.state, fog, d.viewport, d.samplers);
  raster::PixelShader ps = fixed_function_pixel_stage(*d.ffp, *d.state, fog, d.samplers);
  raster::DrawCall dc;
  dc.state = d.state;
  dc.viewport = d.viewport;
  dc.topology = raster::Topology::TriangleList;
  dc.indices = d.indices;
  dc.index_count = d.index_count;
  dc.vertices = &sv;
  dc.pixel_shader = &ps;
  dc.target = d.target;
  dc.depth_stencil = d.depth_stencil;
  raster::DrawStats ds = pipeline.draw(dc);
  if (stats) *stats = ds;
  return true;
}

}  // namespace fxr::host
