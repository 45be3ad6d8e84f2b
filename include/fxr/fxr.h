// fxr — a reference rasterizer for Direct3D 9 HLSL effect (.fx) files. The public API.
//
// Conventions (../shared/spec/RULES.md; every one is tested):
//   * Matrices are D3DX's: row-major storage m[row][col], row vectors, v' = v * M, so a chain
//     is World * View * Projection; the frame is left-handed (+x right, +y up, +z forward).
//   * Clip volume: -w <= x <= w, -w <= y <= w, 0 <= z <= w, w > 0; near and far are clipped
//     exactly in homogeneous space, x and y through a guard band.
//   * Viewport: Xs = X + (x/w + 1) W/2, Ys = Y + (1 - y/w) H/2, Zs = MinZ + z/w (MaxZ - MinZ).
//   * Pixel centres are at integer coordinates (D3D9): pixel (i, j) samples screen point
//     (i, j); RenderOptions::d3d10_pixel_centers samples (i + 0.5, j + 0.5).
//   * Positions snap to 16.8 fixed point; coverage uses the top-left rule exactly as D3D10
//     defines it; shared edges are never hit twice or missed.
//   * Front faces are clockwise on screen; CullMode CCW (the default) culls counter-clockwise.
//   * Pixel order: shader (discard) -> scissor -> alpha test -> stencil/depth -> blend ->
//     colour mask. Depth is D24 (round to nearest) unless D32F is asked for.
//   * Arithmetic is IEEE single precision without fused multiply-add, denormals flushed to
//     zero on every thread; the image is the same bytes for any thread count, tile size and
//     SIMD width.
// Errors are values: every fallible call returns a Status or a Result carrying diagnostics
// with file, line and column. Nothing is printed and nothing is thrown at the caller.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fxr {

// ---- diagnostics ----------------------------------------------------------------------------
enum class Severity : uint8_t { Note, Warning, Error };

struct Diagnostic {
  Severity severity = Severity::Error;
  std::string code;     // stable: E2001, W3001, ... (E9xxx: not implemented)
  std::string file;     // empty when not about a source file
  int line = 0, column = 0;
  std::string message;
};

struct Status {
  std::vector<Diagnostic> diagnostics;
  std::string text;  // the diagnostics formatted as `file:line:col: error CODE: message` + source line + caret
  bool ok() const;
  explicit operator bool() const { return ok(); }
};

// A value or the diagnostics that explain why there is none.
template <class T>
class Result {
 public:
  Result(T value, Status status = {}) : value_(std::move(value)), status_(std::move(status)) {}
  static Result failure(Status status) { return Result(std::move(status)); }
  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  T* operator->() { return &*value_; }
  const Status& status() const { return status_; }  // warnings even on success

 private:
  explicit Result(Status s) : status_(std::move(s)) {}
  std::optional<T> value_;
  Status status_;
};

// ---- math -----------------------------------------------------------------------------------
using Vec3 = std::array<float, 3>;
using Matrix = std::array<float, 16>;  // D3DX row-major: m[row * 4 + col]

Matrix identity();
Matrix multiply(const Matrix& a, const Matrix& b);  // a then b (row vectors)
Matrix look_at_lh(Vec3 eye, Vec3 at, Vec3 up);     // D3DXMatrixLookAtLH
Matrix perspective_fov_lh(float fovy_radians, float aspect, float znear, float zfar);
Matrix scaling(float x, float y, float z);
Matrix translation(float x, float y, float z);
Matrix rotation_x(float radians);
Matrix rotation_y(float radians);

struct Camera {
  Matrix view = identity();
  Matrix projection = identity();
  // The peers' scene camera: eye (0, 0, -3) at the origin, +y up, 45 degrees, near 0.1, far 100.
  static Camera default_for(int width, int height);
};

// ---- effects --------------------------------------------------------------------------------
struct LoadOptions {
  std::vector<std::string> include_paths;
  std::vector<std::pair<std::string, std::string>> defines;  // NAME, VALUE
  // Status::text in fxc's form, `file(line,col): error X####: message`, for tools that parse it.
  bool fxc_diagnostics = false;
};

