// simplicia landmarks VIDEO -o PROJECT [--points-csv PTS.csv] [--face N] [--factor K]: one face tracked through
// footage (faces/face_tracker.h), written as a project whose landmarks and face-feature sources are keyed on every
// frame (docs/faces.md "Tracking footage", docs/project-format.md "Footage").
#include "app/cmd_landmarks.h"
#include "app/commands.h"
#include "app/progress.h"

#include "core/file_io.h"
#include "core/project_io.h"
#include "faces/face_features.h"
#include "faces/face_tracker.h"
#include "faces/landmarks.h"
#include "video/clip_frames.h"
#include "video/video_reader.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace simplicia::app {

namespace {

/// Every frame through faces::trackClip, with the progress line on stderr.
Expected<faces::ClipTrack> trackFootage(video::VideoReader& reader, const faces::LandmarkDetector& detector,
                                        int faceIndex, bool quiet)
{
    faces::TrackOptions options;
    options.faceIndex = faceIndex;
    const std::int64_t n = reader.frameCount();
    Progress progress(reader.path().filename().string() + " (tracking)", n, quiet);
    Image scratch;
    auto tracked = faces::trackClip(
        n, reader.frameRate().value(),
        [&](std::int64_t k, Image& out) { return video::readUpright(reader, k, out, scratch); }, detector, options,
        [&](std::int64_t done) {
            if (done < n) {
                progress.update(done); // the last, "took" line only once the clip has a face
            }
            return true;
        });
    if (tracked) {
        progress.update(n);
    }
    progress.finish();
    return tracked;
}

Expected<void> writePointsCsv(const std::string& path, const std::vector<std::vector<Vec2>>& frames)
{
    std::string text = "frame,point,x,y\n";
    char line[96];
    for (std::size_t k = 0; k < frames.size(); ++k) {
        for (std::size_t p = 0; p < frames[k].size(); ++p) {
            std::snprintf(line, sizeof line, "%zu,%zu,%.4f,%.4f\n", k, p, frames[k][p].x, frames[k][p].y);
            text += line;
        }
    }
    auto file = AtomicFile::create(path);
    if (!file) {
        return fail("--points-csv " + path + ": cannot write (" + file.error().message + ")");
    }
    if (auto w = file->write(text); !w) {
        return fail("--points-csv " + path + ": cannot write (" + w.error().message + ")");
    }
    if (auto c = file->commit(); !c) {
        return fail("--points-csv " + path + ": cannot write (" + c.error().message + ")");
    }
    return {};
}

} // namespace

int runFootageLandmarks(const LandmarksArgs& args)
{
    auto factors = faces::exaggerateFactors(args.factor, args.regions);
    if (!factors) {
        return badInput(factors.error().message);
    }
    auto reader = video::VideoReader::open(args.image);
    if (!reader) {
        return badInput(reader.error().message);
    }
    auto detector = faces::LandmarkDetector::load(faces::modelPath());
    if (!detector) {
        return badInput(detector.error().message);
    }
    const auto start = std::chrono::steady_clock::now();
    auto tracked = trackFootage(*reader, *detector, args.face, args.quiet);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!tracked) {
        return badInput(args.image + ": " + tracked.error().message);
    }
    VideoClip clip = video::describeClip(*reader);
    clip.lost = tracked->lost;
    const std::string id = args.id.empty() ? idFromPath(args.image) : args.id;
    Project project = faces::footageProject(pathFrom(args.output, args.image), id, clip, tracked->frames);
    project.defaults.mapping = args.mapping == "forward" ? Mapping::Forward : Mapping::Flow;
    if (args.factor || !factors->regions.empty()) {
        if (auto done = faces::exaggerate(project, detector->meanShape(), *factors); !done) {
            return badInput(done.error().message);
        }
    }
    if (auto reparsed = parseProject(serializeProject(project), args.output); !reparsed) {
        return badInput("internal: the project built from the tracked landmarks does not load: " +
                        reparsed.error().message);
    }
    if (!args.pointsCsv.empty()) {
        if (auto csv = writePointsCsv(args.pointsCsv, tracked->frames); !csv) {
            return badInput(csv.error().message);
        }
    }
    if (auto saved = saveProject(project, args.output); !saved) {
        return badInput(saved.error().message);
    }
    const auto frames = static_cast<double>(tracked->frames.size());
    if (args.stats) {
        std::fprintf(stderr, "landmarks: %.0f frames tracked in %.2f s (%.1f frames/s), %lld detections\n", frames,
                     seconds, frames / seconds, static_cast<long long>(tracked->detections));
    }
    if (!args.quiet) {
        for (const auto& [a, b] : tracked->lost) {
            std::fprintf(stderr, "simplicia: note: %s: the face was lost in frames %lld-%lld (landmarks held)\n",
                         args.image.c_str(), static_cast<long long>(a), static_cast<long long>(b));
        }
        std::printf("%s\n", args.output.c_str());
    }
    return kExitOk;
}

} // namespace simplicia::app
