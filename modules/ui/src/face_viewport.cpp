#include "facemap/ui/face_viewport.hpp"

#include <QtGui/qopengl.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <QEnterEvent>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QWheelEvent>

#include <cmath>
#include <cstring>

#include "facemap/render/face_scene.hpp"

namespace fm::ui {

QSurfaceFormat viewportSurfaceFormat() {
    // VTK renders into framebuffers of its own and only blits the colour into Qt's, so Qt's
    // buffer needs no real depth and no multisampling; alpha is cleared to 1 after the blit.
    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
    format.setRedBufferSize(8);
    format.setGreenBufferSize(8);
    format.setBlueBufferSize(8);
    format.setAlphaBufferSize(8);
    format.setDepthBufferSize(8);
    format.setStencilBufferSize(0);
    format.setSamples(0);
    return format;
}

void setDefaultSurfaceFormat() {
    QSurfaceFormat::setDefaultFormat(viewportSurfaceFormat());
}

Eigen::AlignedBox3d headFraming(const Mesh& mesh, const RegionSet* regions) {
    Eigen::AlignedBox3d labelled;
    if (regions != nullptr) {
        for (const Region& region : regions->regions) {
            for (int vertex : region.vertices) {
                if (vertex >= 0 && vertex < mesh.vertexCount()) {
                    labelled.extend(mesh.vertices.row(vertex).transpose());
                }
            }
        }
    }
    if (labelled.isEmpty()) {
        return {};
    }
    // The labelled regions run from the chin to the brows and between the outer eye corners;
    // a head reaches about half as high again above them (the forehead) and is wider (cheeks,
    // ears). Cut to the mesh, so a face that is only a face (CANDIDE-3, Waters) shows whole.
    const Eigen::Vector3d size = labelled.sizes();
    Eigen::AlignedBox3d head = labelled;
    head.min() -= Eigen::Vector3d(0.3 * size.x(), 0.2 * size.y(), size.z());
    head.max() += Eigen::Vector3d(0.3 * size.x(), 0.6 * size.y(), size.z());
    Eigen::AlignedBox3d whole;
    for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
        whole.extend(mesh.vertices.row(v).transpose());
    }
    return head.intersection(whole);
}

namespace {

Qt::CursorShape qtCursor(int vtkShape) {
    switch (vtkShape) {
        case VTK_CURSOR_SIZENE:
        case VTK_CURSOR_SIZESW:
            return Qt::SizeBDiagCursor;
        case VTK_CURSOR_SIZENW:
        case VTK_CURSOR_SIZESE:
            return Qt::SizeFDiagCursor;
        case VTK_CURSOR_SIZENS:
            return Qt::SizeVerCursor;
        case VTK_CURSOR_SIZEWE:
            return Qt::SizeHorCursor;
        case VTK_CURSOR_SIZEALL:
            return Qt::SizeAllCursor;
        case VTK_CURSOR_HAND:
            return Qt::PointingHandCursor;
        case VTK_CURSOR_CROSSHAIR:
            return Qt::CrossCursor;
        default:
            return Qt::ArrowCursor;
    }
}

// A press and release closer than this (logical pixels, Manhattan) is a click, not a drag.
constexpr double kClickSlop = 4.0;

}  // namespace

struct FaceViewport::Impl {
    FaceViewport* widget;
    render::FaceScene scene;
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkGenericRenderWindowInteractor> interactor;
    vtkNew<vtkInteractorStyleTrackballCamera> style;
    QSurface* surface = nullptr;  // the surface Qt made the context current on
    QMetaObject::Connection contextConnection;
    bool initialised = false;
    bool renderPending = true;
    bool painting = false;
    bool cameraResetPending = true;
    bool picking = true;
    bool leftPressed = false;
    QPointF pressPosition;
    double travelled = 0.0;
    Eigen::AlignedBox3d framing;  // empty: the whole mesh

