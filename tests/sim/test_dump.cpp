// test_dump.cpp - rtsim's dumps against the scene and the bit-exact C model
// (suite rtsim-dumps, tests/sim/check_dumps.sh).
//
//   test_dump hits SCENE.json DUMP [KINDS]   every record of a hit dump (read
//       through rt_hit_dump.h) traced again: the scene loaded by rtsim's
//       loader, its BVH built by the firmware's builder with the dump's
//       settings, each ray through rt_traverse (mimd, stencil) or
//       rt_traverse_packet (its launch's packet of W), and t, u, v,
//       primitive, flags and counters compared bit for bit; a hit's
//       primitive, as the scene's triangle, hit by the triangle unit alone at
//       the same t, u, v; the records' kinds, passes, bounces and pixels in
//       range; KINDS (a mask) the header's, every one of them present
//   test_dump geometry SCENE.json FILE   --dump-geometry's FILE (.obj or
//       .ply) loaded as a mesh by rtsim's loader gives the scene's triangles
//       bit for bit, in order
//   test_dump csv DUMP   every record as a CSV line (floats as bit patterns),
//       for comparing with the Python reader's output
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "rt_bvh.h"
#include "rt_bvh_build.h"
#include "rt_exec.h"
#include "rt_hit_dump.h"
#include "rt_isect.h"
#include "rt_scene_loader.h"
#include "rt_trav.h"
#include "sim_check.h"

