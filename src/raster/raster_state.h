// The render states the pipeline consumes, with Direct3D 9's enumeration values and
// defaults (../shared/spec/d3d9-reference.md §2). The effect layer translates a pass's state
// assignments into this struct; the pipeline never sees names.
#pragma once

#include <cstdint>

namespace fxr::raster {

enum class Cmp : uint8_t {  // D3DCMPFUNC
  Never = 1, Less = 2, Equal = 3, LessEqual = 4, Greater = 5, NotEqual = 6, GreaterEqual = 7,
  Always = 8,
};
enum class Cull : uint8_t { None = 1, CW = 2, CCW = 3 };  // D3DCULL: which winding is culled
enum class FillMode : uint8_t { Point = 1, Wireframe = 2, Solid = 3 };
enum class ShadeMode : uint8_t { Flat = 1, Gouraud = 2 };
enum class Blend : uint8_t {  // D3DBLEND
  Zero = 1, One = 2, SrcColor = 3, InvSrcColor = 4, SrcAlpha = 5, InvSrcAlpha = 6,
  DestAlpha = 7, InvDestAlpha = 8, DestColor = 9, InvDestColor = 10, SrcAlphaSat = 11,
  BothSrcAlpha = 12, BothInvSrcAlpha = 13, BlendFactor = 14, InvBlendFactor = 15,
};
enum class BlendOp : uint8_t { Add = 1, Subtract = 2, RevSubtract = 3, Min = 4, Max = 5 };
enum class StencilOp : uint8_t {
  Keep = 1, Zero = 2, Replace = 3, IncrSat = 4, DecrSat = 5, Invert = 6, Incr = 7, Decr = 8,
};
enum class Topology : uint8_t {  // D3DPRIMITIVETYPE
  PointList = 1, LineList = 2, LineStrip = 3, TriangleList = 4, TriangleStrip = 5,
  TriangleFan = 6,
};

enum class FogMode : uint8_t { None = 0, Exp = 1, Exp2 = 2, Linear = 3 };  // D3DFOGMODE

// The fixed fog states (D3DRS_FOG*, d3d9-reference §2 defaults). raster/fog.h turns them into
// the fog stage of a draw.
struct FogState {
  bool enable = false;
  uint32_t color = 0;  // D3DCOLOR 0xAARRGGBB; alpha is not used
  FogMode table_mode = FogMode::None;   // pixel fog; takes precedence over vertex fog
  FogMode vertex_mode = FogMode::None;  // vertex fog (fixed-function vertex processing only)
  float start = 0.0f, end = 1.0f, density = 1.0f;
  bool range = false;  // RangeFogEnable: vertex fog from the eye distance instead of eye z
};

struct Rect {
  int left = 0, top = 0, right = 0, bottom = 0;  // right/bottom exclusive
};

struct StencilFace {
  StencilOp fail = StencilOp::Keep, zfail = StencilOp::Keep, pass = StencilOp::Keep;
  Cmp func = Cmp::Always;
};

struct RasterState {
  // Depth
  bool z_enable = true;
  bool z_write_enable = true;
  Cmp z_func = Cmp::LessEqual;
  float depth_bias = 0.0f;              // D3D9: added to z in normalized depth units
  float slope_scale_depth_bias = 0.0f;  // times max(|dz/dx|, |dz/dy|)
  // Geometry
  Cull cull_mode = Cull::CCW;
  FillMode fill_mode = FillMode::Solid;
  ShadeMode shade_mode = ShadeMode::Gouraud;
  uint32_t clip_plane_enable = 0;  // bit i enables clip_planes[i] (clip space, keep >= 0)
  float clip_planes[6][4] = {};
  bool clipping = true;
  // Output merger
  bool scissor_test_enable = false;
  Rect scissor;  // used only when enabled
  bool alpha_test_enable = false;
  Cmp alpha_func = Cmp::Always;
  uint32_t alpha_ref = 0;  // 0..255, compared as AlphaRef / 255
  bool stencil_enable = false;
  bool two_sided_stencil = false;
  StencilFace stencil_cw;   // D3DRS_STENCIL*
  StencilFace stencil_ccw;  // D3DRS_CCW_STENCIL*
  uint32_t stencil_ref = 0, stencil_mask = 0xffffffff, stencil_write_mask = 0xffffffff;
  bool alpha_blend_enable = false;
  Blend src_blend = Blend::One, dest_blend = Blend::Zero;
  BlendOp blend_op = BlendOp::Add;
  bool separate_alpha_blend_enable = false;
  Blend src_blend_alpha = Blend::One, dest_blend_alpha = Blend::Zero;
  BlendOp blend_op_alpha = BlendOp::Add;
  uint32_t blend_factor = 0xffffffff;  // D3DCOLOR ARGB
  uint32_t color_write_enable = 0xf;   // bit 0 red, 1 green, 2 blue, 3 alpha
  bool srgb_write_enable = false;
  FogState fog;
};

struct Viewport {  // D3DVIEWPORT9
  int x = 0, y = 0, width = 0, height = 0;
  float min_z = 0.0f, max_z = 1.0f;
};

}  // namespace fxr::raster
