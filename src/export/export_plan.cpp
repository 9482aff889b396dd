// Planning an export: everything that can be checked is checked before the first pixel is rendered.
#include "export/export.h"

#include "core/file_io.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "core/track.h"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace simplicia {

namespace {

namespace fs = std::filesystem;

/// The pattern of `path`, nullopt if it has no '%', or an error for a '%' that is not one frame number.
Expected<std::optional<FramePattern>> parsePattern(const std::string& path)
{
    const std::size_t at = path.find('%');
    if (at == std::string::npos) {
        return std::optional<FramePattern>{};
    }
    FramePattern p;
    p.prefix = path.substr(0, at);
    std::size_t i = at + 1;
    if (i < path.size() && path[i] == '0') {
        p.zero = true;
        ++i;
    }
    std::size_t digitsStart = i;
    while (i < path.size() && std::isdigit(static_cast<unsigned char>(path[i])) && i - digitsStart < 2) {
        ++i;
    }
    if (i > digitsStart) {
        p.width = std::stoi(path.substr(digitsStart, i - digitsStart));
    }
    if (i >= path.size() || path[i] != 'd') {
        return fail(path + ": a '%' in an output path must be a frame number such as %04d");
    }
    p.suffix = path.substr(i + 1);
    if (p.suffix.find('%') != std::string::npos) {
        return fail(path + ": only one frame number (%d) is allowed in an output path");
    }
    return std::optional<FramePattern>{p};
}

fs::path folderOf(const fs::path& file)
{
    return file.parent_path().empty() ? fs::path(".") : file.parent_path();
}

/// The folder a file goes into exists and can be written.
Expected<void> checkFolder(const std::string& what, const fs::path& file)
{
    const fs::path dir = folderOf(file);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return fail(what + ": folder '" + dir.string() + "' does not exist");
    }
    if (access(dir.c_str(), W_OK) != 0) {
        return fail(what + ": folder '" + dir.string() + "' is not writable");
    }
    return {};
}

Expected<std::pair<std::int64_t, std::int64_t>> parseFrames(const std::string& s, std::int64_t n)
{
    long long a = 0;
    long long b = 0;
    char tail = 0;
    if (std::sscanf(s.c_str(), "%lld-%lld%c", &a, &b, &tail) != 2) {
        return fail("--frames " + s + ": expected A-B (0-based, inclusive), e.g. 0-44");
    }
    if (a < 0 || b < a || b >= n) {
        return fail("--frames " + s + " is outside the clip (frames 0 to " + std::to_string(n - 1) + ")");
    }
    return std::pair<std::int64_t, std::int64_t>{a, b};
}

