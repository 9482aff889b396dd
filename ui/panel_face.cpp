// The Face section (Properties panel) and the Face menu's actions: "Detect face" finds the 68 landmarks of every
// image in a background thread (dlib: the model loads once, docs/faces.md gives the times) and adds the editable
// face features (faces::addFaceFeatures) as one undo step; on footage the thread tracks the face through the clip
// from a reader of its own (faces::trackClip, as `simplicia landmarks VIDEO`), with progress and cancel, and the
// keyed features (faces::addTrackedFace) are one undo step; the exaggeration sliders set the face
// features' targets to mean + K (source - mean) (faces::exaggerate), keyed at the playhead or for the whole clip.
// The sliders show the factors the project has at the playhead (faces::estimateFactors), so undo, keys and
// playback move them too. Without dlib (SIMPLICIA_HAVE_FACES unset) the section says how to get it.
#include "ui/editor_state.h"
#include "ui/imgui_util.h"

#ifdef SIMPLICIA_HAVE_FACES
#include "core/track.h"
#include "faces/face_features.h"
#include "faces/face_tracker.h"
#include "faces/landmarks.h"
#include "ui/face_commands.h"
#include "video/clip_frames.h"
#include "video/video_reader.h"

#include <glm/geometric.hpp>

#include <GLFW/glfw3.h>
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stop_token>
#include <thread>
#include <utility>

namespace simplicia::ui {

#ifdef SIMPLICIA_HAVE_FACES

/// One run of "Detect face": the images to look at, copied, and what was found on each; or, on footage, the clip
/// to track and the track.
struct FaceDetectJob {
    std::vector<std::string> imageIds;
    std::vector<std::string> imagePaths; ///< to notice a project that changed under the job
    std::vector<Image> images;
    int canvasWidth = 0;
    int canvasHeight = 0;

    bool footage = false;           ///< the one image is footage: track it
    std::filesystem::path clipFile; ///< ... read by a reader of the job's own
    VideoClip clip;                 ///< ... which must still be what the project records
    std::int64_t framesTotal = 0;
    std::atomic<std::int64_t> framesDone{0};
    std::atomic<bool> cancel{false}; ///< asked by Cancel, a new document or quitting; seen after each frame
    double minFrameMs = 0.0; ///< SIMPLICIA_TEST_TRACK_FRAME_MS: each frame takes at least this long (tests of Cancel)
    faces::ClipTrack track;
    bool noFace = false; ///< every frame was read and none had a face (`error` says so)

