// Test textures made by code (no binary files): index-coded textures whose texels say where
// they are, checkerboards, gradients, mip chains in distinct colours, cube maps with one
// colour per face and marked corners, DDS files written byte by byte; and one-lane sampling
// helpers that run both the staged sampler and its scalar twin and insist they agree.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "interp/sampler.h"
#include "texture/sampler.h"
#include "texture/texture.h"

namespace fxr::texture::testing {

using RGBA = std::array<float, 4>;

inline Texture make_2d(int w, int h, const std::function<RGBA(int, int)>& f, bool mips = false) {
  Texture t;
  t.type = TextureType::Tex2D;
  t.format = "test";
  MipLevel l;
  l.width = w;
  l.height = h;
  l.texels.resize(size_t(w) * size_t(h) * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      RGBA c = f(x, y);
      std::memcpy(l.texel(x, y), c.data(), 16);
    }
  t.faces.assign(1, {std::move(l)});
  if (mips) generate_mips(&t);
  return t;
}

// Texel (x, y) holds (x, y, 0, 1): a sample says which texel(s) it read.
inline Texture index_texture(int w, int h) {
  return make_2d(w, h, [](int x, int y) { return RGBA{float(x), float(y), 0.0f, 1.0f}; });
}

inline Texture index_volume(int w, int h, int d) {
  Texture t;
  t.type = TextureType::Tex3D;
  t.format = "test";
  MipLevel l;
  l.width = w;
  l.height = h;
  l.depth = d;
  l.texels.resize(size_t(w) * size_t(h) * size_t(d) * 4);
  for (int z = 0; z < d; ++z)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float* p = l.texel(x, y, z);
        p[0] = float(x);
        p[1] = float(y);
        p[2] = float(z);
        p[3] = 1.0f;
      }
  t.faces.assign(1, {std::move(l)});
  return t;
}

inline Texture checkerboard(int w, int h, int cell, RGBA a, RGBA b, bool mips = true) {
  return make_2d(w, h, [=](int x, int y) { return ((x / cell + y / cell) & 1) ? b : a; }, mips);
}

inline Texture gradient(int w, int h) {
  return make_2d(w, h, [=](int x, int y) {
    return RGBA{float(x) / float(w - 1), float(y) / float(h - 1), 0.5f, 1.0f};
  });
}

// A full chain whose level i is the solid colour (i, 100 + i, 0, 1): the red channel of a
// sample is the (blended) level number.
inline Texture mip_levels(int size) {
  Texture t;
  t.type = TextureType::Tex2D;
  t.format = "test";
  t.faces.resize(1);
  for (int s = size, i = 0; s >= 1; s /= 2, ++i) {
    float c[4] = {float(i), 100.0f + float(i), 0.0f, 1.0f};
    t.faces[0].push_back(make_level(s, s, 1, c));
  }
  return t;
}

// Cube map: face f texel (x, y) holds (f, x, y, 1) — its face and where on the face it is.
inline Texture index_cube(int size, bool mips = false) {
  Texture t;
  t.type = TextureType::Cube;
  t.format = "test";
  t.faces.resize(6);
  for (int f = 0; f < 6; ++f) {
    MipLevel l;
    l.width = l.height = size;
    l.texels.resize(size_t(size) * size_t(size) * 4);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        float* p = l.texel(x, y);
        p[0] = float(f);
        p[1] = float(x);
        p[2] = float(y);
        p[3] = 1.0f;
      }
    t.faces[size_t(f)].push_back(std::move(l));
  }
  if (mips) generate_mips(&t);
  return t;
}

// The visual cube map: one colour per face, the four corner texels marked white (top-left),
// black (top-right), grey (bottom-left) and the face colour halved (bottom-right).
inline RGBA face_colour(int f) {
  static const RGBA c[6] = {{1, 0, 0, 1}, {0, 1, 1, 1}, {0, 1, 0, 1}, {1, 0, 1, 1}, {0, 0, 1, 1}, {1, 1, 0, 1}};
  return c[f];
}
inline Texture marked_cube(int size) {
  Texture t;
  t.type = TextureType::Cube;
  t.format = "test";
  t.faces.resize(6);
  for (int f = 0; f < 6; ++f) {
    RGBA fc = face_colour(f);
    MipLevel l = make_level(size, size, 1, fc.data());
    auto put = [&](int x, int y, RGBA c) { std::memcpy(l.texel(x, y), c.data(), 16); };
    put(0, 0, {1, 1, 1, 1});
    put(size - 1, 0, {0, 0, 0, 1});
    put(0, size - 1, {0.5f, 0.5f, 0.5f, 1});
    put(size - 1, size - 1, {fc[0] * 0.5f, fc[1] * 0.5f, fc[2] * 0.5f, 1});
    t.faces[size_t(f)].push_back(std::move(l));
  }
  return t;
}

