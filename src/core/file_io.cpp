#include "core/file_io.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <system_error>
#include <utility>

namespace simplicia {

namespace {

std::string errnoText(int err)
{
    return std::error_code(err, std::generic_category()).message();
}

Error stepFailed(const char* step, int err)
{
    return Error{std::string(step) + ": " + errnoText(err)};
}

std::filesystem::path folderOf(const std::filesystem::path& file)
{
    return file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
}

} // namespace

std::filesystem::path tempPathFor(const std::filesystem::path& target)
{
    std::string name = "."; // built with += : GCC 12 at -O3 warns falsely (-Wrestrict) on "." + std::string
    name += target.stem().string();
    name += ".simplicia-tmp-";
    name += std::to_string(::getpid());
    name += target.extension().string();
    return target.parent_path() / name;
}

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

// ---------------------------------------------------------------------------------------------------------------
// AtomicFile

AtomicFile::AtomicFile(std::filesystem::path target, std::filesystem::path temporary, int fd)
    : m_target(std::move(target))
    , m_temporary(std::move(temporary))
    , m_fd(fd)
{}

Expected<AtomicFile> AtomicFile::create(const std::filesystem::path& target)
{
    std::filesystem::path temporary = tempPathFor(target);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
        return std::unexpected(stepFailed("create", errno));
    }
    // Keep the permissions of the file being replaced.
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
        (void)::fchmod(fd, st.st_mode & 07777);
    }
    return AtomicFile(target, std::move(temporary), fd);
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : m_target(std::move(other.m_target))
    , m_temporary(std::move(other.m_temporary))
    , m_fd(std::exchange(other.m_fd, -1))
{}

AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept
{
    if (this != &other) {
        abandon();
        m_target = std::move(other.m_target);
        m_temporary = std::move(other.m_temporary);
        m_fd = std::exchange(other.m_fd, -1);
    }
    return *this;
}

AtomicFile::~AtomicFile()
{
    abandon();
}

void AtomicFile::abandon()
{
    if (m_fd >= 0) {
        ::close(m_fd);
        ::unlink(m_temporary.c_str());
        m_fd = -1;
    }
}

