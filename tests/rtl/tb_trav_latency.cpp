// tb_trav_latency: the traversal core's single-ray latency, predicted by hand
// and asserted exactly (issue 18, docs/timing.md).
//
// One ray at a time goes through rt_trav_core, with the platform's memory
// timing model (sim/mem/rt_mem_model) behind the port, answering as the
// platform does: a request accepted in cycle c is answered in the cycle
// MemModel::access(c, ...) returns. The cycles from the ray's handshake on
// the ray port to its result's handshake on the result port must equal a sum
// of named stage latencies, step by step, written out for each BVH:
//
//   one leaf      a root with one child, a leaf of one triangle
//   two leaves    a root with two leaf children, the near one hit
//   path of 8     eight interior nodes in a chain, each with a side leaf
//                 behind the hit, the near leaf at the bottom
//
// each as BVH2 and BVH4 (tests/rtl/tb_latency.h builds them and sums the
// stages), under each traversal scheme (full stack with spills and fills, short stack,
// restart trail, parent backtrack), closest and any hit, and three memory
// set-ups (the default cache, cold; no cache; a DRAM of another latency).
// The unit latencies are read from rtl_model/rtl/rt_pkg.sv and combined as
// that file combines them; the memory latency of each access follows the
// rules of rt_mem_model.h for a lone requester (line hit, line miss to DRAM,
// write-through spill), from the addresses the step list names.
//
// Then a real launch, latency-bound: rays of the Cornell box one at a time
// under the restart trail (any hit), each predicted from its counters
// (nodes, box tests, leaves, triangle tests, restarts) and the latencies the
// memory model gave its requests.
//
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "Vrt_trav_core.h"
#include "tb_core.h"
#include "tb_latency.h"
#include "verilated.h"

#include "rt_bvh.h"
#include "rt_mem_model.h"
#include "rt_scenes.h"
#include "rt_testgen.h"
#include "rt_trav.h"

using namespace tblat;

namespace {

const uint32_t kImageAddr = 0x1000;
const uint32_t kSpillStride = 4096;

// ---- the core, one ray at a time, behind the memory timing model ----

struct RayResult {
    uint64_t cycles;      // ray handshake to result handshake
    uint32_t status, hit, prim;
    uint32_t ctr[RT_TRAV_COUNTER_FIELDS];
    std::vector<Access> log;
};

class Bench {
  public:
    Bench() : m_(new Vrt_trav_core), mem(mem_.bytes) {}
    ~Bench() { m_->final(); delete m_; }

  private:
    Vrt_trav_core *m_;
    TbTimedMemory mem_;

  public:
    std::vector<uint8_t> &mem;

    void reset()
    {
        m_->rst_ni = 0;
        m_->ray_valid_i = 0;
        m_->res_ready_i = 0;
        m_->mem_req_ready_i = 0;
        m_->mem_rsp_valid_i = 0;
        m_->stat_clear_i = 0;
        m_->stat_count_i = 0;
        m_->cfg_policy_i = 0;      // mimd
        m_->cfg_group_all_i = 1;
        m_->cfg_group_log2_i = 2;
        m_->cfg_rule_i = 0;
        m_->cfg_refill_i = 1;      // RefillLane
        m_->ray_hole_i = 0;
        m_->ray_last_i = 0;
        m_->cfg_pass_switch_i = 2;
        m_->work_left_i = 0;
        for (int i = 0; i < 3; i++)
            tick(nullptr);
        m_->rst_ni = 1;
        tick(nullptr);
    }

    void configure(const rt_trav_cfg &cfg, uint32_t spill_base)
    {
        tb_core_configure(*m_, cfg, spill_base, kSpillStride);
    }

