#pragma once
// The `simplicia` subcommands. Each registers its options on the CLI11 app and runs when chosen.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace simplicia::app {

/// Exit statuses: 0 success, 1 internal failure, 2 bad usage or bad input, 130 cancelled.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitCancelled = 130;

/// Prints "simplicia: MESSAGE" as one line on stderr and returns kExitBadInput.
int badInput(const std::string& message);

using Runner = std::function<int()>;

Runner addInfoCommand(CLI::App& app);
Runner addRenderCommand(CLI::App& app);
Runner addEditCommand(CLI::App& app);
Runner addLandmarksCommand(CLI::App& app);
Runner addExaggerateCommand(CLI::App& app);
Runner addMorphCommand(CLI::App& app);

/// `simplicia render PROJECT -o OUTPUT [--quiet]` with every other option at its default; returns the exit status.
int renderProjectFile(const std::string& project, const std::string& output, bool quiet);

} // namespace simplicia::app
