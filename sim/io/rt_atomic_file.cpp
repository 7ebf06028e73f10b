// rt_atomic_file.cpp - checked temporary-file-then-rename writes (see
// rt_atomic_file.h).
#include "rt_atomic_file.h"

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rtsim {

namespace {

// The temporary file's name while it exists; empty otherwise.
char g_in_progress[4096];
volatile std::sig_atomic_t g_active = 0;

std::string parent_dir(const std::string &path)
{
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

const char *atomic_file_in_progress() { return g_active ? g_in_progress : nullptr; }

std::string write_file_atomic(const std::string &path, const void *data, size_t size)
{
    const std::string head = "cannot write " + path + ": ";
    if (path.empty()) return "cannot write an empty path";
    const std::string tmpl = path + ".tmp.XXXXXX";
    if (tmpl.size() >= sizeof g_in_progress) return head + std::strerror(ENAMETOOLONG);
    std::memcpy(g_in_progress, tmpl.c_str(), tmpl.size() + 1);
    g_active = 1;
    const int fd = ::mkstemp(g_in_progress);
    if (fd < 0) {
        const int e = errno;
        g_active = 0;
        return head + std::strerror(e);
    }
    const std::string tmp(g_in_progress);
    bool open = true;
    auto fail = [&](int e, const char *what) {
        if (open) ::close(fd);
        ::unlink(tmp.c_str());
        g_active = 0;
        return head + what + std::strerror(e);
    };
    const char *p = static_cast<const char *>(data);
    size_t off = 0;
    while (off < size) {
        const ssize_t n = ::write(fd, p + off, size - off);
        if (n < 0) {
            if (errno == EINTR) continue;
            return fail(errno, "");
        }
        if (n == 0) return fail(EIO, "write returned 0: ");
        off += (size_t)n;
    }
    // mkstemp creates the file 0600; give it what open(O_CREAT, 0666) would.
    const mode_t mask = ::umask(022);
    ::umask(mask);
    if (::fchmod(fd, 0666 & ~mask) != 0) return fail(errno, "");
    struct stat st;
    if (::fstat(fd, &st) != 0) return fail(errno, "");
    if ((uint64_t)st.st_size != (uint64_t)size)
        return fail(EIO, ("the file holds " + std::to_string((uint64_t)st.st_size) + " of " +
                          std::to_string(size) + " bytes: ").c_str());
    if (::fsync(fd) != 0) return fail(errno, "fsync: ");
    open = false;
    if (::close(fd) != 0) return fail(errno, "close: ");
    if (::rename(tmp.c_str(), path.c_str()) != 0) return fail(errno, "rename: ");
    g_active = 0;
    // The rename is on disk only once the directory is.
    const int dfd = ::open(parent_dir(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) return head + "cannot open its directory to sync it: " + std::strerror(errno);
    const int rc = ::fsync(dfd), e = errno;
    ::close(dfd);
    // Some file systems cannot sync a directory (EINVAL); that is no failure of the write.
    if (rc != 0 && e != EINVAL) return head + "fsync of its directory: " + std::strerror(e);
    return "";
}

}  // namespace rtsim
