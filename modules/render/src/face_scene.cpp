#include "facemap/render/face_scene.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellPicker.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "facemap/core/error.hpp"

namespace fm::render {

namespace {

void setRgb(vtkProperty* property, Colour colour) {
    property->SetColor(colour[0] / 255.0, colour[1] / 255.0, colour[2] / 255.0);
}

// A polydata + mapper + actor triple; the mapper draws the polydata's point scalars if any.
struct Layer {
    vtkNew<vtkPolyData> data;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;

    Layer() {
        mapper->SetInputData(data);
        actor->SetMapper(mapper);
    }
};

vtkSmartPointer<vtkCellArray> vertexCells(vtkIdType count) {
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    cells->AllocateExact(count, count);
    for (vtkIdType i = 0; i < count; ++i) {
        cells->InsertNextCell(1, &i);
    }
    return cells;
}

}  // namespace

struct FaceScene::Impl {
    Positions positions;
    OrientedTriangles orientation;
    std::vector<Colour> colours;
    SurfaceStyle style;
    bool wireframe = false;

    Positions displacements;
    double displacementScale = 1.0;
    std::vector<int> highlighted;

    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkPoints> points;
    // Dots sit a little in front of the surface along the normal: at the same depth, square
    // point sprites on a sloping triangle are half hidden by it.
    vtkNew<vtkPoints> dotPoints;
    Positions normalRows;
    double lift = 0.0;  // 0.4% of the bounding-box diagonal
    vtkNew<vtkFloatArray> normals;
    vtkNew<vtkUnsignedCharArray> colourArray;
    vtkNew<vtkUnsignedCharArray> dotColourArray;
    Layer surface;
    Layer dots;
    Layer glyphs;
    Layer highlights;
    vtkNew<vtkTextActor> caption;
    vtkNew<vtkCellPicker> picker;

    Impl() {
        normals->SetNumberOfComponents(3);
        normals->SetName("Normals");
        colourArray->SetNumberOfComponents(3);
        colourArray->SetName("Colours");
        surface.data->SetPoints(points);
        surface.data->GetPointData()->SetNormals(normals);
        surface.data->GetPointData()->SetScalars(colourArray);
        surface.mapper->SetScalarModeToUsePointData();
        surface.mapper->SetColorModeToDirectScalars();
        surface.mapper->ScalarVisibilityOn();
        // Coincident dots and edges must win the depth test against the surface.
        surface.mapper->SetResolveCoincidentTopologyToPolygonOffset();
        surface.actor->GetProperty()->BackfaceCullingOff();
        surface.actor->GetProperty()->SetInterpolationToGouraud();

        dotColourArray->SetNumberOfComponents(3);
        dots.data->SetPoints(dotPoints);
        dots.data->GetPointData()->SetScalars(dotColourArray);
        dots.mapper->SetScalarModeToUsePointData();
        dots.mapper->SetColorModeToDirectScalars();
        dots.mapper->ScalarVisibilityOff();
        dots.actor->GetProperty()->LightingOff();
        dots.actor->VisibilityOff();
        dots.actor->PickableOff();

        glyphs.mapper->ScalarVisibilityOff();
        glyphs.actor->GetProperty()->LightingOff();
        glyphs.actor->GetProperty()->SetLineWidth(2.0F);
        glyphs.actor->VisibilityOff();
        glyphs.actor->PickableOff();

        highlights.mapper->ScalarVisibilityOff();
        highlights.actor->GetProperty()->LightingOff();
        highlights.actor->GetProperty()->RenderPointsAsSpheresOn();
        highlights.actor->VisibilityOff();
        highlights.actor->PickableOff();

        caption->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
        caption->SetPosition(0.5, 0.975);
        caption->GetTextProperty()->SetJustificationToCentered();
        caption->GetTextProperty()->SetVerticalJustificationToTop();
        caption->VisibilityOff();
        caption->PickableOff();

        renderer->AddActor(surface.actor);
        renderer->AddActor(dots.actor);
        renderer->AddActor(glyphs.actor);
        renderer->AddActor(highlights.actor);
        renderer->AddViewProp(caption);
        renderer->SetTwoSidedLighting(true);
        renderer->SetBackground(kBackgroundColour[0] / 255.0, kBackgroundColour[1] / 255.0,
                                kBackgroundColour[2] / 255.0);

        picker->SetTolerance(0.0005);
        picker->PickFromListOn();
        picker->AddPickList(surface.actor);

        applyStyle();
    }

