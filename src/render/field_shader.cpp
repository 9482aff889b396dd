#include "render/field_shader.h"

#include "core/field_cache.h"
#include "render/gl.h"
#include "render/gl_check.h"
#include "render/shader_library.h"

#include <array>

namespace simplicia::gl {

std::vector<float> packFieldPairs(const std::vector<SimplexPair>& pairs)
{
    std::vector<float> out;
    out.reserve(pairs.size() * 4 * kFieldTexelsPerPair);
    for (const SimplexPair& p : pairs) {
        // The very constants the CPU float path uses, so that both evaluate the same float formulas.
        const SourceFrame f = sourceFrame(p);
        const TargetFrame t = targetFrame(p);
        const float kernel = f.kernel == KernelKind::Exp ? 0.0f : f.kernel == KernelKind::Hermite ? 1.0f : 2.0f;
        const std::array<float, 4 * kFieldTexelsPerPair> texels = {
            static_cast<float>(f.s0x),
            static_cast<float>(f.s0y),
            static_cast<float>(static_cast<int>(f.kind)),
            kernel,
            f.dux,
            f.duy,
            f.dvx,
            f.dvy,
            f.e1x,
            f.e1y,
            f.e2x,
            f.e2y,
            f.invE1,
            f.invE2,
            f.invE3,
            f.invMu,
            f.oneMinusA,
            f.a,
            f.b,
            f.logConst,
            static_cast<float>(t.t0.x),
            static_cast<float>(t.t0.y),
            static_cast<float>(t.t1.x),
            static_cast<float>(t.t1.y),
            static_cast<float>(t.t2.x),
            static_cast<float>(t.t2.y),
            0.0f,
            0.0f,
        };
        out.insert(out.end(), texels.begin(), texels.end());
    }
    return out;
}

FieldPairBuffer::FieldPairBuffer()
    : m_buffer(GL_TEXTURE_BUFFER)
    , m_texture(GL_TEXTURE_BUFFER)
{}

void FieldPairBuffer::upload(const std::vector<SimplexPair>& pairs)
{
    m_data = packFieldPairs(pairs);
    m_pairCount = static_cast<int>(pairs.size());
    if (m_data.empty()) {
        m_data.assign(4, 0.0f); // a buffer texture needs a store even when the loop reads nothing
    }
    m_buffer.upload(m_data.data(), m_data.size() * sizeof(float), GL_STREAM_DRAW);
    m_texture.bind(1);
    SIMPLICIA_GL_CHECK(glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, m_buffer.id()));
}

void FieldPairBuffer::bind(unsigned unit) const
{
    m_texture.bind(unit);
}

Expected<std::vector<Vec2>> evaluateFieldOnGpu(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs)
{
    Expected<Shader> vertex = compileShader("grid_field.vert");
    if (!vertex) {
        return std::unexpected(vertex.error());
    }
    Expected<Shader> fragment = compileShader("grid.frag");
    if (!fragment) {
        return std::unexpected(fragment.error());
    }
    const char* const varyings[] = {"vMoved"};
    Expected<Program> program = Program::link("grid_field (transform feedback)", *vertex, *fragment, varyings);
    if (!program) {
        return std::unexpected(program.error());
    }
    std::vector<float> in(points.size() * 2);
    for (std::size_t i = 0; i < points.size(); ++i) {
        in[2 * i] = static_cast<float>(points[i].x);
        in[2 * i + 1] = static_cast<float>(points[i].y);
    }
    if (in.empty()) {
        return std::vector<Vec2>{};
    }
    // What this changes, put back at the end: the caller's objects must not be left pointing at ours (a deleted
    // program that is still current would be restored by name later, an error).
    GLint oldProgram = 0, oldVao = 0, oldArrayBuffer = 0, oldDrawFbo = 0, oldActive = 0;
    SIMPLICIA_GL_CHECK(glGetIntegerv(GL_CURRENT_PROGRAM, &oldProgram));
    SIMPLICIA_GL_CHECK(glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &oldVao));
    SIMPLICIA_GL_CHECK(glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &oldArrayBuffer));
    SIMPLICIA_GL_CHECK(glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &oldDrawFbo));
    SIMPLICIA_GL_CHECK(glGetIntegerv(GL_ACTIVE_TEXTURE, &oldActive));
    // A draw needs a complete framebuffer even with the rasteriser off, and a headless context has none.
    Texture colour(GL_TEXTURE_2D);
    colour.bind(0);
    SIMPLICIA_GL_CHECK(glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr));
    Framebuffer fbo;
    fbo.attachColor(colour);
    if (Expected<void> ok = fbo.checkComplete("transform feedback target"); !ok) {
        return std::unexpected(ok.error());
    }
    FieldPairBuffer pairBuffer;
    pairBuffer.upload(pairs);
    VertexArray vao;
    vao.bind();
    Buffer positions(GL_ARRAY_BUFFER);
    positions.upload(in.data(), in.size() * sizeof(float), GL_STATIC_DRAW);
    SIMPLICIA_GL_CHECK(glEnableVertexAttribArray(0));
    SIMPLICIA_GL_CHECK(glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr));
    SIMPLICIA_GL_CHECK(glDisableVertexAttribArray(1));
    Buffer captured(GL_TRANSFORM_FEEDBACK_BUFFER);
    captured.upload(nullptr, in.size() * sizeof(float), GL_STREAM_READ);
    SIMPLICIA_GL_CHECK(glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, captured.id()));

    program->use();
    SIMPLICIA_GL_CHECK(glUniform2f(program->uniformLocation("uCanvasSize"), 1.0f, 1.0f));
    SIMPLICIA_GL_CHECK(glUniform1i(program->uniformLocation("uPairs"), 1));
    SIMPLICIA_GL_CHECK(glUniform1i(program->uniformLocation("uPairCount"), pairBuffer.pairCount()));
    pairBuffer.bind(1);
    // Only the vertex stage is wanted: no fragments.
    SIMPLICIA_GL_CHECK(glEnable(GL_RASTERIZER_DISCARD));
    SIMPLICIA_GL_CHECK(glBeginTransformFeedback(GL_POINTS));
    SIMPLICIA_GL_CHECK(glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(points.size())));
    SIMPLICIA_GL_CHECK(glEndTransformFeedback());
    SIMPLICIA_GL_CHECK(glDisable(GL_RASTERIZER_DISCARD));
    std::vector<float> outFloats(in.size());
    SIMPLICIA_GL_CHECK(glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                                          static_cast<GLsizeiptr>(outFloats.size() * sizeof(float)), outFloats.data()));
    SIMPLICIA_GL_CHECK(glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0));
    SIMPLICIA_GL_CHECK(glUseProgram(static_cast<GLuint>(oldProgram)));
    SIMPLICIA_GL_CHECK(glBindVertexArray(static_cast<GLuint>(oldVao)));
    SIMPLICIA_GL_CHECK(glBindBuffer(GL_ARRAY_BUFFER, static_cast<GLuint>(oldArrayBuffer)));
    SIMPLICIA_GL_CHECK(glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(oldDrawFbo)));
    SIMPLICIA_GL_CHECK(glActiveTexture(static_cast<GLenum>(oldActive)));
    std::vector<Vec2> out(points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i] = Vec2(outFloats[2 * i], outFloats[2 * i + 1]);
    }
    return out;
}

} // namespace simplicia::gl
