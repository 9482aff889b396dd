// The timeline: transport (play / pause / loop at the project's fps, by the wall clock), ruler with scrubbing, a
// track row per feature and one for the blend, keyframe diamonds (click selects, drag moves in time, right-click
// edits interpolation / motion / spin), auto-key, fps and duration; or, with "curves" on, the warp and the
// dissolve as curves over the same time axis (curves.h).
#include "ui/curves.h"
#include "ui/editor_state.h"
#include "ui/imgui_util.h"

#include "core/frame.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace simplicia::ui {

namespace {

constexpr float kNamesWidth = 150.0f;
constexpr float kRowHeight = 18.0f;
constexpr float kRulerHeight = 22.0f;
constexpr float kDiamond = 5.5f;

double wallSeconds()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The clip's length for drawing: the duration, or the last key when that is later, and at least one frame.
double shownLength(const Project& p)
{
    double len = p.duration;
    for (const Feature& f : p.features) {
        if (!f.target.empty()) {
            len = std::max(len, f.target.back().t);
        }
    }
    if (!p.blend.empty()) {
        len = std::max(len, p.blend.back().t);
    }
    return len > 0.0 ? len : 1.0 / std::max(p.fps, 1e-3);
}

/// The frame time nearest to t (keys and the playhead sit on frames).
double snapToFrame(const Project& p, double t)
{
    if (!(p.fps > 0.0)) {
        return std::max(t, 0.0);
    }
    return std::max(std::round(t * p.fps) / p.fps, 0.0);
}

struct Axis {
    float x0 = 0.0f;
    float width = 1.0f;
    double length = 1.0;

