// fxr render: parse and check an effect, put it on a mesh, render one frame (or a range of
// frames driving Time), write the image and optionally the depth buffer.
// Uses only the public API (include/fxr/fxr.h).
#include <fxr/fxr.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "commands.h"

namespace fxr::cli {

void init_process() { set_float_environment(); }

bool parse_size(const std::string& s, int* w, int* h) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X')) return false;
  if (a <= 0 || b <= 0 || a > 16384 || b > 16384) return false;
  *w = a;
  *h = b;
  return true;
}

bool parse_simd(const std::string& s, Simd* out) {
  if (s.empty()) {
    *out = Simd::Best;
    return true;
  }
  for (Simd v : {Simd::Scalar, Simd::Generic, Simd::Sse4, Simd::Avx2, Simd::Avx512})
    if (s == simd_name(v)) {
      *out = v;
      return true;
    }
  return false;
}

LoadOptions load_options(const std::vector<std::string>& defines, const std::vector<std::string>& includes) {
  LoadOptions lo;
  for (const std::string& d : defines) {
    size_t eq = d.find('=');
    if (eq == std::string::npos) lo.defines.emplace_back(d, "1");
    else lo.defines.emplace_back(d.substr(0, eq), d.substr(eq + 1));
  }
  lo.include_paths = includes;
  return lo;
}

void print(const Status& s) { std::fputs(s.text.c_str(), stderr); }

void add_scene_options(CLI::App* app, SceneOptions* o, bool pixel_at) {
  app->add_option("effect", o->effect, "the .fx file")->required();
  app->add_option("--mesh", o->mesh, "a glTF mesh (.glb or .gltf)");
  app->add_option("--primitive", o->primitive, "sphere, torus, box, cylinder, plane, quad, teapot");
  app->add_option("--technique", o->technique, "technique name (default: the first)");
  app->add_option("--size", o->size, "WxH")->default_val("512x512");
  app->add_option("--threads", o->threads, "worker threads (0: all cores)");
  app->add_option("--tile-size", o->tile_size, "tile size in pixels (multiple of 8)")->default_val(64);
  app->add_option("--simd", o->simd, "scalar, generic, sse4, avx2, avx512 (default: widest)");
  app->add_option("--pixel-center", o->pixel_center, "d3d9 (integer centres) or d3d10")->default_val("d3d9");
  app->add_option("--eye", o->eye, "camera position x,y,z (default: the technique's Eye annotation, else 0,0,-3)");
  app->add_option(pixel_at ? "--target" : "--at", o->at, "camera target x,y,z (default: the technique's At annotation, else the origin)");
  app->add_option("-D", o->defines, "preprocessor macro NAME[=VALUE]");
  app->add_option("-I", o->include_paths, "include path");
  app->add_option("--texture", o->textures,
                  "NAME=FILE: texture parameter NAME (or the texture of sampler NAME) from FILE; repeatable");
  app->add_option("--camera", o->camera,
                  "yaw,pitch,distance (degrees; orbit around --at) or ex,ey,ez,ax,ay,az[,ux,uy,uz]");
  app->add_option("--fov", o->fov, "vertical field of view in degrees (default 45)");
  app->add_option("--near", o->znear, "near plane (default 0.1)");
  app->add_option("--far", o->zfar, "far plane (default 100)");
  app->add_option("--set", o->sets,
                  "NAME=VALUE: a parameter (numbers a,b,c; true/false; #RRGGBB; a texture file); repeatable");
  app->add_option("--light", o->lights,
                  "point:x,y,z[:r,g,b] | directional:dx,dy,dz[:r,g,b] | spot:x,y,z:dx,dy,dz[:r,g,b]; repeatable");
}

// The scene an effect asks for in its technique's annotations (string Primitive, string
// Mesh (relative to the .fx file), float3 Eye, float3 At); command-line flags override them.
const AnnotationInfo* find_annotation(const TechniqueInfo& t, const std::string& name) {
  for (const AnnotationInfo& a : t.annotations)
    if (a.name == name) return &a;
  return nullptr;
}

bool parse_vec3(const std::string& s, Vec3* out) {
  float x, y, z;
  char extra;
  if (std::sscanf(s.c_str(), "%f,%f,%f%c", &x, &y, &z, &extra) != 3) return false;
  *out = {x, y, z};
  return true;
}

