#pragma once
// The grids and field caches a renderer keeps across frames (ARCHITECTURE.md §4).
#include "core/field_cache.h"
#include "core/forward_grid.h"
#include "core/frame_layers.h"

#include <span>
#include <vector>

namespace simplicia {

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
    {}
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
        bool flow = false;   ///< built for the flow mapping
        bool direct = false; ///< the image's sources move every frame: the field is evaluated without a cache
        ForwardGrid grid;
        std::vector<Vec2> placed;         ///< rest positions carried onto the canvas
        std::vector<SimplexPair> sources; ///< the pairs the lattice was built for (sources and kernels count)
        FieldCache cache;
    };
    // Brings the entry's lattice up to date for `layer`; with moveAll the whole grid is moved through the field
    // cache (grid()), otherwise only its boundary (lattice()).
    Entry& update(const Project& project, const ProjectImages& images, const ImageLayer& layer, bool moveAll);
    // A new lattice for the entry's image, placement, options and margin, refined for `layer` (or the clip).
    ForwardGrid buildLattice(const Project& project, const ImageLayer& layer, const Entry& e) const;
    // Moves the whole grid to the layer's targets through the entry's field cache (built or updated as needed).
    void moveThroughCache(Entry& e, const ImageLayer& layer);
    std::vector<Entry> m_entries; // by image index
    GridKind m_kind;
    double m_tolerance;
    bool m_clipWide;
    double m_minSpacing = 0.0;
    int m_builds = 0;
    int m_updates = 0;
};

} // namespace simplicia
