#include "facemap/render/offscreen.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>

#include "facemap/core/error.hpp"

namespace fm::render {

namespace {

bool hasExtension(const char* list, const char* name) {
    if (list == nullptr) {
        return false;
    }
    const std::string padded = " " + std::string(list) + " ";
    return padded.find(" " + std::string(name) + " ") != std::string::npos;
}

std::string eglErrorName(EGLint code) {
    std::ostringstream text;
    text << "EGL error 0x" << std::hex << code;
    return text.str();
}

// Displays are process-wide singletons in EGL: terminate one only when its last user goes.
std::mutex& displayMutex() {
    static std::mutex mutex;
    return mutex;
}
// VTK's FreeType text cache (captions) is one per process and not thread-safe: renderers on
// different threads (the review's thumbnails, an Export node's report) take turns.
std::mutex& renderMutex() {
    static std::mutex mutex;
    return mutex;
}
std::map<EGLDisplay, int>& displayUsers() {
    static std::map<EGLDisplay, int> users;
    return users;
}

// A GL 3.2 core context that needs no window system: Mesa's surfaceless platform, an EGL
// device, or the default display with a tiny pbuffer, in that order.
class EglContext {
  public:
    EglContext() {
        const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        std::string tried;
        if (hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
            tryDisplay(
                eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                "surfaceless", tried);
        }
        if (display_ == EGL_NO_DISPLAY &&
            hasExtension(clientExtensions, "EGL_EXT_device_enumeration")) {
            auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(
                eglGetProcAddress("eglQueryDevicesEXT"));
            EGLDeviceEXT devices[4];
            EGLint deviceCount = 0;
            if (queryDevices != nullptr && queryDevices(4, devices, &deviceCount) == EGL_TRUE) {
                for (EGLint i = 0; i < deviceCount && display_ == EGL_NO_DISPLAY; ++i) {
                    tryDisplay(eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                               "device", tried);
                }
            }
        }
        if (display_ == EGL_NO_DISPLAY) {
            tryDisplay(eglGetDisplay(EGL_DEFAULT_DISPLAY), "default", tried);
        }
        if (display_ == EGL_NO_DISPLAY) {
            throw Error("offscreen rendering: no EGL display could be initialised (tried " + tried +
                        ")");
        }
        try {
            createContext();
        } catch (...) {
            release();
            throw;
        }
    }

    ~EglContext() { release(); }
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    void makeCurrent() const {
        if (eglGetCurrentContext() != context_) {
            eglMakeCurrent(display_, surface_, surface_, context_);
        }
    }
    [[nodiscard]] bool isCurrent() const { return eglGetCurrentContext() == context_; }
    [[nodiscard]] const std::string& platform() const { return platform_; }

  private:
    void tryDisplay(EGLDisplay candidate, const char* name, std::string& tried) {
        if (!tried.empty()) {
            tried += ", ";
        }
        tried += name;
        if (candidate == EGL_NO_DISPLAY) {
            tried += ": no display";
            return;
        }
        EGLint major = 0;
        EGLint minor = 0;
        if (eglInitialize(candidate, &major, &minor) != EGL_TRUE) {
            tried += ": " + eglErrorName(eglGetError());
            return;
        }
        display_ = candidate;
        platform_ = name;
        const std::lock_guard lock(displayMutex());
        ++displayUsers()[display_];
    }

    void createContext() {
        if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
            throw Error("offscreen rendering: desktop OpenGL is not available through EGL (" +
                        eglErrorName(eglGetError()) + ")");
        }
        const bool surfaceless =
            hasExtension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context");
        const EGLint configAttributes[] = {EGL_SURFACE_TYPE,
                                           surfaceless ? 0 : EGL_PBUFFER_BIT,
                                           EGL_RED_SIZE,
                                           8,
                                           EGL_GREEN_SIZE,
                                           8,
                                           EGL_BLUE_SIZE,
                                           8,
                                           EGL_ALPHA_SIZE,
                                           8,
                                           EGL_DEPTH_SIZE,
                                           24,
                                           EGL_RENDERABLE_TYPE,
                                           EGL_OPENGL_BIT,
                                           EGL_NONE};
        EGLConfig config = nullptr;
        EGLint configCount = 0;
        if (eglChooseConfig(display_, configAttributes, &config, 1, &configCount) != EGL_TRUE ||
            configCount < 1) {
            throw Error(
                "offscreen rendering: no EGL configuration with RGBA8 and a depth "
                "buffer on the " +
                platform_ + " platform");
        }
        // VTK 9.1's OpenGL2 backend wants 3.2 core.
        const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                            3,
                                            EGL_CONTEXT_MINOR_VERSION,
                                            2,
                                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                            EGL_NONE};
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, contextAttributes);
        if (context_ == EGL_NO_CONTEXT) {
            throw Error("offscreen rendering: no OpenGL 3.2 core context (" +
                        eglErrorName(eglGetError()) + ")");
        }
        if (!surfaceless) {
            // VTK draws into framebuffer objects of its own; the pbuffer only makes the
            // context current-able.
            const EGLint pbufferAttributes[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
            surface_ = eglCreatePbufferSurface(display_, config, pbufferAttributes);
            if (surface_ == EGL_NO_SURFACE) {
                throw Error("offscreen rendering: no pbuffer surface (" +
                            eglErrorName(eglGetError()) + ")");
            }
        }
        if (eglMakeCurrent(display_, surface_, surface_, context_) != EGL_TRUE) {
            throw Error("offscreen rendering: the EGL context cannot be made current (" +
                        eglErrorName(eglGetError()) + ")");
        }
    }

