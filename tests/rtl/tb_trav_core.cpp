// tb_trav_core: the Verilated traversal core against the C model, ray by ray.
//
// For each scene, arity, scheme and ray kind (closest hit, any hit) one launch
// runs a ray set through rt_trav_core (which sets the rays up in RTL) and
// through rt_ray_setup() and rt_traverse(); every result
// must agree bit for bit: status, hit, primitive, t, u, v and the ten per-ray
// counters, and the launch counters must equal the C-model sums. The memory
// behind the port answers after a random latency and in random order, and
// refuses requests at random. Each correct-image launch runs again under the
// stencil (cfg_policy_i, one group): the same results, and as many slots enabled per
// step kind as the C model's step trace holds steps. Corrupt images check
// that errors are reported with the C model's status and that no slot hangs.
//
// usage: tb_trav_core [rays per launch [stencil|simd]]   (default 700;
// "stencil": the correct-image launches of the room and the soup under the
// stencil only; "simd": those with the full stack and the restart trail
// under every simd:W variant with W up to the slots, whose groups' issues,
// enabled and occupied lanes per step kind equal the C model's rt_sched_run
// under group refill)
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "Vrt_trav_core.h"
#include "rt_regs.h"
#include "tb_core.h"
#include "tb_mem.h"
#include "verilated.h"

#include "rt_exec.h"
#include "rt_scenes.h"
#include "rt_trav.h"

namespace {

const uint32_t kImageAddr = 0x1000;
#ifndef TB_SLOTS
#define TB_SLOTS 4   // the core's NumSlots (its build's -GNumSlots)
#endif
const uint32_t kSlots = TB_SLOTS;

// The step scheduler's policy of a launch: mimd, the stencil (one group of
// every slot) or simd:W (groups of W = 1 << log2, a rule, a refill)
struct Sched {
    bool grouped = false, simd = false;
    uint32_t log2 = 2, rule = RT_SCHED_RULE_MAJORITY, refill = RT_SCHED_REFILL_LANE;
    uint32_t w() const { return simd ? 1u << log2 : kSlots; }
    std::string name() const
    {
        if (!grouped)
            return "mimd";
        if (!simd)
            return "stencil";
        return "simd:" + std::to_string(w()) + (rule == RT_SCHED_RULE_MAJORITY ? ":if-if" : ":while-while") +
               (refill == RT_SCHED_REFILL_LANE ? "+persistent" : "");
    }
};
Sched stencil_sched()
{
    Sched q;
    q.grouped = true;
    return q;
}
const uint32_t kSpillStride = 4096;   // bytes of spill area per slot
const uint64_t kHangCycles = 2000000; // no result for this long: a hang

// Counter totals over the correct-image launches, printed so a run shows
// that spills, fills and restarts were exercised.
uint64_t g_totals[RT_TRAV_COUNTER_FIELDS];

struct Result {
    uint32_t status, hit, prim, t, u, v;
    uint32_t ctr[RT_TRAV_COUNTER_FIELDS];
    bool seen;
};

class Bench {
  public:
    Bench() : model_(new Vrt_trav_core), mem_(0x7a11ceu), mem(mem_.bytes)
    {
        rt_rng_seed(&rng_, 0x5eed);
    }
    ~Bench() { model_->final(); delete model_; }

  private:
    Vrt_trav_core *model_;
    TbMemory mem_;

  public:
    std::vector<uint8_t> &mem;
    void plant_duplicate_response() { mem_.duplicate_next_read = true; }
    uint64_t cycles = 0;
    // FNV-1a over (ray id, cycle) of every result taken: the core's timing,
    // which clock gating must leave unchanged (tests/check_clock_gate.sh)
    uint64_t timing_digest = 0xcbf29ce484222325ull;

