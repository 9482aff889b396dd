#include "render/gl_renderer.h"
#include "render/gl_renderer_impl.h"

#include "core/forward_grid.h"
#include "core/raster.h"
#include "core/still.h"
#include "core/texture.h"
#include "core/translation_field.h"
#include "render/gl.h"
#include "render/field_shader.h"
#include "render/gl_check.h"
#include "render/gl_objects.h"
#include "render/headless_context.h"
#include "render/shader_library.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace simplicia {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Saves the GL state the passes change and puts it back on destruction (imgui_impl_opengl3's habit), so that
// draw() and readback() leave a caller's context (the editor's, with ImGui) as they found it.
class SavedState {
public:
    SavedState()
    {
        glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &m_drawFbo);
        glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &m_readFbo);
        glGetIntegerv(GL_VIEWPORT, m_viewport);
        glGetIntegerv(GL_CURRENT_PROGRAM, &m_program);
        glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &m_vao);
        glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &m_arrayBuffer);
        glGetIntegerv(GL_ACTIVE_TEXTURE, &m_activeTexture);
        glActiveTexture(GL_TEXTURE0);
        glGetIntegerv(GL_TEXTURE_BINDING_2D, &m_texture);
        glGetIntegerv(GL_BLEND_SRC_RGB, &m_blendSrcRgb);
        glGetIntegerv(GL_BLEND_DST_RGB, &m_blendDstRgb);
        glGetIntegerv(GL_BLEND_SRC_ALPHA, &m_blendSrcAlpha);
        glGetIntegerv(GL_BLEND_DST_ALPHA, &m_blendDstAlpha);
        glGetIntegerv(GL_BLEND_EQUATION_RGB, &m_blendEqRgb);
        glGetIntegerv(GL_BLEND_EQUATION_ALPHA, &m_blendEqAlpha);
        glGetFloatv(GL_COLOR_CLEAR_VALUE, m_clearColor);
        m_blend = glIsEnabled(GL_BLEND);
        m_cull = glIsEnabled(GL_CULL_FACE);
        m_depth = glIsEnabled(GL_DEPTH_TEST);
        m_stencil = glIsEnabled(GL_STENCIL_TEST);
        m_scissor = glIsEnabled(GL_SCISSOR_TEST);
        m_multisample = glIsEnabled(GL_MULTISAMPLE);
        m_srgb = glIsEnabled(GL_FRAMEBUFFER_SRGB);
    }
    SavedState(const SavedState&) = delete;
    SavedState& operator=(const SavedState&) = delete;
    ~SavedState()
    {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(m_drawFbo));
        glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(m_readFbo));
        glViewport(m_viewport[0], m_viewport[1], m_viewport[2], m_viewport[3]);
        glUseProgram(static_cast<GLuint>(m_program));
        glBindVertexArray(static_cast<GLuint>(m_vao));
        glBindBuffer(GL_ARRAY_BUFFER, static_cast<GLuint>(m_arrayBuffer));
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(m_texture));
        glActiveTexture(static_cast<GLenum>(m_activeTexture));
        glBlendFuncSeparate(static_cast<GLenum>(m_blendSrcRgb), static_cast<GLenum>(m_blendDstRgb),
                            static_cast<GLenum>(m_blendSrcAlpha), static_cast<GLenum>(m_blendDstAlpha));
        glBlendEquationSeparate(static_cast<GLenum>(m_blendEqRgb), static_cast<GLenum>(m_blendEqAlpha));
        glClearColor(m_clearColor[0], m_clearColor[1], m_clearColor[2], m_clearColor[3]);
        restore(GL_BLEND, m_blend);
        restore(GL_CULL_FACE, m_cull);
        restore(GL_DEPTH_TEST, m_depth);
        restore(GL_STENCIL_TEST, m_stencil);
        restore(GL_SCISSOR_TEST, m_scissor);
        restore(GL_MULTISAMPLE, m_multisample);
        restore(GL_FRAMEBUFFER_SRGB, m_srgb);
        SIMPLICIA_GL_CHECK();
    }

