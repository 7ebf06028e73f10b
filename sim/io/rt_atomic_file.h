// rt_atomic_file.h - the one way rtsim writes an output file (images,
// statistics, config.json): into a temporary file beside it, checked end to
// end, then renamed over the final name.
//
//   std::string e = rtsim::write_file_atomic("out/stats.txt", text.data(), text.size());
//   if (!e.empty()) ...   // "cannot write out/stats.txt: No space left on device"
//
// Steps, each checked: mkstemp of PATH.tmp.XXXXXX in the same directory;
// write() until every byte is written (short writes continue, EINTR
// retries); fchmod to 0666 minus the umask; fstat: the file holds exactly
// `size` bytes; fsync; close; rename over PATH; fsync of the directory.
// On a failure before the rename the temporary file is removed and PATH is
// untouched (the previous file, if any, stays as it was). A failing fsync
// of the directory after the rename is reported too: PATH then holds the
// new bytes, which may not be on disk yet.
#ifndef RT_ATOMIC_FILE_H
#define RT_ATOMIC_FILE_H

#include <cstddef>
#include <string>

namespace rtsim {

// Writes data[0, size) to `path` as above. Returns "" or one line,
// "cannot write PATH: REASON" (REASON the system's message for the step
// that failed, e.g. "File too large").
std::string write_file_atomic(const std::string &path, const void *data, size_t size);

// The temporary file being written right now, or nullptr. For a signal
// handler that must not leave it behind (async-signal-safe to read and to
// unlink(): it is a static buffer, set before the file is created and
// cleared after it is renamed or removed).
const char *atomic_file_in_progress();

}  // namespace rtsim

#endif  // RT_ATOMIC_FILE_H
