#include "ui/commands.h"

#include "core/frame.h"
#include "core/project_io.h"
#include "core/track.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>
#include <utility>

namespace simplicia::ui {

namespace {

constexpr std::string_view kValidationName = "project";

Feature* findFeature(Project& project, const std::string& id)
{
    const int i = featureIndex(project, id);
    return i < 0 ? nullptr : &project.features[static_cast<std::size_t>(i)];
}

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

Document::Document(Project project, std::filesystem::path path)
    : m_project(std::move(project))
    , m_saved(m_project)
    , m_path(std::move(path))
{
}

Expected<void> validateProject(const Project& project)
{
    auto parsed = parseProject(serializeProject(project), std::string(kValidationName));
    if (!parsed) {
        std::string message = parsed.error().message;
        const std::string prefix = std::string(kValidationName) + ": ";
        if (message.starts_with(prefix)) {
            message.erase(0, prefix.size());
        }
        return fail(std::move(message));
    }
    return {};
}

int featureIndex(const Project& project, const std::string& id)
{
    for (std::size_t i = 0; i < project.features.size(); ++i) {
        if (project.features[i].id == id) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

Project withImagePathsFor(const Project& project, const std::filesystem::path& folder, int* rewritten)
{
    Project out = project;
    std::error_code ec;
    const std::filesystem::path to = std::filesystem::absolute(folder, ec).lexically_normal();
    int count = 0;
    for (ProjectImage& img : out.images) {
        const std::filesystem::path path(img.path);
        if (path.is_absolute()) {
            continue;
        }
        const std::filesystem::path abs =
            std::filesystem::absolute(project.resolvedImagePath(img), ec).lexically_normal();
        const std::filesystem::path rel = abs.lexically_relative(to);
        const std::string next = rel.empty() ? abs.string() : rel.string();
        if (next != img.path) {
            img.path = next;
            ++count;
        }
    }
    out.baseDir = to;
    if (rewritten != nullptr) {
        *rewritten = count;
    }
    return out;
}

std::string imageIdForFile(const std::filesystem::path& file)
{
    std::string id = file.stem().string();
    for (char& c : id) {
        const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                          c == '_';
        if (!keep) {
            c = '_';
        }
    }
    return id.empty() ? std::string("image") : id;
}

// --- AddFeature ---

AddFeature::AddFeature(Feature feature, std::optional<std::size_t> index)
    : m_feature(std::move(feature))
    , m_index(index)
{
}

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
{
}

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
{
}

Expected<void> DeleteFeatures::apply(Project& project) const
{
    if (auto ok = checkIds(project, m_ids); !ok) {
        return ok;
    }
    std::erase_if(project.features, [&](const Feature& f) {
        return std::find(m_ids.begin(), m_ids.end(), f.id) != m_ids.end();
    });
    return {};
}

// --- MoveVertices ---

MoveVertices::MoveVertices(std::vector<VertexMove> moves, double t, std::uint64_t dragId, bool autoKey)
    : m_moves(std::move(moves))
    , m_t(t)
    , m_dragId(dragId)
    , m_autoKey(autoKey)
{
}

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
        if (ref.role == Role::Source) {
            auto it = std::find_if(f->source.begin(), f->source.end(),
                                   [&](const auto& s) { return s.first == ref.imageId; });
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
                return fail("feature \"" + ref.featureId + "\": source on \"" + ref.imageId + "\": " + std::string(why));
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
{
}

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
    : m_featureId(std::move(featureId))
    , m_weight(weight)
    , m_dragId(dragId)
{
}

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
    : m_defaults(defaults)
    , m_dragId(dragId)
{
}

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
{
}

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
{
}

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
{
}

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
{
}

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

// --- Timeline ---

namespace {

bool isBlend(const std::string& track)
{
    return track.empty();
}

/// The times of the track's keys, or an error naming the unknown track.
Expected<std::vector<double>> trackTimes(const Project& project, const std::string& track)
{
    std::vector<double> out;
    if (isBlend(track)) {
        for (const BlendKey& k : project.blend) {
            out.push_back(k.t);
        }
        return out;
    }
    const int i = featureIndex(project, track);
    if (i < 0) {
        return fail("no feature \"" + track + "\"");
    }
    for (const GeometryKey& k : project.features[static_cast<std::size_t>(i)].target) {
        out.push_back(k.t);
    }
    return out;
}

std::string trackName(const std::string& track)
{
    return isBlend(track) ? std::string("the blend track") : "feature \"" + track + "\"";
}

std::string timeText(double t)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g s", t);
    return buf;
}

Expected<std::size_t> findKey(const Project& project, const std::string& track, double t)
{
    auto times = trackTimes(project, track);
    if (!times) {
        return fail(times.error().message);
    }
    for (std::size_t i = 0; i < times->size(); ++i) {
        if (std::abs((*times)[i] - t) <= kKeyTimeTolerance) {
            return i;
        }
    }
    return fail(trackName(track) + " has no key at " + timeText(t));
}

bool validTime(double t)
{
    return std::isfinite(t) && t >= 0.0;
}

} // namespace

std::vector<double> keyTimes(const Project& project, const std::string& track)
{
    auto times = trackTimes(project, track);
    return times ? *times : std::vector<double>{};
}

int keyIndex(const Project& project, const std::string& track, double t)
{
    auto i = findKey(project, track, t);
    return i ? static_cast<int>(*i) : -1;
}

double clampKeyTime(const Project& project, const std::string& track, double from, double to)
{
    const std::vector<double> times = keyTimes(project, track);
    const int i = keyIndex(project, track, from);
    if (i < 0 || !std::isfinite(to)) {
        return from;
    }
    const double gap = project.fps > 0.0 ? 1.0 / project.fps : 1e-3;
    const auto k = static_cast<std::size_t>(i);
    double lo = 0.0;
    double hi = std::numeric_limits<double>::infinity();
    if (k > 0) {
        lo = times[k - 1] + gap;
    }
    if (k + 1 < times.size()) {
        hi = times[k + 1] - gap;
    }
    if (lo > hi) {
        return from;
    }
    return std::clamp(to, lo, hi);
}

AddKey::AddKey(std::string track, double t)
    : m_track(std::move(track))
    , m_t(t)
{
}

Expected<void> AddKey::apply(Project& project) const
{
    if (!validTime(m_t)) {
        return fail("a key's time must be finite and at least 0");
    }
    auto times = trackTimes(project, m_track);
    if (!times) {
        return fail(times.error().message);
    }
    if (keyIndex(project, m_track, m_t) >= 0) {
        return fail(trackName(m_track) + " already has a key at " + timeText(m_t));
    }
    const auto at = static_cast<std::ptrdiff_t>(std::upper_bound(times->begin(), times->end(), m_t) - times->begin());
    if (isBlend(m_track)) {
        if (project.images.empty()) {
            return fail("a blend key needs an image");
        }
        const std::vector<double> w = blendWeights(project, m_t);
        BlendKey key;
        key.t = m_t;
        for (std::size_t i = 0; i < project.images.size(); ++i) {
            key.weights.emplace_back(project.images[i].id, i < w.size() ? w[i] : 0.0);
        }
        project.blend.insert(project.blend.begin() + at, std::move(key));
        return {};
    }
    Feature* f = findFeature(project, m_track);
    GeometryKey key;
    key.t = m_t;
    key.points = evaluateTarget(project, *f, m_t);
    f->target.insert(f->target.begin() + at, std::move(key));
    return {};
}

std::optional<KeyClip> copyKey(const Project& project, const std::string& track, double t)
{
    auto at = findKey(project, track, t);
    if (!at) {
        return std::nullopt;
    }
    KeyClip clip;
    clip.track = track;
    clip.blend = isBlend(track);
    if (clip.blend) {
        clip.weights = project.blend[*at];
    } else {
        clip.geometry = project.features[static_cast<std::size_t>(featureIndex(project, track))].target[*at];
    }
    return clip;
}

PasteKey::PasteKey(std::string track, double t, KeyClip clip, std::uint64_t dragId)
    : m_track(std::move(track))
    , m_t(t)
    , m_clip(std::move(clip))
    , m_dragId(dragId)
{
}

Expected<void> PasteKey::apply(Project& project) const
{
    if (!validTime(m_t)) {
        return fail("a key's time must be finite and at least 0");
    }
    auto times = trackTimes(project, m_track);
    if (!times) {
        return fail(times.error().message);
    }
    if (m_clip.blend != isBlend(m_track)) {
        return fail(m_clip.blend ? "a blend key pastes onto the blend track only"
                                 : "a feature's key pastes onto a feature's track, not the blend track");
    }
    const int existing = keyIndex(project, m_track, m_t);
    const auto at = static_cast<std::ptrdiff_t>(std::upper_bound(times->begin(), times->end(), m_t) - times->begin());
    if (m_clip.blend) {
        BlendKey key = m_clip.weights;
        key.t = existing >= 0 ? project.blend[static_cast<std::size_t>(existing)].t : m_t;
        if (existing >= 0) {
            project.blend[static_cast<std::size_t>(existing)] = std::move(key);
        } else {
            project.blend.insert(project.blend.begin() + at, std::move(key));
        }
        return {};
    }
    Feature* f = findFeature(project, m_track);
    GeometryKey key = m_clip.geometry;
    if (key.from.empty() && key.points.size() != static_cast<std::size_t>(vertexCount(f->kind))) {
        return fail("the copied key has " + std::to_string(key.points.size()) + " vertices; feature \"" + f->id +
                    "\" has " + std::to_string(vertexCount(f->kind)));
    }
    if (!key.from.empty() && f->sourceOn(key.from) == nullptr) {
        return fail("the copied key is the geometry of image \"" + key.from + "\", where feature \"" + f->id +
                    "\" has no source");
    }
    if (key.motion == Motion::Rigid && f->kind == SimplexKind::Point) {
        key.motion = Motion::Vertex;
        key.spin = 0;
    }
    if (existing >= 0) {
        key.t = f->target[static_cast<std::size_t>(existing)].t;
        f->target[static_cast<std::size_t>(existing)] = std::move(key);
    } else {
        key.t = m_t;
        f->target.insert(f->target.begin() + at, std::move(key));
    }
    return {};
}

DeleteKey::DeleteKey(std::string track, double t)
    : m_track(std::move(track))
    , m_t(t)
{
}

Expected<void> DeleteKey::apply(Project& project) const
{
    auto i = findKey(project, m_track, m_t);
    if (!i) {
        return fail(i.error().message);
    }
    const auto at = static_cast<std::ptrdiff_t>(*i);
    if (isBlend(m_track)) {
        project.blend.erase(project.blend.begin() + at);
    } else {
        Feature* f = findFeature(project, m_track);
        f->target.erase(f->target.begin() + at);
    }
    return {};
}

MoveKey::MoveKey(std::string track, double from, double to, std::uint64_t dragId)
    : m_track(std::move(track))
    , m_from(from)
    , m_to(to)
    , m_dragId(dragId)
{
}

Expected<void> MoveKey::apply(Project& project) const
{
    auto i = findKey(project, m_track, m_from);
    if (!i) {
        return fail(i.error().message);
    }
    if (!validTime(m_to)) {
        return fail("a key's time must be finite and at least 0");
    }
    const std::vector<double> times = keyTimes(project, m_track);
    const std::size_t k = *i;
    if ((k > 0 && !(times[k - 1] < m_to)) || (k + 1 < times.size() && !(m_to < times[k + 1]))) {
        return fail("a key cannot pass its neighbours (keys stay in time order)");
    }
    if (isBlend(m_track)) {
        project.blend[k].t = m_to;
    } else {
        findFeature(project, m_track)->target[k].t = m_to;
    }
    return {};
}

SetKeyInterp::SetKeyInterp(std::string track, double t, Interp interp)
    : m_track(std::move(track))
    , m_t(t)
    , m_interp(interp)
{
}

Expected<void> SetKeyInterp::apply(Project& project) const
{
    auto i = findKey(project, m_track, m_t);
    if (!i) {
        return fail(i.error().message);
    }
    if (isBlend(m_track)) {
        project.blend[*i].interp = m_interp;
    } else {
        findFeature(project, m_track)->target[*i].interp = m_interp;
    }
    return {};
}

SetKeyMotion::SetKeyMotion(std::string featureId, double t, Motion motion, int spin)
    : m_featureId(std::move(featureId))
    , m_t(t)
    , m_motion(motion)
    , m_spin(spin)
{
}

Expected<void> SetKeyMotion::apply(Project& project) const
{
    if (isBlend(m_featureId)) {
        return fail("blend keys have no motion");
    }
    auto i = findKey(project, m_featureId, m_t);
    if (!i) {
        return fail(i.error().message);
    }
    Feature* f = findFeature(project, m_featureId);
    if (m_motion == Motion::Rigid && f->kind == SimplexKind::Point) {
        return fail("feature \"" + m_featureId + "\": rigid motion needs a line or a triangle");
    }
    if (m_spin < -kMaxSpin || m_spin > kMaxSpin) {
        return fail("spin must be at most " + std::to_string(kMaxSpin) + " turns either way");
    }
    f->target[*i].motion = m_motion;
    f->target[*i].spin = m_spin;
    return {};
}

SetBlendWeights::SetBlendWeights(double t, std::vector<std::pair<std::string, double>> weights, std::uint64_t dragId)
    : m_t(t)
    , m_weights(std::move(weights))
    , m_dragId(dragId)
{
}

Expected<void> SetBlendWeights::apply(Project& project) const
{
    auto i = findKey(project, kBlendTrack, m_t);
    if (!i) {
        return fail(i.error().message);
    }
    bool any = false;
    for (const auto& [id, w] : m_weights) {
        if (project.image(id) == nullptr) {
            return fail("no image \"" + id + "\"");
        }
        if (!std::isfinite(w) || w < 0.0 || w > kMaxBlendWeight) {
            return fail("a blend weight must be in [0, 1e9]");
        }
        any = any || w > 0.0;
    }
    if (!any) {
        return fail("a blend key needs a weight above 0");
    }
    project.blend[*i].weights = m_weights;
    return {};
}

SetFps::SetFps(double fps, std::uint64_t dragId)
    : m_fps(fps)
    , m_dragId(dragId)
{
}

Expected<void> SetFps::apply(Project& project) const
{
    if (!std::isfinite(m_fps) || m_fps <= 0.0) {
        return fail("fps must be above 0");
    }
    project.fps = m_fps;
    return {};
}

SetDuration::SetDuration(double duration, std::uint64_t dragId)
    : m_duration(duration)
    , m_dragId(dragId)
{
}

Expected<void> SetDuration::apply(Project& project) const
{
    if (!std::isfinite(m_duration) || m_duration < 0.0) {
        return fail("the duration must be at least 0");
    }
    project.duration = m_duration;
    return {};
}

// --- History ---

History::History(std::size_t limit)
    : m_limit(std::max<std::size_t>(limit, 1))
{
}

Expected<void> History::execute(Document& document, const Command& command)
{
    Project next = document.project();
    if (auto ok = command.apply(next); !ok) {
        return ok;
    }
    if (!command.validatesItself()) {
        if (auto ok = validateProject(next); !ok) {
            return ok;
        }
    }
    const std::uint64_t drag = command.dragId();
    const bool merge = m_open && drag != 0 && !m_undo.empty() && m_undo.back().dragId == drag;
    if (!merge && next == document.project()) {
        return {}; // no change: no step, and the redo list stays
    }
    if (merge) {
        m_undo.back().after = next;
        if (m_undo.back().after == m_undo.back().before) {
            m_undo.pop_back(); // dragged back to where it started: nothing to undo
            m_open = false;
        }
    } else {
        m_undo.push_back(Step{command.name(), drag, document.project(), next});
        while (m_undo.size() > m_limit) {
            m_undo.pop_front();
        }
        m_open = drag != 0;
    }
    m_redo.clear();
    document.setProject(std::move(next));
    return {};
}

bool History::undo(Document& document)
{
    m_open = false;
    if (m_undo.empty()) {
        return false;
    }
    Step step = std::move(m_undo.back());
    m_undo.pop_back();
    document.setProject(step.before);
    m_redo.push_back(std::move(step));
    return true;
}

bool History::redo(Document& document)
{
    m_open = false;
    if (m_redo.empty()) {
        return false;
    }
    Step step = std::move(m_redo.back());
    m_redo.pop_back();
    document.setProject(step.after);
    m_undo.push_back(std::move(step));
    return true;
}

std::string History::undoName() const
{
    return m_undo.empty() ? std::string() : m_undo.back().name;
}

std::string History::redoName() const
{
    return m_redo.empty() ? std::string() : m_redo.back().name;
}

void History::clear()
{
    m_undo.clear();
    m_redo.clear();
    m_open = false;
}

} // namespace simplicia::ui