namespace {

bool parse_numbers(const std::string& s, std::vector<float>* out) {
  out->clear();
  std::stringstream in(s);
  std::string field;
  while (std::getline(in, field, ',')) {
    char* end = nullptr;
    float v = std::strtof(field.c_str(), &end);
    if (field.empty() || *end != '\0' || !std::isfinite(v)) return false;
    out->push_back(v);
  }
  return !out->empty() && s.back() != ',';
}

// --light KIND:numbers[:numbers...] (see the option's help).
bool parse_light(const std::string& arg, Light* out) {
  std::vector<std::string> parts;
  std::stringstream in(arg);
  std::string part;
  while (std::getline(in, part, ':')) parts.push_back(part);
  if (parts.size() < 2) return false;
  std::vector<std::vector<float>> nums;
  for (size_t i = 1; i < parts.size(); ++i) {
    std::vector<float> v;
    if (!parse_numbers(parts[i], &v) || v.size() != 3) return false;
    nums.push_back(v);
  }
  auto vec = [](const std::vector<float>& v) { return Vec3{v[0], v[1], v[2]}; };
  size_t colour = 0;
  if (parts[0] == "point" && (nums.size() == 1 || nums.size() == 2)) {
    out->kind = LightKind::Point;
    out->position = vec(nums[0]);
    colour = 1;
  } else if (parts[0] == "directional" && (nums.size() == 1 || nums.size() == 2)) {
    out->kind = LightKind::Directional;
    out->direction = vec(nums[0]);
    colour = 1;
  } else if (parts[0] == "spot" && (nums.size() == 2 || nums.size() == 3)) {
    out->kind = LightKind::Spot;
    out->position = vec(nums[0]);
    out->direction = vec(nums[1]);
    colour = 2;
  } else {
    return false;
  }
  if (out->kind != LightKind::Point &&
      out->direction[0] == 0.0f && out->direction[1] == 0.0f && out->direction[2] == 0.0f)
    return false;
  if (nums.size() > colour) out->color = {nums[colour][0], nums[colour][1], nums[colour][2], 1.0f};
  return true;
}

// "A-B" or "N" with 0 <= A <= B.
bool parse_frames(const std::string& s, int* first, int* last) {
  int a = 0, b = 0;
  char dash = 0, extra = 0;
  int n = std::sscanf(s.c_str(), "%d%c%d%c", &a, &dash, &b, &extra);
  if (n == 1) b = a;
  else if (n != 3 || dash != '-') return false;
  if (a < 0 || b < a || b > 1000000) return false;
  *first = a;
  *last = b;
  return true;
}

// The output name of a frame: the last run of '#' becomes the zero-padded frame number; a
// name without '#' gets _NNNN before its extension when several frames are rendered.
std::string frame_path(const std::string& path, int frame, bool several) {
  size_t end = path.find_last_of('#');
  char num[32];
  if (end != std::string::npos) {
    size_t begin = end;
    while (begin > 0 && path[begin - 1] == '#') --begin;
    std::snprintf(num, sizeof num, "%0*d", int(end - begin + 1), frame);
    return path.substr(0, begin) + num + path.substr(end + 1);
  }
  if (!several) return path;
  std::snprintf(num, sizeof num, "_%04d", frame);
  size_t slash = path.find_last_of('/'), dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + num;
  return path.substr(0, dot) + num + path.substr(dot);
}

bool has_extension(const std::string& path, const char* ext) {
  std::string e = path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e == ext;
}

// A progress bar on stderr when it is a terminal; nothing when it is piped or redirected.
class Progress {
 public:
  explicit Progress(int total) : total_(total), enabled_(total > 1 && isatty(STDERR_FILENO)) {}
  void step(int done) {
    if (!enabled_) return;
    const int width = 30, filled = done * width / total_;
    std::fprintf(stderr, "\r[%s%s] %d/%d", std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), '.').c_str(), done, total_);
    if (done == total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  int total_;
  bool enabled_;
};

}  // namespace

