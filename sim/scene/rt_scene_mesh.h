// rt_scene_mesh.h - reads the triangles of a mesh file through assimp's C API
// (internal to the scene loader). Any format assimp reads works; OBJ, PLY
// and glTF 2.0 (.gltf with embedded or side buffers, .glb) are the ones the
// tests cover.
#ifndef RT_SCENE_MESH_H
#define RT_SCENE_MESH_H

#include <cstdint>
#include <string>
#include <vector>

#include "rt_scene_loader.h"

namespace rtsim {
namespace scene_mesh {

// Reads every triangle of every mesh in `file` with the file's node
// transforms applied (aiProcess_PreTransformVertices), polygons split into
// triangles (aiProcess_Triangulate), points and lines skipped. Appends 9
// floats per triangle (v0 xyz, v1 xyz, v2 xyz, as stored in the file) to
// `tris` unless the file holds more than max_tris triangles.
// Every file assimp opens for it (the mesh and the files it refers to) is
// read whole by read_regular_file() (sim/io/rt_read_file.h: regular files
// only, together at most kMeshMaxBytes) and parsed from memory; a PLY file is checked by
// check_ply() first.
// The import runs in a child process (fork) under `limits` (RLIMIT_CPU,
// RLIMIT_AS counted from this process's size, no core file, its stderr
// discarded) and sends the triangles back through a pipe; its death is
// one of the problems below.
// Returns "" on success, else the problem without the file name:
//   "<assimp's message>", "no triangles in the file",
//   "not a regular file (a FIFO)", "larger than the limit of N bytes (M bytes)",
//   "PLY header: ...", "PLY body: ...", "\"<other file>\": <its problem>",
//   "more than N triangles" (N = max_tris), "a vertex is not finite",
//   "the mesh reader ran out of its memory limit of N bytes",
//   "the mesh reader used up its N s of CPU time",
//   "the mesh reader crashed (signal 11, Segmentation fault)".
// `count` gets the file's triangle count in every case where it is known.
std::string read_mesh(const std::string &file, uint64_t max_tris, const MeshReaderLimits &limits,
                      std::vector<float> &tris, uint64_t &count);

}  // namespace scene_mesh
}  // namespace rtsim

#endif  // RT_SCENE_MESH_H
