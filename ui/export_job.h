#pragma once
// Export by running `simplicia render` itself (this executable, /proc/self/exe) on a snapshot of the project, as a
// child process: its frames are those of `simplicia render` of the same project by construction. The child's
// stderr is a pseudo-terminal, so it reports progress every 0.1 s ("N/M frames"), which a worker thread parses.
// Cancel sends SIGTERM, which `simplicia render` handles between frames (removing a partial output). No GL, no ImGui.
#include "core/project.h"

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace simplicia::ui {

struct ExportRequest {
    std::filesystem::path output; ///< .mp4, .webm, .gif, DIR/frame_%04d.png, or a still (.png .jpg .tif .exr)
    int width = 0;                ///< 0: the canvas size
    int height = 0;
    double fps = 0.0;             ///< 0: the project's
    int quality = 75;
    bool still = false;           ///< one frame at `time`
    double time = 0.0;
};

/// The `simplicia render` arguments (after the executable) for a request on a snapshot file.
std::vector<std::string> renderArguments(const std::filesystem::path& snapshot, const ExportRequest& request);

class ExportJob {
public:
    ExportJob() = default;
    ~ExportJob(); ///< cancels and waits
    ExportJob(const ExportJob&) = delete;
    ExportJob& operator=(const ExportJob&) = delete;

    /// Starts an export of `project` (a copy is written to a snapshot file first). False with `error` set when it
    /// cannot start.
    bool start(const Project& project, const ExportRequest& request, std::string& error);
    void cancel();
    bool running() const { return m_running.load(); }
    /// Frames done and in all (0 / 0 until the child reports), seconds since the start.
    std::int64_t done() const { return m_done.load(); }
    std::int64_t total() const { return m_total.load(); }
    double elapsed() const;
    /// After the job: empty on success, else what went wrong ("cancelled", the child's last error line).
    std::string result() const;
    bool finished() const { return m_finished.load(); }

private:
    void run(int master);

    std::thread m_thread;
    std::atomic<bool> m_running{false};
    std::atomic<bool> m_finished{false};
    std::atomic<bool> m_cancel{false};
    std::atomic<std::int64_t> m_done{0};
    std::atomic<std::int64_t> m_total{0};
    std::atomic<pid_t> m_pid{0};
    double m_start = 0.0;
    mutable std::mutex m_mutex;
    std::string m_result;
    std::filesystem::path m_snapshot;
};

} // namespace simplicia::ui
