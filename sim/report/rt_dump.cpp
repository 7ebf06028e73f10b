// rt_dump.cpp - the hit and geometry dumps (see rt_dump.h).
#include "rt_dump.h"

#include <cerrno>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <unistd.h>

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include "rt_atomic_file.h"

namespace rtsim {

namespace {

// Records buffered before a write: 1 MiB and a half of them.
const size_t kBufferRecords = 16384;

void put_le32(uint8_t *p, uint32_t v)
{
    for (int b = 0; b < 4; b++)
        p[b] = (uint8_t)(v >> (8 * b));
}

}  // namespace

HitDump::~HitDump()
{
    if (fd_ >= 0)
        close();
}

void HitDump::write_all(const uint8_t *p, size_t n)
{
    while (n > 0 && error_.empty()) {
        const ssize_t w = ::write(fd_, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            error_ = "cannot write " + path_ + ": " + std::strerror(w < 0 ? errno : ENOSPC);
            break;
        }
        p += w;
        n -= (size_t)w;
    }
}

std::string HitDump::open(const std::string &path, rt_hit_dump_header h)
{
    path_ = path;
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0)
        return error_ = "cannot write " + path + ": " + std::strerror(errno);
    h.magic = RT_HIT_DUMP_MAGIC;
    h.version = RT_HIT_DUMP_VERSION;
    h.header_bytes = RT_HIT_DUMP_HEADER_BYTES;
    h.record_bytes = RT_HIT_DUMP_RECORD_BYTES;
    const uint32_t words[] = {h.magic, h.version, h.header_bytes, h.record_bytes, h.kinds,
                              h.tri_count, h.width, h.height, h.spp, h.seed, h.engine, h.arity,
                              h.bins, h.leaf_max, h.scheme, h.short_k, h.stack_onchip,
                              h.stack_capacity, h.max_visits, h.exec, h.packet_w, h.box_lanes,
                              h.tri_lanes, h.wavefront};
    uint8_t b[RT_HIT_DUMP_HEADER_BYTES] = {};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        put_le32(b + 4 * i, words[i]);
    write_all(b, sizeof b);
    buf_.reserve(kBufferRecords * RT_HIT_DUMP_RECORD_BYTES);
    return error_;
}

void HitDump::add(const uint8_t ray_rec[32], const uint8_t hit_rec[32], const rt_hal_ray_info &info,
                  uint32_t cycles)
{
    if (fd_ < 0 || !error_.empty())
        return;
    const size_t at = buf_.size();
    buf_.resize(at + RT_HIT_DUMP_RECORD_BYTES);
    uint8_t *p = buf_.data() + at;
    std::memcpy(p, ray_rec, 32);
    std::memcpy(p + 32, hit_rec, 32);
    const uint32_t own[8] = {cycles, info.kind, info.pass, info.bounce, info.pixel, info.launch, info.ray,
                             info.any_hit};
    for (int i = 0; i < 8; i++)
        put_le32(p + 64 + 4 * i, own[i]);
    records_++;
    if (buf_.size() >= kBufferRecords * RT_HIT_DUMP_RECORD_BYTES)
        flush();
}

void HitDump::flush()
{
    if (fd_ >= 0 && !buf_.empty())
        write_all(buf_.data(), buf_.size());
    buf_.clear();
}

std::string HitDump::close()
{
    if (fd_ < 0)
        return error_;
    flush();
    if (::close(fd_) != 0 && error_.empty())
        error_ = "cannot write " + path_ + ": " + std::strerror(errno);
    fd_ = -1;
    return error_;
}

std::string write_geometry(const std::string &path, const std::vector<float> &tris)
{
    const bool obj = path.size() > 4 && path.compare(path.size() - 4, 4, ".obj") == 0;
    const bool ply = path.size() > 4 && path.compare(path.size() - 4, 4, ".ply") == 0;
    if (!obj && !ply)
        return "cannot write " + path + ": expected a name ending in .obj or .ply";
    const size_t n = tris.size() / 9;
    if (3 * n > 0xffffffffu)
        return "cannot write " + path + ": too many triangles for one mesh";
    // One mesh, one vertex per corner: the faces keep the scene's order and
    // each vertex its binary32 bits (no welding, no normals).
    aiScene scene;
    scene.mRootNode = new aiNode("rtsim");
    scene.mRootNode->mNumMeshes = 1;
    scene.mRootNode->mMeshes = new unsigned[1]{0};
    scene.mNumMaterials = 1;
    scene.mMaterials = new aiMaterial *[1] { new aiMaterial };
    scene.mNumMeshes = 1;
    scene.mMeshes = new aiMesh *[1] { new aiMesh };
    aiMesh &m = *scene.mMeshes[0];
    m.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m.mMaterialIndex = 0;
    m.mNumVertices = (unsigned)(3 * n);
    m.mVertices = new aiVector3D[3 * n];
    m.mNumFaces = (unsigned)n;
    m.mFaces = new aiFace[n];
    for (size_t i = 0; i < 3 * n; i++)
        m.mVertices[i] = aiVector3D(tris[3 * i], tris[3 * i + 1], tris[3 * i + 2]);
    for (size_t f = 0; f < n; f++) {
        m.mFaces[f].mNumIndices = 3;
        m.mFaces[f].mIndices = new unsigned[3]{(unsigned)(3 * f), (unsigned)(3 * f + 1), (unsigned)(3 * f + 2)};
    }
    Assimp::Exporter ex;
    const aiExportDataBlob *blob = ex.ExportToBlob(&scene, obj ? "objnomtl" : "plyb");
    if (!blob)
        return "cannot write " + path + ": assimp: " + ex.GetErrorString();
    return write_file_atomic(path, blob->data, blob->size);
}

}  // namespace rtsim
