#include "render/gl_check.h"

#include "render/gl.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace simplicia::gl {

namespace {

bool initialChecks()
{
#if !defined(NDEBUG) || (defined(SIMPLICIA_GL_CHECKS) && SIMPLICIA_GL_CHECKS)
    return true;
#else
    const char* env = std::getenv("SIMPLICIA_GL_CHECKS");
    return env != nullptr && std::strcmp(env, "1") == 0;
#endif
}

void defaultHandler(const std::string& message)
{
    std::fprintf(stderr, "simplicia: OpenGL error: %s\n", message.c_str());
    std::abort();
}

ErrorHandler g_handler = &defaultHandler;

} // namespace

namespace detail {

bool g_checksEnabled = initialChecks();

void checkErrors(const char* what, const char* file, int line)
{
    // glGetError returns one flag per call; drain them all (bounded: a lost context may report forever).
    for (int i = 0; i < 16; ++i) {
        const GLenum error = glGetError();
        if (error == GL_NO_ERROR) {
            return;
        }
        std::string message = errorName(error);
        if (what != nullptr && what[0] != '\0') {
            message += " after ";
            message += what;
        }
        message += " at ";
        message += std::filesystem::path(file).filename().string();
        message += ":";
        message += std::to_string(line);
        g_handler(message);
    }
}

} // namespace detail

bool checksEnabled()
{
    return detail::g_checksEnabled;
}

void setChecksEnabled(bool on)
{
    detail::g_checksEnabled = on;
}

ErrorHandler setErrorHandler(ErrorHandler handler)
{
    ErrorHandler previous = g_handler;
    g_handler = handler != nullptr ? handler : &defaultHandler;
    return previous;
}

const char* errorName(unsigned error)
{
    switch (error) {
    case GL_NO_ERROR:
        return "GL_NO_ERROR";
    case GL_INVALID_ENUM:
        return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
        return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
        return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
        return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
        return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW:
        return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW:
        return "GL_STACK_OVERFLOW";
    default:
        return "unknown GL error";
    }
}

} // namespace simplicia::gl
