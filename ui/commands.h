#pragma once
// The editor's commands (STYLE.md: panels change the model only through commands): the feature commands
// (feature_commands.cpp) and the timeline commands (timeline_commands.cpp), run through History (history.h) on the
// Document (document.h). No GL, no ImGui: it links simplicia_core only, so its tests need no display.
//
// Coordinates: source vertices are in their image's pixels, target vertices on the canvas (ARCHITECTURE.md §1).
#include "core/expected.h"
#include "core/project.h"
#include "ui/document.h"
#include "ui/history.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace simplicia::ui {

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

/// A correction of a tracked source at a frame eases out over this many frames on either side (the frames at this
/// distance and beyond keep their keys).
inline constexpr int kCorrectionFrames = 6;

/// The share of a correction that a key `frames` away from the corrected one takes: a raised cosine,
/// (1 + cos(pi d / kCorrectionFrames)) / 2 for |d| < kCorrectionFrames, else 0; 1 at the corrected key, 0.5 at 3
/// frames, 0 from 6 frames.
double correctionWeight(double frames);

/// Moves vertices to absolute positions. A target is edited in its key at time `t` (within 1e-9 s); if there is
/// none (an anchor, or a track without a key at t), a key at t is made from the evaluated target, so that only the
/// moved vertices change. A `from` key that is moved becomes a `points` key.
///
/// With `autoKey` false, a target move at a time without a key edits the key in effect at t instead (the last key at
/// or before t, else the first), so the track keeps its keys; an anchor still gets its first key, at t.
///
/// A source keyed over time (tracked footage) is corrected at `t`: its key at t (one is made from the source at t
/// when there is none) goes to the position, and the keys around it move by correctionWeight(frames away) of that
/// displacement, frames counted at the footage's rate, so the correction eases out over the neighbouring frames. A
/// tracked landmark is corrected the same way wherever it is: the vertices of the other features on that image at
/// the same landmark id, and the image's landmark keys (and `landmarks`, the first key's).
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
// A track is a TrackRef: a feature's target track or the project's blend track. A key is named by its time: the key
// of the track within kKeyTimeTolerance of t.

/// A timeline track: the target track of a feature, named by its id, or the project's blend track.
class TrackRef {
public:
    /// The feature's target track. Implicit: a feature id names its track.
    TrackRef(std::string featureId) // NOLINT(google-explicit-constructor)
        : m_featureId(std::move(featureId))
    {}
    TrackRef(const char* featureId) // NOLINT(google-explicit-constructor)
        : m_featureId(featureId)
    {}
    static TrackRef blend()
    {
        TrackRef track{std::string()};
        track.m_blend = true;
        return track;
    }

    bool isBlend() const { return m_blend; }
    /// The feature whose target track this is; empty for the blend track.
    const std::string& featureId() const { return m_featureId; }
    /// For messages: "the blend track", "feature \"nose\"".
    std::string describe() const;

    bool operator==(const TrackRef&) const = default;

private:
    std::string m_featureId;
    bool m_blend = false;
};

inline const TrackRef kBlendTrack = TrackRef::blend();
inline constexpr double kKeyTimeTolerance = 1e-9; // s

/// The key times of a track, in order (empty for an anchor, an unknown feature, or a project without blend keys).
std::vector<double> keyTimes(const Project& project, const TrackRef& track);
/// Index of the track's key at t (within kKeyTimeTolerance), or -1.
int keyIndex(const Project& project, const TrackRef& track, double t);
/// The time the key at `from` can take nearest to `to` while the keys stay strictly ordered: at least one frame
/// (1 / fps) from each neighbour, and at least 0. Returns `from` when the key has no room to move.
double clampKeyTime(const Project& project, const TrackRef& track, double from, double to);

/// Adds a key at t to a track: a target key holding the feature's evaluated target at t (so the picture does not
/// change), or a blend key holding the blend weights at t. Fails if the track already has a key at t.
class AddKey : public Command {
public:
    AddKey(TrackRef track, double t);
    std::string name() const override { return "Add key"; }
    Expected<void> apply(Project& project) const override;

private:
    TrackRef m_track;
    double m_t;
};

/// A copied key (Edit > Copy key): what a key holds, without its time. A target key's geometry (`points` or
/// `from`), interpolation and motion; or a blend key's weights and interpolation.
struct KeyClip {
    bool blend = false;
    TrackRef track = kBlendTrack; ///< where it was copied from
    GeometryKey geometry;         ///< !blend
    BlendKey weights;             ///< blend
};
/// The key of `track` at t as a clip; nullopt when there is none.
std::optional<KeyClip> copyKey(const Project& project, const TrackRef& track, double t);

/// Pastes a clip as the key at t of `track` (a key already there is replaced). A target key pastes onto a feature
/// of the same vertex count (and, for `from` geometry, with a source on that image); a blend key onto the blend
/// track. Keys stay ordered by time.
class PasteKey : public DragCommand {
public:
    /// A paste onto several tracks passes one drag id to each, making them one undo step.
    PasteKey(TrackRef track, double t, KeyClip clip, std::uint64_t dragId = 0);
    std::string name() const override { return "Paste key"; }
    Expected<void> apply(Project& project) const override;

private:
    TrackRef m_track;
    double m_t;
    KeyClip m_clip;
};

/// Deletes the key at t. Deleting a feature's last key makes it an anchor.
class DeleteKey : public Command {
public:
    DeleteKey(TrackRef track, double t);
    std::string name() const override { return "Delete key"; }
    Expected<void> apply(Project& project) const override;

private:
    TrackRef m_track;
    double m_t;
};

/// Moves the key at `from` to `to`. Fails unless the keys stay strictly ordered and t >= 0 (clampKeyTime gives a
/// time that does). A drag sends one command per mouse move, each from where the last one left the key, with one
/// drag id: one undo step.
class MoveKey : public DragCommand {
public:
    MoveKey(TrackRef track, double from, double to, std::uint64_t dragId = 0);
    std::string name() const override { return "Move key"; }
    Expected<void> apply(Project& project) const override;

private:
    TrackRef m_track;
    double m_from;
    double m_to;
};

/// The interpolation of the segment arriving at the key at t (target or blend key).
class SetKeyInterp : public Command {
public:
    SetKeyInterp(TrackRef track, double t, Interp interp);
    std::string name() const override { return "Set interpolation"; }
    Expected<void> apply(Project& project) const override;

private:
    TrackRef m_track;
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

} // namespace simplicia::ui
