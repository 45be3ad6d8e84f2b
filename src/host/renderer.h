// Drawing an effect's technique over meshes: the host side of the pipeline.
//
// For each draw and pass: bind DXSAS semantics, compile the pass's shaders specialised on
// the parameters' values (cached by value hash), run the vertex shader over the mesh in
// batches on the pipeline's workers, link its outputs to the pixel shader's inputs by
// semantic (varyings the pixel shader does not read are never computed), translate the
// pass's render states and hand the draw to the rasterizer.
#pragma once

#include <map>
#include <tuple>
#include <memory>
#include <string>
#include <vector>

#include "fx/effect.h"
#include "host/fixed_function.h"
#include "host/frame_trace.h"
#include "host/render_targets.h"
#include "host/semantics.h"
#include "interp/machine.h"
#include "raster/pipeline.h"
#include "scene/mesh.h"
#include "texture/effect_textures.h"

namespace fxr::host {

struct Camera {
  scene::Mat4 view = scene::Mat4::identity();
  scene::Mat4 projection = scene::Mat4::identity();
};

// The peers' default scene camera (../shared/peers/NOTES.md): eye (0, 0, -3) looking at the
// origin, up +y, PerspectiveFovLH 45 degrees, near 0.1, far 100.
Camera default_camera(int width, int height);

// How precisely shaders are evaluated (issue 9's speed/error trade-off). Exact: the rules of
// RULES.md (the default). Fast: the transcendental ops replaced by cheaper approximations
// (interp::approximate_transcendentals). DoubleReference: vertex and pixel shaders, the
// interpolation and the blend evaluated again in double after the float draw's coverage and
// depth decisions (host/reference_render.h): slow, one thread, a reference for error figures.
enum class Precision : uint8_t { Exact, Fast, DoubleReference };

struct RenderSettings {
  int width = 512, height = 512;
  unsigned threads = 0;
  int tile_size = 64;
  interp::Isa isa = interp::best_isa();
  bool d3d10_pixel_centers = false;
  raster::ColorFormat color_format = raster::ColorFormat::A8R8G8B8;
  raster::DepthFormat depth_format = raster::DepthFormat::D24S8;
  Precision precision = Precision::Exact;
  float clear_color[4] = {32.0f / 255.0f, 32.0f / 255.0f, 64.0f / 255.0f, 1.0f};
  float clear_depth = 1.0f;
  // Texture files given by the host (--texture NAME=FILE), used when an effect's textures are
  // loaded on its first draw.
  std::vector<texture::TextureOverride> textures;
};

struct DrawItem {
  const scene::Mesh* mesh = nullptr;
  scene::Mat4 world = scene::Mat4::identity();
  // Parameter values set for this draw only (name -> scalars), e.g. a layer colour.
  std::vector<std::pair<std::string, std::vector<float>>> parameters;
};

struct FrameStats {
  raster::DrawStats raster;
  double vertex_ms = 0, raster_ms = 0, compile_ms = 0;
};

class Renderer {
 public:
  explicit Renderer(const RenderSettings& s);
  ~Renderer();
  const RenderSettings& settings() const { return settings_; }
  raster::RenderTarget& target() { return target_; }
  raster::DepthStencil& depth() { return depth_; }
  void clear();
  // Draws every item with every pass of `technique` (states persist from pass to pass as on
  // a D3D9 device between BeginPass calls). False on a compile error (in `diags`). A
  // technique or pass with a `Script` annotation runs that script instead (host/script.h:
  // render-to-texture, clears, full-screen quads).
  bool draw(fx::Effect& effect, const fx::TechniqueModel& technique, const std::vector<DrawItem>& items,
            const Camera& camera, fx::Diagnostics& diags, FrameStats* stats = nullptr);
  // Render states of a pass applied on top of `state`.
  static void apply_pass_states(const fx::PassModel& pass, raster::RasterState* state);
  // The compiled shaders of the last draw (for dumps and tests).
  const fx::LoweredShader* last_vertex_shader() const { return last_vs_; }
  const fx::LoweredShader* last_pixel_shader() const { return last_ps_; }
  std::vector<std::string> unknown_semantics;  // reported once per semantic
  std::vector<std::string> semantic_warnings;  // bound, but perhaps not as meant (once each)
  size_t unknown_reported = 0, warnings_reported = 0;  // how many of each the API has reported
  // The clock and the lights the next draws bind (Time, ElapsedTime, FrameNumber; light
  // objects): semantics.h.
  float time = 0.0f, elapsed = 0.0f;
  int frame = 0;
  std::vector<Light> lights;
  // The textures `effect` samples. Unless set, they are loaded on the effect's first draw from
  // its folder and RenderSettings::textures (texture/effect_textures.h); a missing texture
  // fails that draw. The renderer keeps one effect's textures: the last drawn or set.
  void set_textures(const fx::Effect& effect, std::shared_ptr<const texture::EffectTextures> textures);
  // Replaces RenderSettings::textures; textures already loaded are dropped when they change.
  void set_texture_overrides(const std::vector<texture::TextureOverride>& overrides);
  // The trace the next draws report to (null: none, the normal render). Not owned.
  void set_trace(FrameTrace* trace) {
    trace_ = trace;
    traced_draws_ = 0;
  }
  // The render-target textures of the last scripted effect drawn (null: none yet); they keep
  // their contents after the draw (host/render_targets.h).
  const EffectRenderTargets* render_targets() const { return render_targets_.get(); }
  // Those of `effect`, created for this renderer's size when the effect is not the last one
  // drawn (null with E6040 diagnostics when a declaration is bad).
  EffectRenderTargets* render_targets_for(const fx::Effect& effect, fx::Diagnostics& diags);


