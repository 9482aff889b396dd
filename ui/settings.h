#pragma once
// What the editor remembers between runs, in $XDG_CONFIG_HOME/simplicia (or ~/.config/simplicia).
#include <filesystem>
#include <string>
#include <vector>

namespace simplicia::ui {

struct Settings {
    int windowWidth = 1400;
    int windowHeight = 900;
    std::vector<std::string> recentFiles; ///< most recent first, at most kMaxRecent
    static constexpr std::size_t kMaxRecent = 10;

    void addRecent(const std::filesystem::path& path);
};

/// The folder settings live in (not created here).
std::filesystem::path settingsFolder();
/// Reads settings.json; missing or unreadable settings give the defaults.
Settings loadSettings();
/// Writes settings.json (creating the folder); failures are ignored (settings are a convenience).
void saveSettings(const Settings& settings);

} // namespace simplicia::ui