private:
    static void restore(GLenum cap, GLboolean on)
    {
        if (on == GL_TRUE) {
            glEnable(cap);
        } else {
            glDisable(cap);
        }
    }

    GLint m_drawFbo = 0, m_readFbo = 0, m_viewport[4] = {0, 0, 0, 0}, m_program = 0, m_vao = 0, m_arrayBuffer = 0;
    GLint m_activeTexture = GL_TEXTURE0, m_texture = 0;
    GLint m_blendSrcRgb = GL_ONE, m_blendDstRgb = GL_ZERO, m_blendSrcAlpha = GL_ONE, m_blendDstAlpha = GL_ZERO;
    GLint m_blendEqRgb = GL_FUNC_ADD, m_blendEqAlpha = GL_FUNC_ADD;
    GLfloat m_clearColor[4] = {0, 0, 0, 0};
    GLboolean m_blend = GL_FALSE, m_cull = GL_FALSE, m_depth = GL_FALSE, m_stencil = GL_FALSE, m_scissor = GL_FALSE;
    GLboolean m_multisample = GL_TRUE, m_srgb = GL_FALSE;
};

} // namespace

Expected<void> GlRenderer::Impl::init()
{
    GLint major = 0;
    GLint minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major < 3 || (major == 3 && minor < 3)) {
        return fail("OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
                    " is too old: the GL renderer needs 3.3 core");
    }
    if (description.empty()) {
        const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
        description = std::string(renderer != nullptr ? renderer : "?") + ", " + (version != nullptr ? version : "?");
    }
    {
        // grid_field.vert writes its moved positions by transform feedback (the varyings are fixed at link time).
        Expected<gl::Shader> vertex = gl::compileShader("grid_field.vert");
        Expected<gl::Shader> fragment = gl::compileShader("grid.frag");
        if (!vertex || !fragment) {
            return std::unexpected(!vertex ? vertex.error() : fragment.error());
        }
        const char* const varyings[] = {"vMoved"};
        Expected<gl::Program> built = gl::Program::link("grid_field", *vertex, *fragment, varyings);
        if (!built) {
            return std::unexpected(built.error());
        }
        gridFieldProgram.emplace(std::move(*built));
    }
    for (auto [program, name] : {std::pair{&gridProgram, "grid"}, std::pair{&accumulateProgram, "accumulate"},
                                 std::pair{&solidProgram, "solid"}}) {
        Expected<gl::Program> built = gl::buildProgram(name);
        if (!built) {
            return std::unexpected(built.error());
        }
        program->emplace(std::move(*built));
    }
    gridCanvasSize = gridProgram->uniformLocation("uCanvasSize");
    gridImage = gridProgram->uniformLocation("uImage");
    gridFilter = gridProgram->uniformLocation("uFilter");
    gridImageSize = gridProgram->uniformLocation("uImageSize");
    gridLevels = gridProgram->uniformLocation("uLevels");
    fieldCanvasSize = gridFieldProgram->uniformLocation("uCanvasSize");
    fieldPairs = gridFieldProgram->uniformLocation("uPairs");
    fieldPairCount = gridFieldProgram->uniformLocation("uPairCount");
    accumulateLayer = accumulateProgram->uniformLocation("uLayer");
    accumulateWeight = accumulateProgram->uniformLocation("uWeight");
    solidColor = solidProgram->uniformLocation("uColor");
    emptyVao.emplace();

    GLint colorSamples = 0;
    SIMPLICIA_GL_CHECK(glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTextureSize));
    SIMPLICIA_GL_CHECK(glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport));
    SIMPLICIA_GL_CHECK(glGetIntegerv(GL_MAX_SAMPLES, &maxSamples));
    SIMPLICIA_GL_CHECK(glGetIntegerv(GL_MAX_COLOR_TEXTURE_SAMPLES, &colorSamples));
    maxSamples = std::min(maxSamples, colorSamples);
    return {};
}

