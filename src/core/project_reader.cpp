// Reading project files: the model section by section, every value checked where it is read
// (docs/project-format.md). Typed JSON access is in project_json.h, the syntax and message form in
// project_diagnostics.h.
#include "core/file_io.h"
#include "core/image.h"
#include "core/project_diagnostics.h"
#include "core/project_io.h"
#include "core/project_json.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <system_error>

namespace simplicia {
namespace {

using namespace project_json;

WeightKernel kernelAt(const Json& j, const std::string& path)
{
    objectAt(j, path);
    const std::string kindPath = childPath(path, "kind");
    const std::string& kindName = stringAt(required(j, path, "kind"), kindPath);
    KernelKind kind{};
    if (!parseKernelKind(kindName, kind)) {
        failAt(kindPath, "unknown kernel kind " + quote(kindName) + " (expected exp, hermite or beier-neely)");
    }
    std::vector<const char*> params;
    switch (kind) {
    case KernelKind::Exp:
        params = {"mu"};
        break;
    case KernelKind::Hermite:
        params = {"mu", "a"};
        break;
    case KernelKind::BeierNeely:
        params = {"a", "b", "p", "l"};
        break;
    }
    for (const auto& item : j.items()) {
        const std::string& key = item.key();
        if (key == "kind" || std::any_of(params.begin(), params.end(), [&](const char* p) { return key == p; })) {
            continue;
        }
        if (key == "mu" || key == "a" || key == "b" || key == "p" || key == "l") {
            failAt(path, "field " + quote(key) + " is not a parameter of kind " + quote(kindName) + " (it takes " +
                             joinNames(params) + ")");
        }
        failAt(path, "unknown field " + quote(key) + " (expected kind, " + joinNames(params) + ")");
    }
    // Missing parameters keep the kind's documented defaults.
    WeightKernel k = defaultKernel(kind);
    const std::pair<const char*, double*> slots[] = {{"mu", &k.mu}, {"a", &k.a}, {"b", &k.b}, {"p", &k.p}, {"l", &k.l}};
    for (const auto& [name, slot] : slots) {
        if (const Json* v = find(j, name)) {
            *slot = numberAt(*v, childPath(path, name));
        }
    }
    const std::string_view problem = validateKernel(k);
    if (!problem.empty()) {
        const std::string_view param = problem.substr(0, problem.find(' '));
        const bool named = std::any_of(params.begin(), params.end(), [&](const char* p) { return param == p; });
        failAt(named ? childPath(path, param) : path, std::string(problem));
    }
    return k;
}

// ---------------------------------------------------------------------------------------------------------------
// The project, section by section, in an order where every reference (image ids) is known before it is used.

class ProjectReader {
public:
    Project project;
    std::vector<std::pair<std::string, std::string>> warnings; ///< path, text

    void read(const Json& root)
    {
        if (!root.is_object()) {
            failAt("", "a project must be a JSON object, not " + typeName(root));
        }
        const Json* format = find(root, "format");
        if (format == nullptr) {
            failAt("format", "required field is missing (a Simplicia project has \"format\": \"simplicia\")");
        }
        if (!format->is_string() || format->get_ref<const std::string&>() != "simplicia") {
            failAt("format", "must be \"simplicia\", not " + shortDump(*format));
        }
        const std::int64_t version = integerAt(required(root, "", "version"), "version");
        if (version != 1) {
            failAt("version", "version " + std::to_string(version) +
                                  " is not supported (this Simplicia reads project files of version 1)");
        }
        checkFields(root, "",
                    {"format", "version", "canvas", "fps", "duration", "images", "defaults", "features", "blend"});

        if (const Json* c = find(root, "canvas")) {
            readCanvas(*c);
        }
        readTiming(root);
        readImages(root);
        defaultTimingFromVideo(root);
        if (const Json* d = find(root, "defaults")) {
            readDefaults(*d);
        }
        if (const Json* f = find(root, "features")) {
            readFeatures(*f);
        }
        if (const Json* b = find(root, "blend")) {
            readBlend(*b);
        }
    }

private:
    static int sideAt(const Json& j, const std::string& path)
    {
        const std::int64_t v = integerAt(j, path);
        if (v <= 0) {
            failAt(path, "must be a positive integer (pixels), not " + std::to_string(v));
        }
        if (v > kMaxSide) {
            failAt(path, std::to_string(v) + " px is over the limit of " + std::to_string(kMaxSide) + " px per side");
        }
        return static_cast<int>(v);
    }

