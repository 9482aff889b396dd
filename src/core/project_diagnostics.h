#pragma once
// JSON syntax diagnostics for project files: the parse itself with its one-line errors (line and column of a
// syntax error, too-deep nesting refused before parsing, duplicate keys by JSON path), and the form of every
// loader message. Internal to simplicia_core, like project_json.h.
#include "core/expected.h"
#include "core/project_json.h"

#include <cstddef>
#include <string>
#include <string_view>

namespace simplicia::project_json {

/// Arrays/objects nested deeper than this are refused before parsing: a version-1 project nests 5 deep, and the
/// duplicate-key pass keeps one path per open level (quadratic time and memory for a 100000-deep document).
constexpr std::size_t kMaxNestingDepth = 256;

/// Parses JSON text (no comments). Errors: "FILE:LINE:COLUMN: invalid JSON: ..." for bad syntax and too-deep
/// nesting; "FILE: PATH: duplicate field ..." for a repeated key (nlohmann would keep the last silently);
/// "FILE: PATH: is not a finite number (...)" for a literal such as 1e999.
Expected<Json> parseJson(std::string_view json, const std::string& fileName);

/// "FILE: PATH: what", or "FILE: what" for the top level.
std::string errorMessage(const std::string& fileName, const Failure& f);

/// nlohmann's message without its "[json.exception...] parse error at line L, column C: " prefix, made one line
/// of printable ASCII.
std::string parseErrorText(const std::string& what);

} // namespace simplicia::project_json
