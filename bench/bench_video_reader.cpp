// Reading footage (bench/README.md, "Reading footage"): open (index + first frame), every frame in order, and
// frames in random order, with VideoReader. usage: simplicia_bench_video_reader CLIP [RANDOM_READS]
#include "video/video_reader.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

namespace {

double seconds(std::chrono::steady_clock::time_point since)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

} // namespace

int main(int argc, char** argv)
{
    using simplicia::video::VideoReader;
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s CLIP [RANDOM_READS]\n", argv[0]);
        return 2;
    }
    const int randomReads = argc > 2 ? std::atoi(argv[2]) : 50;
    auto start = std::chrono::steady_clock::now();
    auto opened = VideoReader::open(argv[1]);
    if (!opened) {
        std::fprintf(stderr, "%s\n", opened.error().message.c_str());
        return 2;
    }
    VideoReader& reader = *opened;
    const double openSeconds = seconds(start);
    std::printf("%s: %s %dx%d, %d/%d fps, %lld frames, open (index + first frame) %.1f ms\n", argv[1],
                reader.codecName(), reader.width(), reader.height(), reader.frameRate().num, reader.frameRate().den,
                static_cast<long long>(reader.frameCount()), openSeconds * 1e3);

    simplicia::Image img;
    start = std::chrono::steady_clock::now();
    for (std::int64_t k = 0; k < reader.frameCount(); ++k) {
        if (auto r = reader.read(k, img); !r) {
            std::fprintf(stderr, "%s\n", r.error().message.c_str());
            return 1;
        }
    }
    const double sequential = seconds(start);
    std::printf("in order: %lld frames in %.2f s, %.1f frames/s (%lld seeks)\n",
                static_cast<long long>(reader.frameCount()), sequential,
                static_cast<double>(reader.frameCount()) / sequential, static_cast<long long>(reader.stats().seeks));

    std::mt19937 rng(1);
    std::uniform_int_distribution<std::int64_t> pick(0, reader.frameCount() - 1);
    const auto before = reader.stats();
    start = std::chrono::steady_clock::now();
    for (int i = 0; i < randomReads; ++i) {
        if (auto r = reader.read(pick(rng), img); !r) {
            std::fprintf(stderr, "%s\n", r.error().message.c_str());
            return 1;
        }
    }
    const double random = seconds(start);
    const auto after = reader.stats();
    std::printf("random order: %d frames in %.2f s, %.1f frames/s (%lld seeks, %.1f pictures decoded a frame)\n",
                randomReads, random, randomReads / random, static_cast<long long>(after.seeks - before.seeks),
                static_cast<double>(after.picturesDecoded - before.picturesDecoded) / randomReads);
    return 0;
}