    void readCanvas(const Json& j)
    {
        objectAt(j, "canvas");
        checkFields(j, "canvas", {"width", "height", "background"});
        Canvas c;
        c.width = sideAt(required(j, "canvas", "width"), "canvas.width");
        c.height = sideAt(required(j, "canvas", "height"), "canvas.height");
        const std::int64_t pixels = static_cast<std::int64_t>(c.width) * c.height;
        if (pixels > kMaxPixels) {
            failAt("canvas", std::to_string(c.width) + " x " + std::to_string(c.height) + " = " +
                                 std::to_string(pixels) + " pixels is over the limit of " + std::to_string(kMaxPixels) +
                                 " (16384 x 16384)");
        }
        if (const Json* bg = find(j, "background")) {
            if (!bg->is_array() || bg->size() != 4) {
                failAt("canvas.background",
                       "must be an array of 4 numbers [r, g, b, a] in 0..1, not " + shortDump(*bg));
            }
            for (std::size_t i = 0; i < 4; ++i) {
                const std::string p = indexPath("canvas.background", i);
                const double v = numberAt((*bg)[i], p);
                if (v < 0.0 || v > 1.0) {
                    failAt(p, formatNumber(v) + " is outside 0..1");
                }
                c.background[static_cast<glm::length_t>(i)] = v;
            }
        }
        project.canvas = c;
    }

    /// A project's fps and duration default to its first video's (the whole clip), when the file gives none.
    void defaultTimingFromVideo(const Json& root)
    {
        const auto first = std::find_if(project.images.begin(), project.images.end(),
                                        [](const ProjectImage& img) { return img.video.has_value(); });
        if (first == project.images.end()) {
            return;
        }
        const bool fpsGiven = find(root, "fps") != nullptr;
        if (!fpsGiven) {
            project.fps = first->video->fps;
        }
        if (find(root, "duration") == nullptr) {
            project.duration = static_cast<double>(first->video->frames - 1) / first->video->fps;
        }
        checkFrameCount();
    }

    void checkFrameCount() const
    {
        // N = round(duration * fps) + 1, checked in doubles so that a huge product cannot overflow an integer.
        const double frames = std::round(project.duration * project.fps) + 1.0;
        if (!(frames <= static_cast<double>(kMaxFrames))) {
            failAt("duration", formatNumber(project.duration) + " s at " + formatNumber(project.fps) + " fps is " +
                                   formatNumber(frames) + " frames, over the limit of " + std::to_string(kMaxFrames) +
                                   " frames");
        }
    }

    static VideoClip videoAt(const Json& j, const std::string& path)
    {
        objectAt(j, path);
        checkFields(j, path, {"fps", "frames", "width", "height", "lost"});
        VideoClip v;
        const std::string fpsPath = childPath(path, "fps");
        v.fps = numberAt(required(j, path, "fps"), fpsPath);
        if (!(v.fps > 0.0) || v.fps > 1000.0) {
            failAt(fpsPath,
                   "must be > 0 and at most 1000 (the footage's frames per second), not " + formatNumber(v.fps));
        }
        const std::string framesPath = childPath(path, "frames");
        v.frames = integerAt(required(j, path, "frames"), framesPath);
        if (v.frames < 1 || v.frames > kMaxFrames) {
            failAt(framesPath, "must be 1.." + std::to_string(kMaxFrames) + " (the footage's frame count), not " +
                                   std::to_string(v.frames));
        }
        v.width = sideAt(required(j, path, "width"), childPath(path, "width"));
        v.height = sideAt(required(j, path, "height"), childPath(path, "height"));
        if (static_cast<std::int64_t>(v.width) * v.height > kMaxPixels) {
            failAt(path, std::to_string(v.width) + " x " + std::to_string(v.height) + " is over the limit of " +
                             std::to_string(kMaxPixels) + " pixels");
        }
        if (const Json* l = find(j, "lost")) {
            const std::string lp = childPath(path, "lost");
            arrayAt(*l, lp);
            for (std::size_t k = 0; k < l->size(); ++k) {
                const std::string rp = indexPath(lp, k);
                const Json& r = arrayAt((*l)[k], rp);
                if (r.size() != 2) {
                    failAt(rp, "must be [first, last] (a range of frames), not " + shortDump(r));
                }
                const std::int64_t a = integerAt(r[0], indexPath(rp, 0));
                const std::int64_t b = integerAt(r[1], indexPath(rp, 1));
                if (a < 0 || b < a || b >= v.frames) {
                    failAt(rp, "frames " + std::to_string(a) + ".." + std::to_string(b) +
                                   " are not a range within the clip's " + std::to_string(v.frames) + " frames");
                }
                v.lost.emplace_back(a, b);
            }
        }
        return v;
    }

