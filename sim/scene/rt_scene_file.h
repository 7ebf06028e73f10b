// rt_scene_file.h - bounded reads of the scene loader's input files
// (internal): the scene JSON, mesh files and the files they refer to.
// Only regular files are read, so a FIFO or a device named as a scene or a
// mesh is refused instead of blocking or being read until memory runs out,
// and every read stops at a limit the caller gives.
#ifndef RT_SCENE_FILE_H
#define RT_SCENE_FILE_H

#include <cstdint>
#include <string>

namespace rtsim {
namespace scene_file {

// The largest scene JSON file the loader reads (64 MiB).
constexpr uint64_t kSceneMaxBytes = 64ull << 20;
// The most bytes the loader reads for one mesh shape: the mesh file and
// the files it refers to (an OBJ's .mtl, a glTF's buffers), 1 GiB.
constexpr uint64_t kMeshMaxBytes = 1ull << 30;

// Reads the whole of `path` into `bytes` if it is a regular file of at most
// max_bytes bytes. Returns "" or the problem, without the file name:
//   "cannot open: <errno text>", "is a directory",
//   "not a regular file (a FIFO)" (or a character device, a block device,
//   a socket), "larger than the limit of N bytes (M bytes)",
//   "cannot read: <errno text>".
// The file is opened non-blocking and checked with fstat before any read,
// so a FIFO without a writer does not block.
std::string read_regular_file(const std::string &path, uint64_t max_bytes, std::string &bytes);

}  // namespace scene_file
}  // namespace rtsim

#endif  // RT_SCENE_FILE_H
