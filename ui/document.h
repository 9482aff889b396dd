#pragma once
// The document the editor edits: a project, the file it came from and the state it was last saved in, with the
// loader's validation and the lookups the commands share. It changes only through History (history.h), apart from
// being saved and recovered.
#include "core/expected.h"
#include "core/project.h"

#include <filesystem>
#include <string>
#include <utility>

namespace simplicia::ui {

/// The project being edited, the file it came from (empty: never saved) and the state it was last saved in.
class Document {
public:
    Document() = default;
    Document(Project project, std::filesystem::path path);

    const Project& project() const { return m_project; }
    const std::filesystem::path& path() const { return m_path; }
    void setPath(std::filesystem::path path) { m_path = std::move(path); }
    /// True when the project differs from what was last loaded or saved.
    bool dirty() const { return m_project != m_saved; }
    /// The current project is what the file now holds.
    void markSaved() { m_saved = m_project; }

    /// The project was written to `path` as `written` (withImagePathsFor the file's folder): the document holds
    /// that and is clean.
    void markSavedAs(Project written, std::filesystem::path path);
    /// A recovered project in place of the loaded one; the saved state stays the file's, so the document is dirty.
    void recover(Project recovered) { m_project = std::move(recovered); }

private:
    friend class History; // the one way a command's result reaches the document
    void setProject(Project project) { m_project = std::move(project); }

    Project m_project;
    Project m_saved;
    std::filesystem::path m_path;
};

/// Empty when the project would load; otherwise the loader's message ("JSON.PATH: what is wrong").
Expected<void> validateProject(const Project& project);

/// The project as a file in `folder` would hold it: each relative image path rewritten relative to `folder` (or
/// made absolute where no relative path leads there), absolute paths kept, baseDir = `folder`. `rewritten`, when
/// given, counts the paths that changed.
Project withImagePathsFor(const Project& project, const std::filesystem::path& folder, int* rewritten = nullptr);

/// An image id for a file: its name without extension, letters, digits, '-' and '_' kept, other characters as '_'
/// ("grace hopper.jpg" -> "grace_hopper"); "image" when nothing is left. Not made unique.
std::string imageIdForFile(const std::filesystem::path& file);

/// Index of the feature with this id, or -1.
int featureIndex(const Project& project, const std::string& id);
/// The feature with this id, or nullptr.
Feature* findFeature(Project& project, const std::string& id);

} // namespace simplicia::ui