    void readTiming(const Json& root)
    {
        if (const Json* f = find(root, "fps")) {
            project.fps = numberAt(*f, "fps");
            if (!(project.fps > 0.0)) {
                failAt("fps", "must be > 0 (frames per second), not " + formatNumber(project.fps));
            }
        }
        if (const Json* d = find(root, "duration")) {
            project.duration = numberAt(*d, "duration");
            if (project.duration < 0.0) {
                failAt("duration", "must be >= 0 (seconds), not " + formatNumber(project.duration));
            }
        }
        checkFrameCount();
    }

    void readImages(const Json& root)
    {
        const Json* images = find(root, "images");
        if (images == nullptr) {
            failAt("images", "required field is missing (a project needs at least one image)");
        }
        arrayAt(*images, "images");
        if (images->empty()) {
            failAt("images", "a project needs at least one image");
        }
        for (std::size_t i = 0; i < images->size(); ++i) {
            const std::string path = indexPath("images", i);
            const Json& j = objectAt((*images)[i], path);
            checkFields(j, path, {"id", "path", "placement", "landmarks", "video"});
            ProjectImage img;
            const std::string idPath = childPath(path, "id");
            img.id = nonEmptyStringAt(required(j, path, "id"), idPath);
            const int previous = project.imageIndex(img.id);
            if (previous >= 0) {
                failAt(idPath, "duplicate image id " + quote(img.id) + " (images[" + std::to_string(previous) +
                                   "] has it too)");
            }
            const std::string filePath = childPath(path, "path");
            img.path = nonEmptyStringAt(required(j, path, "path"), filePath);
            if (img.path.find('\0') != std::string::npos) {
                failAt(filePath, "must not contain a NUL character");
            }
            if (const Json* p = find(j, "placement")) {
                img.placement = placementAt(*p, childPath(path, "placement"));
            }
            if (const Json* v = find(j, "video")) {
                img.video = videoAt(*v, childPath(path, "video"));
            }
            if (const Json* l = find(j, "landmarks")) {
                readLandmarks(*l, childPath(path, "landmarks"), img);
            }
            project.images.push_back(std::move(img));
        }
    }

    /// [[x, y], ...], or on a video image keyed over time: [{"t": 0, "points": [[x, y], ...]}, ...] with the same
    /// count in every key.
    static void readLandmarks(const Json& l, const std::string& path, ProjectImage& img)
    {
        const bool packed = isPacked(l, kPackedKeys);
        if (!packed) {
            arrayAt(l, path);
        }
        if (!packed && (l.empty() || !l[0].is_object())) {
            for (std::size_t k = 0; k < l.size(); ++k) {
                img.landmarks.push_back(coordinateAt(l[k], indexPath(path, k)));
            }
            return;
        }
        if (!img.video) {
            failAt(path, "landmarks keyed over time need a video image, and image " + quote(img.id) +
                             " is a still (give them as [[x, y], ...])");
        }
        std::size_t count = 0;
        img.landmarkKeys = pointKeysAt(l, path, [&count](const Json& points, const std::string& pp, std::size_t k) {
            std::vector<Vec2> out = pointListAt(points, pp);
            if (k == 0) {
                count = out.size();
            } else if (out.size() != count) {
                failAt(pp,
                       "has " + std::to_string(out.size()) + " points, but the first key has " + std::to_string(count));
            }
            return out;
        });
        img.landmarks = img.landmarkKeys.pointsCopy(0);
    }

