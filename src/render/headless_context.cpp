#include "render/headless_context.h"

#include "render/gl.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

namespace simplicia {

namespace {

const char* eglErrorName(EGLint error)
{
    switch (error) {
    case EGL_SUCCESS:
        return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
        return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
        return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
        return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
        return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
        return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
        return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
        return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
        return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
        return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
        return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
        return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
        return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
        return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
        return "EGL_CONTEXT_LOST";
    default:
        return "unknown EGL error";
    }
}

std::string eglFailure(const char* what)
{
    return std::string(what) + " failed (" + eglErrorName(eglGetError()) + ")";
}

bool hasExtension(const char* list, const char* name)
{
    if (list == nullptr) {
        return false;
    }
    const std::size_t n = std::strlen(name);
    for (const char* p = std::strstr(list, name); p != nullptr; p = std::strstr(p + 1, name)) {
        const bool startOk = p == list || p[-1] == ' ';
        const bool endOk = p[n] == '\0' || p[n] == ' ';
        if (startOk && endOk) {
            return true;
        }
    }
    return false;
}

// EGL displays are per process: eglGetPlatformDisplay hands out the same one each time, and eglTerminate ends
// it for every context on it. Count the contexts per display and terminate with the last one.
std::mutex g_displayMutex;
std::map<EGLDisplay, int> g_displayUsers;

void retainDisplay(EGLDisplay display)
{
    std::lock_guard lock(g_displayMutex);
    ++g_displayUsers[display];
}

void releaseDisplay(EGLDisplay display)
{
    std::lock_guard lock(g_displayMutex);
    auto it = g_displayUsers.find(display);
    if (it != g_displayUsers.end() && --it->second == 0) {
        g_displayUsers.erase(it);
        eglTerminate(display);
    }
}

struct Attempt {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string error;
};

// Initialises `display` and makes a current, surfaceless OpenGL 3.3+ core context on it.
Attempt makeContext(EGLDisplay display)
{
    Attempt out;
    if (display == EGL_NO_DISPLAY) {
        out.error = eglFailure("eglGetPlatformDisplayEXT");
        return out;
    }
    EGLint major = 0;
    EGLint minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
        out.error = eglFailure("eglInitialize");
        return out;
    }
    retainDisplay(display);
    auto giveUp = [&](std::string message) {
        releaseDisplay(display);
        out.error = std::move(message);
        return out;
    };
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!hasExtension(extensions, "EGL_KHR_surfaceless_context")) {
        return giveUp("EGL_KHR_surfaceless_context is not supported");
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
        return giveUp(eglFailure("eglBindAPI(EGL_OPENGL_API)"));
    }
    // No surface is ever made, so any surface type will do (a 0 mask matches every config).
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configCount = 0;
    if (eglChooseConfig(display, configAttribs, &config, 1, &configCount) != EGL_TRUE || configCount < 1) {
        if (!hasExtension(extensions, "EGL_KHR_no_config_context")) {
            return giveUp("no EGL config renders OpenGL");
        }
        config = EGL_NO_CONFIG_KHR;
    }
    const EGLint contextAttribs[] = {
        EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttribs);
    if (context == EGL_NO_CONTEXT) {
        return giveUp(eglFailure("eglCreateContext(OpenGL 3.3 core)"));
    }
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
        std::string message = eglFailure("eglMakeCurrent(surfaceless)");
        eglDestroyContext(display, context);
        return giveUp(std::move(message));
    }
    out.display = display;
    out.context = context;
    return out;
}

} // namespace

Expected<HeadlessContext> HeadlessContext::create()
{
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (clientExtensions == nullptr) {
        return fail("no headless OpenGL context: EGL has no client extensions (EGL 1.5 / EGL_EXT_client_extensions "
                    "missing)");
    }
    auto getPlatformDisplay =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (getPlatformDisplay == nullptr || !hasExtension(clientExtensions, "EGL_EXT_platform_base")) {
        return fail("no headless OpenGL context: EGL_EXT_platform_base is not supported");
    }

    std::string errors;
    Attempt attempt;
    std::string platform;
    // SIMPLICIA_EGL_PLATFORM=device skips the surfaceless platform (to test and debug the fallback).
    const char* forced = std::getenv("SIMPLICIA_EGL_PLATFORM");
    const bool deviceOnly = forced != nullptr && std::strcmp(forced, "device") == 0;
    if (deviceOnly) {
        errors += "surfaceless: skipped (SIMPLICIA_EGL_PLATFORM=device)";
    } else if (hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        attempt = makeContext(getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
        platform = "EGL surfaceless";
        if (attempt.context == EGL_NO_CONTEXT) {
            errors += "surfaceless: " + attempt.error;
        }
    } else {
        errors += "surfaceless: EGL_MESA_platform_surfaceless is not supported";
    }

    if (attempt.context == EGL_NO_CONTEXT) {
        auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        if (queryDevices == nullptr || !hasExtension(clientExtensions, "EGL_EXT_platform_device")) {
            errors += "; device: EGL_EXT_platform_device is not supported";
        } else {
            EGLint count = 0;
            std::vector<EGLDeviceEXT> devices(16);
            if (queryDevices(static_cast<EGLint>(devices.size()), devices.data(), &count) != EGL_TRUE || count < 1) {
                errors += "; device: no EGL devices";
            }
            for (EGLint i = 0; i < count && attempt.context == EGL_NO_CONTEXT; ++i) {
                attempt = makeContext(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr));
                platform = "EGL device " + std::to_string(i);
                if (attempt.context == EGL_NO_CONTEXT) {
                    errors += "; device " + std::to_string(i) + ": " + attempt.error;
                }
            }
        }
    }
    if (attempt.context == EGL_NO_CONTEXT) {
        return fail("no headless OpenGL context: " + errors);
    }

    HeadlessContext ctx;
    ctx.m_display = attempt.display;
    ctx.m_context = attempt.context;
    GLint major = 0;
    GLint minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    ctx.m_description =
        platform + ": " + (renderer != nullptr ? renderer : "?") + ", " + (version != nullptr ? version : "?");
    if (major < 3 || (major == 3 && minor < 3)) {
        return fail("no headless OpenGL context: " + ctx.m_description + " is older than OpenGL 3.3");
    }
    return ctx;
}

HeadlessContext::HeadlessContext(HeadlessContext&& other) noexcept
    : m_display(std::exchange(other.m_display, nullptr))
    , m_context(std::exchange(other.m_context, nullptr))
    , m_description(std::move(other.m_description))
{}

HeadlessContext& HeadlessContext::operator=(HeadlessContext&& other) noexcept
{
    if (this != &other) {
        release();
        m_display = std::exchange(other.m_display, nullptr);
        m_context = std::exchange(other.m_context, nullptr);
        m_description = std::move(other.m_description);
    }
    return *this;
}

HeadlessContext::~HeadlessContext()
{
    release();
}

void HeadlessContext::release()
{
    if (m_context == nullptr) {
        return;
    }
    if (isCurrent()) {
        eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(m_display, m_context);
    releaseDisplay(m_display);
    m_display = nullptr;
    m_context = nullptr;
}

bool HeadlessContext::makeCurrent() const
{
    if (m_context == nullptr) {
        return false;
    }
    if (isCurrent()) {
        return true;
    }
    return eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, m_context) == EGL_TRUE;
}

bool HeadlessContext::isCurrent() const
{
    return m_context != nullptr && eglGetCurrentContext() == m_context;
}

} // namespace simplicia
