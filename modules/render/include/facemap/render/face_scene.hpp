#pragma once
// One face in a VTK renderer: surface with per-vertex colours, optional vertex points,
// displacement glyphs, highlighted vertices and a caption. Used by the offscreen renderer and
// by the Qt viewport. VTK stays behind a pimpl: this header only names vtkRenderer.
//
// Shading: triangles are re-wound consistently per patch (orientTriangles) before vertex
// normals are averaged, and the renderer uses two-sided lighting with back-face culling off,
// so a patch that still faces away from the camera is lit like its front.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "facemap/core/mesh.hpp"
#include "facemap/core/region.hpp"
#include "facemap/render/colour.hpp"
#include "facemap/render/orientation.hpp"

class vtkRenderer;

namespace fm::render {

struct SurfaceStyle {
    bool lit = true;  // false: flat colours exactly as given (no shading)
    double ambient = 0.18;
    double diffuse = 0.82;
    double specular = 0.12;
    double specularPower = 20.0;
    bool edges = false;  // draw triangle edges over the surface
    Colour edgeColour{60, 60, 60};
};

class FaceScene {
  public:
    FaceScene();
    ~FaceScene();
    FaceScene(const FaceScene&) = delete;
    FaceScene& operator=(const FaceScene&) = delete;

    // A new mesh (topology and positions). Colours go back to skin, glyphs and highlights are
    // cleared. Throws fm::Error if a triangle names a vertex that does not exist.
    void setMesh(const Positions& positions, const std::vector<Triangle>& triangles);
    void setMesh(const Mesh& mesh) { setMesh(mesh.vertices, mesh.triangles); }
    // Same topology, new positions (a deformed face, a slider drag): normals, points and glyph
    // bases follow. Throws fm::Error if the vertex count differs.
    void setPositions(const Positions& positions);

    // One colour per vertex; empty: skin everywhere. Throws fm::Error on a size mismatch.
    void setVertexColours(const std::vector<Colour>& colours);
    void setRegionColours(const RegionSet& regions, Colour skin = kSkinColour);
    // Colours from a scalar per vertex (scalarVertexColours), e.g. per-vertex error.
    void setScalars(const Eigen::VectorXd& values, double minimum, double maximum);
    void setSurfaceStyle(const SurfaceStyle& style);
    void setWireframe(bool wireframe);
    [[nodiscard]] bool wireframe() const;

    // Line glyphs from each vertex to vertex + scale * displacement; empty matrix hides them.
    void setDisplacements(const Positions& displacements, double scale = 1.0,
                          Colour colour = {250, 250, 250});
    // Every vertex as a dot (CANDIDE-3 has vertices no triangle uses: they show here), in
    // `colour`, or with no colour in its vertex colour darkened so it stands out on the surface
    // (labelled vertices then read clearly even where colours blend across triangles).
    void setVertexPointsVisible(bool visible, double pointSize = 4.0,
                                std::optional<Colour> colour = Colour{20, 20, 20});
    // Larger dots on chosen vertices (a picked vertex, a region being labelled).
    void setHighlightedVertices(const std::vector<int>& vertices, Colour colour = {255, 40, 40},
                                double pointSize = 9.0);

    // Text at the top centre of this scene's viewport; empty hides it.
    void setCaption(const std::string& caption, int fontSize = 16, Colour colour = {235, 235, 235});
    void setBackground(Colour colour);

    // Front view: camera on +Z looking down -Z at the face, +Y up, distance chosen so the
    // bounding box fills the view for a viewport of width/height `aspect` with `margin`
    // (fraction of the half-size) around it.
    void resetCamera(double aspect, double margin = 0.08);
    // The same front view fitted to `box` instead (several scenes framed alike).
    void frame(const Eigen::AlignedBox3d& box, double aspect, double margin = 0.08);
    // Of the current positions; empty for an empty mesh.
    [[nodiscard]] Eigen::AlignedBox3d bounds() const;
    // Uses the aspect of the renderer's viewport when it is in a window, else 1.
    void resetCamera();

    // The vertex under a display position (VTK display pixels, origin bottom-left): the closest
    // corner of the front-most triangle hit, or -1. Needs no GL context.
    [[nodiscard]] int pickVertex(double displayX, double displayY) const;
    // Display position of a point in world coordinates (VTK display pixels, bottom-left).
    [[nodiscard]] Eigen::Vector2d worldToDisplay(const Eigen::Vector3d& point) const;

    [[nodiscard]] int vertexCount() const;
    [[nodiscard]] const Positions& positions() const;
    [[nodiscard]] const OrientedTriangles& orientation() const;
    [[nodiscard]] const std::vector<Colour>& vertexColours() const;

    // The renderer to add to a render window (it may be in only one window at a time).
    [[nodiscard]] vtkRenderer* renderer() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace fm::render