    std::atomic<bool> done{false};
    std::string error;                    ///< the model could not be loaded, the footage could not be read
    std::vector<std::vector<Vec2>> found; ///< per image: its largest face's landmarks, or empty
    std::vector<int> faceCounts;
    double seconds = 0.0;
    std::jthread thread;
};

namespace {

/// The detector, loaded once by the first job and kept for the next ones (jobs never overlap).
std::mutex g_detectorMutex;
std::unique_ptr<faces::LandmarkDetector> g_detector;

/// The footage's face tracked from a reader of the job's own (the editor's readers stay with the playhead).
void runTracking(FaceDetectJob& job, const std::stop_token& stop)
{
    auto reader = video::VideoReader::open(job.clipFile);
    if (!reader) {
        job.error = reader.error().message;
        return;
    }
    const VideoClip found = video::describeClip(*reader);
    if (!video::matchesRecord(found, job.clip)) {
        job.error = job.clipFile.string() + " is no longer the footage the project records (it is " +
                    video::describeRecord(found) + ", the project records " + video::describeRecord(job.clip) +
                    ": it changed on disk)";
        return;
    }
    Image scratch;
    auto tracked = faces::trackClip(
        found.frames, job.clip.fps,
        [&](std::int64_t k, Image& out) { return video::readUpright(*reader, k, out, scratch); }, *g_detector, {},
        [&](std::int64_t done) {
            if (job.minFrameMs > 0.0) {
                std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(job.minFrameMs));
            }
            job.framesDone = done;
            return !job.cancel && !stop.stop_requested();
        });
    if (!tracked) {
        job.noFace = job.framesDone == job.framesTotal; // every frame read: the error is that none had a face
        job.error = job.clipFile.filename().string() + ": " + tracked.error().message;
        return;
    }
    job.track = std::move(*tracked);
}

void runDetection(FaceDetectJob& job, const std::stop_token& stop)
{
    const auto start = std::chrono::steady_clock::now();
    {
        std::lock_guard lock(g_detectorMutex);
        if (!g_detector) {
            auto loaded = faces::LandmarkDetector::load(faces::modelPath());
            if (!loaded) {
                job.error = loaded.error().message;
            } else {
                g_detector = std::make_unique<faces::LandmarkDetector>(std::move(*loaded));
            }
        }
        if (g_detector && job.footage) {
            runTracking(job, stop);
        } else if (g_detector) {
            for (const Image& image : job.images) {
                const std::vector<faces::DetectedFace> faces = g_detector->detect(image);
                job.faceCounts.push_back(static_cast<int>(faces.size()));
                job.found.push_back(faces.empty() ? std::vector<Vec2>{} : faces.front().landmarks);
            }
        }
    }
    job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool stopping = job.cancel || stop.stop_requested(); // the window may be going: do not touch GLFW
    job.done = true;
    if (!stopping) {
        glfwPostEmptyEvent(); // wake the editor's loop
    }
}

/// The mean face, read once from the model (a few ms: it is at the start of the file).
const std::vector<Vec2>* meanFace(Editor& e)
{
    if (!e.face.meanFace && e.face.meanFaceError.empty()) {
        auto mean = faces::readMeanShape(faces::modelPath());
        if (mean) {
            e.face.meanFace = std::move(*mean);
        } else {
            e.face.meanFaceError = mean.error().message;
        }
    }
    return e.face.meanFace ? &*e.face.meanFace : nullptr;
}

/// The image whose face the sliders exaggerate: the shown one when it has landmarks, else the first that has.
const ProjectImage* faceImage(const Editor& e)
{
    const Project& p = e.doc.project();
    const int shown = shownImageIndex(e);
    if (shown < static_cast<int>(p.images.size()) && p.images[static_cast<std::size_t>(shown)].landmarks.size() == 68) {
        return &p.images[static_cast<std::size_t>(shown)];
    }
    for (const ProjectImage& img : p.images) {
        if (img.landmarks.size() == 68) {
            return &img;
        }
    }
    return nullptr;
}

bool hasFaceFeatures(const Project& p, const std::string& imageId)
{
    return std::any_of(p.features.begin(), p.features.end(),
                       [&](const Feature& f) { return !f.landmarkIds.empty() && f.sourceOn(imageId) != nullptr; });
}

/// Runs one exaggeration: `factor` for every group, `regions` overriding it.
bool exaggerateFace(Editor& e, double factor, std::map<std::string, double> regions, std::uint64_t dragId)
{
    const std::vector<Vec2>* mean = meanFace(e);
    const ProjectImage* image = faceImage(e);
    if (mean == nullptr || image == nullptr) {
        showError(e, mean == nullptr ? "Exaggerate: " + e.face.meanFaceError
                                     : std::string("Exaggerate: no image has landmarks; use Face > Detect face first"));
        return false;
    }
    faces::ExaggerateOptions o;
    o.factor = factor;
    o.regions = std::move(regions);
    o.imageId = image->id;                // a copy: the command replaces the project `image` points into
    o.keepGroups = e.canvas.lockedGroups; // locked groups keep their targets
    // Footage gets a target key per frame (faces::exaggerate's footage form): a key at the playhead is for stills.
    if (e.face.keyAtPlayhead && e.doc.project().duration > 0.0 && image->landmarkKeys.empty()) {
        o.at = e.time;
    }
    if (!runCommand(e, ExaggerateFace(*mean, o, dragId))) {
        return false;
    }
    testLog(e, "face exaggerated %s factor %.4f%s\n", o.imageId.c_str(), factor,
            o.at ? (" at " + std::to_string(*o.at)).c_str() : "");
    return true;
}

constexpr const char* kGroups[] = {"brows", "eyes", "nose", "mouth", "jaw", "cheeks", "forehead"};

/// The largest factor of the sliders (the flow mapping stays fold-free up to here); Ctrl+] stops there too.
constexpr double kSliderMax = 8.0;

/// A group's factor means something when its targets are nearly an exaggeration of the face: target = mean +
/// K (source - mean) up to this fraction of the group's spread about the mean (RMS). A morph's targets, on their way
/// to another face, are far from any K (ui/README.md, "Faces", gives a morph's residuals), and a hand-dragged vertex
/// or two stay well within it.
constexpr double kMeaningfulResidual = 0.2;

/// The groups whose factor at t is an exaggeration of image `imageId`'s face, by the residual of estimateFactors'
/// fit; and "" (the whole face) when every group not in `locked` is one (each may have a factor of its own).
std::set<std::string> meaningfulGroups(const Project& p, const std::vector<Vec2>& mean, const std::string& imageId,
                                       double t, const std::map<std::string, double>& factors,
                                       const std::set<std::string>& locked)
{
    std::set<std::string> out;
    const ProjectImage* img = p.image(imageId);
    if (img == nullptr || img->landmarks.size() != 68) {
        return out;
    }
    const std::vector<Vec2> aligned = faces::alignMean(mean, img->landmarks);
    const Similarity toCanvas = img->placement.value_or(Placement{}).forward();
    std::map<std::string, std::pair<double, double>> sums; // group -> (sum |e - K d|^2, sum |d|^2)
    for (const Feature& f : p.features) {
        const std::vector<Vec2>* src = f.sourceOn(imageId);
        if (f.landmarkIds.empty() || src == nullptr || f.target.empty()) {
            continue;
        }
        const std::vector<Vec2> target = evaluateTarget(p, f, t);
        for (std::size_t v = 0; v < src->size() && v < target.size() && v < f.landmarkIds.size(); ++v) {
            const int id = f.landmarkIds[v];
            if (id < 0 || id >= faces::kLandmarkIdCount) {
                continue;
            }
            const Vec2 m = toCanvas.apply(faces::landmarkPoint(aligned, id));
            const Vec2 d = toCanvas.apply((*src)[v]) - m;
            const auto k = factors.find(f.group);
            if (f.group.empty() || k == factors.end()) {
                continue;
            }
            const Vec2 r = target[v] - m - k->second * d;
            sums[f.group].first += glm::dot(r, r);
            sums[f.group].second += glm::dot(d, d);
        }
    }
    bool all = !sums.empty();
    for (const auto& [group, s] : sums) {
        if (s.second > 1e-9 && std::sqrt(s.first / s.second) <= kMeaningfulResidual) {
            out.insert(group);
        } else if (locked.count(group) == 0) {
            all = false;
        }
    }
    if (all) {
        out.insert("");
    }
    return out;
}

/// The whole face's factor as the sliders move it: the mean over the groups that are not locked (they all have one
/// factor unless a group slider set its own); 1 when every group is locked.
double overallFactor(const Editor& e, const std::map<std::string, double>& factors)
{
    double sum = 0.0;
    int n = 0;
    for (const auto& [group, k] : factors) {
        if (!group.empty() && e.canvas.lockedGroups.count(group) == 0) {
            sum += k;
            ++n;
        }
    }
    return n > 0 ? sum / n : 1.0;
}

} // namespace

