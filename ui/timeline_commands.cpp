// The timeline commands: add, paste, delete and move keys, their interpolation, motion and blend weights, and the
// clip's fps and duration.
#include "ui/commands.h"

#include "core/frame.h"
#include "core/track.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace simplicia::ui {

namespace {

/// The times of the track's keys, or an error naming the unknown track.
Expected<std::vector<double>> trackTimes(const Project& project, const TrackRef& track)
{
    std::vector<double> out;
    if (track.isBlend()) {
        for (const BlendKey& k : project.blend) {
            out.push_back(k.t);
        }
        return out;
    }
    const int i = featureIndex(project, track.featureId());
    if (i < 0) {
        return fail("no feature \"" + track.featureId() + "\"");
    }
    for (const GeometryKey& k : project.features[static_cast<std::size_t>(i)].target) {
        out.push_back(k.t);
    }
    return out;
}

std::string timeText(double t)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g s", t);
    return buf;
}

Expected<std::size_t> findKey(const Project& project, const TrackRef& track, double t)
{
    auto times = trackTimes(project, track);
    if (!times) {
        return fail(times.error().message);
    }
    for (std::size_t i = 0; i < times->size(); ++i) {
        if (std::abs((*times)[i] - t) <= kKeyTimeTolerance) {
            return i;
        }
    }
    return fail(track.describe() + " has no key at " + timeText(t));
}

bool validTime(double t)
{
    return std::isfinite(t) && t >= 0.0;
}

} // namespace

std::string TrackRef::describe() const
{
    return m_blend ? std::string("the blend track") : "feature \"" + m_featureId + "\"";
}

std::vector<double> keyTimes(const Project& project, const TrackRef& track)
{
    auto times = trackTimes(project, track);
    return times ? *times : std::vector<double>{};
}

int keyIndex(const Project& project, const TrackRef& track, double t)
{
    auto i = findKey(project, track, t);
    return i ? static_cast<int>(*i) : -1;
}

double clampKeyTime(const Project& project, const TrackRef& track, double from, double to)
{
    const std::vector<double> times = keyTimes(project, track);
    const int i = keyIndex(project, track, from);
    if (i < 0 || !std::isfinite(to)) {
        return from;
    }
    const double gap = project.fps > 0.0 ? 1.0 / project.fps : 1e-3;
    const auto k = static_cast<std::size_t>(i);
    double lo = 0.0;
    double hi = std::numeric_limits<double>::infinity();
    if (k > 0) {
        lo = times[k - 1] + gap;
    }
    if (k + 1 < times.size()) {
        hi = times[k + 1] - gap;
    }
    if (lo > hi) {
        return from;
    }
    return std::clamp(to, lo, hi);
}

AddKey::AddKey(TrackRef track, double t)
    : m_track(std::move(track))
    , m_t(t)
{}

Expected<void> AddKey::apply(Project& project) const
{
    if (!validTime(m_t)) {
        return fail("a key's time must be finite and at least 0");
    }
    auto times = trackTimes(project, m_track);
    if (!times) {
        return fail(times.error().message);
    }
    if (keyIndex(project, m_track, m_t) >= 0) {
        return fail(m_track.describe() + " already has a key at " + timeText(m_t));
    }
    const auto at = static_cast<std::ptrdiff_t>(std::upper_bound(times->begin(), times->end(), m_t) - times->begin());
    if (m_track.isBlend()) {
        if (project.images.empty()) {
            return fail("a blend key needs an image");
        }
        const std::vector<double> w = blendWeights(project, m_t);
        BlendKey key;
        key.t = m_t;
        for (std::size_t i = 0; i < project.images.size(); ++i) {
            key.weights.emplace_back(project.images[i].id, i < w.size() ? w[i] : 0.0);
        }
        project.blend.insert(project.blend.begin() + at, std::move(key));
        return {};
    }
    Feature* f = findFeature(project, m_track.featureId());
    GeometryKey key;
    key.t = m_t;
    key.points = evaluateTarget(project, *f, m_t);
    f->target.insert(f->target.begin() + at, std::move(key));
    return {};
}

