#pragma once
// SIMPLICIA_GL_CHECK(call): runs the call, then (when checks are on) asks glGetError and reports any error with
// the call's text and location. SIMPLICIA_GL_CHECK() on its own checks for errors pending at that point.
// Checks are on in Debug builds (NDEBUG undefined), when compiled with SIMPLICIA_GL_CHECKS=1, or when the
// environment variable SIMPLICIA_GL_CHECKS=1 is set; tests turn them on with setChecksEnabled(true).
#include <string>

namespace simplicia::gl {

/// Called with one line, e.g. "GL_INVALID_OPERATION after glDrawElements(...) at gl_renderer.cpp:120".
/// The default handler prints it to stderr and aborts: a GL error is a programmer error.
using ErrorHandler = void (*)(const std::string& message);

bool checksEnabled();
void setChecksEnabled(bool on);
/// Installs a handler (nullptr restores the default) and returns the previous one.
ErrorHandler setErrorHandler(ErrorHandler handler);

/// Name of a GL error code ("GL_INVALID_ENUM").
const char* errorName(unsigned error);

namespace detail {
extern bool g_checksEnabled;
void checkErrors(const char* what, const char* file, int line);
} // namespace detail

} // namespace simplicia::gl

#define SIMPLICIA_GL_CHECK(...)                                                                                        \
    do {                                                                                                               \
        __VA_ARGS__;                                                                                                   \
        if (::simplicia::gl::detail::g_checksEnabled) {                                                                \
            ::simplicia::gl::detail::checkErrors(#__VA_ARGS__, __FILE__, __LINE__);                                    \
        }                                                                                                              \
    } while (0)
