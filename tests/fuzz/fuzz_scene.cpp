// fuzz_scene.cpp - fuzz target for the scene loader (rtsim::load_scene): a
// scene JSON file and the mesh file it names.
//
// An input is a scene file, optionally followed by a line "#mesh#" and the
// bytes of a mesh file. The target writes the scene to <dir>/scene.json and
// the mesh bytes to <dir>/mesh.ply, mesh.obj, mesh.gltf, mesh.glb, mesh.mtl
// and mesh.bin (so a scene naming any of them, an OBJ naming mesh.mtl or a
// glTF naming mesh.bin reads them), in a directory of its own made once per
// process, then loads the scene (at most 2^20 triangles, a mesh reader of at
// most 10 s of CPU time). Besides a crash, hang or sanitizer report, it
// aborts when the loader breaks its contract (rt_scene_loader.h): an error
// must be one non-empty line and leave the scene empty; a loaded scene must
// have 9 finite floats and one material per triangle, each material index in
// range, each light's triangles inside the triangle list.
//
// Built by `make fuzz` with clang's libFuzzer, and by the sanitizers suite
// with gcc and fuzz_main.cpp, which feeds it the regression corpus.
// FUZZ_SCENE_VERBOSE=1 prints the loader's result for each input.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

#include "rt_scene_loader.h"
#include "rt_scene_ply.h"

namespace {

const char kMeshMark[] = "\n#mesh#\n";

std::string g_dir;

void put(const std::string &name, const uint8_t *p, size_t n)
{
    std::string path = g_dir + "/" + name;
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f || (n && std::fwrite(p, 1, n, f) != n) || std::fclose(f) != 0) {
        std::fprintf(stderr, "fuzz_scene: cannot write %s\n", path.c_str());
        std::abort();
    }
}

void fail(const char *what, const std::string &detail)
{
    std::fprintf(stderr, "fuzz_scene: loader contract broken: %s (%s)\n", what, detail.c_str());
    std::abort();
}

void remove_dir()
{
    static const char *const names[] = {"scene.json", "mesh.ply", "mesh.obj", "mesh.gltf",
                                        "mesh.glb", "mesh.mtl", "mesh.bin"};
    for (const char *n : names) ::unlink((g_dir + "/" + n).c_str());
    ::rmdir(g_dir.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (g_dir.empty()) {
        const char *tmp = std::getenv("TMPDIR");
        std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/rtsim_fuzz_XXXXXX";
        if (!::mkdtemp(&templ[0])) {
            std::perror("fuzz_scene: mkdtemp");
            std::abort();
        }
        g_dir = templ;
        std::atexit(remove_dir);
    }
    size_t scene_len = size;
    const uint8_t *mesh = nullptr;
    size_t mesh_len = 0;
    const size_t mark_len = sizeof kMeshMark - 1;
    for (size_t i = 0; i + mark_len <= size; i++) {
        if (std::memcmp(data + i, kMeshMark, mark_len) == 0) {
            scene_len = i;
            mesh = data + i + mark_len;
            mesh_len = size - i - mark_len;
            break;
        }
    }
    put("scene.json", data, scene_len);
    static const char *const mesh_names[] = {"mesh.ply", "mesh.obj", "mesh.gltf", "mesh.glb", "mesh.mtl",
                                             "mesh.bin"};
    for (const char *n : mesh_names) put(n, mesh, mesh_len);

    // The mesh reader runs in a child process, whose crashes the loader turns
    // into errors and whose coverage libFuzzer does not see: run the
    // loader's own PLY check on the mesh bytes here too, in this process.
    if (mesh) {
        const std::string bytes(reinterpret_cast<const char *>(mesh), mesh_len);
        rtsim::scene_ply::looks_like_ply(bytes);
        const std::string bad = rtsim::scene_ply::check_ply(bytes);
        if (bad.find('\n') != std::string::npos) fail("PLY check message of more than one line", bad);
    }

    rtsim::LoadedScene s;
    rtsim::MeshReaderLimits limits;
    limits.cpu_seconds = 10;
    const std::string err = rtsim::load_scene(g_dir + "/scene.json", s, 1u << 20, limits);
    if (std::getenv("FUZZ_SCENE_VERBOSE"))
        std::fprintf(stderr, "fuzz_scene: %s\n", err.empty() ? ("loaded, " + std::to_string(s.tri_count()) + " triangles").c_str() : err.c_str());
    if (!err.empty()) {
        if (err.find('\n') != std::string::npos) fail("error of more than one line", err);
        if (!s.tris.empty() || !s.materials.empty() || !s.lights.empty()) fail("error left a scene", err);
        return 0;
    }
    if (s.tris.size() % 9 != 0) fail("triangle floats not a multiple of 9", std::to_string(s.tris.size()));
    if (s.tri_material.size() != s.tri_count()) fail("one material per triangle", std::to_string(s.tri_count()));
    for (float v : s.tris)
        if (!std::isfinite(v)) fail("a vertex is not finite", std::to_string(v));
    for (uint32_t m : s.tri_material)
        if (m >= s.materials.size()) fail("material index out of range", std::to_string(m));
    for (const rtsim::SceneLight &l : s.lights)
        if ((uint64_t)l.first_tri + l.tri_count > s.tri_count())
            fail("light triangles out of range", std::to_string(l.first_tri));
    return 0;
}
