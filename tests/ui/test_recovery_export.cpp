// Autosave / recovery files and the export job's `simplicia render` arguments, without a window.
#include "ui/export_job.h"
#include "ui/recovery.h"

#include "core/project_io.h"

#include <gtest/gtest.h>

#include <unistd.h>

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

TEST(Export, RenderArguments)
{
    ExportRequest video;
    video.output = "/out/clip.mp4";
    video.quality = 90;
    EXPECT_EQ(renderArguments("/s/p.json", video),
              (std::vector<std::string>{"render", "/s/p.json", "-o", "/out/clip.mp4", "--quality", "90"}));
    video.width = 640;
    video.height = 360;
    video.fps = 24.0;
    EXPECT_EQ(renderArguments("/s/p.json", video),
              (std::vector<std::string>{"render", "/s/p.json", "-o", "/out/clip.mp4", "--size", "640x360", "--fps",
                                        "24", "--quality", "90"}));
    ExportRequest still;
    still.output = "/out/f.exr";
    still.still = true;
    still.time = 0.5;
    EXPECT_EQ(renderArguments("/s/p.json", still),
              (std::vector<std::string>{"render", "/s/p.json", "-o", "/out/f.exr", "--time", "0.5"}));
}

} // namespace
} // namespace simplicia::ui
