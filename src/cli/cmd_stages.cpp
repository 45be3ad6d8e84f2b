// fxr stages: one image per stage of one frame and DIR/index.html, which walks through them in
// the pipeline's order with a sentence each and the tutorial section that explains the stage.
#include <fxr/trace.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "commands.h"

namespace fxr::cli {

namespace {

std::string escape_html(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string index_html(const std::string& effect, const std::vector<StageImage>& images) {
  std::string o =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>fxr stages: " +
      escape_html(effect) +
      "</title>\n<style>\nbody { font-family: sans-serif; background: #15151c; color: #ddd; "
      "margin: 2em; }\n"
      "figure { display: inline-block; vertical-align: top; width: 540px; margin: 0 1.5em 2em 0; "
      "}\n"
      "img { width: 512px; image-rendering: pixelated; border: 1px solid #444; }\n"
      "figcaption { margin-top: 0.4em; line-height: 1.35; }\n.section { color: #9ab; font-size: "
      "0.9em; }\n"
      "</style>\n</head>\n<body>\n<h1>The pipeline, stage by stage</h1>\n<p>One frame of <code>" +
      escape_html(effect) +
      "</code>, from the mesh to the frame buffer, in the order the pipeline runs.</p>\n";
  int n = 1;
  for (const StageImage& s : images) {
    o += "<figure id=\"" + escape_html(s.name) + "\">\n<img src=\"" + escape_html(s.name) +
         ".png\" alt=\"" + escape_html(s.title) + "\">\n<figcaption><b>" + std::to_string(n++) +
         ". " + escape_html(s.title) + ".</b> " + escape_html(s.caption) +
         "<br><span class=\"section\">Tutorial section " + escape_html(s.section) +
         ".</span></figcaption>\n</figure>\n";
  }
  return o + "</body>\n</html>\n";
}

// Writes text to path through a temporary file in the same folder (no partial file).
bool write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!(f << text) || !f.flush()) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) std::filesystem::remove(tmp, ec);
  return !ec;
}

}  // namespace

int run_stages(const StagesOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(o.output, ec);
  if (ec || !std::filesystem::is_directory(o.output)) {
    std::fprintf(stderr, "fxr: error E6005: cannot create the folder '%s'\n", o.output.c_str());
    return 1;
  }
  PreparedScene scene;
  if (int rc = prepare_scene(o.scene, false, &scene)) return rc;
  if (Status st = begin_stage_capture(*scene.renderer); !st) {
    print(st);
    return 2;
  }
  if (!draw_scene(scene)) return 1;
  auto images = end_stage_capture(*scene.renderer);
  if (!images) {
    print(images.status());
    return 1;
  }
  for (const StageImage& s : images.value()) {
    if (Status st = write_stage_image(s, o.output + "/" + s.name + ".png"); !st) {
      print(st);
      return 1;
    }
  }
  const std::string name = std::filesystem::path(o.scene.effect).filename().string();
  if (!write_atomically(o.output + "/index.html", index_html(name, images.value()))) {
    std::fprintf(stderr, "fxr: error E6005: cannot write '%s/index.html'\n", o.output.c_str());
    return 1;
  }
  return 0;
}

}  // namespace fxr::cli
