#pragma once
// Commands for face features (docs/faces.md): the features of detected landmarks ("Detect face") and exaggeration
// from the mean face (the Face section's sliders). They link simplicia_faces, which needs dlib; the editor builds
// them only when dlib is there.
#include "faces/face_features.h"
#include "ui/commands.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace simplicia::ui {

/// Adds the face features of detected landmarks (faces::addFaceFeatures): one set of landmarks per listed image.
class AddFace : public Command {
public:
    AddFace(std::vector<std::string> imageIds, std::vector<std::vector<Vec2>> landmarks, int canvasWidth,
            int canvasHeight);
    std::string name() const override { return "Detect face"; }
    Expected<void> apply(Project& project) const override;

private:
    std::vector<std::string> m_imageIds;
    std::vector<std::vector<Vec2>> m_landmarks;
    int m_canvasWidth;
    int m_canvasHeight;
};

/// Adds the face features of a face tracked through footage (faces::addTrackedFace): the features with their
/// sources keyed per frame, the image's landmark keys and its `video.lost`, one undo step.
class AddTrackedFace : public Command {
public:
    AddTrackedFace(std::string imageId, std::vector<std::vector<Vec2>> frames,
                   std::vector<std::pair<std::int64_t, std::int64_t>> lost, int canvasWidth, int canvasHeight);
    std::string name() const override { return "Detect face"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_imageId;
    std::vector<std::vector<Vec2>> m_frames;
    std::vector<std::pair<std::int64_t, std::int64_t>> m_lost;
    int m_canvasWidth;
    int m_canvasHeight;
};

/// targets = mean + K (source - mean) for the face features (faces::exaggerate), as one key at `options.at` or
/// as the whole track. A slider drag passes one drag id, so the drag is one undo step.
class ExaggerateFace : public DragCommand {
public:
    ExaggerateFace(std::vector<Vec2> mean, faces::ExaggerateOptions options, std::uint64_t dragId = 0);
    std::string name() const override { return "Exaggerate"; }
    Expected<void> apply(Project& project) const override;

private:
    std::vector<Vec2> m_mean;
    faces::ExaggerateOptions m_options;
};

} // namespace simplicia::ui