    float x(double t) const { return x0 + static_cast<float>(t / length) * width; }
    double t(float px) const { return static_cast<double>((px - x0) / width) * length; }
};

void drawKeyMenu(Editor& e)
{
    if (!ImGui::BeginPopup("##keymenu")) {
        return;
    }
    const Project& p = e.doc.project();
    const TrackRef& track = e.timeline.keyMenuTrack;
    const int k = keyIndex(p, track, e.timeline.keyMenuTime);
    if (k < 0) {
        ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
        return;
    }
    const auto ki = static_cast<std::size_t>(k);
    ImGui::TextDisabled("%s key at %g s", track.isBlend() ? "blend" : track.featureId().c_str(),
                        e.timeline.keyMenuTime);
    ImGui::Separator();
    const Interp current =
        track.isBlend() ? p.blend[ki].interp
                        : p.features[static_cast<std::size_t>(featureIndex(p, track.featureId()))].target[ki].interp;
    for (Interp i : {Interp::Linear, Interp::Smooth, Interp::Ease, Interp::Hold}) {
        if (ImGui::MenuItem(interpName(i).data(), nullptr, current == i)) {
            runCommand(e, SetKeyInterp(track, e.timeline.keyMenuTime, i));
        }
    }
    if (!track.isBlend()) {
        const Feature& f = p.features[static_cast<std::size_t>(featureIndex(p, track.featureId()))];
        const GeometryKey& key = f.target[ki];
        ImGui::Separator();
        if (ImGui::MenuItem("vertex motion", nullptr, key.motion == Motion::Vertex)) {
            runCommand(e, SetKeyMotion(track.featureId(), e.timeline.keyMenuTime, Motion::Vertex, key.spin));
        }
        if (ImGui::MenuItem("rigid motion", nullptr, key.motion == Motion::Rigid, f.kind != SimplexKind::Point)) {
            runCommand(e, SetKeyMotion(track.featureId(), e.timeline.keyMenuTime, Motion::Rigid, key.spin));
        }
        int spin = key.spin;
        ImGui::SetNextItemWidth(100.0f);
        if (ImGui::InputInt("spin (turns)", &spin) && spin != key.spin) {
            runCommand(e, SetKeyMotion(track.featureId(), e.timeline.keyMenuTime, key.motion, spin));
        }
        tooltip("Extra whole turns of a rigid segment arriving at this key");
    } else {
        ImGui::Separator();
        std::vector<std::pair<std::string, double>> weights = p.blend[ki].weights;
        bool changed = false;
        for (auto& [id, w] : weights) {
            float v = static_cast<float>(w);
            ImGui::SetNextItemWidth(120.0f);
            if (ImGui::SliderFloat(id.c_str(), &v, 0.0f, 1.0f, "%.3f")) {
                w = static_cast<double>(v);
                changed = true;
            }
            if (ImGui::IsItemActivated()) {
                e.timeline.fieldDragId = e.history.newDragId();
            }
            if (ImGui::IsItemDeactivated()) {
                e.history.endDrag();
            }
        }
        if (changed) {
            runCommand(e, SetBlendWeights(e.timeline.keyMenuTime, weights, e.timeline.fieldDragId));
        }
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Copy key", "Ctrl+C")) {
        e.timeline.selectedKey = std::make_pair(track, e.timeline.keyMenuTime);
        copySelectedKey(e);
    }
    if (ImGui::MenuItem("Delete key", "Del")) {
        runCommand(e, DeleteKey(track, e.timeline.keyMenuTime));
        e.timeline.selectedKey.reset();
    }
    ImGui::EndPopup();
}

/// One track row's keys: diamonds with their click, drag and right-click.
void drawKeys(Editor& e, const TrackRef& track, const Axis& axis, float y, bool& menuRequested)
{
    const Project& p = e.doc.project();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const std::vector<double> times = keyTimes(p, track);
    for (std::size_t i = 0; i < times.size(); ++i) {
        const double t = times[i];
        const ImVec2 c(axis.x(t), y + kRowHeight * 0.5f);
        ImGui::SetCursorScreenPos(ImVec2(c.x - kDiamond - 1.0f, c.y - kDiamond - 1.0f));
        ImGui::PushID(static_cast<int>(i));
        ImGui::InvisibleButton("##key", ImVec2(2.0f * kDiamond + 2.0f, 2.0f * kDiamond + 2.0f));
        const bool hovered = ImGui::IsItemHovered();
        if (ImGui::IsItemActivated()) {
            if (!track.isBlend()) {
                selectOnly(e, track.featureId()); // a key's feature is selected with it, so Ctrl+V pastes back onto it
            }
            e.timeline.selectedKey = std::make_pair(track, t); // after selectOnly, which clears it
            e.timeline.keyDrag = KeyDrag{track, t, e.history.newDragId()};
        }
        if (ImGui::IsItemActive() && e.timeline.keyDrag && e.timeline.keyDrag->track == track &&
            ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f)) {
            const double want = snapToFrame(p, axis.t(ImGui::GetIO().MousePos.x));
            const KeyDrag drag = *e.timeline.keyDrag;
            const double to = clampKeyTime(p, track, drag.time, want);
            if (std::abs(to - drag.time) > kKeyTimeTolerance && runCommand(e, MoveKey(track, drag.time, to, drag.id))) {
                e.timeline.keyDrag->time = to;
                e.timeline.selectedKey = std::make_pair(track, to);
            }
        }
        if (ImGui::IsItemDeactivated()) {
            e.history.endDrag();
            e.timeline.keyDrag.reset();
        }
        if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) {
            e.timeline.selectedKey = std::make_pair(track, t);
            e.timeline.keyMenuTrack = track;
            e.timeline.keyMenuTime = t;
            menuRequested = true;
        }
        if (hovered) {
            ImGui::SetTooltip("%g s (frame %lld): drag to move, right-click for interpolation and motion", t,
                              static_cast<long long>(std::llround(t * p.fps)));
        }
        ImGui::PopID();
        const bool selected = e.timeline.selectedKey && e.timeline.selectedKey->first == track &&
                              std::abs(e.timeline.selectedKey->second - t) <= kKeyTimeTolerance;
        const ImU32 fill = selected  ? IM_COL32(255, 200, 40, 255)
                           : hovered ? IM_COL32(230, 230, 230, 255)
                                     : IM_COL32(170, 170, 190, 255);
        const ImVec2 a(c.x, c.y - kDiamond);
        const ImVec2 b(c.x + kDiamond, c.y);
        const ImVec2 d(c.x, c.y + kDiamond);
        const ImVec2 l(c.x - kDiamond, c.y);
        dl->AddQuadFilled(a, b, d, l, fill);
        dl->AddQuad(a, b, d, l, IM_COL32(20, 20, 20, 255));
    }
}