    static Placement placementAt(const Json& j, const std::string& path)
    {
        objectAt(j, path);
        checkFields(j, path, {"scale", "rotate", "translate"});
        Placement p;
        if (const Json* s = find(j, "scale")) {
            const std::string sp = childPath(path, "scale");
            p.scale = numberAt(*s, sp);
            if (!(p.scale > 0.0)) {
                failAt(sp, "must be > 0, not " + formatNumber(p.scale));
            }
            if (p.scale > kMaxCoordinate) {
                failAt(sp, formatNumber(p.scale) + " is over the limit of 1e9");
            }
        }
        if (const Json* r = find(j, "rotate")) {
            const std::string rp = childPath(path, "rotate");
            p.rotate = numberAt(*r, rp);
            if (std::abs(p.rotate) > kMaxCoordinate) {
                failAt(rp, formatNumber(p.rotate) + " degrees is beyond the limit of 1e9");
            }
        }
        if (const Json* t = find(j, "translate")) {
            p.translate = coordinateAt(*t, childPath(path, "translate"));
        }
        return p;
    }

    void readDefaults(const Json& j)
    {
        objectAt(j, "defaults");
        checkFields(j, "defaults", {"weight", "mapping", "grid_spacing", "border"});
        Defaults& d = project.defaults;
        if (const Json* w = find(j, "weight")) {
            d.weight = kernelAt(*w, "defaults.weight");
        }
        if (const Json* m = find(j, "mapping")) {
            const std::string& s = stringAt(*m, "defaults.mapping");
            if (s == "forward") {
                d.mapping = Mapping::Forward;
            } else if (s == "inverse") {
                d.mapping = Mapping::Inverse;
            } else if (s == "flow") {
                d.mapping = Mapping::Flow;
            } else {
                failAt("defaults.mapping", "unknown mapping " + quote(s) + " (expected forward, inverse or flow)");
            }
        }
        if (const Json* g = find(j, "grid_spacing")) {
            d.gridSpacing = numberAt(*g, "defaults.grid_spacing");
            if (!(d.gridSpacing > 0.0)) {
                failAt("defaults.grid_spacing", "must be > 0, not " + formatNumber(d.gridSpacing));
            }
            if (d.gridSpacing < kMinGridSpacing) {
                failAt("defaults.grid_spacing",
                       formatNumber(d.gridSpacing) + " is finer than the minimum of 0.25 px (grid spacing >= 0.25)");
            }
        }
        if (const Json* b = find(j, "border")) {
            const std::string& s = stringAt(*b, "defaults.border");
            if (s == "clamp") {
                d.border = Border::Clamp;
            } else if (s == "transparent") {
                d.border = Border::Transparent;
            } else {
                failAt("defaults.border", "unknown border " + quote(s) + " (expected clamp or transparent)");
            }
        }
    }

    void readFeatures(const Json& features)
    {
        arrayAt(features, "features");
        for (std::size_t i = 0; i < features.size(); ++i) {
            const std::string path = indexPath("features", i);
            const Json& j = objectAt(features[i], path);
            checkFields(j, path, {"id", "kind", "group", "landmark_ids", "source", "target", "weight"});
            Feature f;
            const std::string idPath = childPath(path, "id");
            f.id = nonEmptyStringAt(required(j, path, "id"), idPath);
            for (std::size_t k = 0; k < project.features.size(); ++k) {
                if (project.features[k].id == f.id) {
                    failAt(idPath,
                           "duplicate feature id " + quote(f.id) + " (features[" + std::to_string(k) + "] has it too)");
                }
            }
            const std::string kindPath = childPath(path, "kind");
            const std::string& kind = stringAt(required(j, path, "kind"), kindPath);
            if (!parseSimplexKind(kind, f.kind)) {
                failAt(kindPath, "unknown kind " + quote(kind) + " (expected point, line or triangle)");
            }
            if (const Json* g = find(j, "group")) {
                f.group = stringAt(*g, childPath(path, "group"));
            }
            if (const Json* l = find(j, "landmark_ids")) {
                readLandmarkIds(*l, childPath(path, "landmark_ids"), f);
            }
            readSource(required(j, path, "source"), childPath(path, "source"), f);
            if (const Json* t = find(j, "target")) {
                readTarget(*t, childPath(path, "target"), f);
            }
            if (const Json* w = find(j, "weight")) {
                f.weight = kernelAt(*w, childPath(path, "weight"));
            }
            project.features.push_back(std::move(f));
        }
    }

