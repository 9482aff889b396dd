// dlib face detection and landmarks. dlib works in pixel indices (a pixel's centre is an integer); Simplicia's
// continuous coordinates put pixel centres at +0.5 (ARCHITECTURE.md §1), so points gain 0.5 on the way out.
#include "faces/landmarks.h"

#include "core/file_io.h"

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_transforms.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <system_error>

namespace simplicia::faces {

namespace {

constexpr double kMinConfidence = 0.3;

std::string missingModel(const std::filesystem::path& model)
{
    return "the face landmark model " + model.string() +
           " is not installed (install the Debian package libdlib-data, or set SIMPLICIA_DLIB_MODEL to the "
           "shape_predictor_68_face_landmarks.dat file)";
}

/// Opens the model file (checked as an InputFile first: a regular file within kModelInput's bound), or the one-line
/// error naming the package when it is missing.
Expected<void> openModel(const std::filesystem::path& model, std::ifstream& in)
{
    if (auto checked = InputFile::open(model, kModelInput); !checked) {
        std::error_code ec;
        return fail(std::filesystem::exists(model, ec) ? checked.error().message : missingModel(model));
    }
    in.open(model, std::ios::binary);
    if (!in) {
        return fail(missingModel(model));
    }
    return {};
}

std::vector<Vec2> meanFromMatrix(const dlib::matrix<float, 0, 1>& m)
{
    std::vector<Vec2> out;
    const long n = m.size() / 2;
    out.reserve(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) {
        out.emplace_back(static_cast<double>(m(2 * i)), static_cast<double>(m(2 * i + 1)));
    }
    return out;
}

dlib::array2d<unsigned char> toGrey(const Image& image)
{
    dlib::array2d<unsigned char> grey(image.height, image.width);
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const std::size_t i = image.index(x, y);
            // Premultiplied colour over black is what the eye sees of a transparent pixel; photos are opaque.
            const float l = 0.299f * image.rgba[i] + 0.587f * image.rgba[i + 1] + 0.114f * image.rgba[i + 2];
            const float v = std::clamp(l * 255.0f + 0.5f, 0.0f, 255.0f);
            grey[y][x] = static_cast<unsigned char>(v);
        }
    }
    return grey;
}

} // namespace

std::filesystem::path modelPath()
{
    if (const char* env = std::getenv("SIMPLICIA_DLIB_MODEL"); env != nullptr && *env != '\0') {
        return env;
    }
    return "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";
}

Expected<std::vector<Vec2>> readMeanShape(const std::filesystem::path& model)
{
    std::ifstream in;
    if (auto o = openModel(model, in); !o) {
        return std::unexpected(o.error());
    }
    try {
        // shape_predictor's stream: int version (1), then initial_shape (matrix<float,0,1>: x0 y0 x1 y1 ...).
        int version = 0;
        dlib::deserialize(version, in);
        if (version != 1) {
            return fail(model.string() + ": not a dlib shape predictor (version " + std::to_string(version) + ")");
        }
        dlib::matrix<float, 0, 1> initial;
        dlib::deserialize(initial, in);
        std::vector<Vec2> mean = meanFromMatrix(initial);
        if (mean.size() != static_cast<std::size_t>(kLandmarkCount)) {
            return fail(model.string() + ": the model has " + std::to_string(mean.size()) + " landmarks, expected 68");
        }
        return mean;
    } catch (const std::exception& e) {
        return fail(model.string() + ": cannot read the shape predictor (" + e.what() + ")");
    }
}

struct LandmarkDetector::Impl {
    dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
    dlib::shape_predictor predictor;
    std::vector<Vec2> mean;
};

LandmarkDetector::LandmarkDetector(std::unique_ptr<Impl> impl)
    : m_impl(std::move(impl))
{}
LandmarkDetector::LandmarkDetector(LandmarkDetector&&) noexcept = default;
LandmarkDetector& LandmarkDetector::operator=(LandmarkDetector&&) noexcept = default;
LandmarkDetector::~LandmarkDetector() = default;