    [[nodiscard]] int count() const { return static_cast<int>(positions.rows()); }

    void applyStyle() {
        vtkProperty* property = surface.actor->GetProperty();
        if (style.lit) {
            property->LightingOn();
            property->SetAmbient(style.ambient);
            property->SetDiffuse(style.diffuse);
            property->SetSpecular(style.specular);
            property->SetSpecularPower(style.specularPower);
        } else {
            // Unlit: the diffuse term alone carries the vertex colour unchanged.
            property->LightingOff();
            property->SetAmbient(0.0);
            property->SetDiffuse(1.0);
            property->SetSpecular(0.0);
        }
        property->SetEdgeVisibility(style.edges);
        property->SetEdgeColor(style.edgeColour[0] / 255.0, style.edgeColour[1] / 255.0,
                               style.edgeColour[2] / 255.0);
        if (wireframe) {
            property->SetRepresentationToWireframe();
        } else {
            property->SetRepresentationToSurface();
        }
    }

    void updatePoints() {
        points->SetNumberOfPoints(count());
        for (int i = 0; i < count(); ++i) {
            points->SetPoint(i, positions(i, 0), positions(i, 1), positions(i, 2));
        }
        points->Modified();
        normalRows = vertexNormals(positions, orientation.triangles);
        lift = count() > 0 ? 0.004 * bounds().diagonal().norm() : 0.0;
        const Positions& n = normalRows;
        normals->SetNumberOfTuples(count());
        dotPoints->SetNumberOfPoints(count());
        for (int i = 0; i < count(); ++i) {
            const float tuple[3] = {static_cast<float>(n(i, 0)), static_cast<float>(n(i, 1)),
                                    static_cast<float>(n(i, 2))};
            normals->SetTypedTuple(i, tuple);
            const Eigen::Vector3d lifted = liftedPosition(i);
            dotPoints->SetPoint(i, lifted.data());
        }
        dotPoints->Modified();
        normals->Modified();
        surface.data->Modified();
        dots.data->Modified();
        updateGlyphs();
        updateHighlights();
    }

    void updateColours() {
        colourArray->SetNumberOfTuples(count());
        dotColourArray->SetNumberOfTuples(count());
        for (int i = 0; i < count(); ++i) {
            const Colour& colour = colours[static_cast<std::size_t>(i)];
            colourArray->SetTypedTuple(i, colour.data());
            // Darker by 40%: visible on a surface of the same colour.
            const unsigned char dark[3] = {static_cast<unsigned char>(colour[0] * 3 / 5),
                                           static_cast<unsigned char>(colour[1] * 3 / 5),
                                           static_cast<unsigned char>(colour[2] * 3 / 5)};
            dotColourArray->SetTypedTuple(i, dark);
        }
        colourArray->Modified();
        dotColourArray->Modified();
        dots.data->Modified();
        surface.data->Modified();
    }

    void updateGlyphs() {
        if (displacements.rows() != positions.rows() || displacements.rows() == 0) {
            glyphs.actor->VisibilityOff();
            return;
        }
        vtkNew<vtkPoints> ends;
        vtkNew<vtkCellArray> lines;
        ends->SetNumberOfPoints(2 * count());
        lines->AllocateExact(count(), 2 * count());
        for (int i = 0; i < count(); ++i) {
            const Eigen::Vector3d from = positions.row(i).transpose();
            const Eigen::Vector3d to = from + displacementScale * displacements.row(i).transpose();
            ends->SetPoint(2 * i, from.data());
            ends->SetPoint(2 * i + 1, to.data());
            const vtkIdType line[2] = {2 * i, 2 * i + 1};
            lines->InsertNextCell(2, line);
        }
        glyphs.data->SetPoints(ends);
        glyphs.data->SetLines(lines);
        glyphs.data->Modified();
        glyphs.actor->VisibilityOn();
    }

    void updateHighlights() {
        if (highlighted.empty()) {
            highlights.actor->VisibilityOff();
            return;
        }
        vtkNew<vtkPoints> marks;
        for (int id : highlighted) {
            const Eigen::Vector3d lifted = liftedPosition(id);
            marks->InsertNextPoint(lifted.data());
        }
        highlights.data->SetPoints(marks);
        highlights.data->SetVerts(vertexCells(marks->GetNumberOfPoints()));
        highlights.data->Modified();
        highlights.actor->VisibilityOn();
    }