    explicit Impl(FaceViewport* owner) : widget(owner) {
        window->SetMultiSamples(0);
        window->SetFrameBlitModeToNoBlit();
        window->SetReadyForRendering(false);  // no context until initializeGL
        window->AddRenderer(scene.renderer());
        window->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &Impl::onMakeCurrent);
        window->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &Impl::onIsCurrent);
        window->AddObserver(vtkCommand::WindowFrameEvent, this, &Impl::onFrame);
        window->AddObserver(vtkCommand::CursorChangedEvent, this, &Impl::onCursorChanged);
        window->AddObserver(vtkCommand::ErrorEvent, this, &Impl::onError);
        interactor->SetRenderWindow(window);
        interactor->SetInteractorStyle(style);
    }

    // The pitfall: QOpenGLWidget::makeCurrent() would also bind Qt's framebuffer behind the
    // bindings VTK has cached, and VTK's textures would end up attached to Qt's FBO. Only
    // the context is made current here, on the surface Qt used.
    void onMakeCurrent(vtkObject*, unsigned long, void*) {
        QOpenGLContext* context = widget->context();
        if (context != nullptr && surface != nullptr &&
            QOpenGLContext::currentContext() != context) {
            context->makeCurrent(surface);
        }
    }
    void onIsCurrent(vtkObject*, unsigned long, void* callData) {
        QOpenGLContext* context = widget->context();
        *static_cast<bool*>(callData) =
            context != nullptr && QOpenGLContext::currentContext() == context;
    }
    // A render that did not come from paintGL (the interactor during a drag) is complete in
    // VTK's framebuffer: the next paint only has to blit it.
    void onFrame(vtkObject*, unsigned long, void*) {
        if (!painting) {
            renderPending = false;
            widget->update();
        }
    }
    void onCursorChanged(vtkObject*, unsigned long, void* callData) {
        if (callData != nullptr) {
            widget->setCursor(qtCursor(*static_cast<int*>(callData)));
        }
    }
    // Debian's VTK has the GLX build of GLEW: on a context that is not GLX it reports a failed
    // initialisation that is harmless. Other errors are shown.
    void onError(vtkObject*, unsigned long, void* callData) {
        const char* text = static_cast<const char*>(callData);
        if (text != nullptr && std::strstr(text, "GLEW could not be initialized") == nullptr) {
            qWarning("VTK: %s", text);
        }
    }

    [[nodiscard]] double ratio() const { return widget->devicePixelRatioF(); }
    [[nodiscard]] int deviceHeight() const { return window->GetSize()[1]; }

    void setEventInformation(const QPointF& position, Qt::KeyboardModifiers modifiers,
                             int repeat = 0) {
        interactor->SetEventInformationFlipY(static_cast<int>(std::lround(position.x() * ratio())),
                                             static_cast<int>(std::lround(position.y() * ratio())),
                                             (modifiers & Qt::ControlModifier) ? 1 : 0,
                                             (modifiers & Qt::ShiftModifier) ? 1 : 0, 0, repeat);
        interactor->SetAltKey((modifiers & Qt::AltModifier) ? 1 : 0);
    }

    void resetCameraIfSized() {
        const int* size = window->GetSize();
        if (size[0] > 0 && size[1] > 0) {
            const double aspect = static_cast<double>(size[0]) / size[1];
            if (framing.isEmpty()) {
                scene.resetCamera(aspect);
            } else {
                scene.frame(framing, aspect);
            }
            cameraResetPending = false;
        } else {
            cameraResetPending = true;
        }
    }

    void cleanup() {
        if (!initialised) {
            return;
        }
        widget->makeCurrent();
        window->Finalize();
        window->SetReadyForRendering(false);
        initialised = false;
        surface = nullptr;
        widget->doneCurrent();
    }
};

FaceViewport::FaceViewport(QWidget* parent)
    : QOpenGLWidget(parent), impl_(std::make_unique<Impl>(this)) {
    setFormat(viewportSurfaceFormat());
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(64, 64);
}

FaceViewport::~FaceViewport() {
    // The widget's context goes after this body; nothing of ours may run then.
    QObject::disconnect(impl_->contextConnection);
    impl_->cleanup();
}

void FaceViewport::initializeGL() {
    Impl& d = *impl_;
    // Reparenting gives the widget a new context: release VTK's resources of the old one.
    QObject::disconnect(d.contextConnection);
    d.contextConnection =
        connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] { impl_->cleanup(); });
    d.surface = context()->surface();
    d.window->SetOwnContext(0);
    d.window->SetReadyForRendering(true);
    d.window->InitializeFromCurrentContext();
    vtkOpenGLState* state = d.window->GetState();
    state->Reset();  // whatever Qt did to the context before is not in VTK's cache
    state->vtkglDepthFunc(GL_LEQUAL);
    const qreal ratio = devicePixelRatioF();
    const int deviceWidth = static_cast<int>(std::lround(width() * ratio));
    const int deviceHeight = static_cast<int>(std::lround(height() * ratio));
    d.window->SetSize(deviceWidth, deviceHeight);
    d.interactor->SetSize(deviceWidth, deviceHeight);
    d.interactor->Initialize();
    d.initialised = true;
    d.renderPending = true;
}

