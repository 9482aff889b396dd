#include "core/frame.h"

#include "core/flow.h"
#include "core/image_io.h"
#include "core/parallel.h"
#include "core/raster.h"
#include "core/track.h"

#include <algorithm>

namespace simplicia {

Expected<Canvas> resolveCanvas(const Project& project)
{
    if (project.canvas) {
        return *project.canvas;
    }
    if (project.images.empty()) {
        return fail("project has no images");
    }
    auto info = readImageInfo(project.resolvedImagePath(project.images.front()));
    if (!info) {
        return std::unexpected(info.error());
    }
    Canvas c;
    c.width = info->width;
    c.height = info->height;
    return c;
}

Expected<ProjectImages> loadProjectImages(const Project& project)
{
    ProjectImages out;
    auto canvas = resolveCanvas(project);
    if (!canvas) {
        return std::unexpected(canvas.error());
    }
    out.canvas = *canvas;
    for (const ProjectImage& img : project.images) {
        auto decoded = readImage(project.resolvedImagePath(img));
        if (!decoded) {
            return fail("image \"" + img.id + "\": " + decoded.error().message);
        }
        out.images.push_back(std::move(*decoded));
    }
    return out;
}

std::vector<double> blendWeights(const Project& project, double t)
{
    const std::size_t n = project.images.size();
    std::vector<double> w(n, 0.0);
    if (n == 0) {
        return w;
    }
    if (project.blend.empty()) {
        w[0] = 1.0;
        return w;
    }
    std::vector<double> times;
    std::vector<std::vector<double>> values;
    std::vector<Interp> interps;
    for (const BlendKey& key : project.blend) {
        times.push_back(key.t);
        interps.push_back(key.interp);
        std::vector<double> v(n, 0.0);
        for (const auto& [id, weight] : key.weights) {
            const int i = project.imageIndex(id);
            if (i >= 0) {
                v[static_cast<std::size_t>(i)] = weight;
            }
        }
        values.push_back(std::move(v));
    }
    w = interpolateValues(times, values, interps, t);
    double sum = 0.0;
    for (double& x : w) {
        x = std::max(0.0, x);
        sum += x;
    }
    if (!(sum > 0.0)) {
        std::fill(w.begin(), w.end(), 0.0);
        w[0] = 1.0;
        return w;
    }
    for (double& x : w) {
        x /= sum;
    }
    return w;
}

std::vector<SimplexPair> imagePairs(const Project& project, std::size_t imageIndex, double t)
{
    std::vector<SimplexPair> pairs;
    const std::string& id = project.images[imageIndex].id;
    for (const Feature& f : project.features) {
        if (!f.sourceOn(id)) {
            continue;
        }
        const std::vector<Vec2> src = sourceOnCanvas(project, f, id);
        const std::vector<Vec2> dst = evaluateTarget(project, f, t);
        SimplexPair pair;
        pair.source.kind = f.kind;
        pair.target.kind = f.kind;
        for (int v = 0; v < vertexCount(f.kind) && v < static_cast<int>(src.size()) && v < static_cast<int>(dst.size()); ++v) {
            pair.source.v[v] = src[v];
            pair.target.v[v] = dst[v];
        }
        pair.weight = f.weight.value_or(project.defaults.weight);
        if (project.defaults.mapping == Mapping::Flow) {
            pair.turn = targetTurn(project, f, src, t);
        }
        pairs.push_back(pair);
    }
    return pairs;
}

std::vector<std::string> flowDroppedFeatures(const Project& project, double t)
{
    std::vector<std::string> out;
    if (project.defaults.mapping != Mapping::Flow) {
        return out;
    }
    std::vector<bool> dropped(project.features.size(), false);
    for (std::size_t i = 0; i < project.images.size(); ++i) {
        // imagePairs lists the features with a source on the image, in project order.
        std::vector<std::size_t> featureOf;
        for (std::size_t f = 0; f < project.features.size(); ++f) {
            if (project.features[f].sourceOn(project.images[i].id)) {
                featureOf.push_back(f);
            }
        }
        for (std::size_t k : flowTerms(imagePairs(project, i, t)).dropped) {
            dropped[featureOf[k]] = true;
        }
    }
    for (std::size_t f = 0; f < dropped.size(); ++f) {
        if (dropped[f]) {
            out.push_back(project.features[f].id);
        }
    }
    return out;
}

std::vector<double> clipSampleTimes(const Project& project)
{
    std::vector<double> times;
    for (const Feature& f : project.features) {
        for (const GeometryKey& k : f.target) {
            times.push_back(std::min(k.t, project.duration));
        }
    }
    for (const BlendKey& k : project.blend) {
        times.push_back(std::min(k.t, project.duration));
    }
    const std::int64_t frames = project.frameCount();
    const std::int64_t samples = std::min<std::int64_t>(frames, 4);
    for (std::int64_t i = 0; i < samples; ++i) {
        times.push_back(project.frameTime(samples > 1 ? i * (frames - 1) / (samples - 1) : 0));
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    return times;
}

std::vector<ImageLayer> frameLayers(const Project& project, double t)
{
    const std::vector<double> weights = blendWeights(project, t);
    std::vector<ImageLayer> layers;
    for (std::size_t i = 0; i < project.images.size(); ++i) {
        if (!(weights[i] > 0.0)) {
            continue;
        }
        ImageLayer layer;
        layer.imageIndex = static_cast<int>(i);
        layer.weight = weights[i];
        layer.pairs = imagePairs(project, i, t);
        layers.push_back(std::move(layer));
    }
    return layers;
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
    const GridKind kind = m_kind;
    const GridOptions options{std::max(project.defaults.gridSpacing, m_minSpacing), project.defaults.border, kind,
                              m_tolerance};
    const bool sameLattice = e.valid && e.imageW == tex.width && e.imageH == tex.height && e.options.kind == options.kind &&
                             e.canvasW == images.canvas.width && e.canvasH == images.canvas.height &&
                             e.placement == placement && e.options.spacing == options.spacing &&
                             e.options.border == options.border && e.flow == flow;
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
    // Every frame goes through the cache, whatever came before it, so that a frame renders to the same pixels
    // whether it is the first of a shard or the hundredth of a clip (--frames shards concatenate exactly).
    // An adaptive lattice is refined for the field of its sources; a uniform one depends on the image alone, and
    // its field cache follows an edit of sources by a partial update (FieldCache::updateSources).
    const bool latticeFits = kind == GridKind::Uniform || sameSources(e.sources, layer.pairs);
    bool rebuildLattice = !sameLattice || e.grid.rest.empty() || !latticeFits;
    std::vector<Vec2> boundaryIn, boundaryOut;
    for (;;) {
        if (rebuildLattice) {
            if (kind == GridKind::Adaptive && flow) {
                // Rectilinear, refined where any sampled frame's flow bends (or this frame's).
                std::vector<std::vector<SimplexPair>> pairSets;
                if (m_clipWide) {
                    for (double time : clipSampleTimes(project)) {
                        pairSets.push_back(imagePairs(project, index, time));
                    }
                } else {
                    pairSets.push_back(layer.pairs);
                }
                e.grid = makeFlowLattice(e.imageW, e.imageH, e.canvasW, e.canvasH, placement, options, e.marginLevel,
                                         pairSets);
            } else if (kind == GridKind::Adaptive) {
                // Clip-wide: refined wherever any sampled frame's field bends; the samples depend on the project
                // alone, never on which frame asked first. Otherwise: this frame's field.
                std::vector<TranslationField> fields;
                if (m_clipWide) {
                    for (double time : clipSampleTimes(project)) {
                        fields.emplace_back(imagePairs(project, index, time));
                    }
                } else {
                    fields.emplace_back(layer.pairs);
                }
                std::vector<const TranslationField*> fieldPtrs;
                for (const TranslationField& f : fields) {
                    fieldPtrs.push_back(&f);
                }
                e.grid = makeAdaptiveLattice(e.imageW, e.imageH, e.canvasW, e.canvasH, placement, options, e.marginLevel,
                                             fieldPtrs);
            } else {
                e.grid = makeGridLattice(e.imageW, e.imageH, e.canvasW, e.canvasH, placement, options, e.marginLevel);
            }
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
            // Flow: the cache blends the velocity maps x + L_k [x; 1] of the pairs that have a logarithm (a
            // mirrored pair drops out, which the cache sees as a source edit).
            FlowTerms terms;
            if (flow) {
                terms = flowTerms(layer.pairs);
            }
            const std::vector<SimplexPair>& cached = flow ? terms.pairs : layer.pairs;
            if (e.cache.pointCount() != e.placed.size()) {
                e.cache = FieldCache(e.placed, cached);
                ++m_builds;
            } else if (!e.cache.matches(cached)) {
                // Edited sources: only the changed features' columns and the vertices they dominated.
                const FieldCache::SourceUpdate u = e.cache.updateSources(cached);
                u.full ? ++m_builds : ++m_updates;
            }
            if (flow) {
                e.cache.evaluateFrames(terms.frames, e.grid.moved);
                std::vector<Vec2> velocity(e.placed.size());
                for (std::size_t i = 0; i < velocity.size(); ++i) {
                    velocity[i] = e.grid.moved[i] - e.placed[i];
                }
                std::vector<double> xs, ys;
                latticeAxes(e.grid, xs, ys);
                flowOnLattice(xs, ys, placement, e.placed, velocity, e.grid.moved);
            } else {
                e.cache.evaluate(layer.pairs, e.grid.moved);
            }
        } else {
            // Only the boundary decides the margin; the rest of `moved` is left as it was.
            boundaryIn.resize(e.grid.boundary.size());
            boundaryOut.resize(e.grid.boundary.size());
            for (std::size_t i = 0; i < e.grid.boundary.size(); ++i) {
                boundaryIn[i] = e.placed[e.grid.boundary[i]];
            }
            evaluateFieldFast(boundaryIn, layer.pairs, boundaryOut);
            for (std::size_t i = 0; i < e.grid.boundary.size(); ++i) {
                e.grid.moved[e.grid.boundary[i]] = boundaryOut[i];
            }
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

Image renderFrameCpu(const Project& project, const ProjectImages& images, double t, FrameStats* stats, WarpCache* cache)
{
    const Canvas& canvas = images.canvas;
    Image accum(canvas.width, canvas.height, glm::vec4(0.0f));
    const std::vector<ImageLayer> layers = frameLayers(project, t);
    // One image at full weight draws straight into the frame; a blend draws each into its own layer first.
    const bool direct = layers.size() == 1 && layers[0].weight == 1.0;
    Image layerImage = direct ? Image() : Image(canvas.width, canvas.height, glm::vec4(0.0f));
    FrameStats total;
    for (const ImageLayer& layer : layers) {
        const Image& texture = images.images[static_cast<std::size_t>(layer.imageIndex)];
        const Placement placement = project.images[static_cast<std::size_t>(layer.imageIndex)].placement.value_or(Placement{});
        Image& target = direct ? accum : layerImage;
        if (!direct) {
            std::fill(target.rgba.begin(), target.rgba.end(), 0.0f);
        }
        if (project.defaults.mapping == Mapping::Inverse) {
            inverseWarp(TranslationField::inverseOf(layer.pairs), texture, placement, project.defaults.border, target);
        } else {
            WarpCache local;
            const ForwardGrid& grid = (cache ? *cache : local).grid(project, images, layer);
            total.triangles += static_cast<std::int64_t>(grid.triangleCount());
            total.folded += countFoldedTriangles(grid);
            rasterizeGrid(grid, texture, target);
        }
        if (direct) {
            break;
        }
        const float w = static_cast<float>(layer.weight);
        parallelFor(
            accum.rgba.size(),
            [&](std::size_t begin, std::size_t end) {
                for (std::size_t i = begin; i < end; ++i) {
                    accum.rgba[i] += w * layerImage.rgba[i];
                }
            },
            1 << 16);
    }
    // Over the background (premultiplied): out = layer + (1 - layer.a) * background.
    const glm::vec4 bg(static_cast<float>(canvas.background.r * canvas.background.a),
                       static_cast<float>(canvas.background.g * canvas.background.a),
                       static_cast<float>(canvas.background.b * canvas.background.a),
                       static_cast<float>(canvas.background.a));
    parallelFor(
        accum.rgba.size() / 4,
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = 4 * begin; i < 4 * end; i += 4) {
                const float k = 1.0f - accum.rgba[i + 3];
                for (int c = 0; c < 4; ++c) {
                    accum.rgba[i + c] += k * bg[c];
                }
            }
        },
        1 << 14);
    if (stats) {
        *stats = total;
    }
    return accum;
}

} // namespace simplicia
