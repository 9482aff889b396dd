// The document (a project, its file and its saved state), the loader's validation, image paths and ids.
#include "ui/document.h"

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

void Document::markSavedAs(Project written, std::filesystem::path path)
{
    m_project = std::move(written);
    m_saved = m_project;
    m_path = std::move(path);
}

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

} // namespace simplicia::ui
