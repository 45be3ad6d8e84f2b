// The runner's textures: [srv N] data sampled through interp::Sampler with the [sampler N]
// states (part of shader_test.cpp's translation unit).
//
// Texel centres at (i + 0.5) / N; point = floor(u N); linear from u N - 0.5; address modes
// per texel index; LOD = log2 of the larger screen-space derivative length in texels (from
// the 2x2 quad, or explicit gradients), plus bias; LOD <= 0 uses the mag filter; mip point
// rounds to the nearest level, mip linear blends the two nearest. Cube faces by the largest
// magnitude axis (ties z, then y, then x), no filtering across faces. (RULES.md "Textures")
namespace {

enum class Filter : uint8_t { None, Point, Linear };
enum class Address : uint8_t { Wrap, Mirror, Clamp, Border, MirrorOnce };

struct SamplerDesc {
  Filter min = Filter::Point, mag = Filter::Point, mip = Filter::Point;
  Address address[3] = {Address::Clamp, Address::Clamp, Address::Clamp};
  float border[4] = {0, 0, 0, 0};
};

struct TextureDesc {
  interp::TexDim dim = interp::TexDim::Tex2D;
  int width = 1, height = 1, depth = 1;
  int levels = 1;
  // Per level: rgba texels, x fastest, then y, then z (or the cube face, in +x -x +y -y +z -z
  // order).
  std::vector<std::vector<float>> data;
  int level_width(int l) const { return std::max(1, width >> l); }
  int level_height(int l) const { return dim == interp::TexDim::Tex1D ? 1 : std::max(1, height >> l); }
  int level_depth(int l) const {
    if (dim == interp::TexDim::Cube) return 6;
    return dim == interp::TexDim::Tex3D ? std::max(1, depth >> l) : 1;
  }
  size_t level_texels(int l) const {
    return size_t(level_width(l)) * size_t(level_height(l)) * size_t(level_depth(l));
  }
};

// A texel index from a floored coordinate; infinities (a projection by w = 0) and NaN are
// kept in range so that the address mode decides.
int to_index(float f) {
  if (!(f == f)) return 0;
  return f < -1e6f ? -1000000 : (f > 1e6f ? 1000000 : int(f));
}

int address_index(int i, int n, Address a, bool* border) {
  switch (a) {
    case Address::Wrap: {
      int m = i % n;
      return m < 0 ? m + n : m;
    }
    case Address::Mirror: {
      int p = i % (2 * n);
      if (p < 0) p += 2 * n;
      return p < n ? p : 2 * n - 1 - p;
    }
    case Address::MirrorOnce: {
      int p = i < 0 ? -1 - i : i;
      return p < n ? p : n - 1;
    }
    case Address::Border:
      if (i < 0 || i >= n) *border = true;
      return i < 0 ? 0 : (i >= n ? n - 1 : i);
    case Address::Clamp: break;
  }
  return i < 0 ? 0 : (i >= n ? n - 1 : i);
}

class TestSampler : public interp::Sampler {
 public:
  TestSampler(const TextureDesc* t, SamplerDesc s) : tex_(t), s_(s) {}

