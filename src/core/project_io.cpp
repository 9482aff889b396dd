#include "core/project_io.h"

#include "core/file_io.h"
#include "core/image.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <system_error>
#include <unordered_set>

namespace simplicia {
namespace {

// ordered_json keeps the file's key order, which the model relies on (source entries, blend weights) and which
// makes saved files follow the format's order.
using Json = nlohmann::ordered_json;

// Limits beyond those of project.h / image.h (documented in docs/project-format.md).
constexpr double kMaxCoordinate = 1e9;  // |x|, |y| of any coordinate, translate; also scale and |rotate|
constexpr double kMaxBlendWeight = 1e9; // keeps the sum of a key's weights finite
constexpr double kMinGridSpacing = 0.25;
constexpr std::int64_t kMaxSpin = 1000000;
constexpr double kMaxExactInteger = 9007199254740992.0; // 2^53
constexpr std::size_t kLineWidth = 100;                 // serializer: containers that fit stay on one line
// Arrays/objects nested deeper than this are refused before parsing: a version-1 project nests 5 deep, and the
// duplicate-key pass keeps one path per open level (quadratic time and memory for a 100000-deep document).
constexpr std::size_t kMaxNestingDepth = 256;

/// A validation failure: where (JSON path, empty for the top level) and what. Thrown inside this file only and
/// turned into an Error by parseProject, so the checks read top to bottom.
struct Failure {
    std::string path;
    std::string what;
};

[[noreturn]] void failAt(const std::string& path, std::string what)
{
    throw Failure{path, std::move(what)};
}

std::string quote(std::string_view s)
{
    return Json(std::string(s)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

/// A JSON value as it appears in a message: compact, ASCII, one line, cut when long.
std::string shortDump(const Json& j)
{
    std::string s = j.dump(-1, ' ', true, Json::error_handler_t::replace);
    if (s.size() > 40) {
        s.resize(37);
        s += "...";
    }
    return s;
}

/// Integral values are written as integers ("fps": 30, not 30.0); others in nlohmann's round-trip form.
Json jsonNumber(double v)
{
    if (std::isfinite(v) && v == std::trunc(v) && std::abs(v) <= kMaxExactInteger) {
        return Json(static_cast<std::int64_t>(v));
    }
    return Json(v);
}

std::string formatNumber(double v)
{
    if (std::isnan(v)) {
        return "nan";
    }
    if (std::isinf(v)) {
        return v > 0 ? "inf" : "-inf";
    }
    return jsonNumber(v).dump();
}

bool isPlainKey(std::string_view key)
{
    if (key.empty()) {
        return false;
    }
    return std::all_of(key.begin(), key.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
}

std::string childPath(const std::string& path, std::string_view key)
{
    if (isPlainKey(key)) {
        return path.empty() ? std::string(key) : path + "." + std::string(key);
    }
    return path + "[" + quote(key) + "]";
}

std::string indexPath(const std::string& path, std::size_t i)
{
    return path + "[" + std::to_string(i) + "]";
}

std::string typeName(const Json& j)
{
    if (j.is_null()) {
        return "null";
    }
    const std::string name = j.type_name();
    return (name == "array" || name == "object") ? "an " + name : "a " + name;
}

// ---------------------------------------------------------------------------------------------------------------
// Typed access. Each either returns the value or fails at `path`.

const Json& objectAt(const Json& j, const std::string& path)
{
    if (!j.is_object()) {
        failAt(path, "must be an object, not " + typeName(j));
    }
    return j;
}

const Json& arrayAt(const Json& j, const std::string& path)
{
    if (!j.is_array()) {
        failAt(path, "must be an array, not " + typeName(j));
    }
    return j;
}

const Json* find(const Json& obj, const char* key)
{
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
}

const Json& required(const Json& obj, const std::string& path, const char* key)
{
    const Json* j = find(obj, key);
    if (j == nullptr) {
        failAt(childPath(path, key), "required field is missing");
    }
    return *j;
}

template <class Names>
std::string joinNames(const Names& names)
{
    std::string s;
    for (const char* n : names) {
        s += s.empty() ? "" : ", ";
        s += n;
    }
    return s;
}

void checkFields(const Json& obj, const std::string& path, std::initializer_list<const char*> allowed)
{
    for (const auto& item : obj.items()) {
        const bool known =
            std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return item.key() == a; });
        if (!known) {
            failAt(path, "unknown field " + quote(item.key()) + " (expected " + joinNames(allowed) + ")");
        }
    }
}

double numberAt(const Json& j, const std::string& path)
{
    if (!j.is_number()) {
        failAt(path, "must be a number, not " + typeName(j));
    }
    const double v = j.get<double>();
    if (!std::isfinite(v)) {
        failAt(path, "is not a finite number (" + formatNumber(v) + ")");
    }
    return v;
}

std::int64_t integerAt(const Json& j, const std::string& path)
{
    if (j.is_number_unsigned()) {
        const auto u = j.get<std::uint64_t>();
        if (u > static_cast<std::uint64_t>(kMaxExactInteger)) {
            failAt(path, "integer " + j.dump() + " is out of range");
        }
        return static_cast<std::int64_t>(u);
    }
    if (j.is_number_integer()) {
        const auto v = j.get<std::int64_t>();
        if (std::abs(static_cast<double>(v)) > kMaxExactInteger) {
            failAt(path, "integer " + j.dump() + " is out of range");
        }
        return v;
    }
    const double v = numberAt(j, path);
    if (v != std::trunc(v)) {
        failAt(path, "must be an integer, not " + formatNumber(v));
    }
    if (std::abs(v) > kMaxExactInteger) {
        failAt(path, "integer " + formatNumber(v) + " is out of range");
    }
    return static_cast<std::int64_t>(v);
}

const std::string& stringAt(const Json& j, const std::string& path)
{
    if (!j.is_string()) {
        failAt(path, "must be a string, not " + typeName(j));
    }
    return j.get_ref<const std::string&>();
}

const std::string& nonEmptyStringAt(const Json& j, const std::string& path)
{
    const std::string& s = stringAt(j, path);
    if (s.empty()) {
        failAt(path, "must not be empty");
    }
    return s;
}

Vec2 coordinateAt(const Json& j, const std::string& path)
{
    if (!j.is_array() || j.size() != 2) {
        failAt(path, "must be a coordinate [x, y], not " + shortDump(j));
    }
    Vec2 v;
    for (std::size_t i = 0; i < 2; ++i) {
        const std::string p = indexPath(path, i);
        const double c = numberAt(j[i], p);
        if (std::abs(c) > kMaxCoordinate) {
            failAt(p, formatNumber(c) + " is beyond the coordinate limit of 1e9 px");
        }
        v[static_cast<glm::length_t>(i)] = c;
    }
    return v;
}

std::vector<Vec2> verticesAt(const Json& j, const std::string& path, SimplexKind kind)
{
    arrayAt(j, path);
    const auto n = static_cast<std::size_t>(vertexCount(kind));
    if (j.size() != n) {
        failAt(path, "a " + std::string(simplexKindName(kind)) + " needs " + std::to_string(n) +
                         (n == 1 ? " vertex" : " vertices") + " [x, y], got " + std::to_string(j.size()));
    }
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < n; ++i) {
        out.push_back(coordinateAt(j[i], indexPath(path, i)));
    }
    return out;
}

double timeAt(const Json& key, const std::string& path, std::size_t index, double previous)
{
    const std::string p = childPath(path, "t");
    const double t = numberAt(required(key, path, "t"), p);
    if (t < 0.0) {
        failAt(p, "key time " + formatNumber(t) + " is negative (times are >= 0 seconds)");
    }
    if (index > 0 && !(t > previous)) {
        failAt(p, "key time " + formatNumber(t) + " is not after the previous key's " + formatNumber(previous) +
                      " (times must strictly increase)");
    }
    return t;
}

Interp interpAt(const Json& j, const std::string& path)
{
    const std::string& s = stringAt(j, path);
    for (Interp i : {Interp::Linear, Interp::Smooth, Interp::Ease, Interp::Hold}) {
        if (s == interpName(i)) {
            return i;
        }
    }
    failAt(path, "unknown interp " + quote(s) + " (expected linear, smooth, ease or hold)");
}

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
                failAt("canvas.background", "must be an array of 4 numbers [r, g, b, a] in 0..1, not " + shortDump(*bg));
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
        // N = round(duration * fps) + 1, checked in doubles so that a huge product cannot overflow an integer.
        const double frames = std::round(project.duration * project.fps) + 1.0;
        if (!(frames <= static_cast<double>(kMaxFrames))) {
            failAt("duration", formatNumber(project.duration) + " s at " + formatNumber(project.fps) + " fps is " +
                                   formatNumber(frames) + " frames, over the limit of " + std::to_string(kMaxFrames) +
                                   " frames");
        }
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
            checkFields(j, path, {"id", "path", "placement", "landmarks"});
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
            if (const Json* l = find(j, "landmarks")) {
                const std::string lp = childPath(path, "landmarks");
                arrayAt(*l, lp);
                for (std::size_t k = 0; k < l->size(); ++k) {
                    img.landmarks.push_back(coordinateAt((*l)[k], indexPath(lp, k)));
                }
            }
            project.images.push_back(std::move(img));
        }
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
                    failAt(idPath, "duplicate feature id " + quote(f.id) + " (features[" + std::to_string(k) +
                                       "] has it too)");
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
            std::vector<Vec2> verts = verticesAt(item.value(), p, f.kind);
            Simplex s;
            s.kind = f.kind;
            std::copy(verts.begin(), verts.end(), s.v.begin());
            const std::string_view problem = validateSource(s);
            if (!problem.empty()) {
                failAt(p, std::string(problem));
            }
            f.source.emplace_back(item.key(), std::move(verts));
        }
    }

    void readTarget(const Json& j, const std::string& path, Feature& f)
    {
        arrayAt(j, path);
        if (j.empty()) {
            failAt(path, "must have at least one key (leave `target` out to make the feature an anchor)");
        }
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
                        failAt(mp, "motion \"rigid\" needs a line or a triangle; feature " + quote(f.id) +
                                       " is a point");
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
        if (f.kind == SimplexKind::Triangle) {
            warnReflections(path, f);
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

// ---------------------------------------------------------------------------------------------------------------
// JSON syntax: duplicate keys and error positions.

/// Tracks the JSON path during parsing so that a duplicate key (which nlohmann would silently overwrite) can be
/// reported with its object's path. The DOM callback gives no byte position, hence path, not line:column.
class DuplicateKeyFinder {
public:
    std::optional<Failure> duplicate;

    bool handle(Json::parse_event_t event, const Json& parsed)
    {
        switch (event) {
        case Json::parse_event_t::object_start:
        case Json::parse_event_t::array_start: {
            std::string path = elementPath();
            m_frames.push_back(Frame{event == Json::parse_event_t::array_start, 0, {}, std::move(path), {}});
            break;
        }
        case Json::parse_event_t::object_end:
        case Json::parse_event_t::array_end:
            if (!m_frames.empty()) {
                m_frames.pop_back();
            }
            break;
        case Json::parse_event_t::key:
            if (!m_frames.empty() && parsed.is_string()) {
                Frame& top = m_frames.back();
                top.key = parsed.get_ref<const std::string&>();
                if (!top.keys.insert(top.key).second && !duplicate) {
                    duplicate = Failure{top.path, "duplicate field " + quote(top.key)};
                }
            }
            break;
        case Json::parse_event_t::value:
            if (!m_frames.empty() && m_frames.back().array) {
                ++m_frames.back().next;
            }
            break;
        }
        return true;
    }

    /// The path of the value being parsed now (nlohmann fails on an overflowing number before reporting it).
    std::string currentPath() const
    {
        if (m_frames.empty()) {
            return {};
        }
        const Frame& top = m_frames.back();
        return top.array ? indexPath(top.path, top.next) : childPath(top.path, top.key);
    }

private:
    struct Frame {
        bool array = false;
        std::size_t next = 0; ///< index of the next element (arrays)
        std::string key;      ///< last key read (objects)
        std::string path;
        std::unordered_set<std::string> keys;
    };
    std::vector<Frame> m_frames;

    std::string elementPath()
    {
        if (m_frames.empty()) {
            return {};
        }
        Frame& top = m_frames.back();
        return top.array ? indexPath(top.path, top.next++) : childPath(top.path, top.key);
    }
};

/// nlohmann's message without its "[json.exception...] parse error at line L, column C: " prefix, made one line
/// of printable ASCII (invalid UTF-8 shows up in "last read: ..." otherwise).
std::string parseErrorText(const std::string& what)
{
    std::size_t start = 0;
    const std::size_t column = what.find("column ");
    if (column != std::string::npos) {
        const std::size_t colon = what.find(": ", column);
        if (colon != std::string::npos) {
            start = colon + 2;
        }
    }
    std::string out;
    for (std::size_t i = start; i < what.size(); ++i) {
        const auto c = static_cast<unsigned char>(what[i]);
        if (c < 0x20 || c >= 0x7f) {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    return out;
}

/// 1-based line and column (in bytes) of the character nlohmann stopped at; `byte` counts characters read.
std::pair<std::size_t, std::size_t> lineColumn(std::string_view text, std::size_t byte)
{
    const std::size_t offset = std::min(byte == 0 ? 0 : byte - 1, text.size());
    std::size_t line = 1;
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') {
            ++line;
            lineStart = i + 1;
        }
    }
    return {line, offset - lineStart + 1};
}

/// The 1-based byte offset of the bracket that opens nesting level kMaxNestingDepth + 1, or 0 if there is none.
/// Skips strings (with their escapes); everything else about the syntax is left to the parser.
std::size_t tooDeepAt(std::string_view text)
{
    std::size_t depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\') {
                ++i;
            } else if (c == '"') {
                inString = false;
            }
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxNestingDepth) {
                return i + 1;
            }
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return 0;
}

