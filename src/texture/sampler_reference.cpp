// The sampler's scalar twin: each lane sampled on its own, the rules of sampler.h in the
// order they are listed. sample() must agree with it bit for bit (tests/texture_sampler_test).
#include <cmath>

#include "texture/sampler.h"
#include "texture/sampler_common.h"

namespace fxr::texture {

using interp::TexDim;
using interp::TexMode;
using interp::TexRequest;
using namespace detail;

namespace {

int coord_count(TexDim d) { return d == TexDim::Tex1D ? 1 : d == TexDim::Tex2D ? 2 : 3; }

// Rule 1: coordinate k of a lane (absent ones are 0.5).
float coord_of(const TexRequest& r, int k, int lane) {
  if (k >= coord_count(r.dim) || !r.coord[k]) return 0.5f;
  return r.coord[k][lane];
}

// Rule 2: the lane's derivatives of the raw coordinates.
void derivatives(const TexRequest& r, int lane, float dx[3], float dy[3]) {
  for (int k = 0; k < 3; ++k) dx[k] = dy[k] = 0.0f;
  if (r.mode == TexMode::Grad) {
    for (int k = 0; k < coord_count(r.dim); ++k) {
      dx[k] = r.gx[k] ? r.gx[k][lane] : 0.0f;
      dy[k] = r.gy[k] ? r.gy[k][lane] : 0.0f;
    }
    return;
  }
  int q = lane & ~3;
  if (q + 3 >= r.lanes) return;  // a partial quad has no neighbours
  for (int k = 0; k < coord_count(r.dim); ++k) {
    if (!r.coord[k]) continue;
    const float* c = r.coord[k] + q;
    dx[k] = (lane & 2) ? c[3] - c[2] : c[1] - c[0];
    dy[k] = (lane & 1) ? c[3] - c[1] : c[2] - c[0];
  }
}

}  // namespace

void TextureSampler::sample_reference(const TexRequest& r) const {
  for (int lane = 0; lane < r.lanes; ++lane) {
    float out[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    if (tex_ && r.mode == TexMode::Fetch) {
      // The texel fetch: texel (x, y, z) of level `extra` of face 0, zeros outside.
      const Texture& t = *tex_;
      auto level_view = [&](int level) { return view_of(t.level(0, level)); };
      const float x = r.coord[0] ? r.coord[0][lane] : 0.0f;
      const float y = r.dim != TexDim::Tex1D && r.coord[1] ? r.coord[1][lane] : 0.0f;
      const float z = r.dim == TexDim::Tex3D && r.coord[2] ? r.coord[2][lane] : 0.0f;
      fetch_texel(level_view, t.level_count(), x, y, z, r.extra ? r.extra[lane] : 0.0f, out);
    } else if (tex_) {
      const Texture& t = *tex_;
      const bool cube_req = r.dim == TexDim::Cube;
      const bool volume = r.dim == TexDim::Tex3D;
      float c[3];
      for (int k = 0; k < 3; ++k) c[k] = coord_of(r, k, lane);
      float dx[3], dy[3];
      derivatives(r, lane, dx, dy);

      // Coordinates on the storage sampled: a face (cubes) or face 0.
      int face = 0;
      float u = c[0], v = c[1], w = c[2];
      FaceCoord fc;
      Addressing a{desc_.address_u, desc_.address_v, desc_.address_w, border_};
      const MipLevel& base = t.level(0, 0);
      float dXt[3], dYt[3];
      if (cube_req) {
        fc = select_face(c[0], c[1], c[2]);
        if (t.type == TextureType::Cube) face = fc.face;
        u = fc.u;
        v = fc.v;
        w = 0.5f;
        a.u = a.v = Address::Clamp;
        cube_derivative(fc, dx, float(base.width), dXt);
        cube_derivative(fc, dy, float(base.width), dYt);
      } else {
        dXt[0] = dx[0] * float(base.width);
        dXt[1] = dx[1] * float(base.height);
        dXt[2] = dx[2] * float(base.depth);
        dYt[0] = dy[0] * float(base.width);
        dYt[1] = dy[1] * float(base.height);
        dYt[2] = dy[2] * float(base.depth);
      }

      // Rules 3-4: the LOD.
      LodInfo li;
      const bool aniso_ok = !cube_req && !volume && desc_.min_filter == Filter::Anisotropic;
      if (r.mode == TexMode::Lod) {
        li.lod = r.extra ? r.extra[lane] : 0.0f;
      } else {
        li = lod_from_derivatives(dXt, dYt, aniso_ok ? aniso_ : 1u);
        if (r.mode == TexMode::Bias && r.extra) li.lod = li.lod + r.extra[lane];
      }
      float lod = li.lod + desc_.mip_lod_bias;
      LevelChoice ch = choose_levels(lod, desc_, t.level_count());

      // Rules 5-6: filter the level(s).
      auto filter_at = [&](int level, float o[4]) {
        LevelView L = view_of(t.level(face, level));
        if (ch.aniso && li.taps > 1) {
          const int n = li.taps;
          const float* axis = li.major_is_x ? dx : dy;
          float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
          for (int i = 0; i < n; ++i) {
            float off = float(2 * i + 1 - n) / float(2 * n);
            float tp[4];
            filter_level(L, true, false, u + off * axis[0], v + off * axis[1], w, a, tp);
            for (int k = 0; k < 4; ++k) sum[k] = sum[k] + tp[k];
          }
          for (int k = 0; k < 4; ++k) o[k] = sum[k] / float(n);
          return;
        }
        filter_level(L, ch.linear, volume, u, v, w, a, o);
      };
      filter_at(ch.l0, out);
      if (ch.l1 >= 0) {
        float o1[4];
        filter_at(ch.l1, o1);
        const float f = ch.f, g = 1.0f - ch.f;
        for (int k = 0; k < 4; ++k) out[k] = out[k] * g + o1[k] * f;
      }
    }
    for (int k = 0; k < 4; ++k) r.out[k][lane] = out[k];
  }
}

}  // namespace fxr::texture