enum class DescribeFormat : uint8_t { Text, Json };

struct AnnotationInfo {
  std::string name, type;
  std::vector<float> numbers;
  std::string text;
};

struct ParameterInfo {
  std::string name, type, semantic;
  std::vector<AnnotationInfo> annotations;
  std::vector<float> value;  // current numeric value (row-major for matrices)
  std::string string_value;
};

struct PassInfo {
  std::string name;
  std::string vertex_shader, pixel_shader;  // "vs_2_0 VS" or empty
};

struct TechniqueInfo {
  std::string name;
  std::vector<PassInfo> passes;
  std::vector<AnnotationInfo> annotations;
};

class Effect {
 public:
  static Result<Effect> from_file(const std::string& path, const LoadOptions& options = {});
  static Result<Effect> from_string(const std::string& name, const std::string& text,
                                    const LoadOptions& options = {});
  Effect(Effect&&) noexcept;
  Effect& operator=(Effect&&) noexcept;
  ~Effect();

  std::vector<ParameterInfo> parameters() const;
  std::vector<TechniqueInfo> techniques() const;
  // Sets a numeric parameter (scalars in row-major order; the count must match the type).
  Status set(const std::string& name, const std::vector<float>& value);
  // Sets every parameter with this semantic (case-insensitive); error if there is none.
  Status set_by_semantic(const std::string& semantic, const std::vector<float>& value);
  // Texels of the texture parameter NAME (or of the texture that sampler NAME reads) come from
  // FILE instead of the effect's ResourceName annotation; the file is read at the next draw
  // (an unreadable file fails that draw, E6020). Error E6023 when the effect has no texture
  // parameter or sampler of that name. Setting a name again replaces its file.
  Status set_texture_file(const std::string& name, const std::string& path);
  // The effect's user interface, as `fxr info` prints it: every parameter (type, semantic,
  // annotations, default), texture and sampler state, technique, pass and state assignment,
  // and the inputs and outputs of each pass's shaders (or why a shader does not compile).
  std::string describe(DescribeFormat format = DescribeFormat::Text) const;
  // The compiled shaders of a pass as text: "bytecode" or "ir".
  Result<std::string> dump(const std::string& technique, const std::string& pass, const std::string& what) const;

  struct Impl;
  Impl* impl() const { return impl_.get(); }

