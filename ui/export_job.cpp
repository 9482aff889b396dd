#include "ui/export_job.h"

#include <chrono>
#include <utility>

namespace simplicia::ui {

namespace {

double nowSeconds()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

} // namespace

ExportOptions exportOptions(const ExportRequest& request)
{
    ExportOptions o;
    o.output = request.output.string();
    if (request.width > 0 && request.height > 0) {
        o.size = std::to_string(request.width) + "x" + std::to_string(request.height);
    }
    if (request.still) {
        o.time = request.time;
    } else {
        if (request.fps > 0.0) {
            o.fps = request.fps;
        }
        o.quality = request.quality;
    }
    o.quiet = true;
    return o;
}

ExportJob::~ExportJob()
{
    cancel();
    if (m_thread.joinable()) {
        m_thread.join();
    }
}

double ExportJob::elapsed() const
{
    return m_start > 0.0 ? nowSeconds() - m_start : 0.0;
}

std::string ExportJob::result() const
{
    std::lock_guard lock(m_mutex);
    return m_result;
}

void ExportJob::cancel()
{
    m_cancel = true;
}

bool ExportJob::start(const Project& project, const ExportRequest& request, std::string& error)
{
    if (m_running) {
        error = "an export is running";
        return false;
    }
    if (m_thread.joinable()) {
        m_thread.join();
    }
    m_cancel = false;
    m_finished = false;
    m_done = 0;
    m_total = 0;
    {
        std::lock_guard lock(m_mutex);
        m_result.clear();
    }
    m_start = nowSeconds();
    m_running = true;
    m_thread = std::thread([this, copy = project, options = exportOptions(request)]() mutable {
        run(std::move(copy), std::move(options));
    });
    return true;
}

void ExportJob::run(Project project, ExportOptions options)
{
    std::string result;
    auto plan = planExport(std::move(project), "the project", std::move(options));
    if (!plan) {
        result = plan.error().message;
    } else {
        ExportCallbacks callbacks;
        callbacks.cancel = &m_cancel;
        callbacks.progress = [this](std::int64_t done, std::int64_t total) {
            m_total = total;
            m_done = done;
        };
        const auto outcome = runExport(*plan, callbacks);
        if (!outcome) {
            result = outcome.error().message;
        } else if (*outcome == ExportOutcome::Cancelled) {
            result = "cancelled";
        }
    }
    if (m_cancel) {
        result = "cancelled"; // also when asked after the last frame was written: the user asked to stop
    }
    {
        std::lock_guard lock(m_mutex);
        m_result = result;
    }
    m_running = false;
    m_finished = true;
}

} // namespace simplicia::ui
