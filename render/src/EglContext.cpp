#include "bauvox/render/EglContext.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "GlFunctions.hpp"

namespace bauvox::render {

namespace {

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    }
    return false;
}

std::string eglErrorName(EGLint error) {
    switch (error) {
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
        default: return "EGL error " + std::to_string(error);
    }
}

struct Attempt {
    EGLDisplay display = EGL_NO_DISPLAY;
    std::string platform;
    bool software = false;
};

}  // namespace

struct EglContext::State {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    EGLSurface surface = EGL_NO_SURFACE;
    std::string platform;

    ~State() {
        if (display == EGL_NO_DISPLAY) return;
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
        if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
        eglTerminate(display);
    }

    /// Tries to make a 4.5 core context on @p display; on failure returns the reason.
    std::string tryCreate(EGLDisplay d) {
        EGLint major = 0, minor = 0;
        if (!eglInitialize(d, &major, &minor)) return "eglInitialize failed: " + eglErrorName(eglGetError());
        if (!eglBindAPI(EGL_OPENGL_API)) {
            eglTerminate(d);
            return "the display does not offer desktop OpenGL";
        }
        const EGLint configAttributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                           EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (!eglChooseConfig(d, configAttributes, &config, 1, &count) || count == 0) {
            // Surfaceless displays may offer no pbuffer configs; any GL-capable config will do then.
            const EGLint anyGl[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
            if (!eglChooseConfig(d, anyGl, &config, 1, &count) || count == 0) {
                eglTerminate(d);
                return "no OpenGL-capable EGL config";
            }
        }
        const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                            EGL_NONE};
        EGLContext c = eglCreateContext(d, config, EGL_NO_CONTEXT, contextAttributes);
        if (c == EGL_NO_CONTEXT) {
            const std::string why = eglErrorName(eglGetError());
            eglTerminate(d);
            return "cannot create an OpenGL 4.5 core context (" + why + ")";
        }
        EGLSurface s = EGL_NO_SURFACE;
        if (!hasExtension(eglQueryString(d, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
            const EGLint pbuffer[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
            s = eglCreatePbufferSurface(d, config, pbuffer);
        }
        if (!eglMakeCurrent(d, s, s, c)) {
            const std::string why = eglErrorName(eglGetError());
            if (s != EGL_NO_SURFACE) eglDestroySurface(d, s);
            eglDestroyContext(d, c);
            eglTerminate(d);
            return "eglMakeCurrent failed (" + why + ")";
        }
        display = d;
        context = c;
        surface = s;
        return {};
    }
};

EglContext::EglContext() : state_(std::make_unique<State>()) {
    const char* forced = std::getenv("BAUVOX_EGL_PLATFORM");
    const std::string only = forced ? forced : "";
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));

    std::vector<Attempt> attempts;
    // 1. EGL devices: a GPU (NVIDIA's headless path) before Mesa's software device.
    if ((only.empty() || only == "device") && getPlatformDisplay &&
        hasExtension(clientExtensions, "EGL_EXT_platform_device")) {
        auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        auto queryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
        EGLDeviceEXT devices[16];
        EGLint count = 0;
        if (queryDevices && queryDevices(16, devices, &count)) {
            std::vector<Attempt> software;
            for (EGLint i = 0; i < count; ++i) {
                const char* ext = queryDeviceString ? queryDeviceString(devices[i], EGL_EXTENSIONS) : nullptr;
                Attempt a{getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr), "device", false};
                a.software = hasExtension(ext, "EGL_MESA_device_software");
                (a.software ? software : attempts).push_back(a);
            }
            // Mesa's surfaceless platform is the better-tested software path; keep the software device last.
            if (!only.empty()) attempts.insert(attempts.end(), software.begin(), software.end());
        }
    }
    // 2. Mesa surfaceless (llvmpipe when there is no GPU).
    if ((only.empty() || only == "surfaceless") && getPlatformDisplay &&
        hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        attempts.push_back({getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), "surfaceless", true});
    }
    // 3. Whatever the default display is.
    if (only.empty() || only == "default") attempts.push_back({eglGetDisplay(EGL_DEFAULT_DISPLAY), "default", false});

    std::string reasons;
    for (const Attempt& a : attempts) {
        if (a.display == EGL_NO_DISPLAY) {
            reasons += "\n  " + a.platform + ": no display";
            continue;
        }
        const std::string why = state_->tryCreate(a.display);
        if (why.empty()) {
            state_->platform = a.platform;
            return;
        }
        reasons += "\n  " + a.platform + ": " + why;
    }
    if (attempts.empty()) reasons = "\n  no EGL platform available" + (only.empty() ? std::string() : " (BAUVOX_EGL_PLATFORM=" + only + ")");
    state_.reset();
    throw GlUnavailable("cannot create an OpenGL 4.5 core context through EGL:" + reasons);
}

EglContext::~EglContext() = default;
EglContext::EglContext(EglContext&&) noexcept = default;
EglContext& EglContext::operator=(EglContext&&) noexcept = default;

void EglContext::makeCurrent() {
    if (!eglMakeCurrent(state_->display, state_->surface, state_->surface, state_->context)) {
        throw GlUnavailable("eglMakeCurrent failed: " + eglErrorName(eglGetError()));
    }
}

std::string EglContext::description() const {
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::string(renderer ? renderer : "?") + ", OpenGL " + (version ? version : "?");
}

const std::string& EglContext::platform() const noexcept { return state_->platform; }

}  // namespace bauvox::render