Expected<LandmarkDetector> LandmarkDetector::load(const std::filesystem::path& model)
{
    auto mean = readMeanShape(model);
    if (!mean) {
        return std::unexpected(mean.error());
    }
    std::ifstream in;
    if (auto o = openModel(model, in); !o) {
        return std::unexpected(o.error());
    }
    auto impl = std::make_unique<Impl>();
    try {
        dlib::deserialize(impl->predictor, in);
    } catch (const std::exception& e) {
        return fail(model.string() + ": cannot read the shape predictor (" + e.what() + ")");
    }
    if (impl->predictor.num_parts() != static_cast<unsigned long>(kLandmarkCount)) {
        return fail(model.string() + ": the model has " + std::to_string(impl->predictor.num_parts()) +
                    " landmarks, expected 68");
    }
    impl->mean = std::move(*mean);
    return LandmarkDetector(std::move(impl));
}

const std::vector<Vec2>& LandmarkDetector::meanShape() const
{
    return m_impl->mean;
}

struct GreyFrame::Impl {
    dlib::array2d<unsigned char> grey;
};

GreyFrame::GreyFrame(const Image& image)
    : m_impl(std::make_unique<Impl>())
{
    m_impl->grey = toGrey(image);
}
GreyFrame::GreyFrame(GreyFrame&&) noexcept = default;
GreyFrame& GreyFrame::operator=(GreyFrame&&) noexcept = default;
GreyFrame::~GreyFrame() = default;

int GreyFrame::width() const
{
    return static_cast<int>(m_impl->grey.nc());
}

int GreyFrame::height() const
{
    return static_cast<int>(m_impl->grey.nr());
}

namespace {

/// The HOG detector reports anything above a score of 0; weak hits (a round mission patch on a space suit
/// scores 0.003 where faces score above 1) are dropped unless nothing else is found.
std::vector<dlib::rectangle> confidentBoxes(const std::vector<dlib::rect_detection>& found)
{
    double best = 0.0;
    for (const dlib::rect_detection& d : found) {
        best = std::max(best, d.detection_confidence);
    }
    std::vector<dlib::rectangle> boxes;
    for (const dlib::rect_detection& d : found) {
        if (d.detection_confidence >= std::min(kMinConfidence, best)) {
            boxes.push_back(d.rect);
        }
    }
    return boxes;
}

FaceBox toFaceBox(const dlib::rectangle& r)
{
    return FaceBox{static_cast<double>(r.left()), static_cast<double>(r.top()), static_cast<double>(r.right() + 1),
                   static_cast<double>(r.bottom() + 1)};
}

dlib::rectangle toRectangle(const FaceBox& b)
{
    return dlib::rectangle(std::lround(b.left), std::lround(b.top), std::lround(b.right) - 1,
                           std::lround(b.bottom) - 1);
}

std::vector<Vec2> landmarksOf(const dlib::full_object_detection& shape)
{
    std::vector<Vec2> out;
    out.reserve(shape.num_parts());
    for (unsigned long i = 0; i < shape.num_parts(); ++i) {
        const dlib::point& p = shape.part(i);
        out.emplace_back(static_cast<double>(p.x()) + 0.5, static_cast<double>(p.y()) + 0.5);
    }
    return out;
}

} // namespace

std::vector<DetectedFace> LandmarkDetector::detect(const Image& image) const
{
    return detect(GreyFrame(image));
}

std::vector<DetectedFace> LandmarkDetector::detect(const GreyFrame& frame, bool upsample) const
{
    const dlib::array2d<unsigned char>& grey = frame.m_impl->grey;
    std::vector<dlib::rect_detection> found;
    m_impl->detector(grey, found);
    if (found.empty() && upsample) {
        // Small faces (under about 80 px): look again at twice the size.
        dlib::array2d<unsigned char> up;
        dlib::pyramid_up(grey, up, dlib::pyramid_down<2>());
        m_impl->detector(up, found);
        for (dlib::rect_detection& d : found) {
            const dlib::rectangle& r = d.rect;
            d.rect = dlib::rectangle(r.left() / 2, r.top() / 2, r.right() / 2, r.bottom() / 2);
        }
    }
    std::vector<DetectedFace> faces;
    for (const dlib::rectangle& r : confidentBoxes(found)) {
        DetectedFace face;
        face.box = toFaceBox(r);
        face.landmarks = landmarksOf(m_impl->predictor(grey, r));
        faces.push_back(std::move(face));
    }
    std::stable_sort(faces.begin(), faces.end(),
                     [](const DetectedFace& a, const DetectedFace& b) { return a.box.area() > b.box.area(); });
    return faces;
}

