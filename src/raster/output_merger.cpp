#include "raster/output_merger.h"

#include <array>
#include <cstddef>
#include <cstring>

#include "raster/formats.h"
#include "texture/texture.h"

namespace fxr::raster {

float srgb_unorm8_to_linear(uint8_t v) {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (size_t i = 0; i < t.size(); ++i) t[i] = texture::srgb_to_linear(static_cast<float>(i) / 255.0f);
    return t;
  }();
  return table[v];
}

uint8_t linear_to_srgb_unorm8(float x) { return float_to_unorm8(texture::linear_to_srgb(x)); }

namespace {

float saturate(float x) {
  float s = x > 0.0f ? x : 0.0f;
  return s < 1.0f ? s : 1.0f;
}

uint8_t stencil_op(StencilOp op, uint8_t v, uint8_t ref) {
  switch (op) {
    case StencilOp::Keep: return v;
    case StencilOp::Zero: return 0;
    case StencilOp::Replace: return ref;
    case StencilOp::IncrSat: return v == 0xff ? v : static_cast<uint8_t>(v + 1);
    case StencilOp::DecrSat: return v == 0 ? v : static_cast<uint8_t>(v - 1);
    case StencilOp::Invert: return static_cast<uint8_t>(~v);
    case StencilOp::Incr: return static_cast<uint8_t>(v + 1);
    case StencilOp::Decr: return static_cast<uint8_t>(v - 1);
  }
  return v;
}

// Blend factor for colour channel c (0..2) or alpha (c == 3) of source s and dest d.
float blend_factor(const OutputMergerPlan& p, Blend b, int c, const float s[4], const float d[4]) {
  switch (b) {
    case Blend::Zero: return 0.0f;
    case Blend::One: return 1.0f;
    case Blend::SrcColor: return s[c];
    case Blend::InvSrcColor: return 1.0f - s[c];
    case Blend::SrcAlpha: return s[3];
    case Blend::InvSrcAlpha: return 1.0f - s[3];
    case Blend::DestAlpha: return d[3];
    case Blend::InvDestAlpha: return 1.0f - d[3];
    case Blend::DestColor: return d[c];
    case Blend::InvDestColor: return 1.0f - d[c];
    case Blend::SrcAlphaSat: {
      if (c == 3) return 1.0f;
      float inv = 1.0f - d[3];
      return s[3] < inv ? s[3] : inv;
    }
    case Blend::BlendFactor: return p.blend_factor[c];
    case Blend::InvBlendFactor: return 1.0f - p.blend_factor[c];
    case Blend::BothSrcAlpha:     // expanded by make_output_merger_plan
    case Blend::BothInvSrcAlpha:
      break;
  }
  return 0.0f;
}

float blend_op(BlendOp op, float s, float fs, float d, float fd) {
  switch (op) {
    case BlendOp::Add: return s * fs + d * fd;
    case BlendOp::Subtract: return s * fs - d * fd;
    case BlendOp::RevSubtract: return d * fd - s * fs;
    case BlendOp::Min: return s < d ? s : d;  // MIN/MAX ignore the factors (FS11 17.1)
    case BlendOp::Max: return s > d ? s : d;
  }
  return s;
}

// BOTHSRCALPHA / BOTHINVSRCALPHA set both factors and override the dest blend.
void expand_both(Blend* src, Blend* dest) {
  if (*src == Blend::BothSrcAlpha) {
    *src = Blend::SrcAlpha;
    *dest = Blend::InvSrcAlpha;
  } else if (*src == Blend::BothInvSrcAlpha) {
    *src = Blend::InvSrcAlpha;
    *dest = Blend::SrcAlpha;
  }
}

size_t pixel_index(int width, int x, int y) {
  return static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
}

bool depth_passes_stored(const OutputMergerPlan& p, float z, uint32_t stored, uint32_t* out) {
  *out = quantize_depth(clamp_depth(p, z), p.depth_stencil->format);
  return depth_compare(p, *out, stored);
}

}  // namespace