    static void readLandmarkIds(const Json& j, const std::string& path, Feature& f)
    {
        arrayAt(j, path);
        const auto n = static_cast<std::size_t>(vertexCount(f.kind));
        if (j.size() != n) {
            failAt(path, "a " + std::string(simplexKindName(f.kind)) + " needs " + std::to_string(n) +
                             " landmark ids (one per vertex), got " + std::to_string(j.size()));
        }
        for (std::size_t k = 0; k < n; ++k) {
            const std::string p = indexPath(path, k);
            const std::int64_t v = integerAt(j[k], p);
            if (v < 0 || v > INT_MAX) {
                failAt(p, "landmark id " + std::to_string(v) + " is out of range (0.." + std::to_string(INT_MAX) + ")");
            }
            f.landmarkIds.push_back(static_cast<int>(v));
        }
    }

    void readSource(const Json& j, const std::string& path, Feature& f) const
    {
        objectAt(j, path);
        if (j.empty()) {
            failAt(path, "must name at least one image");
        }
        for (const auto& item : j.items()) {
            const std::string p = childPath(path, item.key());
            if (project.image(item.key()) == nullptr) {
                failAt(p, "unknown image " + quote(item.key()));
            }
            const Json& v = item.value();
            if (isPacked(v, kPackedKeys) || (v.is_array() && !v.empty() && v[0].is_object())) {
                readSourceKeys(v, p, item.key(), f);
                continue;
            }
            std::vector<Vec2> verts = verticesAt(v, p, f.kind);
            checkSource(verts, p, f.kind);
            f.source.emplace_back(item.key(), std::move(verts));
        }
    }

    static void checkSource(const std::vector<Vec2>& verts, const std::string& path, SimplexKind kind)
    {
        Simplex s;
        s.kind = kind;
        std::copy(verts.begin(), verts.end(), s.v.begin());
        const std::string_view problem = validateSource(s);
        if (!problem.empty()) {
            failAt(path, std::string(problem));
        }
    }

    /// The number of keys of a packed track (project_json.h, kPackedKeys).
    static std::size_t packedKeyCount(const Json& j)
    {
        const auto& bytes = j.get_binary();
        double perKey = 0.0;
        std::memcpy(&perKey, bytes.data(), sizeof perKey);
        return (bytes.size() / sizeof(double) - 1) / (1 + 2 * static_cast<std::size_t>(perKey));
    }

    /// Calls `each(index, t, points, key path)` for the keys of a packed track in order, `t` checked as timeAt
    /// checks it and `points` the key's points packed as a "points" array is.
    template <class Each>
    static void forEachPackedKey(const Json& j, const std::string& path, const Each& each)
    {
        const std::vector<double> v = packedValues(j);
        const auto perKey = static_cast<std::size_t>(v[0]);
        const std::size_t stride = 1 + 2 * perKey;
        double previous = 0.0;
        for (std::size_t i = 0, at = 1; at + stride <= v.size(); ++i, at += stride) {
            const std::string kp = indexPath(path, i);
            const double t = checkedTime(v[at], kp, i, previous);
            const Json points = packValues(std::span<const double>(v.data() + at + 1, 2 * perKey), kPackedPoints);
            each(i, t, points, kp);
            previous = t;
        }
    }

    /// Points keyed over time, [{"t": 0, "points": [...]}, ...] (a source or landmarks on a video image): times as
    /// for any track, each key's points read and checked by `pointsAt(json, path, key index)`, which also keeps
    /// their count the same in every key.
    template <class PointsAt>
    static PointKeys pointKeysAt(const Json& j, const std::string& path, const PointsAt& pointsAt)
    {
        PointKeys keys;
        if (isPacked(j, kPackedKeys)) {
            forEachPackedKey(j, path, [&](std::size_t i, double t, const Json& points, const std::string& kp) {
                const std::vector<Vec2> p = pointsAt(points, childPath(kp, "points"), i);
                if (i == 0) {
                    keys.reserve(packedKeyCount(j), p.size());
                }
                keys.push(t, p);
            });
            return keys;
        }
        for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string kp = indexPath(path, i);
            const Json& kj = objectAt(j[i], kp);
            checkFields(kj, kp, {"t", "points"});
            const double t = timeAt(kj, kp, i, i > 0 ? keys.back().t : 0.0);
            const std::vector<Vec2> points = pointsAt(required(kj, kp, "points"), childPath(kp, "points"), i);
            if (i == 0) {
                keys.reserve(j.size(), points.size());
            }
            keys.push(t, points);
        }
        return keys;
    }

