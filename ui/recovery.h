#pragma once
// Autosave and crash recovery: while there are unsaved changes the editor writes the project every
// autosaveInterval() seconds to a recovery file named after the project, under $XDG_STATE_HOME/simplicia/recovery
// (else $XDG_CONFIG_HOME/simplicia/recovery, else ~/.local/state/simplicia/recovery). A save or a discard removes
// it; on start, a recovery file newer than the project is offered back. No GL, no ImGui.
#include "core/expected.h"
#include "core/project.h"

#include <filesystem>
#include <optional>

namespace simplicia::ui {

/// Seconds between autosaves: $SIMPLICIA_AUTOSAVE_SECONDS if it is a positive number, else 30.
double autosaveInterval();
std::filesystem::path recoveryFolder();
/// The recovery file of a project file ("NAME-HASH.simplicia.json", the hash of its absolute path), or of an
/// unsaved project ("untitled.simplicia.json").
std::filesystem::path recoveryPath(const std::filesystem::path& projectPath);
/// Writes the project atomically (core saveProject) with its image paths made absolute, so that it loads from the
/// recovery folder.
Expected<void> writeRecovery(const Project& project, const std::filesystem::path& file);
/// The recovered project if `file` exists and is newer than `projectPath`: its images that resolve to the same
/// files as `original`'s get back their paths as written there, and its folder is the original's.
std::optional<Project> readRecovery(const std::filesystem::path& file, const std::filesystem::path& projectPath,
                                    const Project& original);
void removeRecovery(const std::filesystem::path& file);

} // namespace simplicia::ui
