#pragma once
// Internal to simplicia_gl: the state behind a GlRenderer, shared by gl_renderer.cpp (a frame's passes and their
// timing) and gl_renderer_resources.cpp (the framebuffers, image textures and layer meshes the passes draw with).
#include "core/forward_grid.h"
#include "render/field_shader.h"
#include "render/gl.h"
#include "render/gl_objects.h"
#include "render/gl_renderer.h"
#include "render/headless_context.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace simplicia {

struct GlRenderer::Impl {
    // Identifies an image's pixels cheaply: its storage, its size, a hash of at most ~256k of its floats, and the
    // footage frame it holds (ProjectImages::frames; -1 for a still): a video image's pixels change in place from
    // frame to frame, where a sampled hash could miss a change confined to a few pixels.
    struct ImageKey {
        const float* data = nullptr;
        int width = 0;
        int height = 0;
        std::uint64_t fingerprint = 0;
        std::int64_t frame = -1;

        bool operator==(const ImageKey&) const = default;
    };

    struct CachedTexture {
        ImageKey key;
        gl::Texture texture{GL_TEXTURE_2D};
        bool hasMipmaps = false;
        int width = 0; ///< level 0
        int height = 0;
        int levels = 1; ///< mip levels uploaded (core's MipTexture levels when hasMipmaps)
    };

    // Vertex and index buffers of one layer, kept across frames: uv and indices change only with the rest lattice.
    struct LayerMesh {
        gl::VertexArray vao;
        gl::Buffer positions{GL_ARRAY_BUFFER};
        gl::Buffer uvs{GL_ARRAY_BUFFER};
        gl::Buffer indices{GL_ELEMENT_ARRAY_BUFFER};
        // FieldEval::Shader: grid_field.vert moves the rest positions (on the canvas; they change only with the
        // lattice) into `positions` by transform feedback, once per vertex, and the grid pass draws those. Drawing
        // through grid_field.vert directly would shade a vertex for each triangle that uses it (llvmpipe's vertex
        // cache is small): about 3 times the field evaluations.
        gl::VertexArray fieldVao;
        gl::Buffer restPositions{GL_ARRAY_BUFFER};
        gl::FieldPairBuffer pairs;        // this frame's pairs for grid_field.vert
        std::uint64_t restGeneration = 0; // the lattice generation `restPositions` holds, 0 for none
        std::size_t vertexCount = 0;
        std::vector<float> uvData;    // what `uvs` holds
        std::uint64_t generation = 0; // of the ForwardGrid lattice whose indices are uploaded
        std::size_t indexCount = 0;
    };

    // A colour target of the canvas's size: a texture (or multisampled texture) and its framebuffer.
    struct Target {
        gl::Texture texture;
        gl::Framebuffer fbo;
    };

    std::optional<HeadlessContext> context; // first: destroyed after every GL object below
    std::string description;
    GlOptions options;
    GlTimings timings;

    std::optional<gl::Program> gridProgram;
    std::optional<gl::Program> gridFieldProgram;
    std::optional<gl::Program> accumulateProgram;
    std::optional<gl::Program> solidProgram;
    int gridCanvasSize = -1;
    int gridImage = -1;
    int gridFilter = -1;
    int gridImageSize = -1;
    int gridLevels = -1;
    int fieldCanvasSize = -1;
    int fieldPairs = -1;
    int fieldPairCount = -1;
    // FieldEval::Auto: frames timed so far and the counted (second) frame time of each mode.
    int autoFrames = 0;
    double autoCpuMs = 0.0;
    double autoShaderMs = 0.0;
    FieldEval fieldUsed = FieldEval::Cpu;
    int accumulateLayer = -1;
    int accumulateWeight = -1;
    int solidColor = -1;
    std::optional<gl::VertexArray> emptyVao; // core profile needs a bound VAO for the full-screen triangle

    int maxTextureSize = 0;
    int maxViewport[2] = {0, 0};
    int maxSamples = 0;

