#include "host/renderer.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "host/fixed_function.h"
#include "host/reference_render.h"
#include "host/script.h"
#include "raster/fog.h"
#include "interp/approximate.h"

namespace fxr::host {

using raster::kBatchLanes;
using scene::Mat4;

Camera default_camera(int width, int height) {
  Camera c;
  c.view = scene::look_at_lh({0.0f, 0.0f, -3.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f});
  c.projection = scene::perspective_fov_lh(45.0f * scene::kPi / 180.0f, float(width) / float(height), 0.1f, 100.0f);
  return c;
}

Renderer::Renderer(const RenderSettings& s)
    : settings_(s),
      pipeline_(raster::PipelineConfig{s.threads, s.tile_size, s.d3d10_pixel_centers, s.isa}),
      target_(s.width, s.height, s.color_format),
      depth_(s.width, s.height, s.depth_format) {
  for (unsigned i = 0; i < pipeline_.threads(); ++i) machines_.push_back(std::make_unique<interp::Machine>(s.isa));
  clear();
}

Renderer::~Renderer() = default;

// In bands of rows on the pipeline's workers: a frame's clear is memory bound, and one thread
// alone does not reach the bandwidth two do.
void Renderer::clear() {
  constexpr int kBandRows = 64;
  const int rows = std::max(target_.height, depth_.height);
  const size_t bands = size_t((rows + kBandRows - 1) / kBandRows);
  pipeline_.parallel_for(bands, [&](size_t band, unsigned) {
    const int y0 = int(band) * kBandRows, y1 = y0 + kBandRows;
    target_.clear_rows(settings_.clear_color, y0, y1);
    depth_.clear_rows(settings_.clear_depth, 0, y0, y1);
  });
}

namespace {

uint64_t hash_parameters(const fx::Effect& e) {
  uint64_t h = 1469598103934665603ull;
  for (const fx::Parameter& p : e.parameters()) {
    for (float f : p.value) {
      uint32_t u;
      std::memcpy(&u, &f, 4);
      h = (h ^ u) * 1099511628211ull;
    }
    h = (h ^ 0xff) * 1099511628211ull;
  }
  return h;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A mesh stream by semantic: pointer to `n` floats per vertex and how many there are.
struct Stream {
  const float* data = nullptr;
  int stride = 0;  // floats per vertex
};

Stream mesh_stream(const scene::Mesh& m, const std::string& semantic) {
  auto is = [&](const char* s) { return semantic == s; };
  if (is("POSITION0") && !m.positions.empty()) return {&m.positions[0].x, 3};
  if (is("NORMAL0") && !m.normals.empty()) return {&m.normals[0].x, 3};
  if (is("TANGENT0") && !m.tangents.empty()) return {&m.tangents[0].x, 4};
  if (is("BINORMAL0") && !m.binormals.empty()) return {&m.binormals[0].x, 3};
  if (is("TEXCOORD0") && !m.texcoords0.empty()) return {m.texcoords0.data(), 2};
  if (is("TEXCOORD1") && !m.texcoords1.empty()) return {m.texcoords1.data(), 2};
  if (is("COLOR0") && !m.colors.empty()) return {&m.colors[0].x, 4};
  if (is("COLOR1") && !m.colors1.empty()) return {&m.colors1[0].x, 4};
  return {};
}

// Component `component` of vertex v of a stream, with D3D9's default fill (0, 0, 0, 1).
float fetched_value(const Stream& s, int component, size_t v) {
  if (s.data && component < s.stride) return s.data[v * size_t(s.stride) + size_t(component)];
  return component == 3 ? 1.0f : 0.0f;
}

// "NORMAL0.y": a signature entry's component, as traces name it.
std::string component_name(const std::string& semantic, int component) {
  return semantic + "." + "xyzw"[component & 3];
}

}  // namespace

std::shared_ptr<const fx::LoweredShader> Renderer::compile(const fx::Effect& effect,
                                                           const fx::CompileExpr* target,
                                                           const std::vector<std::string>& keep,
                                                           fx::Diagnostics& diags) {
  uint64_t h = hash_parameters(effect);
  for (const std::string& s : keep)
    for (char c : s) h = (h ^ uint8_t(c)) * 1099511628211ull;
  auto key = std::make_tuple(effect.serial(), static_cast<const void*>(target), h);
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  auto out = std::make_shared<fx::LoweredShader>();
  if (!effect.compile_shader(target, keep, false, out.get(), diags)) return nullptr;
  if (settings_.precision == Precision::Fast) interp::approximate_transcendentals(&out->program);
  // Bounded cache: specialisations of animated parameters would otherwise accumulate.
  if (cache_.size() > 256) cache_.clear();
  return cache_[key] = std::move(out);
}

void Renderer::apply_pass_states(const fx::PassModel& pass, raster::RasterState* rs) {
  using fx::StateClass;
  for (const fx::StateValue& sv : pass.states) {
    if (sv.info->cls != StateClass::Render) continue;
    uint32_t v = sv.value;
    float f;
    std::memcpy(&f, &v, 4);
    switch (sv.info->d3d_id) {
      case 7: rs->z_enable = v != 0; break;  // D3DRS_ZENABLE (D3DZB_TRUE = 1, USEW = 2)
      case 8: rs->fill_mode = raster::FillMode(v); break;
      case 9: rs->shade_mode = v == 1 ? raster::ShadeMode::Flat : raster::ShadeMode::Gouraud; break;
      case 14: rs->z_write_enable = v != 0; break;
      case 15: rs->alpha_test_enable = v != 0; break;
      case 19: rs->src_blend = raster::Blend(v); break;
      case 20: rs->dest_blend = raster::Blend(v); break;
      case 22: rs->cull_mode = raster::Cull(v); break;
      case 23: rs->z_func = raster::Cmp(v); break;
      case 24: rs->alpha_ref = v & 0xff; break;
      case 25: rs->alpha_func = raster::Cmp(v); break;
      case 27: rs->alpha_blend_enable = v != 0; break;
      case 28: rs->fog.enable = v != 0; break;
      case 34: rs->fog.color = v; break;
      case 35: rs->fog.table_mode = raster::FogMode(v & 3); break;
      case 36: rs->fog.start = f; break;
      case 37: rs->fog.end = f; break;
      case 38: rs->fog.density = f; break;
      case 48: rs->fog.range = v != 0; break;
      case 140: rs->fog.vertex_mode = raster::FogMode(v & 3); break;
      case 52: rs->stencil_enable = v != 0; break;
      case 53: rs->stencil_cw.fail = raster::StencilOp(v); break;
      case 54: rs->stencil_cw.zfail = raster::StencilOp(v); break;
      case 55: rs->stencil_cw.pass = raster::StencilOp(v); break;
      case 56: rs->stencil_cw.func = raster::Cmp(v); break;
      case 57: rs->stencil_ref = v; break;
      case 58: rs->stencil_mask = v; break;
      case 59: rs->stencil_write_mask = v; break;
      case 136: rs->clipping = v != 0; break;
      case 152: rs->clip_plane_enable = v; break;
      case 168: rs->color_write_enable = v; break;
      case 171: rs->blend_op = raster::BlendOp(v); break;
      case 174: rs->scissor_test_enable = v != 0; break;
      case 175: rs->slope_scale_depth_bias = f; break;
      case 185: rs->two_sided_stencil = v != 0; break;
      case 186: rs->stencil_ccw.fail = raster::StencilOp(v); break;
      case 187: rs->stencil_ccw.zfail = raster::StencilOp(v); break;
      case 188: rs->stencil_ccw.pass = raster::StencilOp(v); break;
      case 189: rs->stencil_ccw.func = raster::Cmp(v); break;
      case 193: rs->blend_factor = v; break;
      case 194: rs->srgb_write_enable = v != 0; break;
      case 195: rs->depth_bias = f; break;
      case 206: rs->separate_alpha_blend_enable = v != 0; break;
      case 207: rs->src_blend_alpha = raster::Blend(v); break;
      case 208: rs->dest_blend_alpha = raster::Blend(v); break;
      case 209: rs->blend_op_alpha = raster::BlendOp(v); break;
      default: break;  // fixed-function vertex and texture states: host/fixed_function.h
    }
  }
}

Renderer::SavedValues Renderer::bind_item(fx::Effect& effect, const DrawItem& item, const Camera& camera) {
  // Per-draw parameter values and semantics.
  SavedValues saved;
  for (const auto& [name, value] : item.parameters) {
    fx::Parameter* p = effect.find_parameter(name);
    if (!p || int(value.size()) != p->type.total_components()) continue;
    saved.emplace_back(p, p->value);
    p->value = value;
  }
  FrameContext ctx;
  ctx.world = item.world;
  ctx.view = camera.view;
  ctx.projection = camera.projection;
  ctx.viewport_width = settings_.width;
  ctx.viewport_height = settings_.height;
  ctx.time = time;
  ctx.elapsed = elapsed;
  ctx.frame = frame;
  ctx.lights = lights;
  std::vector<std::string> unknown, warnings;
  bind_semantics(effect, ctx, &unknown, &warnings);
  for (const std::string& u : unknown)
    if (std::find(unknown_semantics.begin(), unknown_semantics.end(), u) == unknown_semantics.end())
      unknown_semantics.push_back(u);
  for (const std::string& w : warnings)
    if (std::find(semantic_warnings.begin(), semantic_warnings.end(), w) == semantic_warnings.end())
      semantic_warnings.push_back(w);
  return saved;
}

void Renderer::restore_item(const SavedValues& saved) {
  for (auto& [p, v] : saved) p->value = v;
}

bool Renderer::draw(fx::Effect& effect, const fx::TechniqueModel& technique, const std::vector<DrawItem>& items,
                    const Camera& camera, fx::Diagnostics& diags, FrameStats* stats) {
  if (technique_is_scripted(technique)) return draw_scripted(effect, technique, items, camera, diags, stats);
  // The items' passes are queued and rasterized together at the end (QueuedDraw); the
  // double-precision reference and traced draws draw one by one.
  defer_ = settings_.precision != Precision::DoubleReference && !trace_;
  bool all_ok = true;
  for (size_t item_index = 0; item_index < items.size(); ++item_index) {
    const DrawItem& item = items[item_index];
    SavedValues saved = bind_item(effect, item, camera);
    raster::RasterState state;  // device defaults at the start of the technique
    FixedFunctionState ffp;     // and the host's transforms
    ffp.world = item.world;
    ffp.view = camera.view;
    ffp.projection = camera.projection;
    bool ok = true;
    for (size_t pass_index = 0; pass_index < technique.passes.size(); ++pass_index) {
      const fx::PassModel& pass = technique.passes[pass_index];
      apply_pass_states(pass, &state);
      apply_fixed_function_states(pass, &ffp);
      if (!draw_pass(effect, pass, item, state, ffp, diags, stats, int(item_index), int(pass_index))) {
        ok = false;
        break;
      }
    }
    restore_item(saved);
    if (!ok) {
      all_ok = false;  // the items before it are drawn, as when drawing one by one
      break;
    }
  }
  draw_queued(stats);
  defer_ = false;
  return all_ok;
}

raster::ShadedVertices Renderer::take_vertices() {
  if (spare_vertices_.empty()) return {};
  raster::ShadedVertices v = std::move(spare_vertices_.back());
  spare_vertices_.pop_back();
  return v;
}

void Renderer::recycle_vertices(raster::ShadedVertices&& v) {
  constexpr size_t kMaxSpare = 8;  // a frame's passes; more would only hold memory
  if (spare_vertices_.size() < kMaxSpare) spare_vertices_.push_back(std::move(v));
}

void Renderer::draw_queued(FrameStats* stats) {
  if (queued_.empty()) return;
  std::vector<raster::DrawCall> calls;
  calls.reserve(queued_.size());
  for (const std::unique_ptr<QueuedDraw>& q : queued_) calls.push_back(q->call);
  auto t0 = std::chrono::steady_clock::now();
  const raster::DrawStats ds = pipeline_.draw(std::span<const raster::DrawCall>(calls));
  if (stats) {
    stats->raster_ms += ms_since(t0);
    stats->raster += ds;
  }
  for (const std::unique_ptr<QueuedDraw>& q : queued_) recycle_vertices(std::move(q->vertices));
  queued_.clear();
  queued_floats_ = 0;
}

void Renderer::set_textures(const fx::Effect& effect, std::shared_ptr<const texture::EffectTextures> textures) {
  textures_ = EffectTexturesSlot{effect.serial(), std::move(textures)};
}

void Renderer::set_texture_overrides(const std::vector<texture::TextureOverride>& overrides) {
  bool same = overrides.size() == settings_.textures.size();
  for (size_t i = 0; same && i < overrides.size(); ++i)
    same = overrides[i].name == settings_.textures[i].name && overrides[i].path == settings_.textures[i].path;
  if (same) return;
  settings_.textures = overrides;
  textures_ = EffectTexturesSlot{};
}

const texture::EffectTextures* Renderer::textures_for(const fx::Effect& effect, fx::Diagnostics& diags) {
  if (textures_.effect == effect.serial()) return textures_.textures.get();
  // The effect's own file (source 1) is the folder texture names are resolved in.
  std::string path;
  std::error_code ec;
  if (effect.sources().file_count() > 1 && std::filesystem::is_regular_file(effect.sources().name(1), ec))
    path = effect.sources().name(1);
  auto t = texture::EffectTextures::load(effect, path, settings_.textures, diags);
  if (!t) return nullptr;
  set_textures(effect, std::move(t));
  return textures_.textures.get();
}

// The samplers of the fixed-function texture stages that run (up to the first ColorOp DISABLE).
bool Renderer::fixed_function_samplers(const fx::Effect& effect, const fx::PassModel& pass, const FixedFunctionState& ffp,
                                       fx::Diagnostics& diags,
                                       std::vector<std::unique_ptr<texture::TextureSampler>>* owned,
                                       FixedFunctionSamplers* out) {
  for (int i = 0; i < 8 && ffp.stages[i].color_op != 1; ++i) {
    const fx::Parameter* param = ffp.stages[i].texture;
    if (!param) continue;
    const texture::EffectTextures* textures = textures_for(effect, diags);
    if (!textures) return false;
    std::shared_ptr<const texture::Texture> tex = textures->texture(param);
    if (render_targets_ && render_targets_->effect_serial() == effect.serial()) {  // a render target's contents
      const auto& written = render_targets_->textures();
      if (auto it = written.find(param->decl); it != written.end()) tex = it->second;
    }
    if (!tex) continue;  // a texture parameter without texels: the stage has nothing bound
    if (tex->type != texture::TextureType::Tex2D) {
      diags.error("E9005", pass.loc, "pass '" + pass.name + "' binds the non-2D texture '" + param->name +
                                     "' to fixed-function stage " + std::to_string(i) + "; only 2D textures are implemented");
      return false;
    }
    owned->push_back(std::make_unique<texture::TextureSampler>(tex, ffp.stages[i].sampler));
    out->stage[i] = owned->back().get();
  }
  return true;
}

bool Renderer::draw_fixed_function_pass(fx::Effect& effect, const fx::PassModel& pass, const DrawItem& item,
                                        const raster::RasterState& state, const FixedFunctionState& ffp,
                                        fx::Diagnostics& diags, FrameStats* stats) {
  if (settings_.precision == Precision::DoubleReference) {
    diags.error("E9005", pass.loc, "pass '" + pass.name + "' has no shaders; the double-precision reference "
                                   "draws only shader passes");
    return false;
  }
  const scene::Mesh& mesh = *item.mesh;
  FixedFunctionDraw d;
  d.ffp = &ffp;
  d.state = &state;
  d.vertices.count = uint32_t(mesh.vertex_count());
  d.vertices.position = mesh.positions.empty() ? nullptr : &mesh.positions[0].x;
  d.vertices.diffuse = mesh.colors.empty() ? nullptr : &mesh.colors[0].x;
  d.vertices.specular = mesh.colors1.empty() ? nullptr : &mesh.colors1[0].x;
  d.vertices.normal = mesh.normals.empty() ? nullptr : &mesh.normals[0].x;
  d.vertices.texcoords[0] = mesh.texcoords0.empty() ? nullptr : mesh.texcoords0.data();
  d.vertices.texcoords[1] = mesh.texcoords1.empty() ? nullptr : mesh.texcoords1.data();
  d.indices = mesh.indices.empty() ? nullptr : mesh.indices.data();
  d.index_count = uint32_t(mesh.indices.empty() ? mesh.vertex_count() : mesh.indices.size());
  std::vector<std::unique_ptr<texture::TextureSampler>> samplers;
  if (!fixed_function_samplers(effect, pass, ffp, diags, &samplers, &d.samplers)) return false;
  // The script's targets when one is set (host/script.h); a depth buffer smaller than the
  // target is not used (as in draw_pass).
  d.target = color_target_ ? color_target_ : &target_;
  d.depth_stencil = depth_target_ ? depth_target_ : &depth_;
  if (d.depth_stencil->width < d.target->width || d.depth_stencil->height < d.target->height) d.depth_stencil = nullptr;
  d.viewport = raster::Viewport{0, 0, d.target->width, d.target->height, 0.0f, 1.0f};
  draw_queued(stats);  // fixed-function passes draw at once, after the queued draws
  auto t0 = std::chrono::steady_clock::now();
  raster::DrawStats ds;
  if (!draw_fixed_function(pipeline_, d, pass.loc, diags, &ds)) return false;
  if (stats) {
    stats->raster_ms += ms_since(t0);
    stats->raster += ds;
  }
  return true;
}

bool Renderer::draw_pass(fx::Effect& effect, const fx::PassModel& pass, const DrawItem& item,
                         const raster::RasterState& state, const FixedFunctionState& ffp, fx::Diagnostics& diags,
                         FrameStats* stats, int item_index, int pass_index) {
  if (!pass.vertex_shader && !pass.pixel_shader) return draw_fixed_function_pass(effect, pass, item, state, ffp, diags, stats);
  if (!pass.vertex_shader) {
    diags.error("E9005", pass.loc, "pass '" + pass.name + "' has a pixel shader but no vertex shader; fixed-function "
                                   "vertex processing with a pixel shader is not implemented");
    return false;
  }
  // No pixel shader: the fixed-function pixel stage (host/fixed_function.h) reads the vertex
  // shader's COLOR0/COLOR1/TEXCOORDn/FOG outputs.
  const bool ffp_pixel = !pass.pixel_shader;
  if (ffp_pixel && settings_.precision == Precision::DoubleReference) {
    diags.error("E9005", pass.loc, "pass '" + pass.name + "' has no pixel shader; the double-precision reference "
                                   "draws only shader passes");
    return false;
  }
  if (ffp_pixel && !check_fixed_function_state(ffp, pass.loc, diags)) return false;
  auto t0 = std::chrono::steady_clock::now();
  std::shared_ptr<const fx::LoweredShader> ps_ref =
      ffp_pixel ? nullptr : compile(effect, pass.pixel_shader, {}, diags);
  const fx::LoweredShader* ps = ps_ref.get();
  if (!ffp_pixel && !ps) return false;
  // The fog stage (raster/fog.h): none for shader model 3; pixel fog from w when an effect
  // state set a projection that is not affine (the host's camera is not a device transform
  // for shader passes); vertex fog from the vertex shader's FOG output, kept only then.
  fx::ShaderProfile vs_profile, ps_profile;
  fx::parse_profile(pass.vertex_shader->profile, &vs_profile);
  if (!ffp_pixel) fx::parse_profile(pass.pixel_shader->profile, &ps_profile);
  const raster::FogPlan fog = raster::make_fog_plan(
      state.fog, vs_profile.major >= 3 || (!ffp_pixel && ps_profile.major >= 3),
      !ffp.projection_set || raster::projection_is_affine(ffp.projection.m));
  if (fog.source != raster::FogSource::Off && settings_.precision == Precision::DoubleReference) {
    diags.error("E9005", pass.loc, "pass '" + pass.name + "' uses fog; the double-precision reference has no fog stage");
    return false;
  }
  // POSITION0 is always kept; naming it keeps the list non-empty (empty means "keep all"),
  // so a pixel shader that reads nothing drops every other output.
  std::vector<std::string> needed = {"POSITION0"};
  if (ps) {
    for (const fx::ShaderSignatureEntry& e : ps->inputs) needed.push_back(e.semantic);
  } else {
    needed.insert(needed.end(), {"COLOR0", "COLOR1"});
    for (int i = 0; i < 8 && ffp.stages[i].color_op != 1; ++i)
      if (ffp.stages[i].texture) needed.push_back("TEXCOORD" + std::to_string(ffp.stages[i].texcoord_index & 7));
  }
  if (fog.source == raster::FogSource::Vertex) needed.push_back("FOG0");
  std::shared_ptr<const fx::LoweredShader> vs_ref =
      compile(effect, pass.vertex_shader, needed, diags);
  const fx::LoweredShader* vs = vs_ref.get();
  if (!vs) return false;
  last_vs_ = vs;
  last_ps_ = ps;
  if (stats) stats->compile_ms += ms_since(t0);
  // The samplers of this draw, with the sampler states' current values.
  const texture::EffectTextures* textures = textures_for(effect, diags);
  if (!textures) return false;
  texture::BoundSamplers vs_samplers, ps_samplers;
  const texture::EffectTextures::Written* written =
      render_targets_ && render_targets_->effect_serial() == effect.serial() ? &render_targets_->textures() : nullptr;
  textures->bind(effect, *vs, &vs_samplers, &diags, written);
  if (ps) textures->bind(effect, *ps, &ps_samplers, &diags, written);
  std::vector<std::unique_ptr<texture::TextureSampler>> ffp_owned;
  FixedFunctionSamplers ffp_samplers;
  if (ffp_pixel && !fixed_function_samplers(effect, pass, ffp, diags, &ffp_owned, &ffp_samplers)) return false;
  const interp::Sampler* const* vs_table = vs_samplers.data();
  const interp::Sampler* const* ps_table = ps_samplers.data();

  // ---- vertex stage ----
  auto t1 = std::chrono::steady_clock::now();
  const scene::Mesh& mesh = *item.mesh;
  const uint32_t nv = uint32_t(mesh.vertex_count());
  raster::ShadedVertices sv = take_vertices();
  sv.count = nv;
  int pos_first = -1;
  std::vector<std::pair<int, int>> varying_of_output;  // output entry -> (first varying, count)
  uint32_t nvary = 0;
  for (const fx::ShaderSignatureEntry& o : vs->outputs) {
    if (o.semantic == "POSITION0") {
      pos_first = o.first;
      varying_of_output.emplace_back(-1, 0);
      continue;
    }
    varying_of_output.emplace_back(int(nvary), o.components);
    nvary += uint32_t(o.components);
  }
  sv.num_varyings = nvary;
  // Every element is written below (the position's four components and every varying of
  // every vertex), so a reused buffer is only resized; without a position output it is zeroed.
  if (pos_first >= 0) {
    sv.position.resize(size_t(nv) * 4);
  } else {
    sv.position.assign(size_t(nv) * 4, 0.0f);
  }
  sv.varyings.resize(size_t(nv) * nvary);
  struct InputFetch {
    Stream stream;
    int component;
  };
  std::vector<InputFetch> fetch(vs->program.input_regs.size());
  for (const fx::ShaderSignatureEntry& e : vs->inputs) {
    Stream s = mesh_stream(mesh, e.semantic);
    for (int c = 0; c < e.components; ++c) fetch[size_t(e.first + c)] = InputFetch{s, e.component + c};
  }
  const size_t kVertexTask = 1024;
  size_t tasks = (nv + kVertexTask - 1) / kVertexTask;
  pipeline_.parallel_for(tasks, [&](size_t task, unsigned worker) {
    interp::Machine& m = *machines_[worker];
    alignas(64) float inputs[64][kBatchLanes];
    const size_t nin = fetch.size();
    std::vector<const float*> in_ptrs(nin);
    std::vector<float> heap;
    float(*in)[kBatchLanes] = inputs;
    if (nin > 64) {
      heap.assign(nin * kBatchLanes, 0.0f);
      in = reinterpret_cast<float(*)[kBatchLanes]>(heap.data());
    }
    for (size_t i = 0; i < nin; ++i) in_ptrs[i] = in[i];
    size_t begin = task * kVertexTask, end = std::min<size_t>(nv, begin + kVertexTask);
    for (size_t b0 = begin; b0 < end; b0 += kBatchLanes) {
      int lanes = int(std::min<size_t>(kBatchLanes, end - b0));
      for (size_t i = 0; i < nin; ++i) {
        const InputFetch& f = fetch[i];
        for (int l = 0; l < lanes; ++l) {
          in[i][l] = fetched_value(f.stream, f.component, b0 + size_t(l));
        }
        for (int l = lanes; l < kBatchLanes; ++l) in[i][l] = 0.0f;
      }
      uint64_t live = ~uint64_t(0);
      m.run(vs->program, in_ptrs.data(), lanes, &live, vs_table);
      for (int c = 0; c < 4; ++c) {
        const float* o = m.output(vs->program, size_t(pos_first + c));
        for (int l = 0; l < lanes; ++l) sv.position[(b0 + size_t(l)) * 4 + size_t(c)] = o[l];
      }
      for (size_t e = 0; e < vs->outputs.size(); ++e) {
        auto [first, count] = varying_of_output[e];
        if (first < 0) continue;
        for (int c = 0; c < count; ++c) {
          const float* o = m.output(vs->program, size_t(vs->outputs[e].first + c));
          for (int l = 0; l < lanes; ++l) sv.varyings[(b0 + size_t(l)) * nvary + size_t(first + c)] = o[l];
        }
      }
    }
  });
  if (stats) stats->vertex_ms += ms_since(t1);
  const uint32_t pixel_fog_first = raster::append_fog_varyings(fog, &sv);
  if (sv.num_varyings > uint32_t(raster::kMaxVaryings)) {
    diags.error("E5002", pass.loc, "pass '" + pass.name + "' interpolates " + std::to_string(sv.num_varyings) +
                                   " scalars (vertex shader outputs and fog); at most " +
                                   std::to_string(raster::kMaxVaryings) + " are supported");
    return false;
  }

  // ---- link: pixel shader inputs from vertex outputs by semantic ----
  raster::PixelShader pshader;
  // Vertex shader output `semantic` component `comp` as an input (fill: unwritten).
  auto vertex_output = [&](const std::string& semantic, int comp, float fill, bool flat) {
    raster::PixelInput pi;
    pi.source = raster::InputSource::Constant;
    pi.constant = fill;
    for (size_t o = 0; o < vs->outputs.size(); ++o) {
      const fx::ShaderSignatureEntry& out = vs->outputs[o];
      if (out.semantic != semantic || comp >= out.components) continue;
      pi.source = flat ? raster::InputSource::Flat : raster::InputSource::Varying;
      pi.varying = uint16_t(varying_of_output[o].first + comp);
    }
    return pi;
  };
  int color_first = -1, color_count = 0, depth_out = -1;  // the pixel shader's outputs
  if (ffp_pixel) {
    // Unwritten colours read as the fixed-function vertex defaults (diffuse 1, specular 0).
    pshader = fixed_function_pixel_stage(ffp, state, fog, ffp_samplers);
    const FixedFunctionLayout layout = fixed_function_layout(ffp_samplers);
    const bool flat = state.shade_mode == raster::ShadeMode::Flat;
    for (int c = 0; c < 4; ++c) {
      pshader.inputs[kFfpDiffuse + uint32_t(c)] = vertex_output("COLOR0", c, 1.0f, flat);
      pshader.inputs[kFfpSpecular + uint32_t(c)] = vertex_output("COLOR1", c, 0.0f, flat);
    }
    for (int i = 0; i < 8; ++i) {
      if (!ffp_samplers.stage[i]) continue;
      const std::string tc = "TEXCOORD" + std::to_string(ffp.stages[i].texcoord_index & 7);
      for (int c = 0; c < 2; ++c) pshader.inputs[layout.texcoord[i] + uint32_t(c)] = vertex_output(tc, c, 0.0f, false);
    }
    for (int k = 0; k < fog.varyings(); ++k) {
      raster::PixelInput& pi = pshader.inputs[layout.fog + uint32_t(k)];
      if (fog.source == raster::FogSource::Vertex) {
        pi = vertex_output("FOG0", 0, 1.0f, false);
      } else {
        pi.source = raster::InputSource::Varying;
        pi.varying = uint16_t(pixel_fog_first + uint32_t(k));
      }
    }
  } else {
    pshader.inputs.resize(ps->program.input_regs.size());
    for (const fx::ShaderSignatureEntry& e : ps->inputs) {
      for (int c = 0; c < e.components; ++c) {
        raster::PixelInput pi;
        int comp = e.component + c;
        if (e.semantic == "VPOS0") {
          pi.source = comp == 0 ? raster::InputSource::VPosX : comp == 1 ? raster::InputSource::VPosY
                                                                        : raster::InputSource::Constant;
        } else if (e.semantic == "VFACE0") {
          pi.source = raster::InputSource::VFace;
        } else {
          pi.source = raster::InputSource::Constant;
          pi.constant = comp == 3 ? 1.0f : 0.0f;
          for (size_t o = 0; o < vs->outputs.size(); ++o) {
            const fx::ShaderSignatureEntry& out = vs->outputs[o];
            if (out.semantic != e.semantic || comp >= out.components) continue;
            bool flat = state.shade_mode == raster::ShadeMode::Flat && e.semantic.rfind("COLOR", 0) == 0;
            pi.source = flat ? raster::InputSource::Flat : raster::InputSource::Varying;
            pi.varying = uint16_t(varying_of_output[o].first + comp);
          }
        }
        pshader.inputs[size_t(e.first + c)] = pi;
      }
    }
    // The fog stage's inputs follow the shader's: the FOG output's varying (unwritten: 1, no
    // fog) or the appended clip z and w.
    const size_t fog_input = pshader.inputs.size();
    for (int k = 0; k < fog.varyings(); ++k) {
      raster::PixelInput pi;
      pi.varying = uint16_t(pixel_fog_first + uint32_t(k));
      if (fog.source == raster::FogSource::Vertex) {
        pi.source = raster::InputSource::Constant;
        pi.constant = 1.0f;
        for (size_t o = 0; o < vs->outputs.size(); ++o)
          if (vs->outputs[o].semantic == "FOG0") {
            pi.source = raster::InputSource::Varying;
            pi.varying = uint16_t(varying_of_output[o].first);
          }
      }
      pshader.inputs.push_back(pi);
    }
    for (const fx::ShaderSignatureEntry& o : ps->outputs) {
      if (o.semantic == "COLOR0") {
        color_first = o.first;
        color_count = o.components;
      } else if (o.semantic == "DEPTH0") {
        depth_out = o.first;
      }
    }
    pshader.num_targets = 1;
    pshader.writes_depth = depth_out >= 0;
    pshader.may_discard = ps->program.uses_kill;
    const interp::Program* prog = &ps->program;
    pshader.run = [this, prog, color_first, color_count, depth_out, ps_table, fog, fog_input](raster::PixelBatch& b,
                                                                                          unsigned worker) {
      interp::Machine& m = *machines_[worker];
      const size_t nin = prog->input_regs.size();
      const float* ptrs[256];
      for (size_t i = 0; i < nin && i < 256; ++i) ptrs[i] = b.inputs + i * kBatchLanes;
      int lanes = b.num_quads * 4;
      m.run(*prog, ptrs, lanes, &b.live, ps_table);
      for (int c = 0; c < 4; ++c) {
        float* dst = b.color + size_t(c) * kBatchLanes;
        if (color_first >= 0 && c < color_count) {
          std::memcpy(dst, m.output(*prog, size_t(color_first + c)), sizeof(float) * size_t(lanes));
        } else {
          float fill = c == 3 ? 1.0f : 0.0f;
          for (int l = 0; l < lanes; ++l) dst[l] = fill;
        }
      }
      if (depth_out >= 0 && b.depth) std::memcpy(b.depth, m.output(*prog, size_t(depth_out)), sizeof(float) * size_t(lanes));
      if (fog.source != raster::FogSource::Off) {
        const float* fog_in[2] = {b.inputs + fog_input * kBatchLanes,
                                  fog.varyings() > 1 ? b.inputs + (fog_input + 1) * kBatchLanes : nullptr};
        raster::apply_fog(fog, fog_in, b.color, lanes);
      }
    };
    if (ps->program.input_regs.size() > 256) {
      diags.error("E5002", pass.loc, "pixel shader reads more than 256 input scalars");
      return false;
    }

  }
  // ---- rasterize ----
  auto t2 = std::chrono::steady_clock::now();
  raster::DrawCall dc;
  dc.state = &state;
  raster::RenderTarget* color_target = color_target_ ? color_target_ : &target_;
  raster::DepthStencil* depth_target = depth_target_ ? depth_target_ : &depth_;
  if (depth_target->width < color_target->width || depth_target->height < color_target->height) {
    // Direct3D 9 needs a depth buffer at least the target's size; without one the draw has none.
    if (!depth_mismatch_warned_)
      diags.warning("W6041", pass.loc, "pass '" + pass.name + "': the depth buffer (" + std::to_string(depth_target->width) +
                                           "x" + std::to_string(depth_target->height) + ") is smaller than the render target (" +
                                           std::to_string(color_target->width) + "x" + std::to_string(color_target->height) +
                                           "); the pass draws without depth");
    depth_mismatch_warned_ = true;
    depth_target = nullptr;
  }
  dc.viewport = raster::Viewport{0, 0, color_target->width, color_target->height, 0.0f, 1.0f};
  dc.topology = raster::Topology::TriangleList;
  dc.indices = mesh.indices.empty() ? nullptr : mesh.indices.data();
  dc.index_count = uint32_t(mesh.indices.empty() ? nv : mesh.indices.size());
  dc.vertices = &sv;
  dc.pixel_shader = &pshader;
  dc.target = color_target;
  dc.depth_stencil = depth_target;
  if (defer_ && !trace_) {  // Renderer::draw rasterizes it with the other queued draws
    auto q = std::make_unique<QueuedDraw>();
    q->state = state;
    q->vertices = std::move(sv);  // vectors move with their buffers: pointers into them stay valid
    q->pixel_shader = std::move(pshader);
    q->ps_samplers = std::move(ps_samplers);
    q->ffp_samplers = std::move(ffp_owned);
    q->vs = vs_ref;
    q->ps = ps_ref;
    q->call = dc;
    q->call.state = &q->state;
    q->call.vertices = &q->vertices;
    q->call.pixel_shader = &q->pixel_shader;
    queued_floats_ += q->vertices.position.size() + q->vertices.varyings.size();
    queued_.push_back(std::move(q));
    // Bounded memory: drawing the queue earlier gives the same result.
    constexpr size_t kMaxQueuedDraws = 256, kMaxQueuedFloats = size_t{64} << 20;
    if (queued_.size() >= kMaxQueuedDraws || queued_floats_ >= kMaxQueuedFloats) draw_queued(stats);
    return true;
  }
  draw_queued(stats);  // the queued draws come first
  raster::DrawStats ds;
  if (settings_.precision == Precision::DoubleReference) {
    ReferenceDraw rd;
    rd.call = &dc;
    rd.vs = vs;
    rd.ps = ps;
    rd.vertex_count = nv;
    rd.vertex_input = [&](size_t input, size_t vertex) {
      return fetched_value(fetch[input].stream, fetch[input].component, vertex);
    };
    rd.position_first = pos_first;
    rd.varying_of_output = varying_of_output;
    rd.color_first = color_first;
    rd.color_count = color_count;
    rd.vs_samplers = vs_table;
    rd.ps_samplers = ps_table;
    rd.d3d10_pixel_centers = settings_.d3d10_pixel_centers;
    ds = draw_double_reference(rd);
  } else {
    TracedDraw traced;
    if (trace_ && ps) {  // passes with the fixed-function pixel stage are not traced
      dc.trace = trace_;
      traced.draw = traced_draws_++;
      traced.item = item_index;
      traced.pass = pass_index;
      traced.pass_name = pass.name;
      traced.call = &dc;
      traced.d3d10_pixel_centers = settings_.d3d10_pixel_centers;
      traced.object_positions = mesh.positions.empty() ? nullptr : &mesh.positions[0].x;
      traced.vertex_count = nv;
      traced.indices = &mesh.indices;
      traced.vertex_input = [&fetch](uint32_t v, size_t i) { return fetched_value(fetch[i].stream, fetch[i].component, v); };
      traced.vertex_input_names.resize(fetch.size());
      for (const fx::ShaderSignatureEntry& e : vs->inputs)
        for (int c = 0; c < e.components; ++c) traced.vertex_input_names[size_t(e.first + c)] = component_name(e.semantic, e.component + c);
      traced.varying_names.resize(nvary);
      for (size_t e = 0; e < vs->outputs.size(); ++e)
        for (int c = 0; c < varying_of_output[e].second; ++c)
          traced.varying_names[size_t(varying_of_output[e].first + c)] = component_name(vs->outputs[e].semantic, vs->outputs[e].component + c);
      for (uint32_t k = nvary; k < sv.num_varyings; ++k)
        traced.varying_names.push_back(k == pixel_fog_first && fog.source == raster::FogSource::PixelZ ? "fog.z" : "fog.w");
      traced.pixel_input_names.resize(pshader.inputs.size(), "fog");
      for (const fx::ShaderSignatureEntry& e : ps->inputs)
        for (int c = 0; c < e.components; ++c) traced.pixel_input_names[size_t(e.first + c)] = component_name(e.semantic, e.component + c);
      traced.vertex_shader = vs;
      traced.pixel_shader = ps;
      traced.vertex_samplers = vs_table;
      traced.pixel_samplers = ps_table;
      traced.sources = &effect.sources();
      trace_->begin_draw(traced);
    }
    ds = pipeline_.draw(dc);
    if (trace_ && ps) trace_->end_draw();
  }
  if (stats) {
    stats->raster_ms += ms_since(t2);
    stats->raster += ds;
  }
  if (!trace_) recycle_vertices(std::move(sv));  // a trace may still point into it
  return true;
}

}  // namespace fxr::host
