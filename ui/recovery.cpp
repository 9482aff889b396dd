#include "ui/recovery.h"

#include "core/project_io.h"

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <system_error>

namespace simplicia::ui {

double autosaveInterval()
{
    if (const char* env = std::getenv("SIMPLICIA_AUTOSAVE_SECONDS"); env != nullptr && *env != '\0') {
        char* end = nullptr;
        const double v = std::strtod(env, &end);
        if (end != env && *end == '\0' && v > 0.0 && v < 1e9) {
            return v;
        }
    }
    return 30.0;
}

std::filesystem::path recoveryFolder()
{
    for (const char* var : {"XDG_STATE_HOME", "XDG_CONFIG_HOME"}) {
        if (const char* dir = std::getenv(var); dir != nullptr && *dir == '/') {
            return std::filesystem::path(dir) / "simplicia" / "recovery";
        }
    }
    const char* home = std::getenv("HOME");
    return std::filesystem::path(home != nullptr ? home : "/tmp") / ".local" / "state" / "simplicia" / "recovery";
}

std::filesystem::path recoveryPath(const std::filesystem::path& projectPath)
{
    if (projectPath.empty()) {
        return recoveryFolder() / "untitled.simplicia.json";
    }
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::weakly_canonical(std::filesystem::absolute(projectPath, ec), ec);
    std::string name = projectPath.filename().string();
    if (const std::size_t dot = name.find('.'); dot != std::string::npos && dot > 0) {
        name.resize(dot);
    }
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016zx", std::hash<std::string>{}(abs.string()));
    return recoveryFolder() / (name + "-" + hash + ".simplicia.json");
}

Expected<void> writeRecovery(const Project& project, const std::filesystem::path& file)
{
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    if (ec) {
        return fail("cannot make " + file.parent_path().string() + ": " + ec.message());
    }
    Project copy = project;
    for (ProjectImage& img : copy.images) {
        img.path = std::filesystem::absolute(project.resolvedImagePath(img), ec).string();
    }
    return saveProject(copy, file);
}

std::optional<Project> readRecovery(const std::filesystem::path& file, const std::filesystem::path& projectPath,
                                    const Project& original)
{
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) {
        return std::nullopt;
    }
    const auto recoveredTime = std::filesystem::last_write_time(file, ec);
    if (ec) {
        return std::nullopt;
    }
    if (!projectPath.empty()) {
        const auto projectTime = std::filesystem::last_write_time(projectPath, ec);
        if (!ec && recoveredTime <= projectTime) {
            return std::nullopt; // saved since: the recovery file is stale
        }
    }
    auto loaded = loadProject(file);
    if (!loaded) {
        return std::nullopt;
    }
    Project p = std::move(loaded->project);
    p.baseDir = original.baseDir;
    for (ProjectImage& img : p.images) {
        const ProjectImage* before = original.image(img.id);
        if (before != nullptr &&
            std::filesystem::absolute(original.resolvedImagePath(*before), ec).lexically_normal() ==
                std::filesystem::path(img.path).lexically_normal()) {
            img.path = before->path;
        }
    }
    return p;
}

void removeRecovery(const std::filesystem::path& file)
{
    std::error_code ec;
    std::filesystem::remove(file, ec);
}

} // namespace simplicia::ui