int prepare_scene(const SceneOptions& s, bool float_target, PreparedScene* out) {
  fxr::RenderOptions ro;
  if (!parse_size(s.size, &ro.width, &ro.height)) {
    std::fprintf(stderr, "fxr: error E6004: bad --size '%s' (expected WxH, e.g. 512x512)\n", s.size.c_str());
    return 2;
  }
  if (!parse_simd(s.simd, &ro.simd)) {
    std::fprintf(stderr, "fxr: error E6004: bad --simd '%s' (scalar, generic, sse4, avx2, avx512)\n", s.simd.c_str());
    return 2;
  }
  if (s.pixel_center != "d3d9" && s.pixel_center != "d3d10") {
    std::fprintf(stderr, "fxr: error E6004: bad --pixel-center '%s' (d3d9 or d3d10)\n", s.pixel_center.c_str());
    return 2;
  }
  if (!s.mesh.empty() && !s.primitive.empty()) {
    std::fprintf(stderr, "fxr: error E6004: give --mesh or --primitive, not both\n");
    return 2;
  }
  std::vector<Light> lights;
  for (const std::string& arg : s.lights) {
    Light l;
    if (!parse_light(arg, &l)) {
      std::fprintf(stderr, "fxr: error E6004: bad --light '%s' (point:x,y,z[:r,g,b], directional:dx,dy,dz[:r,g,b], "
                           "spot:x,y,z:dx,dy,dz[:r,g,b])\n", arg.c_str());
      return 2;
    }
    lights.push_back(l);
  }
  ro.threads = s.threads;
  ro.tile_size = s.tile_size;
  ro.d3d10_pixel_centers = s.pixel_center == "d3d10";
  ro.float_target = float_target;
  auto renderer = Renderer::create(ro);
  if (!renderer) {
    print(renderer.status());
    return 2;
  }
  auto effect = Effect::from_file(s.effect, load_options(s.defines, s.include_paths));
  if (!effect) {
    print(effect.status());
    return 1;
  }
  // --texture NAME=FILE: NAME must be a texture parameter or a sampler of the effect.
  for (const std::string& arg : s.textures) {
    size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 >= arg.size()) {
      std::fprintf(stderr, "fxr: error E6004: bad --texture '%s' (expected NAME=FILE)\n", arg.c_str());
      return 2;
    }
    Status st = effect->set_texture_file(arg.substr(0, eq), arg.substr(eq + 1));
    if (!st) {
      print(st);
      return 2;
    }
  }
  // --set NAME=VALUE, checked against the parameter's type (error) and UI range (warning).
  for (const std::string& arg : s.sets) {
    size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::fprintf(stderr, "fxr: error E6004: bad --set '%s' (expected NAME=VALUE)\n", arg.c_str());
      return 2;
    }
    Status st = set_parameter_text(effect.value(), arg.substr(0, eq), arg.substr(eq + 1));
    if (!st.text.empty()) print(st);
    if (!st) return 2;
  }
  const std::vector<TechniqueInfo> techniques = effect->techniques();
  const TechniqueInfo* tech = nullptr;
  for (const TechniqueInfo& t : techniques)
    if (s.technique.empty() ? tech == nullptr : t.name == s.technique) tech = tech ? tech : &t;
  std::string mesh_file = s.mesh, prim = s.primitive;
  Vec3 eye = {0.0f, 0.0f, -3.0f}, at = {0.0f, 0.0f, 0.0f}, up = {0.0f, 1.0f, 0.0f};
  if (tech) {
    if (mesh_file.empty() && prim.empty()) {
      if (const AnnotationInfo* a = find_annotation(*tech, "Primitive")) prim = a->text;
      if (const AnnotationInfo* a = find_annotation(*tech, "Mesh")) {
        std::string dir = s.effect.substr(0, s.effect.find_last_of('/') + 1);
        mesh_file = dir + a->text;
      }
    }
    if (const AnnotationInfo* a = find_annotation(*tech, "Eye"); a && a->numbers.size() == 3) {
      eye = {a->numbers[0], a->numbers[1], a->numbers[2]};
    }
    if (const AnnotationInfo* a = find_annotation(*tech, "At"); a && a->numbers.size() == 3) {
      at = {a->numbers[0], a->numbers[1], a->numbers[2]};
    }
  }
  if ((!s.eye.empty() && !parse_vec3(s.eye, &eye)) || (!s.at.empty() && !parse_vec3(s.at, &at))) {
    std::fprintf(stderr, "fxr: error E6004: bad --eye or --at (expected x,y,z)\n");
    return 2;
  }
  std::vector<Mesh> meshes;
  std::optional<SceneCamera> scene_camera;
  if (!mesh_file.empty()) {
    auto sc = load_scene_file(mesh_file);
    if (!sc.status().text.empty()) print(sc.status());
    if (!sc) return 1;
    meshes = std::move(sc->meshes);
    scene_camera = sc->camera;
  } else {
    auto m = primitive(prim.empty() ? "sphere" : prim);
    if (!m) {
      print(m.status());
      return 2;
    }
    meshes.push_back(std::move(m.value()));
  }
  // The camera: --camera, else --eye/--at, else the scene file's, else the technique's Eye/At
  // annotations, else the default; --fov/--near/--far change the lens of any of them.
  CameraLens lens;
  if (s.fov) lens.fovy_degrees = *s.fov;
  if (s.znear) lens.znear = *s.znear;
  if (s.zfar) lens.zfar = *s.zfar;
  Result<Camera> cam = Result<Camera>::failure({});
  std::vector<float> cam_numbers;
  if (!s.camera.empty()) {
    if (!parse_numbers(s.camera, &cam_numbers) ||
        (cam_numbers.size() != 3 && cam_numbers.size() != 6 && cam_numbers.size() != 9)) {
      std::fprintf(stderr, "fxr: error E6004: bad --camera '%s' (yaw,pitch,distance or ex,ey,ez,ax,ay,az[,ux,uy,uz])\n",
                   s.camera.c_str());
      return 2;
    }
    if (cam_numbers.size() == 3) {
      cam = camera_orbit(cam_numbers[0], cam_numbers[1], cam_numbers[2], at, lens, ro.width, ro.height);
    } else {
      eye = {cam_numbers[0], cam_numbers[1], cam_numbers[2]};
      at = {cam_numbers[3], cam_numbers[4], cam_numbers[5]};
      if (cam_numbers.size() == 9) up = {cam_numbers[6], cam_numbers[7], cam_numbers[8]};
      cam = camera_look_at(eye, at, up, lens, ro.width, ro.height);
    }
  } else if (scene_camera && s.eye.empty() && s.at.empty()) {
    SceneCamera sc = *scene_camera;
    if (s.fov) sc.yfov_radians = *s.fov * 3.14159265358979f / 180.0f;
    if (s.znear) sc.znear = *s.znear;
    if (s.zfar) sc.zfar = *s.zfar;
    if (!(sc.yfov_radians > 0.0f && sc.yfov_radians < 3.14159265f) || !(sc.znear > 0.0f && sc.zfar > sc.znear)) {
      std::fprintf(stderr, "fxr: error E6004: bad lens for the scene's camera (0 < fov < 180, 0 < near < far)\n");
      return 2;
    }
    cam = Result<Camera>(camera_from_scene(sc, ro.width, ro.height));
  } else {
    cam = camera_look_at(eye, at, up, lens, ro.width, ro.height);
  }
  if (!cam) {
    print(cam.status());
    return 2;
  }
  set_lights(renderer.value(), lights);
  out->renderer.emplace(std::move(renderer.value()));
  out->effect.emplace(std::move(effect.value()));
  out->meshes = std::move(meshes);
  out->camera = cam.value();
  out->technique = s.technique;
  return 0;
}

