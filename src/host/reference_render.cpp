#include "host/reference_render.h"

#include <algorithm>

#include "interp/machine.h"
#include "interp/machine_double.h"
#include "raster/reference_raster.h"

namespace fxr::host {

raster::DrawStats draw_double_reference(const ReferenceDraw& d) {
  const interp::Program& vp = d.vs->program;
  const raster::ShadedVertices& sv = *d.call->vertices;
  raster::DoubleVertices dv;
  dv.w.assign(d.vertex_count, 1.0);
  dv.varyings.assign(size_t(d.vertex_count) * sv.num_varyings, 0.0);
  interp::DoubleMachine m;
  const size_t nin = vp.input_regs.size();
  std::vector<double> in(nin * size_t(interp::kMaxLanes), 0.0);
  std::vector<const double*> in_ptrs(nin);
  for (size_t i = 0; i < nin; ++i) in_ptrs[i] = in.data() + i * size_t(interp::kMaxLanes);
  for (size_t b0 = 0; b0 < d.vertex_count; b0 += size_t(interp::kMaxLanes)) {
    const int lanes = int(std::min<size_t>(size_t(interp::kMaxLanes), d.vertex_count - b0));
    for (size_t i = 0; i < nin; ++i)
      for (int l = 0; l < lanes; ++l)
        in[i * size_t(interp::kMaxLanes) + size_t(l)] = d.vertex_input(i, b0 + size_t(l));
    uint64_t live = ~uint64_t(0);
    m.run(vp, in_ptrs.data(), lanes, &live, d.vs_samplers);
    const double* w = m.output(vp, size_t(d.position_first + 3));
    for (int l = 0; l < lanes; ++l) dv.w[b0 + size_t(l)] = w[l];
    for (size_t e = 0; e < d.vs->outputs.size(); ++e) {
      auto [first, count] = d.varying_of_output[e];
      if (first < 0) continue;
      for (int c = 0; c < count; ++c) {
        const double* o = m.output(vp, size_t(d.vs->outputs[e].first + c));
        for (int l = 0; l < lanes; ++l)
          dv.varyings[(b0 + size_t(l)) * sv.num_varyings + size_t(first + c)] = o[l];
      }
    }
  }

  const interp::Program& pp = d.ps->program;
  interp::DoubleMachine pm;
  auto shader = [&](const double* inputs, double* color) {
    std::vector<const double*> ptrs(pp.input_regs.size());
    for (size_t i = 0; i < ptrs.size(); ++i) ptrs[i] = inputs + 4 * i;
    uint64_t live = 0xf;
    pm.run(pp, ptrs.data(), 4, &live, d.ps_samplers);
    for (int c = 0; c < 4; ++c) {
      const bool written = d.color_first >= 0 && c < d.color_count;
      const double* o = written ? pm.output(pp, size_t(d.color_first + c)) : nullptr;
      for (int l = 0; l < 4; ++l) color[4 * c + l] = o ? o[l] : (c == 3 ? 1.0 : 0.0);
    }
  };
  raster::PipelineConfig config;
  config.d3d10_pixel_centers = d.d3d10_pixel_centers;
  return raster::reference_draw_double(*d.call, config, dv, shader);
}

}  // namespace fxr::host
