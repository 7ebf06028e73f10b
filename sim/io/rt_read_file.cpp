// rt_read_file.cpp - bounded reads of regular files (see rt_read_file.h).
#include "rt_read_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rtsim {

namespace {

const char *kind_of(mode_t mode)
{
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a file";
}

// Opens `path` non-blocking (a FIFO without a writer does not block) and
// checks it is a regular file of at most max_bytes. Returns "" with fd set,
// or the problem with the file closed.
std::string open_regular(const std::string &path, uint64_t max_bytes, int &fd, struct stat &st)
{
    fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return std::string("cannot open: ") + std::strerror(errno);
    std::string problem;
    if (::fstat(fd, &st) != 0)
        problem = std::string("cannot read: ") + std::strerror(errno);
    else if (S_ISDIR(st.st_mode))
        problem = "is a directory";
    else if (!S_ISREG(st.st_mode))
        problem = std::string("not a regular file (") + kind_of(st.st_mode) + ")";
    else if ((uint64_t)st.st_size > max_bytes)
        problem = "larger than the limit of " + std::to_string(max_bytes) + " bytes (" +
                  std::to_string((uint64_t)st.st_size) + " bytes)";
    if (!problem.empty()) ::close(fd);
    return problem;
}

}  // namespace

std::string check_regular_file(const std::string &path, uint64_t max_bytes)
{
    int fd;
    struct stat st;
    const std::string problem = open_regular(path, max_bytes, fd, st);
    if (problem.empty()) ::close(fd);
    return problem;
}

std::string read_regular_file(const std::string &path, uint64_t max_bytes, std::string &bytes)
{
    bytes.clear();
    int fd;
    struct stat st;
    if (std::string problem = open_regular(path, max_bytes, fd, st); !problem.empty()) return problem;
    // Reads straight into `bytes`, to the end rather than to st_size: the
    // file may have grown since, and the limit still holds.
    auto fail = [&](const std::string &why) {
        ::close(fd);
        bytes.clear();
        return why;
    };
    const std::string too_large = "larger than the limit of " + std::to_string(max_bytes) + " bytes";
    size_t have = 0;
    bytes.resize((size_t)st.st_size + 1);
    for (;;) {
        if (have == bytes.size()) {
            if (have > max_bytes) return fail(too_large);
            bytes.resize(std::min<uint64_t>(2 * (uint64_t)have, max_bytes + 1));
        }
        const ssize_t n = ::read(fd, &bytes[have], bytes.size() - have);
        if (n < 0) {
            if (errno == EINTR) continue;
            return fail(std::string("cannot read: ") + std::strerror(errno));
        }
        if (n == 0) break;
        have += (size_t)n;
    }
    if (have > max_bytes) return fail(too_large);
    bytes.resize(have);
    ::close(fd);
    return "";
}

}  // namespace rtsim
