#pragma once
// One frame of a project: evaluate tracks at t, warp each image to the shared targets, blend (ARCHITECTURE.md §4).
#include "core/expected.h"
#include "core/field_cache.h"
#include "core/forward_grid.h"
#include "core/image.h"
#include "core/project.h"
#include "core/translation_field.h"

#include <span>
#include <vector>

namespace simplicia {

/// The decoded images of a project, in project order, and the canvas they are drawn on.
struct ProjectImages {
    std::vector<Image> images;
    Canvas canvas;
};

/// Decodes every image (checking each against kMaxPixels first) and resolves the canvas.
Expected<ProjectImages> loadProjectImages(const Project& project);
/// The canvas without decoding pixels (reads image headers only when the project has no `canvas`).
Expected<Canvas> resolveCanvas(const Project& project);

/// What one image contributes to a frame: its pairs in canvas space and its blend weight.
struct ImageLayer {
    int imageIndex = 0;
    double weight = 0.0;           ///< normalised blend weight at t, > 0
    std::vector<SimplexPair> pairs; ///< sources carried onto the canvas by the placement, targets at t
};

/// Tracks at t -> the layers with non-zero weight (ARCHITECTURE.md §2).
std::vector<ImageLayer> frameLayers(const Project& project, double t);

/// Image `imageIndex`'s pairs at t (sources on the canvas, targets at t), whatever its blend weight.
std::vector<SimplexPair> imagePairs(const Project& project, std::size_t imageIndex, double t);

/// The features that drop out of the flow mapping at t because their map has no real logarithm (a mirrored
/// triangle, det <= 0), by id, once each, in project order. Empty unless the project's mapping is flow.
std::vector<std::string> flowDroppedFeatures(const Project& project, double t);

/// Times a clip-wide grid is built from: every key time of the project and up to 4 evenly spaced frame times.
std::vector<double> clipSampleTimes(const Project& project);

/// The normalised blend weights of all images at t (project-format.md `blend`).
std::vector<double> blendWeights(const Project& project, double t);

struct FrameStats {
    std::int64_t triangles = 0;
    std::int64_t folded = 0;
};

/// Per-image grids and source-only field caches kept across frames (ARCHITECTURE.md §4). An image's lattice and
/// cache are rebuilt only when its sources, kernels, placement, grid spacing, border, or the image or canvas size
/// change, or when the moved margin stops covering the canvas; otherwise a frame costs one weighted sum per
/// vertex. Every frame is evaluated through the cache, so a frame's pixels never depend on which frames came
/// before it. Not thread-safe: one cache per renderer.
class WarpCache {
public:
    /// grid: Adaptive builds an error-bounded lattice per image (makeAdaptiveLattice) from the field of the frame
    /// that asks for it, or, with clipWide, from the fields at every key time and 4 evenly spaced frame times, so
    /// that one lattice serves a whole clip; Uniform uses the regular lattice.
    explicit WarpCache(GridKind grid = GridKind::Adaptive, double tolerance = 0.25, bool clipWide = false)
        : m_kind(grid)
        , m_tolerance(tolerance)
        , m_clipWide(clipWide)
    {
    }
    bool clipWide() const { return m_clipWide; }

    /// The grid of `layer`, moved to the layer's targets. Forward mapping only.
    const ForwardGrid& grid(const Project& project, const ProjectImages& images, const ImageLayer& layer);

    /// The same lattice as grid() would use, for an evaluator of the field elsewhere (the GL renderer's field
    /// shader): rest, uv, indices, and `placed`, the rest positions carried onto the canvas (the field's input).
    /// The field is evaluated only at the boundary vertices (evaluateFieldFast), to grow the clamp margin exactly
    /// as grid() does; no field cache is built. `grid->moved` is not meaningful after this call.
    struct Lattice {
        const ForwardGrid* grid = nullptr;
        std::span<const Vec2> placed;
    };
    Lattice lattice(const Project& project, const ProjectImages& images, const ImageLayer& layer);

    /// Lattices at least this coarse (px of the image) whatever the project's grid spacing: the GL renderer's drag
    /// preview (GlOptions::previewSpacing). 0, the default, uses the project's spacing.
    void setMinSpacing(double spacing) { m_minSpacing = spacing; }

    /// How many lattices and field caches were built (for tests and statistics).
    int builds() const { return m_builds; }
    /// How many field caches were brought up to new sources by a partial update instead of a build.
    int updates() const { return m_updates; }
    /// Memory held by the field caches, in bytes.
    std::size_t bytes() const;

private:
    struct Entry {
        int imageW = 0, imageH = 0, canvasW = 0, canvasH = 0;
        Placement placement;
        GridOptions options;
        int marginLevel = 0;
        bool valid = false;
        bool flow = false; ///< built for the flow mapping
        ForwardGrid grid;
        std::vector<Vec2> placed; ///< rest positions carried onto the canvas
        std::vector<SimplexPair> sources; ///< the pairs the lattice was built for (sources and kernels count)
        FieldCache cache;
    };
    // Brings the entry's lattice up to date for `layer`; with moveAll the whole grid is moved through the field
    // cache (grid()), otherwise only its boundary (lattice()).
    Entry& update(const Project& project, const ProjectImages& images, const ImageLayer& layer, bool moveAll);
    std::vector<Entry> m_entries; // by image index
    GridKind m_kind;
    double m_tolerance;
    bool m_clipWide;
    double m_minSpacing = 0.0;
    int m_builds = 0;
    int m_updates = 0;
};

/// The CPU renderer (the reference twin of the GL one, and the fallback). Output: premultiplied RGBA, canvas size,
/// composited over the background.
/// `cache` (optional) keeps grids and field caches across calls; without it each call builds them afresh.
Image renderFrameCpu(const Project& project, const ProjectImages& images, double t, FrameStats* stats = nullptr,
                     WarpCache* cache = nullptr);

} // namespace simplicia
