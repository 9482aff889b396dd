#pragma once
// Face detection and 68-point landmarks through dlib (docs/faces.md). dlib's HOG frontal face detector is built
// into its headers; the iBUG 68-point shape predictor is a model file loaded at run time, never linked in.
#include "core/expected.h"
#include "core/image_io.h"
#include "core/image.h"
#include "core/simplex.h"

#include <filesystem>
#include <memory>
#include <vector>

namespace simplicia::faces {

inline constexpr int kLandmarkCount = 68;

/// The model file: $SIMPLICIA_DLIB_MODEL if set, else /usr/share/dlib/shape_predictor_68_face_landmarks.dat
/// (Debian's libdlib-data).
std::filesystem::path modelPath();

/// A detected face: its detector box (image pixels) and its 68 landmarks (image pixels, iBUG order).
struct FaceBox {
    double left = 0.0;
    double top = 0.0;
    double right = 0.0;
    double bottom = 0.0;

    double area() const { return (right - left) * (bottom - top); }
    bool contains(Vec2 p, double margin = 0.0) const
    {
        return p.x >= left - margin && p.x <= right + margin && p.y >= top - margin && p.y <= bottom + margin;
    }
};

struct DetectedFace {
    FaceBox box;
    std::vector<Vec2> landmarks;
};

/// A frame in the form the detector reads (8-bit luma of the premultiplied colour over black), made once per frame
/// when it is searched and fitted several times (the face tracker).
class GreyFrame {
public:
    explicit GreyFrame(const Image& image);
    GreyFrame(GreyFrame&&) noexcept;
    GreyFrame& operator=(GreyFrame&&) noexcept;
    ~GreyFrame();

    int width() const;
    int height() const;

private:
    friend class LandmarkDetector;
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// dlib's mean face shape (the model's initial shape), 68 points in the unit box of a detection, read from the
/// start of the model's stream without loading the rest. Fails with a message naming libdlib-data when the model
/// is missing.
Expected<std::vector<Vec2>> readMeanShape(const std::filesystem::path& model);

class LandmarkDetector {
public:
    /// Loads the shape predictor (about 0.5 s). Fails with one line naming libdlib-data when the file is missing.
    static Expected<LandmarkDetector> load(const std::filesystem::path& model);

    LandmarkDetector(LandmarkDetector&&) noexcept;
    LandmarkDetector& operator=(LandmarkDetector&&) noexcept;
    ~LandmarkDetector();

    /// Every frontal face in the image, largest first (the image is upsampled once when none is found at 1:1).
    /// Detections with a HOG score under 0.3 are dropped unless they are all there is.
    std::vector<DetectedFace> detect(const Image& image) const;

    /// The same on a converted frame; `upsample` false skips the second look at twice the size (4x the time).
    std::vector<DetectedFace> detect(const GreyFrame& frame, bool upsample = true) const;

    /// Detector boxes only (no landmarks), largest first, of the faces inside `region` (image pixels, clipped to
    /// the frame), searched at `scale` times the frame's size (<= 1: a smaller, faster search; the detector's
    /// window is 80 px, so a face must be over 80 / scale px wide to be found). The same confidence rule as detect.
    std::vector<FaceBox> findFaces(const GreyFrame& frame, const FaceBox& region, double scale) const;

    /// The shape predictor's 68 landmarks for a face in `box` (image pixels, rounded to whole pixels as dlib's
    /// detector boxes are); the points are dlib's whole pixels, centres at +0.5 as detect gives them.
    std::vector<Vec2> fit(const GreyFrame& frame, const FaceBox& box) const;

    /// The model's mean shape (as readMeanShape).
    const std::vector<Vec2>& meanShape() const;

private:
    struct Impl;
    explicit LandmarkDetector(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

/// The face of an image file that a command works on: the `faceIndex`-th largest (0 = the largest).
struct FaceInFile {
    DetectedFace face;
    int width = 0;
    int height = 0;
    int faceCount = 0;
    double detectMs = 0.0; ///< detection and landmarks, without decoding
};
Expected<FaceInFile> detectFaceInFile(const LandmarkDetector& detector, const std::filesystem::path& image,
                                      int faceIndex = 0);

} // namespace simplicia::faces