/// The curve view: the warp of the selected features (all of them when none is selected) and each image's blend
/// weight, as two lanes over the timeline's axis, with their key times; click or drag to scrub.
void drawCurves(Editor& e, const Axis& axis, ImVec2 origin, ImVec2 size)
{
    const Project& p = e.doc.project();
    if (!e.timeline.curveProject || *e.timeline.curveProject != p || e.timeline.curveSelection != e.selection) {
        const int samples = std::clamp(static_cast<int>(axis.width / 3.0f), 2, 600);
        e.timeline.curves = timelineCurves(p, e.selection, samples);
        e.timeline.curveProject = p;
        e.timeline.curveSelection = e.selection;
    }
    const TimelineCurves& c = e.timeline.curves;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float gap = 6.0f;
    const float laneHeight = std::max((size.y - gap) * 0.5f, 20.0f);
    static constexpr ImU32 kImageColours[] = {IM_COL32(90, 170, 255, 255), IM_COL32(255, 150, 60, 255),
                                              IM_COL32(120, 220, 120, 255), IM_COL32(230, 100, 200, 255)};
    const auto lane = [&](int index, const char* title, const std::vector<double>& keys) {
        const float y0 = origin.y + static_cast<float>(index) * (laneHeight + gap);
        dl->AddRectFilled(ImVec2(axis.x0 - kDiamond, y0), ImVec2(axis.x0 + axis.width + kDiamond, y0 + laneHeight),
                          IM_COL32(36, 36, 40, 255));
        dl->AddText(ImVec2(origin.x + 4.0f, y0 + 2.0f), IM_COL32(220, 220, 220, 255), title);
        for (double t : keys) {
            const float x = axis.x(t);
            dl->AddLine(ImVec2(x, y0), ImVec2(x, y0 + laneHeight), IM_COL32(90, 90, 100, 255));
            dl->AddQuadFilled(ImVec2(x, y0), ImVec2(x + 4.0f, y0 + 4.0f), ImVec2(x, y0 + 8.0f),
                              ImVec2(x - 4.0f, y0 + 4.0f), IM_COL32(170, 170, 190, 255));
        }
        return y0;
    };
    const auto plot = [&](float y0, const std::vector<double>& values, ImU32 colour) {
        std::vector<ImVec2> points;
        for (std::size_t i = 0; i < values.size() && i < c.times.size(); ++i) {
            const float v = static_cast<float>(std::clamp(values[i], 0.0, 1.0));
            points.emplace_back(axis.x(c.times[i]), y0 + laneHeight - 3.0f - v * (laneHeight - 12.0f));
        }
        if (points.size() >= 2) {
            dl->AddPolyline(points.data(), static_cast<int>(points.size()), colour, ImDrawFlags_None, 2.0f);
        }
    };
    char title[96];
    std::snprintf(title, sizeof title, "warp%s\n(100%% = %.0f px)", e.selection.empty() ? "" : " (selection)",
                  c.warpMaxPixels);
    const float warpY = lane(0, title, c.warpKeys);
    plot(warpY, c.warp, IM_COL32(255, 210, 80, 255));
    const float blendY = lane(1, "dissolve", c.blendKeys);
    for (std::size_t k = 0; k < c.blend.size(); ++k) {
        const ImU32 colour = kImageColours[k % std::size(kImageColours)];
        plot(blendY, c.blend[k], colour);
        if (k < p.images.size()) {
            dl->AddText(ImVec2(origin.x + 12.0f, blendY + 16.0f + 14.0f * static_cast<float>(k)), colour,
                        p.images[k].id.c_str());
        }
    }
    // Click or drag on the lanes to scrub; the playhead across both.
    ImGui::SetCursorScreenPos(ImVec2(axis.x0 - kDiamond, origin.y));
    ImGui::InvisibleButton("##curves", ImVec2(axis.width + 2.0f * kDiamond, 2.0f * laneHeight + gap));
    tooltip("The warp (how far the targets have moved from where they start, yellow) and the dissolve (each image's "
            "blend weight) over time: two independent tracks. Click or drag to scrub.");
    if (ImGui::IsItemActive() && p.fps > 0.0) {
        const double t = snapToFrame(p, axis.t(ImGui::GetIO().MousePos.x));
        seekFrame(e, static_cast<std::int64_t>(std::llround(t * p.fps)));
    }
    const float px = axis.x(e.time);
    dl->AddLine(ImVec2(px, origin.y), ImVec2(px, origin.y + 2.0f * laneHeight + gap), IM_COL32(255, 80, 60, 255), 2.0f);
}

} // namespace