void startFaceDetection(Editor& e)
{
    if (e.face.job && !e.face.job->done) {
        e.status = "Detect face: already running";
        return;
    }
    const Project& p = e.doc.project();
    if (p.images.empty() || !e.pictures.images || e.pictures.images->images.size() != p.images.size()) {
        showError(e, "Detect face: open a portrait first (File > Open, or drop an image on the window)");
        return;
    }
    const bool footage = std::any_of(p.images.begin(), p.images.end(), [](const ProjectImage& i) { return i.video; });
    if (footage && p.images.size() != 1) {
        showError(e, "Detect face: footage is tracked in a project whose one image it is; open the clip on its own "
                     "(File > Open, or `simplicia edit CLIP`), track it, and add the other images after");
        return;
    }
    auto job = std::make_shared<FaceDetectJob>();
    for (std::size_t i = 0; i < p.images.size(); ++i) {
        job->imageIds.push_back(p.images[i].id);
        job->imagePaths.push_back(p.images[i].path);
    }
    job->canvasWidth = canvasWidth(e);
    job->canvasHeight = canvasHeight(e);
    if (footage) {
        job->footage = true;
        job->clipFile = p.resolvedImagePath(p.images.front());
        job->clip = *p.images.front().video;
        job->framesTotal = job->clip.frames;
        if (const char* slow = std::getenv("SIMPLICIA_TEST_TRACK_FRAME_MS"); slow != nullptr) {
            job->minFrameMs = std::max(std::atof(slow), 0.0);
        }
    } else {
        job->images = e.pictures.images->images;
    }
    FaceDetectJob* raw = job.get();
    job->thread = std::jthread([raw](const std::stop_token& stop) { runDetection(*raw, stop); });
    e.face.job = std::move(job);
    e.face.sectionOpen = true; // the progress and Cancel are there
    e.status = footage ? "Tracking the face through the footage..." : "Detecting faces...";
    testLog(e, "face detection started%s\n", footage ? " (tracking)" : "");
}