Expected<std::pair<int, int>> parseSize(const std::string& s)
{
    int w = 0;
    int h = 0;
    char tail = 0;
    if (std::sscanf(s.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0) {
        return fail("--size " + s + ": expected WxH, e.g. 1280x720");
    }
    if (w > kMaxSide || h > kMaxSide || static_cast<std::int64_t>(w) * h > kMaxPixels) {
        return fail("--size " + s + " is larger than the limit of " + std::to_string(kMaxSide) + " px a side");
    }
    return std::pair<int, int>{w, h};
}

/// The output's kind from its path (a frame pattern, a video extension or an image format), and its folder.
Expected<void> planOutput(ExportPlan& plan)
{
    const std::string& output = plan.options.output;
    const fs::path out(output);
    auto pattern = parsePattern(output);
    if (!pattern) {
        return std::unexpected(pattern.error());
    }
    if (*pattern) {
        plan.kind = OutputKind::Sequence;
        plan.pattern = *pattern;
        if (!canWriteImageFormat(fs::path(plan.pattern->format(0)))) {
            return fail(output + ": unknown image format '" + out.extension().string() +
                        "' for a sequence (use .png, .tif or .exr)");
        }
    } else if (auto vf = video::videoFormatFor(out)) {
        plan.kind = OutputKind::Video;
        plan.videoFormat = *vf;
    } else if (out.extension().empty() || !canWriteImageFormat(out)) {
        return fail(output + ": unknown output format '" + out.extension().string() +
                    "' (use .png, .jpg, .tif or .exr, DIR/frame_%04d.png for a sequence, or .mp4, .webm, .gif)");
    }
    if (auto f = checkFolder(output, out); !f) {
        return f;
    }
    // Temporaries that an earlier, killed render left beside the output (their process is gone).
    removeStaleTemporaries(folderOf(out));
    return {};
}

/// --fps, then the still's time or the range of frames.
Expected<void> planFrames(ExportPlan& plan)
{
    const ExportOptions& o = plan.options;
    Project& project = plan.project;
    if (o.fps) {
        if (!std::isfinite(*o.fps) || *o.fps <= 0.0 || *o.fps > 1000.0) {
            return fail("--fps must be above 0 and at most 1000");
        }
        project.fps = *o.fps;
        if (project.frameCount() > kMaxFrames) {
            return fail("--fps " + std::to_string(*o.fps) + " makes the clip longer than the limit of " +
                        std::to_string(kMaxFrames) + " frames");
        }
    }
    const std::int64_t n = project.frameCount();
    if (plan.kind == OutputKind::Still) {
        if (!o.frames.empty()) {
            return fail("--frames needs a sequence (DIR/frame_%04d.png) or a video output; use --frame for a still");
        }
        if (o.time) {
            if (!std::isfinite(*o.time) || *o.time < 0.0 || *o.time > project.duration) {
                char buf[128];
                std::snprintf(buf, sizeof buf, "--time %g is outside the clip (0 to %g s)", *o.time, project.duration);
                return fail(buf);
            }
            plan.stillTime = *o.time;
        } else if (o.frame) {
            if (*o.frame < 0 || *o.frame >= n) {
                return fail("--frame " + std::to_string(*o.frame) + " is outside the clip (0 to " +
                            std::to_string(n - 1) + ")");
            }
            plan.stillTime = project.frameTime(*o.frame);
        }
        return {};
    }
    if (o.time || o.frame) {
        return fail(std::string(o.time ? "--time" : "--frame") +
                    " picks one frame for a still; use --frames A-B for a sequence or a video");
    }
    plan.first = 0;
    plan.last = n - 1;
    if (!o.frames.empty()) {
        auto range = parseFrames(o.frames, n);
        if (!range) {
            return std::unexpected(range.error());
        }
        plan.first = range->first;
        plan.last = range->second;
    }
    return {};
}

/// --stmap and --audio.
Expected<void> planExtras(ExportPlan& plan)
{
    const ExportOptions& o = plan.options;
    if (!o.stmap.empty()) {
        auto sp = parsePattern(o.stmap);
        if (!sp) {
            return std::unexpected(sp.error());
        }
        plan.stmapPattern = *sp;
        if (!plan.stmapPattern && plan.kind != OutputKind::Still) {
            return fail("--stmap " + o.stmap + ": needs a frame number for a sequence, e.g. DIR/uv_%04d.exr");
        }
        const fs::path first = plan.stmapPattern ? fs::path(plan.stmapPattern->format(plan.first)) : fs::path(o.stmap);
        if (first.extension() != ".exr") {
            return fail("--stmap " + o.stmap + ": UV maps are written as .exr");
        }
        if (auto f = checkFolder("--stmap " + o.stmap, first); !f) {
            return f;
        }
        removeStaleTemporaries(folderOf(first));
    }
    if (!o.audio.empty() && o.noAudio) {
        return fail("--audio " + o.audio + ": cannot be given with --no-audio");
    }
    if (!o.audio.empty()) {
        if (plan.kind != OutputKind::Video || plan.videoFormat == video::VideoFormat::Gif) {
            return fail("--audio needs an .mp4 or .webm output");
        }
        if (auto a = video::checkAudioFile(o.audio); !a) {
            return a;
        }
    }
    return {};
}

/// The output size: the canvas (which may come from the first image's header), or --size.
Expected<void> planSize(ExportPlan& plan)
{
    auto canvas = resolveCanvas(plan.project);
    if (!canvas) {
        return fail(plan.source + ": " + canvas.error().message);
    }
    plan.width = canvas->width;
    plan.height = canvas->height;
    if (!plan.options.size.empty()) {
        auto size = parseSize(plan.options.size);
        if (!size) {
            return std::unexpected(size.error());
        }
        plan.width = size->first;
        plan.height = size->second;
    }
    return {};
}

} // namespace

std::string FramePattern::format(std::int64_t k) const
{
    std::string digits = std::to_string(k);
    if (static_cast<int>(digits.size()) < width) {
        digits.insert(0, static_cast<std::size_t>(width) - digits.size(), zero ? '0' : ' ');
    }
    return prefix + digits + suffix;
}

Expected<ExportPlan> planExport(Project project, std::string source, ExportOptions options)
{
    ExportPlan plan;
    plan.project = std::move(project);
    // A clip keyed on every frame holds its keys in the memory of the render (docs/performance.md, "Long clips"):
    // the picture does not use the landmarks of footage (the features' keys carry them; 1.1 kB a frame), and the
    // targets `exaggerate` writes are held flat.
    for (ProjectImage& img : plan.project.images) {
        img.landmarkKeys = PointKeys{};
    }
    compactTargets(plan.project);
    plan.source = std::move(source);
    plan.options = std::move(options);
    for (Expected<void> (*step)(ExportPlan&) : {planOutput, planFrames, planExtras, planSize}) {
        if (auto ok = step(plan); !ok) {
            return std::unexpected(ok.error());
        }
    }
    return plan;
}

} // namespace simplicia