void GlRenderer::Impl::warpPass(const LayerMesh& mesh, const CachedTexture& texture, bool filtered, bool multisample,
                                Target& output, bool fieldShader)
{
    const bool msaa = multisample && layerMsaa.has_value();
    const Target& target = msaa ? *layerMsaa : output;
    target.fbo.bind();
    SIMPLICIA_GL_CHECK(glViewport(0, 0, width, height));
    SIMPLICIA_GL_CHECK(glDisable(GL_DEPTH_TEST));
    SIMPLICIA_GL_CHECK(glDisable(GL_STENCIL_TEST));
    SIMPLICIA_GL_CHECK(glDisable(GL_SCISSOR_TEST));
    SIMPLICIA_GL_CHECK(glDisable(GL_CULL_FACE)); // folded triangles face the other way and must still be drawn
    SIMPLICIA_GL_CHECK(glDisable(GL_BLEND));     // a later triangle overwrites an earlier one, as on the CPU
    SIMPLICIA_GL_CHECK(glDisable(GL_FRAMEBUFFER_SRGB));
    SIMPLICIA_GL_CHECK(glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE));
    if (msaa) {
        SIMPLICIA_GL_CHECK(glEnable(GL_MULTISAMPLE));
    } else {
        SIMPLICIA_GL_CHECK(glDisable(GL_MULTISAMPLE));
    }
    if (fieldShader) {
        // The field pass: rest positions -> moved positions, one shader invocation per vertex, no fragments. Before
        // the clear, which the rasteriser discard would discard too; a complete framebuffer is bound, as a draw needs.
        gridFieldProgram->use();
        SIMPLICIA_GL_CHECK(glUniform2f(fieldCanvasSize, canvasW, canvasH));
        SIMPLICIA_GL_CHECK(glUniform1i(fieldPairs, 1));
        SIMPLICIA_GL_CHECK(glUniform1i(fieldPairCount, mesh.pairs.pairCount()));
        mesh.pairs.bind(1);
        mesh.fieldVao.bind();
        SIMPLICIA_GL_CHECK(glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, mesh.positions.id()));
        SIMPLICIA_GL_CHECK(glEnable(GL_RASTERIZER_DISCARD));
        SIMPLICIA_GL_CHECK(glBeginTransformFeedback(GL_POINTS));
        SIMPLICIA_GL_CHECK(glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(mesh.vertexCount)));
        SIMPLICIA_GL_CHECK(glEndTransformFeedback());
        SIMPLICIA_GL_CHECK(glDisable(GL_RASTERIZER_DISCARD));
        SIMPLICIA_GL_CHECK(glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0));
    }
    SIMPLICIA_GL_CHECK(glClearColor(0.0f, 0.0f, 0.0f, 0.0f));
    SIMPLICIA_GL_CHECK(glClear(GL_COLOR_BUFFER_BIT));

    gridProgram->use();
    SIMPLICIA_GL_CHECK(glUniform2f(gridCanvasSize, canvasW, canvasH));
    SIMPLICIA_GL_CHECK(glUniform1i(gridImage, 0));
    SIMPLICIA_GL_CHECK(glUniform1i(gridFilter, filtered && texture.hasMipmaps ? 1 : 0));
    SIMPLICIA_GL_CHECK(
        glUniform2f(gridImageSize, static_cast<float>(texture.width), static_cast<float>(texture.height)));
    SIMPLICIA_GL_CHECK(glUniform1i(gridLevels, texture.levels));
    texture.texture.bind(0);
    mesh.vao.bind();
    SIMPLICIA_GL_CHECK(glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.indexCount), GL_UNSIGNED_INT, nullptr));

    if (msaa) {
        SIMPLICIA_GL_CHECK(glBindFramebuffer(GL_READ_FRAMEBUFFER, layerMsaa->fbo.id()));
        SIMPLICIA_GL_CHECK(glBindFramebuffer(GL_DRAW_FRAMEBUFFER, output.fbo.id()));
        SIMPLICIA_GL_CHECK(
            glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST));
    }
}