std::int64_t currentFrame(const Editor& e)
{
    const Project& p = e.doc.project();
    const std::int64_t n = p.frameCount();
    const auto k = static_cast<std::int64_t>(std::llround(e.time * p.fps));
    return std::clamp<std::int64_t>(k, 0, std::max<std::int64_t>(n - 1, 0));
}

void seekFrame(Editor& e, std::int64_t k)
{
    const Project& p = e.doc.project();
    const std::int64_t n = std::max<std::int64_t>(p.frameCount(), 1);
    e.time = p.frameTime(std::clamp<std::int64_t>(k, 0, n - 1));
    if (e.timeline.playing) {
        e.timeline.playOrigin = e.time;
        e.timeline.playStartSeconds = wallSeconds();
    }
}

void togglePlay(Editor& e)
{
    const Project& p = e.doc.project();
    if (e.timeline.playing) {
        e.timeline.playing = false;
        return;
    }
    if (p.duration <= 0.0) {
        e.status = "The clip has no duration: set one in the timeline to play";
        return;
    }
    if (currentFrame(e) >= p.frameCount() - 1) {
        e.time = 0.0; // at the end: play from the start
    }
    e.timeline.playing = true;
    e.timeline.playOrigin = e.time;
    e.timeline.playStartSeconds = wallSeconds();
}

void updatePlayback(Editor& e)
{
    if (!e.timeline.playing) {
        return;
    }
    const Project& p = e.doc.project();
    if (!(p.duration > 0.0) || !(p.fps > 0.0)) {
        e.timeline.playing = false;
        return;
    }
    // The playhead is where the wall clock says: a slow frame skips frames, it never slows the clip.
    double t = e.timeline.playOrigin + (wallSeconds() - e.timeline.playStartSeconds);
    const double period = p.duration + 1.0 / p.fps; // the last frame is shown for one frame too
    if (t >= period) {
        if (e.timeline.loop) {
            t = std::fmod(t, period);
        } else {
            e.timeline.playing = false;
            e.time = p.duration;
            return;
        }
    }
    const auto k = static_cast<std::int64_t>(std::floor(t * p.fps));
    e.time = p.frameTime(std::clamp<std::int64_t>(k, 0, p.frameCount() - 1));
}

void keySelection(Editor& e)
{
    const Project& p = e.doc.project();
    int added = 0;
    for (const std::string& id : e.selection) {
        if (featureIndex(p, id) >= 0 && keyIndex(e.doc.project(), id, e.time) < 0) {
            added += runCommand(e, AddKey(id, e.time)) ? 1 : 0;
        }
    }
    if (e.selection.empty() && p.images.size() > 1 && keyIndex(p, kBlendTrack, e.time) < 0) {
        added += runCommand(e, AddKey(kBlendTrack, e.time)) ? 1 : 0;
    }
    e.status = added > 0 ? "Keyed at " + std::to_string(e.time) + " s" : "Nothing to key (select features)";
}

bool deleteSelectedKey(Editor& e)
{
    if (!e.timeline.selectedKey) {
        return false;
    }
    const auto [track, t] = *e.timeline.selectedKey;
    e.timeline.selectedKey.reset();
    if (keyIndex(e.doc.project(), track, t) < 0) {
        return false;
    }
    runCommand(e, DeleteKey(track, t));
    return true;
}

bool copySelectedKey(Editor& e)
{
    if (!e.timeline.selectedKey) {
        return false;
    }
    const auto& [track, t] = *e.timeline.selectedKey;
    e.timeline.keyClip = copyKey(e.doc.project(), track, t);
    if (!e.timeline.keyClip) {
        return false;
    }
    char buf[256];
    std::snprintf(buf, sizeof buf, "Copied the key of %s at %.3f s (Ctrl+V pastes it at the playhead)",
                  track.isBlend() ? "the blend" : ("\"" + track.featureId() + "\"").c_str(), t);
    e.status = buf;
    testLog(e, "copied key %s %.6f\n", track.isBlend() ? "(blend)" : track.featureId().c_str(), t);
    return true;
}

