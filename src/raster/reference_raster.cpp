#include "raster/reference_raster.h"

#include <vector>

#include "raster/front_end.h"
#include "raster/output_merger.h"
#include "raster/thread_pool.h"

namespace fxr::raster {

namespace {

struct PixelValues {
  float z;       // interpolated screen z plus depth offset
  float b1, b2;  // perspective-correct barycentrics
};

PixelValues interpolate(const TriangleSetup& t, int x, int y) {
  float dx = static_cast<float>(x * kSubpixelOne - t.x0);
  float dy = static_cast<float>(y * kSubpixelOne - t.y0);
  float l1 = t.l1x * dx + t.l1y * dy;
  float l2 = t.l2x * dx + t.l2y * dy;
  PixelValues v;
  v.z = ((t.z0 + l1 * t.dz1) + l2 * t.dz2) + t.depth_offset;
  float f1 = t.p1x * dx + t.p1y * dy;
  float f2 = t.p2x * dx + t.p2y * dy;
  float r = 1.0f / (t.q0 + (t.qx * dx + t.qy * dy));
  v.b1 = f1 * r;
  v.b2 = f2 * r;
  return v;
}

float input_value(const PixelInput& in, const TriangleSetup& t, const float* const v[3],
                  const float* flat, uint32_t nv, const PixelValues& p, int x, int y) {
  switch (in.source) {
    case InputSource::Varying: {
      if (in.varying >= nv) return 0.0f;
      float a0 = v[0][in.varying];
      return (a0 + p.b1 * (v[1][in.varying] - a0)) + p.b2 * (v[2][in.varying] - a0);
    }
    case InputSource::Flat:
      return in.varying < nv ? flat[in.varying] : 0.0f;
    case InputSource::VPosX:
      return static_cast<float>(x);
    case InputSource::VPosY:
      return static_cast<float>(y);
    case InputSource::VFace:
      return t.front ? 1.0f : -1.0f;
    case InputSource::Constant:
      return in.constant;
  }
  return 0.0f;
}

// One quad through the pixel shader, as both references run it: the SoA inputs the caller
// fills (input i of lane l at inputs[i * kBatchLanes + l]), the colour and depth outputs.
struct QuadShading {
  explicit QuadShading(const PixelShader& shader)
      : ps(shader),
        inputs(shader.inputs.size() * kBatchLanes, 0.0f),
        color(static_cast<size_t>(4 * (shader.num_targets > 1 ? shader.num_targets : 1)) *
                  kBatchLanes,
              0.0f),
        depth(kBatchLanes, 0.0f) {}
  // Runs the covered lanes `mask`; returns the lanes still live (not discarded).
  unsigned run(unsigned mask, DrawStats* stats) {
    PixelBatch b;
    b.num_quads = 1;
    b.inputs = inputs.data();
    b.color = color.data();
    b.depth = ps.writes_depth ? depth.data() : nullptr;
    b.live = mask;
    ps.run(b, 0);
    ++stats->quads_shaded;
    return static_cast<unsigned>(b.live) & mask;
  }
  // The depth each lane tests: the shader's, or the interpolated `z`.
  const float* depths(const float* z) const { return ps.writes_depth ? depth.data() : z; }

