#pragma once
// `simplicia landmarks`: its options, shared by the still path (cmd_landmarks.cpp) and the footage path
// (cmd_landmarks_video.cpp).
#include <filesystem>
#include <optional>
#include <string>

namespace simplicia::app {

struct LandmarksArgs {
    std::string image; ///< a still or footage
    std::string output;
    int face = 0;
    std::string id;
    std::optional<double> factor;
    std::string regions;
    std::string mapping = "flow";
    std::string pointsCsv; ///< footage: the tracked points as CSV
    bool stats = false;
    bool quiet = false;
};

/// A project-relative path for `file` as seen from the project file at `project` (absolute if no relative one).
std::string pathFrom(const std::filesystem::path& project, const std::filesystem::path& file);
/// An image id from a file name: letters, digits, '-' and '_' of its stem ("face" if none).
std::string idFromPath(const std::filesystem::path& file);

/// The footage form: tracks the face through the clip and writes a project with keyed sources.
int runFootageLandmarks(const LandmarksArgs& args);

} // namespace simplicia::app