void FaceViewport::resizeGL(int logicalWidth, int logicalHeight) {
    Impl& d = *impl_;
    // Qt gives logical pixels; VTK, its interactor and its text work in device pixels.
    const qreal ratio = devicePixelRatioF();
    const int deviceWidth = static_cast<int>(std::lround(logicalWidth * ratio));
    const int deviceHeight = static_cast<int>(std::lround(logicalHeight * ratio));
    d.window->SetSize(deviceWidth, deviceHeight);
    d.interactor->UpdateSize(deviceWidth, deviceHeight);
    d.window->SetDPI(static_cast<int>(std::lround(72.0 * ratio)));
    if (d.cameraResetPending) {
        d.resetCameraIfSized();
    } else {
        d.scene.renderer()->ResetCameraClippingRange();
    }
    d.renderPending = true;
}

void FaceViewport::paintGL() {
    Impl& d = *impl_;
    if (!d.initialised) {
        return;
    }
    d.painting = true;
    if (d.renderPending) {
        d.window->Render();
        d.renderPending = false;
    }
    // Qt's framebuffer is defaultFramebufferObject(), never 0, and it changes on resize.
    vtkOpenGLState* state = d.window->GetState();
    state->PushDrawFramebufferBinding();
    state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
    d.window->BlitDisplayFramebuffer();
    {
        // Qt composes the widget with its alpha: make it opaque.
        vtkOpenGLState::ScopedglColorMask colourMask(state);
        vtkOpenGLState::ScopedglClearColor clearColour(state);
        state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
        state->vtkglClearColor(0.0F, 0.0F, 0.0F, 1.0F);
        state->vtkglClear(GL_COLOR_BUFFER_BIT);
    }
    state->PopDrawFramebufferBinding();
    d.painting = false;
}

void FaceViewport::setMesh(const Mesh& mesh) {
    setMesh(mesh.vertices, mesh.triangles);
}

void FaceViewport::setMesh(const Positions& positions, const std::vector<Triangle>& triangles) {
    impl_->scene.setMesh(positions, triangles);
    impl_->framing.setEmpty();
    impl_->resetCameraIfSized();
    requestRender();
}

void FaceViewport::setPositions(const Positions& positions) {
    impl_->scene.setPositions(positions);
    impl_->scene.renderer()->ResetCameraClippingRange();
    requestRender();
}

void FaceViewport::setRegionColours(const RegionSet& regions) {
    impl_->scene.setRegionColours(regions);
    requestRender();
}

void FaceViewport::setVertexColours(const std::vector<render::Colour>& colours) {
    impl_->scene.setVertexColours(colours);
    requestRender();
}

void FaceViewport::setHighlightedVertices(const std::vector<int>& vertices) {
    // Point sizes are device pixels: keep the dots the same size on a high-density screen.
    impl_->scene.setHighlightedVertices(vertices, {255, 40, 40}, 9.0 * devicePixelRatioF());
    requestRender();
}

render::FaceScene& FaceViewport::scene() {
    return impl_->scene;
}

void FaceViewport::requestRender() {
    impl_->renderPending = true;
    update();
}

void FaceViewport::setFraming(const Eigen::AlignedBox3d& box) {
    impl_->framing = box;
    resetView();
}

void FaceViewport::resetView() {
    impl_->resetCameraIfSized();
    requestRender();
}

void FaceViewport::setWireframe(bool wireframe) {
    if (wireframe == impl_->scene.wireframe()) {
        return;
    }
    impl_->scene.setWireframe(wireframe);
    requestRender();
    emit wireframeChanged(wireframe);
}

bool FaceViewport::wireframe() const {
    return impl_->scene.wireframe();
}

void FaceViewport::setPickingEnabled(bool enabled) {
    impl_->picking = enabled;
}

int FaceViewport::vertexAt(const QPointF& position) const {
    const Impl& d = *impl_;
    const double x = std::lround(position.x() * d.ratio());
    const double y = d.deviceHeight() - 1 - std::lround(position.y() * d.ratio());
    return d.scene.pickVertex(x, y);
}

QPointF FaceViewport::vertexPosition(int vertex) const {
    const Impl& d = *impl_;
    if (vertex < 0 || vertex >= d.scene.vertexCount()) {
        return {-1.0, -1.0};
    }
    const Eigen::Vector2d display =
        d.scene.worldToDisplay(d.scene.positions().row(vertex).transpose());
    return {display.x() / d.ratio(), (d.deviceHeight() - 1 - display.y()) / d.ratio()};
}

