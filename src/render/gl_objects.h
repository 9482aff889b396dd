#pragma once
// Move-only owners of OpenGL objects (STYLE.md: RAII, no init()/free()). Each acquires its name in the
// constructor and deletes it in the destructor; copying is deleted; a move leaves the source empty (id() == 0),
// and destroying an empty object makes no GL call. Construct and destroy them with their context current.
// GL enums are passed as plain unsigned values so that this header does not include GL.
#include "core/expected.h"

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace simplicia::gl {

namespace detail {

/// The shared part: owns one GL name and releases it through Release.
template <void (*Release)(unsigned)>
class Handle {
public:
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& other) noexcept
        : m_id(std::exchange(other.m_id, 0u))
    {}
    Handle& operator=(Handle&& other) noexcept
    {
        if (this != &other) {
            reset();
            m_id = std::exchange(other.m_id, 0u);
        }
        return *this;
    }
    ~Handle() { reset(); }

    unsigned id() const { return m_id; }
    explicit operator bool() const { return m_id != 0; }

protected:
    explicit Handle(unsigned id)
        : m_id(id)
    {}

private:
    void reset()
    {
        if (m_id != 0) {
            Release(m_id);
            m_id = 0;
        }
    }

    unsigned m_id = 0;
};

void releaseTexture(unsigned id);
void releaseBuffer(unsigned id);
void releaseVertexArray(unsigned id);
void releaseFramebuffer(unsigned id);
void releaseShader(unsigned id);
void releaseProgram(unsigned id);

} // namespace detail

/// A texture object for one target (GL_TEXTURE_2D, GL_TEXTURE_2D_MULTISAMPLE, ...).
class Texture : public detail::Handle<detail::releaseTexture> {
public:
    explicit Texture(unsigned target);
    unsigned target() const { return m_target; }
    /// Makes `unit` active and binds this texture to its target there.
    void bind(unsigned unit) const;

private:
    unsigned m_target;
};

/// A buffer object bound to one target (GL_ARRAY_BUFFER, GL_ELEMENT_ARRAY_BUFFER, ...).
class Buffer : public detail::Handle<detail::releaseBuffer> {
public:
    explicit Buffer(unsigned target);
    unsigned target() const { return m_target; }
    void bind() const;
    /// Binds and replaces the whole store with `bytes` bytes from `data` (glBufferData; usage e.g. GL_STREAM_DRAW).
    /// An element buffer belongs to the bound vertex array: bind that first.
    void upload(const void* data, std::size_t bytes, unsigned usage);
    std::size_t size() const { return m_size; }

private:
    unsigned m_target;
    std::size_t m_size = 0;
};

class VertexArray : public detail::Handle<detail::releaseVertexArray> {
public:
    VertexArray();
    void bind() const;
};

class Framebuffer : public detail::Handle<detail::releaseFramebuffer> {
public:
    Framebuffer();
    /// Binds to GL_FRAMEBUFFER (both draw and read).
    void bind() const;
    /// Binds, and attaches level 0 of `texture` as colour attachment 0.
    void attachColor(const Texture& texture);
    /// Binds, and says why the framebuffer is incomplete, if it is.
    Expected<void> checkComplete(std::string_view what) const;
};

/// One compiled shader stage (GL_VERTEX_SHADER, GL_FRAGMENT_SHADER).
class Shader : public detail::Handle<detail::releaseShader> {
public:
    /// Compiles `source`; on failure the error names the shader and carries the compiler's log.
    static Expected<Shader> compile(std::string_view name, unsigned stage, std::string_view source);

private:
    explicit Shader(unsigned id)
        : Handle(id)
    {}
};

class Program : public detail::Handle<detail::releaseProgram> {
public:
    /// Links the two stages; on failure the error names the program and carries the linker's log.
    /// `feedbackVaryings`, when given, are captured by transform feedback (GL_INTERLEAVED_ATTRIBS, in that order).
    static Expected<Program> link(std::string_view name, const Shader& vertex, const Shader& fragment,
                                  std::span<const char* const> feedbackVaryings = {});

    void use() const;
    /// -1 when the program has no active uniform of that name (then setting it is a no-op, as in GL).
    int uniformLocation(const char* name) const;

private:
    explicit Program(unsigned id)
        : Handle(id)
    {}
};

} // namespace simplicia::gl
