#include "core/project_diagnostics.h"

#include <algorithm>
#include <optional>
#include <unordered_set>
#include <utility>

namespace simplicia::project_json {

namespace {

/// Tracks the JSON path during parsing so that a duplicate key (which nlohmann would silently overwrite) can be
/// reported with its object's path. The DOM callback gives no byte position, hence path, not line:column.
class DuplicateKeyFinder {
public:
    std::optional<Failure> duplicate;

    bool handle(Json::parse_event_t event, Json& parsed)
    {
        switch (event) {
        case Json::parse_event_t::object_start:
        case Json::parse_event_t::array_start: {
            std::string path = elementPath();
            m_frames.push_back(Frame{event == Json::parse_event_t::array_start, 0, {}, std::move(path), {}});
            break;
        }
        case Json::parse_event_t::array_end:
            pack(parsed);
            if (!m_frames.empty()) {
                m_frames.pop_back();
            }
            break;
        case Json::parse_event_t::object_end:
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
    /// Whether frames [0, n) lead to a track of keyed points: images[i].landmarks, features[i].target or
    /// features[i].source.<image>.
    bool isPointTrack(std::size_t n) const
    {
        if (n < 4 || n > 5 || m_frames[0].array || !m_frames[1].array || m_frames[2].array || !m_frames[n - 1].array) {
            return false;
        }
        const std::string& section = m_frames[0].key;
        const std::string& field = m_frames[2].key;
        if (n == 4) {
            return (section == "images" && field == "landmarks") || (section == "features" && field == "target");
        }
        return section == "features" && field == "source" && !m_frames[3].array;
    }

    /// Packs the array just parsed where the reader expects keyed points (project_json.h, kPackedPoints).
    void pack(Json& parsed) const
    {
        const std::size_t n = m_frames.size();
        if (!parsed.is_array() || parsed.empty()) {
            return;
        }
        if (isPointTrack(n)) {
            packKeys(parsed);
        } else if (n >= 6 && !m_frames[n - 2].array && m_frames[n - 2].key == "points" && isPointTrack(n - 2)) {
            packPoints(parsed);
        }
    }

    static void packPoints(Json& a)
    {
        std::vector<double> values;
        values.reserve(2 * a.size());
        for (const Json& p : a) {
            if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
                return;
            }
            values.push_back(p[0].get<double>());
            values.push_back(p[1].get<double>());
        }
        a = packValues(values, kPackedPoints);
    }

    /// A track whose keys are all {"t": number, "points": packed} with one count of points.
    static void packKeys(Json& a)
    {
        if (a.size() < 2) {
            return;
        }
        std::size_t bytes = 0;
        for (const Json& k : a) {
            const Json* t = k.is_object() && k.size() == 2 ? find(k, "t") : nullptr;
            const Json* points = t != nullptr ? find(k, "points") : nullptr;
            if (points == nullptr || !t->is_number() || !isPacked(*points, kPackedPoints) ||
                (bytes != 0 && points->get_binary().size() != bytes) || points->get_binary().empty()) {
                return;
            }
            bytes = points->get_binary().size();
        }
        const std::size_t perKey = bytes / (2 * sizeof(double));
        std::vector<double> values;
        values.reserve(1 + a.size() * (1 + 2 * perKey));
        values.push_back(static_cast<double>(perKey));
        for (const Json& k : a) {
            values.push_back(find(k, "t")->get<double>());
            const std::vector<double> p = packedValues(*find(k, "points"));
            values.insert(values.end(), p.begin(), p.end());
        }
        a = packValues(values, kPackedKeys);
    }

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

} // namespace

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

std::string errorMessage(const std::string& fileName, const Failure& f)
{
    return f.path.empty() ? fileName + ": " + f.what : fileName + ": " + f.path + ": " + f.what;
}

Expected<Json> parseJson(std::string_view json, const std::string& fileName)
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
    return root;
}

} // namespace simplicia::project_json
