// Commands for face features (face_commands.h).
#include "ui/face_commands.h"

#include <utility>

namespace simplicia::ui {

AddFace::AddFace(std::vector<std::string> imageIds, std::vector<std::vector<Vec2>> landmarks, int canvasWidth,
                 int canvasHeight)
    : m_imageIds(std::move(imageIds))
    , m_landmarks(std::move(landmarks))
    , m_canvasWidth(canvasWidth)
    , m_canvasHeight(canvasHeight)
{}

Expected<void> AddFace::apply(Project& project) const
{
    return faces::addFaceFeatures(project, m_imageIds, m_landmarks, m_canvasWidth, m_canvasHeight);
}

AddTrackedFace::AddTrackedFace(std::string imageId, std::vector<std::vector<Vec2>> frames,
                               std::vector<std::pair<std::int64_t, std::int64_t>> lost, int canvasWidth,
                               int canvasHeight)
    : m_imageId(std::move(imageId))
    , m_frames(std::move(frames))
    , m_lost(std::move(lost))
    , m_canvasWidth(canvasWidth)
    , m_canvasHeight(canvasHeight)
{}

Expected<void> AddTrackedFace::apply(Project& project) const
{
    return faces::addTrackedFace(project, m_imageId, m_frames, m_lost, m_canvasWidth, m_canvasHeight);
}

ExaggerateFace::ExaggerateFace(std::vector<Vec2> mean, faces::ExaggerateOptions options, std::uint64_t dragId)
    : DragCommand(dragId)
    , m_mean(std::move(mean))
    , m_options(std::move(options))
{}

Expected<void> ExaggerateFace::apply(Project& project) const
{
    return faces::exaggerate(project, m_mean, m_options);
}

} // namespace simplicia::ui
