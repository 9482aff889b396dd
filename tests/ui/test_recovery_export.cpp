// Autosave / recovery files and the export job (in process, through the export library), without a window.
#include "ui/export_job.h"
#include "ui/recovery.h"

#include "core/project_io.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace simplicia::ui {
namespace {

namespace fs = std::filesystem;

class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value)
        : m_name(name)
    {
        if (const char* old = std::getenv(name)) {
            m_old = old;
            m_had = true;
        }
        value != nullptr ? ::setenv(name, value, 1) : ::unsetenv(name);
    }
    ~ScopedEnv() { m_had ? ::setenv(m_name, m_old.c_str(), 1) : ::unsetenv(m_name); }

private:
    const char* m_name;
    std::string m_old;
    bool m_had = false;
};

TEST(Recovery, IntervalFromTheEnvironment)
{
    {
        ScopedEnv env("SIMPLICIA_AUTOSAVE_SECONDS", "2.5");
        EXPECT_EQ(autosaveInterval(), 2.5);
    }
    for (const char* bad : {"", "0", "-3", "soon", "5s"}) {
        ScopedEnv env("SIMPLICIA_AUTOSAVE_SECONDS", bad);
        EXPECT_EQ(autosaveInterval(), 30.0) << bad;
    }
}

TEST(Recovery, FileIsNamedAfterTheProjectUnderXdgState)
{
    ScopedEnv state("XDG_STATE_HOME", "/tmp/simplicia-state-test");
    const fs::path a = recoveryPath("/some/where/face.simplicia.json");
    EXPECT_EQ(a.parent_path(), fs::path("/tmp/simplicia-state-test/simplicia/recovery"));
    EXPECT_TRUE(a.filename().string().starts_with("face-")) << a;
    EXPECT_NE(a, recoveryPath("/else/where/face.simplicia.json")); // same name, other project
    EXPECT_EQ(recoveryPath("").filename(), fs::path("untitled.simplicia.json"));
    ScopedEnv noState("XDG_STATE_HOME", nullptr);
    ScopedEnv config("XDG_CONFIG_HOME", "/tmp/simplicia-config-test");
    EXPECT_EQ(recoveryFolder(), fs::path("/tmp/simplicia-config-test/simplicia/recovery"));
}

TEST(Recovery, RoundTripKeepsTheProjectAndItsImagePaths)
{
    const fs::path dir = fs::temp_directory_path() / ("simplicia-recovery-test-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "faces");
    fs::copy_file(fs::path(SIMPLICIA_SOURCE_DIR) / "examples/faces/grace_hopper.jpg", dir / "faces/grace_hopper.jpg");
    fs::copy_file(fs::path(SIMPLICIA_SOURCE_DIR) / "examples/hopper_caricature.simplicia.json",
                  dir / "hopper.simplicia.json");
    auto loaded = loadProject(dir / "hopper.simplicia.json");
    ASSERT_TRUE(loaded.has_value());
    const Project original = loaded->project;
    Project changed = original;
    changed.duration = 2.0;
    changed.features.pop_back();
    // The recovery file must be newer than the project file.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const fs::path file = dir / "state" / "hopper-x.simplicia.json";
    ASSERT_TRUE(writeRecovery(changed, file).has_value());
    auto back = readRecovery(file, dir / "hopper.simplicia.json", original);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, changed); // image paths as the project writes them, not the absolute ones of the file
    EXPECT_EQ(back->images[0].path, original.images[0].path);
    // Saved since: the recovery file is stale and not offered.
    fs::last_write_time(dir / "hopper.simplicia.json", fs::last_write_time(file) + std::chrono::seconds(5));
    EXPECT_FALSE(readRecovery(file, dir / "hopper.simplicia.json", original).has_value());
    removeRecovery(file);
    EXPECT_FALSE(fs::exists(file));
    EXPECT_FALSE(readRecovery(file, dir / "hopper.simplicia.json", original).has_value());
    fs::remove_all(dir);
}