void GlRenderer::Impl::accumulatePass(float weight)
{
    canvas->fbo.bind();
    SIMPLICIA_GL_CHECK(glViewport(0, 0, width, height));
    SIMPLICIA_GL_CHECK(glDisable(GL_MULTISAMPLE));
    SIMPLICIA_GL_CHECK(glEnable(GL_BLEND));
    SIMPLICIA_GL_CHECK(glBlendEquation(GL_FUNC_ADD));
    SIMPLICIA_GL_CHECK(glBlendFunc(GL_ONE, GL_ONE));
    accumulateProgram->use();
    SIMPLICIA_GL_CHECK(glUniform1i(accumulateLayer, 0));
    SIMPLICIA_GL_CHECK(glUniform1f(accumulateWeight, weight));
    layer->texture.bind(0);
    emptyVao->bind();
    SIMPLICIA_GL_CHECK(glDrawArrays(GL_TRIANGLES, 0, 3));
}

void GlRenderer::Impl::backgroundPass(const glm::dvec4& background)
{
    canvas->fbo.bind();
    SIMPLICIA_GL_CHECK(glViewport(0, 0, width, height));
    SIMPLICIA_GL_CHECK(glEnable(GL_BLEND));
    SIMPLICIA_GL_CHECK(glBlendEquation(GL_FUNC_ADD));
    SIMPLICIA_GL_CHECK(glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ONE)); // layers over the background
    solidProgram->use();
    const double a = background.a;
    SIMPLICIA_GL_CHECK(glUniform4f(solidColor, static_cast<float>(background.r * a),
                                   static_cast<float>(background.g * a), static_cast<float>(background.b * a),
                                   static_cast<float>(a)));
    emptyVao->bind();
    SIMPLICIA_GL_CHECK(glDrawArrays(GL_TRIANGLES, 0, 3));
    SIMPLICIA_GL_CHECK(glDisable(GL_BLEND));
}

Expected<void> GlRenderer::Impl::drawFrame(const Project& project, const ProjectImages& images, double t,
                                           FrameStats* stats, bool oneOff)
{
    if (context && !context->makeCurrent()) {
        return fail("the headless OpenGL context cannot be made current");
    }
    timings = GlTimings{};
    canvasMipmapsFresh = false;
    const SavedState saved;
    // The flow mapping's scaling and squaring runs on the CPU, after the cached velocity.
    const FieldEval fieldEval = project.defaults.mapping == Mapping::Flow ? FieldEval::Cpu : frameFieldEval();
    const Canvas& canvasSpec = images.canvas;
    // The preview lattice: the same project on a coarser uniform grid (GlOptions::previewSpacing), drawn at a
    // fraction of the canvas size.
    const bool preview = options.previewSpacing > 0.0 && project.defaults.mapping != Mapping::Inverse;
    const double scale = preview ? std::clamp(options.previewScale, 1.0 / 16.0, 1.0) : 1.0;
    const int fbW = std::max(1, static_cast<int>(std::ceil(canvasSpec.width * scale)));
    const int fbH = std::max(1, static_cast<int>(std::ceil(canvasSpec.height * scale)));
    if (Expected<void> ok = ensureTargets(fbW, fbH); !ok) {
        return ok;
    }
    canvasW = static_cast<float>(canvasSpec.width);
    canvasH = static_cast<float>(canvasSpec.height);
    canvas->fbo.bind();
    SIMPLICIA_GL_CHECK(glViewport(0, 0, width, height));
    SIMPLICIA_GL_CHECK(glClearColor(0.0f, 0.0f, 0.0f, 0.0f));
    SIMPLICIA_GL_CHECK(glClear(GL_COLOR_BUFFER_BIT));

    FrameStats total;
    WarpCache& cache = preview ? previewCache : warpCache;
    if (preview) {
        previewCache.setMinSpacing(options.previewSpacing);
    }
    const std::vector<ImageLayer> layers = frameLayers(project, t);
    // One layer at full weight is the canvas itself: skip the layer target and the accumulate pass.
    const bool direct = layers.size() == 1 && layers.front().weight == 1.0;
    Target& output = direct ? *canvas : *layer;
    if (meshes.size() < layers.size()) {
        meshes.resize(layers.size());
    }
    for (std::size_t li = 0; li < layers.size(); ++li) {
        const ImageLayer& frameLayer = layers[li];
        const auto imageIndex = static_cast<std::size_t>(frameLayer.imageIndex);
        if (imageIndex >= images.images.size() || imageIndex >= project.images.size()) {
            return fail("layer " + std::to_string(li) + " names image " + std::to_string(imageIndex) +
                        ", which was not loaded");
        }
        const Image& image = images.images[imageIndex];
        const Placement placement = project.images[imageIndex].placement.value_or(Placement{});
        LayerMesh& mesh = meshes[li];
        if (project.defaults.mapping == Mapping::Inverse) {
            drawInverseLayer(project, frameLayer, image, placement, mesh, output, direct);
            continue;
        }
        if (Expected<void> ok = drawForwardLayer(project, images, frameLayer, image, cache, fieldEval,
                                                 oneOff && !preview, mesh, output, direct, total);
            !ok) {
            return ok;
        }
    }
    const Clock::time_point start = Clock::now();
    backgroundPass(canvasSpec.background);
    SIMPLICIA_GL_CHECK(glFinish());
    timings.draw += msSince(start);
    if (stats != nullptr) {
        *stats = total;
    }
    recordFrameTime(fieldEval);
    return {};
}

