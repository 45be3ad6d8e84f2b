// fxr trace-vertex: one vertex through the vertex shader, the clip tests, the perspective
// divide and snapping (include/fxr/trace.h).
#include <fxr/trace.h>

#include <cstdio>

#include "commands.h"

namespace fxr::cli {

int run_trace_vertex(const TraceVertexOptions& o) {
  PreparedScene scene;
  if (int rc = prepare_scene(o.scene, false, &scene)) return rc;
  if (Status st = begin_vertex_trace(*scene.renderer, o.vertex); !st) {
    print(st);
    return 2;
  }
  if (!draw_scene(scene)) return 1;
  auto traces = end_vertex_trace(*scene.renderer);
  if (!traces) {
    print(traces.status());
    return 1;
  }
  if (traces.value().empty()) {
    std::fprintf(stderr, "fxr: error E6004: no mesh of the scene has a vertex %u\n", o.vertex);
    return 2;
  }
  std::fputs(
      format_vertex_trace(traces.value(), o.json ? DescribeFormat::Json : DescribeFormat::Text)
          .c_str(),
      stdout);
  return 0;
}

}  // namespace fxr::cli
