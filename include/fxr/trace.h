// fxr — tracing the pipeline (issue 10): the history of one pixel, the stages of one frame and
// the journey of one vertex, with the values the normal render computes, bit for bit.
//
// A trace is begun on a Renderer, the frame is drawn as usual (Renderer::draw, any number of
// meshes and passes), and the trace is ended, which returns what it recorded and leaves the
// renderer untraced. The image drawn under a trace is the same as without one.
#pragma once

#include <fxr/fxr.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fxr {

// What became of a fragment: written, or why not.
enum class FragmentFate : uint8_t {
  Written,          // passed every test; colour stored (through the write mask)
  OutsideTriangle,  // the pixel's sample is outside the triangle (in its bounding box)
  FillRule,         // the sample lies exactly on an edge that is not top or left
  Clipped,          // the unclipped triangle covers the sample; clipping removed that part
  Culled,           // the triangle covers the sample but was culled (winding or zero area)
  Discarded,        // the pixel shader killed it (discard / clip / texkill)
  AlphaTest,
  Stencil,
  Depth,
  ColorMask,  // passed, but ColorWriteEnable is 0: nothing stored
};
const char* fragment_fate_name(FragmentFate fate);  // "written", "outside-triangle", ...

struct NamedValue {
  std::string name;  // "TEXCOORD0.x"
  float value = 0.0f;
};

struct Fragment {
  int draw = 0;  // draw call (mesh x pass) since the trace began
  int pass = 0;
  std::string pass_name;
  uint32_t primitive = 0;  // triangle of the mesh (in index order)
  int piece = 0;           // triangle of its clipped polygon (0 when not clipped)
  bool clipped = false;    // the primitive was clipped
  bool front = true;       // clockwise on screen
  FragmentFate fate = FragmentFate::Written;
  std::string reason;  // a sentence saying what happened
  // Coverage: the three edge functions at the sample (all >= 0 covers; set-up triangles only).
  bool has_edges = false;
  std::array<int64_t, 3> edges{};
  // Fragments the rasterizer produced (fate Discarded and later):
  bool shaded = false;
  std::array<float, 3> barycentrics{};  // perspective-correct b0, b1, b2 (b0 = 1 - b1 - b2)
  std::vector<NamedValue> inputs;       // the pixel shader's inputs, as it read them
  std::array<float, 4> shader_color{};  // COLOR0 as the shader wrote it
  bool shader_depth = false;            // depth below is the shader's DEPTH output
  float depth = 0.0f;                   // depth tested: interpolated + bias, or the shader's
  // Output merger (fragments that survived the shader):
  bool alpha_test = false, alpha_passed = true;
  bool stencil_test = false, stencil_passed = true;
  bool depth_test = false, depth_passed = true;
  uint32_t depth_stored = 0;                   // the fragment's depth in the buffer's format
  uint32_t depth_before = 0, depth_after = 0;  // the buffer's word (D24: integer; D32F: bits)
  uint8_t stencil_before = 0, stencil_after = 0;
  bool blend = false;
  std::string blend_equation;           // e.g. "src * SRCALPHA + dest * INVSRCALPHA"
  std::array<float, 4> blend_source{};  // the shader colour as blended (saturated for unorm)
  std::array<float, 4> color_before{}, color_after{};  // the target pixel (blend dest, result)
  uint32_t write_mask = 0xf;
};

struct PixelHistory {
  int x = 0, y = 0;
  bool d32f = false;                // depth words are float bits (else D24 integers)
  std::vector<Fragment> fragments;  // in draw order
  std::array<float, 4> final_color{};
  uint32_t final_depth = 0;
  uint8_t final_stencil = 0;
};

// Records the history of pixel (x, y) over the next draws. E6004 when outside the target.
Status begin_pixel_history(Renderer& renderer, int x, int y);
// Ends the trace; E6004 when no pixel history was begun.
Result<PixelHistory> end_pixel_history(Renderer& renderer);
// The history as text (a block per fragment) or JSON (floats printed so that they read back
// to the same bits).
std::string format_pixel_history(const PixelHistory& history, DescribeFormat format);

