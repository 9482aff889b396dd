#include "app/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace simplicia::app {

namespace {

std::string clock(double seconds)
{
    const long s = std::max(0L, static_cast<long>(seconds + 0.5));
    char buf[32];
    if (s >= 3600) {
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
    }
    return buf;
}

} // namespace

Progress::Progress(std::string what, std::int64_t total, bool quiet)
    : m_what(std::move(what))
    , m_total(std::max<std::int64_t>(total, 1))
    , m_quiet(quiet)
    , m_tty(isatty(STDERR_FILENO) == 1)
    , m_start(std::chrono::steady_clock::now())
    , m_lastDraw(m_start)
{}

Progress::~Progress()
{
    finish();
}

void Progress::update(std::int64_t done)
{
    if (m_quiet) {
        return;
    }
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - m_lastDraw).count();
    const bool last = done >= m_total;
    if (!last && since < (m_tty ? 0.1 : 5.0)) {
        return;
    }
    m_lastDraw = now;
    draw(done, last);
}

void Progress::draw(std::int64_t done, bool last)
{
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    const double fps = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = fps > 0.0 ? static_cast<double>(m_total - done) / fps : 0.0;
    if (m_tty) {
        constexpr int kWidth = 30;
        const int fill = static_cast<int>(kWidth * done / m_total);
        std::string bar(static_cast<std::size_t>(fill), '#');
        bar.append(static_cast<std::size_t>(kWidth - fill), '.');
        std::fprintf(stderr, "\r%s [%s] %lld/%lld frames  %.1f fps  %s %s\x1b[K", m_what.c_str(), bar.c_str(),
                     static_cast<long long>(done), static_cast<long long>(m_total), fps, last ? "took" : "ETA",
                     clock(last ? elapsed : eta).c_str());
        m_open = true;
    } else {
        std::fprintf(stderr, "simplicia: %s: %lld/%lld frames, %.1f fps, %s %s\n", m_what.c_str(),
                     static_cast<long long>(done), static_cast<long long>(m_total), fps, last ? "took" : "ETA",
                     clock(last ? elapsed : eta).c_str());
        m_open = true;
    }
    std::fflush(stderr);
}

void Progress::finish()
{
    if (m_tty && m_open) {
        std::fputc('\n', stderr);
    }
    m_open = false;
    m_tty = false;
    m_quiet = true;
}

} // namespace simplicia::app
