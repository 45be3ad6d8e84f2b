// The host part of the public API (include/fxr/fxr.h, "host: cameras, scenes, ..."):
// cameras, glTF scenes with their camera, lights and time for the semantic binding,
// parameters set from text, colour and depth outputs, and image comparison.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "api/api_internal.h"
#include "scene/image_io.h"

namespace fxr {

using namespace api_detail;

namespace {

Diagnostic warning(const std::string& code, const std::string& message) {
  return Diagnostic{Severity::Warning, code, "", 0, 0, message};
}

void add_warning(Status* s, const std::string& code, const std::string& message) {
  s->diagnostics.push_back(warning(code, message));
  s->text += "fxr: warning " + code + ": " + message + "\n";
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

Status check_lens(const CameraLens& lens) {
  if (!(lens.fovy_degrees > 0.0f && lens.fovy_degrees < 180.0f))
    return error_status("E6004", "field of view " + number_text(lens.fovy_degrees) + " is not in (0, 180) degrees");
  if (!(lens.znear > 0.0f && std::isfinite(lens.znear)) || !(lens.zfar > lens.znear && std::isfinite(lens.zfar)))
    return error_status("E6004", "near " + number_text(lens.znear) + " and far " + number_text(lens.zfar) +
                                     " must satisfy 0 < near < far");
  return {};
}

constexpr float kDegrees = 3.14159265358979f / 180.0f;

}  // namespace

// ---- cameras --------------------------------------------------------------------------------
Result<Camera> camera_look_at(Vec3 eye, Vec3 at, Vec3 up, const CameraLens& lens, int width, int height) {
  if (Status s = check_lens(lens); !s) return Result<Camera>::failure(std::move(s));
  if (width <= 0 || height <= 0) return Result<Camera>::failure(error_status("E6004", "the viewport is empty"));
  const float dx = at[0] - eye[0], dy = at[1] - eye[1], dz = at[2] - eye[2];
  const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(len > 0.0f) || !std::isfinite(len))
    return Result<Camera>::failure(error_status("E6004", "the camera's eye and target are the same point"));
  // up x forward is the camera's x axis: zero (or nearly) when up is parallel to forward.
  const float cx = up[1] * dz - up[2] * dy, cy = up[2] * dx - up[0] * dz, cz = up[0] * dy - up[1] * dx;
  const float up_len = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
  if (!(std::sqrt(cx * cx + cy * cy + cz * cz) > 1e-6f * len * up_len))
    return Result<Camera>::failure(error_status("E6004", "the camera's up vector is zero or parallel to its view direction"));
  Camera c;
  c.view = look_at_lh(eye, at, up);
  c.projection = perspective_fov_lh(lens.fovy_degrees * kDegrees, float(width) / float(height), lens.znear, lens.zfar);
  return Result<Camera>(c);
}

Result<Camera> camera_orbit(float yaw_degrees, float pitch_degrees, float distance, Vec3 at,
                            const CameraLens& lens, int width, int height) {
  if (!(distance > 0.0f) || !std::isfinite(distance))
    return Result<Camera>::failure(error_status("E6004", "orbit distance " + number_text(distance) + " is not positive"));
  if (!(pitch_degrees > -90.0f && pitch_degrees < 90.0f))
    return Result<Camera>::failure(error_status("E6004", "orbit pitch " + number_text(pitch_degrees) +
                                                             " is not in (-90, 90) degrees"));
  if (!std::isfinite(yaw_degrees))
    return Result<Camera>::failure(error_status("E6004", "orbit yaw is not a number"));
  const float yaw = yaw_degrees * kDegrees, pitch = pitch_degrees * kDegrees;
  Vec3 eye = {at[0] - distance * std::cos(pitch) * std::sin(yaw), at[1] + distance * std::sin(pitch),
              at[2] - distance * std::cos(pitch) * std::cos(yaw)};
  return camera_look_at(eye, at, {0.0f, 1.0f, 0.0f}, lens, width, height);
}

// ---- scenes ---------------------------------------------------------------------------------
Result<Scene> load_scene_file(const std::string& path) {
  fx::Diagnostics d;
  auto sc = scene::load_gltf(path, d);
  if (!sc) return Result<Scene>::failure(make_status(d, nullptr));
  Scene out;
  for (scene::MeshInstance& mi : sc->instances) {
    auto impl = std::make_shared<Mesh::Impl>();
    impl->mesh = std::move(mi.mesh);
    Mesh m(std::move(impl));
    m.world = from_mat(mi.world);
    out.meshes.push_back(std::move(m));
  }
  if (sc->camera)
    out.camera = SceneCamera{from_mat(sc->camera->view), sc->camera->yfov, sc->camera->znear, sc->camera->zfar,
                             sc->camera->aspect};
  return Result<Scene>(std::move(out), make_status(d, nullptr));
}

Camera camera_from_scene(const SceneCamera& c, int width, int height) {
  Camera out;
  out.view = c.view;
  const float aspect = c.aspect ? *c.aspect : float(std::max(1, width)) / float(std::max(1, height));
  out.projection = perspective_fov_lh(c.yfov_radians, aspect, c.znear, c.zfar);
  return out;
}

// ---- lights and time ------------------------------------------------------------------------
void set_lights(Renderer& renderer, std::vector<Light> lights) {
  std::vector<host::Light>& out = renderer.impl()->renderer->lights;
  out.clear();
  for (const Light& l : lights) {
    host::Light h;
    h.kind = l.kind == LightKind::Point ? host::LightKind::Point
             : l.kind == LightKind::Directional ? host::LightKind::Directional : host::LightKind::Spot;
    h.position = {l.position[0], l.position[1], l.position[2]};
    h.direction = {l.direction[0], l.direction[1], l.direction[2]};
    h.color = {l.color[0], l.color[1], l.color[2], l.color[3]};
    out.push_back(h);
  }
}

void set_frame_time(Renderer& renderer, const FrameTime& t) {
  host::Renderer& r = *renderer.impl()->renderer;
  r.time = t.time;
  r.elapsed = t.elapsed;
  r.frame = t.frame;
}

// ---- parameters from text -------------------------------------------------------------------
namespace {

bool is_texture(fx::ObjectKind k) {
  using O = fx::ObjectKind;
  return k == O::Texture || k == O::Texture1D || k == O::Texture2D || k == O::Texture3D || k == O::TextureCube;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// "#RRGGBB" or "#RRGGBBAA" as floats in [0, 1]; empty on a syntax error.
std::vector<float> parse_hex_color(const std::string& text) {
  if (text.size() != 7 && text.size() != 9) return {};
  std::vector<float> v;
  for (size_t i = 1; i < text.size(); i += 2) {
    int hi = hex_digit(text[i]), lo = hex_digit(text[i + 1]);
    if (hi < 0 || lo < 0) return {};
    v.push_back(float(hi * 16 + lo) / 255.0f);
  }
  return v;
}

// One scalar of the parameter's scalar kind; an error message when it is not one.
std::string parse_scalar(const std::string& token, fx::ScalarKind kind, float* out) {
  if (kind == fx::ScalarKind::Bool) {
    if (token == "true" || token == "1") return *out = 1.0f, "";
    if (token == "false" || token == "0") return *out = 0.0f, "";
    return "'" + token + "' is not a bool (true, false, 1 or 0)";
  }
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    return "'" + token + "' is not a number";
  if (kind == fx::ScalarKind::Int || kind == fx::ScalarKind::Uint) {
    if (v != std::floor(v)) return "'" + token + "' is not an integer";
    if (kind == fx::ScalarKind::Uint && v < 0) return "'" + token + "' is negative; the parameter is unsigned";
    if (std::fabs(v) > 16777216.0) return "'" + token + "' is too large for an integer parameter";
  } else if (std::fabs(v) > double(std::numeric_limits<float>::max())) {
    return "'" + token + "' does not fit a float";
  }
  *out = float(v);
  return {};
}

// "1,2,3" or "1 2 3" (or "1, 2, 3"): with commas every field holds one value (an empty field
// is kept, and rejected by the caller); without, values are separated by blanks.
std::vector<std::string> split_values(const std::string& text) {
  auto trim = [](std::string x) {
    while (!x.empty() && (x.back() == ' ' || x.back() == '\t')) x.pop_back();
    size_t i = 0;
    while (i < x.size() && (x[i] == ' ' || x[i] == '\t')) ++i;
    return x.substr(i);
  };
  std::vector<std::string> tokens;
  if (text.find(',') != std::string::npos) {
    size_t start = 0;
    for (;;) {
      size_t comma = text.find(',', start);
      tokens.push_back(trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return tokens;
  }
  std::string cur;
  for (char c : text + " ") {
    if (c == ' ' || c == '\t') {
      if (!cur.empty()) tokens.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return tokens;
}

// The UI range annotations of a parameter, component `c` (a scalar bound covers every
// component).
std::optional<float> ui_bound(const fx::Parameter& p, const char* a, const char* b, size_t c) {
  for (const char* name : {a, b}) {
    const fx::AnnotationValue* v = p.annotation(name);
    if (v && !v->numbers.empty()) return v->numbers[std::min(c, v->numbers.size() - 1)];
  }
  return std::nullopt;
}

}  // namespace

Status set_parameter_text(Effect& effect, const std::string& name, const std::string& text) {
  fx::Parameter* p = effect.impl()->fx->find_parameter(name);
  if (!p) return error_status("E6010", "no parameter named '" + name + "'");
  const fx::Type& t = p->type;
  const std::string type = t.str();
  if (t.kind == fx::Type::Kind::Object && t.array_size == 0 && is_texture(t.object)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(text, ec))
      return error_status("E7001", "texture file '" + text + "' for parameter '" + name + "' does not exist");
    return effect.set_texture_file(name, text);
    return {};
  }
  if (t.kind == fx::Type::Kind::Object && t.object == fx::ObjectKind::String && t.array_size == 0) {
    p->string_value = text;
    return {};
  }
  if (!t.is_numeric() && !(t.array_size && t.leaf().is_numeric()))
    return error_status("E6013", "parameter '" + name + "' of type " + type + " cannot be set from text");
  const size_t need = size_t(t.total_components());
  std::vector<float> v;
  if (!text.empty() && text[0] == '#') {
    const bool vec34 = t.kind == fx::Type::Kind::Vector && t.array_size == 0 && (t.cols == 3 || t.cols == 4) &&
                       (t.scalar == fx::ScalarKind::Float || t.scalar == fx::ScalarKind::Half);
    if (!vec34) return error_status("E6011", "parameter '" + name + "' of type " + type + " cannot take a colour '" + text + "'");
    v = parse_hex_color(text);
    if (v.empty()) return error_status("E6011", "'" + text + "' is not a colour (#RRGGBB or #RRGGBBAA)");
    if (v.size() == 3 && need == 4) v.push_back(1.0f);
    if (v.size() != need)
      return error_status("E6011", "parameter '" + name + "' of type " + type + " takes #RRGGBB, not an alpha");
  } else {
    std::vector<std::string> tokens = split_values(text);
    for (const std::string& tok : tokens) {
      float f = 0.0f;
      std::string e = tok.empty() ? "an empty value" : parse_scalar(tok, t.scalar, &f);
      if (!e.empty()) return error_status("E6011", "parameter '" + name + "' of type " + type + ": " + e);
      v.push_back(f);
    }
    if (v.size() != need)
      return error_status("E6011", "parameter '" + name + "' of type " + type + " needs " + std::to_string(need) +
                                       " value(s), " + std::to_string(v.size()) + " given in '" + text + "'");
  }
  Status s;
  for (size_t c = 0; c < v.size(); ++c) {
    std::optional<float> lo = ui_bound(*p, "UIMin", "SasUiMin", c), hi = ui_bound(*p, "UIMax", "SasUiMax", c);
    if ((lo && v[c] < *lo) || (hi && v[c] > *hi)) {
      add_warning(&s, "W6002", "parameter '" + name + "': value " + number_text(v[c]) + " is outside its UI range [" +
                                   (lo ? number_text(*lo) : "-inf") + ", " + (hi ? number_text(*hi) : "inf") + "]");
      break;
    }
  }
  p->value = v;
  return s;
}

// ---- outputs --------------------------------------------------------------------------------
Status write_color_image(const Renderer& renderer, const std::string& path, int bits, bool with_alpha) {
  const bool exr = lower_extension(path) == ".exr";
  if (exr ? (bits != 16 && bits != 32) : (bits != 8 && bits != 16))
    return error_status("E6004", "cannot write '" + path + "' with " + std::to_string(bits) + " bits per channel (" +
                                     (exr ? "EXR: 16 or 32" : "8 or 16") + ")");
  if (bits == 8 && !exr) return renderer.write_image(path, with_alpha);
  const std::vector<float> rgba = renderer.rgba_float();
  scene::Image img;
  img.width = renderer.width();
  img.height = renderer.height();
  img.channels = with_alpha ? 4 : 3;
  img.pixels.resize(size_t(img.width) * size_t(img.height) * size_t(img.channels));
  for (size_t i = 0; i < size_t(img.width) * size_t(img.height); ++i)
    for (int c = 0; c < img.channels; ++c) img.pixels[i * size_t(img.channels) + size_t(c)] = rgba[i * 4 + size_t(c)];
  std::string err = scene::write_image_float(path, img, bits);
  if (!err.empty()) return error_status("E6005", err);
  return {};
}

Status write_depth_image(const Renderer& renderer, const std::string& path) {
  const std::vector<float> depth = renderer.depth();
  const int w = renderer.width(), h = renderer.height();
  std::string err;
  if (lower_extension(path) == ".exr") {
    scene::Image img;
    img.width = w;
    img.height = h;
    img.channels = 1;
    img.pixels = depth;
    err = scene::write_image_float(path, img, 32);
  } else {
    // Pixels still at the clear depth were never drawn; the others span [near, far] of
    // what was drawn, mapped to white .. dark grey so the background stays distinct.
    const float clear = renderer.impl()->settings.clear_depth;
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (float d : depth)
      if (d != clear) {
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
    std::vector<uint8_t> grey(depth.size(), 0);
    for (size_t i = 0; i < depth.size(); ++i) {
      if (depth[i] == clear) continue;
      const float t = hi > lo ? (depth[i] - lo) / (hi - lo) : 0.0f;
      grey[i] = uint8_t(std::lround((1.0f - 0.75f * t) * 255.0f));
    }
    err = scene::write_image_u8(path, w, h, 1, grey.data());
  }
  if (!err.empty()) return error_status("E6005", err);
  return {};
}

// ---- comparison -----------------------------------------------------------------------------
namespace {

double psnr_of(double rmse) { return rmse > 0.0 ? 20.0 * std::log10(1.0 / rmse) : std::numeric_limits<double>::infinity(); }

// One thread: OIIO's sums are then in a fixed order and the figures the same on every run.
OIIO::ImageBufAlgo::CompareResults oiio_compare(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, float fail,
                                                OIIO::ROI roi) {
  return OIIO::ImageBufAlgo::compare(a, b, fail, fail, roi, 1);
}

}  // namespace

Result<ImageComparison> compare_images(const std::string& a_path, const std::string& b_path, const CompareOptions& o) {
  using R = Result<ImageComparison>;
  if (!(o.fail >= 0.0f) || !(o.hard_fail >= 0.0f) || !(o.fail_percent >= 0.0f && o.fail_percent <= 100.0f))
    return R::failure(error_status("E6004", "thresholds must be >= 0 and the fail percentage in [0, 100]"));
  scene::Image ia, ib;
  if (std::string e = scene::read_image(a_path, &ia); !e.empty()) return R::failure(error_status("E6030", e));
  if (std::string e = scene::read_image(b_path, &ib); !e.empty()) return R::failure(error_status("E6030", e));
  if (ia.width != ib.width || ia.height != ib.height || ia.channels != ib.channels)
    return R::failure(error_status("E6031", "'" + a_path + "' is " + std::to_string(ia.width) + "x" +
                                                std::to_string(ia.height) + " with " + std::to_string(ia.channels) +
                                                " channel(s), '" + b_path + "' " + std::to_string(ib.width) + "x" +
                                                std::to_string(ib.height) + " with " + std::to_string(ib.channels)));
  const int w = ia.width, h = ia.height, nc = ia.channels;
  OIIO::ImageSpec spec(w, h, nc, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf a(spec, ia.pixels.data()), b(spec, ib.pixels.data());
  ImageComparison out;
  out.width = w;
  out.height = h;
  out.channels = nc;
  static const char* kNames[4] = {"R", "G", "B", "A"};
  static const char* kGrey[2] = {"Y", "A"};
  OIIO::ROI all = OIIO::get_roi(spec);
  for (int c = 0; c < nc; ++c) {
    OIIO::ROI roi = all;
    roi.chbegin = c;
    roi.chend = c + 1;
    auto r = oiio_compare(a, b, o.fail, roi);
    ChannelDifference d;
    d.name = nc <= 2 ? kGrey[c] : kNames[c];
    d.max = r.maxerror;
    d.mean = r.meanerror;
    d.rmse = r.rms_error;
    d.psnr = psnr_of(r.rms_error);
    out.per_channel.push_back(d);
  }
  auto r = oiio_compare(a, b, o.fail, all);
  out.all = ChannelDifference{"all", r.maxerror, r.meanerror, r.rms_error, psnr_of(r.rms_error)};
  out.max_x = r.maxx;
  out.max_y = r.maxy;
  out.pixels_over_fail = r.nfail;
  out.pixels_over_hard_fail = oiio_compare(a, b, o.hard_fail, all).nfail;
  // OIIO's differences of NaN or infinite values compare false with every threshold: a pixel
  // where the images disagree about being finite fails here, whatever the thresholds.
  for (size_t i = 0; i < size_t(w) * size_t(h); ++i) {
    bool mismatch = false;
    for (int c = 0; c < nc; ++c) {
      const float x = ia.pixels[i * size_t(nc) + size_t(c)], y = ib.pixels[i * size_t(nc) + size_t(c)];
      const bool same_nonfinite = (std::isnan(x) && std::isnan(y)) || (std::isinf(x) && x == y);
      if ((!std::isfinite(x) || !std::isfinite(y)) && !same_nonfinite) {
        mismatch = true;
        out.per_channel[size_t(c)].max = std::numeric_limits<double>::infinity();
      }
    }
    if (mismatch) {
      ++out.pixels_over_fail;
      ++out.pixels_over_hard_fail;
      if (!std::isinf(out.all.max)) {
        out.max_x = int(i % size_t(w));
        out.max_y = int(i / size_t(w));
      }
      out.all.max = std::numeric_limits<double>::infinity();
    }
  }
  const double allowed = double(o.fail_percent) / 100.0 * double(w) * double(h);
  out.passed = out.pixels_over_hard_fail == 0 && double(out.pixels_over_fail) <= allowed;
  if (!o.diff_path.empty()) {
    scene::Image diff = ia;
    for (size_t i = 0; i < diff.pixels.size(); ++i) {
      const bool alpha = nc == 4 && i % 4 == 3;
      diff.pixels[i] = alpha ? 1.0f : std::fabs(ia.pixels[i] - ib.pixels[i]);
    }
    if (std::string e = scene::write_image_float(o.diff_path, diff, lower_extension(o.diff_path) == ".exr" ? 32 : 8);
        !e.empty())
      return R::failure(error_status("E6005", e));
  }
  return R(std::move(out));
}

}  // namespace fxr
