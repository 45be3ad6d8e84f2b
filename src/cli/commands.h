// The fxr subcommands and their options.
#pragma once

#include <CLI/CLI.hpp>
#include <fxr/fxr.h>
#include <optional>
#include <string>
#include <vector>

namespace fxr::cli {

struct SceneOptions {
  std::string effect;
  std::string mesh;       // .glb / .gltf
  std::string primitive;  // sphere, torus, ...
  std::string technique;
  std::string size = "512x512";
  unsigned threads = 0;
  int tile_size = 64;
  std::string simd;
  std::string pixel_center = "d3d9";
  std::string eye, at;  // camera "x,y,z"; default from the technique's Eye/At annotations
  std::vector<std::string> textures;  // --texture NAME=FILE
  std::string camera;                 // "yaw,pitch,distance" or "eye,at[,up]" (6 or 9 numbers)
  std::optional<float> fov, znear, zfar;  // degrees; default 45, 0.1, 100 (or the scene file's)
  std::vector<std::string> sets;      // --set NAME=VALUE
  std::vector<std::string> lights;    // --light KIND:...
  std::vector<std::string> defines, include_paths;
};

struct RenderOptions {
  SceneOptions scene;
  std::string output;      // '#' runs are replaced by the zero-padded frame number
  int bits = 0;            // 0: 8 for PNG and the like, 32 for EXR
  std::string depth;       // depth buffer: EXR float or a visualised PNG
  std::string dump_targets;  // folder: every render-target texture as NAME.png after the frame
  std::string frames;      // "A-B" or "N"
  float fps = 30.0f;
  bool alpha = false;
};

struct BenchOptions {
  std::string scene;
  unsigned threads = 0;
  std::string size = "1024x1024";
  int frames = 30, warmup = 3;
  std::string simd;
  int tile_size = 64;
  std::string peers_dir;
  std::string mesh;
  std::string output;
  std::string precision = "exact";     // exact | fast | double
  std::string depth_format = "d24s8";  // d24s8 | d32f
};

struct CompileOptions {
  std::string effect, technique, pass, dump = "bytecode";
  std::vector<std::string> defines, include_paths;
};

struct InfoOptions {
  std::string effect;
  bool json = false;
  std::vector<std::string> defines, include_paths;
  std::string diagnostics_format = "fxr";  // fxr | fxc
};

struct ShaderTestOptions {
  std::vector<std::string> files;
  unsigned threads = 1;
  std::string simd;
  bool verbose = false;
};

struct NormalmapOptions {
  std::string input, output;
  float scale = 1.0f;
};

struct CompareCommandOptions {
  std::string a, b;
  float fail = 1e-6f, fail_percent = 0.0f, hard_fail = 3.4e38f;
  std::string diff;
};

struct PixelOptions {
  SceneOptions scene;
  std::string at;  // "X,Y"
  bool json = false;
};

struct StagesOptions {
  SceneOptions scene;
  std::string output;  // folder
};

struct TraceVertexOptions {
  SceneOptions scene;
  uint32_t vertex = 0;
  bool json = false;
};

struct DebugOptions {
  SceneOptions scene;
  std::string at;                  // a pixel "X,Y"
  std::optional<uint32_t> vertex;  // or a vertex
  bool json = false;
};

// With pixel_at, --at is left to the command (a pixel) and the camera target is --target.
void add_scene_options(CLI::App* app, SceneOptions* o, bool pixel_at = false);
bool parse_point(const std::string& s, int* x, int* y);  // "X,Y"

// A scene ready to draw, as `fxr render` sets it up from SceneOptions: renderer, effect (with
// --texture and --set applied), meshes, camera and lights.
struct PreparedScene {
  std::optional<Renderer> renderer;
  std::optional<Effect> effect;
  std::vector<Mesh> meshes;
  Camera camera;
  std::string technique;
};
// Checks the options and builds the scene; 0, or the exit code after printing the error.
int prepare_scene(const SceneOptions& s, bool float_target, PreparedScene* out);
// Clears the target and draws every mesh (printing diagnostics); false on an error.
bool draw_scene(PreparedScene& scene);
void init_process();  // float environment of the main thread
bool parse_size(const std::string& s, int* w, int* h);
bool parse_simd(const std::string& s, Simd* out);  // "" = the widest
LoadOptions load_options(const std::vector<std::string>& defines, const std::vector<std::string>& includes);
void print(const Status& s);  // its text on stderr

int run_render(const RenderOptions& o);
int run_bench(const BenchOptions& o);
int run_compile(const CompileOptions& o);
int run_info(const InfoOptions& o);
int run_normalmap(const NormalmapOptions& o);
int run_shader_test(const ShaderTestOptions& o);
int run_compare(const CompareCommandOptions& o);
int run_pixel(const PixelOptions& o);
int run_stages(const StagesOptions& o);
int run_trace_vertex(const TraceVertexOptions& o);
int run_debug(const DebugOptions& o);

}  // namespace fxr::cli
