// The editor's modal prompts: recovering an autosave, the error popup, and the unsaved-changes question.
#include "ui/editor_internal.h"
#include "ui/recovery.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <string>
#include <utility>

namespace simplicia::ui {

namespace {

/// A key press answering the popup being drawn; not on the frame the popup appears, whose keys were meant for
/// what opened it (an Enter in a dialog's name field must not dismiss the error it raised).
bool promptKey(int key)
{
    return !ImGui::IsWindowAppearing() && ImGui::IsKeyPressed(key, false);
}

/// At start-up: the recovery file of a session that did not end, recovered (Enter, R) or discarded (Esc).
void drawRecoveryPrompt(Editor& e)
{
    if (e.recovery.promptPending) {
        ImGui::OpenPopup("Recover unsaved changes");
        e.recovery.promptPending = false;
    }
    if (ImGui::BeginPopupModal("Recover unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        if (e.doc.path().empty()) {
            const std::size_t features = e.recovery.offer ? e.recovery.offer->features.size() : 0;
            const std::size_t images = e.recovery.offer ? e.recovery.offer->images.size() : 0;
            ImGui::Text("A project that was never saved (%zu image%s, %zu feature%s) was autosaved to\n%s\n"
                        "by a session that did not end.",
                        images, images == 1 ? "" : "s", features, features == 1 ? "" : "s",
                        recoveryPath({}).string().c_str());
            ImGui::Text("Recover it? It opens unsaved (Save as to keep it); undo starts there.");
        } else {
            ImGui::Text("%s has unsaved changes from a session that did not end (autosaved to\n%s).",
                        e.doc.path().filename().string().c_str(), recoveryPath(e.doc.path()).string().c_str());
            ImGui::Text("Recover them? The project opens with them, unsaved; undo starts there.");
        }
        const bool recover = ImGui::Button("Recover (Enter)", ImVec2(150.0f, 0.0f)) || promptKey(GLFW_KEY_ENTER) ||
                             promptKey(GLFW_KEY_R);
        ImGui::SameLine();
        const bool discard = ImGui::Button("Discard (Esc)", ImVec2(150.0f, 0.0f)) || promptKey(GLFW_KEY_ESCAPE);
        if (recover && e.recovery.offer) {
            if (e.doc.path().empty()) {
                // Whatever this start opened (nothing, or images) gives way to the recovered project.
                e.doc = Document(Project{}, {});
                resetEditing(e);
                e.pictures.loadedImageList.clear();
                e.pictures.images.reset();
            }
            e.doc.recover(std::move(*e.recovery.offer)); // saved state stays the file's: the document is dirty
            e.history.clear();
            e.pictures.renderedProject.reset();
            e.status = "recovered unsaved changes";
            testLog(e, "recovered features %zu images %zu%s\n", e.doc.project().features.size(),
                    e.doc.project().images.size(), e.doc.dirty() ? " dirty" : "");
        } else if (discard) {
            removeRecovery(recoveryPath(e.doc.path()));
        }
        if (recover || discard) {
            e.recovery.offer.reset();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
}

/// The error popup, until OK (Enter, Esc).
void drawErrorPopup(Editor& e)
{
    if (e.errorPopupPending) {
        ImGui::OpenPopup("Error");
        e.errorPopupPending = false;
    }
    if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        if (testLogging(e) && e.loggedError != e.error) {
            e.loggedError = e.error;
            std::string oneLine = e.error;
            std::replace(oneLine.begin(), oneLine.end(), '\n', ' ');
            testLog(e, "error shown %s\n", oneLine.c_str());
        }
        ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
        ImGui::TextUnformatted(e.error.c_str());
        ImGui::PopTextWrapPos();
        if (ImGui::Button("OK (Enter)", ImVec2(120.0f, 0.0f)) || promptKey(GLFW_KEY_ENTER) ||
            promptKey(GLFW_KEY_ESCAPE)) {
            e.error.clear();
            ImGui::CloseCurrentPopup();
            if (testLogging(e)) {
                e.loggedError.clear();
                testLog(e, "error dismissed\n");
            }
        }
        ImGui::EndPopup();
    }
}

/// Before quitting or opening over unsaved changes: Save (Enter, S), Discard (D), Cancel (Esc).
void drawUnsavedPrompt(Editor& e)
{
    if (e.closePrompt) {
        ImGui::OpenPopup("Unsaved changes");
        e.closePrompt = false;
    }
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        const std::string name = e.doc.path().empty() ? "the new project" : e.doc.path().filename().string();
        const bool opening = e.afterPrompt == AfterPrompt::Open && !e.pendingOpen.empty();
        if (opening) {
            ImGui::Text("Save the changes to %s before opening %s?", name.c_str(),
                        e.pendingOpen.front().filename().string().c_str());
        } else {
            ImGui::Text("Save the changes to %s before closing?", name.c_str());
        }
        if (ImGui::IsWindowAppearing()) {
            testLog(e, "prompt unsaved %s\n", opening ? "open" : "quit");
        }
        const auto goOn = [&] { // what the prompt was asked for
            const AfterPrompt after = std::exchange(e.afterPrompt, AfterPrompt::None);
            if (after == AfterPrompt::Open) {
                openFiles(e, std::exchange(e.pendingOpen, {}));
            } else {
                e.quit = true;
            }
        };
        if (ImGui::Button("Save (Enter)", ImVec2(130.0f, 0.0f)) || promptKey(GLFW_KEY_ENTER) || promptKey(GLFW_KEY_S)) {
            ImGui::CloseCurrentPopup();
            if (e.doc.path().empty()) {
                saveAs(e); // the action goes on once the project is saved (trySave)
            } else {
                saveTo(e, e.doc.path());
            }
        }
        ImGui::SameLine();
        if (ImGui::Button("Discard (D)", ImVec2(130.0f, 0.0f)) || promptKey(GLFW_KEY_D)) {
            ImGui::CloseCurrentPopup();
            removeRecovery(recoveryPath(e.doc.path()));
            goOn();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel (Esc)", ImVec2(130.0f, 0.0f)) || promptKey(GLFW_KEY_ESCAPE)) {
            ImGui::CloseCurrentPopup();
            e.afterPrompt = AfterPrompt::None;
            e.pendingOpen.clear();
        }
        ImGui::EndPopup();
    }
}

} // namespace

void drawPrompts(Editor& e)
{
    drawRecoveryPrompt(e);
    drawErrorPopup(e);
    drawUnsavedPrompt(e);
}

} // namespace simplicia::ui