void cancelFaceDetection(Editor& e)
{
    if (e.face.job && !e.face.job->done) {
        e.face.job->cancel = true;
        e.status = "Detect face: cancelling...";
        testLog(e, "face cancel asked at %lld of %lld\n", static_cast<long long>(e.face.job->framesDone.load()),
                static_cast<long long>(e.face.job->framesTotal));
    }
}

void stopFaceDetection(Editor& e)
{
    if (!e.face.job) {
        return;
    }
    e.face.job->cancel = true;
    if (e.face.job->thread.joinable()) {
        e.face.job->thread.join();
    }
    e.face.job.reset();
}

std::optional<std::pair<std::int64_t, std::int64_t>> faceTrackingProgress(const Editor& e)
{
    if (!e.face.job || !e.face.job->footage || e.face.job->done) {
        return std::nullopt;
    }
    return std::pair<std::int64_t, std::int64_t>(e.face.job->framesDone.load(), e.face.job->framesTotal);
}

namespace {

/// A tracking job that finished: its features as one undo step, or what stopped it.
void applyTracking(Editor& e, const FaceDetectJob& job)
{
    const Project& p = e.doc.project();
    if (job.track.cancelled) {
        e.status = "Detect face: tracking cancelled; the project is unchanged";
        testLog(e, "face tracking cancelled at %lld of %lld frames\n", static_cast<long long>(job.framesDone.load()),
                static_cast<long long>(job.framesTotal));
        return;
    }
    if (!job.error.empty()) {
        if (job.noFace) {
            e.status = "Detect face: " + job.error;
            testLog(e, "status %s\n", e.status.c_str());
        } else {
            showError(e, "Detect face: " + job.error);
        }
        return;
    }
    if (p.images.size() != 1 || p.images.front().id != job.imageIds.front() ||
        p.images.front().path != job.imagePaths.front() || !p.images.front().video ||
        p.images.front().video->frames != job.clip.frames) {
        e.status = "Detect face: the footage changed while tracking; run it again";
        return;
    }
    const std::int64_t frames = job.framesTotal;
    if (!runCommand(e, AddTrackedFace(job.imageIds.front(), job.track.frames, job.track.lost, job.canvasWidth,
                                      job.canvasHeight))) {
        return;
    }
    const Project& now = e.doc.project();
    const auto faceFeatures = std::count_if(now.features.begin(), now.features.end(),
                                            [](const Feature& f) { return !f.landmarkIds.empty(); });
    std::int64_t lostFrames = 0;
    std::string lost;
    for (const auto& [a, b] : job.track.lost) {
        lostFrames += b - a + 1;
        lost += (lost.empty() ? "" : ", ") + std::to_string(a) + (a == b ? "" : "-" + std::to_string(b));
    }
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "Detect face: %lld face features tracked through %lld frames in %.1f s (%.1f frames/s)%s%s",
                  static_cast<long long>(faceFeatures), static_cast<long long>(frames), job.seconds,
                  job.seconds > 0.0 ? static_cast<double>(frames) / job.seconds : 0.0,
                  lost.empty() ? "" : "; the face was lost in frames ", lost.substr(0, 200).c_str());
    e.status = buf;
    e.face.sectionOpen = true;
    if (e.canvas.viewFitted && !e.canvas.fitWholeCanvas) {
        e.canvas.fitPending = true;
    }
    testLog(e, "face tracked %lld frames features %lld lost %lld in %.2f s\n", static_cast<long long>(frames),
            static_cast<long long>(faceFeatures), static_cast<long long>(lostFrames), job.seconds);
}

} // namespace

