// The sampler over a batch of lanes, in stages: (1) coordinates and cube faces for every
// lane, (2) quad derivatives and LODs for every lane, (3) level choice and filtering per lane.
// Stages 1-2 are plain loops over structure-of-arrays data; stage 3 gathers texels. Each
// stage uses the per-tap arithmetic of sampler_common.h, as sample_reference() does.
#include "texture/sampler.h"

#include <algorithm>

#include "interp/machine.h"
#include "texture/sampler_common.h"

namespace fxr::texture {

using interp::TexDim;
using interp::TexMode;
using interp::TexRequest;
using namespace detail;

Filter filter_from_d3d(uint32_t v) {
  switch (v) {
    case 0: return Filter::None;
    case 1: return Filter::Point;
    case 2: return Filter::Linear;
    case 3: return Filter::Anisotropic;
    case 6: case 7: case 8: return Filter::Linear;  // PYRAMIDALQUAD, GAUSSIANQUAD, CONVOLUTIONMONO
    default: return Filter::Point;
  }
}

Address address_from_d3d(uint32_t v) {
  if (v >= 1 && v <= 5) return Address(v);
  return Address::Wrap;
}

TextureSampler::TextureSampler(std::shared_ptr<const Texture> tex, const SamplerDesc& desc)
    : tex_(std::move(tex)), desc_(desc) {
  if (desc_.srgb_texture) tex_ = decode_srgb(tex_);
  if (tex_ && (tex_->faces.empty() || tex_->level_count() == 0)) tex_.reset();
  if (tex_)
    for (const auto& face : tex_->faces)
      for (const MipLevel& l : face) {
        LevelView v = view_of(l);
        views_.push_back(View{v.texels, v.w, v.h, v.d, v.fw, v.fh, v.fd});
      }
  border_rgba(desc_.border_color, border_);
  aniso_ = std::clamp<uint32_t>(desc_.max_anisotropy, 1u, 16u);
  // A Filter value outside the enum (a caller's cast) is POINT.
  auto fix = [](Filter f) { return uint8_t(f) <= 3 ? f : Filter::Point; };
  desc_.mag_filter = fix(desc_.mag_filter);
  desc_.min_filter = fix(desc_.min_filter);
  if (desc_.mip_filter != Filter::None && desc_.mip_filter != Filter::Point) desc_.mip_filter = Filter::Linear;
}

float TextureSampler::isotropic_lod(const float dx[3], const float dy[3]) {
  return lod_from_derivatives(dx, dy, 1).lod;
}

void TextureSampler::sample(const TexRequest& r) const {
  if (!tex_) {
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < r.lanes; ++l) r.out[k][l] = k == 3 ? 1.0f : 0.0f;
    return;
  }
  if (r.mode == TexMode::Fetch) {
    fetch(r);
    return;
  }
  const Texture& t = *tex_;
  const int ncoord = r.dim == TexDim::Tex1D ? 1 : r.dim == TexDim::Tex2D ? 2 : 3;
  const bool cube_req = r.dim == TexDim::Cube;
  const bool volume = r.dim == TexDim::Tex3D;
  const bool need_lod = r.mode != TexMode::Lod;
  const bool aniso_ok = !cube_req && !volume && desc_.min_filter == Filter::Anisotropic;
  const unsigned aniso = aniso_ok ? aniso_ : 1u;
  const MipLevel& base = t.level(0, 0);
  const float size[3] = {float(base.width), float(base.height), float(base.depth)};
  const int nlev = t.level_count();
  const bool cube_storage = t.type == TextureType::Cube;

  constexpr int N = interp::kMaxLanes;
  alignas(64) float c[3][N];
  alignas(64) float dx[3][N], dy[3][N];
  alignas(64) float fu[N], fv[N], fw[N], lod[N], lx[N], ly[N];
  FaceCoord fc[N];
  LodInfo li[N];

