#pragma once
// Files in and out. Every file Simplicia writes goes through AtomicFile (it appears complete or not at all), and
// every file it reads through InputFile (a regular file within its kind's size bound, never a device or a pipe
// unless the caller asks for one). docs/project-format.md lists the bounds.
#include "core/expected.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>

namespace simplicia {

// ---------------------------------------------------------------------------------------------------------------
// Writing

/// The temporary name beside `target` that an AtomicFile writes before renaming: it keeps the extension (so
/// writers can tell the format) and carries the process id, e.g. `out.png` -> `.out.simplicia-tmp-1234.png`.
std::filesystem::path tempPathFor(const std::filesystem::path& target);

/// True for a name of the form `.NAME.simplicia-tmp-PID` or `.NAME.simplicia-tmp-PID.EXT`; sets pid.
bool parseTemporaryName(const std::string& fileName, long& pid);

/// Removes from `folder` (not recursively) every Simplicia temporary whose process no longer exists (kill(PID, 0)
/// fails with ESRCH): what a killed run left behind. A temporary of this process or of a live process is kept, as
/// is anything not named like a temporary. Errors (an unreadable folder, a file that cannot be removed) are
/// ignored: the cleanup is a courtesy and never stops a write. Returns the number of files removed.
int removeStaleTemporaries(const std::filesystem::path& folder);

/// A file that appears at its target path complete or not at all. create() makes the temporary tempPathFor(target)
/// beside it; the bytes go there, through write() or through a library that opens temporary() by name (an
/// encoder); commit() flushes it to the disk (fsync), renames it over the target and flushes the folder. Until
/// then the target is untouched. Destroyed without a successful commit(), it removes the temporary. The new file
/// keeps the permissions of the file it replaces (else 0666 less the umask). Move-only.
///
/// Errors are one short phrase, "STEP: REASON" (STEP one of create, write, fsync, close, rename), for the caller
/// to put after the target's name; a full disk reads "write: No space left on device" (or fsync / close).
class AtomicFile {
public:
    static Expected<AtomicFile> create(const std::filesystem::path& target);

    AtomicFile(AtomicFile&& other) noexcept;
    AtomicFile& operator=(AtomicFile&& other) noexcept;
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    ~AtomicFile();

    const std::filesystem::path& target() const { return m_target; }
    const std::filesystem::path& temporary() const { return m_temporary; }

    /// Appends bytes to the temporary, checking every write.
    Expected<void> write(const void* data, std::size_t size);
    Expected<void> write(std::string_view text) { return write(text.data(), text.size()); }

    /// fsync, close, rename over the target, then fsync the folder (a failure of that last step loses nothing and
    /// is not reported). On failure the temporary is removed; either way the file is done with.
    Expected<void> commit();

    /// Closes and removes the temporary now, leaving the target as it was.
    void abandon();

private:
    AtomicFile(std::filesystem::path target, std::filesystem::path temporary, int fd);

    std::filesystem::path m_target;
    std::filesystem::path m_temporary;
    int m_fd = -1;
};

// ---------------------------------------------------------------------------------------------------------------
// Reading

/// What a file is read as: its name in messages and the largest size accepted.
struct InputKind {
    std::string_view noun; ///< "project file", "image", ...
    std::uintmax_t maxBytes = 0;
};

inline constexpr std::uintmax_t kMiB = std::uintmax_t{1} << 20;
inline constexpr std::uintmax_t kGiB = std::uintmax_t{1} << 30;

/// The inputs and their bounds. An image may be as large as the largest image Simplicia accepts (kMaxPixels)
/// stored uncompressed as 32-bit float RGBA, plus room for its metadata.
inline constexpr InputKind kProjectInput{"project file", 256 * kMiB};
inline constexpr InputKind kImageInput{"image", 4 * kGiB + 64 * kMiB};
inline constexpr InputKind kSettingsInput{"settings file", 1 * kMiB};
inline constexpr InputKind kAudioInput{"audio file", 4 * kGiB};
inline constexpr InputKind kModelInput{"face landmark model", 256 * kMiB};

/// Whether a pipe, a terminal or standard input is accepted. Only a caller that was asked for one explicitly (a
/// path of "-") passes Accepted: elsewhere a FIFO or a device such as /dev/zero would block or never end.
enum class Streams { Refused, Accepted };

/// An input opened for reading, checked before a byte is read: it exists, is not a folder, is a regular file
/// (unless streams are accepted) and is within its kind's bound. Opening never blocks, not even on a FIFO without a
/// writer. Move-only; closes the file when destroyed.
///
/// Errors are one line, "PATH: cannot read NOUN (REASON)", e.g. "x.png: cannot read image (it is a device, not a
/// regular file)" or "p.json: cannot read project file (No such file or directory)".
class InputFile {
public:
    /// `path` "-" is standard input when streams are accepted.
    static Expected<InputFile> open(const std::filesystem::path& path, const InputKind& kind,
                                    Streams streams = Streams::Refused);

    InputFile(InputFile&& other) noexcept;
    InputFile& operator=(InputFile&& other) noexcept;
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;
    ~InputFile();

    const std::filesystem::path& path() const { return m_path; }
    bool isStream() const { return m_stream; }
    /// Bytes in a regular file (0 for a stream).
    std::uintmax_t size() const { return m_size; }

    /// Up to `n` bytes from the start of the file (fewer when it is shorter); reading the rest afterwards still
    /// starts at the beginning.
    Expected<std::string> head(std::size_t n);
    /// Up to `n` bytes at `offset` of a regular file (a trailer, say), fewer at its end; for a stream, an error.
    Expected<std::string> readAt(std::uintmax_t offset, std::size_t n) const;
    /// The whole content; more than the kind's bound is an error (a stream is read until its end or its bound).
    Expected<std::string> readAll();

    /// The one-line error for this file: "PATH: cannot read NOUN (REASON)".
    Error error(const std::string& reason) const;

private:
    InputFile(std::filesystem::path path, const InputKind& kind, int fd, bool owned, bool stream, std::uintmax_t size);
    Expected<void> fill(std::size_t n);

    std::filesystem::path m_path;
    InputKind m_kind;
    int m_fd = -1;
    bool m_owned = false;
    bool m_stream = false;
    std::uintmax_t m_size = 0;
    std::string m_read; ///< bytes read so far from the start
    bool m_atEnd = false;
};

/// InputFile::open then readAll.
Expected<std::string> readInputFile(const std::filesystem::path& path, const InputKind& kind,
                                    Streams streams = Streams::Refused);

/// "1.5 GiB", "256 MiB", "12 KiB", "100 bytes": a size in a message.
std::string formatBytes(std::uintmax_t bytes);

// ---------------------------------------------------------------------------------------------------------------
// Libraries that print

/// Diverts the process's standard error (fd 2) into memory while alive, so that what a library prints there itself
/// (libpng's "libpng error: ..." line before the decoder returns its error) joins Simplicia's one-line message
/// instead of preceding it. One capture at a time in the process (a second waits); anything else the process
/// prints to stderr meanwhile is captured too, so keep the scope to the library call.
class StderrCapture {
public:
    StderrCapture();
    ~StderrCapture();
    StderrCapture(const StderrCapture&) = delete;
    StderrCapture& operator=(const StderrCapture&) = delete;

    /// Restores stderr and returns what was printed, as one line: lines joined with "; ", control characters
    /// dropped, cut at 300 characters. Later calls return "".
    std::string finish();

private:
    std::unique_lock<std::mutex> m_lock;
    int m_saved = -1;
    int m_capture = -1;
};

} // namespace simplicia