namespace {

template <Cmp kFunc, typename T>
bool cmp(T a, T b) {
  if constexpr (kFunc == Cmp::Never) return false;
  if constexpr (kFunc == Cmp::Less) return a < b;
  if constexpr (kFunc == Cmp::Equal) return a == b;
  if constexpr (kFunc == Cmp::LessEqual) return a <= b;
  if constexpr (kFunc == Cmp::Greater) return a > b;
  if constexpr (kFunc == Cmp::NotEqual) return a != b;
  if constexpr (kFunc == Cmp::GreaterEqual) return a >= b;
  return true;
}

// D24 values compare as integers (the same order as the exact floats merge_pixel compares).
template <Cmp kFunc, DepthFormat kFormat>
unsigned depth_quad(uint32_t* const rows[2], const uint32_t zq[4], unsigned mask, bool write) {
  unsigned pass = 0;
  for (int i = 0; i < 4; ++i) {
    if (!(mask & (1u << i))) continue;
    uint32_t& stored = rows[i >> 1][i & 1];
    bool ok;
    if constexpr (kFormat == DepthFormat::D32F) {
      ok = cmp<kFunc>(std::bit_cast<float>(zq[i]), std::bit_cast<float>(stored));
    } else {
      ok = cmp<kFunc>(zq[i], stored);
    }
    if (ok) {
      pass |= 1u << i;
      if (write) stored = zq[i];
    }
  }
  return pass;
}

template <DepthFormat kFormat>
DepthQuadFn depth_quad_for(Cmp func) {
  switch (func) {
    case Cmp::Never: return depth_quad<Cmp::Never, kFormat>;
    case Cmp::Less: return depth_quad<Cmp::Less, kFormat>;
    case Cmp::Equal: return depth_quad<Cmp::Equal, kFormat>;
    case Cmp::LessEqual: return depth_quad<Cmp::LessEqual, kFormat>;
    case Cmp::Greater: return depth_quad<Cmp::Greater, kFormat>;
    case Cmp::NotEqual: return depth_quad<Cmp::NotEqual, kFormat>;
    case Cmp::GreaterEqual: return depth_quad<Cmp::GreaterEqual, kFormat>;
    case Cmp::Always: break;
  }
  return depth_quad<Cmp::Always, kFormat>;
}

}  // namespace

DepthQuadFn depth_quad_function(Cmp func, DepthFormat format) {
  return format == DepthFormat::D32F ? depth_quad_for<DepthFormat::D32F>(func)
                                     : depth_quad_for<DepthFormat::D24S8>(func);
}