std::string errorMessage(const std::string& fileName, const Failure& f)
{
    return f.path.empty() ? fileName + ": " + f.what : fileName + ": " + f.path + ": " + f.what;
}

// ---------------------------------------------------------------------------------------------------------------
// Writing.

Json pointJson(Vec2 p)
{
    return Json::array({jsonNumber(p.x), jsonNumber(p.y)});
}

Json verticesJson(const std::vector<Vec2>& verts)
{
    Json a = Json::array();
    for (Vec2 v : verts) {
        a.push_back(pointJson(v));
    }
    return a;
}

Json kernelJson(const WeightKernel& k)
{
    Json j = Json::object();
    j["kind"] = std::string(kernelName(k.kind));
    switch (k.kind) {
    case KernelKind::Exp:
        j["mu"] = jsonNumber(k.mu);
        break;
    case KernelKind::Hermite:
        j["mu"] = jsonNumber(k.mu);
        j["a"] = jsonNumber(k.a);
        break;
    case KernelKind::BeierNeely:
        j["a"] = jsonNumber(k.a);
        j["b"] = jsonNumber(k.b);
        j["p"] = jsonNumber(k.p);
        j["l"] = jsonNumber(k.l);
        break;
    }
    return j;
}

Json projectJson(const Project& project)
{
    Json root = Json::object();
    root["format"] = "simplicia";
    root["version"] = 1;
    if (project.canvas) {
        const Canvas& c = *project.canvas;
        Json bg = Json::array();
        for (glm::length_t i = 0; i < 4; ++i) {
            bg.push_back(jsonNumber(c.background[i]));
        }
        root["canvas"] = Json{{"width", c.width}, {"height", c.height}, {"background", bg}};
    }
    root["fps"] = jsonNumber(project.fps);
    root["duration"] = jsonNumber(project.duration);

    Json images = Json::array();
    for (const ProjectImage& img : project.images) {
        Json j = Json::object();
        j["id"] = img.id;
        j["path"] = img.path;
        if (img.placement) {
            const Placement& p = *img.placement;
            j["placement"] = Json{
                {"scale", jsonNumber(p.scale)}, {"rotate", jsonNumber(p.rotate)}, {"translate", pointJson(p.translate)}};
        }
        if (!img.landmarks.empty()) {
            j["landmarks"] = verticesJson(img.landmarks);
        }
        images.push_back(std::move(j));
    }
    root["images"] = std::move(images);

    const Defaults& d = project.defaults;
    root["defaults"] = Json{{"weight", kernelJson(d.weight)},
                            {"mapping", std::string(mappingName(d.mapping))},
                            {"grid_spacing", jsonNumber(d.gridSpacing)},
                            {"border", std::string(borderName(d.border))}};

    Json features = Json::array();
    for (const Feature& f : project.features) {
        Json j = Json::object();
        j["id"] = f.id;
        j["kind"] = std::string(simplexKindName(f.kind));
        if (!f.group.empty()) {
            j["group"] = f.group;
        }
        if (!f.landmarkIds.empty()) {
            j["landmark_ids"] = f.landmarkIds;
        }
        Json source = Json::object();
        for (const auto& [id, verts] : f.source) {
            source[id] = verticesJson(verts);
        }
        j["source"] = std::move(source);
        if (!f.target.empty()) {
            Json target = Json::array();
            for (const GeometryKey& key : f.target) {
                Json k = Json::object();
                k["t"] = jsonNumber(key.t);
                if (!key.from.empty()) {
                    k["from"] = key.from;
                } else {
                    k["points"] = verticesJson(key.points);
                }
                if (key.interp != Interp::Linear) {
                    k["interp"] = std::string(interpName(key.interp));
                }
                if (key.motion != Motion::Vertex) {
                    k["motion"] = std::string(motionName(key.motion));
                }
                if (key.spin != 0) {
                    k["spin"] = key.spin;
                }
                target.push_back(std::move(k));
            }
            j["target"] = std::move(target);
        }
        if (f.weight) {
            j["weight"] = kernelJson(*f.weight);
        }
        features.push_back(std::move(j));
    }
    root["features"] = std::move(features);

    Json blend = Json::array();
    for (const BlendKey& key : project.blend) {
        Json k = Json::object();
        k["t"] = jsonNumber(key.t);
        Json weights = Json::object();
        for (const auto& [id, w] : key.weights) {
            weights[id] = jsonNumber(w);
        }
        k["weights"] = std::move(weights);
        if (key.interp != Interp::Linear) {
            k["interp"] = std::string(interpName(key.interp));
        }
        blend.push_back(std::move(k));
    }
    root["blend"] = std::move(blend);
    return root;
}