std::optional<KeyClip> copyKey(const Project& project, const TrackRef& track, double t)
{
    auto at = findKey(project, track, t);
    if (!at) {
        return std::nullopt;
    }
    KeyClip clip;
    clip.track = track;
    clip.blend = track.isBlend();
    if (clip.blend) {
        clip.weights = project.blend[*at];
    } else {
        clip.geometry =
            project.features[static_cast<std::size_t>(featureIndex(project, track.featureId()))].target[*at];
    }
    return clip;
}

PasteKey::PasteKey(TrackRef track, double t, KeyClip clip, std::uint64_t dragId)
    : DragCommand(dragId)
    , m_track(std::move(track))
    , m_t(t)
    , m_clip(std::move(clip))
{}

Expected<void> PasteKey::apply(Project& project) const
{
    if (!validTime(m_t)) {
        return fail("a key's time must be finite and at least 0");
    }
    auto times = trackTimes(project, m_track);
    if (!times) {
        return fail(times.error().message);
    }
    if (m_clip.blend != m_track.isBlend()) {
        return fail(m_clip.blend ? "a blend key pastes onto the blend track only"
                                 : "a feature's key pastes onto a feature's track, not the blend track");
    }
    const int existing = keyIndex(project, m_track, m_t);
    const auto at = static_cast<std::ptrdiff_t>(std::upper_bound(times->begin(), times->end(), m_t) - times->begin());
    if (m_clip.blend) {
        BlendKey key = m_clip.weights;
        key.t = existing >= 0 ? project.blend[static_cast<std::size_t>(existing)].t : m_t;
        if (existing >= 0) {
            project.blend[static_cast<std::size_t>(existing)] = std::move(key);
        } else {
            project.blend.insert(project.blend.begin() + at, std::move(key));
        }
        return {};
    }
    Feature* f = findFeature(project, m_track.featureId());
    GeometryKey key = m_clip.geometry;
    if (key.from.empty() && key.points.size() != static_cast<std::size_t>(vertexCount(f->kind))) {
        return fail("the copied key has " + std::to_string(key.points.size()) + " vertices; feature \"" + f->id +
                    "\" has " + std::to_string(vertexCount(f->kind)));
    }
    if (!key.from.empty() && f->sourceOn(key.from) == nullptr) {
        return fail("the copied key is the geometry of image \"" + key.from + "\", where feature \"" + f->id +
                    "\" has no source");
    }
    if (key.motion == Motion::Rigid && f->kind == SimplexKind::Point) {
        key.motion = Motion::Vertex;
        key.spin = 0;
    }
    if (existing >= 0) {
        key.t = f->target[static_cast<std::size_t>(existing)].t;
        f->target[static_cast<std::size_t>(existing)] = std::move(key);
    } else {
        key.t = m_t;
        f->target.insert(f->target.begin() + at, std::move(key));
    }
    return {};
}

DeleteKey::DeleteKey(TrackRef track, double t)
    : m_track(std::move(track))
    , m_t(t)
{}

Expected<void> DeleteKey::apply(Project& project) const
{
    auto i = findKey(project, m_track, m_t);
    if (!i) {
        return fail(i.error().message);
    }
    const auto at = static_cast<std::ptrdiff_t>(*i);
    if (m_track.isBlend()) {
        project.blend.erase(project.blend.begin() + at);
    } else {
        Feature* f = findFeature(project, m_track.featureId());
        f->target.erase(f->target.begin() + at);
    }
    return {};
}

MoveKey::MoveKey(TrackRef track, double from, double to, std::uint64_t dragId)
    : DragCommand(dragId)
    , m_track(std::move(track))
    , m_from(from)
    , m_to(to)
{}