    [[nodiscard]] Eigen::Vector3d liftedPosition(int vertex) const {
        return positions.row(vertex).transpose() + lift * normalRows.row(vertex).transpose();
    }

    [[nodiscard]] Eigen::AlignedBox3d bounds() const {
        Eigen::AlignedBox3d box;
        for (int i = 0; i < count(); ++i) {
            box.extend(positions.row(i).transpose());
        }
        return box;
    }
};

FaceScene::FaceScene() : impl_(std::make_unique<Impl>()) {}
FaceScene::~FaceScene() = default;

void FaceScene::setMesh(const Positions& positions, const std::vector<Triangle>& triangles) {
    Mesh check;
    check.vertices = positions;
    check.triangles = triangles;
    check.validate("mesh shown in a face scene");
    Impl& d = *impl_;
    d.positions = positions;
    d.orientation = orientTriangles(positions, triangles);
    d.colours.assign(static_cast<std::size_t>(d.count()), kSkinColour);
    d.displacements.resize(0, 3);
    d.highlighted.clear();

    vtkNew<vtkCellArray> polys;
    polys->AllocateExact(static_cast<vtkIdType>(triangles.size()),
                         3 * static_cast<vtkIdType>(triangles.size()));
    for (const Triangle& t : d.orientation.triangles) {
        const vtkIdType ids[3] = {t[0], t[1], t[2]};
        polys->InsertNextCell(3, ids);
    }
    d.surface.data->SetPolys(polys);
    d.dots.data->SetVerts(vertexCells(d.count()));
    d.updatePoints();
    d.updateColours();
}

void FaceScene::setPositions(const Positions& positions) {
    Impl& d = *impl_;
    if (positions.rows() != d.positions.rows()) {
        throw Error("face scene: " + std::to_string(positions.rows()) +
                    " positions given for a mesh of " + std::to_string(d.positions.rows()) +
                    " vertices");
    }
    if (!positions.allFinite()) {
        throw Error("face scene: a vertex position is not a finite number");
    }
    d.positions = positions;
    d.updatePoints();
}

void FaceScene::setVertexColours(const std::vector<Colour>& colours) {
    Impl& d = *impl_;
    if (colours.empty()) {
        d.colours.assign(static_cast<std::size_t>(d.count()), kSkinColour);
    } else if (static_cast<int>(colours.size()) != d.count()) {
        throw Error("face scene: " + std::to_string(colours.size()) +
                    " vertex colours given for a mesh of " + std::to_string(d.count()) +
                    " vertices");
    } else {
        d.colours = colours;
    }
    d.updateColours();
}

void FaceScene::setRegionColours(const RegionSet& regions, Colour skin) {
    setVertexColours(regionVertexColours(vertexCount(), regions, skin));
}

void FaceScene::setScalars(const Eigen::VectorXd& values, double minimum, double maximum) {
    if (values.size() != vertexCount()) {
        throw Error("face scene: " + std::to_string(values.size()) +
                    " scalars given for a mesh of " + std::to_string(vertexCount()) + " vertices");
    }
    setVertexColours(scalarVertexColours(values, minimum, maximum));
}

void FaceScene::setSurfaceStyle(const SurfaceStyle& style) {
    impl_->style = style;
    impl_->applyStyle();
}

void FaceScene::setWireframe(bool wireframe) {
    impl_->wireframe = wireframe;
    impl_->applyStyle();
}

bool FaceScene::wireframe() const {
    return impl_->wireframe;
}

void FaceScene::setDisplacements(const Positions& displacements, double scale, Colour colour) {
    Impl& d = *impl_;
    if (displacements.rows() != 0 && displacements.rows() != d.positions.rows()) {
        throw Error("face scene: " + std::to_string(displacements.rows()) +
                    " displacements given for a mesh of " + std::to_string(d.count()) +
                    " vertices");
    }
    d.displacements = displacements;
    d.displacementScale = scale;
    setRgb(d.glyphs.actor->GetProperty(), colour);
    d.updateGlyphs();
}

void FaceScene::setVertexPointsVisible(bool visible, double pointSize,
                                       std::optional<Colour> colour) {
    Impl& d = *impl_;
    d.dots.actor->SetVisibility(visible);
    d.dots.actor->GetProperty()->SetPointSize(static_cast<float>(pointSize));
    d.dots.mapper->SetScalarVisibility(!colour.has_value());
    if (colour) {
        setRgb(d.dots.actor->GetProperty(), *colour);
    }
}

void FaceScene::setHighlightedVertices(const std::vector<int>& vertices, Colour colour,
                                       double pointSize) {
    Impl& d = *impl_;
    for (int id : vertices) {
        if (id < 0 || id >= d.count()) {
            throw Error("face scene: highlighted vertex " + std::to_string(id) + " is outside 0.." +
                        std::to_string(d.count() - 1));
        }
    }
    d.highlighted = vertices;
    setRgb(d.highlights.actor->GetProperty(), colour);
    d.highlights.actor->GetProperty()->SetPointSize(static_cast<float>(pointSize));
    d.updateHighlights();
}

void FaceScene::setCaption(const std::string& caption, int fontSize, Colour colour) {
    Impl& d = *impl_;
    d.caption->SetInput(caption.c_str());
    d.caption->GetTextProperty()->SetFontSize(fontSize);
    d.caption->GetTextProperty()->SetColor(colour[0] / 255.0, colour[1] / 255.0, colour[2] / 255.0);
    d.caption->SetVisibility(!caption.empty());
}

void FaceScene::setBackground(Colour colour) {
    impl_->renderer->SetBackground(colour[0] / 255.0, colour[1] / 255.0, colour[2] / 255.0);
}

void FaceScene::resetCamera(double aspect, double margin) {
    frame(bounds(), aspect, margin);
}

Eigen::AlignedBox3d FaceScene::bounds() const {
    return impl_->bounds();
}

void FaceScene::frame(const Eigen::AlignedBox3d& box, double aspect, double margin) {
    Impl& d = *impl_;
    vtkCamera* camera = d.renderer->GetActiveCamera();
    camera->ParallelProjectionOff();
    camera->SetViewAngle(30.0);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5);
    if (!box.isEmpty()) {
        centre = box.center();
        half = 0.5 * box.sizes();
    }
    const double tangent = std::tan(0.5 * 30.0 * std::numbers::pi / 180.0);
    const double safeAspect = aspect > 0.0 && std::isfinite(aspect) ? aspect : 1.0;
    // The box's front face must fit: its half-height within the vertical half-angle and its
    // half-width within the horizontal one, seen from the camera's distance to that face.
    double toFront = std::max(half.y() / tangent, half.x() / (tangent * safeAspect));
    toFront *= 1.0 + std::max(margin, 0.0);
    if (!(toFront > 0.0)) {
        toFront = 1.0;
    }
    const double distance = half.z() + toFront;
    camera->SetFocalPoint(centre.x(), centre.y(), centre.z());
    camera->SetPosition(centre.x(), centre.y(), centre.z() + distance);
    camera->SetViewUp(0.0, 1.0, 0.0);
    d.renderer->ResetCameraClippingRange();
}

