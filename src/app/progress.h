#pragma once
// Progress of a long render on stderr: a redrawn bar on a terminal, plain periodic lines otherwise.
#include <chrono>
#include <cstdint>
#include <string>

namespace simplicia::app {

class Progress {
public:
    /// `what` names the work ("out.mp4"); nothing is printed when `quiet`.
    Progress(std::string what, std::int64_t total, bool quiet);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// `done` units of `total` are finished (a bar redraw at most every 100 ms; a line every 5 s off a terminal).
    void update(std::int64_t done);
    /// Ends the bar's line (after success, failure or cancel).
    void finish();

private:
    void draw(std::int64_t done, bool last);

    std::string m_what;
    std::int64_t m_total = 0;
    bool m_quiet = false;
    bool m_tty = false;
    bool m_open = false;
    std::chrono::steady_clock::time_point m_start;
    std::chrono::steady_clock::time_point m_lastDraw;
};

} // namespace simplicia::app