Expected<void> MoveKey::apply(Project& project) const
{
    auto i = findKey(project, m_track, m_from);
    if (!i) {
        return fail(i.error().message);
    }
    if (!validTime(m_to)) {
        return fail("a key's time must be finite and at least 0");
    }
    const std::vector<double> times = keyTimes(project, m_track);
    const std::size_t k = *i;
    if ((k > 0 && !(times[k - 1] < m_to)) || (k + 1 < times.size() && !(m_to < times[k + 1]))) {
        return fail("a key cannot pass its neighbours (keys stay in time order)");
    }
    if (m_track.isBlend()) {
        project.blend[k].t = m_to;
    } else {
        findFeature(project, m_track.featureId())->target[k].t = m_to;
    }
    return {};
}

SetKeyInterp::SetKeyInterp(TrackRef track, double t, Interp interp)
    : m_track(std::move(track))
    , m_t(t)
    , m_interp(interp)
{}

Expected<void> SetKeyInterp::apply(Project& project) const
{
    auto i = findKey(project, m_track, m_t);
    if (!i) {
        return fail(i.error().message);
    }
    if (m_track.isBlend()) {
        project.blend[*i].interp = m_interp;
    } else {
        findFeature(project, m_track.featureId())->target[*i].interp = m_interp;
    }
    return {};
}

SetKeyMotion::SetKeyMotion(std::string featureId, double t, Motion motion, int spin)
    : m_featureId(std::move(featureId))
    , m_t(t)
    , m_motion(motion)
    , m_spin(spin)
{}

Expected<void> SetKeyMotion::apply(Project& project) const
{
    auto i = findKey(project, TrackRef(m_featureId), m_t); // a feature's key: the blend track has no motion
    if (!i) {
        return fail(i.error().message);
    }
    Feature* f = findFeature(project, m_featureId);
    if (m_motion == Motion::Rigid && f->kind == SimplexKind::Point) {
        return fail("feature \"" + m_featureId + "\": rigid motion needs a line or a triangle");
    }
    if (m_spin < -kMaxSpin || m_spin > kMaxSpin) {
        return fail("spin must be at most " + std::to_string(kMaxSpin) + " turns either way");
    }
    f->target[*i].motion = m_motion;
    f->target[*i].spin = m_spin;
    return {};
}

SetBlendWeights::SetBlendWeights(double t, std::vector<std::pair<std::string, double>> weights, std::uint64_t dragId)
    : DragCommand(dragId)
    , m_t(t)
    , m_weights(std::move(weights))
{}

Expected<void> SetBlendWeights::apply(Project& project) const
{
    auto i = findKey(project, kBlendTrack, m_t);
    if (!i) {
        return fail(i.error().message);
    }
    bool any = false;
    for (const auto& [id, w] : m_weights) {
        if (project.image(id) == nullptr) {
            return fail("no image \"" + id + "\"");
        }
        if (!std::isfinite(w) || w < 0.0 || w > kMaxBlendWeight) {
            return fail("a blend weight must be in [0, 1e9]");
        }
        any = any || w > 0.0;
    }
    if (!any) {
        return fail("a blend key needs a weight above 0");
    }
    project.blend[*i].weights = m_weights;
    return {};
}

SetFps::SetFps(double fps, std::uint64_t dragId)
    : DragCommand(dragId)
    , m_fps(fps)
{}

Expected<void> SetFps::apply(Project& project) const
{
    if (!std::isfinite(m_fps) || m_fps <= 0.0) {
        return fail("fps must be above 0");
    }
    project.fps = m_fps;
    return {};
}

SetDuration::SetDuration(double duration, std::uint64_t dragId)
    : DragCommand(dragId)
    , m_duration(duration)
{}

Expected<void> SetDuration::apply(Project& project) const
{
    if (!std::isfinite(m_duration) || m_duration < 0.0) {
        return fail("the duration must be at least 0");
    }
    project.duration = m_duration;
    return {};
}

} // namespace simplicia::ui
