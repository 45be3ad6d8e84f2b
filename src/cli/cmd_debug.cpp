// fxr debug: steps through the pixel shader of a pixel (--at X,Y) or the vertex shader of a
// vertex (--vertex I), instruction by instruction with the source line beside each and the
// registers each reads and writes (include/fxr/trace.h).
#include <fxr/trace.h>

#include <cstdio>

#include "commands.h"

namespace fxr::cli {

int run_debug(const DebugOptions& o) {
  if (o.at.empty() == !o.vertex.has_value()) {
    std::fprintf(
        stderr,
        "fxr: error E6004: give --at X,Y (a pixel) or --vertex I (a vertex), one of them\n");
    return 2;
  }
  int x = 0, y = 0;
  if (!o.at.empty() && !parse_point(o.at, &x, &y)) {
    std::fprintf(stderr, "fxr: error E6004: bad --at '%s' (expected X,Y)\n", o.at.c_str());
    return 2;
  }
  PreparedScene scene;
  if (int rc = prepare_scene(o.scene, false, &scene)) return rc;
  Status st = o.vertex ? begin_vertex_debug(*scene.renderer, *o.vertex)
                       : begin_pixel_debug(*scene.renderer, x, y);
  if (!st) {
    print(st);
    return 2;
  }
  if (!draw_scene(scene)) return 1;
  auto runs = end_shader_debug(*scene.renderer);
  if (!runs) {
    print(runs.status());
    return 1;
  }
  if (runs.value().empty()) {
    if (o.vertex) {
      std::fprintf(stderr, "fxr: error E6004: no mesh of the scene has a vertex %u\n", *o.vertex);
      return 2;
    }
    std::printf("no fragment reached pixel %d,%d: the pixel shader did not run there\n", x, y);
    return 0;
  }
  std::fputs(format_shader_debug(runs.value(), o.json ? DescribeFormat::Json : DescribeFormat::Text)
                 .c_str(),
             stdout);
  return 0;
}

}  // namespace fxr::cli