  void sample(const interp::TexRequest& req) const override {
    if (req.mode == interp::TexMode::Fetch) {
      fetch(req);
      return;
    }
    for (int l = 0; l < req.lanes; ++l) {
      float c[3] = {0, 0, 0};
      for (int i = 0; i < 3; ++i)
        if (req.coord[i]) c[i] = req.coord[i][l];
      int face = 0;
      float uvw[3] = {c[0], c[1], c[2]};
      if (tex_->dim == interp::TexDim::Cube) cube_face(c, &face, uvw);
      float lod = 0.0f;
      switch (req.mode) {
        case interp::TexMode::Implicit:
        case interp::TexMode::Bias: {
          int q = l & ~3;
          float gx[3], gy[3];
          for (int i = 0; i < 3; ++i) {
            const float* p = req.coord[i];
            gx[i] = p ? p[q + 1] - p[q] : 0.0f;
            gy[i] = p ? p[q + 2] - p[q] : 0.0f;
          }
          lod = lod_from(gx, gy);
          if (req.mode == interp::TexMode::Bias && req.extra) lod += req.extra[l];
          break;
        }
        case interp::TexMode::Lod:
        case interp::TexMode::Fetch:
          lod = req.extra ? req.extra[l] : 0.0f;
          break;
        case interp::TexMode::Grad: {
          float gx[3], gy[3];
          for (int i = 0; i < 3; ++i) {
            gx[i] = req.gx[i] ? req.gx[i][l] : 0.0f;
            gy[i] = req.gy[i] ? req.gy[i][l] : 0.0f;
          }
          lod = lod_from(gx, gy);
          break;
        }
      }
      float rgba[4];
      sample_lod(uvw, face, lod, rgba);
      for (int k = 0; k < 4; ++k) req.out[k][l] = rgba[k];
    }
  }

 private:
  const TextureDesc* tex_;
  SamplerDesc s_;

  // Load: texel (x, y, z) of level `extra`, truncated toward zero; (0, 0, 0, 0) outside the
  // level or the chain (the D3D10 rule for an out-of-range Load).
  void fetch(const interp::TexRequest& req) const {
    auto inside = [](float f, int n, int* i) {
      if (!(f > -1.0f && f < float(n))) return false;
      *i = int(f);
      return true;
    };
    for (int l = 0; l < req.lanes; ++l) {
      float rgba[4] = {0, 0, 0, 0};
      int level, x, y = 0, z = 0;
      const bool has_y = tex_->dim != interp::TexDim::Tex1D, has_z = tex_->dim == interp::TexDim::Tex3D;
      bool ok = tex_->dim != interp::TexDim::Cube && inside(req.extra ? req.extra[l] : 0.0f, tex_->levels, &level);
      ok = ok && inside(req.coord[0] ? req.coord[0][l] : 0.0f, tex_->level_width(level), &x);
      ok = ok && (!has_y || inside(req.coord[1] ? req.coord[1][l] : 0.0f, tex_->level_height(level), &y));
      ok = ok && (!has_z || inside(req.coord[2] ? req.coord[2][l] : 0.0f, tex_->level_depth(level), &z));
      if (ok && size_t(level) < tex_->data.size()) {
        const size_t at = ((size_t(z) * size_t(tex_->level_height(level)) + size_t(y)) *
                               size_t(tex_->level_width(level)) + size_t(x)) * 4;
        if (at + 3 < tex_->data[size_t(level)].size())
          for (int k = 0; k < 4; ++k) rgba[k] = tex_->data[size_t(level)][at + size_t(k)];
      }
      for (int k = 0; k < 4; ++k) req.out[k][l] = rgba[k];
    }
  }

  float lod_from(const float gx[3], const float gy[3]) const {
    const float size[3] = {float(tex_->width), float(tex_->height), float(tex_->depth)};
    int n = tex_->dim == interp::TexDim::Tex1D ? 1 : tex_->dim == interp::TexDim::Tex3D ? 3 : 2;
    double lx = 0, ly = 0;
    for (int i = 0; i < n; ++i) {
      lx += double(gx[i] * size[i]) * double(gx[i] * size[i]);
      ly += double(gy[i] * size[i]) * double(gy[i] * size[i]);
    }
    double rho2 = std::max(lx, ly);
    if (!(rho2 > 0)) return -1000.0f;
    return float(0.5 * std::log2(rho2));
  }