    void release() {
        if (display_ == EGL_NO_DISPLAY) {
            return;
        }
        if (eglGetCurrentContext() == context_) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
        if (surface_ != EGL_NO_SURFACE) {
            eglDestroySurface(display_, surface_);
        }
        if (context_ != EGL_NO_CONTEXT) {
            eglDestroyContext(display_, context_);
        }
        const std::lock_guard lock(displayMutex());
        if (--displayUsers()[display_] == 0) {
            displayUsers().erase(display_);
            eglTerminate(display_);
        }
        display_ = EGL_NO_DISPLAY;
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    EGLSurface surface_ = EGL_NO_SURFACE;
    std::string platform_;
};

void checkSize(int width, int height) {
    if (width < 1 || height < 1 || width > 16384 || height > 16384) {
        throw Error("offscreen rendering: image size " + std::to_string(width) + "x" +
                    std::to_string(height) + " is outside 1x1..16384x16384");
    }
}

}  // namespace

struct OffscreenRenderer::Impl {
    EglContext egl;
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkRenderer> backdrop;  // clears grid cells that no scene covers

    Impl() {
        // With an observer, VTK hands the window's errors to it instead of its logger.
        window->AddObserver(vtkCommand::ErrorEvent, this, &Impl::onError);
        window->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &Impl::onMakeCurrent);
        window->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &Impl::onIsCurrent);
        window->AddObserver(vtkCommand::WindowSupportsOpenGLEvent, this, &Impl::onSupportsOpenGL);
        window->AddObserver(vtkCommand::WindowIsDirectEvent, this, &Impl::onIsDirect);
        window->SetFrameBlitModeToNoBlit();
        window->SetMultiSamples(0);
        window->SetOwnContext(0);
        window->SetSize(64, 64);
        egl.makeCurrent();
        window->SetReadyForRendering(true);
        window->SetMapped(1);
        window->SetIsCurrent(true);
        window->InitializeFromCurrentContext();
    }

    ~Impl() {
        egl.makeCurrent();
        window->Finalize();
    }
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;

    // Debian's VTK links the GLX build of GLEW, which fails to initialise on an EGL context
    // on every render although the functions VTK needs resolve and it draws correctly.
    // Every other error still reaches stderr.
    void onError(vtkObject*, unsigned long, void* callData) {
        const char* text = static_cast<const char*>(callData);
        if (text != nullptr && std::strstr(text, "GLEW could not be initialized") == nullptr) {
            std::cerr << "VTK: " << text << "\n";
        }
    }
    void onMakeCurrent(vtkObject*, unsigned long, void*) { egl.makeCurrent(); }
    void onIsCurrent(vtkObject*, unsigned long, void* callData) {
        *static_cast<bool*>(callData) = egl.isCurrent();
    }
    void onSupportsOpenGL(vtkObject*, unsigned long, void* callData) {
        *static_cast<int*>(callData) = 1;
    }
    void onIsDirect(vtkObject*, unsigned long, void* callData) { *static_cast<int*>(callData) = 1; }

    // Renders whatever renderers are in the window and reads the colour buffer back.
    Image renderAndRead(int width, int height) {
        const std::lock_guard lock(renderMutex());
        egl.makeCurrent();
        window->SetSize(width, height);
        window->Render();
        vtkNew<vtkUnsignedCharArray> pixels;
        if (window->GetPixelData(0, 0, width - 1, height - 1, 0, pixels, 0) != VTK_OK ||
            pixels->GetNumberOfTuples() != static_cast<vtkIdType>(width) * height) {
            throw Error("offscreen rendering: reading back the " + std::to_string(width) + "x" +
                        std::to_string(height) + " image failed");
        }
        Image image(width, height);
        const int components = pixels->GetNumberOfComponents();
        for (int y = 0; y < height; ++y) {
            // GL rows start at the bottom; images start at the top.
            const unsigned char* row =
                pixels->GetPointer(static_cast<vtkIdType>(height - 1 - y) * width * components);
            for (int x = 0; x < width; ++x) {
                image.setPixel(
                    x, y, {row[x * components], row[x * components + 1], row[x * components + 2]});
            }
        }
        return image;
    }

    void clearRenderers() {
        egl.makeCurrent();
        window->GetRenderers()->InitTraversal();
        while (window->GetRenderers()->GetNumberOfItems() > 0) {
            window->RemoveRenderer(window->GetRenderers()->GetFirstRenderer());
        }
    }
};

