#pragma once
// The OpenGL twin of renderFrameCpu (core/frame.h): the forward-mapped texture grid of ARCHITECTURE.md §1 drawn by
// the GPU, the images' layers blended with their weights (premultiplied alpha) and composited over the canvas
// background. OpenGL 3.3 core. This header does not include GL.
//
// Passes per frame, each setting all the state it relies on:
//   1. warp, per image layer: buildForwardGrid (core) -> positions (canvas px) and uv (image px / image size) in
//      vertex buffers, the rest-order index buffer (FieldEval::Shader: the rest positions, moved by grid_field.vert
//      in a transform feedback pass over the vertices first); triangles drawn in index order with depth test and
//      blending off, so in a fold the later triangle in rest order wins, as on the CPU. Into the layer framebuffer
//      (multisampled and resolved when msaaSamples > 1), cleared to transparent.
//   2. accumulate: canvas += weight * layer (additive blending).
//   3. background: canvas = canvas + (1 - canvas.a) * background (premultiplied "over").
//   4. readback (render() only): glReadPixels, flipped once to rows top-down.
// Formats: image textures GL_RGBA32F (core's premultiplied floats as they are), GL_LINEAR (+ trilinear mipmaps
// when on), GL_CLAMP_TO_EDGE; layer and canvas targets GlOptions::format (RGBA8 by default, RGBA32F for float
// output). A frame of one layer at weight 1 is drawn straight into the canvas. Projection: canvas y down maps to NDC y up,
// so the framebuffer holds the picture the GL way up (row 0 at the bottom; flip v to show it with ImGui::Image).
// Mapping::Inverse layers are warped on the CPU (core's inverseWarp) and only blended here.
#include "core/expected.h"
#include "core/frame.h"
#include "core/image.h"
#include "core/project.h"

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace simplicia {

/// Format of the layer and canvas framebuffers (the image textures are always GL_RGBA32F).
enum class FramebufferFormat {
    Rgba8,   ///< 8 bits per channel: about twice as fast on llvmpipe; enough for 8-bit PNG/JPEG and video
    Rgba16F, ///< half floats
    Rgba32F, ///< floats: the CPU twin's precision; for EXR and 16-bit TIFF output
};

/// Where the warp pass evaluates the field at the grid vertices.
enum class FieldEval {
    Cpu,    ///< core's WarpCache (source-only field cache, a weighted sum per vertex per frame): the default
    Shader, ///< shaders/grid_field.vert, per vertex per frame; the CPU builds only the lattice. Fold counts are
            ///< not available (FrameStats::folded stays 0): they need the moved positions on the CPU
    Auto,   ///< times Cpu and Shader on the first frames (2 each, the second of each counted) and keeps the faster
};

struct GlOptions {
    bool mipmaps = true; ///< trilinear minification (extreme exaggeration squeezes regions, which would alias)
    int msaaSamples = 4; ///< multisampling of the warp pass; 0 or 1 is off. Clamped to what the driver has.
    FramebufferFormat format = FramebufferFormat::Rgba8;
    bool clipGrid = false; ///< build each image's adaptive grid for the whole clip (WarpCache clipWide), for exports
    /// Cpu by default: with the sources fixed (playing, dragging a target) the cached CPU field is a weighted sum
    /// per vertex where the shader pays the full kernel per vertex per pair every frame, and with the sources
    /// changing the CPU lattice build dominates both (bench/README.md, "Field in the vertex shader", on llvmpipe).
    /// A real GPU may well reverse this: Auto measures on the machine at hand.
    FieldEval fieldEval = FieldEval::Cpu;
    /// > 0: draw on a uniform lattice of this spacing (px of the image, at least the project's) with its own field
    /// cache instead of the project's grid: the editor's preview while a handle is dragged (fewer triangles:
    /// llvmpipe's triangle setup is the limit). A uniform lattice does not depend on the sources, so a source drag
    /// updates only the dragged feature's cache columns (FieldCache::updateSources); the project's own grid and
    /// cache stay as they were until the next full frame, which rebuilds the adaptive lattice if sources changed.
    double previewSpacing = 0.0;
    /// With previewSpacing: the framebuffers at this fraction of the canvas size (clamped to [1/16, 1]), e.g. the
    /// editor's zoom when it shows the canvas smaller than 1:1; canvasTexture() is then that small. Pixels are
    /// llvmpipe's other cost (a 1024^2 warp pass samples a million texels).
    double previewScale = 1.0;
};

/// Wall-clock milliseconds of the last render() or draw(), on the calling thread.
struct GlTimings {
    double grid = 0.0;     ///< CPU: lattice and field at every vertex (Cpu) or lattice only (Shader), and folds
    double upload = 0.0;   ///< vertex/index buffers, and image textures on first use (cached afterwards)
    double draw = 0.0;     ///< warp (and Shader's field pass), accumulate, background, waited for (glFinish)
    double readback = 0.0; ///< glReadPixels and the row flip (render() only)
};

/// True when a GL_RENDERER (or a description() that contains it) names one of Mesa's software rasterisers:
/// llvmpipe, softpipe or swrast. They run on the CPU's own cores, where the CPU twin draws faster.
bool isSoftwareOpenGl(std::string_view renderer);

class GlRenderer {
public:
    /// A renderer with its own headless EGL context (HeadlessContext). Fails with the context's message.
    static Expected<std::unique_ptr<GlRenderer>> createHeadless(const GlOptions& options = {});
    /// A renderer in the context current on this thread (e.g. a WindowContext); it must stay alive, and be
    /// current whenever the renderer is used or destroyed.
    static Expected<std::unique_ptr<GlRenderer>> createInCurrentContext(const GlOptions& options = {});

    GlRenderer(const GlRenderer&) = delete;
    GlRenderer& operator=(const GlRenderer&) = delete;
    ~GlRenderer();

    /// One frame at time t: premultiplied RGBA, canvas size (images.canvas), rows top-down, composited over the
    /// background -- the same picture as renderFrameCpu (PSNR >= 40 dB with mipmaps and MSAA off). Fails only
    /// when the GL cannot hold the canvas or an image (larger than GL_MAX_TEXTURE_SIZE) or an FBO is incomplete.
    Expected<Image> render(const Project& project, const ProjectImages& images, double t, FrameStats* stats = nullptr);

    /// Passes 1-3 only: the frame stays in canvasTexture() (for the editor). Like render() and readback(), it
    /// puts back the GL state it changes (framebuffer bindings, viewport, program, vertex array, blending, ...).
    Expected<void> draw(const Project& project, const ProjectImages& images, double t, FrameStats* stats = nullptr);
    /// Pass 4 for the last draw(): premultiplied RGBA, rows top-down.
    Image readback();

    /// GL name of the canvas texture (GL_TEXTURE_2D, GL_RGBA32F, premultiplied, row 0 at the bottom); 0 before
    /// the first draw.
    unsigned canvasTexture() const;
    /// How canvasTexture() is filtered where the canvas is shown at `zoom` screen pixels per canvas pixel (the
    /// editor's zoom; a preview's smaller texture is accounted for): at 1 texel per screen pixel and up nearest
    /// (the pixels as they are), linear below, and below 1/2 a trilinear mipmap chain made from the last draw
    /// (once per draw), so a zoomed-out picture does not alias. The frame itself is untouched: the passes and
    /// readback() read level 0. Puts back the GL state it changes.
    void prepareDisplay(double zoom);

    const GlOptions& options() const;
    void setOptions(const GlOptions& options);
    const GlTimings& lastTimings() const;
    /// Multisampling actually used (after clamping to the driver's limit); 0 when off.
    int effectiveSamples() const;
    /// The field evaluation the last frame used (Cpu or Shader; with FieldEval::Auto, what it has measured so far).
    FieldEval fieldEvalUsed() const;

    /// Image textures are cached across frames, keyed by the image's storage, size, a content fingerprint and the
    /// footage frame it holds (ProjectImages::frames, so a video image brought to another frame is uploaded again).
    /// Call this after changing a still image's pixels in place.
    void releaseTextures();

    /// GL_RENDERER and GL_VERSION (and the EGL platform, for a headless renderer).
    const std::string& description() const;

private:
    struct Impl;
    explicit GlRenderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

} // namespace simplicia
