#include "render/window_context.h"

#include "render/gl.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <mutex>
#include <utility>

namespace simplicia {

namespace {

// GLFW is process-wide: initialise with the first window, terminate with the last.
std::mutex g_glfwMutex;
int g_glfwUsers = 0;
std::string g_glfwLastError;

void onGlfwError(int code, const char* description)
{
    g_glfwLastError = "GLFW error " + std::to_string(code) + ": " + (description != nullptr ? description : "?");
}

Expected<void> retainGlfw()
{
    std::lock_guard lock(g_glfwMutex);
    if (g_glfwUsers == 0) {
        glfwSetErrorCallback(&onGlfwError);
        g_glfwLastError.clear();
        if (glfwInit() != GLFW_TRUE) {
            return fail("no window: " + (g_glfwLastError.empty() ? std::string("glfwInit failed") : g_glfwLastError));
        }
    }
    ++g_glfwUsers;
    return {};
}

void releaseGlfw()
{
    std::lock_guard lock(g_glfwMutex);
    if (--g_glfwUsers == 0) {
        glfwTerminate();
    }
}

} // namespace

Expected<WindowContext> WindowContext::create(const WindowOptions& options)
{
    if (Expected<void> ok = retainGlfw(); !ok) {
        return std::unexpected(ok.error());
    }
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    g_glfwLastError.clear();
    GLFWwindow* window = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (window == nullptr) {
        std::string message =
            "no window: " + (g_glfwLastError.empty() ? std::string("glfwCreateWindow failed") : g_glfwLastError);
        releaseGlfw();
        return fail(std::move(message));
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(options.vsync ? 1 : 0);

    WindowContext ctx;
    ctx.m_window = window;
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    ctx.m_description = std::string("GLFW window: ") + (renderer != nullptr ? renderer : "?") + ", " +
                        (version != nullptr ? version : "?");
    return ctx;
}

WindowContext::WindowContext(WindowContext&& other) noexcept
    : m_window(std::exchange(other.m_window, nullptr))
    , m_description(std::move(other.m_description))
{}

WindowContext& WindowContext::operator=(WindowContext&& other) noexcept
{
    if (this != &other) {
        release();
        m_window = std::exchange(other.m_window, nullptr);
        m_description = std::move(other.m_description);
    }
    return *this;
}

WindowContext::~WindowContext()
{
    release();
}

void WindowContext::release()
{
    if (m_window == nullptr) {
        return;
    }
    if (glfwGetCurrentContext() == m_window) {
        glfwMakeContextCurrent(nullptr);
    }
    glfwDestroyWindow(m_window);
    m_window = nullptr;
    releaseGlfw();
}

void WindowContext::makeCurrent() const
{
    glfwMakeContextCurrent(m_window);
}

void WindowContext::swapBuffers() const
{
    glfwSwapBuffers(m_window);
}

bool WindowContext::shouldClose() const
{
    return glfwWindowShouldClose(m_window) == GLFW_TRUE;
}

void WindowContext::framebufferSize(int& width, int& height) const
{
    glfwGetFramebufferSize(m_window, &width, &height);
}

} // namespace simplicia
