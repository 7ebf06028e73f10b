// rt_read_file.h - the one way rtsim reads an input file (the scene JSON,
// mesh files and the files they refer to, a --config presets file): only
// regular files, so a FIFO or a device named as an input is refused instead
// of blocking or being read until memory runs out, and never more than a
// limit the caller gives.
#ifndef RT_READ_FILE_H
#define RT_READ_FILE_H

#include <cstdint>
#include <string>

namespace rtsim {

// Reads the whole of `path` into `bytes` if it is a regular file of at most
// max_bytes bytes. Returns "" or the problem, without the file name:
//   "cannot open: <errno text>", "is a directory",
//   "not a regular file (a FIFO)" (or a character device, a block device,
//   a socket), "larger than the limit of N bytes (M bytes)",
//   "cannot read: <errno text>".
// The file is opened non-blocking and checked with fstat before any read,
// so a FIFO without a writer does not block.
std::string read_regular_file(const std::string &path, uint64_t max_bytes, std::string &bytes);

// The same checks without the read (a command line checking its inputs
// early): "" or the problem, as above.
std::string check_regular_file(const std::string &path, uint64_t max_bytes);

}  // namespace rtsim

#endif  // RT_READ_FILE_H