std::vector<FaceBox> LandmarkDetector::findFaces(const GreyFrame& frame, const FaceBox& region, double scale) const
{
    const dlib::array2d<unsigned char>& grey = frame.m_impl->grey;
    const long left = std::clamp<long>(std::lround(region.left), 0, grey.nc());
    const long top = std::clamp<long>(std::lround(region.top), 0, grey.nr());
    const long right = std::clamp<long>(std::lround(region.right), 0, grey.nc());
    const long bottom = std::clamp<long>(std::lround(region.bottom), 0, grey.nr());
    if (right - left < 8 || bottom - top < 8) {
        return {};
    }
    const dlib::rectangle crop(left, top, right - 1, bottom - 1);
    scale = std::clamp(scale, 0.05, 1.0);
    const long outW = std::max<long>(8, std::lround(static_cast<double>(crop.width()) * scale));
    const long outH = std::max<long>(8, std::lround(static_cast<double>(crop.height()) * scale));
    std::vector<dlib::rect_detection> found;
    double sx = 1.0;
    double sy = 1.0;
    if (outW == static_cast<long>(crop.width()) && outH == static_cast<long>(crop.height())) {
        dlib::array2d<unsigned char> part(outH, outW);
        dlib::assign_image(part, dlib::sub_image(grey, crop));
        m_impl->detector(part, found);
    } else {
        dlib::array2d<unsigned char> part(outH, outW);
        dlib::resize_image(dlib::sub_image(grey, crop), part);
        // resize_image puts the first and last output pixels on the first and last input pixels.
        sx = static_cast<double>(crop.width() - 1) / static_cast<double>(std::max<long>(outW - 1, 1));
        sy = static_cast<double>(crop.height() - 1) / static_cast<double>(std::max<long>(outH - 1, 1));
        m_impl->detector(part, found);
    }
    std::vector<FaceBox> out;
    for (const dlib::rectangle& r : confidentBoxes(found)) {
        // Pixel r.left() of the search maps to frame pixel left + sx r.left(); the box's far edge is one pixel on.
        out.push_back(FaceBox{static_cast<double>(left) + sx * static_cast<double>(r.left()),
                              static_cast<double>(top) + sy * static_cast<double>(r.top()),
                              static_cast<double>(left) + sx * static_cast<double>(r.right() + 1),
                              static_cast<double>(top) + sy * static_cast<double>(r.bottom() + 1)});
    }
    std::stable_sort(out.begin(), out.end(), [](const FaceBox& a, const FaceBox& b) { return a.area() > b.area(); });
    return out;
}

std::vector<Vec2> LandmarkDetector::fit(const GreyFrame& frame, const FaceBox& box) const
{
    return landmarksOf(m_impl->predictor(frame.m_impl->grey, toRectangle(box)));
}

Expected<FaceInFile> detectFaceInFile(const LandmarkDetector& detector, const std::filesystem::path& image,
                                      int faceIndex)
{
    auto pixels = readImage(image);
    if (!pixels) {
        return std::unexpected(pixels.error());
    }
    const auto start = std::chrono::steady_clock::now();
    std::vector<DetectedFace> faces = detector.detect(*pixels);
    FaceInFile out;
    out.detectMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    out.width = pixels->width;
    out.height = pixels->height;
    out.faceCount = static_cast<int>(faces.size());
    if (faces.empty()) {
        return fail(image.string() + ": no frontal face found");
    }
    if (faceIndex < 0 || faceIndex >= out.faceCount) {
        return fail(image.string() + ": --face " + std::to_string(faceIndex) + " asks for a face that is not there (" +
                    std::to_string(out.faceCount) + " found, numbered 0 to " + std::to_string(out.faceCount - 1) +
                    " by size)");
    }
    out.face = std::move(faces[static_cast<std::size_t>(faceIndex)]);
    return out;
}

} // namespace simplicia::faces
