// Tracking a face through footage end to end (bench/README.md, "Tracking a face"): every frame decoded with
// VideoReader and pushed to the FaceTracker, timed apart (decode, tracking), with how often the detector ran and the
// frames where the face was not fitted. usage: simplicia_bench_face_tracker CLIP [CSV]
// CSV (optional): the tracked points as frame,point,x,y.
#include "faces/face_tracker.h"
#include "video/video_reader.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point from, Clock::time_point to)
{
    return std::chrono::duration<double>(to - from).count();
}

} // namespace

int main(int argc, char** argv)
{
    using namespace simplicia;
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s CLIP [CSV]\n", argv[0]);
        return 2;
    }
    auto detector = faces::LandmarkDetector::load(faces::modelPath());
    if (!detector) {
        std::fprintf(stderr, "%s\n", detector.error().message.c_str());
        return 2;
    }
    const auto start = Clock::now();
    auto opened = video::VideoReader::open(argv[1]);
    if (!opened) {
        std::fprintf(stderr, "%s\n", opened.error().message.c_str());
        return 2;
    }
    video::VideoReader& reader = *opened;
    std::FILE* csv = argc > 2 ? std::fopen(argv[2], "w") : nullptr;
    if (csv != nullptr) {
        std::fprintf(csv, "frame,point,x,y\n");
    }
    faces::FaceTracker tracker(*detector, reader.frameRate().value());
    Image frame;
    double decode = 0.0;
    double track = 0.0;
    std::int64_t notFound = 0;
    std::int64_t firstMiss = -1;
    for (std::int64_t k = 0; k < reader.frameCount(); ++k) {
        const auto t0 = Clock::now();
        if (auto r = reader.read(k, frame); !r) {
            std::fprintf(stderr, "%s\n", r.error().message.c_str());
            return 1;
        }
        const auto t1 = Clock::now();
        const faces::TrackedFrame t = tracker.push(frame);
        const auto t2 = Clock::now();
        decode += seconds(t0, t1);
        track += seconds(t1, t2);
        if (!t.found) {
            ++notFound;
            if (firstMiss < 0) {
                firstMiss = k;
            }
        }
        if (csv != nullptr) {
            for (std::size_t i = 0; i < t.landmarks.size(); ++i) {
                std::fprintf(csv, "%lld,%zu,%.3f,%.3f\n", static_cast<long long>(k), i, t.landmarks[i].x,
                             t.landmarks[i].y);
            }
        }
    }
    const double total = seconds(start, Clock::now());

    const auto n = static_cast<double>(reader.frameCount());
    std::printf("%s: %dx%d, %lld frames at %.3f fps\n", argv[1], reader.width(), reader.height(),
                static_cast<long long>(reader.frameCount()), reader.frameRate().value());
    std::printf("end to end (open, decode, track): %.2f s, %.1f frames/s\n", total, n / total);
    std::printf("decode %.1f ms a frame, track %.1f ms a frame; detector on %lld frames; face not fitted on %lld "
                "frames (first %lld)\n",
                decode / n * 1e3, track / n * 1e3, static_cast<long long>(tracker.detections()),
                static_cast<long long>(notFound), static_cast<long long>(firstMiss));
    // The parts, on the first frame, median of 9 runs each: what a tracked frame, a check and a lost frame cost.
    if (auto r = reader.read(0, frame); !r) {
        std::fprintf(stderr, "%s\n", r.error().message.c_str());
        return 1;
    }
    const auto median = [](const auto& run) {
        std::vector<double> ms;
        for (int i = 0; i < 9; ++i) {
            const auto t0 = Clock::now();
            run();
            ms.push_back(seconds(t0, Clock::now()) * 1e3);
        }
        std::sort(ms.begin(), ms.end());
        return ms[ms.size() / 2];
    };
    const faces::GreyFrame grey(frame);
    const std::vector<faces::DetectedFace> first = detector->detect(grey);
    const double greyMs = median([&] { const faces::GreyFrame g(frame); });
    const double detectMs = median([&] { (void)detector->detect(grey); });
    const faces::FaceBox all{0.0, 0.0, static_cast<double>(frame.width), static_cast<double>(frame.height)};
    const double fullMs = median([&] { (void)detector->findFaces(grey, all, 1.0); });
    if (!first.empty()) {
        const faces::FaceBox b = first[0].box;
        const double w = b.right - b.left;
        const faces::FaceBox region{b.left - 0.75 * w, b.top - 0.75 * w, b.right + 0.75 * w, b.bottom + 0.75 * w};
        const double regionMs = median([&] { (void)detector->findFaces(grey, region, std::min(1.0, 100.0 / w)); });
        const double fitMs = median([&] { (void)detector->fit(grey, b); });
        std::printf("parts (frame 0, face box %.0f px): grey %.2f ms, one fit %.2f ms, check around the face %.1f ms, "
                    "whole frame at 1:1 %.1f ms, first detection (detect) %.1f ms\n",
                    w, greyMs, fitMs, regionMs, fullMs, detectMs);
    }
    if (csv != nullptr) {
        std::fclose(csv);
    }
    return 0;
}
