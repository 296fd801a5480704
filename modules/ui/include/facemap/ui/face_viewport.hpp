#pragma once
// A 3D face viewport: a QOpenGLWidget that drives a vtkGenericOpenGLRenderWindow (what VTK's
// own Qt widget does, redone for Qt 6 because Debian's VTK Qt module is built for Qt 5).
// Orbit (left drag), pan (middle or shift+left drag), zoom (right drag or wheel), spin
// (ctrl+left drag); R resets the view, W toggles wireframe; a click without a drag picks a
// vertex. VTK stays behind a pimpl.

#include <Eigen/Geometry>
#include <QOpenGLWidget>
#include <QPointF>
#include <QSurfaceFormat>
#include <memory>
#include <vector>

#include "facemap/core/mesh.hpp"
#include "facemap/core/region.hpp"
#include "facemap/render/colour.hpp"

namespace fm::render {
class FaceScene;
}

namespace fm::ui {

// The format VTK's OpenGL2 backend needs: OpenGL 3.2 core, 8-bit depth... (see the .cpp).
[[nodiscard]] QSurfaceFormat viewportSurfaceFormat();
// Makes viewportSurfaceFormat() the default. Call in main() before constructing QApplication.
void setDefaultSurfaceFormat();

// What a viewport should frame for a face: the head, not the shoulders some faces come with
// (the ARKit head), found from its labelled regions; empty (the whole mesh) without labels.
[[nodiscard]] Eigen::AlignedBox3d headFraming(const Mesh& mesh, const RegionSet* regions);

class FaceViewport : public QOpenGLWidget {
    Q_OBJECT

  public:
    explicit FaceViewport(QWidget* parent = nullptr);
    ~FaceViewport() override;
    FaceViewport(const FaceViewport&) = delete;
    FaceViewport& operator=(const FaceViewport&) = delete;

    // A new face: colours back to skin, view reset. Throws fm::Error on a bad mesh.
    void setMesh(const Mesh& mesh);
    void setMesh(const Positions& positions, const std::vector<Triangle>& triangles);
    // Same topology, new positions (parameter sliders): the camera stays where it is.
    void setPositions(const Positions& positions);
    void setRegionColours(const RegionSet& regions);
    void setVertexColours(const std::vector<render::Colour>& colours);
    void setHighlightedVertices(const std::vector<int>& vertices);
    // Everything else a FaceScene offers (glyphs, scalars, captions, style); call
    // requestRender() after changing it directly.
    [[nodiscard]] render::FaceScene& scene();
    void requestRender();

    // What resetView() frames: this box (e.g. the head of a face that comes with shoulders),
    // or the whole mesh when empty. setMesh() goes back to the whole mesh.
    void setFraming(const Eigen::AlignedBox3d& box);
    void resetView();
    void setWireframe(bool wireframe);
    [[nodiscard]] bool wireframe() const;
    void setPickingEnabled(bool enabled);

    // The vertex under a widget position (logical pixels), -1 if none.
    [[nodiscard]] int vertexAt(const QPointF& position) const;
    // Where a vertex appears, in widget logical pixels (for tests, tool tips, overlays).
    [[nodiscard]] QPointF vertexPosition(int vertex) const;

  signals:
    // A click (press and release within a few pixels) on the face.
    void vertexPicked(int vertex, Qt::KeyboardModifiers modifiers);
    void wireframeChanged(bool wireframe);

  protected:
    void initializeGL() override;
    void resizeGL(int width, int height) override;
    void paintGL() override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void enterEvent(QEnterEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace fm::ui
