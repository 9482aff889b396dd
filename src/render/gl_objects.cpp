#include "render/gl_objects.h"

#include "render/gl.h"
#include "render/gl_check.h"

#include <vector>

namespace simplicia::gl {

namespace detail {

void releaseTexture(unsigned id)
{
    SIMPLICIA_GL_CHECK(glDeleteTextures(1, &id));
}

void releaseBuffer(unsigned id)
{
    SIMPLICIA_GL_CHECK(glDeleteBuffers(1, &id));
}

void releaseVertexArray(unsigned id)
{
    SIMPLICIA_GL_CHECK(glDeleteVertexArrays(1, &id));
}

void releaseFramebuffer(unsigned id)
{
    SIMPLICIA_GL_CHECK(glDeleteFramebuffers(1, &id));
}

void releaseShader(unsigned id)
{
    SIMPLICIA_GL_CHECK(glDeleteShader(id));
}

void releaseProgram(unsigned id)
{
    SIMPLICIA_GL_CHECK(glDeleteProgram(id));
}

} // namespace detail

namespace {

unsigned genTexture()
{
    GLuint id = 0;
    SIMPLICIA_GL_CHECK(glGenTextures(1, &id));
    return id;
}

unsigned genBuffer()
{
    GLuint id = 0;
    SIMPLICIA_GL_CHECK(glGenBuffers(1, &id));
    return id;
}

unsigned genVertexArray()
{
    GLuint id = 0;
    SIMPLICIA_GL_CHECK(glGenVertexArrays(1, &id));
    return id;
}

unsigned genFramebuffer()
{
    GLuint id = 0;
    SIMPLICIA_GL_CHECK(glGenFramebuffers(1, &id));
    return id;
}

std::string shaderLog(GLuint shader)
{
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return log.data();
}

std::string programLog(GLuint program)
{
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return log.data();
}

} // namespace

Texture::Texture(unsigned target)
    : Handle(genTexture())
    , m_target(target)
{}

void Texture::bind(unsigned unit) const
{
    SIMPLICIA_GL_CHECK(glActiveTexture(GL_TEXTURE0 + unit));
    SIMPLICIA_GL_CHECK(glBindTexture(m_target, id()));
}

Buffer::Buffer(unsigned target)
    : Handle(genBuffer())
    , m_target(target)
{}

void Buffer::bind() const
{
    SIMPLICIA_GL_CHECK(glBindBuffer(m_target, id()));
}

void Buffer::upload(const void* data, std::size_t bytes, unsigned usage)
{
    bind();
    SIMPLICIA_GL_CHECK(glBufferData(m_target, static_cast<GLsizeiptr>(bytes), data, usage));
    m_size = bytes;
}

VertexArray::VertexArray()
    : Handle(genVertexArray())
{}

void VertexArray::bind() const
{
    SIMPLICIA_GL_CHECK(glBindVertexArray(id()));
}

Framebuffer::Framebuffer()
    : Handle(genFramebuffer())
{}

void Framebuffer::bind() const
{
    SIMPLICIA_GL_CHECK(glBindFramebuffer(GL_FRAMEBUFFER, id()));
}

void Framebuffer::attachColor(const Texture& texture)
{
    bind();
    SIMPLICIA_GL_CHECK(glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, texture.target(), texture.id(), 0));
}

Expected<void> Framebuffer::checkComplete(std::string_view what) const
{
    bind();
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status == GL_FRAMEBUFFER_COMPLETE) {
        return {};
    }
    const char* reason = "unknown status";
    switch (status) {
    case GL_FRAMEBUFFER_UNDEFINED:
        reason = "GL_FRAMEBUFFER_UNDEFINED";
        break;
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
        reason = "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
        break;
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
        reason = "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
        break;
    case GL_FRAMEBUFFER_UNSUPPORTED:
        reason = "GL_FRAMEBUFFER_UNSUPPORTED (the driver cannot render to this format)";
        break;
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
        reason = "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
        break;
    default:
        break;
    }
    return fail(std::string(what) + " framebuffer is incomplete: " + reason);
}

Expected<Shader> Shader::compile(std::string_view name, unsigned stage, std::string_view source)
{
    Shader shader(glCreateShader(stage));
    if (!shader) {
        return fail("shader " + std::string(name) + ": glCreateShader failed (is a GL context current?)");
    }
    const char* text = source.data();
    const GLint length = static_cast<GLint>(source.size());
    SIMPLICIA_GL_CHECK(glShaderSource(shader.id(), 1, &text, &length));
    SIMPLICIA_GL_CHECK(glCompileShader(shader.id()));
    GLint ok = GL_FALSE;
    SIMPLICIA_GL_CHECK(glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok));
    if (ok != GL_TRUE) {
        return fail("shader " + std::string(name) + " does not compile: " + shaderLog(shader.id()));
    }
    return shader;
}

Expected<Program> Program::link(std::string_view name, const Shader& vertex, const Shader& fragment,
                                std::span<const char* const> feedbackVaryings)
{
    Program program(glCreateProgram());
    if (!program) {
        return fail("program " + std::string(name) + ": glCreateProgram failed (is a GL context current?)");
    }
    SIMPLICIA_GL_CHECK(glAttachShader(program.id(), vertex.id()));
    SIMPLICIA_GL_CHECK(glAttachShader(program.id(), fragment.id()));
    if (!feedbackVaryings.empty()) {
        // Must precede the link: the varyings' layout in the feedback buffer is fixed when linking.
        SIMPLICIA_GL_CHECK(glTransformFeedbackVaryings(program.id(), static_cast<GLsizei>(feedbackVaryings.size()),
                                                       feedbackVaryings.data(), GL_INTERLEAVED_ATTRIBS));
    }
    SIMPLICIA_GL_CHECK(glLinkProgram(program.id()));
    GLint ok = GL_FALSE;
    SIMPLICIA_GL_CHECK(glGetProgramiv(program.id(), GL_LINK_STATUS, &ok));
    // The program keeps its own copy of the linked code; the stages can go with their owners.
    SIMPLICIA_GL_CHECK(glDetachShader(program.id(), vertex.id()));
    SIMPLICIA_GL_CHECK(glDetachShader(program.id(), fragment.id()));
    if (ok != GL_TRUE) {
        return fail("program " + std::string(name) + " does not link: " + programLog(program.id()));
    }
    return program;
}

void Program::use() const
{
    SIMPLICIA_GL_CHECK(glUseProgram(id()));
}

int Program::uniformLocation(const char* name) const
{
    const GLint location = glGetUniformLocation(id(), name);
    SIMPLICIA_GL_CHECK();
    return location;
}

} // namespace simplicia::gl
