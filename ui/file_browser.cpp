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
    std::sort(out.begin(), out.end(),
              [](const Entry& a, const Entry& b) { return a.folder != b.folder ? a.folder : a.name < b.name; });
    return out;
}

/// The browser's Open / Save: done, and the browser closed; or the reason, shown in the browser, which stays open
/// so that another name can be tried.
void accept(Editor& e)
{
    FileBrowserState& b = e.browser;
    const std::string name = b.fileName;
    if (name.empty()) {
        b.error = "type or pick a file name";
        return;
    }
    std::filesystem::path path =
        (std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : b.folder / name).lexically_normal();
    std::error_code ec;
    if (b.mode == BrowserMode::SaveAs) {
        if (!path.string().ends_with(".json")) {
            path += ".simplicia.json";
        }
        if (std::filesystem::exists(path, ec) && path != e.doc.path() && path != b.confirmReplace) {
            b.confirmReplace = path;
            b.error = path.filename().string() + " exists: Save again to replace it";
            return;
        }
        if (auto ok = trySave(e, path); !ok) {
            std::fprintf(stderr, "simplicia: %s\n", ok.error().message.c_str());
            b.error = ok.error().message;
            return;
        }
        ImGui::CloseCurrentPopup();
        return;
    }
    if (!std::filesystem::is_regular_file(path, ec)) {
        b.error = path.string() + ": no such file";
        return;
    }
    if (b.mode == BrowserMode::AddImage) {
        if (auto ok = tryAddImageFile(e, path); !ok) {
            std::fprintf(stderr, "simplicia: %s\n", ok.error().message.c_str());
            b.error = ok.error().message;
            return;
        }
        ImGui::CloseCurrentPopup();
        return;
    }
    if (e.doc.dirty()) {
        ImGui::CloseCurrentPopup();
        requestOpen(e, {path}); // asks Save / Discard / Cancel first
        return;
    }
    if (auto ok = tryOpen(e, path); !ok) {
        std::fprintf(stderr, "simplicia: %s\n", ok.error().message.c_str());
        b.error = ok.error().message;
        return;
    }
    ImGui::CloseCurrentPopup();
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
    const bool shown = ImGui::BeginPopupModal(title, nullptr);
    if (shown != b.shown) {
        testLog(e, "browser %s\n", shown ? "opened" : "closed");
    }
    b.shown = shown;
    if (!shown) {
        return;
    }
    if (ImGui::Button("Up")) {
        b.folder = b.folder.parent_path();
        b.focusName = true;
    }
    logWidget(e, "browser-up");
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
                    b.focusName = true;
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
    // The keyboard is in the name field when the browser opens and after a change of folder, its text selected so
    // that typing replaces it.
    if (ImGui::IsWindowAppearing() || b.focusName) {
        ImGui::SetKeyboardFocusHere();
        b.focusName = false;
        b.selectName = true;
    }
    const ImGuiInputTextFlags flags =
        ImGuiInputTextFlags_EnterReturnsTrue | (b.selectName ? ImGuiInputTextFlags_AutoSelectAll : 0);
    const bool enter = ImGui::InputText("##name", b.fileName, sizeof b.fileName, flags);
    if (ImGui::IsItemActive()) {
        b.selectName = false;
    }
    if (ImGui::IsItemEdited()) {
        b.error.clear();
        b.confirmReplace.clear();
    }
    ImGui::SameLine();
    if (ImGui::Button(b.mode == BrowserMode::SaveAs ? "Save" : "Open", ImVec2(90.0f, 0.0f)) || enter) {
        accept(e);
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(90.0f, 0.0f)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        ImGui::CloseCurrentPopup();
        e.afterPrompt = AfterPrompt::None; // a Save as asked for by the unsaved-changes prompt: nothing goes on
        e.pendingOpen.clear();
    }
    const std::string& message = !b.error.empty() ? b.error : error;
    if (!message.empty()) {
        ImGui::PushTextWrapPos(ImGui::GetContentRegionMax().x);
        ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "%s", message.c_str());
        ImGui::PopTextWrapPos();
    } else {
        ImGui::TextDisabled(b.mode == BrowserMode::SaveAs
                                ? "Image paths are written relative to the folder the project is saved in."
                                : "A project (.json) or an image (a new project).");
    }
    if (testLogging(e) && message != b.loggedError) {
        b.loggedError = message;
        testLog(e, "browser error %s\n", message.c_str());
    }
    ImGui::EndPopup();
}

} // namespace simplicia::ui