 private:
  explicit Effect(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// ---- geometry -------------------------------------------------------------------------------
// Vertex data by semantic: each stream holds `components` floats per vertex; absent streams
// read as D3D9's default (0, 0, 0, 1).
struct VertexStream {
  std::string semantic;  // POSITION0, NORMAL0, TEXCOORD0/1, TANGENT0, BINORMAL0, COLOR0/1
  int components = 3;
  std::vector<float> data;
};

// A mesh ready to draw. Built from streams (converted once) or loaded.
class Mesh {
 public:
  // Validates and converts: every stream must have the same vertex count and 1..4
  // components; indices must be < the vertex count and a multiple of 3.
  static Result<Mesh> from_streams(const std::vector<VertexStream>& streams,
                                   const std::vector<uint32_t>& indices = {});
  size_t vertex_count() const;
  size_t triangle_count() const;
  Matrix world = identity();  // the node transform of a loaded scene (identity otherwise)

  struct Impl;
  const Impl* impl() const { return impl_.get(); }
  explicit Mesh(std::shared_ptr<const Impl> impl);

 private:
  std::shared_ptr<const Impl> impl_;
};

// All meshes of a glTF file's default scene with their node transforms.
Result<std::vector<Mesh>> load_scene(const std::string& path);
// A built-in primitive: sphere, torus, box, cylinder, plane, quad, teapot.
Result<Mesh> primitive(const std::string& name);

// ---- rendering ------------------------------------------------------------------------------
enum class Simd : uint8_t { Best, Scalar, Generic, Sse4, Avx2, Avx512 };
bool simd_supported(Simd simd);
const char* simd_name(Simd simd);

// How precisely shaders are evaluated (`fxr bench --precision`; the trade-off bench/report
// measures). Exact: IEEE single precision by the rules above (the default). Fast: pow, exp2,
// log2 and normalize's 1/sqrt by cheaper approximations (relative error about 1e-5), still
// identical for every thread count and SIMD width. DoubleReference: the draw's coverage and
// depth decisions as Exact, but vertex and pixel shaders, interpolation and blending evaluated
// again in double precision with libm's functions: one thread, many times slower; it is the
// reference the error figures are measured against, not a rendering mode.
enum class Precision : uint8_t { Exact, Fast, DoubleReference };

struct RenderOptions {
  int width = 512, height = 512;
  unsigned threads = 0;  // 0: all cores
  int tile_size = 64;    // a positive multiple of 8
  Simd simd = Simd::Best;
  bool d3d10_pixel_centers = false;
  bool float_target = false;  // A32B32G32R32F instead of A8R8G8B8
  bool depth_d32f = false;    // D32F instead of D24S8
  Precision precision = Precision::Exact;
  std::array<float, 4> clear_color = {32.0f / 255.0f, 32.0f / 255.0f, 64.0f / 255.0f, 1.0f};
  float clear_depth = 1.0f;
};

// One mesh of Renderer::draw over items.
struct DrawItem {
  const Mesh* mesh = nullptr;  // must stay alive during the draw
  Matrix world = identity();
  std::vector<std::pair<std::string, std::vector<float>>> parameters;  // name -> values
};

struct DrawTimings {
  double compile_ms = 0, vertex_ms = 0, raster_ms = 0;
  uint64_t triangles = 0, quads_shaded = 0;
};

class Renderer {
 public:
  // Fails on bad options (size, tile size, an unsupported SIMD width).
  static Result<Renderer> create(const RenderOptions& options);
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  ~Renderer();

  void clear();
  // Draws the mesh with every pass of the technique ("" = the first). `world` is bound to
  // World and the matrices derived from it; the camera to View and Projection.
  Status draw(Effect& effect, const std::string& technique, const Mesh& mesh, const Matrix& world,
              const Camera& camera, DrawTimings* timings = nullptr);
  // The same for several meshes at once, each with its Mesh::world: mesh after mesh, every
  // pass of each. A scripted technique (render-to-texture) runs its script once over all of
  // them (Draw=Geometry and ScriptExternal draw every mesh), which one draw per mesh cannot.
  Status draw(Effect& effect, const std::string& technique, const std::vector<Mesh>& meshes, const Camera& camera,
              DrawTimings* timings = nullptr);
  // The same for items that each carry their own transform and parameter values (a layer
  // colour, a material): item after item, every pass of each, the item's values set for its
  // passes only (as Effect::set takes them: scalars in row-major order) and the effect's own
  // values restored after it. The result is the same as one draw per item with Effect::set
  // between them, but drawing them in one call lets the rasterizer keep each tile of the
  // targets in cache across all of the items (much faster for many layers over the same
  // pixels). E6010 for an unknown parameter and E6011 for a wrong number of values, before
  // anything is drawn.
  Status draw(Effect& effect, const std::string& technique, const std::vector<DrawItem>& items,
              const Camera& camera, DrawTimings* timings = nullptr);
  int width() const;
  int height() const;
  // Pixels, row 0 at the top: RGBA 8-bit (A8R8G8B8 targets) or float (float targets).
  std::vector<uint8_t> rgba8() const;
  std::vector<float> rgba_float() const;
  std::vector<float> depth() const;  // [0, 1] per pixel
  // Writes the colour image (PNG, EXR, ... by extension) atomically.
  Status write_image(const std::string& path, bool with_alpha = false) const;

  struct Impl;
  Impl* impl() const { return impl_.get(); }

 private:
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// ---- host: cameras, scenes, lights, time, parameters as text, outputs, comparison -----------
// (issue 7; the `fxr render` and `fxr compare` commands are built on these.)

// The lens of a perspective camera (D3DXMatrixPerspectiveFovLH).
struct CameraLens {
  float fovy_degrees = 45.0f;  // vertical field of view, in (0, 180)
  float znear = 0.1f, zfar = 100.0f;  // 0 < znear < zfar
};
// A camera at `eye` looking at `at` with `up` (D3DXMatrixLookAtLH), the aspect of a
// width x height viewport. E6004 when eye == at, up is parallel to the view direction or the
// lens is out of range.
Result<Camera> camera_look_at(Vec3 eye, Vec3 at, Vec3 up, const CameraLens& lens, int width, int height);
// A camera on a sphere around `at`: yaw turns about +y (0: at -z looking along +z, 90: at -x
// looking along +x), pitch raises the eye (-90 < pitch < 90), both in degrees; up is +y.
// Orbit (0, 0, 3) is the default camera. E6004 for a non-positive distance or a bad lens.
Result<Camera> camera_orbit(float yaw_degrees, float pitch_degrees, float distance, Vec3 at,
                            const CameraLens& lens, int width, int height);

// A camera found in a scene file (glTF perspective camera on a node of the default scene).
struct SceneCamera {
  Matrix view = identity();
  float yfov_radians = 0.785398163f;
  float znear = 0.1f, zfar = 100.0f;
  std::optional<float> aspect;  // absent: the viewport's
};
struct Scene {
  std::vector<Mesh> meshes;  // each with its node transform in Mesh::world
  std::optional<SceneCamera> camera;
};
// Every mesh of a glTF file's default scene and its first camera. Errors: E6001 unreadable,
// E6002 malformed (bad JSON, truncated, accessor out of bounds), E6003 unsupported.
Result<Scene> load_scene_file(const std::string& path);
// The scene camera as View and Projection for a width x height viewport.
Camera camera_from_scene(const SceneCamera& camera, int width, int height);

// Light objects: parameters annotated `string Object = "PointLight"` (DirectionalLight,
// SpotLight; "Light" takes any kind) with the semantic Position, Direction or
// Diffuse/Color/Specular receive the position, direction or colour of a light of that kind;
// the n-th such parameter of a semantic and space takes the n-th light. `string Space = "View"` asks
// for view-space values (default: world space). Without lights of a kind the parameters keep
// their values.
enum class LightKind : uint8_t { Point, Directional, Spot };
struct Light {
  LightKind kind = LightKind::Point;
  Vec3 position = {0.0f, 0.0f, 0.0f};
  Vec3 direction = {0.0f, 0.0f, 1.0f};  // where the light shines to (normalised on binding)
  std::array<float, 4> color = {1.0f, 1.0f, 1.0f, 1.0f};
};
void set_lights(Renderer& renderer, std::vector<Light> lights);

// The clock the Time (seconds), ElapsedTime / LastTime and FrameNumber semantics read for the
// next draws.
struct FrameTime {
  float time = 0.0f, elapsed = 0.0f;
  int frame = 0;
};
void set_frame_time(Renderer& renderer, const FrameTime& time);

// Sets a parameter from text as a command line gives it: numbers separated by commas (or
// spaces), one per component in row-major order; `true`/`false` for bools; #RRGGBB or
// #RRGGBBAA for float3/float4 colours; text for strings; a file name for a texture (as
// Effect::set_texture_file). Errors: E6010 no such parameter, E6011 the text does not fit the
// type (count, syntax, an integer given a fraction), E6013 the parameter cannot be set from
// text (samplers, shaders, structs), E7001 a texture file that does not exist.
// Warning W6002 when a value lies outside the UIMin/UIMax (or SasUiMin/SasUiMax) annotations.
Status set_parameter_text(Effect& effect, const std::string& name, const std::string& text);

// Writes the colour image by extension with `bits` per channel: 8 or 16 for PNG (16 keeps a
// float target's precision; an 8-bit target's values are widened), 16 (half) or 32 (float)
// for EXR. E6004 for another depth, E6005 when the file cannot be written (atomically: no
// partial file is ever left).
Status write_color_image(const Renderer& renderer, const std::string& path, int bits, bool with_alpha = false);
// Writes the depth buffer: EXR as one float channel Z in [0, 1]; any other format as a grey
// visualisation (the nearest written depth white, the farthest dark grey, untouched pixels
// black), so that depth is visible in an ordinary viewer. E6005 when it cannot be written.
Status write_depth_image(const Renderer& renderer, const std::string& path);

// Comparing two images (`fxr compare`, idiff's rules): a pixel fails when any channel differs
// by more than `fail`; the comparison fails when more than `fail_percent` percent of the
// pixels fail or any channel of any pixel differs by more than `hard_fail`.
struct CompareOptions {
  float fail = 1e-6f;
  float fail_percent = 0.0f;
  float hard_fail = 3.4e38f;  // none
  std::string diff_path;      // when set, |A - B| is written there (alpha, if any, set to 1)
};
struct ChannelDifference {
  std::string name;  // R, G, B, A (or the file's channel names)
  double max = 0, mean = 0, rmse = 0;
  double psnr = 0;  // 20 log10(1 / rmse), +infinity for identical channels
};
struct ImageComparison {
  int width = 0, height = 0, channels = 0;
  std::vector<ChannelDifference> per_channel;
  ChannelDifference all;  // over every channel
  int max_x = 0, max_y = 0;  // a pixel with the largest difference
  uint64_t pixels_over_fail = 0, pixels_over_hard_fail = 0;
  bool passed = false;
};
// Reads both images as float (integers normalised to [0, 1]) and compares them with
// OpenImageIO's ImageBufAlgo::compare. Errors: E6030 an image cannot be read, E6031 they differ
// in size or channel count, E6004 bad options, E6005 the difference image cannot be written.
Result<ImageComparison> compare_images(const std::string& a, const std::string& b, const CompareOptions& options = {});

// ---- render-to-texture (DXSAS 0.8 scripts) --------------------------------------------------
// An effect whose technique or passes carry a `Script` annotation draws as the script says
// (RenderColorTarget0=tex; Clear=Color; Draw=Buffer; ...: docs/api.md, src/host/script.h);
// its render targets are the texture parameters with semantic RENDERCOLORTARGET or
// RENDERDEPTHSTENCILTARGET, sized by Dimensions or ViewportRatio, in the annotated Format.
// Renderer::draw with an empty technique name takes the one the STANDARDSGLOBAL script names.
struct RenderTargetInfo {
  std::string name;    // the texture parameter
  bool depth = false;  // RENDERDEPTHSTENCILTARGET
  std::string format;  // "A8R8G8B8", "R32F", "D24S8", ...
  int width = 0, height = 0;
  int mip_levels = 1;  // levels samplers see (colour targets)
};
// The render targets of an effect for a renderer of this size, as a draw would create them.
// E6040 at the declaration for a bad Format, Dimensions or ViewportRatio.
Result<std::vector<RenderTargetInfo>> render_targets(const Effect& effect, int width, int height);
// The render targets of the last scripted effect `renderer` drew, with their contents kept
// after the draw (empty before any scripted draw).
std::vector<RenderTargetInfo> render_targets(const Renderer& renderer);
// A colour target's pixels as samplers read them: RGBA float, row 0 at the top, channels the
// format lacks filled as Direct3D 9 samples them (R32F -> (r, 1, 1, 1), L8 -> (l, l, l, 1)).
// A depth target gives its depth in [0, 1] in all four channels. E6042 for an unknown name.
Result<std::vector<float>> render_target_pixels(const Renderer& renderer, const std::string& name);
// Writes a render target as an image (as write_color_image: by extension, 8 or 16 bits for
// PNG, 16 or 32 for EXR; RGB), atomically. E6042 unknown name, E6004 bits, E6005 unwritable.
Status write_render_target_image(const Renderer& renderer, const std::string& name, const std::string& path,
                                 int bits = 8);

// Sets the calling thread's float environment as fxr's workers run (round to nearest,
// denormals flushed); fxr calls it itself where it computes on the caller's thread.
void set_float_environment();

}  // namespace fxr