void GlRenderer::Impl::drawInverseLayer(const Project& project, const ImageLayer& frameLayer, const Image& image,
                                        const Placement& placement, LayerMesh& mesh, Target& output, bool direct)
{
    // FBIM has no grid: warp on the CPU (core), then draw the layer 1:1 through the grid pass.
    Clock::time_point start = Clock::now();
    Image warped(width, height, glm::vec4(0.0f));
    inverseWarp(TranslationField::inverseOf(frameLayer.pairs), image, placement, project.defaults.border, warped);
    ForwardGrid quad;
    quad.cols = 1;
    quad.rows = 1;
    quad.uv = {Vec2(0, 0), Vec2(width, 0), Vec2(0, height), Vec2(width, height)};
    quad.rest = quad.uv;
    quad.moved = quad.uv;
    quad.indices = {0, 1, 3, 0, 3, 2};
    timings.grid += msSince(start);
    start = Clock::now();
    uploadCpuLayer(warped);
    uploadMesh(mesh, quad, quad.moved, width, height);
    timings.upload += msSince(start);
    start = Clock::now();
    warpPass(mesh, *cpuLayer, false, false, output); // texel for pixel: one tap at the texel centre
    if (!direct) {
        accumulatePass(static_cast<float>(frameLayer.weight));
    }
    timings.draw += msSince(start);
}

