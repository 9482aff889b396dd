#pragma once
// The field on the GPU (GlOptions::FieldEval::Shader): the pairs packed for shaders/grid_field.vert, and an
// evaluator that runs that shader over points with transform feedback, so tests can hold it against the CPU field.
// This header does not include GL.
#include "core/expected.h"
#include "core/translation_field.h"
#include "render/gl_objects.h"

#include <span>
#include <vector>

namespace simplicia::gl {

/// RGBA texels per pair in grid_field.vert's pair buffer (the shader documents the layout).
inline constexpr int kFieldTexelsPerPair = 7;

/// The pairs as grid_field.vert reads them: 4 * kFieldTexelsPerPair floats per pair, the float fast path's own
/// constants (core's sourceFrame: caps for extreme kernels included) and the target frames (core's targetFrame).
std::vector<float> packFieldPairs(const std::vector<SimplexPair>& pairs);

/// One field's pairs as a buffer texture (GL_TEXTURE_BUFFER, GL_RGBA32F) for grid_field.vert's uPairs.
class FieldPairBuffer {
public:
    FieldPairBuffer();
    /// Repacks and uploads the pairs (a few hundred bytes per pair; done every frame, targets move).
    void upload(const std::vector<SimplexPair>& pairs);
    /// Makes `unit` active and binds the buffer texture there.
    void bind(unsigned unit) const;
    int pairCount() const { return m_pairCount; }

private:
    Buffer m_buffer;
    Texture m_texture;
    std::vector<float> m_data;
    int m_pairCount = 0;
};

/// x'(points[i]) as grid_field.vert computes it: the points (rounded to float, as vertex attributes are) drawn as
/// GL_POINTS with the rasteriser off and the shader's vMoved captured by transform feedback. Needs a current
/// context; puts back the program, vertex array, array buffer, framebuffer and active unit it changes (texture
/// bindings of units 0 and 1 are not kept).
Expected<std::vector<Vec2>> evaluateFieldOnGpu(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs);

} // namespace simplicia::gl
