// fxr bench: renders one of the peers' benchmark scenes K times in one process after a
// warm-up and prints the peers' RESULT line. Scenes, meshes and matrices are those of
// ../shared/peers/src/mesa_bench.cpp (NOTES.md), so the figures compare like with like.
#include <fxr/fxr.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "commands.h"

namespace fxr::cli {

LoadOptions load_options(const std::vector<std::string>& defines,
                         const std::vector<std::string>& includes);
bool parse_simd(const std::string& s, Simd* out);
void print(const Status& s);

namespace {

struct BenchScene {
  const char* name;
  const char* mesh;    // scenes/<mesh>.glb
  const char* effect;  // shaders/hlsl/<effect>
};
const BenchScene kScenes[] = {
    {"phong_vs", "sphere", "phong_vs.fx"}, {"phong_ps", "sphere", "phong_ps.fx"},
    {"fill", "quad", "fill.fx"},           {"tiny_tris", "sphere_1m", "tiny_tris.fx"},
    {"blend", "quad", "blend.fx"},         {"phong_ps_torus", "torus", "phong_ps.fx"},
};

std::string find_peers(const std::string& given) {
  namespace fs = std::filesystem;
  std::vector<std::string> candidates;
  if (!given.empty()) candidates.push_back(given);
  if (const char* e = std::getenv("FXR_PEERS")) candidates.push_back(e);
  candidates.push_back("../shared/peers");
  candidates.push_back("../../shared/peers");
  for (const std::string& c : candidates)
    if (fs::exists(fs::path(c) / "shaders/hlsl/fill.fx")) return c;
  return {};
}

}  // namespace

int run_bench(const BenchOptions& o) {
  const BenchScene* sc = nullptr;
  for (const BenchScene& s : kScenes)
    if (o.scene == s.name) sc = &s;
  if (!sc) {
    std::fprintf(stderr, "fxr bench: error E6004: unknown scene '%s'\n", o.scene.c_str());
    return 2;
  }
  int w, h;
  if (!parse_size(o.size, &w, &h) || o.frames < 1 || o.warmup < 0) {
    std::fprintf(stderr, "fxr bench: error E6004: bad --size, --frames or --warmup\n");
    return 2;
  }
  std::string peers = find_peers(o.peers_dir);
  if (peers.empty()) {
    std::fprintf(
        stderr,
        "fxr bench: error E6001: cannot find the peers folder (give --peers DIR or FXR_PEERS)\n");
    return 1;
  }
  std::string mesh_path = o.mesh;
  if (mesh_path.empty()) {
    if (std::string(sc->mesh) == "sphere_1m") {
      const char* work = std::getenv("PEERS_WORK");
      std::string base =
          work ? work : (std::filesystem::temp_directory_path() / "fxr-peers").string();
      mesh_path = base + "/scenes/sphere_1m.glb";
    } else {
      mesh_path = peers + "/scenes/" + sc->mesh + ".glb";
    }
  }
  auto effect = Effect::from_file(peers + "/shaders/hlsl/" + sc->effect, {});
  if (!effect) {
    print(effect.status());
    return 1;
  }
  auto scene = load_scene(mesh_path);
  if (!scene || scene->empty()) {
    print(scene.status());
    if (std::string(sc->mesh) == "sphere_1m")
      std::fprintf(stderr, "fxr bench: generate it with %s/bench_one.sh --meshes\n", peers.c_str());
    return 1;
  }
  fxr::RenderOptions ro;
  ro.width = w;
  ro.height = h;
  ro.threads = o.threads;
  ro.tile_size = o.tile_size;
  if (!parse_simd(o.simd, &ro.simd)) {
    std::fprintf(stderr, "fxr bench: error E6004: bad --simd '%s'\n", o.simd.c_str());
    return 2;
  }
  if (o.precision == "exact") {
    ro.precision = Precision::Exact;
  } else if (o.precision == "fast") {
    ro.precision = Precision::Fast;
  } else if (o.precision == "double") {
    ro.precision = Precision::DoubleReference;
  } else {
    std::fprintf(stderr, "fxr bench: error E6004: bad --precision '%s' (exact, fast or double)\n",
                 o.precision.c_str());
    return 2;
  }
  if (o.depth_format != "d24s8" && o.depth_format != "d32f") {
    std::fprintf(stderr, "fxr bench: error E6004: bad --depth-format '%s' (d24s8 or d32f)\n",
                 o.depth_format.c_str());
    return 2;
  }
  ro.depth_d32f = o.depth_format == "d32f";
  auto renderer = Renderer::create(ro);
  if (!renderer) {
    print(renderer.status());
    return 2;
  }
  const float kPi = 3.14159265358979323846f;
  const float aspect = float(w) / float(h);
  const Mesh& mesh = scene->front();
  auto cover_quad = [&](float z) {
    float hy = (z + 3.0f) * std::tan(45.0f * kPi / 360.0f) * 1.05f;
    return multiply(scaling(hy * aspect, hy, 1.0f), translation(0.0f, 0.0f, z));
  };
  struct Draw {
    Matrix world;
    std::vector<float> layer_colour;  // blend: LayerColor of this layer
  };
  std::vector<Draw> draws;
  std::string name = sc->name;
  if (name == "fill") {
    draws.push_back({cover_quad(2.0f), {}});
  } else if (name == "blend") {
    for (int i = 0; i < 16; ++i) {
      float t = float(i) / 16.0f;
      draws.push_back({cover_quad(2.0f - 0.1f * float(i)),
                       {0.5f + 0.5f * std::cos(2.0f * kPi * t),
                        0.5f + 0.5f * std::cos(2.0f * kPi * (t - 1.0f / 3.0f)),
                        0.5f + 0.5f * std::cos(2.0f * kPi * (t - 2.0f / 3.0f)), 0.25f}});
    }
  } else if (name == "phong_ps_torus") {
    draws.push_back({rotation_x(-kPi / 3.0f), {}});
  } else {
    draws.push_back({identity(), {}});
  }
  // Every layer in one draw call, as a renderer submits a frame (the peers' drivers also see
  // the whole frame before rasterizing it); a layer's colour is its item's parameter.
  std::vector<DrawItem> items;
  for (const Draw& d : draws) {
    DrawItem item{&mesh, d.world, {}};
    if (!d.layer_colour.empty()) item.parameters.emplace_back("LayerColor", d.layer_colour);
    items.push_back(std::move(item));
  }
  Camera cam = Camera::default_for(w, h);
  std::vector<double> times;
  DrawTimings last;
  for (int f = 0; f < o.warmup + o.frames; ++f) {
    auto t0 = std::chrono::steady_clock::now();
    renderer->clear();
    DrawTimings dt;
    Status st = renderer->draw(effect.value(), "", items, cam, &dt);
    if (!st) {
      print(st);
      return 1;
    }
    double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (f >= o.warmup) {
      times.push_back(ms);
      last = dt;
    }
  }
  std::vector<double> sorted = times;
  std::sort(sorted.begin(), sorted.end());
  double median = sorted.size() % 2
                      ? sorted[sorted.size() / 2]
                      : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
  // The double reference runs on the calling thread whatever --threads says.
  unsigned threads = ro.precision == Precision::DoubleReference ? 1u
                     : o.threads                                ? o.threads
                                 : std::max(1u, std::thread::hardware_concurrency());
  const double mpix_s = double(w) * double(h) / (median * 1e3);
  const double mtri_s = double(last.triangles) / (median * 1e3);
  std::printf(
      "RESULT scene=%s driver=fxr threads=%u size=%dx%d median_ms=%.3f min_ms=%.3f max_ms=%.3f "
      "frames=%d simd=%s precision=%s depth=%s mpix_s=%.2f mtri_s=%.3f vertex_ms=%.3f "
      "raster_ms=%.3f "
      "triangles=%llu quads=%llu\n",
      sc->name, threads, w, h, median, sorted.front(), sorted.back(), o.frames, simd_name(ro.simd),
      o.precision.c_str(), o.depth_format.c_str(), mpix_s, mtri_s, last.vertex_ms, last.raster_ms,
      static_cast<unsigned long long>(last.triangles),
      static_cast<unsigned long long>(last.quads_shaded));
  if (!o.output.empty()) {
    Status st = renderer->write_image(o.output);
    if (!st) {
      print(st);
      return 1;
    }
  }
  return 0;
}

}  // namespace fxr::cli