    int width = 0; // framebuffer size: the canvas's, or smaller for a preview (GlOptions::previewScale)
    int height = 0;
    float canvasW = 0.0f; // the canvas size the grid's positions are in
    float canvasH = 0.0f;
    int samples = 0; // of the multisampled layer target, 0 when there is none
    FramebufferFormat format = FramebufferFormat::Rgba8;
    std::optional<Target> layerMsaa;
    std::optional<Target> layer;
    std::optional<Target> canvas;
    bool canvasMipmapsFresh = false;       // prepareDisplay: the canvas's mipmaps are of the last draw
    std::optional<CachedTexture> cpuLayer; // Mapping::Inverse: the CPU-warped layer, drawn through the grid pass

    std::vector<std::optional<CachedTexture>> textures; // by image index
    std::vector<LayerMesh> meshes;                      // by layer slot in the frame
    WarpCache warpCache;                                // grids and source-only field caches across frames
    WarpCache previewCache{GridKind::Uniform};          // GlOptions::previewSpacing's lattices and caches
    std::vector<float> positionData;
    std::vector<float> uvScratch;

    ~Impl()
    {
        if (context) {
            context->makeCurrent();
        }
    }

    Expected<void> init();
    /// The framebuffers for a w x h canvas, made again when the size, the samples or the format changed.
    Expected<void> ensureTargets(int w, int h);
    /// Image `index` as a texture, uploaded again only when its pixels or its footage frame (`frame`, -1 for a still)
    /// changed; with options.mipmaps, core's MipTexture levels are uploaded below it (grid.frag filters them).
    Expected<const CachedTexture*> imageTexture(int index, const Image& image, std::int64_t frame);
    /// positions: the moved ones (Cpu), or the rest ones on the canvas with `restGeneration` their lattice's
    /// generation (Shader; uploaded only when the lattice changed).
    void uploadMesh(LayerMesh& mesh, const ForwardGrid& grid, std::span<const Vec2> positions, int imageW, int imageH,
                    std::uint64_t restGeneration = 0);
    /// Mapping::Inverse: the CPU-warped layer (width x height) into cpuLayer, sampled 1:1.
    void uploadCpuLayer(const Image& warped);
    /// Draws the mesh into `output` (cleared to transparent first), through the multisampled target if asked;
    /// with fieldShader, through grid_field.vert and the mesh's pairs.
    /// filtered: the footprint filter over the texture's uploaded levels (grid.frag), else one bilinear tap.
    void warpPass(const LayerMesh& mesh, const CachedTexture& texture, bool filtered, bool multisample, Target& output,
                  bool fieldShader = false);
    /// The mode this frame uses (FieldEval::Auto: Cpu, Cpu, Shader, Shader, then the faster).
    FieldEval frameFieldEval() const;
    void accumulatePass(float weight);
    void backgroundPass(const glm::dvec4& background);
    /// oneOff: a frame for output that no later frame follows (render() without clipGrid): forward-mapped layers
    /// are drawn on the one-off still's grid (core/still.h), as renderFrameCpu without a cache does.
    Expected<void> drawFrame(const Project& project, const ProjectImages& images, double t, FrameStats* stats,
                             bool oneOff);
    /// One layer of a forward mapping: its lattice from `cache` (moved on the CPU, or by grid_field.vert when
    /// fieldEval is Shader), or with oneOff the one-off still's grid, drawn into `output`, then weighted into the
    /// canvas unless `direct`. Counts into `total`.
    Expected<void> drawForwardLayer(const Project& project, const ProjectImages& images, const ImageLayer& frameLayer,
                                    const Image& image, WarpCache& cache, FieldEval fieldEval, bool oneOff,
                                    LayerMesh& mesh, Target& output, bool direct, FrameStats& total);
    /// One layer of Mapping::Inverse: warped on the CPU, drawn as one quad into `output`, weighted unless `direct`.
    void drawInverseLayer(const Project& project, const ImageLayer& frameLayer, const Image& image,
                          const Placement& placement, LayerMesh& mesh, Target& output, bool direct);
    /// FieldEval::Auto's bookkeeping for the frame just drawn with `fieldEval`.
    void recordFrameTime(FieldEval fieldEval);
    Image readCanvas();

    static ImageKey keyOf(const Image& image, std::int64_t frame);
    /// Multisampling asked for, clamped to the driver's limit; fewer than 2 samples is none.
    static int samplesFor(const GlOptions& wanted, int driverMax);
};

} // namespace simplicia