OutputMergerPlan make_output_merger_plan(const DrawCall& call) {
  const RasterState& s = *call.state;
  OutputMergerPlan p;
  p.target = call.target;
  p.depth_stencil = call.depth_stencil;
  const ColorFormatInfo& format = color_format_info(call.target->format);
  const bool rgba8 = call.target->format == ColorFormat::A8R8G8B8;
  p.unorm = format.bytes;
  p.saturate = format.normalized;
  p.store = format.store;
  p.luminance = format.luminance;
  p.srgb_write = p.unorm && s.srgb_write_enable;
  p.alpha_test = s.alpha_test_enable && s.alpha_func != Cmp::Always;
  p.alpha_func = s.alpha_func;
  p.alpha_ref = static_cast<float>(s.alpha_ref & 0xffu) / 255.0f;
  p.depth_test = call.depth_stencil != nullptr && s.z_enable;
  p.depth_write = p.depth_test && s.z_write_enable;
  p.depth_func = s.z_func;
  if (p.depth_test) p.depth_quad = depth_quad_function(s.z_func, call.depth_stencil->format);
  p.stencil = call.depth_stencil != nullptr && s.stencil_enable;
  p.two_sided = s.two_sided_stencil;
  p.stencil_cw = s.stencil_cw;
  p.stencil_ccw = s.stencil_ccw;
  p.stencil_ref = static_cast<uint8_t>(s.stencil_ref);
  p.stencil_mask = static_cast<uint8_t>(s.stencil_mask);
  p.stencil_write_mask = static_cast<uint8_t>(s.stencil_write_mask);
  p.blend = s.alpha_blend_enable;
  p.src = s.src_blend;
  p.dest = s.dest_blend;
  p.op = s.blend_op;
  expand_both(&p.src, &p.dest);
  if (s.separate_alpha_blend_enable) {
    p.src_alpha = s.src_blend_alpha;
    p.dest_alpha = s.dest_blend_alpha;
    p.op_alpha = s.blend_op_alpha;
    expand_both(&p.src_alpha, &p.dest_alpha);
  } else {
    p.src_alpha = p.src;
    p.dest_alpha = p.dest;
    p.op_alpha = p.op;
  }
  uint32_t bf = s.blend_factor;  // D3DCOLOR 0xAARRGGBB
  p.blend_factor[0] = unorm8_to_float(static_cast<uint8_t>(bf >> 16));
  p.blend_factor[1] = unorm8_to_float(static_cast<uint8_t>(bf >> 8));
  p.blend_factor[2] = unorm8_to_float(static_cast<uint8_t>(bf));
  p.blend_factor[3] = unorm8_to_float(static_cast<uint8_t>(bf >> 24));
  p.write_mask = s.color_write_enable & format.channels;
  p.min_z = call.viewport.min_z;
  p.max_z = call.viewport.max_z <= call.viewport.min_z ? call.viewport.min_z + 0.001f
                                                       : call.viewport.max_z;
  const PixelShader& ps = *call.pixel_shader;
  bool monotone = s.z_func == Cmp::Less || s.z_func == Cmp::LessEqual ||
                  s.z_func == Cmp::Greater || s.z_func == Cmp::GreaterEqual;
  p.early_depth = p.depth_test && monotone && !ps.writes_depth && !ps.may_discard &&
                  !p.alpha_test && !p.stencil;
  p.direct = rgba8 && !p.blend && p.write_mask == 0xf && !p.alpha_test && !p.stencil &&
             !p.srgb_write;
  p.batched = rgba8 && !p.stencil && !p.direct;
  return p;
}

bool merge_pixel(const OutputMergerPlan& p, int x, int y, const float rgba[4], float z, bool front) {
  float s[4];
  for (int c = 0; c < 4; ++c) s[c] = p.saturate ? saturate(rgba[c]) : rgba[c];

  if (p.alpha_test && !compare(p.alpha_func, s[3], p.alpha_ref)) return false;

  if (p.depth_test || p.stencil) {
    DepthStencil& ds = *p.depth_stencil;
    size_t i = pixel_index(ds.width, x, y);
    bool depth_ok = true;
    uint32_t q = 0;
    if (p.depth_test) depth_ok = depth_passes_stored(p, z, ds.depth[i], &q);
    if (p.stencil) {
      const StencilFace& face = p.two_sided && !front ? p.stencil_ccw : p.stencil_cw;
      uint8_t st = ds.stencil[i];
      bool stencil_ok = compare(face.func, static_cast<float>(p.stencil_ref & p.stencil_mask),
                                static_cast<float>(st & p.stencil_mask));
      StencilOp op = !stencil_ok ? face.fail : !depth_ok ? face.zfail : face.pass;
      uint8_t nv = stencil_op(op, st, p.stencil_ref);
      ds.stencil[i] = static_cast<uint8_t>((st & ~p.stencil_write_mask) | (nv & p.stencil_write_mask));
      if (!stencil_ok) return false;
    }
    if (!depth_ok) return false;
    if (p.depth_write) ds.depth[i] = q;
  }

  RenderTarget& rt = *p.target;
  size_t base = pixel_index(rt.width, x, y) * 4;
  float d[4];
  if (p.blend || p.write_mask != 0xf) {
    for (int c = 0; c < 4; ++c) {
      if (!p.unorm) {
        d[c] = rt.floats[base + c];
      } else {
        const uint8_t v = rt.unorm8[base + c];
        d[c] = p.srgb_write && c < 3 ? srgb_unorm8_to_linear(v) : unorm8_to_float(v);
      }
    }
  }
  float out[4];
  if (p.blend) {
    for (int c = 0; c < 4; ++c) {
      Blend fs = c == 3 ? p.src_alpha : p.src, fd = c == 3 ? p.dest_alpha : p.dest;
      BlendOp op = c == 3 ? p.op_alpha : p.op;
      out[c] = blend_op(op, s[c], blend_factor(p, fs, c, s, d), d[c], blend_factor(p, fd, c, s, d));
    }
  } else {
    for (int c = 0; c < 4; ++c) out[c] = s[c];
  }
  for (int c = 0; c < 4; ++c) {
    if (!(p.write_mask & (1u << c))) continue;
    if (p.unorm) {
      const bool srgb = p.srgb_write && c < 3;
      rt.unorm8[base + c] = srgb ? linear_to_srgb_unorm8(out[c]) : float_to_unorm8(out[c]);
    } else {
      rt.floats[base + c] = store_float_channel(p.store, out[c]);
    }
  }
  if (p.luminance && (p.write_mask & 1u)) rt.unorm8[base + 1] = rt.unorm8[base + 2] = rt.unorm8[base];
  return true;
}

