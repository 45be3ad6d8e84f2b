// Names of render-state values as traces print them (D3D9's spelling without the prefix).
#pragma once

#include <string>

#include "raster/output_merger.h"
#include "raster/raster_state.h"

namespace fxr::trace {

const char* cmp_name(raster::Cmp c);      // LESSEQUAL
const char* cull_name(raster::Cull c);    // CCW
const char* blend_name(raster::Blend b);  // SRCALPHA
// "src * SRCALPHA + dest * INVSRCALPHA" (colour; the alpha equation after " ; alpha: " when it
// differs).
std::string blend_equation(const raster::OutputMergerPlan& plan);
// The clip planes (clip.h order, as make_clip_planes builds them for `state`) whose bits are
// set in `outcodes`: "the far plane (z <= w)", joined with " and ".
std::string clip_plane_names(const raster::RasterState& state, uint32_t outcodes);

}  // namespace fxr::trace
