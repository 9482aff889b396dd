// The editor's main loop: the window, Dear ImGui's context, and one frame after another (input, pictures, panels,
// present) until it is closed. The actions, shortcuts, menu bar, prompts and pictures have files of their own.
#include "ui/editor.h"

#include "render/display.h"
#include "render/window_context.h"
#include "ui/editor_internal.h"
#include "ui/imgui_util.h"
#include "ui/recovery.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <thread>

namespace simplicia::ui {

namespace {

/// Dear ImGui's context and its GLFW and OpenGL 3 backends for the editor's window, and the teardown of everything
/// that holds GL objects while the window's context is still current: made after the window and the renderers,
/// it ends before the window goes, on every way out of runEditor.
class ImGuiSession {
public:
    explicit ImGuiSession(Editor& e)
        : m_editor(e)
        , m_iniPath((settingsFolder() / "imgui.ini").string())
    {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        std::error_code ec;
        std::filesystem::create_directories(settingsFolder(), ec);
        ImGui::GetIO().IniFilename = m_iniPath.c_str(); // ImGui keeps the pointer
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForOpenGL(e.window, true);
        ImGui_ImplOpenGL3_Init("#version 330 core");
        e.input.install(e.window); // in front of ImGui's key, character and mouse-button callbacks
    }
    ~ImGuiSession()
    {
        // The renderers hold GL objects: release them while the context is current, before the window goes.
        m_editor.pictures.resultRenderer.reset();
        m_editor.pictures.sourceRenderer.reset();
        m_editor.input.uninstall(m_editor.window);
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    ImGuiSession(const ImGuiSession&) = delete;
    ImGuiSession& operator=(const ImGuiSession&) = delete;

private:
    Editor& m_editor;
    std::string m_iniPath;
};

/// One frame's panels, tiled over the window: features left, canvas, properties right, timeline and status below.
void drawFrame(Editor& e)
{
    // Undo can take an image away: keep the shown one valid before any panel indexes with it.
    e.canvas.sourceImage =
        std::clamp(e.canvas.sourceImage, 0, std::max(static_cast<int>(e.doc.project().images.size()) - 1, 0));
    settleNumericFields(e); // before a shortcut (Ctrl+Z) acts on the history
    handleShortcuts(e);
    drawMenuBar(e);
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    const float menu = ImGui::GetFrameHeight();
    const float status = ImGui::GetFrameHeight() + 6.0f;
    const Vec2 origin(vp->Pos.x, vp->Pos.y + menu);
    const double timeline = std::clamp(vp->Size.y * 0.25, 120.0, 260.0);
    const Vec2 size(vp->Size.x, std::max(vp->Size.y - menu - status - timeline, 100.0));
    const double left = 250.0;
    const double right = 330.0;
    drawFeaturesPanel(e, origin, Vec2(left, size.y));
    drawCanvasPanel(e, origin + Vec2(left, 0.0), Vec2(std::max(size.x - left - right, 100.0), size.y));
    drawPropertiesPanel(e, origin + Vec2(size.x - right, 0.0), Vec2(right, size.y));
    drawTimelinePanel(e, Vec2(origin.x, origin.y + size.y), Vec2(size.x, timeline));
    drawStatusBar(e, Vec2(origin.x, origin.y + size.y + timeline), Vec2(size.x, status));
    drawFileBrowser(e);
    drawExportDialog(e);
    drawShortcutsWindow(e);
    drawPrompts(e);
    logFrame(e);
}

/// Before ImGui draws: the default framebuffer (GlRenderer::draw leaves its own bound), cleared to the window
/// colour, since the panels draw no background of their own.
void prepareDefaultFramebuffer(int width, int height)
{
    const ImVec4 bg = panelBackground(ImVec4(0.12f, 0.12f, 0.13f, 1.0f));
    display::bindDefaultFramebuffer(width, height, bg.x, bg.y, bg.z);
}

/// "name.simplicia.json* - Simplicia": the file and whether it has unsaved changes.
void updateTitle(Editor& e)
{
    const std::string name = e.doc.path().empty() ? std::string("untitled") : e.doc.path().filename().string();
    const std::string title = name + (e.doc.dirty() ? "*" : "") + " - Simplicia";
    if (title != e.title) {
        e.title = title;
        glfwSetWindowTitle(e.window, title.c_str());
    }
}

void handleDrops(Editor& e)
{
    const std::vector<std::string> dropped = e.input.takeDroppedFiles();
    if (dropped.empty()) {
        return;
    }
    // Images dropped on a project join it (a morph); a project file, or images on an empty editor, open instead.
    if (!isProjectFile(dropped.front()) && !e.doc.project().images.empty()) {
        for (const std::string& path : dropped) {
            addImageFile(e, path);
        }
        return;
    }
    requestOpen(e, std::vector<std::filesystem::path>(dropped.begin(), dropped.end()));
}

/// SIMPLICIA_FRAME_LOG=PATH: one line per frame, for bench/editor_drag.sh (tab-separated: wall ms since start,
/// dragging 0/1, frame, pictures (field + upload + draw of the warp), ui, present, field, upload, draw, ImGui's draw
/// within present (waited for with display::finish, only when logging), in ms; ImGui's vertex and draw-list counts).
class FrameLog {
public:
    FrameLog()
    {
        const char* path = std::getenv("SIMPLICIA_FRAME_LOG");
        if (path == nullptr || *path == '\0') {
            return;
        }
        m_file = std::fopen(path, "w");
        if (m_file == nullptr) {
            std::fprintf(stderr, "simplicia: SIMPLICIA_FRAME_LOG: cannot write %s: %s\n", path, std::strerror(errno));
            return;
        }
        std::setvbuf(m_file, nullptr, _IOLBF, 0); // whole lines, even if the process is killed
        std::fprintf(m_file, "t\tdrag\tframe\tpictures\tui\tpresent\tfield\tupload\tdraw\timgui\tvertices\tlists\n");
    }
    ~FrameLog()
    {
        if (m_file != nullptr) {
            std::fclose(m_file);
        }
    }
    FrameLog(const FrameLog&) = delete;
    FrameLog& operator=(const FrameLog&) = delete;