std::string scalarText(const Json& j)
{
    return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

/// One line, with a space after ':' and ','.
void writeCompact(std::string& out, const Json& j)
{
    if (j.is_object()) {
        out += '{';
        bool first = true;
        for (const auto& item : j.items()) {
            out += first ? "" : ", ";
            first = false;
            out += quote(item.key());
            out += ": ";
            writeCompact(out, item.value());
        }
        out += '}';
    } else if (j.is_array()) {
        out += '[';
        for (std::size_t i = 0; i < j.size(); ++i) {
            out += i == 0 ? "" : ", ";
            writeCompact(out, j[i]);
        }
        out += ']';
    } else {
        out += scalarText(j);
    }
}

/// Two-space indentation; a container stays on one line when that line fits in kLineWidth columns, so
/// coordinates, key objects and short vertex lists read like the format's example. Deterministic, so saving a
/// loaded file again gives the same bytes.
void writePretty(std::string& out, const Json& j, std::size_t indent, std::size_t column, bool topLevel)
{
    if (!j.is_structured()) {
        out += scalarText(j);
        return;
    }
    if (!topLevel) {
        std::string compact;
        writeCompact(compact, j);
        if (column + compact.size() <= kLineWidth || j.empty()) {
            out += compact;
            return;
        }
    }
    const std::string pad(indent + 2, ' ');
    out += j.is_object() ? "{\n" : "[\n";
    std::size_t n = 0;
    for (const auto& item : j.items()) {
        out += pad;
        std::size_t col = pad.size();
        if (j.is_object()) {
            const std::string key = quote(item.key()) + ": ";
            out += key;
            col += key.size();
        }
        writePretty(out, item.value(), indent + 2, col, false);
        out += ++n < j.size() ? ",\n" : "\n";
    }
    out += std::string(indent, ' ');
    out += j.is_object() ? '}' : ']';
}

} // namespace