    /// A source keyed over time: [{"t": 0, "points": [...]}, ...], on a video image only.
    void readSourceKeys(const Json& j, const std::string& path, const std::string& imageId, Feature& f) const
    {
        if (!project.image(imageId)->video) {
            failAt(path, "a source keyed over time needs a video image, and image " + quote(imageId) +
                             " is a still (give its vertices as [[x, y], ...])");
        }
        PointKeys keys = pointKeysAt(j, path, [&](const Json& points, const std::string& pp, std::size_t) {
            std::vector<Vec2> verts = verticesAt(points, pp, f.kind);
            checkSource(verts, pp, f.kind);
            return verts;
        });
        f.setSourceKeys(imageId, std::move(keys));
    }

    void readTarget(const Json& j, const std::string& path, Feature& f)
    {
        if (isPacked(j, kPackedKeys)) {
            // Keys of points alone: linear, vertex motion, no spin (the defaults of a key without those fields).
            f.target.reserve(packedKeyCount(j));
            forEachPackedKey(j, path, [&](std::size_t, double t, const Json& points, const std::string& kp) {
                GeometryKey key;
                key.t = t;
                key.points = verticesAt(points, childPath(kp, "points"), f.kind);
                f.target.push_back(std::move(key));
            });
        } else {
            readTargetKeys(j, path, f);
        }
        if (f.kind == SimplexKind::Triangle) {
            warnReflections(path, f);
        }
    }

    void readTargetKeys(const Json& j, const std::string& path, Feature& f)
    {
        arrayAt(j, path);
        if (j.empty()) {
            failAt(path, "must have at least one key (leave `target` out to make the feature an anchor)");
        }
        f.target.reserve(j.size()); // a track keyed on every frame of a long clip: no room to spare
        for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string kp = indexPath(path, i);
            const Json& kj = objectAt(j[i], kp);
            checkFields(kj, kp, {"t", "points", "from", "interp", "motion", "spin"});
            GeometryKey key;
            key.t = timeAt(kj, kp, i, i > 0 ? f.target.back().t : 0.0);
            const Json* points = find(kj, "points");
            const Json* from = find(kj, "from");
            if (points != nullptr && from != nullptr) {
                failAt(kp, "has both \"points\" and \"from\" (give one)");
            }
            if (points == nullptr && from == nullptr) {
                failAt(kp, "needs \"points\" or \"from\"");
            }
            if (points != nullptr) {
                key.points = verticesAt(*points, childPath(kp, "points"), f.kind);
            } else {
                const std::string fp = childPath(kp, "from");
                key.from = nonEmptyStringAt(*from, fp);
                if (project.image(key.from) == nullptr) {
                    failAt(fp, "unknown image " + quote(key.from));
                }
                if (f.sourceOn(key.from) == nullptr) {
                    failAt(fp, "feature " + quote(f.id) + " has no source on image " + quote(key.from));
                }
            }
            if (const Json* in = find(kj, "interp")) {
                key.interp = interpAt(*in, childPath(kp, "interp"));
            }
            if (const Json* m = find(kj, "motion")) {
                const std::string mp = childPath(kp, "motion");
                const std::string& s = stringAt(*m, mp);
                if (s == "vertex") {
                    key.motion = Motion::Vertex;
                } else if (s == "rigid") {
                    if (f.kind == SimplexKind::Point) {
                        failAt(mp,
                               "motion \"rigid\" needs a line or a triangle; feature " + quote(f.id) + " is a point");
                    }
                    key.motion = Motion::Rigid;
                } else {
                    failAt(mp, "unknown motion " + quote(s) + " (expected vertex or rigid)");
                }
            }
            if (const Json* s = find(kj, "spin")) {
                const std::string sp = childPath(kp, "spin");
                const std::int64_t spin = integerAt(*s, sp);
                if (std::abs(spin) > kMaxSpin) {
                    failAt(sp, "spin " + std::to_string(spin) + " is beyond the limit of +-" +
                                   std::to_string(kMaxSpin) + " turns");
                }
                key.spin = static_cast<int>(spin);
            }
            f.target.push_back(std::move(key));
        }
    }