TEST(Export, OptionsAreThoseOfSimpliciaRender)
{
    ExportRequest video;
    video.output = "/out/clip.mp4";
    video.quality = 90;
    ExportOptions o = exportOptions(video);
    EXPECT_EQ(o.output, "/out/clip.mp4");
    EXPECT_EQ(o.quality, 90);
    EXPECT_EQ(o.size, "");
    EXPECT_FALSE(o.fps);
    EXPECT_FALSE(o.time);
    EXPECT_EQ(o.backend, "auto");
    EXPECT_TRUE(o.quiet);
    video.width = 640;
    video.height = 360;
    video.fps = 24.0;
    o = exportOptions(video);
    EXPECT_EQ(o.size, "640x360");
    EXPECT_EQ(o.fps, 24.0);
    ExportRequest still;
    still.output = "/out/f.exr";
    still.still = true;
    still.time = 0.1; // not a binary fraction: passed as the double itself, not as text
    still.quality = 10;
    o = exportOptions(still);
    EXPECT_EQ(o.time, 0.1);
    EXPECT_EQ(o.quality, video::kDefaultQuality); // a still takes no --quality
    EXPECT_FALSE(o.fps);
}

/// Waits for the job (at most `seconds`); true when it finished.
bool waitFor(const ExportJob& job, double seconds)
{
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!job.finished() && std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return job.finished();
}

std::vector<std::string> filesIn(const fs::path& dir)
{
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) {
        names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

class ExportJobTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        m_dir = fs::temp_directory_path() / ("simplicia-export-job-test-" + std::to_string(::getpid()));
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
        auto loaded = loadProject(fs::path(SIMPLICIA_SOURCE_DIR) / "examples/hopper_animated.simplicia.json");
        ASSERT_TRUE(loaded) << loaded.error().message;
        m_project = loaded->project;
    }
    void TearDown() override { fs::remove_all(m_dir); }

    fs::path m_dir;
    Project m_project;
};

TEST_F(ExportJobTest, ExportsInProcessReportingEveryFrame)
{
    ExportRequest request;
    request.output = m_dir / "frame_%04d.png";
    request.width = 64;
    request.height = 75;
    request.fps = 5.0; // 3 s: frames 0..15
    ExportJob job;
    std::string error;
    ASSERT_TRUE(job.start(m_project, request, error)) << error;
    ASSERT_TRUE(waitFor(job, 120.0));
    EXPECT_EQ(job.result(), "");
    EXPECT_EQ(job.total(), 16);
    EXPECT_EQ(job.done(), 16);
    const std::vector<std::string> files = filesIn(m_dir);
    ASSERT_EQ(files.size(), 16u); // the frames and nothing else (no temporary)
    EXPECT_EQ(files.front(), "frame_0000.png");
    EXPECT_EQ(files.back(), "frame_0015.png");
}

TEST_F(ExportJobTest, CancelLeavesNoVideoAndRefusalsComeBackAsResults)
{
    ExportRequest request;
    request.output = m_dir / "clip.mp4";
    ExportJob job;
    std::string error;
    ASSERT_TRUE(job.start(m_project, request, error)) << error;
    job.cancel();
    ASSERT_TRUE(waitFor(job, 120.0));
    EXPECT_EQ(job.result(), "cancelled");
    EXPECT_TRUE(filesIn(m_dir).empty()); // neither the clip nor its temporary

    request.output = m_dir / "clip.unknownext";
    ASSERT_TRUE(job.start(m_project, request, error)) << error;
    ASSERT_TRUE(waitFor(job, 60.0));
    EXPECT_EQ(job.result(), (m_dir / "clip.unknownext").string() +
                                ": unknown output format '.unknownext' (use .png, .jpg, .tif or .exr, "
                                "DIR/frame_%04d.png for a sequence, or .mp4, .webm, .gif)");
}

} // namespace
} // namespace simplicia::ui