  const PixelShader& ps;
  std::vector<float> inputs, color, depth;
};

// The reference walk, one 2x2 quad at a time over the triangle's bounding box: `f(qx, qy,
// mask)` for each quad with a covered pixel (bit l: pixel (qx + (l & 1), qy + (l >> 1))).
// Both references (float and double) walk with it, so they cover the same pixels.
template <typename QuadFn>
void for_each_covered_quad(const TriangleSetup& t, QuadFn&& f) {
  for (int qy = t.min_y & ~1; qy <= t.max_y; qy += 2) {
    for (int qx = t.min_x & ~1; qx <= t.max_x; qx += 2) {
      unsigned mask = 0;
      for (int l = 0; l < 4; ++l) {
        int x = qx + (l & 1), y = qy + (l >> 1);
        bool in_box = x >= t.min_x && x <= t.max_x && y >= t.min_y && y <= t.max_y;
        if (in_box && covers(t, x, y)) mask |= 1u << l;
      }
      if (mask != 0) f(qx, qy, mask);
    }
  }
}

}  // namespace

DrawStats reference_draw(const DrawCall& call, const PipelineConfig& config) {
  DrawStats stats;
  if (!drawable(call)) return stats;
  const uint32_t n_tris = primitive_count(call.topology, call.index_count);
  if (n_tris == 0) return stats;
  const Rect rect = draw_rect(call);
  if (rect.left >= rect.right || rect.top >= rect.bottom) return stats;

  FloatEnvironmentScope env;  // the same float environment as the pipeline's workers
  const FrontEnd fe = make_front_end(call, rect, config.d3d10_pixel_centers);
  TriangleBatch tris;
  process_primitives(fe, 0, n_tris, &tris);
  stats = tris.stats;

  const PixelShader& ps = *call.pixel_shader;
  const OutputMergerPlan om = make_output_merger_plan(call);
  const uint32_t nv = call.vertices->num_varyings;
  QuadShading q(ps);

  for (const TriangleSetup& t : tris.triangles) {
    const float* v[3] = {vertex_varyings(call, tris, t.vertex[0]),
                         vertex_varyings(call, tris, t.vertex[1]),
                         vertex_varyings(call, tris, t.vertex[2])};
    const float* flat = vertex_varyings(call, tris, t.flat_vertex);
    for_each_covered_quad(t, [&](int qx, int qy, unsigned mask) {
      float z[4];
      for (int l = 0; l < 4; ++l) {
        int x = qx + (l & 1), y = qy + (l >> 1);
        PixelValues p = interpolate(t, x, y);
        z[l] = p.z;
        for (size_t i = 0; i < ps.inputs.size(); ++i) {
          q.inputs[i * kBatchLanes + l] = input_value(ps.inputs[i], t, v, flat, nv, p, x, y);
        }
      }
      const unsigned live = q.run(mask, &stats);
      stats.pixels_written += static_cast<uint64_t>(
          merge_quad(om, qx, qy, live, q.color.data(), q.depths(z), 0, t.front));
    });
  }
  return stats;
}

}  // namespace fxr::raster

// ---- the double-precision reference ---------------------------------------------------------

