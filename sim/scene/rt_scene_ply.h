// rt_scene_ply.h - a structural check of PLY files before assimp parses them
// (internal to the scene loader). Assimp's PLY reader trusts the file: a
// header claiming more entries than the file holds makes it allocate
// without bound, a header without end_header makes it loop, and a
// truncated body or a face index past the vertices crashes it. check_ply()
// reads the header and walks the body, so that assimp only sees files
// whose every entry is present and whose faces index existing vertices.
#ifndef RT_SCENE_PLY_H
#define RT_SCENE_PLY_H

#include <cstdint>
#include <string>

namespace rtsim {
namespace scene_ply {

// end_header must come within this many bytes of the start of the file.
constexpr size_t kPlyMaxHeaderBytes = 64 * 1024;

// True for the bytes assimp reads as a PLY file, whatever the file's name:
// they begin with "ply" in any case.
bool looks_like_ply(const std::string &bytes);

// Checks the PLY file in `bytes`: the "ply" line, one "format ascii 1.0",
// "format binary_little_endian 1.0" or "format binary_big_endian 1.0" line,
// element and property lines of known types (comment and obj_info lines
// are skipped), end_header within kPlyMaxHeaderBytes; then that the body
// has room for every entry the header declares (at least the size of its
// fixed properties and list counts in binary, two bytes per value in
// ASCII), and, entry by entry, that every value and list is complete and
// that every face's vertex_indices (or vertex_index) list has at least one
// index and every index is below the vertex count. Returns "" or the first problem, one line
// starting "PLY ", e.g.
//   "PLY header: no end_header in the file's 200 bytes"
//   "PLY header: element vertex claims 500000000 entries, at least
//    6000000000 bytes, but the file has 150 bytes after the header"
//   "PLY body: the file ends in element face, entry 3"
std::string check_ply(const std::string &bytes);

}  // namespace scene_ply
}  // namespace rtsim

#endif  // RT_SCENE_PLY_H
