// Fixed-function vertex lighting (Lighting = TRUE in a pass without shaders), Direct3D 9's
// equations ("Mathematics of Lighting", "Attenuation and Spotlight Factor", "Specular
// Lighting" in the D3D9 docs), evaluated per vertex in camera space:
//
//   diffuse.rgb  = Ce + Ca Ga + sum_i Atten_i Spot_i (Ca La_i + Cd Ld_i max(N.L_i, 0))
//   diffuse.a    = Cd.a
//   specular.rgb = Cs sum_i Atten_i Spot_i Ls_i (N.H_i)^P   (SpecularEnable; only where N.L > 0)
//   specular.a   = Cs.a
//   both saturated. Atten = 1 for directional lights, else 1 / (a0 + a1 d + a2 d^2) and 0
//   beyond Range; Spot = 1 inside Theta / 2, 0 outside Phi / 2, else
//   ((rho - cos(Phi/2)) / (cos(Theta/2) - cos(Phi/2)))^Falloff with rho = norm(-Ldir_cs).L.
//   H = norm(norm(-V) + L) with LocalViewer; without, the viewer is at infinity towards -z
//   (D3D's left-handed camera space looks along +z): H = norm((0, 0, -1) + L).
//
// N is the normal times the inverse transpose of World * View, normalised only with
// NormalizeNormals (D3D9 uses it as transformed otherwise); light positions and directions
// are transformed by View ("Camera Space Transformations (Direct3D 9)"). Ca, Cd, Cs, Ce come from
// the material or, with ColorVertex, from the vertex colour the *MaterialSource state names when
// the vertex has it. Where the docs are silent fxr decides: no specular where N.L <= 0 (the
// light is behind the surface), pow(0, 0) = 1 (P = 0 gives Cs Ls everywhere).
#pragma once

#include <cstdint>

#include "fx/effect.h"
#include "scene/d3dx_math.h"

namespace fxr::host {

struct FfpLight {     // D3DLIGHT9 with the effect state table's defaults
  uint32_t type = 3;  // D3DLIGHT_POINT 1, SPOT 2, DIRECTIONAL 3
  float diffuse[4] = {1, 1, 1, 0}, specular[4] = {0, 0, 0, 0}, ambient[4] = {0, 0, 0, 0};
  float position[3] = {0, 0, 0}, direction[3] = {0, 0, 1};  // world space
  float range = 0, falloff = 0, attenuation[3] = {0, 0, 0}, theta = 0, phi = 0;
  bool enable = false;
};

struct FfpMaterial {  // D3DMATERIAL9
  float diffuse[4] = {0, 0, 0, 0}, ambient[4] = {0, 0, 0, 0}, specular[4] = {0, 0, 0, 0},
        emissive[4] = {0, 0, 0, 0};
  float power = 0;
};

struct FfpLighting {
  float ambient[4] = {0, 0, 0, 0};  // D3DRS_AMBIENT (Ga)
  bool color_vertex = true, local_viewer = true, normalize_normals = false;
  uint32_t diffuse_source = 1, specular_source = 2, ambient_source = 0,
           emissive_source = 0;  // D3DMCS
  FfpMaterial material;
  FfpLight lights[8];
};

// Applies a pass's Render (Ambient, ColorVertex, LocalViewer, NormalizeNormals, *MaterialSource),
// Material and Light states; other states are left alone.
void apply_lighting_state(const fx::StateValue& sv, FfpLighting* l);

// What every vertex of a draw shares: the normal matrix (inverse transpose of World * View's
// 3x3), the world-view matrix, and the enabled lights in camera space.
struct LightingFrame {
  scene::Mat4 world_view;
  float normal_matrix[3][3] = {};
  struct Light {
    const FfpLight* light = nullptr;
    float position[3] = {0, 0, 0};  // camera space
    float to_light[3] = {0, 0, 0};  // directional and spot: norm(-direction), camera space
    float cos_half_theta = 1, cos_half_phi = 1;
  } lights[8];
  int count = 0;
};
LightingFrame prepare_lighting(const FfpLighting& l, const scene::Mat4& world,
                               const scene::Mat4& view);

// One vertex: position and normal in object space and its colours (null: absent); writes
// the lit diffuse and specular (r g b a).
struct LitVertexInput {
  const float* position = nullptr;  // x y z
  const float* normal = nullptr;    // x y z, null: (0, 0, 0)
  const float* diffuse = nullptr;   // r g b a, null: absent
  const float* specular = nullptr;
};
void light_vertex(const FfpLighting& l, const LightingFrame& frame, bool specular_enable,
                  const LitVertexInput& in, float diffuse_out[4], float specular_out[4]);

}  // namespace fxr::host
