#pragma once
// Typed access to a project's JSON, shared by the project reader and writer (project_reader.cpp,
// project_writer.cpp). Internal to simplicia_core: nlohmann/json is a private dependency of core, so nothing
// outside src/core includes this header.
#include "core/project.h"

#include <nlohmann/json.hpp>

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

/// A key's `t` (required): a number >= 0, after `previous` unless it is the first key (index 0).
double timeAt(const Json& key, const std::string& path, std::size_t index, double previous);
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