  static void cube_face(const float c[3], int* face, float uv[3]) {
    float ax = std::fabs(c[0]), ay = std::fabs(c[1]), az = std::fabs(c[2]);
    float sc, tc, ma;
    if (az >= ax && az >= ay) {
      *face = c[2] >= 0 ? 4 : 5;
      ma = az;
      sc = c[2] >= 0 ? c[0] : -c[0];
      tc = -c[1];
    } else if (ay >= ax) {
      *face = c[1] >= 0 ? 2 : 3;
      ma = ay;
      sc = c[0];
      tc = c[1] >= 0 ? c[2] : -c[2];
    } else {
      *face = c[0] >= 0 ? 0 : 1;
      ma = ax;
      sc = c[0] >= 0 ? -c[2] : c[2];
      tc = -c[1];
    }
    float inv = ma > 0 ? 0.5f / ma : 0.0f;
    uv[0] = sc * inv + 0.5f;
    uv[1] = tc * inv + 0.5f;
    uv[2] = 0;
  }

  void sample_lod(const float uvw[3], int face, float lod, float out[4]) const {
    const int last = tex_->levels - 1;
    Filter f = lod <= 0.0f ? s_.mag : s_.min;
    if (s_.mip == Filter::None || last == 0) {
      sample_level(0, uvw, face, f, out);
      return;
    }
    float l = lod < 0 ? 0 : (lod > float(last) ? float(last) : lod);
    if (s_.mip == Filter::Point) {
      sample_level(int(std::floor(l + 0.5f)), uvw, face, f, out);
      return;
    }
    int l0 = int(std::floor(l));
    int l1 = std::min(l0 + 1, last);
    float t = l - float(l0);
    float a[4], b[4];
    sample_level(l0, uvw, face, f, a);
    sample_level(l1, uvw, face, f, b);
    for (int k = 0; k < 4; ++k) out[k] = a[k] + t * (b[k] - a[k]);
  }

  void texel(int level, int x, int y, int z, float out[4]) const {
    const int w = tex_->level_width(level), h = tex_->level_height(level), d = tex_->level_depth(level);
    bool border = false;
    x = address_index(x, w, s_.address[0], &border);
    y = address_index(y, h, s_.address[1], &border);
    if (tex_->dim == interp::TexDim::Tex3D) z = address_index(z, d, s_.address[2], &border);
    if (border) {
      for (int k = 0; k < 4; ++k) out[k] = s_.border[k];
      return;
    }
    const std::vector<float>& data = tex_->data[size_t(level)];
    size_t i = ((size_t(z) * size_t(h) + size_t(y)) * size_t(w) + size_t(x)) * 4;
    for (int k = 0; k < 4; ++k) out[k] = i + 3 < data.size() ? data[i + size_t(k)] : 0.0f;
  }

  void sample_level(int level, const float uvw[3], int face, Filter f, float out[4]) const {
    const bool is3d = tex_->dim == interp::TexDim::Tex3D;
    const float size[3] = {float(tex_->level_width(level)), float(tex_->level_height(level)),
                           float(tex_->level_depth(level))};
    const int dims = is3d ? 3 : 2;
    if (f != Filter::Linear) {
      int idx[3] = {0, 0, face};
      for (int i = 0; i < dims; ++i) idx[i] = to_index(std::floor(uvw[i] * size[i]));
      texel(level, idx[0], idx[1], idx[2], out);
      return;
    }
    int i0[3] = {0, 0, face};
    float t[3] = {0, 0, 0};
    for (int i = 0; i < dims; ++i) {
      float p = uvw[i] * size[i] - 0.5f;
      float fl = std::floor(p);
      i0[i] = to_index(fl);
      t[i] = std::isfinite(p) ? p - fl : 0.0f;
    }
    for (int k = 0; k < 4; ++k) out[k] = 0;
    const int zs = is3d ? 2 : 1;
    for (int dz = 0; dz < zs; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          float w = (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]);
          if (is3d) w *= dz ? t[2] : 1 - t[2];
          float v[4];
          texel(level, i0[0] + dx, i0[1] + dy, is3d ? i0[2] + dz : face, v);
          for (int k = 0; k < 4; ++k) out[k] += w * v[k];
        }
  }
};

}  // namespace
