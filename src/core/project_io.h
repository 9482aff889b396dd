#pragma once
// Reading and writing project files (project-format.md, version 1).
#include "core/expected.h"
#include "core/project.h"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace simplicia {

struct LoadResult {
    Project project;
    std::vector<std::string> warnings; ///< e.g. a rigid segment between triangles of opposite orientation
};

/// Parses and validates a project. `fileName` is used in messages only. Every error is one line:
/// "FILE: JSON.PATH: what is wrong" (for bad JSON: "FILE:LINE:COLUMN: ..."). Does not touch image files.
Expected<LoadResult> parseProject(std::string_view json, const std::string& fileName);

/// Reads the file (a regular file within kProjectInput's bound, core/file_io.h) and parses it; project.baseDir
/// becomes the file's folder. "PATH: cannot read project file (REASON)" when it cannot be read.
Expected<LoadResult> loadProject(const std::filesystem::path& path);

/// The project as JSON text (2-space indented, keys in the format's order, every field written explicitly).
std::string serializeProject(const Project& project);

/// Writes atomically (an AtomicFile: a temporary beside `path`, flushed, then renamed over it); the file keeps the
/// permissions of the one it replaces. "PATH: cannot write project file (STEP: REASON)" on failure.
Expected<void> saveProject(const Project& project, const std::filesystem::path& path);

} // namespace simplicia