// ---- one vertex (`fxr trace-vertex`) ---------------------------------------------------------
struct ClipTest {
  std::string plane;      // "w > 0", "near z >= 0", "far z <= w", "user 0", "guard band left", ...
  float distance = 0.0f;  // signed distance in clip space (inside >= 0)
  bool inside = true;     // as the clipper decides it
};
struct VertexTrace {
  int draw = 0, pass = 0;
  std::string pass_name;
  uint32_t vertex = 0;
  std::vector<NamedValue> inputs;   // the vertex shader's inputs, as fetched
  std::vector<NamedValue> outputs;  // its outputs the pixel shader reads (others are not computed)
  std::array<float, 4> clip{};      // POSITION: x, y, z, w
  std::vector<ClipTest> clip_tests;
  bool inside = true;          // inside every plane: triangles through it need no clipping
  bool projected = false;      // w > 0 and the snapped position fits 16.8
  std::array<float, 3> ndc{};  // x/w, y/w, z/w
  int32_t fixed_x = 0,
          fixed_y = 0;    // snapped screen position in 1/256 pixel (D3D10 centres applied)
  float screen_z = 0.0f;  // viewport depth MinZ + z/w (MaxZ - MinZ)
};
// Records vertex `vertex` of the next draws. E6004 when a trace is already running.
Status begin_vertex_trace(Renderer& renderer, uint32_t vertex);
// One entry per draw and pass whose mesh has that vertex; E6004 when none was begun.
Result<std::vector<VertexTrace>> end_vertex_trace(Renderer& renderer);
std::string format_vertex_trace(const std::vector<VertexTrace>& traces, DescribeFormat format);

// ---- stepping through a shader (`fxr debug`) -------------------------------------------------
struct DebugStep {
  size_t pc = 0;
  std::string instruction;         // disassembled, with the source line it came from
  std::vector<NamedValue> reads;   // registers read, values in the traced lane ("v3", "r12", "c")
  std::vector<NamedValue> writes;  // registers written, values in the traced lane after the step
  std::vector<std::array<float, 4>> quad;  // derivatives: the source's four quad lanes
  bool killed = false;                     // the traced lane was killed by this step
};
struct ShaderDebug {
  std::string stage;  // "pixel" or "vertex"
  int draw = 0, pass = 0;
  std::string pass_name;
  uint32_t primitive = 0;     // pixel: the triangle; vertex: the vertex
  int x = 0, y = 0;           // pixel: the pixel
  int lane = 0;               // the traced lane in its quad (0 top-left, 1 top-right, 2, 3)
  unsigned helper_lanes = 0;  // bit i: quad lane i is a helper (not covered; runs for derivatives)
  std::vector<DebugStep> steps;
  std::vector<NamedValue> outputs;  // the shader's outputs in the traced lane
  bool killed = false;
  bool matches_render = false;  // the outputs equal, bit for bit, what the render used
};
// Steps through the pixel shader of every fragment that reaches pixel (x, y) in the next draws.
Status begin_pixel_debug(Renderer& renderer, int x, int y);
// Steps through the vertex shader for vertex `vertex` in the next draws.
Status begin_vertex_debug(Renderer& renderer, uint32_t vertex);
// Ends either; E6004 when none was begun.
Result<std::vector<ShaderDebug>> end_shader_debug(Renderer& renderer);
std::string format_shader_debug(const std::vector<ShaderDebug>& runs, DescribeFormat format);

// ---- the stages of one frame (`fxr stages`) -------------------------------------------------
struct StageImage {
  std::string name;     // file stem in pipeline order: "01-object-space", ...
  std::string title;    // "Object space"
  std::string caption;  // one sentence: what the image shows
  std::string section;  // the tutorial section that explains it: "2.3 Back Face Culling, z-Buffer"
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // row 0 at the top
};
// Records the next draws for the stage images; E6004 when a trace is already running.
Status begin_stage_capture(Renderer& renderer);
// Ends the capture: the images of the stages in pipeline order (the mesh in object space, clip
// space, after clipping, after culling, the pixel grid with sample points, coverage, depth,
// overdraw, pixel shader output, the final image). E6004 when no capture was begun.
Result<std::vector<StageImage>> end_stage_capture(Renderer& renderer);
// Writes a stage image as PNG, atomically (E6005 when it cannot).
Status write_stage_image(const StageImage& image, const std::string& path);

}  // namespace fxr
