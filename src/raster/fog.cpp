#include "raster/fog.h"

#include <cmath>

namespace fxr::raster {

namespace {

float saturate(float f) {
  if (!(f > 0.0f)) return 0.0f;  // also NaN
  return f < 1.0f ? f : 1.0f;
}

}  // namespace

float fog_factor(FogMode mode, float d, float start, float end, float density) {
  switch (mode) {
    case FogMode::None:
      return 1.0f;
    case FogMode::Linear:
      if (end == start) return 0.0f;  // fully fogged (fog.h)
      return saturate((end - d) / (end - start));
    case FogMode::Exp:
      return saturate(std::exp(-(d * density)));
    case FogMode::Exp2: {
      float x = d * density;
      return saturate(std::exp(-(x * x)));
    }
  }
  return 1.0f;
}

bool projection_is_affine(const float m[4][4]) {
  return m[0][3] == 0.0f && m[1][3] == 0.0f && m[2][3] == 0.0f && m[3][3] == 1.0f;
}

FogPlan make_fog_plan(const FogState& state, bool shader_model_3, bool projection_affine) {
  FogPlan p;
  if (!state.enable || shader_model_3) return p;
  if (state.table_mode != FogMode::None) {
    p.source = projection_affine ? FogSource::PixelZ : FogSource::PixelW;
    p.mode = state.table_mode;
  } else {
    p.source = FogSource::Vertex;
  }
  p.start = state.start;
  p.end = state.end;
  p.density = state.density;
  for (int c = 0; c < 3; ++c) p.color[c] = float((state.color >> (16 - 8 * c)) & 0xff) / 255.0f;
  return p;
}

uint32_t append_fog_varyings(const FogPlan& plan, ShadedVertices* sv) {
  const uint32_t old_n = sv->num_varyings;
  if (plan.source != FogSource::PixelZ && plan.source != FogSource::PixelW) return old_n;
  const uint32_t add = uint32_t(plan.varyings());
  const uint32_t n = old_n + add;
  std::vector<float> v(size_t(sv->count) * n);
  for (size_t i = 0; i < sv->count; ++i) {
    for (uint32_t k = 0; k < old_n; ++k) v[i * n + k] = sv->varyings[i * old_n + k];
    const float* pos = &sv->position[i * 4];
    if (plan.source == FogSource::PixelZ) {
      v[i * n + old_n] = pos[2];
      v[i * n + old_n + 1] = pos[3];
    } else {
      v[i * n + old_n] = pos[3];
    }
  }
  sv->varyings = std::move(v);
  sv->num_varyings = n;
  return old_n;
}

void apply_fog(const FogPlan& plan, const float* const in[2], float* color, int lanes) {
  if (plan.source == FogSource::Off) return;
  for (int l = 0; l < lanes; ++l) {
    float f;
    switch (plan.source) {
      case FogSource::Vertex:
        f = saturate(in[0][l]);
        break;
      case FogSource::PixelZ:
        f = fog_factor(plan.mode, in[0][l] / in[1][l], plan.start, plan.end, plan.density);
        break;
      default:
        f = fog_factor(plan.mode, in[0][l], plan.start, plan.end, plan.density);
        break;
    }
    const float g = 1.0f - f;
    for (int c = 0; c < 3; ++c) {
      float& x = color[size_t(c) * kBatchLanes + size_t(l)];
      x = f * x + g * plan.color[c];
    }
  }
}

}  // namespace fxr::raster
