#include "ui/export_job.h"

#include "ui/recovery.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace simplicia::ui {

namespace {

double nowSeconds()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The last "N/M frames" in `text`.
bool parseProgress(const std::string& text, std::int64_t& done, std::int64_t& total)
{
    const std::size_t at = text.rfind(" frames");
    if (at == std::string::npos) {
        return false;
    }
    std::size_t begin = at;
    while (begin > 0 && (std::isdigit(static_cast<unsigned char>(text[begin - 1])) != 0 || text[begin - 1] == '/')) {
        --begin;
    }
    long long d = 0;
    long long t = 0;
    if (std::sscanf(text.c_str() + begin, "%lld/%lld", &d, &t) == 2 && t > 0) {
        done = d;
        total = t;
        return true;
    }
    return false;
}

} // namespace

std::vector<std::string> renderArguments(const std::filesystem::path& snapshot, const ExportRequest& request)
{
    std::vector<std::string> args = {"render", snapshot.string(), "-o", request.output.string()};
    if (request.width > 0 && request.height > 0) {
        args.push_back("--size");
        args.push_back(std::to_string(request.width) + "x" + std::to_string(request.height));
    }
    if (request.still) {
        char t[64];
        std::snprintf(t, sizeof t, "%.17g", request.time);
        args.push_back("--time");
        args.push_back(t);
        return args;
    }
    if (request.fps > 0.0) {
        char f[64];
        std::snprintf(f, sizeof f, "%.17g", request.fps);
        args.push_back("--fps");
        args.push_back(f);
    }
    args.push_back("--quality");
    args.push_back(std::to_string(request.quality));
    return args;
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
    if (const pid_t pid = m_pid.load(); pid > 0 && m_running) {
        ::kill(pid, SIGTERM);
    }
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
    m_snapshot = recoveryFolder().parent_path() / ("export-" + std::to_string(::getpid()) + ".simplicia.json");
    if (auto ok = writeRecovery(project, m_snapshot); !ok) {
        error = "cannot write the snapshot: " + ok.error().message;
        return false;
    }
    const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) {
        error = std::string("cannot open a pseudo-terminal: ") + std::strerror(errno);
        if (master >= 0) {
            ::close(master);
        }
        return false;
    }
    const char* slave = ::ptsname(master);
    std::vector<std::string> args = renderArguments(m_snapshot, request);
    std::vector<char*> argv;
    std::string exe = "/proc/self/exe";
    argv.push_back(exe.data());
    for (std::string& a : args) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, slave, O_RDWR | O_NOCTTY, 0);
    posix_spawn_file_actions_addclose(&actions, master);
    pid_t pid = 0;
    const int rc = ::posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
        ::close(master);
        error = std::string("cannot start simplicia render: ") + std::strerror(rc);
        return false;
    }
    m_pid = pid;
    m_start = nowSeconds();
    m_running = true;
    m_thread = std::thread([this, master] { run(master); });
    return true;
}

void ExportJob::run(int master)
{
    std::string text;
    std::string lastLine;
    char buf[4096];
    for (;;) {
        const ssize_t n = ::read(master, buf, sizeof buf);
        if (n <= 0) {
            if (n < 0 && errno == EINTR) {
                continue;
            }
            break; // EIO: the child closed the terminal
        }
        text.append(buf, static_cast<std::size_t>(n));
        std::int64_t d = 0;
        std::int64_t t = 0;
        if (parseProgress(text, d, t)) {
            m_total = t;
            m_done = d;
        }
        // Keep the tail: the last complete line, for an error message.
        const std::size_t nl = text.find_last_of("\r\n");
        if (nl != std::string::npos) {
            const std::size_t prev = text.find_last_of("\r\n", nl == 0 ? 0 : nl - 1);
            const std::string line = text.substr(prev == std::string::npos ? 0 : prev + 1,
                                                 nl - (prev == std::string::npos ? 0 : prev + 1));
            if (!line.empty()) {
                lastLine = line;
            }
        }
        if (text.size() > 65536) {
            text.erase(0, text.size() - 4096);
        }
    }
    ::close(master);
    int status = 0;
    const pid_t pid = m_pid.load();
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    std::error_code ec;
    std::filesystem::remove(m_snapshot, ec);
    std::string result;
    if (m_cancel) {
        result = "cancelled";
    } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        result = lastLine.empty() ? std::string("simplicia render failed") : lastLine;
    } else if (m_total > 0) {
        m_done = m_total.load();
    }
    {
        std::lock_guard lock(m_mutex);
        m_result = result;
    }
    m_pid = 0;
    m_running = false;
    m_finished = true;
}

} // namespace simplicia::ui