void FaceScene::resetCamera() {
    double aspect = 1.0;
    if (impl_->renderer->GetRenderWindow() != nullptr) {
        const int* size = impl_->renderer->GetSize();
        if (size[0] > 0 && size[1] > 0) {
            aspect = static_cast<double>(size[0]) / size[1];
        }
    }
    resetCamera(aspect);
}

int FaceScene::pickVertex(double displayX, double displayY) const {
    Impl& d = *impl_;
    if (d.renderer->GetRenderWindow() == nullptr || d.count() == 0) {
        return -1;
    }
    if (d.picker->Pick(displayX, displayY, 0.0, d.renderer) == 0) {
        return -1;
    }
    const vtkIdType id = d.picker->GetPointId();
    return id >= 0 && id < d.count() ? static_cast<int>(id) : -1;
}

Eigen::Vector2d FaceScene::worldToDisplay(const Eigen::Vector3d& point) const {
    vtkRenderer* renderer = impl_->renderer;
    renderer->SetWorldPoint(point.x(), point.y(), point.z(), 1.0);
    renderer->WorldToDisplay();
    const double* display = renderer->GetDisplayPoint();
    return {display[0], display[1]};
}

int FaceScene::vertexCount() const {
    return impl_->count();
}
const Positions& FaceScene::positions() const {
    return impl_->positions;
}
const OrientedTriangles& FaceScene::orientation() const {
    return impl_->orientation;
}
const std::vector<Colour>& FaceScene::vertexColours() const {
    return impl_->colours;
}
vtkRenderer* FaceScene::renderer() const {
    return impl_->renderer;
}

}  // namespace fm::render
