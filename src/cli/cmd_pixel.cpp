// fxr pixel: the history of one pixel — every fragment that reached it in draw order, what
// the pipeline computed for it and why it was or was not written (include/fxr/trace.h).
#include <fxr/trace.h>

#include <cstdio>

#include "commands.h"

namespace fxr::cli {

bool parse_point(const std::string& s, int* x, int* y) {
  int a = 0, b = 0;
  char comma = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &a, &comma, &b, &extra) != 3 || comma != ',') return false;
  *x = a;
  *y = b;
  return true;
}

int run_pixel(const PixelOptions& o) {
  int x = 0, y = 0;
  if (!parse_point(o.at, &x, &y)) {
    std::fprintf(stderr, "fxr: error E6004: bad --at '%s' (expected X,Y)\n", o.at.c_str());
    return 2;
  }
  PreparedScene scene;
  if (int rc = prepare_scene(o.scene, false, &scene)) return rc;
  if (Status st = begin_pixel_history(*scene.renderer, x, y); !st) {
    print(st);
    return 2;
  }
  if (!draw_scene(scene)) return 1;
  auto history = end_pixel_history(*scene.renderer);
  if (!history) {
    print(history.status());
    return 1;
  }
  std::fputs(
      format_pixel_history(history.value(), o.json ? DescribeFormat::Json : DescribeFormat::Text)
          .c_str(),
      stdout);
  return 0;
}

}  // namespace fxr::cli
