// tb_packet_core: the Verilated packet engine (rt_packet_core, built with 4
// box lanes and 2 triangle lanes) against the C model's rt_traverse_packet(),
// packet by packet.
//
// For each scene, arity, packet width W, scheme (full stack, short stack,
// restart trail) and ray kind (closest hit, any hit) one launch runs a ray
// set through the engine, in launch order with the last-of-packet flag and
// with a few holes (positions whose ray the launch engine could not read);
// the C model traces the same packets (the rays of each group of W that are
// not holes). Every result must agree bit for bit: status, hit, primitive,
// t, u, v and the ten per-ray counters; the launch counters must equal the C
// model's sums, and the engine's execution counters (node fetches, leaf
// visits, triangle fetches, box and triangle issues and useful lane slots,
// packets) the C model's rt_exec_counters. The memory behind the port
// answers after a random latency and in random order and refuses requests
// at random. Corrupt images check the error statuses and that nothing hangs;
// parent backtrack is refused on every ray.
//
// usage: tb_packet_core [rays per launch [long]]   (default 400). "long": the
// suite rtl-packets' run: packet:8 only, no holes, the room and a
// 5,120-triangle icosphere, each launch at least 5,000 camera and 5,000
// random rays (closest hit) or shadow and camera rays (any hit).
// TB_VERBOSE=1 in the environment prints the failures of each launch.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "Vrt_packet_core.h"
#include "tb_mem.h"
#include "verilated.h"

#include "rt_exec.h"
#include "rt_scenes.h"
#include "rt_trav.h"

namespace {

const uint32_t kImageAddr = 0x1000;
const uint32_t kPackets = 2;            // NumPackets of the build
const uint32_t kBoxLanes = 4, kTriLanes = 2;
const uint32_t kSpillStride = 4096;     // per slot; a packet slot uses two
const uint64_t kHangCycles = 2000000;

struct Result {
    uint32_t status, hit, prim, t, u, v;
    uint32_t ctr[RT_TRAV_COUNTER_FIELDS];
    bool seen;
};

class Bench {
  public:
    Bench() : model_(new Vrt_packet_core), mem_(0x9ac4e7u), mem(mem_.bytes)
    {
        rt_rng_seed(&rng_, 0x5eed2);
    }
    ~Bench() { model_->final(); delete model_; }

  private:
    Vrt_packet_core *model_;
    TbMemory mem_;
    rt_rng rng_;

    void tick()
    {
        model_->clk_i = 0;
        model_->eval();
        model_->clk_i = 1;
        model_->eval();
        cycles++;
    }

  public:
    std::vector<uint8_t> &mem;
    uint64_t cycles = 0;

    void reset()
    {
        Vrt_packet_core &m = *model_;
        m.rst_ni = 0;
        m.enable_i = 1;
        m.ray_valid_i = 0;
        m.res_ready_i = 0;
        m.mem_req_ready_i = 0;
        m.mem_rsp_valid_i = 0;
        m.stat_clear_i = 0;
        tick();
        tick();
        m.rst_ni = 1;
        tick();
    }

