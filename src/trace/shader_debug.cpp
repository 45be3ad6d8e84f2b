#include "trace/shader_debug.h"

#include <cstring>
#include <mutex>
#include <sstream>

#include "interp/machine.h"

namespace fxr::trace {

using interp::kMaxLanes;

namespace {

// The instruction lines of a disassembly (the lines that are not `;` comments), in order.
std::vector<std::string> instruction_lines(const interp::Program& p, const fx::SourceManager* sm) {
  std::vector<std::string> out;
  std::istringstream in(p.disassemble(sm));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != ';') out.push_back(line);
  return out;
}

// Register names as the disassembler writes them: v (input), c (constant), r (temporary).
struct RegNames {
  std::vector<char> kind;
  explicit RegNames(const interp::Program& p) : kind(p.num_regs, 'r') {
    for (uint16_t r : p.input_regs) kind[r] = 'v';
    for (const interp::Program::Constant& c : p.constants) kind[c.reg] = 'c';
  }
  std::string operator()(uint16_t r) const { return std::string(1, kind[r]) + std::to_string(r); }
};

// The registers instruction `in` reads (texture coordinates and gradients for tex).
std::vector<uint16_t> reads_of(const interp::Program& p, const interp::Instr& in) {
  std::vector<uint16_t> r;
  if (in.op == interp::Op::tex) {
    const interp::TexOperands& t = p.textures[in.a];
    for (uint16_t c : t.coord)
      if (c != interp::kNoReg) r.push_back(c);
    if (t.extra != interp::kNoReg) r.push_back(t.extra);
    for (int i = 0; i < 3; ++i) {
      if (t.gx[i] != interp::kNoReg) r.push_back(t.gx[i]);
      if (t.gy[i] != interp::kNoReg) r.push_back(t.gy[i]);
    }
    return r;
  }
  const uint16_t src[3] = {in.a, in.b, in.c};
  for (int s = 0; s < interp::op_info(in.op).sources; ++s) r.push_back(src[s]);
  return r;
}

// Runs p over the lanes bound in m, one instruction at a time, recording lane `lane`.
void step_through(interp::Machine& m, const interp::Program& p, const fx::SourceManager* sm,
                  int lanes, int lane, uint64_t* live, const interp::Sampler* const* samplers,
                  ShaderDebug* out) {
  const std::vector<std::string> text = instruction_lines(p, sm);
  const RegNames name(p);
  for (size_t pc = 0; pc < p.code.size(); ++pc) {
    const interp::Instr& in = p.code[pc];
    DebugStep s;
    s.pc = pc;
    s.instruction = pc < text.size() ? text[pc] : interp::op_info(in.op).name;
    for (uint16_t r : reads_of(p, in)) s.reads.push_back(NamedValue{name(r), m.reg(r)[lane]});
    if (in.op == interp::Op::dsx || in.op == interp::Op::dsy) {
      const int q = lane & ~3;
      s.quad.push_back(
          {m.reg(in.a)[q], m.reg(in.a)[q + 1], m.reg(in.a)[q + 2], m.reg(in.a)[q + 3]});
    }
    const bool was_live = (*live >> lane) & 1u;
    m.step(p, pc, lanes, live, samplers);
    if (in.op == interp::Op::tex) {
      for (uint16_t c = 0; c < 4; ++c)
        s.writes.push_back(NamedValue{name(uint16_t(in.d + c)), m.reg(uint16_t(in.d + c))[lane]});
    } else if (in.op != interp::Op::kill) {
      s.writes.push_back(NamedValue{name(in.d), m.reg(in.d)[lane]});
    }
    s.killed = was_live && !((*live >> lane) & 1u);
    out->steps.push_back(std::move(s));
  }
  out->killed = !((*live >> lane) & 1u);
}

bool same_bits(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

void ShaderDebugRecorder::begin_draw(const host::TracedDraw& d) {
  draw_ = d;
  if (pixel_ || vertex_ >= d.call->vertices->count || !d.vertex_shader) return;
  // The vertex alone in lane 0, its inputs fetched as the render fetched them.
  const interp::Program& p = d.vertex_shader->program;
  std::vector<float> inputs(p.input_regs.size() * kMaxLanes, 0.0f);
  std::vector<const float*> ptrs(p.input_regs.size());
  for (size_t i = 0; i < p.input_regs.size(); ++i) {
    inputs[i * kMaxLanes] = d.vertex_input(vertex_, i);
    ptrs[i] = &inputs[i * kMaxLanes];
  }
  ShaderDebug run;
  run.stage = "vertex";
  run.draw = d.draw;
  run.pass = d.pass;
  run.pass_name = d.pass_name;
  run.primitive = vertex_;
  interp::Machine m(interp::Isa::Scalar);
  m.begin_steps(p, ptrs.data());
  uint64_t live = ~uint64_t{0};
  step_through(m, p, d.sources, 1, 0, &live, d.vertex_samplers, &run);
  // Compare with what the render stored: the position and the varyings (host/renderer.cpp).
  const raster::ShadedVertices& sv = *d.call->vertices;
  bool same = true;
  uint32_t varying = 0;
  for (const fx::ShaderSignatureEntry& o : d.vertex_shader->outputs) {
    for (int c = 0; c < o.components; ++c) {
      const float v = m.output(p, size_t(o.first + c))[0];
      run.outputs.push_back(NamedValue{o.semantic + "." + "xyzw"[(o.component + c) & 3], v});
      if (o.semantic == "POSITION0") {
        same = same && c < 4 && same_bits(v, sv.position[4 * size_t(vertex_) + size_t(c)]);
      } else {
        same = same &&
               same_bits(v, sv.varyings[size_t(vertex_) * sv.num_varyings + varying + uint32_t(c)]);
      }
    }
    if (o.semantic != "POSITION0") varying += uint32_t(o.components);
  }
  run.matches_render = same;
  runs_.push_back(std::move(run));
}

void ShaderDebugRecorder::batch(const raster::BatchEvent& e) {
  if (!pixel_ || !draw_.pixel_shader) return;
  for (int q = 0; q < e.num_quads; ++q) {
    const int dx = x_ - e.quad_x[q], dy = y_ - e.quad_y[q];
    if (dx < 0 || dx > 1 || dy < 0 || dy > 1) continue;
    const int lane = dx + 2 * dy;
    const unsigned covered = unsigned(e.covered >> (4 * q)) & 0xfu;
    if (!(covered >> lane & 1u)) continue;
    // The quad alone in lanes 0..3, with the inputs the render's batch gave it.
    const interp::Program& p = draw_.pixel_shader->program;
    std::vector<float> inputs(p.input_regs.size() * kMaxLanes, 0.0f);
    std::vector<const float*> ptrs(p.input_regs.size());
    for (size_t i = 0; i < p.input_regs.size(); ++i) {
      for (int l = 0; l < 4 && i < e.num_inputs; ++l)
        inputs[i * kMaxLanes + size_t(l)] = e.inputs[i * raster::kBatchLanes + size_t(4 * q + l)];
      ptrs[i] = &inputs[i * kMaxLanes];
    }
    ShaderDebug run;
    run.stage = "pixel";
    run.draw = draw_.draw;
    run.pass = draw_.pass;
    run.pass_name = draw_.pass_name;
    run.primitive = e.quad_triangle[q]->primitive;
    run.x = x_;
    run.y = y_;
    run.lane = lane;
    run.helper_lanes = ~covered & 0xfu;
    interp::Machine m(interp::Isa::Scalar);
    m.begin_steps(p, ptrs.data());
    uint64_t live = covered;
    step_through(m, p, draw_.sources, 4, lane, &live, draw_.pixel_samplers, &run);
    bool same = run.killed == !((e.live >> (4 * q + lane)) & 1u);
    for (const fx::ShaderSignatureEntry& o : draw_.pixel_shader->outputs) {
      for (int c = 0; c < o.components; ++c) {
        const float v = m.output(p, size_t(o.first + c))[lane];
        run.outputs.push_back(NamedValue{o.semantic + "." + "xyzw"[(o.component + c) & 3], v});
        if (o.semantic == "COLOR0" && c < 4 && !run.killed)
          same =
              same && same_bits(v, e.color[size_t(c) * raster::kBatchLanes + size_t(4 * q + lane)]);
        if (o.semantic == "DEPTH0" && e.shader_depth && !run.killed)
          same = same && same_bits(v, e.depth[4 * q + lane]);
      }
    }
    run.matches_render = same;
    runs_.push_back(std::move(run));
  }
}

}  // namespace fxr::trace
