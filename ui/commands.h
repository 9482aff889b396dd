#pragma once
// The editor's command layer (STYLE.md: panels change the model only through commands). No GL, no ImGui: it links
// simplicia_core only, so its tests need no display.
//
// A command is a value that knows how to turn one Project into the next. History::execute applies it to a copy,
// checks that the result is a loadable project (the loader's own validation, by a save/parse round trip), and keeps
// the project from before and after as the undo step. A Project holds no pixels (images are paths), so a step costs
// a few kilobytes; this makes undo exact by construction: undo restores the very previous Project (operator==) and
// redo the very next.
//
// Coordinates: source vertices are in their image's pixels, target vertices on the canvas (ARCHITECTURE.md §1).
#include "core/expected.h"
#include "core/project.h"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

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

    /// Replaces the project (History uses this; panels go through commands).
    void setProject(Project project) { m_project = std::move(project); }

private:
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
    /// True when apply() itself guarantees a loadable result, so History skips the save/parse round trip (which
    /// costs about 2 ms for 50 features: too much for every mouse move of a drag).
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

/// Adds a feature (at `index`, or at the end). An empty or taken id is made unique from the kind's name.
class AddFeature : public Command {
public:
    explicit AddFeature(Feature feature, std::optional<std::size_t> index = std::nullopt);
    std::string name() const override { return "Add feature"; }
    Expected<void> apply(Project& project) const override;
    /// The id the feature gets in `project` (before apply).
    std::string resolvedId(const Project& project) const;

private:
    Feature m_feature;
    std::optional<std::size_t> m_index;
};

class DeleteFeatures : public Command {
public:
    explicit DeleteFeatures(std::vector<std::string> ids);
    std::string name() const override { return "Delete"; }
    Expected<void> apply(Project& project) const override;

private:
    std::vector<std::string> m_ids;
};

/// Adds an image to the project (a morph's next face). A taken id gets a suffix ("hopper-2"); an empty one is
/// "a", "b", ... whichever is free.
class AddImage : public Command {
public:
    explicit AddImage(ProjectImage image);
    std::string name() const override { return "Add image"; }
    Expected<void> apply(Project& project) const override;
    /// The id the image gets in `project` (before apply).
    std::string resolvedId(const Project& project) const;

private:
    ProjectImage m_image;
};

/// Which vertex of which feature: its source on an image, or its target.
enum class Role { Source, Target };

struct VertexRef {
    std::string featureId;
    Role role = Role::Target;
    std::string imageId; ///< for Role::Source
    int vertex = 0;

    bool operator==(const VertexRef&) const = default;
};

struct VertexMove {
    VertexRef ref;
    Vec2 position{0.0}; ///< new absolute position: image pixels (source) or canvas pixels (target)
};

/// Moves vertices to absolute positions. A target is edited in its key at time `t` (within 1e-9 s); if there is
/// none (an anchor, or a track without a key at t), a key at t is made from the evaluated target, so that only the
/// moved vertices change. A `from` key that is moved becomes a `points` key.
///
/// With `autoKey` false, a target move at a time without a key edits the key in effect at t instead (the last key at
/// or before t, else the first), so the track keeps its keys; an anchor still gets its first key, at t.
class MoveVertices : public DragCommand {
public:
    MoveVertices(std::vector<VertexMove> moves, double t = 0.0, std::uint64_t dragId = 0, bool autoKey = true);
    std::string name() const override { return "Move vertices"; }
    Expected<void> apply(Project& project) const override;
    /// Checks what a move can break: finite coordinates and non-degenerate sources (targets may be degenerate).
    bool validatesItself() const override { return true; }

private:
    std::vector<VertexMove> m_moves;
    double m_t;
    bool m_autoKey;
};