    void reset()
    {
        Vrt_trav_core &m = *model_;
        m.rst_ni = 0;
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

    // Run one launch; false on a hang (reported through the suite).
    bool launch(rt_suite *s, const rt_trav_cfg &cfg, uint32_t spill_base,
                const std::vector<rt_ray> &rays, std::vector<Result> &out, const Sched &q)
    {
        Vrt_trav_core &m = *model_;
        m.cfg_policy_i = q.grouped;
        m.cfg_group_all_i = !q.simd;
        m.cfg_group_log2_i = q.log2;
        m.cfg_rule_i = q.rule;
        m.cfg_refill_i = q.refill;
        m.ray_hole_i = 0;
        m.cfg_pass_switch_i = 2;
        m.work_left_i = 0;   // the rays still to come are those on the ray port
        tb_core_configure(m, cfg, spill_base, kSpillStride);
        m.stat_clear_i = 1;
        tick();
        m.stat_clear_i = 0;
        m.stat_count_i = 1;
        launch_cycles = 0;

        out.assign(rays.size(), Result{});
        size_t next = 0, done = 0;
        uint64_t last_progress = cycles;
        while (done < rays.size()) {
            // inputs for this cycle
            m.ray_valid_i = next < rays.size();
            // in launch order: the last of each batch of W, and of the launch
            m.ray_last_i = (next + 1) % q.w() == 0 || next + 1 == rays.size();
            if (next < rays.size())
                drive_ray(next, rays[next]);
            m.res_ready_i = rt_rng_below(&rng_, 8) != 0;
            mem_.drive(m);
            m.clk_i = 0;
            m.eval();

            // handshakes at this edge
            if (m.ray_valid_i && m.ray_ready_o)
                next++;
            mem_.accept(m);
            if (m.res_valid_o && m.res_ready_i) {
                uint32_t id = m.res_id_o;
                if (!rt_check(s, id < out.size() && !out[id].seen, "result for unknown ray id %u", id))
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
                for (uint64_t w : {(uint64_t)id, cycles}) {
                    timing_digest ^= w;
                    timing_digest *= 0x100000001b3ull;
                }
            }
            m.clk_i = 1;
            m.eval();
            cycles++;
            launch_cycles++;
            if (cycles - last_progress > kHangCycles) {
                rt_check(s, 0, "no result for %llu cycles: the core hangs",
                         (unsigned long long)kHangCycles);
                return false;
            }
        }
        m.ray_valid_i = 0;
        m.res_ready_i = 0;
        m.stat_count_i = 0;
        // let the last handshake's counters settle
        tick();
        return true;
    }

    uint32_t stat(unsigned i) const { return model_->stat_ctr_o[i]; }
    uint32_t stat_slots(unsigned i) const { return model_->stat_slots_o[i]; }
    uint64_t launch_cycles = 0;   // cycles counted into the slot-cycles
    // stencil: passes (k), enabled slots (4 + k), occupied slots (8 + k) of kind k
    uint32_t stat_stencil(unsigned i) const { return model_->stat_stencil_o[i]; }
    uint32_t stat_rays() const { return model_->stat_rays_o; }
    uint32_t stat_box_busy() const { return model_->stat_box_busy_o; }
    uint32_t stat_tri_busy() const { return model_->stat_tri_busy_o; }
    uint32_t stat_errors() const { return model_->stat_errors_o; }
    bool busy() const { return model_->busy_o; }

  private:
    rt_rng rng_;

    void tick()
    {
        model_->clk_i = 0;
        model_->eval();
        model_->clk_i = 1;
        model_->eval();
        cycles++;
    }

    void drive_ray(uint32_t id, const rt_ray &r)
    {
        Vrt_trav_core &m = *model_;
        m.ray_id_i = id;
        for (int a = 0; a < 3; a++) {
            m.ray_org_i[a] = r.org[a];
            m.ray_dir_i[a] = r.dir[a];
        }
        m.ray_tmin_i = r.tmin;
        m.ray_tmax_i = r.tmax;
    }

};

struct SceneCase {
    rt_scene scene;
    std::vector<rt_ray> rays;     // closest-hit launches
    std::vector<rt_ray> shadow;   // any-hit launches
};

void make_rays(SceneCase &c, rt_rng *r, uint32_t n, int inside, const float *in_lo,
               const float *in_hi)
{
    uint32_t side = 1;
    while ((side + 1) * (side + 1) <= n / 2)
        side++;
    std::vector<rt_ray> v(side * side);
    rt_camera cam;
    rt_camera_default(&c.scene, &cam);
    rt_rays_primary(&cam, side, side, v.data());
    c.rays = v;
    uint32_t rest = n > side * side ? n - side * side : 0;
    std::vector<rt_ray> w(rest);
    uint32_t q = rest / 4;
    rt_rays_random(&c.scene, r, q, w.data());
    rt_rays_axis(&c.scene, r, q, w.data() + q);
    rt_rays_vertex(&c.scene, r, q, 1.0f, w.data() + 2 * q);
    if (inside)
        rt_rays_from_region(r, in_lo, in_hi, rest - 3 * q, w.data() + 3 * q);
    else
        rt_rays_random(&c.scene, r, rest - 3 * q, w.data() + 3 * q);
    c.rays.insert(c.rays.end(), w.begin(), w.end());
    std::vector<rt_ray> sh(n);
    rt_rays_shadow(&c.scene, r, n / 2, sh.data());
    c.shadow.assign(sh.begin(), sh.begin() + n / 2);
    c.shadow.insert(c.shadow.end(), c.rays.begin(), c.rays.begin() + (n - n / 2));
}

// One launch on both engines; compare everything.
// Under the stencil: launch sums of the C model's steps per kind.
uint64_t g_stencil_steps[RT_STEP_KINDS], g_stencil_passes;
// Slot-cycles of the launches by class, [grouped][class].
uint64_t g_slot_cycles[2][7];
// simd launches: rays, and those whose groups' issues were checked equal
uint64_t g_simd_rays, g_simd_exact_rays;

void compare_launch(rt_suite *s, Bench &tb, const rt_trav_cfg &cfg, uint32_t spill_base,
                    const std::vector<rt_ray> &rays, const char *what, bool corrupt,
                    uint64_t *errors_seen, const Sched &q = Sched())
{
    const bool stencil = q.grouped;
    std::vector<Result> got;
    if (!tb.launch(s, cfg, spill_base, rays, got, q))
        std::exit(rt_suite_end(s));
    rt_mem mem = {tb.mem.data(), tb.mem.size()};
    uint64_t sum[RT_TRAV_COUNTER_FIELDS] = {0}, steps[RT_STEP_KINDS] = {0};
    uint32_t errors = 0;
    // every ray's step trace, kept for the C model's schedule of a simd
    // launch: ray i's steps_len[i] steps, the first ones at steps_at[i] of
    // all_steps (all of them: the trace buffer holds any ray of these tests)
    std::vector<uint8_t> trace(1u << 16), all_steps;
    std::vector<size_t> steps_at;
    std::vector<uint32_t> steps_len;
    for (size_t i = 0; i < rays.size(); i++) {
        rt_hit h;
        rt_trav_counters c;
        rt_ray_prep p = rt_ray_setup(&rays[i]);
        rt_step_trace tr = {trace.data(), 0, (uint32_t)trace.size()};
        rt_trav_status st = rt_traverse_steps(&mem, &cfg, &p, &h, &c, &tr);
        const uint32_t kept = tr.len < tr.cap ? tr.len : tr.cap;
        for (uint32_t k = 0; k < kept; k++)
            steps[trace[k]]++;
        if (q.simd) {
            steps_at.push_back(all_steps.size());
            steps_len.push_back(tr.len);
            all_steps.insert(all_steps.end(), trace.begin(), trace.begin() + kept);
        }
        const Result &r = got[i];
        const uint32_t *cc = &c.nodes;
        if (!rt_check(s, r.status == (uint32_t)st, "%s ray %zu: status %u, C model %u (%s)", what,
                      i, r.status, (unsigned)st, rt_trav_status_name(st)))
            continue;
        if (st != RT_TRAV_OK) {
            errors++;
            continue;
        }
        rt_check(s, r.hit == h.hit && r.prim == h.prim && r.t == h.t && r.u == h.u && r.v == h.v,
                 "%s ray %zu: RTL hit %u prim %u t %08x u %08x v %08x, C model %u %u %08x %08x %08x",
                 what, i, r.hit, r.prim, r.t, r.u, r.v, h.hit, h.prim, h.t, h.u, h.v);
        for (unsigned k = 0; k < RT_TRAV_COUNTER_FIELDS; k++) {
            rt_check(s, r.ctr[k] == cc[k], "%s ray %zu: counter %u is %u, C model %u", what, i, k,
                     r.ctr[k], cc[k]);
            sum[k] += r.ctr[k];
        }
    }
    rt_check(s, tb.stat_rays() == rays.size(), "%s: launch counted %u rays, sent %zu", what,
             tb.stat_rays(), rays.size());
    rt_check(s, tb.stat_errors() == errors, "%s: launch counted %u errors, C model %u", what,
             tb.stat_errors(), errors);
    rt_check(s, !tb.busy(), "%s: a slot is still busy after the last result", what);
    if (stencil && !corrupt) {
        // every step ran in a pass of its kind, once; no pass ran more
        // slots than hold a ray, nor more than the core has
        uint64_t passes = 0, occupied = 0;
        for (unsigned k = 0; k < RT_STEP_KINDS; k++) {
            const uint64_t np = tb.stat_stencil(k), en = tb.stat_stencil(4 + k), occ = tb.stat_stencil(8 + k);
            rt_check(s, en == steps[k], "%s: stencil enabled %llu slots for %s steps, C model %llu steps",
                     what, (unsigned long long)en, rt_step_kind_name((rt_step_kind)k),
                     (unsigned long long)steps[k]);
            rt_check(s, en >= np && en <= occ && occ <= np * q.w(),
                     "%s: stencil %s: %llu passes, %llu enabled, %llu occupied", what,
                     rt_step_kind_name((rt_step_kind)k), (unsigned long long)np,
                     (unsigned long long)en, (unsigned long long)occ);
            g_stencil_steps[k] += steps[k];
            passes += np;
            occupied += occ;
        }
        // every slot of every pass held a ray or was empty, with rays to
        // come (empty 0) or none (empty 1)
        const uint64_t empty0 = tb.stat_stencil(12), empty1 = tb.stat_stencil(13);
        rt_check(s, occupied + empty0 + empty1 == passes * q.w(),
                 "%s: %llu occupied + %llu + %llu empty slots in %llu passes of %u slots", what,
                 (unsigned long long)occupied, (unsigned long long)empty0, (unsigned long long)empty1,
                 (unsigned long long)passes, q.w());
        g_stencil_passes += passes;
        if (q.simd && q.refill == RT_SCHED_REFILL_GROUP && errors == 0) {
            // each group's issues are its batch's: the C model's, exactly
            std::vector<rt_step_trace> traces(rays.size());
            for (size_t i = 0; i < rays.size(); i++) {
                const size_t end = i + 1 < rays.size() ? steps_at[i + 1] : all_steps.size();
                traces[i] = {all_steps.data() + steps_at[i], steps_len[i], (uint32_t)(end - steps_at[i])};
            }
            rt_sched_counters sc = {};
            const rt_sched_cfg c = rt_sched_simd(kSlots, q.w(), q.rule, q.refill);
            rt_check(s, rt_sched_run(traces.data(), (uint32_t)rays.size(), &c, &sc) == 0, "%s: rt_sched_run", what);
            for (unsigned k = 0; k < RT_STEP_KINDS; k++)
                rt_check(s, tb.stat_stencil(k) == sc.passes[k] && tb.stat_stencil(4 + k) == sc.enabled[k] &&
                                tb.stat_stencil(8 + k) == sc.occupied[k],
                         "%s: %s issues %u, lanes enabled %u, occupied %u; C model %llu, %llu, %llu", what,
                         rt_step_kind_name((rt_step_kind)k), tb.stat_stencil(k), tb.stat_stencil(4 + k),
                         tb.stat_stencil(8 + k), (unsigned long long)sc.passes[k],
                         (unsigned long long)sc.enabled[k], (unsigned long long)sc.occupied[k]);
            rt_check(s, empty0 + empty1 == sc.empty_wait + sc.empty_done,
                     "%s: %llu empty lanes, C model %llu", what, (unsigned long long)(empty0 + empty1),
                     (unsigned long long)(sc.empty_wait + sc.empty_done));
            g_simd_exact_rays += rays.size();
        }
        if (q.simd)
            g_simd_rays += rays.size();
    }
    // slot-cycles: each slot in each launch cycle in exactly one class
    uint64_t slot_sum = 0;
    for (unsigned k = 0; k < 7; k++)
        slot_sum += tb.stat_slots(k);
    rt_check(s, slot_sum == kSlots * tb.launch_cycles,
             "%s: slot-cycles sum to %llu, %u slots x %llu cycles = %llu", what,
             (unsigned long long)slot_sum, kSlots, (unsigned long long)tb.launch_cycles,
             (unsigned long long)(kSlots * tb.launch_cycles));
    rt_check(s, stencil || tb.stat_slots(5) == 0, "%s: %u slot-cycles held by the stencil under mimd",
             what, tb.stat_slots(5));
    for (unsigned k = 0; k < 7; k++)
        g_slot_cycles[stencil][k] += tb.stat_slots(k);
    if (!stencil)
        for (unsigned k = 0; k < RT_REG_STENCIL_COUNT; k++)
            rt_check(s, tb.stat_stencil(k) == 0, "%s: stencil counter %u is %u under mimd", what, k,
                     tb.stat_stencil(k));
    // every box and triangle test takes one unit-cycle of one of the units
    if (!corrupt && errors == 0) {
        rt_check(s, tb.stat_box_busy() == (uint32_t)sum[2],
                 "%s: the box units accepted %u tests, the rays made %llu", what, tb.stat_box_busy(),
                 (unsigned long long)sum[2]);
        rt_check(s, tb.stat_tri_busy() == (uint32_t)sum[3],
                 "%s: the triangle units accepted %u tests, the rays made %llu", what,
                 tb.stat_tri_busy(), (unsigned long long)sum[3]);
    }
    if (!corrupt) {
        for (unsigned k = 0; k < RT_TRAV_COUNTER_FIELDS; k++)
            g_totals[k] += sum[k];
        for (unsigned k = 0; k < RT_TRAV_COUNTER_FIELDS; k++)
            rt_check(s, tb.stat(k) == (uint32_t)sum[k], "%s: launch counter %u is %u, sum %llu",
                     what, k, tb.stat(k), (unsigned long long)sum[k]);
    }
    *errors_seen += errors;
}

void place(Bench &tb, const uint8_t *image, size_t bytes, uint32_t *spill_base)
{
    uint32_t end = kImageAddr + (uint32_t)bytes;
    *spill_base = (end + 63u) & ~63u;
    tb.mem.assign(*spill_base + kSlots * kSpillStride, 0);
    std::memcpy(tb.mem.data() + kImageAddr, image, bytes);
}

rt_trav_cfg base_cfg(const uint8_t *image)
{
    rt_bvh_header hdr;
    std::memcpy(&hdr, image, sizeof hdr);  // little-endian host
    rt_trav_cfg cfg;
    rt_trav_cfg_from_header(&cfg, &hdr, kImageAddr);
    cfg.stack_onchip = 2;      // small, so full stacks spill
    cfg.stack_capacity = 256;
    cfg.max_visits = 1u << 20;
    return cfg;
}

}  // namespace

int main(int argc, char **argv)
{
    Verilated::commandArgs(argc, argv);
    uint32_t n = argc > 1 ? (uint32_t)std::strtoul(argv[1], nullptr, 0) : 700;
    // "stencil": the correct-image launches under the stencil only
    const bool only_stencil = argc > 2 && std::strcmp(argv[2], "stencil") == 0;
    // "simd": the same launches under every simd:W variant (W up to the
    // slots) only
    const bool only_simd = argc > 2 && std::strcmp(argv[2], "simd") == 0;
    std::vector<Sched> variants;
    for (uint32_t log2 = 2; (1u << log2) <= kSlots; log2++)
        for (uint32_t rule : {RT_SCHED_RULE_LEAF_LAST, RT_SCHED_RULE_MAJORITY})
            for (uint32_t refill : {RT_SCHED_REFILL_GROUP, RT_SCHED_REFILL_LANE}) {
                Sched q;
                q.grouped = q.simd = true;
                q.log2 = log2;
                q.rule = rule;
                q.refill = refill;
                variants.push_back(q);
            }
    // "fault": one launch whose memory answers a read twice; the core's
    // assertions (built with --assert) must stop it (suite rtl-assertions)
    const bool fault = argc > 2 && std::strcmp(argv[2], "fault") == 0;
    rt_suite s;
    rt_suite_begin(&s, only_simd ? "rtl-simd" : "rtl-trav-core");
    rt_rng rng;
    rt_rng_seed(&rng, 2026);

    // ---- scenes ----
    std::vector<SceneCase> cases(4);
    const float soup_lo[3] = {-4, -4, -4}, soup_hi[3] = {4, 4, 4};
    const float centre[3] = {0, 0, 0};
    const float inner_lo[3] = {-0.5f, -0.5f, -0.5f}, inner_hi[3] = {0.5f, 0.5f, 0.5f};
    float box_lo[3], box_hi[3];
    if (rt_scene_cornell(&cases[0].scene) || rt_scene_icosphere(&cases[1].scene, 3, centre, 2.0f) ||
        rt_scene_soup(&cases[2].scene, &rng, 3000, soup_lo, soup_hi, 0.05f, 1.0f) ||
        rt_scene_axis_grid(&cases[3].scene, 8, 8, 3)) {
        std::fprintf(stderr, "tb_trav_core: out of memory building scenes\n");
        return 1;
    }
    rt_scene_cornell_box_interior(0, box_lo, box_hi);
    make_rays(cases[0], &rng, n, 1, box_lo, box_hi);
    make_rays(cases[1], &rng, n, 1, inner_lo, inner_hi);
    make_rays(cases[2], &rng, n, 0, nullptr, nullptr);
    make_rays(cases[3], &rng, n, 0, nullptr, nullptr);

    Bench tb;
    tb.reset();
    if (fault) {
        SceneCase &c = cases[0];
        uint8_t *image;
        size_t bytes;
        if (rt_scene_build_image(&c.scene, 2, 4, 16, &image, &bytes) != 0) {
            std::fprintf(stderr, "tb_trav_core: BVH build failed\n");
            return 1;
        }
        uint32_t spill_base;
        place(tb, image, bytes, &spill_base);
        std::vector<rt_ray> rays = c.rays;
        rays.resize(std::min<size_t>(rays.size(), 16));
        std::vector<Result> got;
        tb.plant_duplicate_response();
        tb.launch(&s, base_cfg(image), spill_base, rays, got, Sched());
        std::free(image);
        std::printf("FAIL rtl-assertions: a duplicated memory response went unnoticed\n");
        return 1;
    }
    uint64_t rays_per_scheme[4] = {0}, rays_stencil = 0, errors = 0;
    unsigned launch_no = 0;
    for (size_t ci = 0; ci < cases.size(); ci++) {
        // the stencil-only run (suite rtl-stencil): the room and the
        // 3,000-triangle soup
        if ((only_stencil || only_simd) && (ci == 1 || ci == 3))
            continue;
        SceneCase &c = cases[ci];
        const std::vector<rt_ray> &rays = c.rays, &shadow = c.shadow;
        for (uint32_t arity : {2u, 4u}) {
            uint8_t *image;
            size_t bytes;
            if (rt_scene_build_image(&c.scene, arity, 4, 16, &image, &bytes) != 0) {
                rt_check(&s, 0, "%s: BVH%u build failed", c.scene.name, arity);
                continue;
            }
            uint32_t spill_base;
            place(tb, image, bytes, &spill_base);
            for (uint32_t scheme = 0; scheme < 4; scheme++) {
                for (uint32_t any = 0; any < 2; any++) {
                    rt_trav_cfg cfg = base_cfg(image);
                    cfg.scheme = scheme;
                    cfg.short_k = 1 + launch_no % RT_TRAV_SHORT_STACK_MAX;
                    cfg.any_hit = any;
                    launch_no++;
                    char what[96];
                    std::snprintf(what, sizeof what, "%s bvh%u %s%s k=%u", c.scene.name, arity,
                                  rt_trav_scheme_name((rt_trav_scheme)scheme),
                                  any ? " any-hit" : "", cfg.short_k);
                    const std::vector<rt_ray> &set = any ? shadow : rays;
                    if (only_simd) {
                        // the full stack and the restart trail (the other schemes' steps are
                        // checked under the stencil)
                        if (scheme != RT_TRAV_FULL_STACK && scheme != RT_TRAV_RESTART_TRAIL)
                            continue;
                        for (const Sched &q : variants) {
                            std::string sw = std::string(what) + " " + q.name();
                            compare_launch(&s, tb, cfg, spill_base, set, sw.c_str(), false, &errors, q);
                        }
                        continue;
                    }
                    if (!only_stencil) {
                        compare_launch(&s, tb, cfg, spill_base, set, what, false, &errors);
                        rays_per_scheme[scheme] += set.size();
                    }
                    // the same launch under the stencil: the same results
                    std::string sw = std::string(what) + " stencil";
                    compare_launch(&s, tb, cfg, spill_base, set, sw.c_str(), false, &errors, stencil_sched());
                    rays_stencil += set.size();
                }
            }
            std::free(image);
        }
    }
    for (uint32_t scheme = 0; scheme < 4 && !only_stencil && !only_simd; scheme++)
        std::printf("  %-17s %llu rays, RTL == C model\n",
                    rt_trav_scheme_name((rt_trav_scheme)scheme),
                    (unsigned long long)rays_per_scheme[scheme]);
    std::printf("  totals: %llu nodes, %llu leaves, %llu box tests, %llu triangle tests, "
                "%llu restarts, %llu bytes spilled, %llu filled\n",
                (unsigned long long)g_totals[0], (unsigned long long)g_totals[1],
                (unsigned long long)g_totals[2], (unsigned long long)g_totals[3],
                (unsigned long long)g_totals[4], (unsigned long long)g_totals[8],
                (unsigned long long)g_totals[9]);
    if (!only_simd) {
        uint64_t en = 0;
        for (unsigned k = 0; k < RT_STEP_KINDS; k++)
            en += g_stencil_steps[k];
        std::printf("  stencil: %llu rays, RTL == C model; %llu steps (set-up %llu, node %llu, leaf %llu, "
                    "pop %llu) in %llu passes, %.3f of %u slots enabled per pass\n",
                    (unsigned long long)rays_stencil, (unsigned long long)en,
                    (unsigned long long)g_stencil_steps[0], (unsigned long long)g_stencil_steps[1],
                    (unsigned long long)g_stencil_steps[2], (unsigned long long)g_stencil_steps[3],
                    (unsigned long long)g_stencil_passes,
                    g_stencil_passes ? (double)en / (double)g_stencil_passes / kSlots : 0.0, kSlots);
        rt_check(&s, g_stencil_passes > 0 && en < g_stencil_passes * kSlots,
                 "stencil: %llu passes, every slot enabled in every pass", (unsigned long long)g_stencil_passes);
    }
    if (only_simd) {
        std::printf("  simd: %zu variants, %llu rays, RTL == C model; the groups' issues equal the C model's "
                    "under group refill (%llu rays)\n", variants.size(), (unsigned long long)g_simd_rays,
                    (unsigned long long)g_simd_exact_rays);
        rt_check(&s, g_simd_exact_rays > 0 && g_simd_exact_rays < g_simd_rays,
                 "simd: %llu of %llu rays under group refill", (unsigned long long)g_simd_exact_rays,
                 (unsigned long long)g_simd_rays);
    }
    for (int st = only_stencil || only_simd ? 1 : 0; st < 2; st++) {
        uint64_t all = 0;
        for (int k = 0; k < 7; k++)
            all += g_slot_cycles[st][k];
        std::printf("  slot-cycles %s: busy %.3f memory %.3f grant %.3f unit %.3f result %.3f held %.3f "
                    "idle %.3f\n", st ? "stencil" : "mimd   ",
                    (double)g_slot_cycles[st][0] / all, (double)g_slot_cycles[st][1] / all,
                    (double)g_slot_cycles[st][2] / all, (double)g_slot_cycles[st][3] / all,
                    (double)g_slot_cycles[st][4] / all, (double)g_slot_cycles[st][5] / all,
                    (double)g_slot_cycles[st][6] / all);
        rt_check(&s, g_slot_cycles[st][0] > 0 && g_slot_cycles[st][1] > 0 && g_slot_cycles[st][2] > 0 &&
                         g_slot_cycles[st][3] > 0 && g_slot_cycles[st][4] > 0,
                 "%s: a slot-cycle class never counted", st ? "stencil" : "mimd");
    }
    rt_check(&s, g_slot_cycles[1][5] > 0, "stencil: no slot-cycle held");
    rt_check(&s, g_totals[4] > 0 && g_totals[8] > 0 && g_totals[9] > 0,
             "restarts, spills or fills were never exercised");
    rt_check(&s, errors == 0, "%llu rays of correct images ended with an error status",
             (unsigned long long)errors);

    // ---- corrupt images: the same status as the C model, and no hang ----
    {
        SceneCase &c = cases[0];
        std::vector<rt_ray> rays = c.rays;
        rays.resize(std::min<size_t>(rays.size(), 64));
        for (uint32_t arity : {2u, 4u}) {
            uint8_t *image;
            size_t bytes;
            if (rt_scene_build_image(&c.scene, arity, 4, 16, &image, &bytes) != 0)
                continue;
            rt_bvh_header hdr;
            std::memcpy(&hdr, image, sizeof hdr);
            uint32_t nb = RT_BVH_NODE_BYTES(arity);
            struct Corruption {
                const char *name;
                uint32_t offset, value;   // offset from the root node
            } kinds[] = {
                {"child index out of range", RT_BVH_REF_OFF(arity, 0), hdr.node_count + 5},
                {"leaf past the triangles", RT_BVH_REF_OFF(arity, 1), rt_bvh_leaf_ref(hdr.tri_count, 4)},
                {"child count 0", RT_BVH_META_OFF(arity), 0},
                {"child count 5", RT_BVH_META_OFF(arity), 5},
                {"cycle to the root", RT_BVH_REF_OFF(arity, 0), 0},
                {"cycle to itself", nb + RT_BVH_REF_OFF(arity, 0), 1},
                {"wrong parent", nb + RT_BVH_PARENT_OFF(arity), 7},
            };
            for (const Corruption &k : kinds) {
                std::vector<uint8_t> bad(image, image + bytes);
                rt_put_le32(bad.data() + hdr.node_offset + k.offset, k.value);
                uint32_t spill_base;
                place(tb, bad.data(), bad.size(), &spill_base);
                for (uint32_t scheme = 0; scheme < 4; scheme++) {
                    rt_trav_cfg cfg = base_cfg(bad.data());
                    cfg.scheme = scheme;
                    cfg.short_k = 4;
                    cfg.max_visits = 4096;
                    char what[96];
                    std::snprintf(what, sizeof what, "corrupt bvh%u (%s) %s", arity, k.name,
                                  rt_trav_scheme_name((rt_trav_scheme)scheme));
                    uint64_t errs = 0;
                    compare_launch(&s, tb, cfg, spill_base, rays, what, true, &errs);
                    errors += errs;
                }
            }
            // node memory outside device memory
            uint32_t spill_base;
            place(tb, image, bytes, &spill_base);
            rt_trav_cfg cfg = base_cfg(image);
            cfg.node_base = (uint32_t)tb.mem.size() + 64;
            uint64_t errs = 0;
            compare_launch(&s, tb, cfg, spill_base, rays, "node base outside memory", true, &errs);
            rt_check(&s, errs == rays.size(), "node base outside memory: %llu of %zu rays failed",
                     (unsigned long long)errs, rays.size());
            std::free(image);
        }
        rt_check(&s, errors > 0, "corrupt images produced no error status at all");
        std::printf("  corrupt images: %llu rays ended with an error status, as in the C model\n",
                    (unsigned long long)errors);
    }
    std::printf("  %llu cycles simulated\n", (unsigned long long)tb.cycles);
    std::printf("  timing digest %016llx (ray id and cycle of every result)\n",
                (unsigned long long)tb.timing_digest);
    for (SceneCase &c : cases)
        rt_scene_free(&c.scene);
    return rt_suite_end(&s);
}
