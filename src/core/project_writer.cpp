// Writing project files: the model as JSON in the format's key order, laid out by the rules of
// docs/project-format.md ("Saving"), saved through an AtomicFile.
#include "core/file_io.h"
#include "core/project_io.h"
#include "core/project_json.h"

#include <cstddef>
#include <string>

namespace simplicia {
namespace {

using namespace project_json;

constexpr std::size_t kLineWidth = 100; // containers that fit on a line of this many columns stay on one line

Json pointJson(Vec2 p)
{
    return Json::array({jsonNumber(p.x), jsonNumber(p.y)});
}

Json verticesJson(std::span<const Vec2> verts)
{
    Json a = Json::array();
    for (Vec2 v : verts) {
        a.push_back(pointJson(v));
    }
    return a;
}

/// Points keyed over time (a source or landmarks on a video image): [{"t": ..., "points": [...]}, ...].
Json pointKeysJson(const PointKeys& keys)
{
    Json a = Json::array();
    for (const PointKeys::Key key : keys) {
        a.push_back(Json{{"t", jsonNumber(key.t)}, {"points", verticesJson(key.points)}});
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
            j["placement"] = Json{{"scale", jsonNumber(p.scale)},
                                  {"rotate", jsonNumber(p.rotate)},
                                  {"translate", pointJson(p.translate)}};
        }
        if (img.video) {
            const VideoClip& v = *img.video;
            Json video{{"fps", jsonNumber(v.fps)}, {"frames", v.frames}, {"width", v.width}, {"height", v.height}};
            if (!v.lost.empty()) {
                Json lost = Json::array();
                for (const auto& [a, b] : v.lost) {
                    lost.push_back(Json::array({a, b}));
                }
                video["lost"] = std::move(lost);
            }
            j["video"] = std::move(video);
        }
        if (!img.landmarkKeys.empty()) {
            j["landmarks"] = pointKeysJson(img.landmarkKeys);
        } else if (!img.landmarks.empty()) {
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
            if (const PointKeys* keys = f.sourceKeysOn(id)) {
                source[id] = pointKeysJson(*keys);
            } else {
                source[id] = verticesJson(verts);
            }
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