Expected<LoadResult> parseProject(std::string_view json, const std::string& fileName)
{
    if (const std::size_t byte = tooDeepAt(json); byte != 0) {
        const auto [line, column] = lineColumn(json, byte);
        return fail(fileName + ":" + std::to_string(line) + ":" + std::to_string(column) +
                    ": invalid JSON: arrays and objects nested more than " + std::to_string(kMaxNestingDepth) +
                    " deep");
    }
    DuplicateKeyFinder duplicates;
    Json root;
    try {
        root = Json::parse(
            json.data(), json.data() + json.size(),
            [&duplicates](int /*depth*/, Json::parse_event_t event, Json& parsed) {
                return duplicates.handle(event, parsed);
            },
            /*allow_exceptions=*/true, /*ignore_comments=*/false);
    } catch (const Json::parse_error& e) {
        if (duplicates.duplicate) {
            return fail(errorMessage(fileName, *duplicates.duplicate));
        }
        const auto [line, column] = lineColumn(json, e.byte);
        return fail(fileName + ":" + std::to_string(line) + ":" + std::to_string(column) +
                    ": invalid JSON: " + parseErrorText(e.what()));
    } catch (const Json::out_of_range& e) {
        // 3.11 rejects a literal such as 1e999 ("number overflow parsing '1e999'") without a byte position.
        if (duplicates.duplicate) {
            return fail(errorMessage(fileName, *duplicates.duplicate));
        }
        std::string what = parseErrorText(e.what());
        what = what.substr(std::min(what.find("] ") + 2, what.size()));
        return fail(errorMessage(fileName, Failure{duplicates.currentPath(), "is not a finite number (" + what + ")"}));
    } catch (const Json::exception& e) {
        return fail(fileName + ": invalid JSON: " + parseErrorText(e.what()));
    }
    if (duplicates.duplicate) {
        return fail(errorMessage(fileName, *duplicates.duplicate));
    }

    ProjectReader reader;
    try {
        reader.read(root);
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

std::string serializeProject(const Project& project)
{
    std::string out;
    writePretty(out, projectJson(project), 0, 0, true);
    out += '\n';
    return out;
}

Expected<void> saveProject(const Project& project, const std::filesystem::path& path)
{
    const std::string text = serializeProject(project);
    const auto failed = [&](const Error& e) {
        return fail(path.string() + ": cannot write project file (" + e.message + ")");
    };
    auto file = AtomicFile::create(path);
    if (!file) {
        return failed(file.error());
    }
    if (auto written = file->write(text); !written) {
        return failed(written.error());
    }
    if (auto committed = file->commit(); !committed) {
        return failed(committed.error());
    }
    return {};
}

} // namespace simplicia