namespace {

uint32_t bits(float f)
{
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

// A dump, whole: the header and every record; exits on a bad file.
struct Dump {
    rt_hit_dump_header h;
    std::vector<rt_hit_dump_record> recs;
};

Dump read_dump(const char *path)
{
    Dump d;
    FILE *f = std::fopen(path, "rb");
    if (!f) {
        std::printf("FAIL: cannot open %s\n", path);
        std::exit(1);
    }
    int e = rt_hit_dump_read_header(f, &d.h);
    rt_hit_dump_record r;
    while (e == 0 && (e = rt_hit_dump_read_record(f, &d.h, &r)) == 1) {
        d.recs.push_back(r);
        e = 0;
    }
    std::fclose(f);
    if (e < 0) {
        std::printf("FAIL: %s: %s\n", path, rt_hit_dump_error(e));
        std::exit(1);
    }
    return d;
}

rtsim::LoadedScene load(const char *path)
{
    rtsim::LoadedScene s;
    const std::string err = rtsim::load_scene(path, s);
    if (!err.empty()) {
        std::printf("FAIL: %s\n", err.c_str());
        std::exit(1);
    }
    return s;
}

rt_ray_prep prep_of(const rt_hit_dump_record &r)
{
    rt_ray ray;
    for (int k = 0; k < 3; k++) {
        ray.org[k] = bits(r.org[k]);
        ray.dir[k] = bits(r.dir[k]);
    }
    ray.tmin = bits(r.tmin);
    ray.tmax = bits(r.tmax);
    return rt_ray_setup(&ray);
}

// The hit record's words of a record, and of the C model's result.
void dumped_words(const rt_hit_dump_record &r, uint32_t w[8])
{
    const uint32_t v[8] = {bits(r.t), bits(r.u), bits(r.v), r.prim, r.flags, r.nodes, r.leaves, r.tri_tests};
    std::memcpy(w, v, sizeof v);
}
void model_words(const rt_hit &h, const rt_trav_counters &c, rt_trav_status st, uint32_t w[8])
{
    const uint32_t v[8] = {h.t, h.u, h.v, h.prim, h.hit | (uint32_t)st << 8, c.nodes, c.leaves, c.tri_tests};
    std::memcpy(w, v, sizeof v);
}

uint64_t g_mismatch_lines = 0;
void compare(const rt_hit_dump_record &r, size_t i, const uint32_t want[8])
{
    uint32_t got[8];
    dumped_words(r, got);
    const bool same = std::memcmp(got, want, sizeof got) == 0;
    check_true(same, "a dumped hit record equals the C model's", __LINE__);
    if (!same && g_mismatch_lines++ < 5)
        std::printf("  record %zu (launch %u ray %u): dumped t %08x u %08x v %08x prim %u flags %x counters "
                    "%u %u %u; C model t %08x u %08x v %08x prim %u flags %x counters %u %u %u\n",
                    i, r.launch, r.ray, got[0], got[1], got[2], got[3], got[4], got[5], got[6], got[7], want[0],
                    want[1], want[2], want[3], want[4], want[5], want[6], want[7]);
}

int hits(const char *scene_path, const char *dump_path, const char *kinds)
{
    const Dump d = read_dump(dump_path);
    const rtsim::LoadedScene s = load(scene_path);
    const rt_hit_dump_header &h = d.h;
    CHECK_EQ(h.tri_count, s.tri_count());
    if (kinds)
        CHECK_EQ(h.kinds, std::strtoul(kinds, nullptr, 0));
    CHECK(!d.recs.empty());

    // The BVH as the firmware builds it.
    rt_bvh_build_cfg bc;
    rt_bvh_build_cfg_for(&bc, h.arity, h.bins, h.leaf_max);
    const uint32_t n = s.tri_count();
    std::vector<uint8_t> scratch(rt_bvh_build_scratch_bytes(n, &bc));
    std::vector<uint8_t> image(rt_bvh_image_bytes_max(n, &bc));
    rt_bvh_build_stats bs;
    if (rt_bvh_build(s.tris.data(), n, &bc, scratch.data(), scratch.size(), image.data(), image.size(), &bs) != 0) {
        std::printf("FAIL: the BVH build failed\n");
        return 1;
    }
    rt_bvh_header hdr;
    std::memcpy(&hdr, image.data(), sizeof hdr);
    const rt_mem mem = {image.data(), image.size()};
    rt_trav_cfg base;
    rt_trav_cfg_from_header(&base, &hdr, 0);
    base.scheme = h.scheme;
    base.short_k = h.short_k;
    base.stack_onchip = h.stack_onchip;
    base.stack_capacity = h.stack_capacity;
    base.max_visits = h.max_visits;

    uint64_t by_kind[RT_HIT_DUMP_KINDS] = {}, hit_count = 0;
    size_t i = 0;
    while (i < d.recs.size()) {
        const rt_hit_dump_record &r = d.recs[i];
        rt_trav_cfg cfg = base;
        cfg.any_hit = r.any_hit;
        // Under packets the rays of one packet (W consecutive rays of a
        // launch) are traced together, as the accelerator did; under the
        // stencil wavefront with the masked-off lanes the dump leaves out
        // (rt_hit_dump.h) in their places.
        size_t m = 1;
        if (h.exec == 1)
            while (i + m < d.recs.size() && d.recs[i + m].launch == r.launch &&
                   d.recs[i + m].ray / h.packet_w == r.ray / h.packet_w)
                m++;
        rt_ray_prep prep[RT_EXEC_PACKET_MAX];
        rt_hit hit[RT_EXEC_PACKET_MAX];
        rt_trav_counters ctr[RT_EXEC_PACKET_MAX];
        rt_trav_status st[RT_EXEC_PACKET_MAX];
        uint32_t lane[RT_EXEC_PACKET_MAX] = {0};   // record j's place in its packet
        uint32_t lanes = 1;
        if (h.exec == 1) {
            const uint32_t first = r.ray / h.packet_w * h.packet_w;
            const uint32_t launch_rays = h.width * h.height;
            lanes = h.wavefront == 1 ? std::min(h.packet_w, launch_rays - first) : (uint32_t)m;
            rt_hit_dump_record masked;
            std::memset(&masked, 0, sizeof masked);
            masked.dir[2] = 1.0f;
            masked.tmax = -1.0f;
            for (uint32_t l = 0; l < lanes; l++)
                prep[l] = prep_of(masked);
            for (size_t j = 0; j < m; j++) {
                lane[j] = h.wavefront == 1 ? d.recs[i + j].ray - first : (uint32_t)j;
                prep[lane[j]] = prep_of(d.recs[i + j]);
            }
            rt_exec_counters ec;
            std::memset(&ec, 0, sizeof ec);
            rt_traverse_packet(&mem, &cfg, h.packet_w, h.box_lanes, h.tri_lanes, prep, lanes, hit, ctr, st, &ec);
        } else {
            prep[0] = prep_of(r);
            st[0] = rt_traverse(&mem, &cfg, &prep[0], &hit[0], &ctr[0]);
        }
        for (size_t j = 0; j < m; j++) {
            const rt_hit_dump_record &q = d.recs[i + j];
            uint32_t want[8];
            model_words(hit[lane[j]], ctr[lane[j]], st[lane[j]], want);
            compare(q, i + j, want);
            // what the record says of the ray: kind, pass, bounce, pixel
            CHECK(q.kind < RT_HIT_DUMP_KINDS && (h.kinds >> q.kind & 1u));
            CHECK(q.pass < h.spp && q.pixel < h.width * h.height);
            CHECK((q.kind == RT_HIT_DUMP_CAMERA) == (q.kind != RT_HIT_DUMP_SHADOW && q.bounce == 0));
            CHECK(q.kind == RT_HIT_DUMP_SHADOW || q.any_hit == 0);
            if (h.engine == 0)
                CHECK(q.cycles >= 2 * q.nodes);   // two cycles per node at least (RTL)
            else
                CHECK_EQ(q.cycles, 0);
            by_kind[q.kind < RT_HIT_DUMP_KINDS ? q.kind : 0]++;
            // The primitive is the scene's triangle: hit there at the same t, u, v.
            if (q.flags & 1u) {
                hit_count++;
                CHECK(q.prim < n);
                if (q.prim < n) {
                    rt_tri tri;
                    for (int v = 0; v < 3; v++)
                        for (int k = 0; k < 3; k++)
                            tri.v[v][k] = bits(s.tris[9ull * q.prim + 3 * v + k]);
                    const rt_ray_prep qp = prep_of(q);
                    const rt_tri_result tr = rt_tri_test(&qp, &tri);
                    CHECK(tr.hit && tr.t == bits(q.t) && tr.u == bits(q.u) && tr.v == bits(q.v));
                }
            } else {
                CHECK_EQ(q.prim, 0xffffffffu);
            }
        }
        i += m;
    }
    for (uint32_t k = 0; k < RT_HIT_DUMP_KINDS; k++)
        CHECK((by_kind[k] > 0) == (bool)(h.kinds >> k & 1u));
    std::printf("test_dump: %zu records (camera %llu, extend %llu, shadow %llu; %llu hits) traced again\n",
                d.recs.size(), (unsigned long long)by_kind[0], (unsigned long long)by_kind[1],
                (unsigned long long)by_kind[2], (unsigned long long)hit_count);
    return check_end("test_dump hits");
}

int geometry(const char *scene_path, const char *file)
{
    const rtsim::LoadedScene s = load(scene_path);
    // A scene of the one mesh, beside the file (the loader resolves a mesh
    // relative to the scene file).
    const std::string f = file;
    const size_t slash = f.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : f.substr(0, slash);
    const std::string base = slash == std::string::npos ? f : f.substr(slash + 1);
    const std::string json = dir + "/" + base + ".json";
    std::ofstream(json) << "{\"version\": 1, \"camera\": {\"eye\": [0, 0, -10], \"target\": [0, 0, 0], "
                           "\"up\": [0, 1, 0], \"fov\": 40},\n \"materials\": {\"m\": {\"type\": \"lambert\", "
                           "\"albedo\": [0.5, 0.5, 0.5]}},\n \"shapes\": [{\"type\": \"mesh\", \"material\": \"m\", "
                           "\"file\": \"" << base << "\"}]}\n";
    const rtsim::LoadedScene g = load(json.c_str());
    CHECK_EQ(g.tri_count(), s.tri_count());
    size_t differ = 0;
    for (size_t i = 0; i < s.tris.size() && i < g.tris.size(); i++)
        differ += bits(s.tris[i]) != bits(g.tris[i]);
    CHECK_EQ(differ, 0);
    std::printf("test_dump: %s: %u triangles reloaded, %zu of %zu coordinates differ in their bits\n", file,
                g.tri_count(), differ, s.tris.size());
    return check_end("test_dump geometry");
}

int csv(const char *dump_path)
{
    const Dump d = read_dump(dump_path);
    std::printf("version %u kinds %u triangles %u %ux%u spp %u\n", d.h.version, d.h.kinds, d.h.tri_count,
                d.h.width, d.h.height, d.h.spp);
    for (const rt_hit_dump_record &r : d.recs) {
        const float f[11] = {r.org[0], r.org[1], r.org[2], r.dir[0], r.dir[1], r.dir[2], r.tmin, r.tmax,
                             r.t, r.u, r.v};
        for (float x : f)
            std::printf("%08x,", bits(x));
        std::printf("%u,%u,%u,%u,%u,%u,%s,%u,%u,%u,%u,%u,%u\n", r.prim, r.flags, r.nodes, r.leaves, r.tri_tests,
                    r.cycles, rt_hit_dump_kind_name(r.kind), r.pass, r.bounce, r.pixel, r.launch, r.ray,
                    r.any_hit);
    }
    return 0;
}

}  // namespace

int main(int argc, char **argv)
{
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "hits" && (argc == 4 || argc == 5))
        return hits(argv[2], argv[3], argc == 5 ? argv[4] : nullptr);
    if (mode == "geometry" && argc == 4)
        return geometry(argv[2], argv[3]);
    if (mode == "csv" && argc == 3)
        return csv(argv[2]);
    std::fprintf(stderr, "usage: test_dump hits SCENE DUMP [KINDS] | geometry SCENE FILE | csv DUMP\n");
    return 2;
}
