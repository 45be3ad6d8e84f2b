#include "host/fixed_function_lighting.h"

#include <cmath>
#include <cstring>

namespace fxr::host {

namespace {

float saturate(float f) {
  if (!(f > 0.0f)) return 0.0f;
  return f < 1.0f ? f : 1.0f;
}

float dot3(const float a[3], const float b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void normalize3(float v[3]) {
  float len = std::sqrt(dot3(v, v));
  if (len > 0.0f)
    for (int c = 0; c < 3; ++c) v[c] /= len;
}

// Row vector v (w = 1 for points, 0 for directions) times m.
void transform3(const float v[3], float w, const scene::Mat4& m, float out[3]) {
  for (int j = 0; j < 3; ++j)
    out[j] = v[0] * m.m[0][j] + v[1] * m.m[1][j] + v[2] * m.m[2][j] + w * m.m[3][j];
}

void copy4(const std::vector<float>& n, float out[4], int count) {
  for (int c = 0; c < count && c < int(n.size()); ++c) out[c] = n[size_t(c)];
}

float float_of(const fx::StateValue& sv) {
  if (!sv.numbers.empty()) return sv.numbers[0];
  float f;
  std::memcpy(&f, &sv.value, 4);
  return f;
}

// The colour a *MaterialSource picks: the vertex colour it names when present (ColorVertex).
const float* material_colour(const FfpLighting& l, uint32_t source, const float* material,
                             const LitVertexInput& in) {
  if (!l.color_vertex) return material;
  if (source == 1 && in.diffuse) return in.diffuse;
  if (source == 2 && in.specular) return in.specular;
  return material;
}

}  // namespace

void apply_lighting_state(const fx::StateValue& sv, FfpLighting* l) {
  using fx::StateClass;
  const fx::StateInfo& info = *sv.info;
  const std::vector<float>& n = sv.reference ? sv.reference->value : sv.numbers;
  if (info.cls == StateClass::Render) {
    switch (info.d3d_id) {
      case 139:
        copy4(n, l->ambient, 4);
        break;
      case 141:
        l->color_vertex = sv.value != 0;
        break;
      case 142:
        l->local_viewer = sv.value != 0;
        break;
      case 143:
        l->normalize_normals = sv.value != 0;
        break;
      case 145:
        l->diffuse_source = sv.value;
        break;
      case 146:
        l->specular_source = sv.value;
        break;
      case 147:
        l->ambient_source = sv.value;
        break;
      case 148:
        l->emissive_source = sv.value;
        break;
      default:
        break;
    }
  } else if (info.cls == StateClass::Material) {
    FfpMaterial& m = l->material;
    switch (info.d3d_id) {
      case 0:
        copy4(n, m.diffuse, 4);
        break;
      case 1:
        copy4(n, m.ambient, 4);
        break;
      case 2:
        copy4(n, m.specular, 4);
        break;
      case 3:
        copy4(n, m.emissive, 4);
        break;
      case 4:
        m.power = float_of(sv);
        break;
      default:
        break;
    }
  } else if (info.cls == StateClass::Light && sv.index >= 0 && sv.index < 8) {
    FfpLight& L = l->lights[sv.index];
    switch (info.d3d_id) {
      case 0:
        L.type = sv.value;
        break;
      case 1:
        copy4(n, L.diffuse, 4);
        break;
      case 2:
        copy4(n, L.specular, 4);
        break;
      case 3:
        copy4(n, L.ambient, 4);
        break;
      case 4:
        copy4(n, L.position, 3);
        break;
      case 5:
        copy4(n, L.direction, 3);
        break;
      case 6:
        L.range = float_of(sv);
        break;
      case 7:
        L.falloff = float_of(sv);
        break;
      case 8:
        L.attenuation[0] = float_of(sv);
        break;
      case 9:
        L.attenuation[1] = float_of(sv);
        break;
      case 10:
        L.attenuation[2] = float_of(sv);
        break;
      case 11:
        L.theta = float_of(sv);
        break;
      case 12:
        L.phi = float_of(sv);
        break;
      case 13:
        L.enable = sv.value != 0;
        break;
      default:
        break;
    }
  }
}

LightingFrame prepare_lighting(const FfpLighting& l, const scene::Mat4& world,
                               const scene::Mat4& view) {
  LightingFrame f;
  f.world_view = world * view;
  // Inverse transpose of the 3x3 (row vectors: n' = n * M^-T), from the cofactors.
  const auto& m = f.world_view.m;
  float cof[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      cof[r][c] = m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1];
    }
  float det = m[0][0] * cof[0][0] + m[0][1] * cof[0][1] + m[0][2] * cof[0][2];
  // M^-1 = cof^T / det, so M^-T = cof / det.
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) f.normal_matrix[r][c] = det != 0.0f ? cof[r][c] / det : 0.0f;
  for (int i = 0; i < 8; ++i) {
    const FfpLight& L = l.lights[i];
    if (!L.enable) continue;
    LightingFrame::Light& out = f.lights[f.count++];
    out.light = &L;
    transform3(L.position, 1.0f, view, out.position);
    float minus_dir[3] = {-L.direction[0], -L.direction[1], -L.direction[2]};
    transform3(minus_dir, 0.0f, view, out.to_light);
    normalize3(out.to_light);
    out.cos_half_theta = std::cos(L.theta * 0.5f);
    out.cos_half_phi = std::cos(L.phi * 0.5f);
  }
  return f;
}

