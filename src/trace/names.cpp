#include "trace/names.h"

#include <vector>

namespace fxr::trace {

const char* cmp_name(raster::Cmp c) {
  static const char* const kNames[] = {"?",       "NEVER",    "LESS",         "EQUAL", "LESSEQUAL",
                                       "GREATER", "NOTEQUAL", "GREATEREQUAL", "ALWAYS"};
  const unsigned i = static_cast<unsigned>(c);
  return i < 9 ? kNames[i] : "?";
}

const char* cull_name(raster::Cull c) {
  switch (c) {
    case raster::Cull::None:
      return "NONE";
    case raster::Cull::CW:
      return "CW";
    case raster::Cull::CCW:
      return "CCW";
  }
  return "?";
}

const char* blend_name(raster::Blend b) {
  static const char* const kNames[] = {"?",
                                       "ZERO",
                                       "ONE",
                                       "SRCCOLOR",
                                       "INVSRCCOLOR",
                                       "SRCALPHA",
                                       "INVSRCALPHA",
                                       "DESTALPHA",
                                       "INVDESTALPHA",
                                       "DESTCOLOR",
                                       "INVDESTCOLOR",
                                       "SRCALPHASAT",
                                       "BOTHSRCALPHA",
                                       "BOTHINVSRCALPHA",
                                       "BLENDFACTOR",
                                       "INVBLENDFACTOR"};
  const unsigned i = static_cast<unsigned>(b);
  return i < 16 ? kNames[i] : "?";
}

namespace {

std::string equation(raster::BlendOp op, raster::Blend src, raster::Blend dest) {
  const std::string s = std::string("src * ") + blend_name(src),
                    d = std::string("dest * ") + blend_name(dest);
  switch (op) {
    case raster::BlendOp::Add:
      return s + " + " + d;
    case raster::BlendOp::Subtract:
      return s + " - " + d;
    case raster::BlendOp::RevSubtract:
      return d + " - " + s;
    case raster::BlendOp::Min:
      return "min(src, dest)";
    case raster::BlendOp::Max:
      return "max(src, dest)";
  }
  return "?";
}

}  // namespace

std::string blend_equation(const raster::OutputMergerPlan& p) {
  std::string colour = equation(p.op, p.src, p.dest),
              alpha = equation(p.op_alpha, p.src_alpha, p.dest_alpha);
  return colour == alpha ? colour : colour + " ; alpha: " + alpha;
}

std::string clip_plane_names(const raster::RasterState& state, uint32_t outcodes) {
  std::vector<std::string> names = {"the w > 0 plane (behind the eye)"};
  if (state.clipping) {
    names.push_back("the near plane (z >= 0)");
    names.push_back("the far plane (z <= w)");
    for (int i = 0; i < 6; ++i)
      if (state.clip_plane_enable & (1u << i))
        names.push_back("user clip plane " + std::to_string(i));
  }
  for (const char* g : {"left", "right", "top", "bottom"})
    names.push_back(std::string("the ") + g + " guard band");
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!(outcodes & (1u << i))) continue;
    out += (out.empty() ? "" : " and ") + names[i];
  }
  return out.empty() ? "no plane" : out;
}

}  // namespace fxr::trace
