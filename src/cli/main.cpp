// fxr: the command-line program. Each subcommand lives in its own file (cmd_*.cpp); this
// one only parses the command line and dispatches.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"fxr: a reference rasterizer for Direct3D 9 effect (.fx) files"};
  app.require_subcommand(1);
  fxr::cli::RenderOptions render;
  fxr::cli::BenchOptions bench;
  fxr::cli::CompileOptions compile;
  fxr::cli::InfoOptions info;
  fxr::cli::ShaderTestOptions shader_test;
  fxr::cli::NormalmapOptions normalmap;

  CLI::App* r = app.add_subcommand("render", "render an effect into an image");
  fxr::cli::add_scene_options(r, &render.scene);
  r->add_option("-o,--output", render.output, "output image (PNG, EXR, ...); '#' runs become the frame number")
      ->required();
  r->add_option("--bits", render.bits, "bits per channel: PNG 8 or 16, EXR 16 or 32 (default 8, EXR 32)");
  r->add_flag("--alpha", render.alpha, "write the alpha channel too");
  r->add_option("--depth", render.depth, "also write the depth buffer (EXR: float, else a visualisation)");
  r->add_option("--dump-targets", render.dump_targets,
                "also write each render-target texture of a scripted effect as DIR/NAME.png (frames: NAME_####.png)");
  r->add_option("--frames", render.frames, "render frames A-B (or frame N), Time = frame / fps");
  r->add_option("--fps", render.fps, "frames per second for --frames")->default_val(30.0f);

  CLI::App* b = app.add_subcommand("bench", "time the frames of a peer scene");
  b->add_option("--scene", bench.scene, "phong_vs, phong_ps, fill, tiny_tris, blend, phong_ps_torus")->required();
  b->add_option("--threads", bench.threads, "worker threads (0: all cores)");
  b->add_option("--size", bench.size, "WxH")->default_val("1024x1024");
  b->add_option("--frames", bench.frames, "timed frames")->default_val(30);
  b->add_option("--warmup", bench.warmup, "untimed frames first")->default_val(3);
  b->add_option("--simd", bench.simd, "scalar, generic, sse4, avx2, avx512 (default: widest)");
  b->add_option("--tile-size", bench.tile_size, "tile size in pixels")->default_val(64);
  b->add_option("--peers", bench.peers_dir, "the peers folder (for meshes and effects)");
  b->add_option("--mesh", bench.mesh, "mesh to draw instead of the scene's");
  b->add_option("-o,--output", bench.output, "also write the last frame");
  b->add_option(
       "--precision", bench.precision,
       "exact, fast (approximate pow/exp2/log2/rsqrt) or double (the double-precision reference)")
      ->default_val("exact");
  b->add_option("--depth-format", bench.depth_format, "d24s8 or d32f")->default_val("d24s8");

  CLI::App* c = app.add_subcommand("compile", "compile a pass's shaders and dump them");
  c->add_option("effect", compile.effect, "the .fx file")->required();
  c->add_option("--technique", compile.technique, "technique name (default: the first)");
  c->add_option("--pass", compile.pass, "pass name (default: the first)");
  c->add_option("--dump", compile.dump, "ast|ir|bytecode")->default_val("bytecode");
  c->add_option("-D", compile.defines, "preprocessor macro NAME[=VALUE]");
  c->add_option("-I", compile.include_paths, "include path");

  CLI::App* in = app.add_subcommand("info", "describe an effect: parameters, textures, samplers, techniques, shaders");
  in->add_option("effect", info.effect, "the .fx file")->required();
  in->add_flag("--json", info.json, "JSON instead of text");
  in->add_option("-D", info.defines, "preprocessor macro NAME[=VALUE]");
  in->add_option("-I", info.include_paths, "include path");
  in->add_option("--diagnostics-format", info.diagnostics_format, "fxr (file:line:col) or fxc (file(line,col))")
      ->default_val("fxr");

  CLI::App* st = app.add_subcommand("shader-test", "run vkd3d .shader_test files at shader model 2/3");
  st->add_option("files", shader_test.files, "the .shader_test files")->required();
  st->add_option("--threads", shader_test.threads, "worker threads")->default_val(1);
  st->add_option("--simd", shader_test.simd, "scalar, generic, sse4, avx2, avx512 (default: widest)");
  st->add_flag("-v,--verbose", shader_test.verbose, "a line per block");

  CLI::App* nm = app.add_subcommand("normalmap", "a tangent-space normal map from a height field (tutorial 5.3)");
  nm->add_option("bump", normalmap.input, "the height field (a grey image; white is high)")->required();
  nm->add_option("-o,--output", normalmap.output, "the normal map (PNG: 8-bit, EXR: float)")->required();
  nm->add_option("--scale", normalmap.scale, "height scale (1: black to white over two texels tilts by atan 0.5)")
      ->default_val(1.0f);

  fxr::cli::CompareCommandOptions compare;
  CLI::App* cmp = app.add_subcommand("compare", "compare two images: exit 0 pass, 1 fail, 2 different size, 3 unreadable");
  cmp->add_option("a", compare.a, "the first image")->required();
  cmp->add_option("b", compare.b, "the second image")->required();
  cmp->add_option("--fail", compare.fail, "a pixel fails when a channel differs by more than this")->default_val(1e-6f);
  cmp->add_option("--fail-percent", compare.fail_percent, "percentage of pixels allowed to fail")->default_val(0.0f);
  cmp->add_option("--hard-fail", compare.hard_fail, "any channel differing by more than this fails the comparison");
  cmp->add_option("--diff", compare.diff, "write |A - B| to this image");

  fxr::cli::PixelOptions pixel;
  CLI::App* px = app.add_subcommand("pixel", "the history of one pixel: every fragment, its values and its fate");
  fxr::cli::add_scene_options(px, &pixel.scene, true);
  px->add_option("--at", pixel.at, "the pixel X,Y (0,0 is the top left)")->required();
  px->add_flag("--json", pixel.json, "JSON instead of text");

  fxr::cli::StagesOptions stages;
  CLI::App* sg = app.add_subcommand("stages", "one image per pipeline stage of one frame, and an index.html");
  fxr::cli::add_scene_options(sg, &stages.scene);
  sg->add_option("-o,--output", stages.output, "the folder for the images and index.html")->required();

  fxr::cli::TraceVertexOptions trace_vertex;
  CLI::App* tv = app.add_subcommand("trace-vertex", "one vertex: shader inputs and outputs, clip tests, NDC, snapped screen position");
  fxr::cli::add_scene_options(tv, &trace_vertex.scene);
  tv->add_option("--vertex", trace_vertex.vertex, "the vertex (index into the mesh's vertices)")->required();
  tv->add_flag("--json", trace_vertex.json, "JSON instead of text");

  fxr::cli::DebugOptions debug;
  CLI::App* dbg = app.add_subcommand("debug", "step through the pixel shader at a pixel, or the vertex shader of a vertex");
  fxr::cli::add_scene_options(dbg, &debug.scene, true);
  dbg->add_option("--at", debug.at, "the pixel X,Y");
  dbg->add_option("--vertex", debug.vertex, "the vertex (index into the mesh's vertices)");
  dbg->add_flag("--json", debug.json, "JSON instead of text");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  fxr::cli::init_process();
  if (r->parsed()) return fxr::cli::run_render(render);
  if (b->parsed()) return fxr::cli::run_bench(bench);
  if (c->parsed()) return fxr::cli::run_compile(compile);
  if (in->parsed()) return fxr::cli::run_info(info);
  if (st->parsed()) return fxr::cli::run_shader_test(shader_test);
  if (nm->parsed()) return fxr::cli::run_normalmap(normalmap);
  if (cmp->parsed()) return fxr::cli::run_compare(compare);
  if (px->parsed()) return fxr::cli::run_pixel(pixel);
  if (sg->parsed()) return fxr::cli::run_stages(stages);
  if (tv->parsed()) return fxr::cli::run_trace_vertex(trace_vertex);
  if (dbg->parsed()) return fxr::cli::run_debug(debug);
  return 2;
}
