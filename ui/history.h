#pragma once
// Commands and their undo/redo History. A command is a value that knows how to turn one Project into the next.
// History::execute applies it to a copy, checks that the result is a loadable project (the loader's own validation,
// by a save/parse round trip), and keeps the project from before and after as the undo step. A Project holds no
// pixels (images are paths), so a step costs a few kilobytes; this makes undo exact by construction: undo restores
// the very previous Project (operator==) and redo the very next.
#include "ui/document.h"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace simplicia::ui {

/// One model change. apply() turns `project` into the next state or says why it cannot (leaving it unspecified:
/// History applies to a copy).
class Command {
public:
    virtual ~Command() = default;
    /// Shown in the Edit menu: "Undo Move vertices".
    virtual std::string name() const = 0;
    virtual Expected<void> apply(Project& project) const = 0;
    /// Non-zero: consecutive commands with the same drag id merge into one undo step.
    virtual std::uint64_t dragId() const { return 0; }
    /// True when apply() itself guarantees a loadable result, so History skips the save/parse round trip (too
    /// slow to run on every mouse move of a drag: ui/README.md gives the figures).
    virtual bool validatesItself() const { return false; }
};

/// A command that can be one step of a drag (a handle, a numeric field, a slider): it carries the drag id that
/// merges consecutive commands of one drag into one undo step (0: a step of its own).
class DragCommand : public Command {
public:
    std::uint64_t dragId() const final { return m_dragId; }

protected:
    explicit DragCommand(std::uint64_t dragId)
        : m_dragId(dragId)
    {}

private:
    std::uint64_t m_dragId;
};

/// Undo/redo of commands, as pairs of whole projects (see the top of this file).
class History {
public:
    explicit History(std::size_t limit = 1000);

    /// Applies the command to the document's project. On success pushes an undo step (or, for the same non-zero
    /// drag id as the last step and no endDrag() since, extends that step) and clears the redo list. On failure the
    /// document is unchanged and the error says why.
    Expected<void> execute(Document& document, const Command& command);
    /// Ends the current drag: the next command starts a new undo step even with the same drag id.
    void endDrag() { m_open = false; }

    bool canUndo() const { return !m_undo.empty(); }
    bool canRedo() const { return !m_redo.empty(); }
    bool undo(Document& document);
    bool redo(Document& document);
    std::string undoName() const;
    std::string redoName() const;
    std::size_t undoCount() const { return m_undo.size(); }
    std::size_t redoCount() const { return m_redo.size(); }
    void clear();

    /// A fresh drag id (never 0).
    std::uint64_t newDragId() { return ++m_lastDragId; }

private:
    struct Step {
        std::string name;
        std::uint64_t dragId = 0;
        Project before;
        Project after;
    };

    std::deque<Step> m_undo;
    std::vector<Step> m_redo;
    std::size_t m_limit;
    bool m_open = false;
    std::uint64_t m_lastDragId = 0;
};

} // namespace simplicia::ui
