// The document (a project, its file and its saved state), the loader's validation, image paths and ids, and the
// undo/redo History. The commands themselves are in feature_commands.cpp and timeline_commands.cpp.
#include "ui/commands.h"

#include "core/project_io.h"

#include <algorithm>
#include <string_view>
#include <utility>

namespace simplicia::ui {

namespace {

constexpr std::string_view kValidationName = "project";

} // namespace

Document::Document(Project project, std::filesystem::path path)
    : m_project(std::move(project))
    , m_saved(m_project)
    , m_path(std::move(path))
{}

Expected<void> validateProject(const Project& project)
{
    auto parsed = parseProject(serializeProject(project), std::string(kValidationName));
    if (!parsed) {
        std::string message = parsed.error().message;
        const std::string prefix = std::string(kValidationName) + ": ";
        if (message.starts_with(prefix)) {
            message.erase(0, prefix.size());
        }
        return fail(std::move(message));
    }
    return {};
}

int featureIndex(const Project& project, const std::string& id)
{
    for (std::size_t i = 0; i < project.features.size(); ++i) {
        if (project.features[i].id == id) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

Project withImagePathsFor(const Project& project, const std::filesystem::path& folder, int* rewritten)
{
    Project out = project;
    std::error_code ec;
    const std::filesystem::path to = std::filesystem::absolute(folder, ec).lexically_normal();
    int count = 0;
    for (ProjectImage& img : out.images) {
        const std::filesystem::path path(img.path);
        if (path.is_absolute()) {
            continue;
        }
        const std::filesystem::path abs =
            std::filesystem::absolute(project.resolvedImagePath(img), ec).lexically_normal();
        const std::filesystem::path rel = abs.lexically_relative(to);
        const std::string next = rel.empty() ? abs.string() : rel.string();
        if (next != img.path) {
            img.path = next;
            ++count;
        }
    }
    out.baseDir = to;
    if (rewritten != nullptr) {
        *rewritten = count;
    }
    return out;
}

std::string imageIdForFile(const std::filesystem::path& file)
{
    std::string id = file.stem().string();
    for (char& c : id) {
        const bool keep =
            (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
        if (!keep) {
            c = '_';
        }
    }
    return id.empty() ? std::string("image") : id;
}

Feature* findFeature(Project& project, const std::string& id)
{
    const int i = featureIndex(project, id);
    return i < 0 ? nullptr : &project.features[static_cast<std::size_t>(i)];
}

// --- History ---

History::History(std::size_t limit)
    : m_limit(std::max<std::size_t>(limit, 1))
{}

Expected<void> History::execute(Document& document, const Command& command)
{
    Project next = document.project();
    if (auto ok = command.apply(next); !ok) {
        return ok;
    }
    if (!command.validatesItself()) {
        if (auto ok = validateProject(next); !ok) {
            return ok;
        }
    }
    const std::uint64_t drag = command.dragId();
    const bool merge = m_open && drag != 0 && !m_undo.empty() && m_undo.back().dragId == drag;
    if (!merge && next == document.project()) {
        return {}; // no change: no step, and the redo list stays
    }
    if (merge) {
        m_undo.back().after = next;
        if (m_undo.back().after == m_undo.back().before) {
            m_undo.pop_back(); // dragged back to where it started: nothing to undo
            m_open = false;
        }
    } else {
        m_undo.push_back(Step{command.name(), drag, document.project(), next});
        while (m_undo.size() > m_limit) {
            m_undo.pop_front();
        }
        m_open = drag != 0;
    }
    m_redo.clear();
    document.setProject(std::move(next));
    return {};
}

bool History::undo(Document& document)
{
    m_open = false;
    if (m_undo.empty()) {
        return false;
    }
    Step step = std::move(m_undo.back());
    m_undo.pop_back();
    document.setProject(step.before);
    m_redo.push_back(std::move(step));
    return true;
}

bool History::redo(Document& document)
{
    m_open = false;
    if (m_redo.empty()) {
        return false;
    }
    Step step = std::move(m_redo.back());
    m_redo.pop_back();
    document.setProject(step.after);
    m_undo.push_back(std::move(step));
    return true;
}

std::string History::undoName() const
{
    return m_undo.empty() ? std::string() : m_undo.back().name;
}

std::string History::redoName() const
{
    return m_redo.empty() ? std::string() : m_redo.back().name;
}

void History::clear()
{
    m_undo.clear();
    m_redo.clear();
    m_open = false;
}

} // namespace simplicia::ui
