#include "video/clip_frames.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace simplicia::video {

std::string describeRecord(const VideoClip& c)
{
    char text[128];
    std::snprintf(text, sizeof text, "%dx%d, %lld frames at %.6g fps", c.width, c.height,
                  static_cast<long long>(c.frames), c.fps);
    return text;
}

bool matchesRecord(const VideoClip& found, const VideoClip& recorded)
{
    return found.width == recorded.width && found.height == recorded.height && found.frames == recorded.frames &&
           std::abs(found.fps - recorded.fps) <= 1e-6 * recorded.fps;
}

VideoClip describeClip(const VideoReader& reader)
{
    VideoClip clip;
    clip.fps = reader.frameRate().value();
    clip.frames = reader.frameCount();
    const bool turned = reader.rotation() == 90 || reader.rotation() == 270;
    clip.width = turned ? reader.height() : reader.width();
    clip.height = turned ? reader.width() : reader.height();
    return clip;
}

Expected<void> readUpright(VideoReader& reader, std::int64_t k, Image& out, Image& scratch)
{
    if (reader.rotation() == 0) {
        return reader.read(k, out);
    }
    if (auto read = reader.read(k, scratch); !read) {
        return read;
    }
    out = turnClockwise(scratch, reader.rotation());
    return {};
}

Expected<std::unique_ptr<ClipFrames>> ClipFrames::open(const Project& project)
{
    auto clips = std::unique_ptr<ClipFrames>(new ClipFrames());
    clips->m_readers.resize(project.images.size());
    for (std::size_t i = 0; i < project.images.size(); ++i) {
        const ProjectImage& img = project.images[i];
        if (!img.video) {
            continue;
        }
        const std::string name = "image \"" + img.id + "\"";
        // One decoder thread: the frames are read between renders that use every core (an export, the editor's
        // draw), so parallel decoding would add a picture a thread to the memory and nothing to the speed.
        auto reader = VideoReader::open(project.resolvedImagePath(img), 1);
        if (!reader) {
            return fail(name + ": " + reader.error().message);
        }
        const VideoClip found = describeClip(*reader);
        const VideoClip& recorded = *img.video;
        if (!matchesRecord(found, recorded)) {
            return fail(name + ": " + img.path + " is " + describeRecord(found) + ", but the project records " +
                        describeRecord(recorded) +
                        " (the footage changed since the project was made: make the project again with "
                        "`simplicia landmarks`, or set images[].video to the footage's values)");
        }
        clips->m_readers[i].emplace(std::move(*reader));
    }
    return clips;
}

Expected<void> ClipFrames::readFrame(std::size_t imageIndex, std::int64_t k, Image& into)
{
    if (imageIndex >= m_readers.size() || !m_readers[imageIndex]) {
        return fail("image " + std::to_string(imageIndex) + " is not footage");
    }
    VideoReader& reader = *m_readers[imageIndex];
    auto read = readUpright(reader, k, into, m_decoded);
    if (read && m_readAhead) {
        reader.readAhead(k + 1); // nothing past the last frame
    }
    return read;
}

Expected<Image> ClipFrames::frame(std::size_t imageIndex, std::int64_t k)
{
    Image out;
    if (auto read = readFrame(imageIndex, k, out); !read) {
        return std::unexpected(read.error());
    }
    return out;
}

const VideoReader* ClipFrames::reader(std::size_t imageIndex) const
{
    return imageIndex < m_readers.size() && m_readers[imageIndex] ? &*m_readers[imageIndex] : nullptr;
}

} // namespace simplicia::video