/// A feature's source on one image: added (a morph places the same feature on each image), replaced, or removed
/// (nullopt; a feature keeps at least one source).
class SetSource : public Command {
public:
    SetSource(std::string featureId, std::string imageId, std::optional<std::vector<Vec2>> vertices);
    std::string name() const override { return m_vertices ? "Place source" : "Remove source"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_featureId;
    std::string m_imageId;
    std::optional<std::vector<Vec2>> m_vertices;
};

/// A feature's own kernel (nullopt: use the project default).
class SetFeatureWeight : public DragCommand {
public:
    SetFeatureWeight(std::string featureId, std::optional<WeightKernel> weight, std::uint64_t dragId = 0);
    std::string name() const override { return "Set kernel"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_featureId;
    std::optional<WeightKernel> m_weight;
};

/// Project-wide kernel, mapping, grid spacing and border.
class SetDefaults : public DragCommand {
public:
    explicit SetDefaults(Defaults defaults, std::uint64_t dragId = 0);
    std::string name() const override { return "Set project defaults"; }
    Expected<void> apply(Project& project) const override;

private:
    Defaults m_defaults;
};

class Rename : public Command {
public:
    Rename(std::string featureId, std::string newId);
    std::string name() const override { return "Rename"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_featureId;
    std::string m_newId;
};

/// Puts features in a group (empty: no group).
class SetGroup : public Command {
public:
    SetGroup(std::vector<std::string> ids, std::string group);
    std::string name() const override { return "Set group"; }
    Expected<void> apply(Project& project) const override;

private:
    std::vector<std::string> m_ids;
    std::string m_group;
};

/// Copies features, each inserted after the last original, moved by `offset` (canvas pixels, applied to sources
/// through each image's placement and to every target key with points), with ids "ID-copy", "ID-copy-2", ...;
/// copies drop their landmark ids (they no longer sit on those landmarks).
class Duplicate : public Command {
public:
    explicit Duplicate(std::vector<std::string> ids, Vec2 offset = Vec2(0.0));
    std::string name() const override { return "Duplicate"; }
    Expected<void> apply(Project& project) const override;

private:
    std::vector<std::string> m_ids;
    Vec2 m_offset;
};

/// Mirrors features across the vertical canvas line x = axisX: sources (through each image's placement) and every
/// target key with points. Copy mode adds mirrored copies (ids "ID-mirror"; "left-..." <-> "right-..." swap), which
/// is how one brow becomes a pair; in-place mode mirrors the features themselves. Vertex order is kept, so a
/// triangle's orientation flips with the picture. Mirrored features drop their landmark ids.
class Mirror : public Command {
public:
    Mirror(std::vector<std::string> ids, double axisX, bool copy = true);
    std::string name() const override { return m_copy ? "Mirror copy" : "Mirror"; }
    Expected<void> apply(Project& project) const override;

private:
    std::vector<std::string> m_ids;
    double m_axisX;
    bool m_copy;
};

// --- Timeline: keys of the tracks, fps, duration -------------------------------------------------------------------
//
// A track is named by a feature id (its target track) or by kBlendTrack (the project's blend track; feature ids are
// never empty). A key is named by its time: the key of the track within kKeyTimeTolerance of t.

inline const std::string kBlendTrack;
inline constexpr double kKeyTimeTolerance = 1e-9; // s

/// The key times of a track, in order (empty for an anchor, an unknown feature, or a project without blend keys).
std::vector<double> keyTimes(const Project& project, const std::string& track);
/// Index of the track's key at t (within kKeyTimeTolerance), or -1.
int keyIndex(const Project& project, const std::string& track, double t);
/// The time the key at `from` can take nearest to `to` while the keys stay strictly ordered: at least one frame
/// (1 / fps) from each neighbour, and at least 0. Returns `from` when the key has no room to move.
double clampKeyTime(const Project& project, const std::string& track, double from, double to);

/// Adds a key at t to a track: a target key holding the feature's evaluated target at t (so the picture does not
/// change), or a blend key holding the blend weights at t. Fails if the track already has a key at t.
class AddKey : public Command {
public:
    AddKey(std::string track, double t);
    std::string name() const override { return "Add key"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_track;
    double m_t;
};

/// A copied key (Edit > Copy key): what a key holds, without its time. A target key's geometry (`points` or
/// `from`), interpolation and motion; or a blend key's weights and interpolation.
struct KeyClip {
    bool blend = false;
    std::string track;    ///< where it was copied from
    GeometryKey geometry; ///< !blend
    BlendKey weights;     ///< blend
};
/// The key of `track` at t as a clip; nullopt when there is none.
std::optional<KeyClip> copyKey(const Project& project, const std::string& track, double t);

/// Pastes a clip as the key at t of `track` (a key already there is replaced). A target key pastes onto a feature
/// of the same vertex count (and, for `from` geometry, with a source on that image); a blend key onto the blend
/// track. Keys stay ordered by time.
class PasteKey : public DragCommand {
public:
    /// A paste onto several tracks passes one drag id to each, making them one undo step.
    PasteKey(std::string track, double t, KeyClip clip, std::uint64_t dragId = 0);
    std::string name() const override { return "Paste key"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_track;
    double m_t;
    KeyClip m_clip;
};

/// Deletes the key at t. Deleting a feature's last key makes it an anchor.
class DeleteKey : public Command {
public:
    DeleteKey(std::string track, double t);
    std::string name() const override { return "Delete key"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_track;
    double m_t;
};

/// Moves the key at `from` to `to`. Fails unless the keys stay strictly ordered and t >= 0 (clampKeyTime gives a
/// time that does). A drag sends one command per mouse move, each from where the last one left the key, with one
/// drag id: one undo step.
class MoveKey : public DragCommand {
public:
    MoveKey(std::string track, double from, double to, std::uint64_t dragId = 0);
    std::string name() const override { return "Move key"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_track;
    double m_from;
    double m_to;
};

/// The interpolation of the segment arriving at the key at t (target or blend key).
class SetKeyInterp : public Command {
public:
    SetKeyInterp(std::string track, double t, Interp interp);
    std::string name() const override { return "Set interpolation"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_track;
    double m_t;
    Interp m_interp;
};

/// The motion (vertex, or rigid with `spin` extra turns) of the segment arriving at a target key. Rigid motion needs
/// a line or a triangle.
class SetKeyMotion : public Command {
public:
    SetKeyMotion(std::string featureId, double t, Motion motion, int spin = 0);
    std::string name() const override { return "Set motion"; }
    Expected<void> apply(Project& project) const override;

private:
    std::string m_featureId;
    double m_t;
    Motion m_motion;
    int m_spin;
};

/// The weights of the blend key at t (image id -> weight in [0, 1e9], not all 0).
class SetBlendWeights : public DragCommand {
public:
    SetBlendWeights(double t, std::vector<std::pair<std::string, double>> weights, std::uint64_t dragId = 0);
    std::string name() const override { return "Set blend weights"; }
    Expected<void> apply(Project& project) const override;

private:
    double m_t;
    std::vector<std::pair<std::string, double>> m_weights;
};

class SetFps : public DragCommand {
public:
    explicit SetFps(double fps, std::uint64_t dragId = 0);
    std::string name() const override { return "Set fps"; }
    Expected<void> apply(Project& project) const override;

private:
    double m_fps;
};

class SetDuration : public DragCommand {
public:
    explicit SetDuration(double duration, std::uint64_t dragId = 0);
    std::string name() const override { return "Set duration"; }
    Expected<void> apply(Project& project) const override;

private:
    double m_duration;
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
