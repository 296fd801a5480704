#pragma once
// Renders FaceScenes to images with no display: an EGL context of our own (Mesa's surfaceless
// platform, else an EGL device, else the default display with a pbuffer) drives a
// vtkGenericOpenGLRenderWindow. VTK's own offscreen window needs an X server on Debian.

#include <memory>
#include <string>
#include <vector>

#include "facemap/render/face_scene.hpp"
#include "facemap/render/image.hpp"

namespace fm::render {

class OffscreenRenderer {
  public:
    // Creates the EGL context; throws fm::Error saying which EGL step failed if there is none.
    OffscreenRenderer();
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    // The scene as it is set up (camera included) at width x height pixels.
    [[nodiscard]] Image render(FaceScene& scene, int width, int height);
    // resetCamera for the image's aspect, then render: the default front view.
    [[nodiscard]] Image renderFront(FaceScene& scene, int width, int height);

    // Several scenes in one image, row by row, each in its own cell of cellWidth x cellHeight
    // with a front view and its caption; empty cells of the last row get `background`.
    // Each scene is fitted to its own bounds (different faces side by side), or with
    // `commonFraming` all to the union of their bounds (one face in several poses, same scale).
    [[nodiscard]] Image renderGrid(const std::vector<FaceScene*>& scenes, int columns,
                                   int cellWidth, int cellHeight,
                                   Colour background = kBackgroundColour,
                                   bool commonFraming = false);

    // "Mesa llvmpipe (LLVM 15.0.6, 256 bits)", for logs and reports.
    [[nodiscard]] std::string rendererName() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace fm::render