    // A launch with at most in_flight rays in the core at once (set-up
    // included): the cycles from the first ray's handshake to the last
    // result's; false on a hang. log gets every memory request.
    bool launch(const std::vector<rt_ray> &rays, unsigned in_flight, rtsim::MemModel &model,
                uint64_t *cycles, std::vector<Access> *log)
    {
        Vrt_trav_core &m = *m_;
        mem_.model = &model;
        mem_.log = log;
        log->clear();
        m.res_ready_i = 1;
        size_t next = 0, done = 0, inside = 0;
        uint64_t first = 0, last = 0, idle = 0;
        while (done < rays.size() && idle < 200000) {
            m.ray_valid_i = next < rays.size() && inside < in_flight;
            if (m.ray_valid_i) {
                const rt_ray &r = rays[next];
                for (int a = 0; a < 3; a++) {
                    m.ray_org_i[a] = r.org[a];
                    m.ray_dir_i[a] = r.dir[a];
                }
                m.ray_id_i = (uint32_t)next;
                m.ray_tmin_i = r.tmin;
                m.ray_tmax_i = r.tmax;
            }
            idle++;
            tick([&] {
                if (m.ray_valid_i && m.ray_ready_o) {
                    if (next == 0)
                        first = cycle_;
                    next++;
                    inside++;
                }
                if (m.res_valid_o) {
                    done++;
                    inside--;
                    last = cycle_;
                    idle = 0;
                }
            });
        }
        m.ray_valid_i = 0;
        m.res_ready_i = 0;
        for (int i = 0; i < 4; i++)
            tick(nullptr);
        mem_.model = nullptr;
        *cycles = last - first;
        return done == rays.size() && mem_.idle();
    }

    // One ray through the core; false when no result comes within limit cycles.
    bool run(const rt_ray &r, rtsim::MemModel &model, RayResult *out, uint64_t limit = 200000)
    {
        Vrt_trav_core &m = *m_;
        mem_.model = &model;
        mem_.log = &out->log;
        out->log.clear();
        m.res_ready_i = 1;
        for (int a = 0; a < 3; a++) {
            m.ray_org_i[a] = r.org[a];
            m.ray_dir_i[a] = r.dir[a];
        }
        m.ray_id_i = 7;
        m.ray_tmin_i = r.tmin;
        m.ray_tmax_i = r.tmax;
        m.ray_valid_i = 1;
        bool sent = false, done = false;
        uint64_t start = 0;
        for (uint64_t n = 0; n < limit && !done; n++) {
            tick([&] {
                if (!sent && m.ray_ready_o) {
                    sent = true;
                    start = cycle_;
                }
                if (m.res_valid_o) {   // taken at this edge (res_ready_i is 1)
                    done = true;
                    out->cycles = cycle_ - start;
                    out->status = m.res_status_o;
                    out->hit = m.res_hit_o;
                    out->prim = m.res_prim_o;
                    for (unsigned i = 0; i < RT_TRAV_COUNTER_FIELDS; i++)
                        out->ctr[i] = m.res_ctr_o[i];
                }
            });
            if (sent)
                m.ray_valid_i = 0;
        }
        m.ray_valid_i = 0;
        m.res_ready_i = 0;
        // the port idle again: no response left over
        for (int i = 0; i < 4; i++)
            tick(nullptr);
        mem_.model = nullptr;
        return done && mem_.idle();
    }

  private:
    uint64_t cycle_ = 0;