void pasteKey(Editor& e)
{
    if (!e.timeline.keyClip) {
        e.status = "Nothing to paste: select a key and Ctrl+C first";
        return;
    }
    std::vector<TrackRef> tracks;
    if (e.timeline.keyClip->blend) {
        tracks.push_back(kBlendTrack);
    } else {
        for (const std::string& id : e.selection) {
            if (featureIndex(e.doc.project(), id) >= 0) {
                tracks.push_back(id);
            }
        }
        if (tracks.empty()) {
            tracks.push_back(e.timeline.keyClip->track);
        }
    }
    const std::uint64_t step = e.history.newDragId();
    int pasted = 0;
    for (const TrackRef& track : tracks) {
        pasted += runCommand(e, PasteKey(track, e.time, *e.timeline.keyClip, step)) ? 1 : 0;
    }
    e.history.endDrag();
    if (pasted > 0) {
        e.timeline.selectedKey = std::make_pair(tracks.front(), e.time);
        char buf[128];
        std::snprintf(buf, sizeof buf, "Pasted the key on %d track%s at %.3f s", pasted, pasted == 1 ? "" : "s",
                      e.time);
        e.status = buf;
    }
    testLog(e, "pasted key on %d of %zu tracks at %.6f\n", pasted, tracks.size(), e.time);
}

