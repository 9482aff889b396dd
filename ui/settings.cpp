#include "ui/settings.h"

#include "core/file_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <system_error>

namespace simplicia::ui {

void Settings::addRecent(const std::filesystem::path& path)
{
    std::error_code ec;
    std::filesystem::path abs = std::filesystem::absolute(path, ec);
    const std::string s = (ec ? path : abs).lexically_normal().string();
    std::erase(recentFiles, s);
    recentFiles.insert(recentFiles.begin(), s);
    if (recentFiles.size() > kMaxRecent) {
        recentFiles.resize(kMaxRecent);
    }
}

std::filesystem::path settingsFolder()
{
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg != nullptr && *xdg == '/') {
        return std::filesystem::path(xdg) / "simplicia";
    }
    if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
        return std::filesystem::path(home) / ".config" / "simplicia";
    }
    return std::filesystem::path(".simplicia");
}

Settings loadSettings()
{
    Settings s;
    const auto text = readInputFile(settingsFolder() / "settings.json", kSettingsInput);
    if (!text) {
        return s;
    }
    const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
    if (!j.is_object()) {
        return s;
    }
    if (auto w = j.find("window");
        w != j.end() && w->is_array() && w->size() == 2 && (*w)[0].is_number_integer() && (*w)[1].is_number_integer()) {
        s.windowWidth = std::clamp((*w)[0].get<int>(), 400, 8192);
        s.windowHeight = std::clamp((*w)[1].get<int>(), 300, 8192);
    }
    if (auto r = j.find("recent"); r != j.end() && r->is_array()) {
        for (const auto& item : *r) {
            if (item.is_string() && s.recentFiles.size() < Settings::kMaxRecent) {
                s.recentFiles.push_back(item.get<std::string>());
            }
        }
    }
    return s;
}

void saveSettings(const Settings& settings)
{
    std::error_code ec;
    const std::filesystem::path folder = settingsFolder();
    std::filesystem::create_directories(folder, ec);
    nlohmann::json j;
    j["window"] = {settings.windowWidth, settings.windowHeight};
    j["recent"] = settings.recentFiles;
    // Failures are ignored: the settings are a convenience, and the old file stays whole.
    auto file = AtomicFile::create(folder / "settings.json");
    if (file && file->write(j.dump(2) + '\n')) {
        (void)file->commit();
    }
}

} // namespace simplicia::ui