void pollFaceDetection(Editor& e)
{
    if (!e.face.job || !e.face.job->done) {
        return;
    }
    std::shared_ptr<FaceDetectJob> job = std::move(e.face.job);
    job->thread.join();
    if (job->footage) {
        applyTracking(e, *job);
        return;
    }
    if (!job->error.empty()) {
        showError(e, "Detect face: " + job->error);
        return;
    }
    const Project& p = e.doc.project();
    bool same = p.images.size() == job->imageIds.size();
    for (std::size_t i = 0; same && i < p.images.size(); ++i) {
        same = p.images[i].id == job->imageIds[i] && p.images[i].path == job->imagePaths[i];
    }
    if (!same) {
        e.status = "Detect face: the images changed while detecting; run it again";
        return;
    }
    std::vector<std::string> ids;
    std::vector<std::vector<Vec2>> landmarks;
    std::string missing;
    for (std::size_t i = 0; i < job->found.size(); ++i) {
        if (job->found[i].empty()) {
            missing += (missing.empty() ? "" : ", ") + job->imageIds[i];
        } else {
            ids.push_back(job->imageIds[i]);
            landmarks.push_back(job->found[i]);
        }
    }
    if (ids.empty()) {
        showError(e, "Detect face: no frontal face found on " + missing +
                         " (the detector wants a face at least about 80 pixels wide, looking at the camera)");
        return;
    }
    const std::size_t before = p.features.size();
    if (!runCommand(e, AddFace(ids, landmarks, job->canvasWidth, job->canvasHeight))) {
        return;
    }
    const Project& now = e.doc.project();
    const auto faceFeatures = std::count_if(now.features.begin(), now.features.end(),
                                            [](const Feature& f) { return !f.landmarkIds.empty(); });
    char buf[512];
    std::snprintf(buf, sizeof buf, "Detect face: %lld face features on %zu image%s in %.1f s%s%s",
                  static_cast<long long>(faceFeatures), ids.size(), ids.size() == 1 ? "" : "s", job->seconds,
                  missing.empty() ? "" : "; no face on ", missing.c_str());
    e.status = buf;
    e.face.sectionOpen = true;
    if (e.canvas.viewFitted && !e.canvas.fitWholeCanvas) {
        e.canvas.fitPending = true; // the fit was the canvas for want of a face: now there is one
    }
    testLog(e, "face detected %zu images features %lld (was %zu features)\n", ids.size(),
            static_cast<long long>(faceFeatures), before);
}

bool faceDetectionRunning(const Editor& e)
{
    return e.face.job && !e.face.job->done;
}

void stepExaggeration(Editor& e, double delta)
{
    const std::vector<Vec2>* mean = meanFace(e);
    const ProjectImage* image = faceImage(e);
    if (mean == nullptr || image == nullptr || !hasFaceFeatures(e.doc.project(), image->id)) {
        showError(e, mean == nullptr ? "Exaggerate: " + e.face.meanFaceError
                                     : std::string("Exaggerate: no face features; use Face > Detect face first"));
        return;
    }
    e.face.sectionOpen = true; // the sliders show where the step went
    // From the face's factor; from 1 (the face itself) when the targets are no exaggeration of it (a morph's).
    const double now = currentExaggeration(e).value_or(1.0);
    // Steps land on multiples of 0.5, so K goes 1, 1.5, 2, ... from wherever it was, within the sliders' range.
    const double next =
        std::clamp(delta > 0.0 ? std::floor(now * 2.0 + 1e-6) / 2.0 + 0.5 : std::ceil(now * 2.0 - 1e-6) / 2.0 - 0.5,
                   0.0, kSliderMax);
    if (std::abs(next - now) < 1e-9) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "Exaggeration %.2f: the %s of the sliders", now, delta > 0.0 ? "top" : "bottom");
        e.status = buf;
        testLog(e, "status %s\n", buf);
        return;
    }
    if (exaggerateFace(e, next, {}, 0)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "Exaggeration %.2f", next);
        e.status = buf;
    }
}