namespace {

/// Play, first and last frame, loop, auto-key, onion skin, curves, Key, the playhead's time, fps and duration.
void drawTransport(Editor& e)
{
    const Project& p = e.doc.project();
    if (ImGui::Button(e.timeline.playing ? "Pause" : "Play", ImVec2(60.0f, 0.0f))) {
        togglePlay(e);
    }
    tooltip("Play / pause at the project's fps (Enter)");
    ImGui::SameLine();
    if (ImGui::Button("|<")) {
        seekFrame(e, 0);
    }
    tooltip("First frame (Home)");
    ImGui::SameLine();
    if (ImGui::Button(">|")) {
        seekFrame(e, p.frameCount() - 1);
    }
    tooltip("Last frame (End)");
    ImGui::SameLine();
    ImGui::Checkbox("loop", &e.timeline.loop);
    ImGui::SameLine();
    ImGui::Checkbox("auto-key", &e.timeline.autoKey);
    tooltip("On: moving a target at a time without a key adds a key there. Off: the move edits the key in "
            "effect");
    ImGui::SameLine();
    ImGui::Checkbox("onion skin", &e.timeline.onionSkin);
    ImGui::SameLine();
    ImGui::Checkbox("curves", &e.timeline.showCurves);
    tooltip("Show the warp and the dissolve as curves over time instead of the key tracks (C)");
    tooltip("Draw each feature's previous (green) and next (red) key faintly in the result pane (O)");
    ImGui::SameLine();
    if (ImGui::Button("Key")) {
        keySelection(e);
    }
    tooltip("Key the selected features at the playhead (K); with none selected, the blend of a morph");
    ImGui::SameLine();
    ImGui::Text("t = %.3f s  frame %lld / %lld", e.time, static_cast<long long>(currentFrame(e)),
                static_cast<long long>(std::max<std::int64_t>(p.frameCount() - 1, 0)));
    ImGui::SameLine();
    double fps = p.fps;
    ImGui::SetNextItemWidth(90.0f);
    if (ImGui::InputDouble("fps", &fps, 0.0, 0.0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue) && fps != p.fps) {
        runCommand(e, SetFps(fps));
    }
    logWidget(e, "fps");
    ImGui::SameLine();
    double duration = p.duration;
    ImGui::SetNextItemWidth(90.0f);
    if (ImGui::InputDouble("duration (s)", &duration, 0.0, 0.0, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue) &&
        duration != p.duration) {
        runCommand(e, SetDuration(duration));
    }
    logWidget(e, "duration");
}

/// The ruler from `origin`: ticks every frame when there is room, labels in seconds, what lies past the clip's end
/// shaded; a click or drag on it scrubs. Returns its rectangle (r0, r1).
std::pair<ImVec2, ImVec2> drawRuler(Editor& e, const Axis& axis, ImVec2 origin)
{
    const Project& q = e.doc.project();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 r0(axis.x0 - kDiamond, origin.y);
    const ImVec2 r1(axis.x0 + axis.width + kDiamond, origin.y + kRulerHeight);
    dl->AddRectFilled(r0, r1, IM_COL32(45, 45, 52, 255));
    const double frameDt = 1.0 / std::max(q.fps, 1e-3);
    double step = frameDt;
    while (step / axis.length * axis.width < 6.0) {
        step *= 5.0;
    }
    double labelStep = 0.1;
    while (labelStep / axis.length * axis.width < 60.0) {
        labelStep *= labelStep < 1.0 ? 5.0 : 2.0;
    }
    for (double t = 0.0; t <= axis.length + 1e-9; t += step) {
        const float x = axis.x(t);
        dl->AddLine(ImVec2(x, r1.y - 5.0f), ImVec2(x, r1.y), IM_COL32(150, 150, 150, 255));
    }
    for (double t = 0.0; t <= axis.length + 1e-9; t += labelStep) {
        const float x = axis.x(t);
        char label[32];
        std::snprintf(label, sizeof label, "%gs", std::round(t * 1000.0) / 1000.0);
        dl->AddLine(ImVec2(x, r0.y), ImVec2(x, r1.y), IM_COL32(110, 110, 110, 255));
        dl->AddText(ImVec2(x + 3.0f, r0.y + 2.0f), IM_COL32(210, 210, 210, 255), label);
    }
    if (q.duration < axis.length) { // keys past the end of the clip: shade what is not rendered
        dl->AddRectFilled(ImVec2(axis.x(q.duration), r0.y), r1, IM_COL32(90, 30, 30, 120));
    }
    ImGui::SetCursorScreenPos(r0);
    ImGui::InvisibleButton("##ruler", ImVec2(r1.x - r0.x, kRulerHeight));
    tooltip("Click or drag to scrub");
    if (ImGui::IsItemActive()) {
        e.timeline.scrubbing = true;
        const double t = snapToFrame(q, axis.t(ImGui::GetIO().MousePos.x));
        seekFrame(e, static_cast<std::int64_t>(std::llround(t * q.fps)));
    } else {
        e.timeline.scrubbing = false;
    }
    return {r0, r1};
}

/// One track's row at height y: its name (click selects the feature), its keys, and its lane (a double-click adds
/// a key, a click deselects the key).
void drawTrackRow(Editor& e, const TrackRef& track, std::size_t row, const Axis& axis, ImVec2 c0, float y, float width,
                  bool& menuRequested)
{
    ImDrawList* cdl = ImGui::GetWindowDrawList();
    const bool selected = !track.isBlend() && isSelected(e, track.featureId());
    const ImU32 bg =
        selected ? IM_COL32(60, 70, 95, 255) : (row % 2 == 0 ? IM_COL32(36, 36, 40, 255) : IM_COL32(42, 42, 46, 255));
    cdl->AddRectFilled(ImVec2(c0.x, y), ImVec2(c0.x + width, y + kRowHeight), bg);
    ImGui::SetCursorScreenPos(ImVec2(c0.x + 4.0f, y + 1.0f));
    ImGui::PushID(static_cast<int>(row));
    if (ImGui::Selectable(track.isBlend() ? "(blend)" : track.featureId().c_str(), selected, 0,
                          ImVec2(kNamesWidth - 8.0f, kRowHeight - 2.0f)) &&
        !track.isBlend()) {
        selectOnly(e, track.featureId());
    }
    // The keys first, so that they take the mouse before the lane under them.
    drawKeys(e, track, axis, y, menuRequested);
    // Double-click on the row's lane: a key there. A click deselects the key.
    ImGui::SetCursorScreenPos(ImVec2(axis.x0 - kDiamond, y));
    ImGui::InvisibleButton("##lane", ImVec2(axis.width + 2.0f * kDiamond, kRowHeight));
    if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
        const double t = snapToFrame(e.doc.project(), axis.t(ImGui::GetIO().MousePos.x));
        if (keyIndex(e.doc.project(), track, t) < 0 && runCommand(e, AddKey(track, t))) {
            e.timeline.selectedKey = std::make_pair(track, t);
        }
    } else if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        e.timeline.selectedKey.reset();
    }
    ImGui::PopID();
}

