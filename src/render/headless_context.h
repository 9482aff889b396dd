#pragma once
// An OpenGL context without a window or a display (ARCHITECTURE.md §5: `render` needs no display): EGL on Mesa's
// surfaceless platform, else the first EGL device that gives one (EGL_EXT_platform_device; the environment
// variable SIMPLICIA_EGL_PLATFORM=device goes there directly). Core profile,
// OpenGL 3.3 or newer; no surface at all (EGL_KHR_surfaceless_context), so everything is drawn into FBOs.
// This header does not include EGL or GL.
#include "core/expected.h"

#include <string>

namespace simplicia {

class HeadlessContext {
public:
    /// Creates the context and makes it current on the calling thread. The error says what each platform
    /// answered, e.g. "no headless OpenGL context: surfaceless: eglInitialize failed (EGL_NOT_INITIALIZED);
    /// device: no EGL devices".
    static Expected<HeadlessContext> create();

    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;
    HeadlessContext(HeadlessContext&& other) noexcept;
    HeadlessContext& operator=(HeadlessContext&& other) noexcept;
    ~HeadlessContext();

    /// Makes the context current on the calling thread; false when EGL refuses.
    bool makeCurrent() const;
    bool isCurrent() const;

    /// Platform, GL_RENDERER and GL_VERSION, e.g. "EGL surfaceless: llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core
    /// Profile) Mesa 22.3.6".
    const std::string& description() const { return m_description; }

private:
    HeadlessContext() = default;
    void release();

    void* m_display = nullptr; // EGLDisplay
    void* m_context = nullptr; // EGLContext
    std::string m_description;
};

} // namespace simplicia