  for (int base_lane = 0; base_lane < r.lanes; base_lane += N) {
    const int n = std::min(N, r.lanes - base_lane);

    // ---- stage 1: coordinates ----
    for (int k = 0; k < 3; ++k) {
      if (k < ncoord && r.coord[k]) {
        const float* src = r.coord[k] + base_lane;
        for (int l = 0; l < n; ++l) c[k][l] = src[l];
      } else {
        for (int l = 0; l < n; ++l) c[k][l] = 0.5f;
      }
    }
    if (cube_req) {
      for (int l = 0; l < n; ++l) {
        fc[l] = select_face(c[0][l], c[1][l], c[2][l]);
        fu[l] = fc[l].u;
        fv[l] = fc[l].v;
        fw[l] = 0.5f;
      }
    } else {
      for (int l = 0; l < n; ++l) {
        fu[l] = c[0][l];
        fv[l] = c[1][l];
        fw[l] = c[2][l];
      }
    }

    // ---- stage 2: derivatives and LOD ----
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < N; ++l) dx[k][l] = dy[k][l] = 0.0f;
    if (r.mode == TexMode::Grad) {
      for (int k = 0; k < ncoord; ++k) {
        if (r.gx[k])
          for (int l = 0; l < n; ++l) dx[k][l] = r.gx[k][base_lane + l];
        if (r.gy[k])
          for (int l = 0; l < n; ++l) dy[k][l] = r.gy[k][base_lane + l];
      }
    } else if (need_lod) {
      // Whole quads only (a partial quad at the end keeps zero derivatives). The chunk
      // size is a multiple of 4, so quads never straddle chunks.
      const int whole = (std::min(r.lanes - base_lane, N) / 4) * 4;
      for (int k = 0; k < ncoord; ++k) {
        if (!r.coord[k]) continue;
        const float* a = c[k];
        for (int q = 0; q < whole; q += 4) {
          float top = a[q + 1] - a[q + 0], bottom = a[q + 3] - a[q + 2];
          float left = a[q + 2] - a[q + 0], right = a[q + 3] - a[q + 1];
          dx[k][q + 0] = top;
          dx[k][q + 1] = top;
          dx[k][q + 2] = bottom;
          dx[k][q + 3] = bottom;
          dy[k][q + 0] = left;
          dy[k][q + 1] = right;
          dy[k][q + 2] = left;
          dy[k][q + 3] = right;
        }
      }
    }
    if (need_lod) {
      // Squared texel-space lengths of dX and dY: over the whole chunk (a fixed trip count,
      // so the loop vectorises; lanes past n hold zeros), per lane for cube faces.
      if (cube_req) {
        for (int l = 0; l < n; ++l) {
          float dX[3] = {dx[0][l], dx[1][l], dx[2][l]}, dY[3] = {dy[0][l], dy[1][l], dy[2][l]};
          float dXt[3], dYt[3];
          cube_derivative(fc[l], dX, size[0], dXt);
          cube_derivative(fc[l], dY, size[0], dYt);
          lx[l] = length2(dXt);
          ly[l] = length2(dYt);
        }
      } else {
        const float s0 = size[0], s1 = size[1], s2 = size[2];
        for (int l = 0; l < N; ++l) {
          float x0 = dx[0][l] * s0, x1 = dx[1][l] * s1, x2 = dx[2][l] * s2;
          float y0 = dy[0][l] * s0, y1 = dy[1][l] * s1, y2 = dy[2][l] * s2;
          lx[l] = x0 * x0 + x1 * x1 + x2 * x2;
          ly[l] = y0 * y0 + y1 * y1 + y2 * y2;
        }
      }
      if (aniso > 1) {
        for (int l = 0; l < n; ++l) li[l] = lod_from_lengths(lx[l], ly[l], aniso);
      } else {
        for (int l = 0; l < N; ++l) lod[l] = isotropic_lod_of(lx[l], ly[l]);  // vectorised
        for (int l = 0; l < n; ++l) li[l] = LodInfo{lod[l], 1, !(ly[l] > lx[l])};
      }
      if (r.mode == TexMode::Bias && r.extra)
        for (int l = 0; l < n; ++l) li[l].lod = li[l].lod + r.extra[base_lane + l];
    } else {
      for (int l = 0; l < n; ++l) li[l] = LodInfo{r.extra ? r.extra[base_lane + l] : 0.0f, 1, true};
    }
    for (int l = 0; l < n; ++l) lod[l] = li[l].lod + desc_.mip_lod_bias;

    // ---- stage 3: levels and filtering ----
    Addressing a{desc_.address_u, desc_.address_v, desc_.address_w, border_};
    if (cube_req) a.u = a.v = Address::Clamp;
    for (int l = 0; l < n; ++l) {
      const LevelChoice ch = choose_levels(lod[l], desc_, nlev);
      const int face = cube_req && cube_storage ? fc[l].face : 0;
      const View* chain = views_.data() + size_t(face) * size_t(nlev);
      float o0[4], o1[4];
      auto filter_at = [&](int level, float o[4]) {
        const View& v = chain[level];
        const LevelView L{v.texels, v.w, v.h, v.d, v.fw, v.fh, v.fd};
        if (ch.aniso && li[l].taps > 1) {
          const int nt = li[l].taps;
          const float ax = li[l].major_is_x ? dx[0][l] : dy[0][l];
          const float ay = li[l].major_is_x ? dx[1][l] : dy[1][l];
          float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
          for (int i = 0; i < nt; ++i) {
            float off = float(2 * i + 1 - nt) / float(2 * nt);
            float tp[4];
            filter_level(L, true, false, fu[l] + off * ax, fv[l] + off * ay, fw[l], a, tp);
            for (int k = 0; k < 4; ++k) sum[k] = sum[k] + tp[k];
          }
          for (int k = 0; k < 4; ++k) o[k] = sum[k] / float(nt);
          return;
        }
        filter_level(L, ch.linear, volume, fu[l], fv[l], fw[l], a, o);
      };
      filter_at(ch.l0, o0);
      if (ch.l1 >= 0) {
        filter_at(ch.l1, o1);
        const float f = ch.f, g = 1.0f - ch.f;
        for (int k = 0; k < 4; ++k) o0[k] = o0[k] * g + o1[k] * f;
      }
      for (int k = 0; k < 4; ++k) r.out[k][base_lane + l] = o0[k];
    }
  }
}

// TexMode::Fetch over the lanes: no derivatives, no filtering (sampler_common.h's
// fetch_texel per lane, as sample_reference does).
void TextureSampler::fetch(const TexRequest& r) const {
  const int nlev = tex_->level_count();
  auto level_view = [&](int level) {
    const View& v = views_[size_t(level)];
    return LevelView{v.texels, v.w, v.h, v.d, v.fw, v.fh, v.fd};
  };
  const float* cx = r.coord[0];
  const float* cy = r.dim != TexDim::Tex1D ? r.coord[1] : nullptr;
  const float* cz = r.dim == TexDim::Tex3D ? r.coord[2] : nullptr;
  for (int l = 0; l < r.lanes; ++l) {
    float o[4];
    fetch_texel(level_view, nlev, cx ? cx[l] : 0.0f, cy ? cy[l] : 0.0f, cz ? cz[l] : 0.0f,
                r.extra ? r.extra[l] : 0.0f, o);
    for (int k = 0; k < 4; ++k) r.out[k][l] = o[k];
  }
}

}  // namespace fxr::texture