void FaceViewport::mousePressEvent(QMouseEvent* event) {
    Impl& d = *impl_;
    d.setEventInformation(event->position(), event->modifiers());
    switch (event->button()) {
        case Qt::LeftButton:
            d.leftPressed = true;
            d.pressPosition = event->position();
            d.travelled = 0.0;
            d.interactor->InvokeEvent(vtkCommand::LeftButtonPressEvent, event);
            break;
        case Qt::MiddleButton:
            d.interactor->InvokeEvent(vtkCommand::MiddleButtonPressEvent, event);
            break;
        case Qt::RightButton:
            d.interactor->InvokeEvent(vtkCommand::RightButtonPressEvent, event);
            break;
        default:
            break;
    }
    event->accept();
}

void FaceViewport::mouseMoveEvent(QMouseEvent* event) {
    Impl& d = *impl_;
    if (d.leftPressed) {
        d.travelled =
            std::max(d.travelled, (event->position() - d.pressPosition).manhattanLength());
    }
    d.setEventInformation(event->position(), event->modifiers());
    d.interactor->InvokeEvent(vtkCommand::MouseMoveEvent, event);
    event->accept();
}

void FaceViewport::mouseReleaseEvent(QMouseEvent* event) {
    Impl& d = *impl_;
    d.setEventInformation(event->position(), event->modifiers());
    switch (event->button()) {
        case Qt::LeftButton: {
            d.interactor->InvokeEvent(vtkCommand::LeftButtonReleaseEvent, event);
            const bool click = d.leftPressed && d.travelled <= kClickSlop;
            d.leftPressed = false;
            if (click && d.picking) {
                const int vertex = vertexAt(event->position());
                if (vertex >= 0) {
                    emit vertexPicked(vertex, event->modifiers());
                }
            }
            break;
        }
        case Qt::MiddleButton:
            d.interactor->InvokeEvent(vtkCommand::MiddleButtonReleaseEvent, event);
            break;
        case Qt::RightButton:
            d.interactor->InvokeEvent(vtkCommand::RightButtonReleaseEvent, event);
            break;
        default:
            break;
    }
    event->accept();
}

void FaceViewport::mouseDoubleClickEvent(QMouseEvent* event) {
    // VTK sees a press with a repeat count; Qt sends the matching release afterwards.
    Impl& d = *impl_;
    d.setEventInformation(event->position(), event->modifiers(), 1);
    if (event->button() == Qt::LeftButton) {
        d.leftPressed = true;
        d.pressPosition = event->position();
        d.travelled = 0.0;
        d.interactor->InvokeEvent(vtkCommand::LeftButtonPressEvent, event);
    }
    event->accept();
}

void FaceViewport::wheelEvent(QWheelEvent* event) {
    Impl& d = *impl_;
    d.setEventInformation(event->position(), event->modifiers());
    const int delta = event->angleDelta().y();
    if (delta > 0) {
        d.interactor->InvokeEvent(vtkCommand::MouseWheelForwardEvent, event);
    } else if (delta < 0) {
        d.interactor->InvokeEvent(vtkCommand::MouseWheelBackwardEvent, event);
    }
    event->accept();
}

void FaceViewport::keyPressEvent(QKeyEvent* event) {
    // Our own shortcuts; VTK's character shortcuts (q/e quit, w/s on every actor, 3 stereo)
    // are never forwarded.
    if (event->modifiers() == Qt::NoModifier && event->key() == Qt::Key_R) {
        resetView();
        event->accept();
        return;
    }
    if (event->modifiers() == Qt::NoModifier && event->key() == Qt::Key_W) {
        setWireframe(!wireframe());
        event->accept();
        return;
    }
    QOpenGLWidget::keyPressEvent(event);
}

void FaceViewport::keyReleaseEvent(QKeyEvent* event) {
    QOpenGLWidget::keyReleaseEvent(event);
}

void FaceViewport::enterEvent(QEnterEvent* event) {
    impl_->setEventInformation(event->position(), event->modifiers());
    impl_->interactor->InvokeEvent(vtkCommand::EnterEvent, event);
    QOpenGLWidget::enterEvent(event);
}

void FaceViewport::leaveEvent(QEvent* event) {
    impl_->interactor->InvokeEvent(vtkCommand::LeaveEvent, event);
    QOpenGLWidget::leaveEvent(event);
}

}  // namespace fm::ui
