#include "core/warp_cache.h"

#include "core/flow.h"
#include "core/parallel.h"

#include <algorithm>

namespace simplicia {

namespace {

// What a lattice of image `index` is refined for: with clipWide the pairs at every sample time of the clip (they
// depend on the project alone, never on which frame asked first), otherwise this frame's.
std::vector<std::vector<SimplexPair>> latticePairSets(const Project& project, std::size_t index,
                                                      const ImageLayer& layer, bool clipWide)
{
    std::vector<std::vector<SimplexPair>> sets;
    if (clipWide) {
        for (double time : clipSampleTimes(project)) {
            sets.push_back(imagePairs(project, index, time));
        }
    } else {
        sets.push_back(layer.pairs);
    }
    return sets;
}

// Only the boundary decides the margin: moves the boundary vertices of `grid`, leaving the rest of `moved` as it was.
void moveBoundary(ForwardGrid& grid, const std::vector<Vec2>& placed, const std::vector<SimplexPair>& pairs)
{
    std::vector<Vec2> boundaryIn(grid.boundary.size()), boundaryOut(grid.boundary.size());
    for (std::size_t i = 0; i < grid.boundary.size(); ++i) {
        boundaryIn[i] = placed[grid.boundary[i]];
    }
    evaluateFieldFast(boundaryIn, pairs, boundaryOut);
    for (std::size_t i = 0; i < grid.boundary.size(); ++i) {
        grid.moved[grid.boundary[i]] = boundaryOut[i];
    }
}

} // namespace

ForwardGrid WarpCache::buildLattice(const Project& project, const ImageLayer& layer, const Entry& e) const
{
    const auto index = static_cast<std::size_t>(layer.imageIndex);
    if (e.options.kind == GridKind::Adaptive && e.flow) {
        // Rectilinear, refined where any sampled frame's flow bends (or this frame's).
        return makeFlowLattice(e.imageW, e.imageH, e.canvasW, e.canvasH, e.placement, e.options, e.marginLevel,
                               latticePairSets(project, index, layer, m_clipWide));
    }
    if (e.options.kind == GridKind::Adaptive) {
        // Refined wherever any sampled frame's field bends.
        std::vector<TranslationField> fields;
        for (std::vector<SimplexPair>& pairs : latticePairSets(project, index, layer, m_clipWide)) {
            fields.emplace_back(std::move(pairs));
        }
        std::vector<const TranslationField*> fieldPtrs;
        for (const TranslationField& f : fields) {
            fieldPtrs.push_back(&f);
        }
        return makeAdaptiveLattice(e.imageW, e.imageH, e.canvasW, e.canvasH, e.placement, e.options, e.marginLevel,
                                   fieldPtrs);
    }
    return makeGridLattice(e.imageW, e.imageH, e.canvasW, e.canvasH, e.placement, e.options, e.marginLevel);
}

void WarpCache::moveThroughCache(Entry& e, const ImageLayer& layer)
{
    // Flow: the cache blends the velocity maps x + L_k [x; 1] of the pairs that have a logarithm (a mirrored pair
    // drops out, which the cache sees as a source edit).
    FlowTerms terms;
    if (e.flow) {
        terms = flowTerms(layer.pairs);
    }
    const std::vector<SimplexPair>& cached = e.flow ? terms.pairs : layer.pairs;
    if (e.direct) {
        // Sources that move every frame (tracked footage): a cache would be built for one use, which costs more
        // than evaluating the field once; the same vectorised arithmetic, in bands over both cores.
        parallelFor(
            e.placed.size(),
            [&](std::size_t begin, std::size_t end) {
                const std::span<const Vec2> in(e.placed.data() + begin, end - begin);
                const std::span<Vec2> out(e.grid.moved.data() + begin, end - begin);
                if (e.flow) {
                    evaluateFieldFast(in, cached, terms.frames, out);
                } else {
                    evaluateFieldFast(in, cached, out);
                }
            },
            4096);
    } else if (e.cache.pointCount() != e.placed.size()) {
        e.cache = FieldCache(e.placed, cached);
        ++m_builds;
    } else if (!e.cache.matches(cached)) {
        // Edited sources: only the changed features' columns and the vertices they dominated.
        const FieldCache::SourceUpdate u = e.cache.updateSources(cached);
        u.full ? ++m_builds : ++m_updates;
    }
    if (!e.flow) {
        if (!e.direct) {
            e.cache.evaluate(layer.pairs, e.grid.moved);
        }
        return;
    }
    if (!e.direct) {
        e.cache.evaluateFrames(terms.frames, e.grid.moved);
    }
    std::vector<Vec2> velocity(e.placed.size());
    for (std::size_t i = 0; i < velocity.size(); ++i) {
        velocity[i] = e.grid.moved[i] - e.placed[i];
    }
    std::vector<double> xs, ys;
    latticeAxes(e.grid, xs, ys);
    flowOnLattice(xs, ys, e.placement, e.placed, velocity, e.grid.moved);
}

WarpCache::Entry& WarpCache::update(const Project& project, const ProjectImages& images, const ImageLayer& layer,
                                    bool moveAll)
{
    const auto index = static_cast<std::size_t>(layer.imageIndex);
    if (m_entries.size() <= index) {
        m_entries.resize(index + 1);
    }
    Entry& e = m_entries[index];
    const Image& tex = images.images[index];
    const Placement placement = project.images[index].placement.value_or(Placement{});
    // The flow mapping composes its displacement by bilinear lookups, which need a rectilinear lattice.
    const bool flow = project.defaults.mapping == Mapping::Flow;
    // Tracked footage moves its sources every frame: a lattice refined for one frame's field would be rebuilt for
    // each, so such an image takes the uniform lattice, which depends on the image alone.
    const bool moving = sourcesMove(project, index);
    const GridKind kind = moving ? GridKind::Uniform : m_kind;
    // That uniform lattice is 1.5 times the grid spacing (6 px by default): on the bundled footage's caricature its
    // frames are within 61 dB of the grid spacing's uniform lattice (an adaptive one is coarser than either where
    // the field is flat), for 2.25 times fewer vertices to move and triangles to draw every frame.
    constexpr double kMovingSpacing = 1.5;
    const double spacing = project.defaults.gridSpacing * (moving ? kMovingSpacing : 1.0);
    const GridOptions options{std::max(spacing, m_minSpacing), project.defaults.border, kind, m_tolerance};
    const bool sameLattice =
        e.valid && e.imageW == tex.width && e.imageH == tex.height && e.options.kind == options.kind &&
        e.canvasW == images.canvas.width && e.canvasH == images.canvas.height && e.placement == placement &&
        e.options.spacing == options.spacing && e.options.border == options.border && e.flow == flow;
    if (!sameLattice) {
        e = Entry{};
        e.imageW = tex.width;
        e.imageH = tex.height;
        e.canvasW = images.canvas.width;
        e.canvasH = images.canvas.height;
        e.placement = placement;
        e.options = options;
        e.flow = flow; // a flow lattice is rectilinear and refined for the flow: never the forward one
    }
    e.direct = moving;
    // Every frame goes through the cache, whatever came before it, so that a frame renders to the same pixels
    // whether it is the first of a shard or the hundredth of a clip (--frames shards concatenate exactly).
    // An adaptive lattice is refined for the field of its sources; a uniform one depends on the image alone, and
    // its field cache follows an edit of sources by a partial update (FieldCache::updateSources).
    const bool latticeFits = kind == GridKind::Uniform || sameSources(e.sources, layer.pairs);
    bool rebuildLattice = !sameLattice || e.grid.rest.empty() || !latticeFits;
    for (;;) {
        if (rebuildLattice) {
            e.grid = buildLattice(project, layer, e);
            e.placed.resize(e.grid.rest.size());
            const Similarity toCanvas = placement.forward();
            for (std::size_t i = 0; i < e.placed.size(); ++i) {
                e.placed[i] = toCanvas.apply(e.grid.rest[i]);
            }
            e.cache = FieldCache();
            e.sources = layer.pairs;
            e.valid = true;
            ++m_builds;
        }
        e.grid.moved.resize(e.placed.size());
        if (moveAll) {
            moveThroughCache(e, layer);
        } else {
            moveBoundary(e.grid, e.placed, layer.pairs);
        }
        if (options.border == Border::Transparent || e.marginLevel >= kMaxMarginLevel ||
            gridCoversCanvas(e.grid, e.canvasW, e.canvasH)) {
            break;
        }
        // These targets pull the margin into view: widen it for this and later frames.
        ++e.marginLevel;
        rebuildLattice = true;
    }
    return e;
}

const ForwardGrid& WarpCache::grid(const Project& project, const ProjectImages& images, const ImageLayer& layer)
{
    return update(project, images, layer, true).grid;
}

WarpCache::Lattice WarpCache::lattice(const Project& project, const ProjectImages& images, const ImageLayer& layer)
{
    const Entry& e = update(project, images, layer, false);
    return Lattice{&e.grid, e.placed};
}

std::size_t WarpCache::bytes() const
{
    std::size_t total = 0;
    for (const Entry& e : m_entries) {
        total += e.cache.bytes();
    }
    return total;
}

} // namespace simplicia