    // One cycle, as the platform's Accelerator::tick: offer the oldest due
    // response, evaluate, take the request (its ready cycle from the model),
    // then the rising edge. at_edge runs after the evaluation.
    template <class F> void tick(F at_edge)
    {
        Vrt_trav_core &m = *m_;
        mem_.drive(m);
        m.clk_i = 0;
        m.eval();
        if constexpr (!std::is_same<F, std::nullptr_t>::value)
            at_edge();
        mem_.accept(m);
        m.clk_i = 1;
        m.eval();
        cycle_++;
    }
};

// Put image at kImageAddr with the spill areas after it; *cfg from its
// header, with 2 stack entries on chip (so full stacks spill), 64 in all,
// short stacks of 8, closest hit. Returns the spill base.
uint32_t load(Bench &tb, const uint8_t *image, size_t bytes, rt_trav_cfg *cfg)
{
    uint32_t end = kImageAddr + (uint32_t)bytes;
    uint32_t spill_base = (end + 63u) & ~63u;
    tb.mem.assign(spill_base + 4 * kSpillStride, 0);
    std::memcpy(tb.mem.data() + kImageAddr, image, bytes);
    rt_bvh_header hdr;
    std::memcpy(&hdr, image, sizeof hdr);
    rt_trav_cfg_from_header(cfg, &hdr, kImageAddr);
    cfg->scheme = RT_TRAV_FULL_STACK;
    cfg->short_k = 8;
    cfg->stack_onchip = 2;
    cfg->stack_capacity = 64;
    cfg->any_hit = 0;
    cfg->max_visits = 1u << 20;
    return spill_base;
}

// ---- Little's law: the cycles a launch gains from a longer DRAM latency ----
// Each request that waits on DRAM waits dL cycles longer, D of them: D * dL
// more cycles of waiting in all. With one ray in flight they add up one after
// another: exactly D * dL more cycles (the same requests miss at either
// latency). With S rays in flight, each waiting on its own requests while
// the others run, a latency-bound launch (S rays always inside, none waiting
// on a unit) overlaps them S at a time: D * dL / S (Little's law: S requests
// in flight, each dL longer). Less overlap (the launch's tail with fewer rays
// inside, rays that wait on the box or triangle unit instead) makes it more;
// docs/timing.md states the tolerance.
void little(rt_suite *s, Bench &tb)
{
    rt_scene sc;
    uint8_t *image;
    size_t bytes;
    if (rt_scene_cornell(&sc) || rt_scene_build_image(&sc, 2, 4, 16, &image, &bytes)) {
        rt_check(s, 0, "Little's law: scene or BVH build failed");
        return;
    }
    rt_rng rng;
    rt_rng_seed(&rng, 1818);
    const uint32_t n = 96;
    std::vector<rt_ray> rays(n);
    rt_rays_random(&sc, &rng, n, rays.data());
    rt_trav_cfg cfg;   // full stack, 2 entries on chip: spills and fills
    tb.configure(cfg, load(tb, image, bytes, &cfg));
    const uint32_t lat[2] = {100, 200};
    for (int cached = 1; cached >= 0; cached--) {
        for (unsigned S : {1u, 2u, 4u}) {
            uint64_t cyc[2], d[2];
            for (int i = 0; i < 2; i++) {
                rtsim::MemConfig mc;
                mc.cache.enabled = cached != 0;
                mc.dram.latency = lat[i];
                rtsim::MemModel model(mc);
                std::vector<Access> log;
                if (!rt_check(s, tb.launch(rays, S, model, &cyc[i], &log), "Little's law: launch hangs"))
                    return;
                d[i] = 0;
                for (const Access &a : log)
                    d[i] += a.dram;
            }
            const uint64_t dl = lat[1] - lat[0], grew = cyc[1] - cyc[0];
            const double want = (double)d[0] * (double)dl / S, ratio = grew / want;
            std::printf("  Little's law, %s, %u in flight: %llu -> %llu cycles for DRAM %u -> %u: +%llu, "
                        "predicted %llu DRAM waits x %llu / %u = %.0f (ratio %.3f)\n",
                        cached ? "cache" : "no cache", S, (unsigned long long)cyc[0],
                        (unsigned long long)cyc[1], lat[0], lat[1], (unsigned long long)grew,
                        (unsigned long long)d[0], (unsigned long long)dl, S, want, ratio);
            if (S == 1)
                rt_check(s, d[0] == d[1] && grew == d[0] * dl,
                         "Little's law, %s, one ray in flight: +%llu cycles for %llu -> %llu DRAM waits, "
                         "predicted exactly %llu", cached ? "cache" : "no cache", (unsigned long long)grew,
                         (unsigned long long)d[0], (unsigned long long)d[1], (unsigned long long)(d[0] * dl));
            else
                rt_check(s, ratio >= 0.95 && ratio <= 1.05,
                         "Little's law, %s, %u rays in flight: +%llu cycles, predicted %.0f (ratio %.3f, "
                         "tolerance 5%%)", cached ? "cache" : "no cache", S, (unsigned long long)grew, want,
                         ratio);
        }
    }
    std::free(image);
    rt_scene_free(&sc);
}

}  // namespace

