// An in-app file browser on std::filesystem (Debian has no file-dialog package): open a project or image(s), or
// save as.
#include "ui/editor_state.h"
#include "ui/imgui_util.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <system_error>
#include <vector>

namespace simplicia::ui {

namespace {

struct Entry {
    std::string name;
    bool folder = false;
};

bool interesting(const std::string& name, BrowserMode mode)
{
    std::string l = name;
    for (char& c : l) {
        if (c >= 'A' && c <= 'Z') {
            c = static_cast<char>(c - 'A' + 'a');
        }
    }
    static constexpr const char* kImage[] = {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr", ".bmp", ".webp"};
    if (l.ends_with(".json")) {
        return mode != BrowserMode::AddImage;
    }
    if (mode == BrowserMode::SaveAs) {
        return false;
    }
    return std::any_of(std::begin(kImage), std::end(kImage), [&](const char* ext) { return l.ends_with(ext); });
}

std::vector<Entry> listFolder(const std::filesystem::path& folder, BrowserMode mode, std::string& error)
{
    std::vector<Entry> out;
    std::error_code ec;
    std::filesystem::directory_iterator it(folder, std::filesystem::directory_options::skip_permission_denied, ec);
    if (ec) {
        error = folder.string() + ": " + ec.message();
        return out;
    }
    for (const auto& entry : it) {
        const std::string name = entry.path().filename().string();
        if (name.starts_with(".")) {
            continue;
        }
        std::error_code ec2;
        const bool isFolder = entry.is_directory(ec2);
        if (isFolder || interesting(name, mode)) {
            out.push_back({name, isFolder});
        }
    }
    std::sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) {
        return a.folder != b.folder ? a.folder : a.name < b.name;
    });
    return out;
}

void accept(Editor& e)
{
    FileBrowserState& b = e.browser;
    const std::string name = b.fileName;
    if (name.empty()) {
        b.error = "type or pick a file name";
        return;
    }
    std::filesystem::path path = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : b.folder / name;
    if (b.mode == BrowserMode::SaveAs) {
        if (!path.string().ends_with(".json")) {
            path += ".simplicia.json";
        }
        ImGui::CloseCurrentPopup();
        saveTo(e, path);
        return;
    }
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        b.error = path.string() + ": no such file";
        return;
    }
    if (b.mode == BrowserMode::AddImage) {
        ImGui::CloseCurrentPopup();
        addImageFile(e, path);
        return;
    }
    if (e.doc.dirty()) {
        b.error = "the project has unsaved changes: save it first (Ctrl+S) or undo them";
        return;
    }
    ImGui::CloseCurrentPopup();
    openPath(e, path);
}

} // namespace

void drawFileBrowser(Editor& e)
{
    FileBrowserState& b = e.browser;
    const char* title = b.mode == BrowserMode::SaveAs     ? "Save project as###browser"
                        : b.mode == BrowserMode::AddImage ? "Add an image to the project###browser"
                                                          : "Open project or image###browser";
    if (b.open) {
        ImGui::OpenPopup("###browser");
        b.open = false;
    }
    ImGui::SetNextWindowSize(ImVec2(640.0f, 460.0f), ImGuiCond_Appearing);
    if (!ImGui::BeginPopupModal(title, nullptr)) {
        return;
    }
    if (ImGui::Button("Up")) {
        b.folder = b.folder.parent_path();
    }
    ImGui::SameLine();
    ImGui::TextUnformatted(b.folder.string().c_str());
    std::string error;
    const std::vector<Entry> entries = listFolder(b.folder, b.mode, error);
    const float footer = ImGui::GetFrameHeightWithSpacing() * 2.0f + 8.0f;
    if (ImGui::BeginChild("##entries", ImVec2(0.0f, -footer), true)) {
        for (const Entry& en : entries) {
            const std::string label = en.folder ? en.name + "/" : en.name;
            const bool selected = !en.folder && en.name == b.fileName;
            if (ImGui::Selectable(label.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
                if (en.folder) {
                    b.folder /= en.name;
                    break;
                }
                std::snprintf(b.fileName, sizeof b.fileName, "%s", en.name.c_str());
                if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
                    accept(e);
                }
            }
        }
    }
    ImGui::EndChild();
    ImGui::SetNextItemWidth(-200.0f);
    if (ImGui::IsWindowAppearing()) {
        ImGui::SetKeyboardFocusHere();
    }
    const bool enter = ImGui::InputText("##name", b.fileName, sizeof b.fileName, ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    if (ImGui::Button(b.mode == BrowserMode::SaveAs ? "Save" : "Open", ImVec2(90.0f, 0.0f)) || enter) {
        accept(e);
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(90.0f, 0.0f)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        ImGui::CloseCurrentPopup();
    }
    const std::string& shown = !b.error.empty() ? b.error : error;
    if (!shown.empty()) {
        ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "%s", shown.c_str());
    } else {
        ImGui::TextDisabled(b.mode == BrowserMode::SaveAs ? "Projects are saved next to their images."
                                                          : "A project (.json) or an image (a new project).");
    }
    ImGui::EndPopup();
}

} // namespace simplicia::ui