OffscreenRenderer::OffscreenRenderer() : impl_(std::make_unique<Impl>()) {}
OffscreenRenderer::~OffscreenRenderer() = default;

Image OffscreenRenderer::render(FaceScene& scene, int width, int height) {
    checkSize(width, height);
    Impl& d = *impl_;
    d.clearRenderers();
    scene.renderer()->SetViewport(0.0, 0.0, 1.0, 1.0);
    d.window->AddRenderer(scene.renderer());
    scene.renderer()->ResetCameraClippingRange();
    Image image;
    try {
        image = d.renderAndRead(width, height);
    } catch (...) {
        d.clearRenderers();
        throw;
    }
    d.clearRenderers();
    return image;
}

Image OffscreenRenderer::renderFront(FaceScene& scene, int width, int height) {
    checkSize(width, height);
    scene.resetCamera(static_cast<double>(width) / height);
    return render(scene, width, height);
}

Image OffscreenRenderer::renderGrid(const std::vector<FaceScene*>& scenes, int columns,
                                    int cellWidth, int cellHeight, Colour background,
                                    bool commonFraming) {
    if (scenes.empty()) {
        throw Error("offscreen rendering: a grid needs at least one scene");
    }
    if (columns < 1) {
        throw Error("offscreen rendering: a grid needs at least one column");
    }
    columns = std::min(columns, static_cast<int>(scenes.size()));
    const int rows = (static_cast<int>(scenes.size()) + columns - 1) / columns;
    checkSize(cellWidth * columns, cellHeight * rows);
    Eigen::AlignedBox3d all;
    for (const FaceScene* scene : scenes) {
        all.extend(scene->bounds());
    }
    Impl& d = *impl_;
    d.clearRenderers();
    d.backdrop->SetBackground(background[0] / 255.0, background[1] / 255.0, background[2] / 255.0);
    d.window->AddRenderer(d.backdrop);
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const int row = static_cast<int>(i) / columns;
        const int column = static_cast<int>(i) % columns;
        vtkRenderer* renderer = scenes[i]->renderer();
        // Viewports are fractions of the window with the origin at the bottom left.
        renderer->SetViewport(
            static_cast<double>(column) / columns, 1.0 - static_cast<double>(row + 1) / rows,
            static_cast<double>(column + 1) / columns, 1.0 - static_cast<double>(row) / rows);
        const double aspect = static_cast<double>(cellWidth) / cellHeight;
        if (commonFraming) {
            scenes[i]->frame(all, aspect);
        } else {
            scenes[i]->resetCamera(aspect);
        }
        d.window->AddRenderer(renderer);
    }
    Image image;
    try {
        image = d.renderAndRead(cellWidth * columns, cellHeight * rows);
    } catch (...) {
        d.clearRenderers();
        throw;
    }
    d.clearRenderers();
    for (FaceScene* scene : scenes) {
        scene->renderer()->SetViewport(0.0, 0.0, 1.0, 1.0);
    }
    return image;
}

std::string OffscreenRenderer::rendererName() const {
    impl_->egl.makeCurrent();
    const std::string report = impl_->window->ReportCapabilities();
    const std::string key = "OpenGL renderer string:";
    const auto start = report.find(key);
    if (start == std::string::npos) {
        return "unknown OpenGL renderer (" + impl_->egl.platform() + " EGL)";
    }
    auto begin = report.find_first_not_of(' ', start + key.size());
    const auto end = report.find('\n', begin);
    return report.substr(begin, end - begin) + " (" + impl_->egl.platform() + " EGL)";
}

}  // namespace fm::render
