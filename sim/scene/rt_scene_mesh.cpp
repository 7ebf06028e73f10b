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
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <new>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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

// The import itself (in the reader process): read_mesh's contract.
std::string import_mesh(const std::string &file, uint64_t max_tris, std::vector<float> &tris,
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

// The longest message the reader sends back.
constexpr size_t kMaxMessage = 4096;

// Moves n bytes with read() or write(), through short transfers and EINTR.
template <class Byte, class Op>
bool transfer(int fd, Byte *p, size_t n, Op op)
{
    while (n > 0) {
        const ssize_t k = op(fd, p, n);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return false;
        p += k;
        n -= (size_t)k;
    }
    return true;
}

bool write_all(int fd, const void *data, size_t n)
{
    return transfer(fd, static_cast<const char *>(data), n, ::write);
}

bool read_all(int fd, void *data, size_t n) { return transfer(fd, static_cast<char *>(data), n, ::read); }

// The address space this process has now, so that the reader's limit is
// counted from it (the reader starts as a copy of this process).
uint64_t address_space_bytes()
{
    unsigned long long pages = 0;
    if (FILE *f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
        std::fclose(f);
    }
    return (uint64_t)pages * (uint64_t)::sysconf(_SC_PAGESIZE);
}

// The reader process: limits, the import, then on `fd` the message's
// length, the triangle count and the float count (3 uint64), the message
// and the floats.
[[noreturn]] void run_reader(int fd, const std::string &file, uint64_t max_tris, const MeshReaderLimits &limits)
{
    // What a crashing reader prints (assimp's ai_assert message) is not
    // rtsim's one line, and it leaves no core file.
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) ::dup2(null, 2);
    struct rlimit core = {0, 0};
    ::setrlimit(RLIMIT_CORE, &core);
    struct rlimit cpu = {limits.cpu_seconds, limits.cpu_seconds + 1};
    ::setrlimit(RLIMIT_CPU, &cpu);
    const rlim_t as = (rlim_t)(address_space_bytes() + limits.memory_bytes);
    struct rlimit mem = {as, as};
    ::setrlimit(RLIMIT_AS, &mem);
    std::vector<float> tris;
    uint64_t count = 0;
    std::string msg;
    try {
        msg = import_mesh(file, max_tris, tris, count);
    } catch (const std::bad_alloc &) {
        msg = "std::bad_alloc";
    }
    if (msg == "std::bad_alloc" || msg.find("bad_alloc") != std::string::npos) {
        msg = "the mesh reader ran out of its memory limit of " + std::to_string(limits.memory_bytes) + " bytes";
        tris.clear();
    }
    if (!msg.empty()) tris.clear();
    if (msg.size() > kMaxMessage) msg.resize(kMaxMessage);
    const uint64_t head[3] = {msg.size(), count, tris.size()};
    const bool ok = write_all(fd, head, sizeof head) && write_all(fd, msg.data(), msg.size()) &&
                    write_all(fd, tris.data(), tris.size() * sizeof(float));
    ::_exit(ok ? 0 : 1);
}

}  // namespace

std::string read_mesh(const std::string &file, uint64_t max_tris, const MeshReaderLimits &limits,
                      std::vector<float> &tris, uint64_t &count)
{
    count = 0;
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return std::string("cannot start the mesh reader: ") + std::strerror(errno);
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int e = errno;
        ::close(fds[0]);
        ::close(fds[1]);
        return std::string("cannot start the mesh reader: ") + std::strerror(e);
    }
    if (pid == 0) {
        ::close(fds[0]);
        run_reader(fds[1], file, max_tris, limits);
    }
    ::close(fds[1]);
    uint64_t head[3] = {0, 0, 0};
    std::string msg;
    const size_t base = tris.size();
    bool whole = read_all(fds[0], head, sizeof head) && head[0] <= kMaxMessage && head[2] <= 9 * max_tris &&
                 head[2] % 9 == 0;
    if (whole) {
        // The triangles go straight to their place at the end of `tris`.
        msg.resize((size_t)head[0]);
        tris.resize(base + (size_t)head[2]);
        whole = read_all(fds[0], &msg[0], msg.size()) &&
                read_all(fds[0], tris.data() + base, (size_t)head[2] * sizeof(float));
    }
    ::close(fds[0]);
    if (!whole) ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    std::string problem;
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        problem = sig == SIGXCPU ? "the mesh reader used up its " + std::to_string(limits.cpu_seconds) + " s of CPU time"
                                 : "the mesh reader crashed (signal " + std::to_string(sig) + ", " + strsignal(sig) + ")";
    } else if (!whole || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        problem = "the mesh reader failed (exit status " +
                  std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
    } else {
        count = head[1];
        problem = msg;
    }
    if (!problem.empty()) tris.resize(base);
    return problem;
}

}  // namespace scene_mesh
}  // namespace rtsim