    // One launch of rays[i] (hole[i]: position i has no ray) in packets of w.
    bool launch(rt_suite *s, const rt_trav_cfg &cfg, uint32_t w, uint32_t spill_base,
                const std::vector<rt_ray> &rays, const std::vector<bool> &hole,
                std::vector<Result> &out)
    {
        Vrt_packet_core &m = *model_;
        m.cfg_node_base_i = cfg.node_base;
        m.cfg_tri_base_i = cfg.tri_base;
        m.cfg_node_count_i = cfg.node_count;
        m.cfg_tri_count_i = cfg.tri_count;
        m.cfg_arity4_i = cfg.arity == 4;
        m.cfg_scheme_i = cfg.scheme;
        m.cfg_short_k_i = cfg.short_k;
        m.cfg_stack_onchip_i = cfg.stack_onchip;
        m.cfg_stack_capacity_i = cfg.stack_capacity;
        m.cfg_spill_base_i = spill_base;
        m.cfg_spill_stride_i = kSpillStride;
        m.cfg_any_hit_i = cfg.any_hit;
        m.cfg_max_visits_i = cfg.max_visits;
        m.cfg_entry_bytes_i = RT_EXEC_FULL_ENTRY_BYTES(w);
        m.stat_clear_i = 1;
        tick();
        m.stat_clear_i = 0;

        size_t expect = 0;
        for (bool h : hole)
            expect += !h;
        out.assign(rays.size(), Result{});
        size_t next = 0, done = 0;
        uint64_t last_progress = cycles;
        while (done < expect || next < rays.size()) {
            m.ray_valid_i = next < rays.size() && rt_rng_below(&rng_, 4) != 0;
            if (next < rays.size()) {
                const rt_ray &r = rays[next];
                m.ray_id_i = (uint32_t)next;
                m.ray_hole_i = hole[next];
                m.ray_last_i = next % w == w - 1 || next + 1 == rays.size();
                for (int a = 0; a < 3; a++) {
                    m.ray_org_i[a] = r.org[a];
                    m.ray_dir_i[a] = r.dir[a];
                }
                m.ray_tmin_i = r.tmin;
                m.ray_tmax_i = r.tmax;
            }
            m.res_ready_i = rt_rng_below(&rng_, 8) != 0;
            mem_.drive(m);
            m.clk_i = 0;
            m.eval();
            if (m.ray_valid_i && m.ray_ready_o)
                next++;
            mem_.accept(m);
            if (m.res_valid_o && m.res_ready_i) {
                uint32_t id = m.res_id_o;
                if (!rt_check(s, id < out.size() && !out[id].seen && !hole[id],
                              "result for unknown, repeated or hole ray id %u", id))
                    return false;
                Result &r = out[id];
                r.seen = true;
                r.status = m.res_status_o;
                r.hit = m.res_hit_o;
                r.prim = m.res_prim_o;
                r.t = m.res_t_o;
                r.u = m.res_u_o;
                r.v = m.res_v_o;
                for (unsigned i = 0; i < RT_TRAV_COUNTER_FIELDS; i++)
                    r.ctr[i] = m.res_ctr_o[i];
                done++;
                last_progress = cycles;
            }
            m.clk_i = 1;
            m.eval();
            cycles++;
            if (cycles - last_progress > kHangCycles) {
                rt_check(s, 0, "no result for %llu cycles: the packet engine hangs",
                         (unsigned long long)kHangCycles);
                return false;
            }
        }
        m.ray_valid_i = 0;
        m.res_ready_i = 0;
        tick();
        return true;
    }