int main(int argc, char **argv)
{
    Verilated::commandArgs(argc, argv);
    const uint32_t launch_rays = argc > 1 ? (uint32_t)std::strtoul(argv[1], nullptr, 0) : 64;
    const char *pkg = argc > 2 ? argv[2] : "rtl_model/rtl/rt_pkg.sv";
    rt_suite s;
    rt_suite_begin(&s, "rtl-trav-latency");
    Stages st;
    std::string err;
    if (!rt_check(&s, read_stages(pkg, &st, &err), "%s", err.c_str()))
        return rt_suite_end(&s);
    std::printf("  stages from %s: ray set-up %u, FP multiply %u, box %u, triangle %u cycles\n", pkg,
                st.setup, st.fp_mul, st.box, st.tri);

    const std::vector<MemSetup> mems = latency_mems();
    std::vector<Bvh> bvhs = latency_bvhs();
    const rt_ray ray = latency_ray();
    Bench tb;
    tb.reset();
    unsigned cases = 0, agree = 0;
    // the stages of the one leaf and the path, full stack, default cache
    std::vector<std::pair<std::string, uint64_t>> table[2];
    uint64_t table_total[2] = {0, 0};
    for (Bvh &b : bvhs) {
        rt_trav_cfg base;
        const uint32_t spill_base = load(tb, b.im.bytes.data(), b.im.bytes.size(), &base);
        for_each_variant(base, [&](const rt_trav_cfg &cfg, const std::string &variant) {
            rt_check(&s, latency_cmodel_ok(tb.mem, cfg), "%s, %s: the C model does not hit triangle 0 at t = 10",
                     b.name, variant.c_str());
            for (const MemSetup &ms : mems) {
                const std::string what = std::string(b.name) + ", " + variant + ", " + ms.name;
                tb.configure(cfg, spill_base);
                rtsim::MemModel model(ms.cfg);
                RayResult r;
                if (!rt_check(&s, tb.run(ray, model, &r), "%s: no result, or a response left over",
                              what.c_str()))
                    std::exit(rt_suite_end(&s));
                Predict p(st, ms.cfg, cfg, spill_base);
                steps(p, b.depth, cfg);
                rt_check(&s, r.status == 0 && r.hit == 1 && r.prim == 0, "%s: RTL status %u hit %u prim %u",
                         what.c_str(), r.status, r.hit, r.prim);
                agree += rt_check(&s, r.cycles == p.cycles, "%s: %llu cycles, predicted %llu", what.c_str(),
                                  (unsigned long long)r.cycles, (unsigned long long)p.cycles);
                std::printf("  %-48s %5llu cycles, predicted %5llu\n", what.c_str(),
                            (unsigned long long)r.cycles, (unsigned long long)p.cycles);
                cases++;
                if (b.arity == 2 && b.depth != 1 && cfg.scheme == RT_TRAV_FULL_STACK && !cfg.any_hit && &ms == &mems[0]) {
                    table[b.depth != 0] = p.by_stage;
                    table_total[b.depth != 0] = p.cycles;
                }
            }
        });
    }
    for (int t = 0; t < 2; t++) {
        std::printf("  %s, full stack, default cache, by stage (docs/timing.md):\n",
                    t ? "path of 8" : "one leaf");
        for (const auto &kv : table[t])
            std::printf("    %-40s %5llu\n", kv.first.c_str(), (unsigned long long)kv.second);
        std::printf("    %-40s %5llu\n", "total", (unsigned long long)table_total[t]);
    }

    // ---- a real launch, one ray at a time: the sum of its step latencies ----
    {
        rt_scene sc;
        uint8_t *image;
        size_t bytes;
        if (rt_scene_cornell(&sc) || rt_scene_build_image(&sc, 2, 4, 16, &image, &bytes)) {
            rt_check(&s, 0, "Cornell box: scene or BVH build failed");
            return rt_suite_end(&s);
        }
        rt_rng rng;
        rt_rng_seed(&rng, 18);
        std::vector<rt_ray> rays(launch_rays);
        rt_rays_shadow(&sc, &rng, launch_rays / 2, rays.data());
        rt_rays_random(&sc, &rng, launch_rays - launch_rays / 2, rays.data() + launch_rays / 2);
        rt_trav_cfg cfg;
        uint32_t spill_base = load(tb, image, bytes, &cfg);
        cfg.scheme = RT_TRAV_RESTART_TRAIL;
        cfg.any_hit = 1;
        tb.configure(cfg, spill_base);
        rtsim::MemModel model;   // the default cache and DRAM, warm after the first rays
        uint64_t sum = 0, mem_sum = 0, hits = 0, restarts = 0;
        for (uint32_t i = 0; i < launch_rays; i++) {
            RayResult r;
            if (!rt_check(&s, tb.run(rays[i], model, &r), "launch ray %u: no result", i))
                break;
            if (!rt_check(&s, r.status == 0, "launch ray %u: status %u", i, r.status))
                continue;
            uint64_t lat = 0;
            for (const Access &a : r.log)
                lat += a.ready - a.cycle;
            const uint64_t N = r.ctr[0], V = r.ctr[1], B = r.ctr[2], T = r.ctr[3], R = r.ctr[4];
            const uint64_t H = r.hit;
            // set-up and check; per node: request, box phase, decide; per
            // box a test cycle; per child entered (every node but the first
            // of each descent, every leaf) a cycle; per leaf: leaf, drain,
            // leaf end; per triangle: request and issue; a hit's tmax
            // product; a pop at every restart and at the end of a miss
            const uint64_t want = (st.setup + 1 + st.fp_mul + 1) + N * (1 + st.box + 1 + 1) + B + lat +
                                  (N - 1 - R + V) + V * (1 + st.tri + 1 + 1) + 2 * T + H * st.fp_mul +
                                  (R + 1 - H);
            rt_check(&s, r.cycles == want,
                     "launch ray %u: %llu cycles, predicted %llu (nodes %llu, boxes %llu, leaves %llu, "
                     "triangles %llu, restarts %llu, memory %llu)",
                     i, (unsigned long long)r.cycles, (unsigned long long)want, (unsigned long long)N,
                     (unsigned long long)B, (unsigned long long)V, (unsigned long long)T,
                     (unsigned long long)R, (unsigned long long)lat);
            rt_check(&s, r.log.size() == N + T, "launch ray %u: %zu memory requests, %llu nodes + %llu triangles",
                     i, r.log.size(), (unsigned long long)N, (unsigned long long)T);
            sum += r.cycles;
            mem_sum += lat;
            hits += H;
            restarts += R;
        }
        std::printf("  Cornell box, restart trail, any hit, %u rays one at a time: %llu cycles = the "
                    "sum of their steps (%llu of them memory), %llu hits, %llu restarts\n",
                    launch_rays, (unsigned long long)sum, (unsigned long long)mem_sum,
                    (unsigned long long)hits, (unsigned long long)restarts);
        rt_check(&s, hits > 0 && hits < launch_rays && restarts > 0,
                 "real launch: %llu hits and %llu restarts of %u rays: not every path exercised",
                 (unsigned long long)hits, (unsigned long long)restarts, launch_rays);
        std::free(image);
        rt_scene_free(&sc);
    }
    little(&s, tb);
    std::printf("  %u single-ray cases, %u of them measured = predicted\n", cases, agree);
    return rt_suite_end(&s);
}
