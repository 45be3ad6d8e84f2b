// Interpreter microbenchmarks (Google Benchmark): the pixel shaders of the peer scenes
// (fill, phong_ps) run over full 64-lane batches on every ISA, so that a change to the
// interpreter is timed without the rasterizer around it. Run:
//   build/bench/fxr_microbench --benchmark_filter=Interp
// Inputs are unit vectors in random directions (the shaders normalise them), seeded.
#include <benchmark/benchmark.h>

#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fx/effect.h"
#include "interp/machine.h"
#include "raster/pipeline.h"

#ifndef FXR_SHARED_DIR
#error "FXR_SHARED_DIR names ../shared"
#endif

namespace {

using namespace fxr;

// The first pass's pixel shader of a peer effect, compiled as the renderer does.
std::unique_ptr<fx::LoweredShader> peer_pixel_shader(const std::string& effect_name) {
  fx::Diagnostics diags;
  std::shared_ptr<fx::SourceManager> sm;
  auto effect = fx::Effect::load(std::string(FXR_SHARED_DIR) + "/peers/shaders/hlsl/" + effect_name,
                                 fx::EffectOptions{}, diags, &sm);
  if (!effect) return nullptr;
  auto out = std::make_unique<fx::LoweredShader>();
  const fx::PassModel& pass = effect->techniques().front().passes.front();
  if (!effect->compile_shader(pass.pixel_shader, {}, false, out.get(), diags)) return nullptr;
  return out;
}

void run_shader(benchmark::State& state, const std::string& effect_name, interp::Isa isa) {
  raster::set_thread_float_environment();  // as on every fxr worker: FTZ and DAZ
  std::unique_ptr<fx::LoweredShader> ps = peer_pixel_shader(effect_name);
  if (!ps) {
    state.SkipWithError("the effect did not compile");
    return;
  }
  const size_t nin = ps->program.input_regs.size();
  std::vector<float> inputs(nin * interp::kMaxLanes);
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (float& v : inputs) v = g(rng);
  std::vector<const float*> ptrs(nin);
  for (size_t i = 0; i < nin; ++i) ptrs[i] = inputs.data() + i * interp::kMaxLanes;
  interp::Machine m(isa);
  for (auto _ : state) {
    uint64_t live = ~uint64_t{0};
    m.run(ps->program, ptrs.data(), interp::kMaxLanes, &live);
    benchmark::DoNotOptimize(m.output(ps->program, 0)[0]);
  }
  state.counters["ns_per_pixel"] =
      benchmark::Counter(double(interp::kMaxLanes) * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["instructions"] = double(ps->program.code.size());
}

// 128 instructions of one op over 64 lanes, each reading the inputs and the previous result
// (registers cycle through 8): the interpreter's cost per instruction for that op.
void run_op_chain(benchmark::State& state, interp::Op op, interp::Isa isa) {
  raster::set_thread_float_environment();
  interp::Program p;
  p.input_regs = {0, 1, 2};
  p.num_regs = 11;
  for (int k = 0; k < 128; ++k) {
    const uint16_t d = static_cast<uint16_t>(3 + k % 8);
    const uint16_t prev = static_cast<uint16_t>(k ? 3 + (k - 1) % 8 : 0);
    p.code.push_back(interp::Instr{op, d, prev, 1, 2});
  }
  p.output_regs = {3};
  p.finalize();
  std::vector<float> inputs(3 * interp::kMaxLanes, 0.5f);
  const float* ptrs[3] = {inputs.data(), inputs.data() + interp::kMaxLanes,
                          inputs.data() + 2 * interp::kMaxLanes};
  interp::Machine m(isa);
  for (auto _ : state) {
    uint64_t live = ~uint64_t{0};
    m.run(p, ptrs, interp::kMaxLanes, &live);
    benchmark::DoNotOptimize(m.output(p, 0)[0]);
  }
  state.counters["ns_per_instruction"] =
      benchmark::Counter(128.0 * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void register_all() {
  const struct {
    const char* name;
    interp::Isa isa;
  } isas[] = {{"scalar", interp::Isa::Scalar},
              {"sse4", interp::Isa::Sse4},
              {"avx2", interp::Isa::Avx2},
              {"avx512", interp::Isa::Avx512}};
  const struct {
    const char* name;
    interp::Op op;
  } ops[] = {{"mul", interp::Op::mul}, {"mad", interp::Op::mad},       {"max", interp::Op::max},
             {"sat", interp::Op::sat}, {"nrmrsq", interp::Op::nrmrsq}, {"pow", interp::Op::pow}};
  for (const auto& o : ops) {
    for (const auto& i : isas) {
      if (!interp::isa_supported(i.isa)) continue;
      benchmark::RegisterBenchmark(
          (std::string("InterpOp/") + o.name + "/" + i.name).c_str(),
          [op = o.op, isa = i.isa](benchmark::State& s) { run_op_chain(s, op, isa); });
    }
  }
  for (const char* fx : {"fill.fx", "phong_ps.fx"}) {
    for (const auto& i : isas) {
      if (!interp::isa_supported(i.isa)) continue;
      benchmark::RegisterBenchmark(
          (std::string("InterpPixelShader/") + fx + "/" + i.name).c_str(),
          [fx = std::string(fx), isa = i.isa](benchmark::State& s) { run_shader(s, fx, isa); });
    }
  }
}

const int registered = (register_all(), 0);

}  // namespace
