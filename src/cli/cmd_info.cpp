// fxr info: an effect's user interface (Effect::describe) as text or JSON.
// Exit status: 0, or 1 (with the diagnostics on stderr) when the effect does not load.
#include <fxr/fxr.h>

#include <cstdio>
#include <string>

#include "commands.h"

namespace fxr::cli {

int run_info(const InfoOptions& o) {
  if (o.diagnostics_format != "fxr" && o.diagnostics_format != "fxc") {
    std::fprintf(stderr, "fxr info: error E6004: --diagnostics-format must be fxr or fxc\n");
    return 2;
  }
  LoadOptions lo = load_options(o.defines, o.include_paths);
  lo.fxc_diagnostics = o.diagnostics_format == "fxc";
  auto effect = Effect::from_file(o.effect, lo);
  std::fputs(effect.status().text.c_str(), stderr);
  if (!effect) return 1;
  std::fputs(effect->describe(o.json ? DescribeFormat::Json : DescribeFormat::Text).c_str(),
             stdout);
  if (o.json) return 0;
  // The render targets a script draws into, sized for `fxr render`'s default 512x512.
  auto targets = render_targets(effect.value(), 512, 512);
  std::fputs(targets.status().text.c_str(), stderr);
  if (!targets) return 1;
  if (targets->empty()) return 0;
  std::printf("\nrender targets (for a 512x512 viewport):\n");
  for (const RenderTargetInfo& t : targets.value())
    std::printf("  %s: %s %s %dx%d%s\n", t.name.c_str(), t.depth ? "depth" : "colour",
                t.format.c_str(), t.width, t.height,
                t.depth ? "" : (", " + std::to_string(t.mip_levels) + " level(s)").c_str());
  return 0;
}

}  // namespace fxr::cli
