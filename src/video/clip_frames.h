#pragma once
// A project's footage opened for rendering: the frames of its video images (core/frame_layers.h VideoFrameSource),
// and the record a project keeps of a clip (core/project.h VideoClip). docs/video.md, "Footage in a project".
#include "core/expected.h"
#include "core/frame_layers.h"
#include "core/project.h"
#include "video/video_reader.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace simplicia::video {

/// What a project records of footage: its rate, frame count and the size a player shows (rotation applied).
VideoClip describeClip(const VideoReader& reader);
/// Whether footage described as `found` (describeClip) is the clip the project records: the same size and frame
/// count, and the rate to within 1e-6 of it.
bool matchesRecord(const VideoClip& found, const VideoClip& recorded);
/// "512x600, 76 frames at 25 fps", for messages.
std::string describeRecord(const VideoClip& clip);

/// Frame k of `reader` as a player shows it (its rotation metadata applied), into `out`; `scratch` holds the
/// picture as stored when it must be turned (keep it between calls: the reader reuses its buffer).
Expected<void> readUpright(VideoReader& reader, std::int64_t k, Image& out, Image& scratch);

class ClipFrames final : public VideoFrameSource {
public:
    /// Opens the footage of every video image of `project`. Errors are one line naming the image and its file:
    /// the reader's (missing, truncated, no video stream, ...), or footage that no longer matches what the project
    /// records (another rate, frame count or size: the file changed since the project was made).
    static Expected<std::unique_ptr<ClipFrames>> open(const Project& project);

    /// Frame k of image `imageIndex`, turned upright as its rotation metadata asks. With read-ahead on, frame k + 1
    /// of that image is then decoded on another thread while the caller works (VideoReader::readAhead).
    Expected<void> readFrame(std::size_t imageIndex, std::int64_t k, Image& into) override;
    /// For frames read in order (an export): off by default (the editor scrubs, where a frame decoded ahead for
    /// nothing would delay the next).
    void setReadAhead(bool on) { m_readAhead = on; }
    Expected<Image> frame(std::size_t imageIndex, std::int64_t k);

    /// The reader of image `imageIndex` (nullptr for a still).
    const VideoReader* reader(std::size_t imageIndex) const;

private:
    std::vector<std::optional<VideoReader>> m_readers; // by image index
    Image m_decoded;                                   ///< as stored (a rotated clip's)
    bool m_readAhead = false;
};

} // namespace simplicia::video
