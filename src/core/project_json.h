#pragma once
// Typed access to a project's JSON, shared by the project reader and writer (project_reader.cpp,
// project_writer.cpp). Internal to simplicia_core: nlohmann/json is a private dependency of core, so nothing
// outside src/core includes this header.
#include "core/project.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <span>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace simplicia::project_json {

// ordered_json keeps the file's key order, which the model relies on (source entries, blend weights) and which
// makes saved files follow the format's order.
using Json = nlohmann::ordered_json;

constexpr double kMaxExactInteger = 9007199254740992.0; // 2^53

/// A validation failure: where (JSON path, empty for the top level) and what. Thrown by the checks below and by
/// the reader's, and turned into an Error by parseProject, so the checks read top to bottom.
struct Failure {
    std::string path;
    std::string what;
};

[[noreturn]] void failAt(const std::string& path, std::string what);

/// A string as a JSON string literal (invalid UTF-8 replaced).
std::string quote(std::string_view s);
/// A JSON value as it appears in a message: compact, ASCII, one line, cut when long.
std::string shortDump(const Json& j);
/// Integral values are written as integers ("fps": 30, not 30.0); others in nlohmann's round-trip form.
Json jsonNumber(double v);
/// A number in a message: as jsonNumber writes it, or nan / inf / -inf.
std::string formatNumber(double v);

/// JSON paths in messages: `a.b` for a plain key, `a["odd key"]` otherwise, `a[3]` for an element.
std::string childPath(const std::string& path, std::string_view key);
std::string indexPath(const std::string& path, std::size_t i);
/// "an object", "a string", "null", ...
std::string typeName(const Json& j);

// Typed access. Each either returns the value or fails at `path`.
const Json& objectAt(const Json& j, const std::string& path);
const Json& arrayAt(const Json& j, const std::string& path);
/// The member `key` of an object, or nullptr.
const Json* find(const Json& obj, const char* key);
const Json& required(const Json& obj, const std::string& path, const char* key);
/// Fails for a member of `obj` not in `allowed`.
void checkFields(const Json& obj, const std::string& path, std::initializer_list<const char*> allowed);
/// A finite number.
double numberAt(const Json& j, const std::string& path);
/// An integer of at most 2^53 in magnitude (written as an integer or as an integral number).
std::int64_t integerAt(const Json& j, const std::string& path);
const std::string& stringAt(const Json& j, const std::string& path);
const std::string& nonEmptyStringAt(const Json& j, const std::string& path);
/// [x, y] with |x|, |y| <= kMaxCoordinate (project.h).
Vec2 coordinateAt(const Json& j, const std::string& path);
/// The vertex list of a simplex of `kind`.
std::vector<Vec2> verticesAt(const Json& j, const std::string& path, SimplexKind kind);

// Keyed points packed while parsing (parseJson). Where the reader expects keyed points -- the `points` of a key of
// a source, landmark or target track, and such a track whose keys are {"t", "points"} alone -- a well-formed array
// becomes a binary value of doubles, so the DOM of footage tracked on every frame holds 16 bytes a point instead of
// about a hundred (docs/performance.md, "Long clips"). The readers take either form with the same checks, in the
// same order, with the same messages: packing only ever takes arrays of numbers that a check would pass as numbers.
inline constexpr std::uint8_t kPackedPoints = 1; ///< x0, y0, x1, y1, ...
inline constexpr std::uint8_t kPackedKeys = 2;   ///< n (points a key), then for each key t, x0, y0, ..., x(n-1), y(n-1)
bool isPacked(const Json& j, std::uint8_t subtype);
/// The doubles of a packed value.
std::vector<double> packedValues(const Json& j);
/// A packed value of `subtype` holding `values`.
Json packValues(std::span<const double> values, std::uint8_t subtype);
/// [[x, y], ...] (or packed): each a coordinate as coordinateAt checks it.
std::vector<Vec2> pointListAt(const Json& j, const std::string& path);

/// A key's `t` (required): a number >= 0, after `previous` unless it is the first key (index 0).
double timeAt(const Json& key, const std::string& path, std::size_t index, double previous);
/// The same check of a key time `t` already read (packed keys), `path` the key's.
double checkedTime(double t, const std::string& path, std::size_t index, double previous);
/// `linear`, `smooth`, `ease` or `hold`.
Interp interpAt(const Json& j, const std::string& path);

/// "a, b, c".
template <class Names>
inline std::string joinNames(const Names& names)
{
    std::string s;
    for (const char* n : names) {
        s += s.empty() ? "" : ", ";
        s += n;
    }
    return s;
}

} // namespace simplicia::project_json