    uint32_t stat(unsigned i) const { return model_->stat_ctr_o[i]; }
    uint32_t stat_exec(unsigned i) const { return model_->stat_exec_o[i]; }
    uint32_t stat_rays() const { return model_->stat_rays_o; }
    uint32_t stat_errors() const { return model_->stat_errors_o; }
    bool busy() const { return model_->busy_o; }
};

uint64_t g_exec[8], g_ctr[RT_TRAV_COUNTER_FIELDS], g_rays, g_errors;

void compare_launch(rt_suite *s, Bench &tb, const rt_trav_cfg &cfg, uint32_t w,
                    uint32_t spill_base, const std::vector<rt_ray> &rays,
                    const std::vector<bool> &hole, const char *what, bool corrupt)
{
    std::vector<Result> got;
    if (!tb.launch(s, cfg, w, spill_base, rays, hole, got))
        std::exit(rt_suite_end(s));
    rt_mem mem = {tb.mem.data(), tb.mem.size()};
    rt_exec_counters ec = {};
    uint64_t sum[4] = {0};
    uint32_t errors = 0, nrays = 0;
    for (size_t i0 = 0; i0 < rays.size(); i0 += w) {
        rt_ray_prep prep[RT_EXEC_PACKET_MAX];
        uint32_t id[RT_EXEC_PACKET_MAX], k = 0;
        for (size_t j = i0; j < rays.size() && j < i0 + w; j++)
            if (!hole[j]) {
                prep[k] = rt_ray_setup(&rays[j]);
                id[k++] = (uint32_t)j;
            }
        if (k == 0)
            continue;
        rt_hit h[RT_EXEC_PACKET_MAX];
        rt_trav_counters c[RT_EXEC_PACKET_MAX];
        rt_trav_status st[RT_EXEC_PACKET_MAX];
        rt_traverse_packet(&mem, &cfg, w, kBoxLanes, kTriLanes, prep, k, h, c, st, &ec);
        for (uint32_t j = 0; j < k; j++) {
            const Result &r = got[id[j]];
            const uint32_t *cc = &c[j].nodes;
            nrays++;
            if (!rt_check(s, r.seen, "%s ray %u: no result", what, id[j]))
                continue;
            rt_check(s, r.status == (uint32_t)st[j], "%s ray %u: status %u, C model %u (%s)", what,
                     id[j], r.status, (unsigned)st[j], rt_trav_status_name(st[j]));
            errors += st[j] != RT_TRAV_OK;
            rt_check(s, r.hit == h[j].hit && r.prim == h[j].prim && r.t == h[j].t &&
                            r.u == h[j].u && r.v == h[j].v,
                     "%s ray %u: RTL hit %u prim %u t %08x u %08x v %08x, C model %u %u %08x %08x %08x",
                     what, id[j], r.hit, r.prim, r.t, r.u, r.v, h[j].hit, h[j].prim, h[j].t,
                     h[j].u, h[j].v);
            for (unsigned q = 0; q < RT_TRAV_COUNTER_FIELDS; q++)
                rt_check(s, r.ctr[q] == cc[q], "%s ray %u: counter %u is %u, C model %u", what,
                         id[j], q, r.ctr[q], cc[q]);
            for (unsigned q = 0; q < 4; q++)
                sum[q] += cc[q];
        }
    }
    rt_check(s, tb.stat_rays() == nrays, "%s: %u rays counted, %u sent", what, tb.stat_rays(), nrays);
    rt_check(s, tb.stat_errors() == errors, "%s: %u errors counted, C model %u", what,
             tb.stat_errors(), errors);
    rt_check(s, !tb.busy(), "%s: the engine is still busy after the last result", what);
    const uint64_t want_ctr[RT_TRAV_COUNTER_FIELDS] = {
        sum[0], sum[1], sum[2], sum[3], ec.restarts, ec.max_depth,
        ec.push_bytes, ec.pop_bytes, ec.spill_bytes, ec.fill_bytes};
    const uint64_t want_exec[8] = {ec.node_fetches, ec.leaf_visits, ec.tri_fetches, ec.box_issues,
                                   ec.box_useful, ec.tri_issues, ec.tri_useful, ec.packets};
    static const char *const exec_names[8] = {"node fetches", "leaf visits", "triangle fetches",
                                              "box issues", "box useful", "triangle issues",
                                              "triangle useful", "packets"};
    for (unsigned q = 0; q < RT_TRAV_COUNTER_FIELDS; q++)
        rt_check(s, tb.stat(q) == (uint32_t)want_ctr[q], "%s: launch counter %u is %u, C model %llu",
                 what, q, tb.stat(q), (unsigned long long)want_ctr[q]);
    for (unsigned q = 0; q < 8; q++)
        rt_check(s, tb.stat_exec(q) == (uint32_t)want_exec[q], "%s: %s %u, C model %llu", what,
                 exec_names[q], tb.stat_exec(q), (unsigned long long)want_exec[q]);
    if (!corrupt) {
        for (unsigned q = 0; q < 8; q++)
            g_exec[q] += want_exec[q];
        for (unsigned q = 0; q < RT_TRAV_COUNTER_FIELDS; q++)
            g_ctr[q] += want_ctr[q];
        g_rays += nrays;
    }
    g_errors += errors;
}

void place(Bench &tb, const uint8_t *image, size_t bytes, uint32_t *spill_base)
{
    uint32_t end = kImageAddr + (uint32_t)bytes;
    *spill_base = (end + 63u) & ~63u;
    tb.mem.assign(*spill_base + 2 * kPackets * kSpillStride, 0);
    std::memcpy(tb.mem.data() + kImageAddr, image, bytes);
}

rt_trav_cfg base_cfg(const uint8_t *image)
{
    rt_bvh_header hdr;
    std::memcpy(&hdr, image, sizeof hdr);
    rt_trav_cfg cfg;
    rt_trav_cfg_from_header(&cfg, &hdr, kImageAddr);
    cfg.stack_onchip = 2;       // small, so packet stacks spill
    cfg.stack_capacity = 256;
    cfg.max_visits = 1u << 20;
    return cfg;
}

// Camera rays (coherent, as packets want them), then random and shadow rays;
// returns the number of camera rays.
uint32_t make_rays(rt_scene *sc, rt_rng *r, uint32_t n, std::vector<rt_ray> &closest,
                   std::vector<rt_ray> &any)
{
    uint32_t side = 1;
    while ((side + 1) * (side + 1) <= n / 2)
        side++;
    closest.resize(side * side);
    rt_camera cam;
    rt_camera_default(sc, &cam);
    rt_rays_primary(&cam, side, side, closest.data());
    std::vector<rt_ray> rest(n - side * side);
    rt_rays_random(sc, r, (uint32_t)rest.size(), rest.data());
    closest.insert(closest.end(), rest.begin(), rest.end());
    any.resize(n);
    rt_rays_shadow(sc, r, n / 2, any.data());
    std::copy(closest.begin(), closest.begin() + (n - n / 2), any.begin() + n / 2);
    return side * side;   // camera rays
}

}  // namespace