Expected<void> AtomicFile::write(const void* data, std::size_t size)
{
    if (m_fd < 0) {
        return std::unexpected(Error{"write: the file is already closed"});
    }
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t left = size;
    while (left > 0) {
        const ssize_t n = ::write(m_fd, p, left);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            const int err = n < 0 ? errno : ENOSPC;
            abandon();
            return std::unexpected(stepFailed("write", err));
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return {};
}

Expected<void> AtomicFile::commit()
{
    if (m_fd < 0) {
        return std::unexpected(Error{"close: the file is already closed"});
    }
    if (::fsync(m_fd) != 0) {
        const int err = errno;
        abandon();
        return std::unexpected(stepFailed("fsync", err));
    }
    const int fd = std::exchange(m_fd, -1);
    if (::close(fd) != 0) {
        const int err = errno;
        ::unlink(m_temporary.c_str());
        return std::unexpected(stepFailed("close", err));
    }
    if (::rename(m_temporary.c_str(), m_target.c_str()) != 0) {
        const int err = errno;
        ::unlink(m_temporary.c_str());
        return std::unexpected(stepFailed("rename", err));
    }
    // Make the rename itself durable.
    const int dirFd = ::open(folderOf(m_target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dirFd >= 0) {
        (void)::fsync(dirFd);
        ::close(dirFd);
    }
    return {};
}

// ---------------------------------------------------------------------------------------------------------------
// InputFile

std::string formatBytes(std::uintmax_t bytes)
{
    char buf[64];
    const auto show = [&](double v, const char* unit) {
        if (v == static_cast<double>(static_cast<std::uintmax_t>(v))) {
            std::snprintf(buf, sizeof buf, "%.0f %s", v, unit);
        } else {
            std::snprintf(buf, sizeof buf, "%.1f %s", v, unit);
        }
    };
    if (bytes >= kGiB) {
        show(static_cast<double>(bytes) / static_cast<double>(kGiB), "GiB");
    } else if (bytes >= kMiB) {
        show(static_cast<double>(bytes) / static_cast<double>(kMiB), "MiB");
    } else if (bytes >= 1024) {
        show(static_cast<double>(bytes) / 1024.0, "KiB");
    } else {
        std::snprintf(buf, sizeof buf, "%ju bytes", bytes);
    }
    return buf;
}

InputFile::InputFile(std::filesystem::path path, const InputKind& kind, int fd, bool owned, bool stream,
                     std::uintmax_t size)
    : m_path(std::move(path))
    , m_kind(kind)
    , m_fd(fd)
    , m_owned(owned)
    , m_stream(stream)
    , m_size(size)
{}

InputFile::InputFile(InputFile&& other) noexcept
    : m_path(std::move(other.m_path))
    , m_kind(other.m_kind)
    , m_fd(std::exchange(other.m_fd, -1))
    , m_owned(std::exchange(other.m_owned, false))
    , m_stream(other.m_stream)
    , m_size(other.m_size)
    , m_read(std::move(other.m_read))
    , m_atEnd(other.m_atEnd)
{}

InputFile& InputFile::operator=(InputFile&& other) noexcept
{
    if (this != &other) {
        if (m_owned && m_fd >= 0) {
            ::close(m_fd);
        }
        m_path = std::move(other.m_path);
        m_kind = other.m_kind;
        m_fd = std::exchange(other.m_fd, -1);
        m_owned = std::exchange(other.m_owned, false);
        m_stream = other.m_stream;
        m_size = other.m_size;
        m_read = std::move(other.m_read);
        m_atEnd = other.m_atEnd;
    }
    return *this;
}

InputFile::~InputFile()
{
    if (m_owned && m_fd >= 0) {
        ::close(m_fd);
    }
}

Error InputFile::error(const std::string& reason) const
{
    return Error{m_path.string() + ": cannot read " + std::string(m_kind.noun) + " (" + reason + ")"};
}

namespace {

const char* fileTypeName(mode_t mode)
{
    if (S_ISFIFO(mode)) {
        return "a named pipe";
    }
    if (S_ISCHR(mode) || S_ISBLK(mode)) {
        return "a device";
    }
    if (S_ISSOCK(mode)) {
        return "a socket";
    }
    return "not a regular file";
}

} // namespace

Expected<InputFile> InputFile::open(const std::filesystem::path& path, const InputKind& kind, Streams streams)
{
    const bool accept = streams == Streams::Accepted;
    if (accept && path == "-") {
        return InputFile(path, kind, STDIN_FILENO, false, true, 0);
    }
    const auto failWith = [&](const std::string& reason) {
        return std::unexpected(InputFile(path, kind, -1, false, false, 0).error(reason));
    };
    // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
    int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        return failWith(errno == EISDIR ? "it is a folder" : errnoText(errno));
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const int err = errno;
        ::close(fd);
        return failWith(errnoText(err));
    }
    if (S_ISDIR(st.st_mode)) {
        ::close(fd);
        return failWith("it is a folder");
    }
    if (!S_ISREG(st.st_mode)) {
        if (!accept) {
            ::close(fd);
            return failWith(std::string("it is ") + fileTypeName(st.st_mode) + ", not a regular file");
        }
        // Asked for: wait for the writer as a plain open would.
        ::close(fd);
        fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC);
        if (fd < 0) {
            return failWith(errnoText(errno));
        }
        return InputFile(path, kind, fd, true, true, 0);
    }
    const auto size = static_cast<std::uintmax_t>(st.st_size);
    if (size > kind.maxBytes) {
        ::close(fd);
        return failWith("it is " + formatBytes(size) + ", over the limit of " + formatBytes(kind.maxBytes));
    }
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) {
        (void)::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    }
    return InputFile(path, kind, fd, true, false, size);
}

Expected<void> InputFile::fill(std::size_t n)
{
    if (m_fd < 0) {
        return std::unexpected(error("the file is closed"));
    }
    char buffer[65536];
    while (m_read.size() < n && !m_atEnd) {
        const std::size_t want = std::min(sizeof buffer, n - m_read.size());
        const ssize_t got =
            m_stream ? ::read(m_fd, buffer, want) : ::pread(m_fd, buffer, want, static_cast<off_t>(m_read.size()));
        if (got < 0) {
            if (errno == EINTR) {
                continue;
            }
            return std::unexpected(error(errnoText(errno)));
        }
        if (got == 0) {
            m_atEnd = true;
            break;
        }
        m_read.append(buffer, static_cast<std::size_t>(got));
    }
    return {};
}

