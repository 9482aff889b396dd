#pragma once
// Footage for the video tests, made at test time by the ffmpeg command-line tool: the numbered test picture, whose
// frame n shows n in binary along its top (eight 20x24 blocks, block b white when bit b of n is set) over a texture
// that moves with n, so a frame's number can be read back from its pixels.
#include "core/image.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>

namespace simplicia::video {

namespace fs = std::filesystem;

inline fs::path workDir()
{
    const fs::path dir = fs::path(SIMPLICIA_TEST_OUTPUT_DIR) / "video_reader";
    fs::create_directories(dir);
    return dir;
}

/// Runs `ffmpeg ARGS OUT` once for these arguments: the clip is kept under a name that carries a hash of them, so
/// the test processes (one per test under ctest) share it, and written under a temporary name first, so that two
/// processes making it at once never read half a file.
inline fs::path makeClip(const std::string& name, const std::string& args)
{
    std::ostringstream id;
    id << std::hex << std::hash<std::string>{}(args);
    const fs::path out = workDir() / (id.str() + "-" + name);
    if (fs::exists(out)) {
        return out;
    }
    const fs::path tmp = workDir() / (".tmp-" + std::to_string(::getpid()) + "-" + name);
    const std::string command =
        std::string(SIMPLICIA_FFMPEG) + " -nostdin -v error -y " + args + " '" + tmp.string() + "'";
    if (std::system(command.c_str()) != 0) {
        ADD_FAILURE() << "ffmpeg failed: " << command;
        return out;
    }
    fs::rename(tmp, out);
    return out;
}

/// The numbered test picture: 160x120, 25 fps, `frames` frames; `extra` filters follow.
inline std::string numberedSource(int frames, const std::string& extra = "")
{
    return "-f lavfi -i \"nullsrc=s=160x120:r=25,trim=end_frame=" + std::to_string(frames) +
           ",format=yuv420p,geq=lum='if(lt(Y,24),if(mod(floor(N/pow(2,floor(X/20))),2),235,16),"
           "mod(2*X+Y+5*N,200)+16)':cb='128+50*sin(N/5+X/25)':cr='128+50*cos(N/7+Y/20)'" +
           extra + "\"";
}

inline /// The number a frame of the numbered clips shows.
    int
    frameNumber(const Image& img)
{
    int n = 0;
    for (int b = 0; b < 8; ++b) {
        double sum = 0.0;
        int count = 0;
        for (int y = 6; y < 18; ++y) {
            for (int x = b * 20 + 5; x < b * 20 + 15; ++x) {
                const glm::vec4 c = img.at(x, y);
                sum += (c.r + c.g + c.b) / 3.0;
                ++count;
            }
        }
        if (sum / count > 0.5) {
            n |= 1 << b;
        }
    }
    return n;
}

} // namespace simplicia::video