    /// A key's triangle on the canvas: its points, or its image's source carried by that image's placement.
    std::vector<Vec2> canvasVertices(const GeometryKey& key, const Feature& f) const
    {
        if (key.from.empty()) {
            return key.points;
        }
        const Placement placement = project.image(key.from)->placement.value_or(Placement{});
        std::vector<Vec2> out = *f.sourceOn(key.from);
        for (Vec2& v : out) {
            v = placement.apply(v);
        }
        return out;
    }

    void warnReflections(const std::string& path, const Feature& f)
    {
        for (std::size_t i = 1; i < f.target.size(); ++i) {
            if (f.target[i].motion != Motion::Rigid) {
                continue;
            }
            const std::vector<Vec2> a = canvasVertices(f.target[i - 1], f);
            const std::vector<Vec2> b = canvasVertices(f.target[i], f);
            const double sa = signedArea2(a[0], a[1], a[2]);
            const double sb = signedArea2(b[0], b[1], b[2]);
            if ((sa > 0.0 && sb < 0.0) || (sa < 0.0 && sb > 0.0)) {
                warnings.emplace_back(indexPath(path, i),
                                      "motion \"rigid\" between triangles of opposite orientation (a reflection): "
                                      "this segment falls back to vertex motion");
            }
        }
    }

    void readBlend(const Json& j)
    {
        arrayAt(j, "blend");
        for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string kp = indexPath("blend", i);
            const Json& kj = objectAt(j[i], kp);
            checkFields(kj, kp, {"t", "weights", "interp"});
            BlendKey key;
            key.t = timeAt(kj, kp, i, i > 0 ? project.blend.back().t : 0.0);
            const std::string wp = childPath(kp, "weights");
            const Json& weights = objectAt(required(kj, kp, "weights"), wp);
            double sum = 0.0;
            for (const auto& item : weights.items()) {
                const std::string p = childPath(wp, item.key());
                if (project.image(item.key()) == nullptr) {
                    failAt(p, "unknown image " + quote(item.key()));
                }
                const double w = numberAt(item.value(), p);
                if (w < 0.0) {
                    failAt(p, "weight " + formatNumber(w) + " is negative (weights are >= 0)");
                }
                if (w > kMaxBlendWeight) {
                    failAt(p, "weight " + formatNumber(w) + " is over the limit of 1e9");
                }
                sum += w;
                key.weights.emplace_back(item.key(), w);
            }
            if (!(sum > 0.0)) {
                failAt(wp, "all weights are 0 (at least one image must weigh more than 0)");
            }
            if (const Json* in = find(kj, "interp")) {
                key.interp = interpAt(*in, childPath(kp, "interp"));
            }
            project.blend.push_back(std::move(key));
        }
    }
};

} // namespace

Expected<LoadResult> parseProject(std::string_view json, const std::string& fileName)
{
    auto root = parseJson(json, fileName);
    if (!root) {
        return std::unexpected(root.error());
    }
    ProjectReader reader;
    try {
        reader.read(*root);
    } catch (const Failure& f) {
        return fail(errorMessage(fileName, f));
    } catch (const Json::exception& e) {
        // Not expected (every access is type-checked first); kept so that no exception leaves the loader.
        return fail(fileName + ": " + parseErrorText(e.what()));
    }
    LoadResult result;
    result.project = std::move(reader.project);
    for (const auto& [path, text] : reader.warnings) {
        result.warnings.push_back(errorMessage(fileName, Failure{path, text}));
    }
    return result;
}

Expected<LoadResult> loadProject(const std::filesystem::path& path)
{
    auto text = readInputFile(path, kProjectInput);
    if (!text) {
        return std::unexpected(text.error());
    }
    const std::string name = path.string();
    Expected<LoadResult> result = parseProject(*text, name);
    if (result) {
        std::error_code ec;
        std::filesystem::path absolute = std::filesystem::absolute(path, ec);
        if (ec) {
            absolute = path;
        }
        result->project.baseDir = absolute.lexically_normal().parent_path();
    }
    return result;
}

} // namespace simplicia