bool draw_scene(PreparedScene& p) {
  p.renderer->clear();
  // All meshes in one draw: a scripted effect runs its script once over the whole scene.
  Status st = p.renderer->draw(*p.effect, p.technique, p.meshes, p.camera);
  if (!st.text.empty()) print(st);
  return bool(st);
}

int run_render(const RenderOptions& o) {
  const SceneOptions& s = o.scene;
  const bool exr = has_extension(o.output, ".exr");
  const int bits = o.bits ? o.bits : exr ? 32 : 8;
  if (exr ? (bits != 16 && bits != 32) : (bits != 8 && bits != 16)) {
    std::fprintf(stderr, "fxr: error E6004: bad --bits %d for '%s' (PNG: 8 or 16, EXR: 16 or 32)\n", bits,
                 o.output.c_str());
    return 2;
  }
  int first_frame = 0, last_frame = 0;
  if (!o.frames.empty() && !parse_frames(o.frames, &first_frame, &last_frame)) {
    std::fprintf(stderr, "fxr: error E6004: bad --frames '%s' (expected A-B or N, 0 <= A <= B)\n", o.frames.c_str());
    return 2;
  }
  if (!(o.fps > 0.0f) || !std::isfinite(o.fps)) {
    std::fprintf(stderr, "fxr: error E6004: bad --fps %g (a positive number)\n", double(o.fps));
    return 2;
  }
  PreparedScene scene;
  // Beyond 8 bits the image is rendered into a float target, so the extra bits hold data.
  if (int rc = prepare_scene(s, bits > 8, &scene)) return rc;
  Renderer& renderer = *scene.renderer;

  const bool several = last_frame > first_frame;
  Progress progress(last_frame - first_frame + 1);
  for (int frame = first_frame; frame <= last_frame; ++frame) {
    set_frame_time(renderer, FrameTime{float(frame) / o.fps, 1.0f / o.fps, frame});
    if (!draw_scene(scene)) return 1;
    Status w = write_color_image(renderer, frame_path(o.output, frame, several), bits, o.alpha);
    if (w && !o.depth.empty()) w = write_depth_image(renderer, frame_path(o.depth, frame, several));
    if (w && !o.dump_targets.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(o.dump_targets, ec);
      if (ec) {
        std::fprintf(stderr, "fxr: error E6005: cannot create folder '%s': %s\n", o.dump_targets.c_str(),
                     ec.message().c_str());
        return 1;
      }
    }
    if (!o.dump_targets.empty())
      for (const RenderTargetInfo& t : render_targets(renderer)) {
        if (!w) break;
        w = write_render_target_image(renderer, t.name,
                                      frame_path(o.dump_targets + "/" + t.name + ".png", frame, several));
      }
    if (!w) {
      print(w);
      return 1;
    }
    progress.step(frame - first_frame + 1);
  }
  return 0;
}

}  // namespace fxr::cli