int main(int argc, char **argv)
{
    Verilated::commandArgs(argc, argv);
    uint32_t n = argc > 1 ? (uint32_t)std::strtoul(argv[1], nullptr, 0) : 400;
    const bool long_run = argc > 2 && std::strcmp(argv[2], "long") == 0;
    rt_suite s;
    rt_suite_begin(&s, long_run ? "rtl-packets" : "rtl-packet-core");
    rt_rng rng;
    rt_rng_seed(&rng, 2027);

    rt_scene scenes[2];
    const float centre[3] = {0, 0, 0};
    if (rt_scene_cornell(&scenes[0]) || rt_scene_icosphere(&scenes[1], long_run ? 4 : 3, centre, 2.0f)) {
        std::fprintf(stderr, "tb_packet_core: out of memory building scenes\n");
        return 1;
    }
    Bench tb;
    tb.reset();
    unsigned launch_no = 0;
    for (rt_scene &sc : scenes) {
        std::vector<rt_ray> closest, any;
        uint32_t camera = make_rays(&sc, &rng, n, closest, any);
        if (long_run)
            rt_check(&s, camera >= 5000 && closest.size() - camera >= 5000 && any.size() - camera >= 5000,
                     "%s: %u camera rays and %zu others per launch, want 5,000 of each", sc.name, camera,
                     closest.size() - camera);
        for (uint32_t arity : {2u, 4u}) {
            uint8_t *image;
            size_t bytes;
            if (rt_scene_build_image(&sc, arity, 4, 16, &image, &bytes) != 0) {
                rt_check(&s, 0, "%s: BVH%u build failed", sc.name, arity);
                continue;
            }
            uint32_t spill_base;
            place(tb, image, bytes, &spill_base);
            const std::vector<uint32_t> widths = long_run ? std::vector<uint32_t>{8u}
                                                          : std::vector<uint32_t>{4u, 8u, 16u};
            for (uint32_t w : widths)
                for (uint32_t scheme : {0u, 1u, 2u})
                    for (uint32_t a = 0; a < 2; a++) {
                        rt_trav_cfg cfg = base_cfg(image);
                        cfg.scheme = scheme;
                        cfg.short_k = 1 + launch_no % RT_TRAV_SHORT_STACK_MAX;
                        cfg.any_hit = a;
                        const std::vector<rt_ray> &set = a ? any : closest;
                        // a hole now and then, and a whole group of them once
                        std::vector<bool> hole(set.size(), false);
                        for (size_t i = 0; i < set.size() && !long_run; i++)
                            hole[i] = rt_rng_below(&rng, 23) == 0;
                        if (!long_run && launch_no % 5 == 0 && set.size() > 2 * w)
                            for (size_t i = w; i < 2 * w; i++)
                                hole[i] = true;
                        launch_no++;
                        char what[96];
                        std::snprintf(what, sizeof what, "%s bvh%u packet:%u %s%s k=%u", sc.name,
                                      arity, w, rt_trav_scheme_name((rt_trav_scheme)scheme),
                                      a ? " any-hit" : "", cfg.short_k);
                        uint64_t f0 = s.failures;
                        compare_launch(&s, tb, cfg, w, spill_base, set, hole, what, false);
                        if (getenv("TB_VERBOSE") && s.failures != f0)
                            std::printf("  launch %s: %llu failed\n", what, (unsigned long long)(s.failures - f0));
                    }
            std::free(image);
        }
    }
    rt_check(&s, g_errors == 0, "%llu rays of correct images ended with an error status",
             (unsigned long long)g_errors);
    rt_check(&s, g_ctr[4] > 0 && g_ctr[8] > 0 && g_ctr[9] > 0 && g_exec[3] > g_exec[0],
             "restarts, spills, fills or multi-group box issues were never exercised");
    std::printf("  %llu rays in %llu packets, RTL == C model: %llu node fetches, %llu box issues "
                "(%.3f of %u lanes useful), %llu triangle issues (%.3f of %u lanes useful), "
                "%llu restarts, %llu bytes spilled, %llu filled\n",
                (unsigned long long)g_rays, (unsigned long long)g_exec[7],
                (unsigned long long)g_exec[0], (unsigned long long)g_exec[3],
                (double)g_exec[4] / (double)(g_exec[3] * kBoxLanes), kBoxLanes,
                (unsigned long long)g_exec[5], (double)g_exec[6] / (double)(g_exec[5] * kTriLanes),
                kTriLanes, (unsigned long long)g_ctr[4], (unsigned long long)g_ctr[8],
                (unsigned long long)g_ctr[9]);

    // ---- corrupt images and a refused scheme: the C model's status, no hang ----
    {
        g_errors = 0;
        std::vector<rt_ray> closest, any;
        make_rays(&scenes[0], &rng, 64, closest, any);
        std::vector<bool> hole(closest.size(), false);
        for (uint32_t arity : {2u, 4u}) {
            uint8_t *image;
            size_t bytes;
            if (rt_scene_build_image(&scenes[0], arity, 4, 16, &image, &bytes) != 0)
                continue;
            rt_bvh_header hdr;
            std::memcpy(&hdr, image, sizeof hdr);
            struct Corruption {
                const char *name;
                uint32_t offset, value;
            } kinds[] = {
                {"child index out of range", RT_BVH_REF_OFF(arity, 0), hdr.node_count + 5},
                {"leaf past the triangles", RT_BVH_REF_OFF(arity, 1), rt_bvh_leaf_ref(hdr.tri_count, 4)},
                {"child count 0", RT_BVH_META_OFF(arity), 0},
                {"cycle to the root", RT_BVH_REF_OFF(arity, 0), 0},
            };
            for (const Corruption &k : kinds) {
                std::vector<uint8_t> bad(image, image + bytes);
                rt_put_le32(bad.data() + hdr.node_offset + k.offset, k.value);
                uint32_t spill_base;
                place(tb, bad.data(), bad.size(), &spill_base);
                for (uint32_t scheme : {0u, 1u, 2u, 3u}) {
                    rt_trav_cfg cfg = base_cfg(bad.data());
                    cfg.scheme = scheme;
                    cfg.short_k = 4;
                    cfg.max_visits = 4096;
                    char what[96];
                    std::snprintf(what, sizeof what, "corrupt bvh%u (%s) %s", arity, k.name,
                                  rt_trav_scheme_name((rt_trav_scheme)scheme));
                    compare_launch(&s, tb, cfg, 8, spill_base, closest, hole, what, true);
                }
            }
            std::free(image);
        }
        rt_check(&s, g_errors > 0, "corrupt images produced no error status");
        std::printf("  corrupt images and parent backtrack: %llu rays ended with an error status, "
                    "as in the C model\n", (unsigned long long)g_errors);
    }
    std::printf("  %llu cycles simulated\n", (unsigned long long)tb.cycles);
    for (rt_scene &sc : scenes)
        rt_scene_free(&sc);
    return rt_suite_end(&s);
}