namespace fxr::raster {

namespace {

// merge_pixel's blend in double (same factors, same operators).
double blend_factor_double(const OutputMergerPlan& p, Blend b, int c, const double s[4],
                           const double d[4]) {
  switch (b) {
    case Blend::Zero:
      return 0.0;
    case Blend::One:
      return 1.0;
    case Blend::SrcColor:
      return s[c];
    case Blend::InvSrcColor:
      return 1.0 - s[c];
    case Blend::SrcAlpha:
      return s[3];
    case Blend::InvSrcAlpha:
      return 1.0 - s[3];
    case Blend::DestAlpha:
      return d[3];
    case Blend::InvDestAlpha:
      return 1.0 - d[3];
    case Blend::DestColor:
      return d[c];
    case Blend::InvDestColor:
      return 1.0 - d[c];
    case Blend::SrcAlphaSat: {
      if (c == 3) return 1.0;
      double inv = 1.0 - d[3];
      return s[3] < inv ? s[3] : inv;
    }
    case Blend::BlendFactor:
      return double(p.blend_factor[c]);
    case Blend::InvBlendFactor:
      return 1.0 - double(p.blend_factor[c]);
    case Blend::BothSrcAlpha:  // expanded by make_output_merger_plan
    case Blend::BothInvSrcAlpha:
      break;
  }
  return 0.0;
}

double blend_op_double(BlendOp op, double s, double fs, double d, double fd) {
  switch (op) {
    case BlendOp::Add:
      return s * fs + d * fd;
    case BlendOp::Subtract:
      return s * fs - d * fd;
    case BlendOp::RevSubtract:
      return d * fd - s * fs;
    case BlendOp::Min:
      return s < d ? s : d;
    case BlendOp::Max:
      return s > d ? s : d;
  }
  return s;
}

double saturate_double(double x) {
  double s = x > 0.0 ? x : 0.0;  // NaN -> 0
  return s < 1.0 ? s : 1.0;
}

// Stores the double colour of a pixel merge_pixel has just written; `before` is the target's
// pixel as it was before that write (the blend's destination).
void store_double(const OutputMergerPlan& p, int x, int y, const double rgba[4],
                  const double before[4]) {
  RenderTarget& rt = *p.target;
  const size_t base =
      (static_cast<size_t>(y) * static_cast<size_t>(rt.width) + static_cast<size_t>(x)) * 4;
  double s[4], d[4], out[4];
  for (int c = 0; c < 4; ++c) {
    s[c] = p.saturate ? saturate_double(rgba[c]) : rgba[c];
    d[c] = before[c];
  }
  for (int c = 0; c < 4; ++c) {
    if (!p.blend) {
      out[c] = s[c];
      continue;
    }
    Blend fs = c == 3 ? p.src_alpha : p.src, fd = c == 3 ? p.dest_alpha : p.dest;
    BlendOp op = c == 3 ? p.op_alpha : p.op;
    out[c] = blend_op_double(op, s[c], blend_factor_double(p, fs, c, s, d), d[c],
                             blend_factor_double(p, fd, c, s, d));
  }
  for (int c = 0; c < 4; ++c) {
    if (!(p.write_mask & (1u << c))) continue;
    if (p.unorm) {
      rt.unorm8[base + c] = static_cast<uint8_t>(saturate_double(out[c]) * 255.0 + 0.5);
    } else {
      float f = static_cast<float>(out[c]);
      rt.floats[base + c] = store_float_channel(p.store, f);
    }
  }
  if (p.luminance && (p.write_mask & 1u)) rt.unorm8[base + 1] = rt.unorm8[base + 2] = rt.unorm8[base];
}

// Perspective-correct barycentrics (weights of vertices 1 and 2) of pixel (x, y) in double,
// from the triangle's exact 16.8 positions (recovered from its edge functions) and 1/w.
void barycentrics_double(const TriangleSetup& t, const double w[3], int x, int y, double* b1,
                         double* b2) {
  const double B0 = double(t.edge_dy[0] / kSubpixelOne), A0 = double(t.edge_dx[0] / kSubpixelOne);
  const double B2 = double(t.edge_dy[2] / kSubpixelOne), A2 = double(t.edge_dx[2] / kSubpixelOne);
  const double x0 = t.x0, y0 = t.y0;
  const double x1 = x0 + B0, y1 = y0 - A0;  // edge 0 runs v0 -> v1: A = y0 - y1, B = x1 - x0
  const double x2 = x0 - B2, y2 = y0 + A2;  // edge 2 runs v2 -> v0: A = y2 - y0, B = x0 - x2
  const double e = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0);
  const double dx = double(x) * kSubpixelOne - x0, dy = double(y) * kSubpixelOne - y0;
  const double l1 = ((y2 - y0) * dx + (x0 - x2) * dy) / e;
  const double l2 = ((y0 - y1) * dx + (x1 - x0) * dy) / e;
  const double q0 = 1.0 / w[0], q1 = 1.0 / w[1], q2 = 1.0 / w[2];
  const double D = q0 * (1.0 - l1 - l2) + q1 * l1 + q2 * l2;
  *b1 = l1 * q1 / D;
  *b2 = l2 * q2 / D;
}

}  // namespace