 private:
  RenderSettings settings_;
  FrameTrace* trace_ = nullptr;
  int traced_draws_ = 0;
  raster::Pipeline pipeline_;
  raster::RenderTarget target_;
  raster::DepthStencil depth_;
  std::vector<std::unique_ptr<interp::Machine>> machines_;
  // Compiled shaders by (effect serial, compile target, hash of the parameter values);
  // shared with the queued draws, which keep theirs alive when the cache is cleared.
  std::map<std::tuple<uint64_t, const void*, uint64_t>, std::shared_ptr<const fx::LoweredShader>>
      cache_;
  const fx::LoweredShader* last_vs_ = nullptr;
  const fx::LoweredShader* last_ps_ = nullptr;
  std::shared_ptr<const fx::LoweredShader> compile(const fx::Effect& effect,
                                                   const fx::CompileExpr* target,
                                                   const std::vector<std::string>& keep,
                                                   fx::Diagnostics& diags);
  // Draws whose vertex stage has run, waiting to be rasterized together in one pipeline call
  // (raster::Pipeline::draw over a span: each tile then runs every draw while its part of the
  // targets is in cache). Each owns what its DrawCall points to. Only the passes of a
  // Renderer::draw of a technique without a script are queued (defer_), and the queue is
  // drawn before that draw returns; everything that must see the targets up to date draws
  // the queue first: fixed-function passes, traced passes, the double-precision reference.
  // Scripted techniques (render-to-texture: a later pass samples what an earlier one drew,
  // clears between passes) never queue.
  struct QueuedDraw {
    raster::RasterState state;
    raster::ShadedVertices vertices;
    raster::PixelShader pixel_shader;  // its closure points into the samplers below
    texture::BoundSamplers ps_samplers;
    std::vector<std::unique_ptr<texture::TextureSampler>> ffp_samplers;
    std::shared_ptr<const fx::LoweredShader> vs, ps;  // the programs the closure runs
    raster::DrawCall call;
  };
  std::vector<std::unique_ptr<QueuedDraw>> queued_;
  size_t queued_floats_ = 0;  // shaded vertex floats held by queued_
  // Shaded-vertex buffers of draws already rasterized, reused by the next draws: allocating
  // and zero-filling them every frame (page faults and a memset) was ~3% of tiny_tris.
  std::vector<raster::ShadedVertices> spare_vertices_;
  raster::ShadedVertices take_vertices();
  void recycle_vertices(raster::ShadedVertices&& v);
  bool defer_ = false;
  // Rasterizes the queued draws in one pipeline call (nothing when none is queued).
  void draw_queued(FrameStats* stats);
  struct EffectTexturesSlot {
    uint64_t effect = 0;  // the effect's serial: one destroyed and another built in its
                          // place is not taken for the old one
    std::shared_ptr<const texture::EffectTextures> textures;
  } textures_;
  const texture::EffectTextures* textures_for(const fx::Effect& effect, fx::Diagnostics& diags);
  // Render-to-texture (host/script.cpp): the targets draws go to (null: target_, depth_),
  // the effect's render-target textures and the material ScriptExternal draws the host's
  // scene with.
  raster::RenderTarget* color_target_ = nullptr;
  raster::DepthStencil* depth_target_ = nullptr;
  bool depth_mismatch_warned_ = false;
  std::unique_ptr<EffectRenderTargets> render_targets_;
  std::unique_ptr<fx::Effect> scene_material_;
  std::shared_ptr<fx::SourceManager> scene_material_sources_;
  std::shared_ptr<const texture::EffectTextures> scene_material_textures_;
  friend class ScriptRun;
  bool draw_scripted(fx::Effect& effect, const fx::TechniqueModel& technique, const std::vector<DrawItem>& items,
                     const Camera& camera, fx::Diagnostics& diags, FrameStats* stats);
  using SavedValues = std::vector<std::pair<fx::Parameter*, std::vector<float>>>;
  // Sets an item's own parameter values and binds the semantics for it; returns the values
  // it replaced (restore_item puts them back).
  SavedValues bind_item(fx::Effect& effect, const DrawItem& item, const Camera& camera);
  static void restore_item(const SavedValues& saved);
  bool draw_pass(fx::Effect& effect, const fx::PassModel& pass, const DrawItem& item,
                 const raster::RasterState& state, const FixedFunctionState& ffp, fx::Diagnostics& diags,
                 FrameStats* stats, int item_index = 0, int pass_index = 0);
  bool fixed_function_samplers(const fx::Effect& effect, const fx::PassModel& pass, const FixedFunctionState& ffp,
                               fx::Diagnostics& diags, std::vector<std::unique_ptr<texture::TextureSampler>>* owned,
                               FixedFunctionSamplers* out);
  // A pass with neither shader: host/fixed_function.h.
  bool draw_fixed_function_pass(fx::Effect& effect, const fx::PassModel& pass, const DrawItem& item, const raster::RasterState& state,
                                const FixedFunctionState& ffp, fx::Diagnostics& diags, FrameStats* stats);
};

}  // namespace fxr::host
