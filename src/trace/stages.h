// The stages of one frame as images: a FrameTrace (host/frame_trace.h) that keeps what each
// stage produced — the mesh, the vertex shader's clip-space positions, the triangles after
// clipping and culling, the fragments per pixel and the shader's colours — and draws them.
#pragma once

#include <fxr/trace.h>

#include <mutex>
#include <vector>

#include "host/frame_trace.h"
#include "raster/clip.h"

namespace fxr::trace {

class StageRecorder : public host::FrameTrace {
 public:
  StageRecorder(int width, int height);
  void begin_draw(const host::TracedDraw& draw) override;
  void triangle(const raster::TriangleEvent& e) override;
  void batch(const raster::BatchEvent& e) override;
  std::vector<StageImage> finish(const raster::RenderTarget& target,
                                 const raster::DepthStencil& depth, float clear_depth);

 private:
  struct Draw {
    std::vector<float> object;  // 3 per vertex
    std::vector<float> clip;    // 4 per vertex
    std::vector<uint32_t> outcode;
    std::vector<uint32_t> indices;
    raster::Cull cull = raster::Cull::CCW;
  };
  struct Piece {  // a triangle after clipping, in screen pixels
    int draw = 0;
    uint32_t primitive = 0;
    int piece = 0;
    raster::TriangleFate fate = raster::TriangleFate::Drawn;
    bool has_screen = false;
    double sx[3] = {}, sy[3] = {};
    bool made_by_clipper[3] = {};
  };
  int w_, h_;
  std::mutex mutex_;
  std::vector<Draw> draws_;
  raster::SetupParams setup_;
  std::vector<Piece> pieces_;
  // Per pixel; each pixel is written by the one worker of its tile.
  std::vector<uint32_t> fragments_;  // covered lanes that reached the pixel shader
  std::vector<float> shader_;        // colour of the last fragment the shader kept (4 per pixel)
  std::vector<uint8_t> shaded_;
};

}  // namespace fxr::trace