std::optional<double> currentExaggeration(Editor& e)
{
    const std::vector<Vec2>* mean = meanFace(e);
    const ProjectImage* image = faceImage(e);
    if (mean == nullptr || image == nullptr || !hasFaceFeatures(e.doc.project(), image->id)) {
        return std::nullopt;
    }
    std::map<std::string, double> factors = faces::estimateFactors(e.doc.project(), *mean, image->id, e.time);
    if (factors.empty()) {
        return std::nullopt;
    }
    const double all = overallFactor(e, factors);
    factors[""] = all;
    if (meaningfulGroups(e.doc.project(), *mean, image->id, e.time, factors, e.canvas.lockedGroups).count("") == 0) {
        return std::nullopt;
    }
    return all;
}

void resetExaggeration(Editor& e)
{
    if (exaggerateFace(e, 1.0, {}, 0)) {
        e.status = "Exaggeration 1: the face itself";
    }
}

void drawFaceSection(Editor& e)
{
    ImGui::SetNextItemOpen(e.face.sectionOpen, ImGuiCond_Always);
    e.face.sectionOpen = ImGui::CollapsingHeader("Face");
    if (!e.face.sectionOpen) {
        return;
    }
    const bool running = faceDetectionRunning(e);
    if (const auto progress = faceTrackingProgress(e)) {
        // Tracking footage: frames done of the clip, and Cancel (seen by the tracker after its current frame).
        const auto [done, total] = *progress;
        const bool cancelling = e.face.job->cancel;
        char label[96];
        if (cancelling) {
            std::snprintf(label, sizeof label, "cancelling at %lld / %lld", static_cast<long long>(done),
                          static_cast<long long>(total));
        } else if (done == 0) {
            std::snprintf(label, sizeof label, "starting (0 / %lld frames)", static_cast<long long>(total));
        } else {
            std::snprintf(label, sizeof label, "%lld / %lld frames", static_cast<long long>(done),
                          static_cast<long long>(total));
        }
        const float fraction = total > 0 ? static_cast<float>(done) / static_cast<float>(total) : 0.0f;
        ImGui::ProgressBar(fraction, ImVec2(-70.0f, 0.0f), label);
        testLogChanged(e, "face progress",
                       "face progress " + std::to_string(done) + " of " + std::to_string(total) + "\n");
        ImGui::SameLine();
        ImGui::BeginDisabled(cancelling);
        if (ImGui::Button("Cancel")) {
            cancelFaceDetection(e);
        }
        logWidget(e, "face-cancel");
        ImGui::EndDisabled();
        tooltip("Stops the tracking after the frame it is on; the project stays as it was.");
    } else {
        ImGui::BeginDisabled(running || e.doc.project().images.empty());
        if (ImGui::Button(running ? "Detecting..." : "Detect face")) {
            startFaceDetection(e);
        }
        ImGui::EndDisabled();
    }
    tooltip("Ctrl+L. Finds the 68 landmarks of the largest face on every image and adds editable lines, triangles\n"
            "and points for brows, eyes, nose, mouth, jaw, cheeks and forehead (and border anchors).\n"
            "On footage the face is tracked through the whole clip, its sources keyed on every frame.\n"
            "Detecting again replaces the face features.");
    const std::vector<Vec2>* mean = meanFace(e);
    if (mean == nullptr) {
        ImGui::TextWrapped("%s", e.face.meanFaceError.c_str());
        return;
    }
    const ProjectImage* image = faceImage(e);
    if (image == nullptr || !hasFaceFeatures(e.doc.project(), image->id)) {
        if (!running) {
            ImGui::TextDisabled("No face features yet: Detect face.");
        }
        return;
    }
    const std::string imageId = image->id;
    const Project& p = e.doc.project();
    const bool animated = p.duration > 0.0;
    if (animated) {
        ImGui::Checkbox("Key at the playhead", &e.face.keyAtPlayhead);
        tooltip("On: the sliders write a key at the playhead, so the clip can grow into the caricature.\n"
                "Off: they set the face features' targets for the whole clip (their keys are replaced).");
    }
    std::map<std::string, double> factors = faces::estimateFactors(p, *mean, imageId, e.time);
    if (!factors.empty()) {
        factors[""] = overallFactor(e, factors);
    }
    const std::set<std::string> meaningful =
        meaningfulGroups(p, *mean, imageId, e.time, factors, e.canvas.lockedGroups);
    if (testLogging(e)) { // the sliders' values, "-" for a group without a factor
        std::string line = "face sliders";
        for (const auto& [group, k] : factors) {
            char item[64];
            std::snprintf(item, sizeof item, " %s=", group.empty() ? "all" : group.c_str());
            line += item;
            if (meaningful.count(group) > 0) {
                std::snprintf(item, sizeof item, "%.2f", k);
                line += item;
            } else {
                line += '-';
            }
        }
        testLogChanged(e, "face sliders", line + "\n");
    }
    ImGui::Text("Exaggeration of '%s'%s", imageId.c_str(),
                animated && e.face.keyAtPlayhead ? (" at " + std::to_string(e.time).substr(0, 5) + " s").c_str() : "");
    tooltip("K = 1 is the face itself, 0 the average face, above 1 a caricature (target = mean + K (source - mean)).\n"
            "Ctrl+] and Ctrl+[ step it by 0.5. The sliders replace hand-made target edits of the face features;\n"
            "groups locked in the Features panel keep theirs.");
    if (meaningful.count("") == 0) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextDisabled("The face features' targets here are no exaggeration of '%s' (in a morph they move "
                            "towards another face), so the sliders show no factor. Moving one sets its targets to "
                            "an exaggeration of this face%s.",
                            imageId.c_str(), animated && e.face.keyAtPlayhead ? ", keyed at the playhead" : "");
        ImGui::PopTextWrapPos();
    }
    const auto slider = [&](const char* label, const std::string& group) {
        const bool shown = meaningful.count(group) > 0;
        double k = shown && factors.count(group) ? factors.at(group) : 1.0;
        const double lo = 0.0;
        const double hi = kSliderMax;
        ImGui::PushID(label);
        const bool changed =
            ImGui::SliderScalar(label, ImGuiDataType_Double, &k, &lo, &hi, shown ? "%.2f" : "(no factor)");
        logWidget(e, std::string("face-") + label);
        std::map<std::string, double> regions; // a group's slider keeps the other groups where they are
        double all = k;
        if (!group.empty()) {
            for (const auto& [g, v] : factors) {
                if (!g.empty()) {
                    regions[g] = meaningful.count(g) > 0 ? v : 1.0;
                }
            }
            regions[group] = k;
            all = meaningful.count("") > 0 && factors.count("") ? factors.at("") : 1.0;
        }
        numericField(e, changed, [all, regions](Editor& editor, std::uint64_t step) {
            exaggerateFace(editor, all, regions, step);
        });
        ImGui::PopID();
    };
    slider("all", "");
    ImGui::Indent();
    for (const char* g : kGroups) {
        if (factors.count(g)) {
            const bool locked = e.canvas.lockedGroups.count(g) > 0;
            ImGui::BeginDisabled(locked);
            slider(g, g);
            ImGui::EndDisabled();
            if (locked) {
                ImGui::SameLine();
                ImGui::TextDisabled("(locked)");
            }
        }
    }
    ImGui::Unindent();
    if (ImGui::Button("Reset to the face")) {
        resetExaggeration(e);
    }
}

#else // no dlib

struct FaceDetectJob {
    bool done = true;
};

void startFaceDetection(Editor& e)
{
    showError(e, "Detect face: this Simplicia was built without dlib (Debian: apt-get install libdlib-dev "
                 "libdlib-data, then rebuild)");
}

void pollFaceDetection(Editor&)
{}

void cancelFaceDetection(Editor&)
{}

void stopFaceDetection(Editor&)
{}

std::optional<std::pair<std::int64_t, std::int64_t>> faceTrackingProgress(const Editor&)
{
    return std::nullopt;
}

bool faceDetectionRunning(const Editor&)
{
    return false;
}

void stepExaggeration(Editor& e, double)
{
    startFaceDetection(e);
}

void resetExaggeration(Editor& e)
{
    startFaceDetection(e);
}

std::optional<double> currentExaggeration(Editor&)
{
    return std::nullopt;
}

void drawFaceSection(Editor& e)
{
    if (ImGui::CollapsingHeader("Face")) {
        ImGui::TextWrapped("Built without dlib: install libdlib-dev and libdlib-data and rebuild for face detection "
                           "and exaggeration.");
    }
    (void)e;
}

#endif

} // namespace simplicia::ui