/// The track rows in a scrolling child: the blend first (in a morph), then one per feature; the playhead over
/// them, and the key menu.
void drawTracks(Editor& e, const Axis& axis, ImVec2 childSize)
{
    const Project& q = e.doc.project();
    bool menuRequested = false;
    if (ImGui::BeginChild("##tracks", childSize, false)) {
        ImDrawList* cdl = ImGui::GetWindowDrawList();
        const ImVec2 c0 = ImGui::GetCursorScreenPos();
        std::vector<TrackRef> tracks;
        if (q.images.size() > 1 || !q.blend.empty()) {
            tracks.push_back(kBlendTrack);
        }
        for (const Feature& f : q.features) {
            tracks.push_back(f.id);
        }
        if (testLogging(e)) { // where the rows are, so a test can click on keys
            char line[160];
            std::snprintf(line, sizeof line, "timeline %.3f %.3f %.9f %.3f %.3f\n", axis.x0, axis.width, axis.length,
                          c0.y, kRowHeight);
            testLogChanged(e, "#timeline", line);
        }
        float y = c0.y;
        for (std::size_t row = 0; row < tracks.size(); ++row) {
            drawTrackRow(e, tracks[row], row, axis, c0, y, childSize.x, menuRequested);
            y += kRowHeight;
        }
        // Keep the child's content size right for scrolling.
        ImGui::SetCursorScreenPos(ImVec2(c0.x, y));
        ImGui::Dummy(ImVec2(1.0f, 1.0f));
        // The playhead.
        const float px = axis.x(e.time);
        cdl->AddLine(ImVec2(px, c0.y), ImVec2(px, std::max(y, c0.y + childSize.y)), IM_COL32(255, 80, 60, 255), 2.0f);
        if (menuRequested) {
            ImGui::OpenPopup("##keymenu");
        }
        drawKeyMenu(e);
    }
    ImGui::EndChild();
}

} // namespace

void drawTimelinePanel(Editor& e, Vec2 pos, Vec2 size)
{
    if (beginPanel("##timeline", pos, size, ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar)) {
        drawTransport(e);
        const Project& q = e.doc.project(); // the transport's commands may have changed it
        ImDrawList* dl = ImGui::GetWindowDrawList();
        const ImVec2 origin = ImGui::GetCursorScreenPos();
        const float avail = ImGui::GetContentRegionAvail().x;
        Axis axis;
        axis.x0 = origin.x + kNamesWidth + kDiamond + 2.0f;
        axis.width = std::max(avail - kNamesWidth - 2.0f * kDiamond - 8.0f - ImGui::GetStyle().ScrollbarSize, 50.0f);
        axis.length = shownLength(q);
        const auto [r0, r1] = drawRuler(e, axis, origin);

        // Track rows, or the curves, below the ruler.
        const ImVec2 rowsOrigin(origin.x, origin.y + kRulerHeight + 2.0f);
        ImGui::SetCursorScreenPos(rowsOrigin);
        const ImVec2 childSize(avail, std::max(ImGui::GetContentRegionAvail().y, kRowHeight));
        if (e.timeline.showCurves) {
            drawCurves(e, axis, rowsOrigin, childSize);
        } else {
            drawTracks(e, axis, childSize);
        }
        const float px = axis.x(e.time);
        dl->AddTriangleFilled(ImVec2(px - 6.0f, r0.y), ImVec2(px + 6.0f, r0.y), ImVec2(px, r0.y + 10.0f),
                              IM_COL32(255, 80, 60, 255));
        dl->AddLine(ImVec2(px, r0.y), ImVec2(px, r1.y), IM_COL32(255, 80, 60, 255), 2.0f);
    }
    ImGui::End();
}

} // namespace simplicia::ui