Expected<void> GlRenderer::Impl::drawForwardLayer(const Project& project, const ProjectImages& images,
                                                  const ImageLayer& frameLayer, const Image& image, WarpCache& cache,
                                                  FieldEval fieldEval, bool oneOff, LayerMesh& mesh, Target& output,
                                                  bool direct, FrameStats& total)
{
    Clock::time_point start = Clock::now();
    if (warpCache.clipWide() != options.clipGrid) {
        warpCache = WarpCache(GridKind::Adaptive, 0.25, options.clipGrid);
    }
    const bool shader = fieldEval == FieldEval::Shader;
    const ForwardGrid* grid = nullptr;
    std::span<const Vec2> positions;
    StillGrid still;
    if (oneOff && project.defaults.mapping == Mapping::Forward) {
        // A one-off still draws on its own cheaper grid, as renderFrameCpu without a cache does (core/still.h).
        still = buildStillGrid(project, images, frameLayer);
        grid = &still.grid;
        positions = shader ? std::span<const Vec2>(still.placed) : std::span<const Vec2>(grid->moved);
        if (!shader) {
            total.folded += countFoldedTriangles(*grid);
        }
    } else if (shader) {
        // The same lattice; the field is the vertex shader's. Folds are not counted (no moved positions here).
        const WarpCache::Lattice lattice = cache.lattice(project, images, frameLayer);
        grid = lattice.grid;
        positions = lattice.placed;
    } else {
        grid = &cache.grid(project, images, frameLayer);
        positions = grid->moved;
        total.folded += countFoldedTriangles(*grid);
    }
    total.triangles += static_cast<std::int64_t>(grid->triangleCount());
    timings.grid += msSince(start);

    start = Clock::now();
    const auto index = static_cast<std::size_t>(frameLayer.imageIndex);
    Expected<const CachedTexture*> texture =
        imageTexture(frameLayer.imageIndex, image, index < images.frames.size() ? images.frames[index] : -1);
    if (!texture) {
        return std::unexpected(texture.error());
    }
    uploadMesh(mesh, *grid, positions, image.width, image.height, shader ? grid->generation : 0);
    if (shader) {
        mesh.pairs.upload(frameLayer.pairs);
    }
    timings.upload += msSince(start);

    start = Clock::now();
    warpPass(mesh, **texture, options.mipmaps, true, output, shader);
    if (!direct) {
        accumulatePass(static_cast<float>(frameLayer.weight));
    }
    timings.draw += msSince(start);
    return {};
}

// The first frame of each mode warms it up (lattice and cache builds, texture uploads, shader JIT); the second is
// the one compared.
void GlRenderer::Impl::recordFrameTime(FieldEval fieldEval)
{
    fieldUsed = fieldEval;
    if (options.fieldEval == FieldEval::Auto && autoFrames < 4) {
        const double ms = timings.grid + timings.upload + timings.draw;
        if (autoFrames == 1) {
            autoCpuMs = ms;
        } else if (autoFrames == 3) {
            autoShaderMs = ms;
        }
        ++autoFrames;
    }
}

FieldEval GlRenderer::Impl::frameFieldEval() const
{
    if (options.fieldEval != FieldEval::Auto) {
        return options.fieldEval;
    }
    if (autoFrames < 4) {
        return autoFrames < 2 ? FieldEval::Cpu : FieldEval::Shader;
    }
    return autoShaderMs < autoCpuMs ? FieldEval::Shader : FieldEval::Cpu;
}

Image GlRenderer::Impl::readCanvas()
{
    const Clock::time_point start = Clock::now();
    if (!canvas) {
        return Image();
    }
    if (context) {
        context->makeCurrent();
    }
    const SavedState saved;
    Image out;
    out.width = width;
    out.height = height;
    out.rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    SIMPLICIA_GL_CHECK(glBindFramebuffer(GL_READ_FRAMEBUFFER, canvas->fbo.id()));
    SIMPLICIA_GL_CHECK(glReadBuffer(GL_COLOR_ATTACHMENT0));
    SIMPLICIA_GL_CHECK(glPixelStorei(GL_PACK_ALIGNMENT, 4));
    SIMPLICIA_GL_CHECK(glPixelStorei(GL_PACK_ROW_LENGTH, 0));
    SIMPLICIA_GL_CHECK(glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, out.rgba.data()));
    // The one flip: GL's row 0 is the canvas's bottom row (the projection put canvas y = 0 at the top).
    const std::size_t row = static_cast<std::size_t>(width) * 4;
    for (int y = 0; y < height / 2; ++y) {
        float* a = out.rgba.data() + static_cast<std::size_t>(y) * row;
        float* b = out.rgba.data() + static_cast<std::size_t>(height - 1 - y) * row;
        std::swap_ranges(a, a + row, b);
    }
    timings.readback = msSince(start);
    return out;
}

bool isSoftwareOpenGl(std::string_view renderer)
{
    std::string lower(renderer);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (const char* name : {"llvmpipe", "softpipe", "swrast"}) {
        if (lower.find(name) != std::string::npos) {
            return true;
        }
    }
    return false;
}