// ---- sampling one coordinate ----------------------------------------------------------------
struct Lane {
  float c[3] = {0, 0, 0};
  float extra = 0;
  float gx[3] = {0, 0, 0}, gy[3] = {0, 0, 0};
};

// Samples a batch of lanes with both implementations; they must agree bit for bit.
inline std::vector<RGBA> sample_lanes(const TextureSampler& s, interp::TexDim dim, interp::TexMode mode,
                                      const std::vector<Lane>& lanes) {
  const int n = int(lanes.size());
  std::vector<float> c[3], extra(static_cast<size_t>(n)), gx[3], gy[3], out[4], ref[4];
  for (int k = 0; k < 3; ++k) {
    c[k].resize(size_t(n));
    gx[k].resize(size_t(n));
    gy[k].resize(size_t(n));
  }
  for (int k = 0; k < 4; ++k) {
    out[k].assign(size_t(n), -7.0f);
    ref[k].assign(size_t(n), -9.0f);
  }
  for (int l = 0; l < n; ++l) {
    for (int k = 0; k < 3; ++k) {
      c[k][size_t(l)] = lanes[size_t(l)].c[k];
      gx[k][size_t(l)] = lanes[size_t(l)].gx[k];
      gy[k][size_t(l)] = lanes[size_t(l)].gy[k];
    }
    extra[size_t(l)] = lanes[size_t(l)].extra;
  }
  interp::TexRequest r;
  r.dim = dim;
  r.mode = mode;
  r.lanes = n;
  int nc = dim == interp::TexDim::Tex1D ? 1 : dim == interp::TexDim::Tex2D ? 2 : 3;
  for (int k = 0; k < nc; ++k) {
    r.coord[k] = c[k].data();
    if (mode == interp::TexMode::Grad) {
      r.gx[k] = gx[k].data();
      r.gy[k] = gy[k].data();
    }
  }
  if (mode == interp::TexMode::Lod || mode == interp::TexMode::Bias ||
      mode == interp::TexMode::Fetch)
    r.extra = extra.data();
  for (int k = 0; k < 4; ++k) r.out[k] = out[k].data();
  s.sample(r);
  for (int k = 0; k < 4; ++k) r.out[k] = ref[k].data();
  s.sample_reference(r);
  std::vector<RGBA> res(static_cast<size_t>(n));
  for (int l = 0; l < n; ++l)
    for (int k = 0; k < 4; ++k) {
      uint32_t a, b;
      std::memcpy(&a, &out[k][size_t(l)], 4);
      std::memcpy(&b, &ref[k][size_t(l)], 4);
      EXPECT_EQ(a, b) << "sample() and sample_reference() differ at lane " << l << " channel " << k << ": "
                      << out[k][size_t(l)] << " vs " << ref[k][size_t(l)];
      res[size_t(l)][size_t(k)] = out[k][size_t(l)];
    }
  return res;
}

// One coordinate at an explicit LOD (four identical lanes: a quad).
inline RGBA at_lod(const TextureSampler& s, interp::TexDim dim, float u, float v, float w, float lod) {
  Lane l;
  l.c[0] = u;
  l.c[1] = v;
  l.c[2] = w;
  l.extra = lod;
  return sample_lanes(s, dim, interp::TexMode::Lod, {l, l, l, l})[0];
}
inline RGBA at(const TextureSampler& s, float u, float v, float lod = 0.0f) {
  return at_lod(s, interp::TexDim::Tex2D, u, v, 0.0f, lod);
}
// A 2D coordinate with explicit gradients (texture-space derivatives in normalized units).
inline RGBA with_grad(const TextureSampler& s, float u, float v, float dudx, float dvdx, float dudy, float dvdy) {
  Lane l;
  l.c[0] = u;
  l.c[1] = v;
  l.gx[0] = dudx;
  l.gx[1] = dvdx;
  l.gy[0] = dudy;
  l.gy[1] = dvdy;
  return sample_lanes(s, interp::TexDim::Tex2D, interp::TexMode::Grad, {l, l, l, l})[0];
}

inline std::shared_ptr<const Texture> shared(Texture t) { return std::make_shared<const Texture>(std::move(t)); }

}  // namespace fxr::texture::testing
