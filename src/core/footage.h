#pragma once
// Footage as a project's image (docs/project-format.md, "Footage"): what a project takes from its clip. One place
// for `simplicia landmarks VIDEO` and the editor's `simplicia edit VIDEO`.
#include "core/project.h"

#include <cstddef>
#include <filesystem>

namespace simplicia {

/// Makes image `imageIndex` of `project` footage: its video record becomes `clip`, and the project's fps and
/// duration become the clip's (the last frame at t = duration; one frame: duration 0). The canvas is left as it is
/// (absent: the first image's size, which for footage is the clip's upright frame).
void makeFootage(Project& project, std::size_t imageIndex, const VideoClip& clip);

/// True when `file` is a regular file that neither starts like an image format Simplicia reads (its signature,
/// core/image_signature.h) nor has an image format's extension: it is taken for footage, which the video reader
/// opens or rejects with its own message. A missing or unreadable file, or a damaged one named .jpg, is no footage
/// (the image reader's error names what is wrong).
bool isFootageFile(const std::filesystem::path& file);

} // namespace simplicia
