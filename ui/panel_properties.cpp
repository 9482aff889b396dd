// Properties: the selected feature (id, group, vertices, kernel) and the project defaults (kernel, mapping, grid
// spacing, border). Every change is a command; dragging a field is one undo step.
#include "core/track.h"
#include "ui/editor_state.h"
#include "ui/imgui_util.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

namespace simplicia::ui {

namespace {

bool sliderDouble(const char* label, double& v, double lo, double hi, bool logarithmic)
{
    return ImGui::SliderScalar(label, ImGuiDataType_Double, &v, &lo, &hi, "%.3g",
                               logarithmic ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None);
}

/// Where a vertex is at time t (image pixels for a source, canvas pixels for a target); none when it is gone.
std::optional<Vec2> vertexPosition(const Project& p, const VertexRef& ref, double t)
{
    const int index = featureIndex(p, ref.featureId);
    if (index < 0) {
        return std::nullopt;
    }
    const Feature& f = p.features[static_cast<std::size_t>(index)];
    // A source keyed over time (tracked footage) is shown, and edited, as it is at t.
    const std::vector<Vec2> verts = ref.role == Role::Source ? f.sourceAt(ref.imageId, t) : evaluateTarget(p, f, t);
    if (ref.vertex < 0 || ref.vertex >= static_cast<int>(verts.size())) {
        return std::nullopt;
    }
    return verts[static_cast<std::size_t>(ref.vertex)];
}

using KernelCommit = std::function<void(Editor&, const WeightKernel&, std::uint64_t)>;

/// Kind combo and the kind's parameter sliders; each change goes to `commit` (numericField: one undo step per
/// drag, a typed value once).
void kernelEditor(Editor& e, const WeightKernel& current, const KernelCommit& commit)
{
    const char* kinds[] = {"exp", "hermite", "beier-neely"};
    int kind = static_cast<int>(current.kind);
    if (ImGui::Combo("kernel", &kind, kinds, 3)) {
        commit(e, defaultKernel(static_cast<KernelKind>(kind)), 0);
        return;
    }
    tooltip("exp: exp(-d/mu).  hermite: smooth falloff to a at d >= mu.  beier-neely: (l L^p / (a + d))^b.");
    const auto param = [&](const char* label, double WeightKernel::*member, double lo, double hi, bool logarithmic,
                           const char* tip) {
        WeightKernel k = current;
        const bool changed = sliderDouble(label, k.*member, lo, hi, logarithmic);
        // Before the tooltip, which is an item of its own.
        numericField(e, changed, [commit, k](Editor& editor, std::uint64_t step) { commit(editor, k, step); });
        tooltip(tip);
    };
    switch (current.kind) {
    case KernelKind::Exp:
        param("mu", &WeightKernel::mu, 1.0, 500.0, true, "Falloff distance in canvas pixels");
        break;
    case KernelKind::Hermite:
        param("mu", &WeightKernel::mu, 1.0, 500.0, true, "Distance in pixels where the weight reaches a");
        param("a", &WeightKernel::a, 0.001, 0.999, false, "Weight beyond mu (0 < a < 1)");
        break;
    case KernelKind::BeierNeely:
        param("a", &WeightKernel::a, 0.01, 200.0, true, "Softening distance in pixels (> 0)");
        param("b", &WeightKernel::b, 0.05, 4.0, false, "Exponent: how fast the weight falls with distance");
        param("p", &WeightKernel::p, 0.0, 2.0, false, "Emphasis on long simplices (0: the paper's form)");
        param("l", &WeightKernel::l, 0.01, 100.0, true, "Per-pair importance");
        break;
    }
}

void vertexEditor(Editor& e, const Feature& f, Role role, const std::string& imageId, const std::vector<Vec2>& verts)
{
    for (std::size_t v = 0; v < verts.size(); ++v) {
        ImGui::PushID(static_cast<int>(v));
        double xy[2] = {verts[v].x, verts[v].y};
        char label[32];
        std::snprintf(label, sizeof label, "%s %zu", role == Role::Source ? "src" : "dst", v);
        const bool changed = ImGui::DragScalarN(label, ImGuiDataType_Double, xy, 2, 0.25f, nullptr, nullptr, "%.2f");
        const VertexMove move{VertexRef{f.id, role, imageId, static_cast<int>(v)}, Vec2(xy[0], xy[1])};
        const double t = e.time;
        const bool autoKey = e.timeline.autoKey;
        numericField(e, changed, [move, t, autoKey](Editor& editor, std::uint64_t step) {
            // A value typed back to where the vertex is: no command (with auto-key it would add a key).
            if (vertexPosition(editor.doc.project(), move.ref, t) != std::optional<Vec2>(move.position)) {
                runCommand(editor, MoveVertices({move}, t, step, autoKey));
            }
        });
        std::snprintf(label, sizeof label, "%s%zu-x", role == Role::Source ? "src" : "dst", v); // "dst0-x"
        logWidget(e, label, 0.1f); // inside the x field, left of the y field
        tooltip(role == Role::Source
                    ? "Source vertex in the image's pixels (drag, or Ctrl+click to type: Enter applies)"
                    : "Target vertex on the canvas (drag, or Ctrl+click to type: Enter applies)");
        ImGui::PopID();
    }
}

void featureEditor(Editor& e, const Feature& f)
{
    // The text fields show the model again whenever it changes (Enter, undo, another feature); typing alone does
    // not change the model.
    char* idBuf = e.idField;
    char* groupBuf = e.groupField;
    const std::string key = f.id + '\n' + f.group;
    if (e.fieldsShow != key) {
        e.fieldsShow = key;
        std::snprintf(idBuf, sizeof e.idField, "%s", f.id.c_str());
        std::snprintf(groupBuf, sizeof e.groupField, "%s", f.group.c_str());
    }
    ImGui::Text("%s", std::string(simplexKindName(f.kind)).c_str());
    if (ImGui::InputText("id", idBuf, sizeof e.idField, ImGuiInputTextFlags_EnterReturnsTrue)) {
        const std::string old = f.id;
        const std::string id = idBuf;
        const std::vector<std::string> selected = e.selection; // runCommand drops ids that are gone
        if (id != old && runCommand(e, Rename(old, id))) {
            e.selection = selected;
            std::replace(e.selection.begin(), e.selection.end(), old, id); // the renamed feature stays selected
            e.status = "renamed " + old + " to " + id;
        }
        return; // `f` may be gone
    }
    logWidget(e, "feature-id");
    tooltip("Rename: type and press Enter");
    if (ImGui::InputText("group", groupBuf, sizeof e.groupField, ImGuiInputTextFlags_EnterReturnsTrue)) {
        runCommand(e, SetGroup({f.id}, groupBuf));
        return;
    }
    tooltip("Group: type and press Enter (empty: no group)");
    const Project& p = e.doc.project();
    for (const auto& [imageId, verts] : f.source) {
        ImGui::PushID(imageId.c_str());
        const bool keyed = f.sourceKeysOn(imageId) != nullptr;
        if (keyed) {
            ImGui::TextDisabled("source on %s at t = %g (tracked: a change eases out over +-%d frames)",
                                imageId.c_str(), e.time, kCorrectionFrames);
        } else {
            ImGui::TextDisabled("source on %s", imageId.c_str());
        }
        const std::vector<Vec2> copy = keyed ? f.sourceAt(imageId, e.time) : verts;
        vertexEditor(e, f, Role::Source, imageId, copy);
        ImGui::PopID();
        if (featureIndex(e.doc.project(), f.id) < 0) {
            return;
        }
    }
    if (p.images.size() > 1 && !p.images.empty()) {
        const std::string& shown = p.images[static_cast<std::size_t>(shownImageIndex(e))].id;
        if (f.sourceOn(shown) == nullptr) {
            const std::string label = "Place on " + shown;
            if (ImGui::Button(label.c_str())) {
                e.canvas.placingSourceFor = f.id;
                e.canvas.pending.clear();
            }
            tooltip("Click the feature's vertices on the image shown in the source pane (the same feature on each "
                    "face of a morph)");
        } else if (f.source.size() > 1) {
            const std::string label = "Remove from " + shown;
            if (ImGui::Button(label.c_str())) {
                runCommand(e, SetSource(f.id, shown, std::nullopt));
                return;
            }
        }
        if (e.canvas.placingSourceFor == f.id) {
            ImGui::SameLine();
            ImGui::TextDisabled("click %d vertices (Esc cancels)", vertexCount(f.kind));
        }
    }
    ImGui::TextDisabled("target at t = %g%s", e.time, f.target.empty() ? " (anchor: editing adds a key)" : "");
    vertexEditor(e, f, Role::Target, "", evaluateTarget(p, f, e.time));
    ImGui::Separator();
    bool own = f.weight.has_value();
    if (ImGui::Checkbox("own kernel", &own)) {
        runCommand(e, SetFeatureWeight(f.id, own ? std::optional<WeightKernel>(p.defaults.weight) : std::nullopt));
        return;
    }
    tooltip("Off: this feature uses the project's kernel");
    if (f.weight) {
        ImGui::PushID("own");
        const std::string id = f.id;
        kernelEditor(e, *f.weight, [id](Editor& editor, const WeightKernel& k, std::uint64_t step) {
            runCommand(editor, SetFeatureWeight(id, k, step));
        });
        ImGui::PopID();
    }
}

void defaultsEditor(Editor& e)
{
    const Defaults d = e.doc.project().defaults;
    ImGui::PushID("defaults");
    // Each change applies to the defaults as they are then (a typed value is applied a frame or more later).
    const auto setDefaults = [](Editor& editor, const std::function<void(Defaults&)>& change, std::uint64_t step) {
        Defaults next = editor.doc.project().defaults;
        change(next);
        runCommand(editor, SetDefaults(next, step));
    };
    kernelEditor(e, d.weight, [setDefaults](Editor& editor, const WeightKernel& k, std::uint64_t step) {
        setDefaults(
            editor, [k](Defaults& next) { next.weight = k; }, step);
    });
    const char* mappings[] = {"forward", "inverse", "flow"};
    int mapping = static_cast<int>(d.mapping);
    if (ImGui::Combo("mapping", &mapping, mappings, 3)) {
        setDefaults(
            e, [mapping](Defaults& next) { next.mapping = static_cast<Mapping>(mapping); }, 0);
    }
    tooltip("forward: the paper's moved texture grid (GPU).  inverse: Beier-Neely's per-pixel warp (CPU, slower).\n"
            "flow: the grid moved by the flow of the blended velocities: never folds, for extreme caricature\n"
            "and turns past 360 degrees (a mirrored pair drops out and is named in the status bar).");
    const double lo = 0.25;
    const double hi = 64.0;
    double spacing = d.gridSpacing;
    const bool spaced = ImGui::SliderScalar("grid spacing", ImGuiDataType_Double, &spacing, &lo, &hi, "%.2f px",
                                            ImGuiSliderFlags_Logarithmic);
    numericField(e, spaced, [setDefaults, spacing](Editor& editor, std::uint64_t step) {
        setDefaults(
            editor, [spacing](Defaults& next) { next.gridSpacing = spacing; }, step);
    });
    tooltip("Vertex spacing of the forward grid in image pixels (finer: smoother, slower)");
    const char* borders[] = {"clamp", "transparent"};
    int border = static_cast<int>(d.border);
    if (ImGui::Combo("border", &border, borders, 2)) {
        setDefaults(
            e, [border](Defaults& next) { next.border = static_cast<Border>(border); }, 0);
    }
    tooltip("clamp: pulled-in edges repeat the image's edge.  transparent: outside the image is transparent.");
    ImGui::PopID();
}

} // namespace

void drawPropertiesPanel(Editor& e, Vec2 pos, Vec2 size)
{
    if (beginPanel("Properties", pos, size)) {
        ImGui::PushItemWidth(-110.0f);
        const Project& p = e.doc.project();
        if (ImGui::CollapsingHeader("Feature", ImGuiTreeNodeFlags_DefaultOpen)) {
            if (e.selection.size() == 1 && featureIndex(p, e.selection.front()) >= 0) {
                const Feature f = p.features[static_cast<std::size_t>(featureIndex(p, e.selection.front()))];
                featureEditor(e, f);
            } else if (e.selection.empty()) {
                ImGui::TextDisabled("Select a feature to edit it.");
            } else {
                ImGui::TextDisabled("%zu features selected.", e.selection.size());
            }
        }
        drawFaceSection(e);
        if (ImGui::CollapsingHeader("Project defaults", ImGuiTreeNodeFlags_DefaultOpen)) {
            defaultsEditor(e);
        }
        ImGui::PopItemWidth();
    }
    ImGui::End();
}

} // namespace simplicia::ui
