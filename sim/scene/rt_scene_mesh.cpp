// rt_scene_mesh.cpp - mesh files through assimp's C API (see rt_scene_mesh.h).
#include "rt_scene_mesh.h"

#include "rt_read_file.h"
#include "rt_scene_loader.h"
#include "rt_scene_ply.h"

#include <assimp/cfileio.h>
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>

namespace rtsim {
namespace scene_mesh {

namespace {

struct ReleaseImport {
    void operator()(const aiScene *s) const { aiReleaseImport(s); }
};

// The files assimp opens for one mesh: each is read whole, through
// read_regular_file (regular files only), within one byte budget, and
// checked (PLY) before assimp parses it from memory. Assimp opens a file
// more than once (to probe, then to read), so the bytes are kept by name.
struct MeshFiles {
    aiFileIO io{};
    uint64_t budget = kMeshMaxBytes;
    std::string main_path;
    std::string refused;  // the first file refused and why
    std::map<std::string, std::shared_ptr<const std::string>> bytes;
};

struct OpenFile {
    aiFile file{};
    std::shared_ptr<const std::string> bytes;
    size_t pos = 0;
};

OpenFile *open_of(aiFile *f) { return reinterpret_cast<OpenFile *>(f->UserData); }

size_t file_read(aiFile *f, char *buf, size_t size, size_t count)
{
    OpenFile *o = open_of(f);
    if (size == 0) return 0;
    const size_t n = std::min(count, (o->bytes->size() - o->pos) / size);
    std::memcpy(buf, o->bytes->data() + o->pos, n * size);
    o->pos += n * size;
    return n;
}

size_t file_write(aiFile *, const char *, size_t, size_t) { return 0; }
size_t file_tell(aiFile *f) { return open_of(f)->pos; }
size_t file_size(aiFile *f) { return open_of(f)->bytes->size(); }
void file_flush(aiFile *) {}

aiReturn file_seek(aiFile *f, size_t offset, aiOrigin origin)
{
    OpenFile *o = open_of(f);
    const size_t size = o->bytes->size();
    size_t base = origin == aiOrigin_SET ? 0 : origin == aiOrigin_CUR ? o->pos : size;
    if (offset > size || base > size - offset) return aiReturn_FAILURE;
    o->pos = base + offset;
    return aiReturn_SUCCESS;
}

bool ends_with_ply(const std::string &path)
{
    if (path.size() < 4) return false;
    std::string ext = path.substr(path.size() - 4);
    for (char &c : ext) c = (char)std::tolower((unsigned char)c);
    return ext == ".ply";
}

aiFile *files_open(aiFileIO *io, const char *path, const char *mode)
{
    MeshFiles *mf = reinterpret_cast<MeshFiles *>(io->UserData);
    if (!path || !mode || std::strchr(mode, 'w') || std::strchr(mode, 'a') || !mf->refused.empty())
        return nullptr;
    std::shared_ptr<const std::string> &bytes = mf->bytes[path];
    if (!bytes) {
        auto b = std::make_shared<std::string>();
        const std::string problem = read_regular_file(path, mf->budget, *b);
        if (!problem.empty()) {
            mf->bytes.erase(path);
            // A file that is not there is assimp's to report (it probes for
            // optional files, such as an OBJ's material library).
            if (problem.rfind("cannot open:", 0) == 0 && path != mf->main_path) return nullptr;
            if (path == mf->main_path)
                mf->refused = problem;
            else if (problem.rfind("larger than", 0) == 0)
                mf->refused = "\"" + std::string(path) + "\": the mesh's files are larger than the limit of " +
                              std::to_string(kMeshMaxBytes) + " bytes";
            else
                mf->refused = "\"" + std::string(path) + "\": " + problem;
            return nullptr;
        }
        if (scene_ply::looks_like_ply(*b) || ends_with_ply(path)) {
            std::string bad = scene_ply::check_ply(*b);
            if (!bad.empty()) {
                mf->bytes.erase(path);
                mf->refused = path == mf->main_path ? bad : "\"" + std::string(path) + "\": " + bad;
                return nullptr;
            }
        }
        mf->budget -= b->size();
        bytes = b;
    }
    OpenFile *o = new OpenFile;
    o->bytes = bytes;
    o->file.ReadProc = file_read;
    o->file.WriteProc = file_write;
    o->file.TellProc = file_tell;
    o->file.FileSizeProc = file_size;
    o->file.SeekProc = file_seek;
    o->file.FlushProc = file_flush;
    o->file.UserData = reinterpret_cast<aiUserData>(o);
    return &o->file;
}

void files_close(aiFileIO *, aiFile *f)
{
    if (f) delete open_of(f);
}

}  // namespace

std::string read_mesh(const std::string &file, uint64_t max_tris, std::vector<float> &tris,
                      uint64_t &count)
{
    count = 0;
    MeshFiles mf;
    mf.main_path = file;
    mf.io.OpenProc = files_open;
    mf.io.CloseProc = files_close;
    mf.io.UserData = reinterpret_cast<aiUserData>(&mf);
    // No aiProcess_FindDegenerates or JoinIdenticalVertices: the loader drops
    // and counts zero-area triangles itself, with an exact test, and keeps
    // the file's vertex values bit for bit.
    const unsigned flags =
        aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure;
    std::unique_ptr<const aiScene, ReleaseImport> scene(aiImportFileEx(file.c_str(), flags, &mf.io));
    if (!mf.refused.empty()) return mf.refused;
    if (!scene) {
        // Assimp's message, on one line: it can quote the file's bytes.
        std::string msg = aiGetErrorString();
        for (char &c : msg)
            if ((unsigned char)c < 0x20 || c == 0x7f) c = ' ';
        while (!msg.empty() && msg.back() == ' ') msg.pop_back();
        return msg.empty() ? "assimp could not read it" : msg;
    }
    for (unsigned m = 0; m < scene->mNumMeshes; m++) {
        const aiMesh *mesh = scene->mMeshes[m];
        for (unsigned f = 0; f < mesh->mNumFaces; f++)
            if (mesh->mFaces[f].mNumIndices == 3) count++;
    }
    if (count == 0) return "no triangles in the file";
    if (count > max_tris) return "more than " + std::to_string(max_tris) + " triangles";
    tris.reserve(tris.size() + 9 * count);
    for (unsigned m = 0; m < scene->mNumMeshes; m++) {
        const aiMesh *mesh = scene->mMeshes[m];
        for (unsigned f = 0; f < mesh->mNumFaces; f++) {
            const aiFace &face = mesh->mFaces[f];
            if (face.mNumIndices != 3) continue;
            for (unsigned k = 0; k < 3; k++) {
                const aiVector3D &p = mesh->mVertices[face.mIndices[k]];
                if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                    return "a vertex is not finite";
                tris.insert(tris.end(), {(float)p.x, (float)p.y, (float)p.z});
            }
        }
    }
    return "";
}

}  // namespace scene_mesh
}  // namespace rtsim
