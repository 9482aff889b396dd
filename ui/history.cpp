// The undo/redo History: a step is the project before and after a command (or a drag of them).
#include "ui/history.h"

#include <algorithm>
#include <utility>

namespace simplicia::ui {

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
