#include "core/footage.h"

#include "core/image_signature.h"

#include <fstream>
#include <string>

namespace simplicia {

void makeFootage(Project& project, std::size_t imageIndex, const VideoClip& clip)
{
    project.images.at(imageIndex).video = clip;
    project.fps = clip.fps;
    project.duration = clip.frames > 1 ? static_cast<double>(clip.frames - 1) / clip.fps : 0.0;
}

bool isFootageFile(const std::filesystem::path& file)
{
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec) || imageFormatForExtension(file.extension().string())) {
        return false;
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        return false;
    }
    std::string head(kImageSignatureBytes, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    return !detectImageFormat(head, file.extension().string()).has_value();
}

} // namespace simplicia