uint64_t merge_batch(const OutputMergerPlan& p, const MergeBatch& b) {
  if (p.direct) return merge_batch_direct(p, b);
  if (p.batched) return merge_batch_blend(p, b);
  return merge_batch_scalar(p, b);
}

uint64_t merge_batch_direct(const OutputMergerPlan& p, const MergeBatch& b) {
  switch (p.isa) {
    case interp::Isa::Sse4:
      return sse4::merge_batch_direct(p, b);
    case interp::Isa::Avx2:
      return avx2::merge_batch_direct(p, b);
    case interp::Isa::Avx512:
      return avx512::merge_batch_direct(p, b);
    case interp::Isa::Scalar:
    case interp::Isa::Generic:
      break;
  }
  return generic::merge_batch_direct(p, b);
}

uint64_t merge_batch_blend(const OutputMergerPlan& p, const MergeBatch& b) {
  switch (p.isa) {
    case interp::Isa::Sse4: return sse4::merge_batch_blend(p, b);
    case interp::Isa::Avx2: return avx2::merge_batch_blend(p, b);
    case interp::Isa::Avx512: return avx512::merge_batch_blend(p, b);
    case interp::Isa::Scalar:
    case interp::Isa::Generic: break;
  }
  return generic::merge_batch_blend(p, b);
}

uint64_t merge_batch_scalar(const OutputMergerPlan& p, const MergeBatch& b) {
  uint64_t written = 0;
  for (int q = 0; q < b.num_quads; ++q) {
    unsigned m = static_cast<unsigned>(b.live >> (4 * q)) & 0xfu;
    if (m) written += static_cast<uint64_t>(merge_quad(p, b.x[q], b.y[q], m, b.color, b.z, q, b.front[q]));
  }
  return written;
}

int merge_quad(const OutputMergerPlan& p, int qx, int qy, unsigned live, const float* color,
               const float* z, int q, bool front) {
  int written = 0;
  for (int i = 0; i < 4; ++i) {
    if (!(live & (1u << i))) continue;
    int l = 4 * q + i;
    float rgba[4] = {color[l], color[kBatchLanes + l], color[2 * kBatchLanes + l],
                     color[3 * kBatchLanes + l]};
    written += merge_pixel(p, qx + (i & 1), qy + (i >> 1), rgba, z[l], front) ? 1 : 0;
  }
  return written;
}

}  // namespace fxr::raster
