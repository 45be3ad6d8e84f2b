// What the files of the public API share: the definitions behind the public handles
// (Mesh, Renderer; Effect's is in effect_impl.h) and the conversions between public and internal values. Not
// installed; nothing outside src/api includes it.
#pragma once

#include <fxr/fxr.h>

#include <memory>
#include <string>

#include "api/effect_impl.h"
#include "fx/effect.h"
#include "host/renderer.h"
#include "scene/mesh.h"

namespace fxr {

struct Mesh::Impl {
  scene::Mesh mesh;
};

struct Renderer::Impl {
  host::RenderSettings settings;
  std::unique_ptr<host::Renderer> renderer;
  std::unique_ptr<host::FrameTrace> trace;  // the trace begun on it (api_trace.cpp), if any
};

namespace api_detail {

// Internal diagnostics as a public Status (file names through `sm` when given).
Status make_status(const fx::Diagnostics& d, const fx::SourceManager* sm,
                   fx::DiagnosticFormat form = fx::DiagnosticFormat::Fxr);
// A Status holding one error.
Status error_status(const std::string& code, const std::string& message, const std::string& file = "");
scene::Mat4 to_mat(const Matrix& m);
Matrix from_mat(const scene::Mat4& m);
bool iequals(const std::string& a, const std::string& b);

}  // namespace api_detail
}  // namespace fxr