    bool on() const { return m_file != nullptr; }

    /// One frame's line; `drew`: the result was drawn this frame (else its timings are those of an earlier one).
    void write(const Editor& e, bool dragging, bool drew, double imguiMs)
    {
        if (m_file == nullptr) {
            return;
        }
        const ImDrawData* dd = ImGui::GetDrawData();
        std::fprintf(m_file, "%.2f\t%d\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%d\t%d\n", msSince(m_start),
                     dragging ? 1 : 0, e.frameMs, drew ? e.pictures.warpMs : 0.0, e.uiMs, e.presentMs,
                     drew ? e.pictures.timings.grid : 0.0, drew ? e.pictures.timings.upload : 0.0,
                     drew ? e.pictures.timings.draw : 0.0, imguiMs, dd->TotalVtxCount, dd->CmdListsCount);
    }

private:
    std::FILE* m_file = nullptr;
    Clock::time_point m_start = Clock::now();
};

/// Waits for input, or polls while something moves (a drag, a pan, queued input, a capture, playback).
void waitForEvents(Editor& e, WindowContext& window)
{
    if (e.canvas.drag || e.canvas.panning || !e.options.captureResult.empty() || e.input.pending()) {
        glfwPollEvents();
    } else if (e.timeline.playing) {
        glfwWaitEventsTimeout(0.25 / std::max(e.doc.project().fps, 4.0)); // wake for the next frame
    } else {
        glfwWaitEventsTimeout(0.05); // idle: do not spin a shared CPU
    }
    if (window.shouldClose()) {
        glfwSetWindowShouldClose(window.window(), GLFW_FALSE);
        requestQuit(e);
    }
}

/// The frame's ImGui panels; an exception from one of them becomes the error popup, not the end of the editor.
void buildPanels(Editor& e, WindowContext& window)
{
    e.input.deliver(window.window(), ImGui::GetIO().WantTextInput);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    e.input.placeMouseForPress();
    ImGui::NewFrame();
    const auto uiStart = Clock::now();
    try {
        drawFrame(e);
    } catch (const std::exception& ex) {
        ImGui::ErrorCheckEndFrameRecover(nullptr, nullptr);
        showError(e, std::string("Internal error: ") + ex.what());
    } catch (...) {
        ImGui::ErrorCheckEndFrameRecover(nullptr, nullptr);
        showError(e, "Internal error");
    }
    e.uiMs = msSince(uiStart);
}

/// ImGui's draw into the default framebuffer and the swap. Returns ImGui's draw time when `waitForDraw` (the frame
/// log splits present into ImGui's draw, waited for with display::finish, and the swap), else 0.
double present(WindowContext& window, Clock::time_point presentStart, bool waitForDraw)
{
    ImGui::Render();
    int fbWidth = 0;
    int fbHeight = 0;
    window.framebufferSize(fbWidth, fbHeight);
    prepareDefaultFramebuffer(fbWidth, fbHeight);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    double imguiMs = 0.0;
    if (waitForDraw) {
        display::finish();
        imguiMs = msSince(presentStart);
    }
    window.swapBuffers();
    return imguiMs;
}

/// --capture-result: once the result is drawn, writes it and returns the exit status (0, or 2 when it cannot be
/// had); nullopt while it is not drawn yet, or without the option.
std::optional<int> captureResultDone(Editor& e)
{
    if (e.options.captureResult.empty()) {
        return std::nullopt;
    }
    if (e.pictures.images && e.pictures.renderedProject) {
        auto ok = writeCapture(e, e.options.captureResult);
        if (!ok) {
            std::fprintf(stderr, "simplicia: --capture-result: %s\n", ok.error().message.c_str());
            return 2;
        }
        return 0;
    }
    if (!e.error.empty()) {
        std::fprintf(stderr, "simplicia: --capture-result: %s\n", e.error.c_str());
        return 2;
    }
    return std::nullopt;
}

int runLoop(Editor& e, WindowContext& window)
{
    FrameLog frameLog;
    // SIMPLICIA_TEST_FRAME_MS: every frame takes at least this long (a test of input at slow frame rates).
    const char* slowFrames = std::getenv("SIMPLICIA_TEST_FRAME_MS");
    const double minFrameMs = slowFrames != nullptr ? std::max(std::atof(slowFrames), 0.0) : 0.0;
    while (!e.quit) {
        const auto loopFrameStart = Clock::now();
        waitForEvents(e, window);
        handleDrops(e);
        pollFaceDetection(e);
        updatePlayback(e);
        autosave(e);
        const auto frameStart = Clock::now();
        const bool dragging = e.canvas.drag.has_value();
        const std::uint64_t drawsBefore = e.pictures.resultDraws;
        try {
            refreshPictures(e);
        } catch (const std::exception& ex) {
            showError(e, std::string("Internal error while drawing: ") + ex.what());
        }
        buildPanels(e, window);
        const auto presentStart = Clock::now();
        const double imguiMs = present(window, presentStart, frameLog.on());
        if (minFrameMs > 0.0) {
            const double left = minFrameMs - msSince(loopFrameStart);
            if (left > 0.0) {
                std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(left));
            }
        }
        e.presentMs = msSince(presentStart);
        e.frameMs = msSince(frameStart); // the work of one frame, without the wait for events
        frameLog.write(e, dragging, e.pictures.resultDraws != drawsBefore, imguiMs);
        updateTitle(e);
        if (const std::optional<int> status = captureResultDone(e)) {
            stopFaceDetection(e);
            return *status;
        }
    }
    stopFaceDetection(e); // a tracking still running is cancelled and joined while the window is there
    int w = 0;
    int h = 0;
    glfwGetWindowSize(window.window(), &w, &h);
    if (w > 0 && h > 0) {
        e.settings.windowWidth = w;
        e.settings.windowHeight = h;
    }
    saveSettings(e.settings);
    return 0;
}

/// What the command line asked to open: one project or image, or several images as a new project (a morph); and,
/// without a project file, a never-saved project's autosave to offer. False when --capture-result cannot go on.
bool openStartInputs(Editor& e)
{
    const EditorOptions& options = e.options;
    if (options.inputs.size() == 1) {
        if (!openPath(e, options.inputs.front()) && !options.captureResult.empty()) {
            return false;
        }
    } else if (options.inputs.size() > 1) {
        std::vector<std::filesystem::path> paths(options.inputs.begin(), options.inputs.end());
        auto project = projectFromFiles(paths);
        if (!project) {
            showError(e, project.error().message);
            if (!options.captureResult.empty()) {
                return false;
            }
        } else {
            e.doc = Document(std::move(*project), {});
            resetEditing(e);
        }
    }
    // A never-saved project from a session that did not end (its autosave is untitled.simplicia.json) is
    // offered when this start has no project file either.
    if (e.doc.path().empty() && options.captureResult.empty()) {
        e.recovery.offer = readRecovery(recoveryPath({}), {}, Project{});
        e.recovery.promptPending = e.recovery.offer.has_value();
    }
    return true;
}

} // namespace

int runEditor(const EditorOptions& options)
{
    try {
        Editor e;
        e.options = options;
        e.settings = loadSettings();
        WindowOptions wo;
        wo.width = options.width > 0 ? options.width : e.settings.windowWidth;
        wo.height = options.height > 0 ? options.height : e.settings.windowHeight;
        wo.title = "Simplicia";
        wo.vsync = true;
        auto window = WindowContext::create(wo);
        if (!window) {
            std::fprintf(stderr, "simplicia: edit: %s\n", window.error().message.c_str());
            return 2;
        }
        e.window = window->window();
        auto result = GlRenderer::createInCurrentContext(GlOptions{true, kResultMsaa});
        auto source = GlRenderer::createInCurrentContext(GlOptions{true, 0});
        if (!result || !source) {
            std::fprintf(stderr, "simplicia: edit: %s\n", (!result ? result.error() : source.error()).message.c_str());
            return 2;
        }
        e.pictures.resultRenderer = std::move(*result);
        e.pictures.sourceRenderer = std::move(*source);
        const ImGuiSession session(e);
        if (!openStartInputs(e)) {
            return 2;
        }
        return runLoop(e, *window);
    } catch (const std::exception& ex) {
        std::fprintf(stderr, "simplicia: edit: internal error: %s\n", ex.what());
        return 1;
    }
}

} // namespace simplicia::ui
