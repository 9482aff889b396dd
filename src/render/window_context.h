#pragma once
// A GLFW 3.3 window with an OpenGL 3.3 core context, for the editor (and anything that wants to show the
// renderer's framebuffer). Part of simplicia_gl when GLFW is found (SIMPLICIA_HAVE_GLFW; the editor can link the
// alias simplicia_gl_window). Needs a display (X11 or Xvfb). This header does not include GLFW or GL: the window is
// handed out as an opaque GLFWwindow*; include <GLFW/glfw3.h> with GLFW_INCLUDE_NONE where its API is needed.
#include "core/expected.h"

#include <string>

struct GLFWwindow;

namespace simplicia {

struct WindowOptions {
    int width = 1280;
    int height = 720;
    std::string title = "Simplicia";
    bool visible = true; ///< false: a hidden window (tests, offscreen work with a display)
    bool vsync = true;
};

class WindowContext {
public:
    /// Initialises GLFW (once per process, shared by all windows), opens the window and makes its context
    /// current. The error carries GLFW's own message, e.g. "no window: GLFW: X11: The DISPLAY environment
    /// variable is missing".
    static Expected<WindowContext> create(const WindowOptions& options = {});

    WindowContext(const WindowContext&) = delete;
    WindowContext& operator=(const WindowContext&) = delete;
    WindowContext(WindowContext&& other) noexcept;
    WindowContext& operator=(WindowContext&& other) noexcept;
    ~WindowContext();

    GLFWwindow* window() const { return m_window; }
    void makeCurrent() const;
    void swapBuffers() const;
    bool shouldClose() const;
    /// Size of the default framebuffer in pixels (differs from the window size on high-DPI screens).
    void framebufferSize(int& width, int& height) const;
    /// GL_RENDERER and GL_VERSION.
    const std::string& description() const { return m_description; }

private:
    WindowContext() = default;
    void release();

    GLFWwindow* m_window = nullptr;
    std::string m_description;
};

} // namespace simplicia