void light_vertex(const FfpLighting& l, const LightingFrame& frame, bool specular_enable,
                  const LitVertexInput& in, float diffuse_out[4], float specular_out[4]) {
  const FfpMaterial& mat = l.material;
  const float* Cd = material_colour(l, l.diffuse_source, mat.diffuse, in);
  const float* Cs = material_colour(l, l.specular_source, mat.specular, in);
  const float* Ca = material_colour(l, l.ambient_source, mat.ambient, in);
  const float* Ce = material_colour(l, l.emissive_source, mat.emissive, in);
  float V[3], N[3] = {0, 0, 0};
  transform3(in.position, 1.0f, frame.world_view, V);
  if (in.normal) {
    for (int j = 0; j < 3; ++j)
      N[j] = in.normal[0] * frame.normal_matrix[0][j] + in.normal[1] * frame.normal_matrix[1][j] +
             in.normal[2] * frame.normal_matrix[2][j];
    if (l.normalize_normals) normalize3(N);
  }
  float ambient[3] = {l.ambient[0], l.ambient[1], l.ambient[2]};  // Ga + sum Atten Spot La
  float diffuse[3] = {0, 0, 0}, specular[3] = {0, 0, 0};
  for (int i = 0; i < frame.count; ++i) {
    const LightingFrame::Light& lf = frame.lights[i];
    const FfpLight& L = *lf.light;
    float Ldir[3];
    float atten = 1.0f, spot = 1.0f;
    if (L.type == 3) {  // directional
      for (int c = 0; c < 3; ++c) Ldir[c] = lf.to_light[c];
    } else {
      for (int c = 0; c < 3; ++c) Ldir[c] = lf.position[c] - V[c];
      float d = std::sqrt(dot3(Ldir, Ldir));
      if (d > L.range) continue;  // no effect beyond the range
      if (d > 0.0f)
        for (int c = 0; c < 3; ++c) Ldir[c] /= d;
      atten = 1.0f / (L.attenuation[0] + L.attenuation[1] * d + L.attenuation[2] * d * d);
      if (L.type == 2) {  // spot
        float rho = dot3(lf.to_light, Ldir);
        if (rho <= lf.cos_half_phi) {
          spot = 0.0f;
        } else if (rho <= lf.cos_half_theta) {
          spot =
              std::pow((rho - lf.cos_half_phi) / (lf.cos_half_theta - lf.cos_half_phi), L.falloff);
        }
      }
    }
    const float k = atten * spot;
    for (int c = 0; c < 3; ++c) ambient[c] += k * L.ambient[c];
    const float ndotl = dot3(N, Ldir);
    if (ndotl <= 0.0f) continue;
    for (int c = 0; c < 3; ++c) diffuse[c] += Cd[c] * L.diffuse[c] * ndotl * k;
    if (!specular_enable) continue;
    float H[3];
    if (l.local_viewer) {
      float to_eye[3] = {-V[0], -V[1], -V[2]};
      normalize3(to_eye);
      for (int c = 0; c < 3; ++c) H[c] = to_eye[c] + Ldir[c];
    } else {
      H[0] = Ldir[0];
      H[1] = Ldir[1];
      H[2] = Ldir[2] - 1.0f;  // the viewer at infinity, along -z (left-handed camera space)
    }
    normalize3(H);
    float ndoth = dot3(N, H);
    float p = std::pow(ndoth > 0.0f ? ndoth : 0.0f, mat.power);
    for (int c = 0; c < 3; ++c) specular[c] += L.specular[c] * p * k;
  }
  for (int c = 0; c < 3; ++c) {
    diffuse_out[c] = saturate(Ce[c] + Ca[c] * ambient[c] + diffuse[c]);
    specular_out[c] = saturate(Cs[c] * specular[c]);
  }
  diffuse_out[3] = saturate(Cd[3]);
  specular_out[3] = saturate(Cs[3]);
}

}  // namespace fxr::host
