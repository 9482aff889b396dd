// The feature commands: add, delete, move, re-source, weigh, rename, group, duplicate and mirror features, and add
// images.
#include "ui/commands.h"

#include "core/frame.h"
#include "core/track.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string_view>
#include <utility>

namespace simplicia::ui {

namespace {

Placement placementOf(const Project& project, const std::string& imageId)
{
    const ProjectImage* img = project.image(imageId);
    return img != nullptr && img->placement ? *img->placement : Placement{};
}

/// Every feature id in `ids` exists, and none is named twice.
Expected<void> checkIds(const Project& project, const std::vector<std::string>& ids)
{
    if (ids.empty()) {
        return fail("no feature selected");
    }
    for (std::size_t i = 0; i < ids.size(); ++i) {
        if (featureIndex(project, ids[i]) < 0) {
            return fail("no feature \"" + ids[i] + "\"");
        }
        if (std::find(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(i), ids[i]) !=
            ids.begin() + static_cast<std::ptrdiff_t>(i)) {
            return fail("feature \"" + ids[i] + "\" is named twice");
        }
    }
    return {};
}

/// Applies a canvas-space map to every source (through its image's placement) and every target key with points.
template <class Map>
void transformFeature(const Project& project, Feature& feature, const Map& map)
{
    for (auto& [imageId, vertices] : feature.source) {
        const Placement placement = placementOf(project, imageId);
        for (Vec2& v : vertices) {
            v = placement.applyInverse(map(placement.apply(v)));
        }
    }
    for (GeometryKey& key : feature.target) {
        for (Vec2& v : key.points) {
            v = map(v);
        }
    }
}

/// The index of the key at t (within kKeyTimeTolerance), made from the keys at t when there is none.
std::size_t keyAt(PointKeys& keys, double t)
{
    for (std::size_t j = 0; j < keys.size(); ++j) {
        if (std::abs(keys.time(j) - t) <= kKeyTimeTolerance) {
            return j;
        }
    }
    const std::size_t index = keys.after(t);
    keys.insert(index, t, keys.at(t));
    return index;
}

/// Moves point `point` of the key at t by `delta` and of each key around it by correctionWeight(its distance in
/// frames at `fps`) of it. `exact`: the corrected key's point is set to it (no rounding from adding the delta).
void easeCorrection(PointKeys& keys, std::size_t point, Vec2 delta, double t, double fps,
                    std::optional<Vec2> exact = std::nullopt)
{
    if (point >= keys.pointsPerKey()) {
        return;
    }
    const std::size_t k = keyAt(keys, t);
    for (std::size_t j = 0; j < keys.size(); ++j) {
        Vec2& p = keys.points(j)[point];
        if (j == k) {
            p = exact ? *exact : p + delta;
            continue;
        }
        const double w = correctionWeight(std::abs(keys.time(j) - keys.time(k)) * fps);
        if (w > 0.0) {
            p += w * delta;
        }
    }
}

/// Every key of a keyed source is a non-degenerate simplex of the feature's kind.
Expected<void> checkSourceKeys(const Feature& f, const std::string& imageId, const PointKeys& keys)
{
    for (const PointKeys::Key key : keys) {
        Simplex s;
        s.kind = f.kind;
        for (std::size_t i = 0; i < key.points.size() && i < s.v.size(); ++i) {
            s.v[i] = key.points[i];
        }
        if (const std::string_view why = validateSource(s); !why.empty()) {
            char at[48];
            std::snprintf(at, sizeof at, " at t = %g", key.t);
            return fail("feature \"" + f.id + "\": source on \"" + imageId + "\"" + at + ": " + std::string(why));
        }
    }
    return {};
}

/// The correction of a tracked source vertex at t (MoveVertices on a keyed source), eased over the frames around.
Expected<void> correctKeyedSource(Project& project, Feature& f, const std::string& imageId, std::size_t vertex,
                                  Vec2 position, double t)
{
    ProjectImage* image = nullptr;
    for (ProjectImage& img : project.images) {
        image = img.id == imageId ? &img : image;
    }
    const double fps = image != nullptr && image->video ? image->video->fps : project.fps;
    if (!(fps > 0.0)) {
        return fail("feature \"" + f.id + "\": its source on \"" + imageId + "\" is keyed, but there is no frame rate");
    }
    PointKeys keys = *f.sourceKeysOn(imageId);
    const Vec2 delta = position - keys.points(keyAt(keys, t))[vertex];
    if (delta == Vec2(0.0)) {
        return {};
    }
    easeCorrection(keys, vertex, delta, t, fps, position);
    if (auto ok = checkSourceKeys(f, imageId, keys); !ok) {
        return ok;
    }
    f.setSourceKeys(imageId, std::move(keys));
    const int landmark = vertex < f.landmarkIds.size() ? f.landmarkIds[vertex] : -1;
    if (landmark < 0) {
        return {};
    }
    // The same landmark on the other features of this image (a landmark ends two brow lines, or a line and a
    // triangle), and in the image's own landmark keys.
    for (Feature& other : project.features) {
        const PointKeys* otherKeys = other.sourceKeysOn(imageId);
        if (&other == &f || otherKeys == nullptr) {
            continue;
        }
        for (std::size_t u = 0; u < other.landmarkIds.size(); ++u) {
            if (other.landmarkIds[u] != landmark) {
                continue;
            }
            PointKeys moved = *otherKeys;
            easeCorrection(moved, u, delta, t, fps);
            if (auto ok = checkSourceKeys(other, imageId, moved); !ok) {
                return ok;
            }
            other.setSourceKeys(imageId, std::move(moved));
            otherKeys = other.sourceKeysOn(imageId);
        }
    }
    if (image != nullptr && !image->landmarkKeys.empty() &&
        static_cast<std::size_t>(landmark) < image->landmarkKeys.pointsPerKey()) {
        easeCorrection(image->landmarkKeys, static_cast<std::size_t>(landmark), delta, t, fps);
        image->landmarks = image->landmarkKeys.pointsCopy(0);
    }
    return {};
}

/// Swaps "left" and "right" in a feature id (the first occurrence), so a mirrored left brow is named the right one.
std::string mirroredName(const std::string& id)
{
    for (auto [from, to] : {std::pair<std::string_view, std::string_view>{"left", "right"}, {"right", "left"}}) {
        if (const std::size_t at = id.find(from); at != std::string::npos) {
            std::string out = id;
            out.replace(at, from.size(), to);
            return out;
        }
    }
    return id + "-mirror";
}

/// Indices of the features named in `ids`, sorted by position in the project.
std::vector<std::size_t> sortedIndices(const Project& project, const std::vector<std::string>& ids)
{
    std::vector<std::size_t> out;
    for (const std::string& id : ids) {
        out.push_back(static_cast<std::size_t>(featureIndex(project, id)));
    }
    std::sort(out.begin(), out.end());
    return out;
}

/// Inserts copies (already transformed, ids made unique here) after the last of the originals.
void insertCopies(Project& project, std::vector<Feature> copies, std::size_t after)
{
    std::size_t at = after + 1;
    for (Feature& copy : copies) {
        copy.id = uniqueFeatureId(project, copy.id);
        project.features.insert(project.features.begin() + static_cast<std::ptrdiff_t>(at), std::move(copy));
        ++at;
    }
}

} // namespace

// --- AddFeature ---

AddFeature::AddFeature(Feature feature, std::optional<std::size_t> index)
    : m_feature(std::move(feature))
    , m_index(index)
{}

std::string AddFeature::resolvedId(const Project& project) const
{
    return uniqueFeatureId(project, m_feature.id.empty() ? std::string(simplexKindName(m_feature.kind)) : m_feature.id);
}

Expected<void> AddFeature::apply(Project& project) const
{
    Feature f = m_feature;
    f.id = resolvedId(project);
    if (f.source.empty()) {
        return fail("a feature needs a source on at least one image");
    }
    const std::size_t at = std::min(m_index.value_or(project.features.size()), project.features.size());
    project.features.insert(project.features.begin() + static_cast<std::ptrdiff_t>(at), std::move(f));
    return {};
}

// --- AddImage ---

AddImage::AddImage(ProjectImage image)
    : m_image(std::move(image))
{}

std::string AddImage::resolvedId(const Project& project) const
{
    if (!m_image.id.empty()) { // a second photo of the same name: "hopper-2"
        return uniqueId(m_image.id, [&](const std::string& id) { return project.image(id) != nullptr; });
    }
    for (int n = 0;; ++n) {
        std::string id(1, static_cast<char>('a' + n % 26));
        if (n >= 26) {
            id += std::to_string(n / 26);
        }
        if (project.image(id) == nullptr) {
            return id;
        }
    }
}

Expected<void> AddImage::apply(Project& project) const
{
    if (m_image.path.empty()) {
        return fail("an image needs a path");
    }
    ProjectImage img = m_image;
    img.id = resolvedId(project);
    project.images.push_back(std::move(img));
    return {};
}

// --- DeleteFeatures ---

DeleteFeatures::DeleteFeatures(std::vector<std::string> ids)
    : m_ids(std::move(ids))
{}

Expected<void> DeleteFeatures::apply(Project& project) const
{
    if (auto ok = checkIds(project, m_ids); !ok) {
        return ok;
    }
    std::erase_if(project.features,
                  [&](const Feature& f) { return std::find(m_ids.begin(), m_ids.end(), f.id) != m_ids.end(); });
    return {};
}

// --- MoveVertices ---

double correctionWeight(double frames)
{
    const double d = std::abs(frames);
    if (!(d < kCorrectionFrames)) {
        return 0.0;
    }
    return 0.5 * (1.0 + std::cos(std::numbers::pi * d / kCorrectionFrames));
}

MoveVertices::MoveVertices(std::vector<VertexMove> moves, double t, std::uint64_t dragId, bool autoKey)
    : DragCommand(dragId)
    , m_moves(std::move(moves))
    , m_t(t)
    , m_autoKey(autoKey)
{}

Expected<void> MoveVertices::apply(Project& project) const
{
    if (m_moves.empty()) {
        return fail("no vertex to move");
    }
    for (const VertexMove& move : m_moves) {
        const VertexRef& ref = move.ref;
        if (!std::isfinite(move.position.x) || !std::isfinite(move.position.y)) {
            return fail("feature \"" + ref.featureId + "\": a vertex must have finite coordinates");
        }
        Feature* f = findFeature(project, ref.featureId);
        if (f == nullptr) {
            return fail("no feature \"" + ref.featureId + "\"");
        }
        if (ref.vertex < 0 || ref.vertex >= vertexCount(f->kind)) {
            return fail("feature \"" + ref.featureId + "\" has no vertex " + std::to_string(ref.vertex));
        }
        const auto v = static_cast<std::size_t>(ref.vertex);
        if (ref.role == Role::Source && f->sourceKeysOn(ref.imageId) != nullptr) {
            if (auto ok = correctKeyedSource(project, *f, ref.imageId, v, move.position, m_t); !ok) {
                return ok;
            }
            continue;
        }
        if (ref.role == Role::Source) {
            auto it =
                std::find_if(f->source.begin(), f->source.end(), [&](const auto& s) { return s.first == ref.imageId; });
            if (it == f->source.end()) {
                return fail("feature \"" + ref.featureId + "\" has no source on image \"" + ref.imageId + "\"");
            }
            it->second[v] = move.position;
            Simplex moved;
            moved.kind = f->kind;
            for (std::size_t i = 0; i < it->second.size() && i < moved.v.size(); ++i) {
                moved.v[i] = it->second[i];
            }
            if (const std::string_view why = validateSource(moved); !why.empty()) {
                return fail("feature \"" + ref.featureId + "\": source on \"" + ref.imageId +
                            "\": " + std::string(why));
            }
            continue;
        }
        auto key = std::find_if(f->target.begin(), f->target.end(),
                                [&](const GeometryKey& k) { return std::abs(k.t - m_t) <= kKeyTimeTolerance; });
        if (key == f->target.end() && !m_autoKey && !f->target.empty()) {
            // The key in effect at t: the last at or before t, else the first.
            key = std::upper_bound(f->target.begin(), f->target.end(), m_t,
                                   [](double t, const GeometryKey& x) { return t < x.t; });
            if (key != f->target.begin()) {
                --key;
            }
        }
        if (key == f->target.end()) {
            GeometryKey k;
            k.t = m_t;
            k.points = evaluateTarget(project, *f, m_t);
            key = f->target.insert(std::upper_bound(f->target.begin(), f->target.end(), m_t,
                                                    [](double t, const GeometryKey& x) { return t < x.t; }),
                                   std::move(k));
        } else if (key->points.empty()) {
            key->points = keyGeometry(project, *f, *key);
            key->from.clear();
        }
        if (key->points.size() != static_cast<std::size_t>(vertexCount(f->kind))) {
            return fail("feature \"" + ref.featureId + "\": its target key has the wrong number of vertices");
        }
        key->points[v] = move.position;
    }
    return {};
}

// --- SetSource ---

SetSource::SetSource(std::string featureId, std::string imageId, std::optional<std::vector<Vec2>> vertices)
    : m_featureId(std::move(featureId))
    , m_imageId(std::move(imageId))
    , m_vertices(std::move(vertices))
{}

Expected<void> SetSource::apply(Project& project) const
{
    Feature* f = findFeature(project, m_featureId);
    if (f == nullptr) {
        return fail("no feature \"" + m_featureId + "\"");
    }
    if (project.image(m_imageId) == nullptr) {
        return fail("no image \"" + m_imageId + "\"");
    }
    auto it = std::find_if(f->source.begin(), f->source.end(), [&](const auto& s) { return s.first == m_imageId; });
    if (!m_vertices) {
        if (it == f->source.end()) {
            return fail("feature \"" + m_featureId + "\" has no source on image \"" + m_imageId + "\"");
        }
        if (f->source.size() == 1) {
            return fail("feature \"" + m_featureId + "\" needs a source on at least one image");
        }
        f->source.erase(it);
        return {};
    }
    if (m_vertices->size() != static_cast<std::size_t>(vertexCount(f->kind))) {
        return fail("a " + std::string(simplexKindName(f->kind)) + " has " + std::to_string(vertexCount(f->kind)) +
                    " vertices, not " + std::to_string(m_vertices->size()));
    }
    if (it != f->source.end()) {
        it->second = *m_vertices;
    } else {
        f->source.emplace_back(m_imageId, *m_vertices);
    }
    return {};
}

// --- SetFeatureWeight, SetDefaults ---

SetFeatureWeight::SetFeatureWeight(std::string featureId, std::optional<WeightKernel> weight, std::uint64_t dragId)
    : DragCommand(dragId)
    , m_featureId(std::move(featureId))
    , m_weight(weight)
{}

Expected<void> SetFeatureWeight::apply(Project& project) const
{
    Feature* f = findFeature(project, m_featureId);
    if (f == nullptr) {
        return fail("no feature \"" + m_featureId + "\"");
    }
    if (m_weight) {
        if (const std::string_view why = validateKernel(*m_weight); !why.empty()) {
            return fail("feature \"" + m_featureId + "\": " + std::string(why));
        }
    }
    f->weight = m_weight;
    return {};
}

SetDefaults::SetDefaults(Defaults defaults, std::uint64_t dragId)
    : DragCommand(dragId)
    , m_defaults(defaults)
{}

Expected<void> SetDefaults::apply(Project& project) const
{
    if (const std::string_view why = validateKernel(m_defaults.weight); !why.empty()) {
        return fail("project kernel: " + std::string(why));
    }
    project.defaults = m_defaults;
    return {};
}

// --- Rename, SetGroup ---

Rename::Rename(std::string featureId, std::string newId)
    : m_featureId(std::move(featureId))
    , m_newId(std::move(newId))
{}

Expected<void> Rename::apply(Project& project) const
{
    Feature* f = findFeature(project, m_featureId);
    if (f == nullptr) {
        return fail("no feature \"" + m_featureId + "\"");
    }
    if (m_newId.empty()) {
        return fail("a feature id must not be empty");
    }
    if (m_newId != m_featureId && featureIndex(project, m_newId) >= 0) {
        return fail("there is already a feature \"" + m_newId + "\"");
    }
    f->id = m_newId;
    return {};
}

SetGroup::SetGroup(std::vector<std::string> ids, std::string group)
    : m_ids(std::move(ids))
    , m_group(std::move(group))
{}

Expected<void> SetGroup::apply(Project& project) const
{
    if (auto ok = checkIds(project, m_ids); !ok) {
        return ok;
    }
    for (const std::string& id : m_ids) {
        findFeature(project, id)->group = m_group;
    }
    return {};
}

// --- Duplicate, Mirror ---

Duplicate::Duplicate(std::vector<std::string> ids, Vec2 offset)
    : m_ids(std::move(ids))
    , m_offset(offset)
{}

Expected<void> Duplicate::apply(Project& project) const
{
    if (auto ok = checkIds(project, m_ids); !ok) {
        return ok;
    }
    const std::vector<std::size_t> indices = sortedIndices(project, m_ids);
    std::vector<Feature> copies;
    for (std::size_t i : indices) {
        Feature copy = project.features[i];
        copy.id += "-copy";
        copy.landmarkIds.clear(); // moved away from the landmarks it was built from
        transformFeature(project, copy, [&](Vec2 p) { return p + m_offset; });
        copies.push_back(std::move(copy));
    }
    insertCopies(project, std::move(copies), indices.back());
    return {};
}

Mirror::Mirror(std::vector<std::string> ids, double axisX, bool copy)
    : m_ids(std::move(ids))
    , m_axisX(axisX)
    , m_copy(copy)
{}

Expected<void> Mirror::apply(Project& project) const
{
    if (auto ok = checkIds(project, m_ids); !ok) {
        return ok;
    }
    if (!std::isfinite(m_axisX)) {
        return fail("the mirror axis must be finite");
    }
    const auto map = [&](Vec2 p) { return Vec2(2.0 * m_axisX - p.x, p.y); };
    const std::vector<std::size_t> indices = sortedIndices(project, m_ids);
    if (!m_copy) {
        for (std::size_t i : indices) {
            Feature& f = project.features[i];
            transformFeature(project, f, map);
            f.landmarkIds.clear(); // the mirror image of a left landmark is a right one
        }
        return {};
    }
    std::vector<Feature> copies;
    for (std::size_t i : indices) {
        Feature copy = project.features[i];
        copy.id = mirroredName(copy.id);
        copy.landmarkIds.clear();
        transformFeature(project, copy, map);
        copies.push_back(std::move(copy));
    }
    insertCopies(project, std::move(copies), indices.back());
    return {};
}

} // namespace simplicia::ui
