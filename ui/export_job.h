#pragma once
// The editor's export: the export library call (src/export/export.h), the one behind `simplicia render`, run on a
// worker thread on a copy of the project, so its bytes are those of `simplicia render` of the same project with
// the same options. Progress comes from the export's callback, Cancel sets the flag it checks between frames.
// No GL, no ImGui here (the export makes its own headless GL context on the worker thread).
#include "core/project.h"
#include "export/export.h"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

namespace simplicia::ui {

struct ExportRequest {
    std::filesystem::path output; ///< .mp4, .webm, .gif, DIR/frame_%04d.png, or a still (.png .jpg .tif .exr)
    int width = 0;                ///< 0: the canvas size
    int height = 0;
    double fps = 0.0; ///< 0: the project's
    int quality = 75;
    bool still = false; ///< one frame at `time`
    double time = 0.0;
};

/// The export options of a request: those `simplicia render` would be given for it (--size, --fps, --quality for
/// a clip; --time for a still), and quiet (the editor shows no notices).
ExportOptions exportOptions(const ExportRequest& request);

class ExportJob {
public:
    ExportJob() = default;
    ~ExportJob(); ///< cancels and waits
    ExportJob(const ExportJob&) = delete;
    ExportJob& operator=(const ExportJob&) = delete;

    /// Starts an export of a copy of `project` on the worker thread. False with `error` set when it cannot start
    /// (one is running); a project or request the export refuses is reported by result().
    bool start(const Project& project, const ExportRequest& request, std::string& error);
    void cancel();
    bool running() const { return m_running.load(); }
    /// Frames done and in all (0 / 0 until the export's first frame, and for a still), seconds since the start.
    std::int64_t done() const { return m_done.load(); }
    std::int64_t total() const { return m_total.load(); }
    double elapsed() const;
    /// After the job: empty on success, else what went wrong ("cancelled", or the export's one-line error).
    std::string result() const;
    bool finished() const { return m_finished.load(); }

private:
    void run(Project project, ExportOptions options);

    std::thread m_thread;
    std::atomic<bool> m_running{false};
    std::atomic<bool> m_finished{false};
    std::atomic<bool> m_cancel{false};
    std::atomic<std::int64_t> m_done{0};
    std::atomic<std::int64_t> m_total{0};
    double m_start = 0.0;
    mutable std::mutex m_mutex;
    std::string m_result;
};

} // namespace simplicia::ui
