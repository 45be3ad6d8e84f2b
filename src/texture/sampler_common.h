// Internal to the sampler: the per-tap arithmetic that sample() and sample_reference() share,
// so that the two differ only in how lanes are walked (stages over all lanes vs one lane at a
// time). Every function is the one place its rule of sampler.h is written down.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "texture/sampler.h"

namespace fxr::texture::detail {

// The interpreter's lane functions: LOD uses the same log2 as the shaders' log2() (exact at
// powers of two, no libm: the same bits on every machine), branch-free so LOD loops vectorise.
#include "interp/lane_ops.inc"

inline constexpr float kCoordLimit = 1152921504606846976.0f;  // 2^60

inline float max_f(float a, float b) { return a > b ? a : b; }
inline float min_f(float a, float b) { return a < b ? a : b; }

// Rule 1: a texel-space coordinate made safe for taking its integer part.
inline float sanitize(float s) {
  if (!(s == s)) return 0.0f;
  if (s > kCoordLimit) return kCoordLimit;
  if (s < -kCoordLimit) return -kCoordLimit;
  return s;
}

// floor() of a sanitized coordinate (|s| <= 2^60) as an integer: truncation, one step down
// for negative non-integers. Exact: below 2^24 the integer converts back exactly, above it
// every float is an integer already.
[[gnu::always_inline]] inline int64_t floor_int(float s) {
  int64_t i = int64_t(s);
  return float(i) > s ? i - 1 : i;
}

// Rule 7: a texel index through an address mode; false means the border colour.
[[gnu::always_inline]] inline bool address(int64_t t, int n, Address mode, int* out) {
  if (uint64_t(t) < uint64_t(n)) {  // inside: every mode agrees
    *out = int(t);
    return true;
  }
  const int64_t nn = n;
  switch (mode) {
    case Address::Wrap: {
      int64_t r = t % nn;
      *out = int(r < 0 ? r + nn : r);
      return true;
    }
    case Address::Mirror: {
      int64_t m = t < 0 ? -t - 1 : t;
      int64_t q = m / nn, r = m % nn;
      *out = int((q & 1) ? nn - 1 - r : r);
      return true;
    }
    case Address::MirrorOnce: {
      int64_t m = t < 0 ? -t - 1 : t;
      *out = int(m >= nn ? nn - 1 : m);
      return true;
    }
    case Address::Border: return false;
    case Address::Clamp:
    default: *out = t < 0 ? 0 : n - 1; return true;
  }
}

struct LevelView {
  const float* texels = nullptr;
  int w = 1, h = 1, d = 1;
  float fw = 1, fh = 1, fd = 1;
};
inline LevelView view_of(const MipLevel& l) {
  return LevelView{l.texels.data(), l.width, l.height, l.depth, float(l.width), float(l.height), float(l.depth)};
}

struct Addressing {
  Address u = Address::Wrap, v = Address::Wrap, w = Address::Wrap;
  const float* border = nullptr;
};

[[gnu::always_inline]] inline const float* tap2(const LevelView& L, int64_t x, int64_t y, int z, const Addressing& a) {
  int ix, iy;
  if (!address(x, L.w, a.u, &ix) || !address(y, L.h, a.v, &iy)) return a.border;
  return L.texels + ((size_t(z) * size_t(L.h) + size_t(iy)) * size_t(L.w) + size_t(ix)) * 4;
}
[[gnu::always_inline]] inline const float* tap3(const LevelView& L, int64_t x, int64_t y, int64_t z, const Addressing& a) {
  int iz;
  if (!address(z, L.d, a.w, &iz)) return a.border;
  return tap2(L, x, y, iz, a);
}

// A texel fetch (TexMode::Fetch) on a chain of `nlev` levels: texel (x, y, z) of `level`, or
// zeros outside. Coordinates arrive as floats holding integers; they are truncated toward
// zero, and NaN or values beyond int range count as outside.
template <typename LevelOf>
inline void fetch_texel(LevelOf&& level_view, int nlev, float fx, float fy, float fz, float flevel,
                        float out[4]) {
  for (int k = 0; k < 4; ++k) out[k] = 0.0f;
  auto index = [](float f, int n, int* i) {
    if (!(f > -1.0f && f < float(n))) return false;  // also false for NaN
    *i = int(f);                                     // truncation toward zero: -0.5 -> 0
    return true;
  };
  int level, x, y, z;
  if (!index(flevel, nlev, &level)) return;
  const LevelView L = level_view(level);
  if (!index(fx, L.w, &x) || !index(fy, L.h, &y) || !index(fz, L.d, &z)) return;
  const float* t = L.texels + ((size_t(z) * size_t(L.h) + size_t(y)) * size_t(L.w) + size_t(x)) * 4;
  for (int k = 0; k < 4; ++k) out[k] = t[k];
}

// Rule 6 on one level. `volume`: filter in w too; else w picks the slice (point) of a volume
// or is unused for a 2D level (depth 1).
inline void filter_level(const LevelView& L, bool linear, bool volume, float u, float v, float w,
                         const Addressing& a, float out[4]) {
  if (!linear) {
    float s = sanitize(u * L.fw), t = sanitize(v * L.fh);
    int64_t x = floor_int(s), y = floor_int(t);
    const float* p;
    if (L.d == 1 && !volume) {
      p = tap2(L, x, y, 0, a);
    } else {
      float r = sanitize(w * L.fd);
      p = tap3(L, x, y, floor_int(r), a);
    }
    for (int c = 0; c < 4; ++c) out[c] = p[c];
    return;
  }
  float s = sanitize(u * L.fw - 0.5f), t = sanitize(v * L.fh - 0.5f);
  int64_t x0 = floor_int(s), y0 = floor_int(t);
  float fa = s - float(x0), fb = t - float(y0);
  float ia = 1.0f - fa, ib = 1.0f - fb;
  if (!volume) {
    int z = 0;
    if (L.d != 1) {  // a 2D lookup on a volume: the slice under w, point-sampled
      int iz;
      float r = sanitize(w * L.fd);
      if (!address(floor_int(r), L.d, a.w, &iz)) {
        for (int c = 0; c < 4; ++c) out[c] = a.border[c];
        return;
      }
      z = iz;
    }
    const float* p00 = tap2(L, x0, y0, z, a);
    const float* p10 = tap2(L, x0 + 1, y0, z, a);
    const float* p01 = tap2(L, x0, y0 + 1, z, a);
    const float* p11 = tap2(L, x0 + 1, y0 + 1, z, a);
    for (int c = 0; c < 4; ++c) out[c] = (p00[c] * ia + p10[c] * fa) * ib + (p01[c] * ia + p11[c] * fa) * fb;
    return;
  }
  float r = sanitize(w * L.fd - 0.5f);
  int64_t z0 = floor_int(r);
  float fg = r - float(z0), ig = 1.0f - fg;
  const float* p000 = tap3(L, x0, y0, z0, a);
  const float* p100 = tap3(L, x0 + 1, y0, z0, a);
  const float* p010 = tap3(L, x0, y0 + 1, z0, a);
  const float* p110 = tap3(L, x0 + 1, y0 + 1, z0, a);
  const float* p001 = tap3(L, x0, y0, z0 + 1, a);
  const float* p101 = tap3(L, x0 + 1, y0, z0 + 1, a);
  const float* p011 = tap3(L, x0, y0 + 1, z0 + 1, a);
  const float* p111 = tap3(L, x0 + 1, y0 + 1, z0 + 1, a);
  for (int c = 0; c < 4; ++c) {
    float near = (p000[c] * ia + p100[c] * fa) * ib + (p010[c] * ia + p110[c] * fa) * fb;
    float far = (p001[c] * ia + p101[c] * fa) * ib + (p011[c] * ia + p111[c] * fa) * fb;
    out[c] = near * ig + far * fg;
  }
}

// Rule 8: the face of direction (x, y, z) and its coordinates in [0, 1].
struct FaceCoord {
  int face = 4;
  float sc = 0, tc = 0, ma = 0;  // major-axis magnitude
  float u = 0.5f, v = 0.5f;
};
// The face's (sc, tc, signed major) components of a vector (the direction or a derivative).
inline void face_axes(int face, float x, float y, float z, float* sc, float* tc, float* m) {
  switch (face) {
    case 0: *sc = -z; *tc = -y; *m = x; break;
    case 1: *sc = z; *tc = -y; *m = -x; break;
    case 2: *sc = x; *tc = z; *m = y; break;
    case 3: *sc = x; *tc = -z; *m = -y; break;
    case 4: *sc = x; *tc = -y; *m = z; break;
    default: *sc = -x; *tc = -y; *m = -z; break;
  }
}
inline FaceCoord select_face(float x, float y, float z) {
  float ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
  FaceCoord f;
  if (az >= ay && az >= ax) f.face = z >= 0.0f ? 4 : 5;
  else if (ay >= ax) f.face = y >= 0.0f ? 2 : 3;
  else f.face = x >= 0.0f ? 0 : 1;
  face_axes(f.face, x, y, z, &f.sc, &f.tc, &f.ma);
  if (!(f.ma > 0.0f)) {  // the zero vector (or NaN): the centre of +Z
    f.face = 4;
    f.sc = f.tc = f.ma = 0.0f;
    f.u = f.v = 0.5f;
    return f;
  }
  f.u = 0.5f * (f.sc / f.ma) + 0.5f;
  f.v = 0.5f * (f.tc / f.ma) + 0.5f;
  return f;
}
// Rule 2 for cubes: a direction derivative as a face-coordinate derivative in texels.
inline void cube_derivative(const FaceCoord& f, const float d[3], float size, float out[3]) {
  out[2] = 0.0f;
  if (!(f.ma > 0.0f)) {
    out[0] = out[1] = 0.0f;
    return;
  }
  float dsc, dtc, dm;
  face_axes(f.face, d[0], d[1], d[2], &dsc, &dtc, &dm);
  float ma2 = f.ma * f.ma;
  out[0] = 0.5f * ((dsc * f.ma - f.sc * dm) / ma2) * size;
  out[1] = 0.5f * ((dtc * f.ma - f.tc * dm) / ma2) * size;
}

inline float length2(const float d[3]) { return d[0] * d[0] + d[1] * d[1] + d[2] * d[2]; }

// Rule 3: lod from texel-space derivatives; with `aniso_max` > 1 also the tap count and which
// derivative is the major axis (true: dX).
struct LodInfo {
  float lod = 0.0f;
  int taps = 1;
  bool major_is_x = true;
};
// Isotropic: half the log2 of the larger squared length (branch-free, for vector loops).
inline float isotropic_lod_of(float lx, float ly) {
  float major2 = ly > lx ? ly : lx;
  return 0.5f * lane_log2(major2);
}
// The same from the squared lengths |dX|^2 and |dY|^2.
inline LodInfo lod_from_lengths(float lx, float ly, unsigned aniso_max) {
  LodInfo r;
  r.major_is_x = !(ly > lx);
  float major2 = r.major_is_x ? lx : ly, minor2 = r.major_is_x ? ly : lx;
  if (aniso_max > 1 && major2 > 0.0f && major2 <= 3.4e38f) {
    // n = the smallest integer with n^2 >= major2 / minor2, at most aniso_max.
    float ratio2 = minor2 > 0.0f ? major2 / minor2 : 3.4e38f;
    unsigned n = 1;
    while (n < aniso_max && float(n) * float(n) < ratio2) ++n;
    r.taps = int(n);
    r.lod = 0.5f * lane_log2(major2) - lane_log2(float(n));
    return r;
  }
  r.lod = isotropic_lod_of(lx, ly);
  return r;
}
inline LodInfo lod_from_derivatives(const float dXt[3], const float dYt[3], unsigned aniso_max) {
  return lod_from_lengths(length2(dXt), length2(dYt), aniso_max);
}

// Rules 4-5: the filter and the one or two levels.
struct LevelChoice {
  bool linear = false;  // LINEAR filtering on the level(s) (POINT otherwise)
  bool aniso = false;   // anisotropic taps (minification with MinFilter ANISOTROPIC)
  int l0 = 0, l1 = -1;  // l1 < 0: one level
  float f = 0.0f;       // weight of l1
};
inline bool is_linear(Filter f) { return f == Filter::Linear || f == Filter::Anisotropic; }
inline LevelChoice choose_levels(float lod, const SamplerDesc& d, int nlev) {
  LevelChoice c;
  int mml = int(d.max_mip_level < uint32_t(nlev) ? d.max_mip_level : uint32_t(nlev - 1));
  if (!(lod > 0.0f)) {  // magnification (and NaN)
    c.linear = is_linear(d.mag_filter);
    c.l0 = d.mip_filter == Filter::None ? 0 : mml;
    return c;
  }
  c.linear = is_linear(d.min_filter);
  c.aniso = d.min_filter == Filter::Anisotropic;
  if (d.mip_filter == Filter::None) return c;
  lod = max_f(lod, float(mml));
  const float last = float(nlev - 1);
  if (d.mip_filter == Filter::Point) {
    float l = std::floor(lod + 0.5f);
    c.l0 = l >= last ? nlev - 1 : int(l);
    return c;
  }
  if (lod >= last) {
    c.l0 = nlev - 1;
    return c;
  }
  float fl = std::floor(lod);
  c.l0 = int(fl);
  c.f = lod - fl;
  if (c.f > 0.0f) c.l1 = c.l0 + 1;
  return c;
}

inline void border_rgba(uint32_t d3dcolor, float out[4]) {
  out[0] = float((d3dcolor >> 16) & 255u) / 255.0f;
  out[1] = float((d3dcolor >> 8) & 255u) / 255.0f;
  out[2] = float(d3dcolor & 255u) / 255.0f;
  out[3] = float((d3dcolor >> 24) & 255u) / 255.0f;
}

}  // namespace fxr::texture::detail