Expected<std::string> InputFile::head(std::size_t n)
{
    if (auto ok = fill(n); !ok) {
        return std::unexpected(ok.error());
    }
    return m_read.substr(0, std::min(n, m_read.size()));
}

Expected<std::string> InputFile::readAt(std::uintmax_t offset, std::size_t n) const
{
    if (m_stream || m_fd < 0) {
        return std::unexpected(error("it cannot be read at an offset"));
    }
    std::string out(n, '\0');
    std::size_t done = 0;
    while (done < n) {
        const ssize_t got = ::pread(m_fd, out.data() + done, n - done, static_cast<off_t>(offset + done));
        if (got < 0 && errno == EINTR) {
            continue;
        }
        if (got < 0) {
            return std::unexpected(error(errnoText(errno)));
        }
        if (got == 0) {
            break;
        }
        done += static_cast<std::size_t>(got);
    }
    out.resize(done);
    return out;
}

Expected<std::string> InputFile::readAll()
{
    // One byte over the bound tells a file that grew since open(), or a long stream, from one that fits.
    const std::uintmax_t limit = m_kind.maxBytes + 1;
    if (!m_stream) {
        m_read.reserve(static_cast<std::size_t>(std::min(m_size, m_kind.maxBytes)));
    }
    if (auto ok = fill(static_cast<std::size_t>(limit)); !ok) {
        return std::unexpected(ok.error());
    }
    if (m_read.size() > m_kind.maxBytes) {
        return std::unexpected(error("larger than the limit of " + formatBytes(m_kind.maxBytes)));
    }
    return std::move(m_read);
}

Expected<std::string> readInputFile(const std::filesystem::path& path, const InputKind& kind, Streams streams)
{
    auto file = InputFile::open(path, kind, streams);
    if (!file) {
        return std::unexpected(file.error());
    }
    return file->readAll();
}

// ---------------------------------------------------------------------------------------------------------------
// StderrCapture

namespace {

std::mutex& captureMutex()
{
    static std::mutex m;
    return m;
}

} // namespace

StderrCapture::StderrCapture()
    : m_lock(captureMutex())
{
    std::fflush(stderr);
    m_capture = ::memfd_create("simplicia-stderr", MFD_CLOEXEC);
    m_saved = ::dup(STDERR_FILENO);
    if (m_capture < 0 || m_saved < 0 || ::dup2(m_capture, STDERR_FILENO) < 0) {
        // Without a capture the library's line shows as before; nothing else changes.
        if (m_saved >= 0) {
            ::close(m_saved);
            m_saved = -1;
        }
        if (m_capture >= 0) {
            ::close(m_capture);
            m_capture = -1;
        }
    }
}

StderrCapture::~StderrCapture()
{
    finish();
}

std::string StderrCapture::finish()
{
    if (m_saved < 0) {
        return {};
    }
    std::fflush(stderr);
    ::dup2(m_saved, STDERR_FILENO);
    ::close(m_saved);
    m_saved = -1;
    std::string raw;
    char buffer[4096];
    for (off_t at = 0; raw.size() < 65536;) {
        const ssize_t n = ::pread(m_capture, buffer, sizeof buffer, at);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            break;
        }
        raw.append(buffer, static_cast<std::size_t>(n));
        at += n;
    }
    ::close(m_capture);
    m_capture = -1;
    if (m_lock.owns_lock()) {
        m_lock.unlock();
    }
    std::string line;
    bool pendingSeparator = false;
    for (const char c : raw) {
        if (c == '\n' || c == '\r') {
            pendingSeparator = !line.empty();
            continue;
        }
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            continue;
        }
        if (pendingSeparator) {
            line += "; ";
            pendingSeparator = false;
        }
        line += c;
    }
    if (line.size() > 300) {
        line.resize(297);
        line += "...";
    }
    return line;
}

} // namespace simplicia