DrawStats reference_draw_double(const DrawCall& call, const PipelineConfig& config,
                                const DoubleVertices& dv, const DoublePixelShader& shader) {
  DrawStats stats;
  if (!drawable(call)) return stats;
  const uint32_t n_tris = primitive_count(call.topology, call.index_count);
  if (n_tris == 0) return stats;
  const Rect rect = draw_rect(call);
  if (rect.left >= rect.right || rect.top >= rect.bottom) return stats;
  const uint32_t nv = call.vertices->num_varyings;
  if (dv.w.size() < call.vertices->count || dv.varyings.size() < size_t{nv} * call.vertices->count)
    return stats;

  FloatEnvironmentScope env;
  const FrontEnd fe = make_front_end(call, rect, config.d3d10_pixel_centers);
  TriangleBatch tris;
  process_primitives(fe, 0, n_tris, &tris);
  stats = tris.stats;

  const PixelShader& ps = *call.pixel_shader;
  const OutputMergerPlan om = make_output_merger_plan(call);
  const size_t ni = ps.inputs.size();
  QuadShading q(ps);
  std::vector<double> dinputs(ni * 4, 0.0);
  double dcolor[16];

  for (const TriangleSetup& t : tris.triangles) {
    const float* v[3] = {vertex_varyings(call, tris, t.vertex[0]),
                         vertex_varyings(call, tris, t.vertex[1]),
                         vertex_varyings(call, tris, t.vertex[2])};
    const float* flat = vertex_varyings(call, tris, t.flat_vertex);
    // Double varyings and w where the vertex is a draw vertex of a triangle; otherwise (points,
    // lines, clipped vertices) the float barycentrics and varyings, widened.
    bool exact = t.kind == PrimitiveKind::Triangle;
    for (uint32_t r : t.vertex) exact = exact && !(r & kClippedVertexBit);
    const double* dvv[3] = {};
    double w[3] = {1.0, 1.0, 1.0};
    if (exact) {
      for (int k = 0; k < 3; ++k) {
        dvv[k] = dv.varyings.data() + size_t{t.vertex[k]} * nv;
        w[k] = dv.w[t.vertex[k]];
      }
    }
    const bool flat_exact = !(t.flat_vertex & kClippedVertexBit);
    for_each_covered_quad(t, [&](int qx, int qy, unsigned mask) {
      float z[4];
      for (int l = 0; l < 4; ++l) {
        int x = qx + (l & 1), y = qy + (l >> 1);
        PixelValues p = interpolate(t, x, y);
        z[l] = p.z;
        double b1 = p.b1, b2 = p.b2;
        if (exact) barycentrics_double(t, w, x, y, &b1, &b2);
        for (size_t i = 0; i < ni; ++i) {
          const PixelInput& in = ps.inputs[i];
          q.inputs[i * kBatchLanes + static_cast<size_t>(l)] =
              input_value(in, t, v, flat, nv, p, x, y);
          double value = q.inputs[i * kBatchLanes + static_cast<size_t>(l)];
          if (in.source == InputSource::Varying && in.varying < nv) {
            const double a0 = exact ? dvv[0][in.varying] : v[0][in.varying];
            const double a1 = exact ? dvv[1][in.varying] : v[1][in.varying];
            const double a2 = exact ? dvv[2][in.varying] : v[2][in.varying];
            value = (a0 + b1 * (a1 - a0)) + b2 * (a2 - a0);
          } else if (in.source == InputSource::Flat && in.varying < nv && flat_exact) {
            value = dv.varyings[size_t{t.flat_vertex} * nv + in.varying];
          }
          dinputs[i * 4 + static_cast<size_t>(l)] = value;
        }
      }
      const unsigned live = q.run(mask, &stats);
      shader(dinputs.data(), dcolor);
      const float* zs = q.depths(z);
      for (int l = 0; l < 4; ++l) {
        if (!(live & (1u << l))) continue;
        const int x = qx + (l & 1), y = qy + (l >> 1);
        const RenderTarget& rt = *om.target;
        const size_t at =
            (static_cast<size_t>(y) * static_cast<size_t>(rt.width) + static_cast<size_t>(x)) * 4;
        double before[4];
        for (int c = 0; c < 4; ++c)
          before[c] = om.unorm ? double(rt.unorm8[at + c]) / 255.0 : double(rt.floats[at + c]);
        const float rgba[4] = {q.color[static_cast<size_t>(l)],
                               q.color[kBatchLanes + static_cast<size_t>(l)],
                               q.color[2 * kBatchLanes + static_cast<size_t>(l)],
                               q.color[3 * kBatchLanes + static_cast<size_t>(l)]};
        if (!merge_pixel(om, x, y, rgba, zs[l], t.front)) continue;
        const double drgba[4] = {dcolor[l], dcolor[4 + l], dcolor[8 + l], dcolor[12 + l]};
        store_double(om, x, y, drgba, before);
        ++stats.pixels_written;
      }
    });
  }
  return stats;
}

}  // namespace fxr::raster