GlRenderer::GlRenderer(std::unique_ptr<Impl> impl)
    : m_impl(std::move(impl))
{}

GlRenderer::~GlRenderer() = default;

Expected<std::unique_ptr<GlRenderer>> GlRenderer::createHeadless(const GlOptions& options)
{
    Expected<HeadlessContext> context = HeadlessContext::create();
    if (!context) {
        return std::unexpected(context.error());
    }
    auto impl = std::make_unique<Impl>();
    impl->description = context->description();
    impl->context.emplace(std::move(*context));
    impl->options = options;
    if (Expected<void> ok = impl->init(); !ok) {
        return std::unexpected(ok.error());
    }
    return std::unique_ptr<GlRenderer>(new GlRenderer(std::move(impl)));
}

Expected<std::unique_ptr<GlRenderer>> GlRenderer::createInCurrentContext(const GlOptions& options)
{
    if (glGetString(GL_VERSION) == nullptr) {
        return fail("no OpenGL context is current");
    }
    auto impl = std::make_unique<Impl>();
    impl->options = options;
    if (Expected<void> ok = impl->init(); !ok) {
        return std::unexpected(ok.error());
    }
    return std::unique_ptr<GlRenderer>(new GlRenderer(std::move(impl)));
}

Expected<Image> GlRenderer::render(const Project& project, const ProjectImages& images, double t, FrameStats* stats)
{
    if (Expected<void> ok = m_impl->drawFrame(project, images, t, stats, !m_impl->options.clipGrid); !ok) {
        return std::unexpected(ok.error());
    }
    return m_impl->readCanvas();
}

Expected<void> GlRenderer::draw(const Project& project, const ProjectImages& images, double t, FrameStats* stats)
{
    return m_impl->drawFrame(project, images, t, stats, false);
}

Image GlRenderer::readback()
{
    return m_impl->readCanvas();
}

unsigned GlRenderer::canvasTexture() const
{
    return m_impl->canvas ? m_impl->canvas->texture.id() : 0u;
}

void GlRenderer::prepareDisplay(double zoom)
{
    if (!m_impl->canvas) {
        return;
    }
    // Screen pixels per texel: the canvas texture is smaller than the canvas for a preview (previewScale).
    const double scale = zoom * m_impl->canvasW / m_impl->width;
    const SavedState saved;
    m_impl->canvas->texture.bind(0);
    const bool mipmapped = scale < 0.5;
    SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, mipmapped ? 1000 : 0));
    if (mipmapped && !m_impl->canvasMipmapsFresh) {
        SIMPLICIA_GL_CHECK(glGenerateMipmap(GL_TEXTURE_2D));
        m_impl->canvasMipmapsFresh = true;
    }
    SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                                       mipmapped     ? GL_LINEAR_MIPMAP_LINEAR
                                       : scale < 1.0 ? GL_LINEAR
                                                     : GL_NEAREST));
    SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, scale < 1.0 ? GL_LINEAR : GL_NEAREST));
}

const GlOptions& GlRenderer::options() const
{
    return m_impl->options;
}

void GlRenderer::setOptions(const GlOptions& options)
{
    if (options.fieldEval != m_impl->options.fieldEval) {
        m_impl->autoFrames = 0; // Auto measures afresh
    }
    m_impl->options = options;
}

const GlTimings& GlRenderer::lastTimings() const
{
    return m_impl->timings;
}

int GlRenderer::effectiveSamples() const
{
    return Impl::samplesFor(m_impl->options, m_impl->maxSamples);
}

FieldEval GlRenderer::fieldEvalUsed() const
{
    return m_impl->fieldUsed;
}

void GlRenderer::releaseTextures()
{
    if (m_impl->context) {
        m_impl->context->makeCurrent();
    }
    m_impl->textures.clear();
}

const std::string& GlRenderer::description() const
{
    return m_impl->description;
}

} // namespace simplicia
