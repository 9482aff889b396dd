#include "core/frame.h"

#include "core/flow.h"
#include "core/image_io.h"
#include "core/parallel.h"
#include "core/raster.h"
#include "core/still.h"
#include "core/track.h"

#include <algorithm>
#include <optional>

namespace simplicia {

Expected<Canvas> resolveCanvas(const Project& project)
{
    if (project.canvas) {
        return *project.canvas;
    }
    if (project.images.empty()) {
        return fail("project has no images");
    }
    if (const std::optional<VideoClip>& video = project.images.front().video) {
        Canvas c;
        c.width = video->width;
        c.height = video->height;
        return c;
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

Expected<ProjectImages> loadProjectImages(const Project& project, VideoFrameSource* videos)
{
    ProjectImages out;
    auto canvas = resolveCanvas(project);
    if (!canvas) {
        return std::unexpected(canvas.error());
    }
    out.canvas = *canvas;
    for (const ProjectImage& img : project.images) {
        if (img.video) {
            if (videos == nullptr) {
                return fail("image \"" + img.id + "\" is footage (" + img.path +
                            "), which this command does not play: render it with `simplicia render`");
            }
            out.images.emplace_back();
            out.frames.push_back(-1);
            continue;
        }
        auto decoded = readImage(project.resolvedImagePath(img));
        if (!decoded) {
            return fail("image \"" + img.id + "\": " + decoded.error().message);
        }
        out.images.push_back(std::move(*decoded));
        out.frames.push_back(-1);
    }
    if (videos != nullptr) {
        if (auto shown = showFramesAt(project, out, 0.0, *videos); !shown) {
            return std::unexpected(shown.error());
        }
    }
    return out;
}

Expected<void> showFramesAt(const Project& project, ProjectImages& images, double t, VideoFrameSource& videos)
{
    images.frames.resize(images.images.size(), -1);
    for (std::size_t i = 0; i < project.images.size() && i < images.images.size(); ++i) {
        const std::optional<VideoClip>& video = project.images[i].video;
        if (!video) {
            continue;
        }
        const std::int64_t k = video->frameAt(t);
        if (images.frames[i] == k) {
            continue;
        }
        // Read in place: a frame is the size of the last, so its buffer is reused (one frame's memory, not two).
        images.frames[i] = -1;
        if (auto read = videos.readFrame(i, k, images.images[i]); !read) {
            return fail("image \"" + project.images[i].id + "\": " + read.error().message);
        }
        images.frames[i] = k;
    }
    return {};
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
        const std::vector<Vec2> src = sourceOnCanvas(project, f, id, t);
        const std::vector<Vec2> dst = evaluateTarget(project, f, t);
        SimplexPair pair;
        pair.source.kind = f.kind;
        pair.target.kind = f.kind;
        for (int v = 0; v < vertexCount(f.kind) && v < static_cast<int>(src.size()) && v < static_cast<int>(dst.size());
             ++v) {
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

bool sourcesMove(const Project& project, std::size_t imageIndex)
{
    const std::string& id = project.images[imageIndex].id;
    return std::any_of(project.features.begin(), project.features.end(), [&](const Feature& f) {
        const PointKeys* keys = f.sourceKeysOn(id);
        return keys != nullptr && keys->size() > 1;
    });
}

std::vector<double> clipSampleTimes(const Project& project)
{
    std::vector<double> times;
    for (const Feature& f : project.features) {
        for (const GeometryKey& k : f.target) {
            times.push_back(std::min(k.t, project.duration));
        }
        for (const PointKeys::Key k : f.plainTarget) {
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
    // Tracks keyed on every frame (footage) would make every frame a sample: keep evenly spaced ones, the ends
    // included.
    constexpr std::size_t kMaxSamples = 32;
    if (times.size() > kMaxSamples) {
        std::vector<double> kept;
        for (std::size_t i = 0; i < kMaxSamples; ++i) {
            kept.push_back(times[i * (times.size() - 1) / (kMaxSamples - 1)]);
        }
        times = std::move(kept);
    }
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

namespace {

// Premultiplied: the composite is out = layer + (1 - layer.a) * background.
glm::vec4 premultipliedBackground(const Canvas& canvas)
{
    return glm::vec4(static_cast<float>(canvas.background.r * canvas.background.a),
                     static_cast<float>(canvas.background.g * canvas.background.a),
                     static_cast<float>(canvas.background.b * canvas.background.a),
                     static_cast<float>(canvas.background.a));
}

// The forward grid a layer draws on: a one-off still's own cheaper grid (core/still.h) when there is no cache to
// keep, else the cache's (or a local one's). `still` and `local` hold what the grid refers to.
const ForwardGrid& layerGrid(const Project& project, const ProjectImages& images, const ImageLayer& layer,
                             WarpCache* cache, StillGrid& still, WarpCache& local)
{
    if (cache == nullptr && project.defaults.mapping == Mapping::Forward) {
        still = buildStillGrid(project, images, layer);
        return still.grid;
    }
    return (cache ? *cache : local).grid(project, images, layer);
}

// The layer's mip chain: the clip's cached one, or one made for this frame alone into `local` (no cache: nothing
// to compare it with later, so no fingerprint of its pixels).
const MipTexture& layerTexture(const ProjectImages& images, std::size_t index, TextureCache* textures,
                               std::optional<MipTexture>& local)
{
    if (!textures) {
        return local.emplace(images.images[index]);
    }
    return textures->get(index, images.images[index], index < images.frames.size() ? images.frames[index] : -1);
}

} // namespace

bool renderFrameCpuRgba8(const Project& project, const ProjectImages& images, double t, std::span<std::uint8_t> out,
                         FrameStats* stats, WarpCache* cache, TextureCache* textures, const RasterOptions& options)
{
    const Canvas& canvas = images.canvas;
    if (project.defaults.mapping == Mapping::Inverse ||
        out.size() != static_cast<std::size_t>(canvas.width) * canvas.height * 4) {
        return false;
    }
    const std::vector<ImageLayer> layers = frameLayers(project, t);
    if (layers.size() != 1 || layers[0].weight != 1.0) {
        return false;
    }
    const ImageLayer& layer = layers[0];
    StillGrid still;
    WarpCache local;
    const ForwardGrid& grid = layerGrid(project, images, layer, cache, still, local);
    std::optional<MipTexture> localTextures;
    const MipTexture& mips = layerTexture(images, static_cast<std::size_t>(layer.imageIndex), textures, localTextures);
    rasterizeGridFilteredRgba8(grid, mips, options, premultipliedBackground(canvas), canvas.width, canvas.height, out);
    if (stats) {
        stats->triangles = static_cast<std::int64_t>(grid.triangleCount());
        stats->folded = countFoldedTriangles(grid);
    }
    return true;
}

Image renderFrameCpu(const Project& project, const ProjectImages& images, double t, FrameStats* stats, WarpCache* cache)
{
    return renderFrameCpu(project, images, t, RasterOptions{}, stats, cache);
}

Image renderFrameCpu(const Project& project, const ProjectImages& images, double t, const RasterOptions& options,
                     FrameStats* stats, WarpCache* cache, TextureCache* textures)
{
    const Canvas& canvas = images.canvas;
    const std::vector<ImageLayer> layers = frameLayers(project, t);
    // One image at full weight draws straight into the frame (every pixel of which it writes); a blend draws each
    // into its own layer first.
    const bool direct = layers.size() == 1 && layers[0].weight == 1.0;
    Image accum = direct ? Image::uninitialized(canvas.width, canvas.height) : Image(canvas.width, canvas.height);
    // Over the background (premultiplied): out = layer + (1 - layer.a) * background.
    const glm::vec4 bg = premultipliedBackground(canvas);
    bool composited = false; // by the rasteriser, as it resolved the pixels
    Image layerImage = direct ? Image() : Image::uninitialized(canvas.width, canvas.height);
    FrameStats total;
    for (const ImageLayer& layer : layers) {
        const auto index = static_cast<std::size_t>(layer.imageIndex);
        const Image& texture = images.images[index];
        const Placement placement =
            project.images[static_cast<std::size_t>(layer.imageIndex)].placement.value_or(Placement{});
        Image& target = direct ? accum : layerImage; // both warps write every pixel
        if (project.defaults.mapping == Mapping::Inverse) {
            inverseWarp(TranslationField::inverseOf(layer.pairs), texture, placement, project.defaults.border, target);
        } else {
            StillGrid still;
            WarpCache local;
            const ForwardGrid& grid = layerGrid(project, images, layer, cache, still, local);
            total.triangles += static_cast<std::int64_t>(grid.triangleCount());
            total.folded += countFoldedTriangles(grid);
            std::optional<MipTexture> localTextures;
            const MipTexture& mips = layerTexture(images, index, textures, localTextures);
            rasterizeGridFiltered(grid, mips, options, target, direct ? &bg : nullptr);
            composited = direct;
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
    parallelFor(
        composited ? 0 : accum.rgba.size() / 4,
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
