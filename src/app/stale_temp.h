#pragma once
// Clearing the temporaries that a killed Simplicia left behind (issue 9). Every file Simplicia writes appears
// atomically: it is written to `.NAME.simplicia-tmp-PID.EXT` beside the target (tempPathFor) and renamed when
// complete. A SIGKILL leaves that temporary; a later run removes it, but only once process PID is gone.
#include <filesystem>
#include <string>

namespace simplicia::app {

/// True for a name of the form `.NAME.simplicia-tmp-PID` or `.NAME.simplicia-tmp-PID.EXT`; sets pid.
bool parseTemporaryName(const std::string& fileName, long& pid);

/// Removes from `folder` (not recursively) every Simplicia temporary whose process no longer exists (kill(PID, 0)
/// fails with ESRCH). A temporary of this process or of a live process is kept, as is anything not named like a
/// temporary. Errors (an unreadable folder, a file that cannot be removed) are ignored: the cleanup is a courtesy
/// and never stops a render. Returns the number of files removed.
int removeStaleTemporaries(const std::filesystem::path& folder);

} // namespace simplicia::app
