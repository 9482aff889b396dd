#include "app/stale_temp.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <system_error>

namespace simplicia::app {

bool parseTemporaryName(const std::string& fileName, long& pid)
{
    static const std::string kMarker = ".simplicia-tmp-";
    if (fileName.size() < 2 || fileName[0] != '.') {
        return false;
    }
    const std::size_t at = fileName.rfind(kMarker);
    if (at == std::string::npos || at < 2) {
        return false; // no marker, or no NAME between the dot and the marker
    }
    std::size_t i = at + kMarker.size();
    const std::size_t digits = i;
    long value = 0;
    while (i < fileName.size() && fileName[i] >= '0' && fileName[i] <= '9') {
        if (value > 100000000L) {
            return false; // longer than any process id
        }
        value = value * 10 + (fileName[i] - '0');
        ++i;
    }
    if (i == digits || value <= 0) {
        return false;
    }
    if (i < fileName.size()) {
        // Only an extension may follow: ".EXT" with no further dot.
        if (fileName[i] != '.' || i + 1 == fileName.size() || fileName.find('.', i + 1) != std::string::npos) {
            return false;
        }
    }
    pid = value;
    return true;
}

int removeStaleTemporaries(const std::filesystem::path& folder)
{
    std::error_code ec;
    const std::filesystem::path dir = folder.empty() ? std::filesystem::path(".") : folder;
    std::filesystem::directory_iterator it(dir, ec);
    if (ec) {
        return 0;
    }
    const long self = static_cast<long>(::getpid());
    int removed = 0;
    for (; it != std::filesystem::directory_iterator(); it.increment(ec)) {
        if (ec) {
            break;
        }
        long pid = 0;
        if (!parseTemporaryName(it->path().filename().string(), pid) || pid == self) {
            continue;
        }
        if (!it->is_regular_file(ec) || ec) {
            continue;
        }
        if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) {
            continue; // alive (or not ours to signal, EPERM): its owner may still be writing
        }
        if (std::filesystem::remove(it->path(), ec) && !ec) {
            ++removed;
        }
    }
    return removed;
}

} // namespace simplicia::app
