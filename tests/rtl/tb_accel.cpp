// tb_accel: the accelerator top (CSR block, launch engine, traversal core)
// against the C model, driven only through its CSRs and device memory, as
// the firmware will drive it.
//
// Launches over two scenes, BVH2 and BVH4, every scheme, closest and any hit:
// every hit record in memory must equal rt_ray_setup() + rt_traverse(), and
// the counter CSRs the sums of the C model's counters. Also: CSR reads and
// writes, errors for unknown, misaligned and read-only addresses, writes
// during a launch ignored, the completion interrupt and its acknowledge, an
// empty launch, and the error registers for a ray buffer, a hit buffer and a
// BVH outside device memory and for a corrupt BVH.
//
// And the latency of one ray from its record in to its hit record out,
// predicted stage by stage (tb_latency.h, docs/timing.md).
//
// usage: tb_accel [rays per launch [path of rt_pkg.sv]]   (default 300)
#include <algorithm>
#include <string>
#include <utility>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "Vrt_accel.h"
#include "rt_exec.h"
#include "rt_regs.h"
#include "rt_scenes.h"
#include "rt_trav.h"
#include "tb_latency.h"
#include "tb_mem.h"
#include "verilated.h"

namespace {

const uint32_t kImageAddr = 0x1000;
const uint32_t kSpillStride = 4096;
const uint32_t kSlots = 16;               // rt_accel's default NumSlots: one spill area each
const uint64_t kLaunchBound = 20000000;   // cycles before a launch counts as hung

// The top behind a memory: TbMemory (random latency and order) or
// tblat::TbTimedMemory (the platform's timing model, for the latencies).
template <class Mem> class AccelT {
  public:
    template <class... A> explicit AccelT(A... a) : mem(a...) {}
    ~AccelT() { m.final(); }

    Vrt_accel m;
    Mem mem;

    void cycle()
    {
        mem.drive(m);
        m.clk_i = 0;
        m.eval();
        mem.accept(m);
        m.clk_i = 1;
        m.eval();
    }

    void reset()
    {
        m.csr_valid_i = 0;
        m.mem_req_ready_i = 0;
        m.mem_rsp_valid_i = 0;
        m.rst_ni = 0;
        cycle();
        cycle();
        m.rst_ni = 1;
        cycle();
    }

    // A CSR access; returns csr_err_o.
    bool csr(bool we, uint32_t addr, uint32_t wdata, uint32_t *rdata)
    {
        m.csr_valid_i = 1;
        m.csr_we_i = we;
        m.csr_addr_i = addr;
        m.csr_wdata_i = wdata;
        m.clk_i = 0;
        m.eval();
        bool err = m.csr_err_o;
        if (rdata)
            *rdata = m.csr_rdata_o;
        cycle();
        m.csr_valid_i = 0;
        return err;
    }
    uint32_t rd(uint32_t addr)
    {
        uint32_t v = 0;
        csr(false, addr, 0, &v);
        return v;
    }
    bool wr(uint32_t addr, uint32_t v) { return !csr(true, addr, v, nullptr); }

    // START and run until the interrupt; false when the launch hangs.
    bool run()
    {
        wr(RT_REG_IRQ_ENABLE, 1);
        wr(RT_REG_CTRL, 1u << RT_CTRL_START);
        for (uint64_t c = 0; c < kLaunchBound; c++) {
            if (m.irq_o)
                return true;
            cycle();
        }
        return false;
    }
};

struct Accel : AccelT<TbMemory> {
    Accel() : AccelT<TbMemory>(0xacce1u) {}
};

uint32_t le32(const std::vector<uint8_t> &b, uint32_t a)
{
    return rt_le32(b.data() + a);
}

struct Layout {
    uint32_t rays, hits, spill, end;
};

// BVH image at kImageAddr, then the ray buffer, the hit buffer, the spill area.
template <class A>
Layout place(A &acc, const uint8_t *image, size_t bytes, const std::vector<rt_ray> &rays)
{
    Layout l;
    l.rays = (kImageAddr + (uint32_t)bytes + 63u) & ~63u;
    l.hits = l.rays + 32u * (uint32_t)rays.size();
    l.spill = (l.hits + 32u * (uint32_t)rays.size() + 63u) & ~63u;
    l.end = l.spill + kSlots * kSpillStride;
    acc.mem.bytes.assign(l.end, 0);
    std::memcpy(acc.mem.bytes.data() + kImageAddr, image, bytes);
    for (size_t i = 0; i < rays.size(); i++)
        rt_ray_record_put(acc.mem.bytes.data() + l.rays + 32 * i, &rays[i]);
    return l;
}

template <class A> void program(A &acc, const rt_trav_cfg &cfg, const Layout &l, uint32_t n)
{
    acc.wr(RT_REG_MODE, RT_MODE(cfg.scheme, cfg.short_k, cfg.arity == 4, cfg.any_hit));
    acc.wr(RT_REG_NODE_BASE, cfg.node_base);
    acc.wr(RT_REG_NODE_COUNT, cfg.node_count);
    acc.wr(RT_REG_TRI_BASE, cfg.tri_base);
    acc.wr(RT_REG_TRI_COUNT, cfg.tri_count);
    acc.wr(RT_REG_RAY_BASE, l.rays);
    acc.wr(RT_REG_RAY_COUNT, n);
    acc.wr(RT_REG_HIT_BASE, l.hits);
    acc.wr(RT_REG_SPILL_BASE, l.spill);
    acc.wr(RT_REG_SPILL_STRIDE, kSpillStride);
    acc.wr(RT_REG_STACK_ONCHIP, cfg.stack_onchip);
    acc.wr(RT_REG_STACK_CAPACITY, cfg.stack_capacity);
    acc.wr(RT_REG_MAX_VISITS, cfg.max_visits);
}

rt_trav_cfg cfg_for(const uint8_t *image)
{
    rt_bvh_header hdr;
    std::memcpy(&hdr, image, sizeof hdr);
    rt_trav_cfg cfg;
    rt_trav_cfg_from_header(&cfg, &hdr, kImageAddr);
    cfg.stack_onchip = 2;
    cfg.stack_capacity = 256;
    cfg.max_visits = 1u << 16;
    return cfg;
}

// One launch; every hit record and counter against the C model.
void check_launch(rt_suite *s, Accel &acc, const rt_trav_cfg &cfg, const Layout &l,
                  const std::vector<rt_ray> &rays, const char *what, uint64_t *errors)
{
    program(acc, cfg, l, (uint32_t)rays.size());
    if (!rt_check(s, acc.run(), "%s: no completion interrupt within %llu cycles", what,
                  (unsigned long long)kLaunchBound))
        std::exit(rt_suite_end(s));
    uint32_t status = acc.rd(RT_REG_STATUS);
    rt_check(s, (status & 3u) == 1u << RT_STATUS_DONE, "%s: STATUS %x after the interrupt", what,
             status);
    rt_mem mem = {acc.mem.bytes.data(), acc.mem.bytes.size()};
    uint64_t sum[RT_TRAV_COUNTER_FIELDS] = {0};
    uint32_t errs = 0;
    for (size_t i = 0; i < rays.size(); i++) {
        rt_ray_prep p = rt_ray_setup(&rays[i]);
        rt_hit h;
        rt_trav_counters c;
        rt_trav_status st = rt_traverse(&mem, &cfg, &p, &h, &c);
        uint32_t a = l.hits + 32u * (uint32_t)i;
        uint32_t flags = h.hit | (uint32_t)st << 8;
        bool ok = le32(acc.mem.bytes, a) == h.t && le32(acc.mem.bytes, a + 4) == h.u &&
                  le32(acc.mem.bytes, a + 8) == h.v && le32(acc.mem.bytes, a + 12) == h.prim &&
                  le32(acc.mem.bytes, a + 16) == flags;
        if (st == RT_TRAV_OK)
            ok = ok && le32(acc.mem.bytes, a + 20) == c.nodes &&
                 le32(acc.mem.bytes, a + 24) == c.leaves && le32(acc.mem.bytes, a + 28) == c.tri_tests;
        rt_check(s, ok, "%s ray %zu: hit record t %08x u %08x v %08x prim %u flags %x nodes %u, "
                 "C model %08x %08x %08x %u %x %u", what, i, le32(acc.mem.bytes, a),
                 le32(acc.mem.bytes, a + 4), le32(acc.mem.bytes, a + 8), le32(acc.mem.bytes, a + 12),
                 le32(acc.mem.bytes, a + 16), le32(acc.mem.bytes, a + 20), h.t, h.u, h.v, h.prim,
                 flags, c.nodes);
        if (st != RT_TRAV_OK) {
            errs++;
            continue;
        }
        const uint32_t *cc = &c.nodes;
        for (unsigned k = 0; k < RT_TRAV_COUNTER_FIELDS; k++)
            sum[k] += cc[k];
    }
    rt_check(s, acc.rd(RT_REG_RAYS) == rays.size(), "%s: RAYS %u, launched %zu", what,
             acc.rd(RT_REG_RAYS), rays.size());
    rt_check(s, acc.rd(RT_REG_ERRORS) == errs, "%s: ERRORS %u, C model %u", what,
             acc.rd(RT_REG_ERRORS), errs);
    if (errs == 0)
        for (unsigned k = 0; k < RT_TRAV_COUNTER_FIELDS; k++)
            rt_check(s, acc.rd(RT_REG_CTR_BASE + 4 * k) == (uint32_t)sum[k],
                     "%s: counter %u is %u, C model %llu", what, k,
                     acc.rd(RT_REG_CTR_BASE + 4 * k), (unsigned long long)sum[k]);
    rt_check(s, acc.rd(RT_REG_MEM_READ_BYTES) >= 32u * rays.size() &&
                    acc.rd(RT_REG_MEM_WRITE_BYTES) >= 32u * rays.size() &&
                    acc.rd(RT_REG_CYCLES) > 0 &&
                    (acc.rd(RT_REG_BOX_BUSY) > 0 || errs == rays.size()),
             "%s: memory and busy counters not counted", what);
    // the execution-scheme counters of independent slots: one ray per fetch and per issue
    rt_check(s, acc.rd(RT_REG_EXEC_NODE_FETCHES) == acc.rd(RT_REG_CTR_BASE) &&
                    acc.rd(RT_REG_EXEC_LEAF_VISITS) == acc.rd(RT_REG_CTR_BASE + 4) &&
                    acc.rd(RT_REG_EXEC_BOX_ISSUES) == acc.rd(RT_REG_BOX_BUSY) &&
                    acc.rd(RT_REG_EXEC_BOX_USEFUL) == acc.rd(RT_REG_CTR_BASE + 8) &&
                    acc.rd(RT_REG_EXEC_BOX_ISSUES) == acc.rd(RT_REG_EXEC_BOX_USEFUL) &&
                    acc.rd(RT_REG_EXEC_TRI_ISSUES) == acc.rd(RT_REG_TRI_BUSY) &&
                    acc.rd(RT_REG_EXEC_TRI_USEFUL) == acc.rd(RT_REG_CTR_BASE + 12) &&
                    acc.rd(RT_REG_EXEC_TRI_FETCHES) == acc.rd(RT_REG_EXEC_TRI_USEFUL) &&
                    acc.rd(RT_REG_EXEC_PACKETS) == 0,
             "%s: execution-scheme counters: %u node fetches for %u nodes, %u box issues, %u useful, "
             "busy %u", what, acc.rd(RT_REG_EXEC_NODE_FETCHES), acc.rd(RT_REG_CTR_BASE),
             acc.rd(RT_REG_EXEC_BOX_ISSUES), acc.rd(RT_REG_EXEC_BOX_USEFUL), acc.rd(RT_REG_BOX_BUSY));
    uint64_t slot_cycles = 0;
    for (uint32_t k = 0; k < RT_REG_SLOTS_COUNT; k++)
        slot_cycles += acc.rd(RT_REG_SLOTS_BASE + 4 * k);
    rt_check(s, slot_cycles == 16ull * acc.rd(RT_REG_CYCLES) && acc.rd(RT_REG_SLOTS_BASE + 20) == 0,
             "%s: slot-cycles %llu for %u cycles of 16 slots (held %u)", what,
             (unsigned long long)slot_cycles, acc.rd(RT_REG_CYCLES), acc.rd(RT_REG_SLOTS_BASE + 20));
    rt_check(s, acc.m.irq_o, "%s: interrupt dropped before the acknowledge", what);
    acc.wr(RT_REG_CTRL, 1u << RT_CTRL_IRQ_ACK);
    rt_check(s, !acc.m.irq_o, "%s: interrupt still raised after CTRL.irq_ack", what);
    *errors += errs;
}

// A packet launch (MODE exec 1, W = 4 << wcode) of rays plus `unread`
// more whose records lie past the end of device memory: the packet engine
// gets them as holes. Every hit record, the counters and the execution
// counters against rt_traverse_packet() on the packets the accelerator forms.
void check_packet_launch(rt_suite *s, Accel &acc, const rt_trav_cfg &cfg, const uint8_t *image,
                         size_t bytes, const std::vector<rt_ray> &rays, uint32_t wcode,
                         uint32_t unread, const char *what)
{
    const uint32_t w = 4u << wcode, n = (uint32_t)rays.size() + unread;
    Layout l;
    l.hits = (kImageAddr + (uint32_t)bytes + 63u) & ~63u;
    l.spill = (l.hits + 32u * n + 63u) & ~63u;
    l.rays = l.spill + kSlots * kSpillStride;
    l.end = l.rays + 32u * (uint32_t)rays.size();
    acc.mem.bytes.assign(l.end, 0);
    std::memcpy(acc.mem.bytes.data() + kImageAddr, image, bytes);
    for (size_t i = 0; i < rays.size(); i++)
        rt_ray_record_put(acc.mem.bytes.data() + l.rays + 32 * i, &rays[i]);
    program(acc, cfg, l, n);
    acc.wr(RT_REG_MODE, RT_MODE(cfg.scheme, cfg.short_k, cfg.arity == 4, cfg.any_hit) |
                            RT_MODE_EXEC(RT_MODE_EXEC_PACKET, wcode));
    if (!rt_check(s, acc.run(), "%s: no completion interrupt within %llu cycles", what,
                  (unsigned long long)kLaunchBound))
        std::exit(rt_suite_end(s));
    rt_check(s, (acc.rd(RT_REG_STATUS) >> RT_STATUS_ERROR & 1u) == (unread > 0) &&
                    (unread == 0 || acc.rd(RT_REG_ERR_UNIT) == RT_UNIT_RAY_FETCH),
             "%s: STATUS %x, ERR_UNIT %u with %u rays unread", what, acc.rd(RT_REG_STATUS),
             acc.rd(RT_REG_ERR_UNIT), unread);
    rt_mem mem = {acc.mem.bytes.data(), acc.mem.bytes.size()};
    rt_exec_counters ec = {};
    uint64_t sum[4] = {0};
    for (uint32_t i0 = 0; i0 < rays.size(); i0 += w) {
        const uint32_t k = std::min<uint32_t>(w, (uint32_t)rays.size() - i0);
        rt_ray_prep prep[RT_EXEC_PACKET_MAX];
        rt_hit h[RT_EXEC_PACKET_MAX];
        rt_trav_counters c[RT_EXEC_PACKET_MAX];
        rt_trav_status st[RT_EXEC_PACKET_MAX];
        for (uint32_t j = 0; j < k; j++)
            prep[j] = rt_ray_setup(&rays[i0 + j]);
        rt_traverse_packet(&mem, &cfg, w, 1, 1, prep, k, h, c, st, &ec);
        for (uint32_t j = 0; j < k; j++) {
            const uint32_t a = l.hits + 32u * (i0 + j);
            const uint32_t want[8] = {h[j].t, h[j].u, h[j].v, h[j].prim,
                                      h[j].hit | (uint32_t)st[j] << 8, c[j].nodes, c[j].leaves,
                                      c[j].tri_tests};
            bool ok = true;
            for (int q = 0; q < 8; q++)
                ok = ok && le32(acc.mem.bytes, a + 4 * q) == want[q];
            rt_check(s, ok, "%s ray %u: hit record t %08x prim %u flags %x nodes %u, C model "
                     "%08x %u %x %u", what, i0 + j, le32(acc.mem.bytes, a), le32(acc.mem.bytes, a + 12),
                     le32(acc.mem.bytes, a + 16), le32(acc.mem.bytes, a + 20), want[0], want[3],
                     want[4], want[5]);
            for (unsigned q = 0; q < 4; q++)
                sum[q] += (&c[j].nodes)[q];
        }
    }
    const uint64_t want_ctr[RT_TRAV_COUNTER_FIELDS] = {sum[0], sum[1], sum[2], sum[3], ec.restarts,
                                                       ec.max_depth, ec.push_bytes, ec.pop_bytes,
                                                       ec.spill_bytes, ec.fill_bytes};
    for (unsigned k = 0; k < RT_TRAV_COUNTER_FIELDS; k++)
        rt_check(s, acc.rd(RT_REG_CTR_BASE + 4 * k) == (uint32_t)want_ctr[k],
                 "%s: counter %u is %u, C model %llu", what, k, acc.rd(RT_REG_CTR_BASE + 4 * k),
                 (unsigned long long)want_ctr[k]);
    const struct { uint32_t reg; uint64_t want; } ex[] = {
        {RT_REG_EXEC_NODE_FETCHES, ec.node_fetches}, {RT_REG_EXEC_LEAF_VISITS, ec.leaf_visits},
        {RT_REG_EXEC_TRI_FETCHES, ec.tri_fetches},   {RT_REG_EXEC_BOX_ISSUES, ec.box_issues},
        {RT_REG_EXEC_BOX_USEFUL, ec.box_useful},     {RT_REG_EXEC_TRI_ISSUES, ec.tri_issues},
        {RT_REG_EXEC_TRI_USEFUL, ec.tri_useful},     {RT_REG_EXEC_PACKETS, ec.packets},
        {RT_REG_BOX_BUSY, ec.box_issues},            {RT_REG_TRI_BUSY, ec.tri_issues},
        {RT_REG_RAYS, rays.size()}};
    for (const auto &e : ex)
        rt_check(s, acc.rd(e.reg) == (uint32_t)e.want, "%s: CSR 0x%03x is %u, C model %llu", what,
                 e.reg, acc.rd(e.reg), (unsigned long long)e.want);
    const uint32_t lanes = acc.rd(RT_REG_LANES);
    rt_check(s, (lanes >> RT_LANES_BOX_SHIFT & 0xffu) == 1 && (lanes >> RT_LANES_TRI_SHIFT & 0xffu) == 1,
             "%s: LANES %08x, want one box and one triangle lane", what, lanes);
    acc.wr(RT_REG_CTRL, 1u << RT_CTRL_IRQ_ACK);
}

// Ray record in, hit record out: launches of one ray on the hand-built BVHs
// of tb_latency.h (docs/timing.md), every scheme, closest and any hit, three
// memory set-ups; CYCLES must equal the launch engine's stages around the
// core's, summed from rt_pkg.sv's latencies and the memory model's rules.
void test_latency(rt_suite *s, const char *pkg)
{
    tblat::Stages st;
    std::string err;
    if (!rt_check(s, tblat::read_stages(pkg, &st, &err), "%s", err.c_str()))
        return;
    AccelT<tblat::TbTimedMemory> acc;
    acc.reset();
    const std::vector<tblat::MemSetup> mems = tblat::latency_mems();
    const std::vector<rt_ray> ray(1, tblat::latency_ray());
    unsigned cases = 0, agree = 0;
    std::vector<std::pair<std::string, uint64_t>> table;
    uint64_t total = 0;
    for (const tblat::Bvh &b : tblat::latency_bvhs()) {
        const Layout l = place(acc, b.im.bytes.data(), b.im.bytes.size(), ray);
        rt_trav_cfg base = cfg_for(b.im.bytes.data());
        base.stack_capacity = 64;
        base.max_visits = 1u << 20;
        tblat::for_each_variant(base, [&](const rt_trav_cfg &cfg, const std::string &variant) {
            std::string line = std::string(b.name) + ", " + variant + ":";
            for (const tblat::MemSetup &ms : mems) {
                const std::string what = std::string(b.name) + ", " + variant + ", " + ms.name;
                rtsim::MemModel model(ms.cfg);
                acc.mem.model = &model;
                program(acc, cfg, l, 1);
                bool done = acc.run();
                acc.mem.model = nullptr;
                if (!rt_check(s, done && acc.mem.idle(), "%s: no completion, or a response left over",
                              what.c_str()))
                    return;
                const uint32_t cycles = acc.rd(RT_REG_CYCLES);
                tblat::Predict p(st, ms.cfg, cfg, l.spill);
                p.ray_fetch(l.rays);
                tblat::steps(p, b.depth, cfg);
                p.hit_write(l.hits);
                const uint32_t flags = acc.mem.bytes[l.hits + 16] | acc.mem.bytes[l.hits + 17] << 8;
                rt_check(s, flags == 1 && le32(acc.mem.bytes, l.hits + 12) == 0,
                         "%s: hit record flags %x prim %u", what.c_str(), flags, le32(acc.mem.bytes, l.hits + 12));
                agree += rt_check(s, cycles == p.cycles, "%s: CYCLES %u, predicted %llu", what.c_str(), cycles,
                                  (unsigned long long)p.cycles);
                cases++;
                line += " " + std::to_string(cycles);
                if (b.arity == 2 && b.depth == 0 && cfg.scheme == RT_TRAV_FULL_STACK && !cfg.any_hit && &ms == &mems[0]) {
                    table = p.by_stage;
                    total = p.cycles;
                }
                acc.wr(RT_REG_CTRL, 1u << RT_CTRL_IRQ_ACK);
            }
            std::printf("  %s CYCLES (cache, no cache, DRAM 37)\n", line.c_str());
        });
    }
    std::printf("  ray record in, hit record out: one leaf, full stack, default cache, by stage:\n");
    for (const auto &kv : table)
        std::printf("    %-40s %5llu\n", kv.first.c_str(), (unsigned long long)kv.second);
    std::printf("    %-40s %5llu\n", "total (CYCLES)", (unsigned long long)total);
    std::printf("  %u one-ray launches, %u of them CYCLES = predicted\n", cases, agree);
}

void test_csrs(rt_suite *s, Accel &acc)
{
    uint32_t v0;
    rt_check(s, acc.rd(RT_REG_ID) == RT_ID_VALUE, "ID %08x", acc.rd(RT_REG_ID));
    rt_check(s, acc.rd(RT_REG_VERSION) == RT_VERSION_VALUE, "VERSION %08x",
             acc.rd(RT_REG_VERSION));
    const uint32_t rw[] = {RT_REG_NODE_BASE, RT_REG_NODE_COUNT, RT_REG_TRI_BASE, RT_REG_TRI_COUNT,
                           RT_REG_RAY_BASE, RT_REG_RAY_COUNT, RT_REG_HIT_BASE, RT_REG_SPILL_BASE,
                           RT_REG_SPILL_STRIDE, RT_REG_STACK_ONCHIP, RT_REG_STACK_CAPACITY,
                           RT_REG_MAX_VISITS};
    for (uint32_t r : rw) {
        uint32_t v = 0x9e3779b9u ^ r * 0x01000193u;
        rt_check(s, acc.wr(r, v) && acc.rd(r) == v, "CSR %03x: wrote %08x, read %08x", r, v,
                 acc.rd(r));
    }
    acc.wr(RT_REG_MODE, 0xffffffffu);
    // every field but exec bit 10 (packets, not built in RTL) and the packet width
    const uint32_t mode_built = RT_MODE_MASK;   // packets and the stencil are built
    rt_check(s, acc.rd(RT_REG_MODE) == mode_built, "MODE keeps only its fields: %08x, want %08x",
             acc.rd(RT_REG_MODE), mode_built);
    rt_check(s, acc.rd(RT_REG_PASS_SWITCH) == 2, "PASS_SWITCH resets to %u, want 2",
             acc.rd(RT_REG_PASS_SWITCH));
    acc.wr(RT_REG_PASS_SWITCH, 0x1234u);
    rt_check(s, acc.rd(RT_REG_PASS_SWITCH) == 0x34u, "PASS_SWITCH keeps 8 bits: %08x",
             acc.rd(RT_REG_PASS_SWITCH));
    acc.wr(RT_REG_PASS_SWITCH, 2);
    rt_check(s, acc.rd(RT_REG_LANES) == (1u << RT_LANES_SLOT_STATS | 16u << RT_LANES_SLOTS_SHIFT |
                                         1u << RT_LANES_TRI_SHIFT | 1u << RT_LANES_BOX_SHIFT),
             "LANES %08x: want slot-cycle counters, 16 slots, one lane per unit", acc.rd(RT_REG_LANES));
    for (uint32_t k = 0; k < RT_REG_STENCIL_COUNT; k++)
        rt_check(s, acc.rd(RT_REG_STENCIL_BASE + 4 * k) == 0, "stencil counter %u before any launch", k);
    rt_check(s, acc.csr(true, RT_REG_EXEC_PACKETS, 1, nullptr), "a write to EXEC_PACKETS is not an error");
    rt_check(s, acc.csr(false, RT_REG_STENCIL_BASE + 4 * RT_REG_STENCIL_COUNT, 0, &v0),
             "the word past the stencil counters is not an error");
    uint32_t dummy;
    rt_check(s, acc.csr(true, RT_REG_ID, 1, nullptr), "a write to ID is not an error");
    rt_check(s, acc.csr(true, RT_REG_STATUS, 1, nullptr), "a write to STATUS is not an error");
    rt_check(s, acc.csr(true, RT_REG_CTR_BASE + 8, 1, nullptr), "a write to a counter is not an error");
    rt_check(s, acc.csr(false, 0x0a8, 0, &dummy), "address 0x0a8 (past the counters) is not an error");
    rt_check(s, acc.csr(false, 0x058, 0, &dummy), "address 0x058 (a gap) is not an error");
    rt_check(s, acc.csr(false, 0xffc, 0, &dummy), "address 0xffc is not an error");
    rt_check(s, acc.csr(false, RT_REG_MODE + 1, 0, &dummy), "a misaligned address is not an error");
    rt_check(s, !acc.csr(false, RT_REG_CTR_BASE + 36, 0, &dummy), "the last counter is an error");
    rt_check(s, acc.rd(RT_REG_STATUS) == 0, "STATUS %x before any launch", acc.rd(RT_REG_STATUS));
}

}  // namespace

int main(int argc, char **argv)
{
    Verilated::commandArgs(argc, argv);
    uint32_t n = argc > 1 ? (uint32_t)std::strtoul(argv[1], nullptr, 0) : 300;
    rt_suite s;
    rt_suite_begin(&s, "rtl-accel");
    rt_rng rng;
    rt_rng_seed(&rng, 77);

    Accel acc;
    acc.reset();
    test_csrs(&s, acc);
    test_latency(&s, argc > 2 ? argv[2] : "rtl_model/rtl/rt_pkg.sv");

    rt_scene scenes[2];
    const float lo[3] = {-4, -4, -4}, hi[3] = {4, 4, 4};
    if (rt_scene_cornell(&scenes[0]) || rt_scene_soup(&scenes[1], &rng, 2000, lo, hi, 0.1f, 1.0f))
        return 1;
    uint64_t errors = 0, launched = 0;
    for (rt_scene &sc : scenes) {
        std::vector<rt_ray> rays(n), shadow(n);
        uint32_t side = 1;
        while ((side + 1) * (side + 1) <= n / 2)
            side++;
        rt_camera cam;
        rt_camera_default(&sc, &cam);
        rt_rays_primary(&cam, side, side, rays.data());
        rt_rays_random(&sc, &rng, n - side * side, rays.data() + side * side);
        rt_rays_shadow(&sc, &rng, n, shadow.data());
        for (uint32_t arity : {2u, 4u}) {
            uint8_t *image;
            size_t bytes;
            if (rt_scene_build_image(&sc, arity, 4, 16, &image, &bytes) != 0)
                return 1;
            for (uint32_t scheme = 0; scheme < 4; scheme++)
                for (uint32_t any = 0; any < 2; any++) {
                    const std::vector<rt_ray> &set = any ? shadow : rays;
                    Layout l = place(acc, image, bytes, set);
                    rt_trav_cfg cfg = cfg_for(image);
                    cfg.scheme = scheme;
                    cfg.short_k = 1 + (uint32_t)(launched % 8);
                    cfg.any_hit = any;
                    char what[96];
                    std::snprintf(what, sizeof what, "%s bvh%u %s%s", sc.name, arity,
                                  rt_trav_scheme_name((rt_trav_scheme)scheme), any ? " any-hit" : "");
                    check_launch(&s, acc, cfg, l, set, what, &errors);
                    launched++;
                }
            std::free(image);
        }
    }
    rt_check(&s, errors == 0, "%llu rays of correct launches ended with an error status",
             (unsigned long long)errors);
    std::printf("  %llu launches of %u rays: every hit record and counter == C model\n",
                (unsigned long long)launched, n);

    // ---- packet launches: whole groups, a short last group, unread rays ----
    {
        std::vector<rt_ray> rays(n);
        rt_camera cam;
        rt_camera_default(&scenes[0], &cam);
        uint32_t side = 1;
        while ((side + 1) * (side + 1) <= n)
            side++;
        rt_rays_primary(&cam, side, side, rays.data());
        rt_rays_random(&scenes[0], &rng, n - side * side, rays.data() + side * side);
        unsigned packet_launches = 0;
        for (uint32_t arity : {2u, 4u}) {
            uint8_t *image;
            size_t bytes;
            if (rt_scene_build_image(&scenes[0], arity, 4, 16, &image, &bytes) != 0)
                return 1;
            for (uint32_t wcode = 0; wcode < 3; wcode++)
                for (uint32_t scheme = 0; scheme < 3; scheme++) {
                    rt_trav_cfg cfg = cfg_for(image);
                    cfg.scheme = scheme;
                    cfg.short_k = 2 + wcode;
                    cfg.any_hit = scheme == 1;
                    const uint32_t unread = (wcode + scheme) % 3 == 0 ? 0 : 1 + (wcode + scheme) % 5;
                    char what[96];
                    std::snprintf(what, sizeof what, "packet:%u bvh%u %s%s, %u rays unread", 4u << wcode,
                                  arity, rt_trav_scheme_name((rt_trav_scheme)scheme),
                                  cfg.any_hit ? " any-hit" : "", unread);
                    check_packet_launch(&s, acc, cfg, image, bytes, rays, wcode, unread, what);
                    packet_launches++;
                }
            std::free(image);
        }
        std::printf("  %u packet launches of %u rays (some with unread rays): every hit record, "
                    "counter and execution counter == C model\n", packet_launches, n);
    }

    // ---- launches that go wrong ----
    {
        uint8_t *image;
        size_t bytes;
        if (rt_scene_build_image(&scenes[0], 2, 4, 16, &image, &bytes) != 0)
            return 1;
        std::vector<rt_ray> rays(64);
        rt_camera cam;
        rt_camera_default(&scenes[0], &cam);
        rt_rays_primary(&cam, 8, 8, rays.data());
        rt_trav_cfg cfg = cfg_for(image);

        // an empty launch completes at once
        Layout l = place(acc, image, bytes, rays);
        program(acc, cfg, l, 0);
        rt_check(&s, acc.run() && acc.rd(RT_REG_RAYS) == 0 && acc.rd(RT_REG_STATUS) == 2,
                 "an empty launch: STATUS %x RAYS %u", acc.rd(RT_REG_STATUS), acc.rd(RT_REG_RAYS));
        acc.wr(RT_REG_CTRL, 1u << RT_CTRL_IRQ_ACK);

        // writes during a launch are ignored, and so is a second START
        program(acc, cfg, l, (uint32_t)rays.size());
        acc.wr(RT_REG_IRQ_ENABLE, 1);
        acc.wr(RT_REG_CTRL, 1u << RT_CTRL_START);
        acc.wr(RT_REG_NODE_BASE, 0xdead0000u);
        acc.wr(RT_REG_CTRL, 1u << RT_CTRL_START);
        rt_check(&s, (acc.rd(RT_REG_STATUS) & 1u) && acc.rd(RT_REG_NODE_BASE) == cfg.node_base,
                 "a write during a launch took effect (NODE_BASE %08x)", acc.rd(RT_REG_NODE_BASE));
        uint64_t c = 0;
        while (!acc.m.irq_o && c++ < kLaunchBound)
            acc.cycle();
        rt_check(&s, acc.m.irq_o && acc.rd(RT_REG_RAYS) == rays.size(),
                 "the launch with ignored writes: RAYS %u", acc.rd(RT_REG_RAYS));
        acc.wr(RT_REG_CTRL, 1u << RT_CTRL_IRQ_ACK);

        struct Bad {
            const char *what;
            uint32_t unit;
        } bads[] = {{"ray buffer outside memory", RT_UNIT_RAY_FETCH},
                    {"hit buffer outside memory", RT_UNIT_HIT_WRITE},
                    {"BVH outside memory", RT_UNIT_TRAVERSAL}};
        for (const Bad &b : bads) {
            Layout bl = place(acc, image, bytes, rays);
            rt_trav_cfg bc = cfg;
            uint32_t outside = (uint32_t)acc.mem.bytes.size() + 0x100;
            if (b.unit == RT_UNIT_RAY_FETCH)
                bl.rays = outside;
            else if (b.unit == RT_UNIT_HIT_WRITE)
                bl.hits = outside;
            else
                bc.node_base = outside;
            program(acc, bc, bl, (uint32_t)rays.size());
            bool done = acc.run();
            uint32_t addr = acc.rd(RT_REG_ERR_ADDR);
            rt_check(&s, done, "%s: the launch did not complete", b.what);
            rt_check(&s, (acc.rd(RT_REG_STATUS) & 6u) == 6u && acc.rd(RT_REG_ERR_UNIT) == b.unit &&
                             addr >= outside && addr < outside + 32u * (uint32_t)rays.size(),
                     "%s: STATUS %x ERR_UNIT %u ERR_ADDR %08x", b.what, acc.rd(RT_REG_STATUS),
                     acc.rd(RT_REG_ERR_UNIT), addr);
            acc.wr(RT_REG_CTRL, 1u << RT_CTRL_IRQ_ACK);
        }

        // a corrupt BVH: every ray's status in its hit record, the first in ERR_*
        std::vector<uint8_t> bad(image, image + bytes);
        rt_put_le32(bad.data() + RT_BVH_HEADER_BYTES + RT_BVH_REF_OFF(2, 0), cfg.node_count + 9);
        rt_put_le32(bad.data() + RT_BVH_HEADER_BYTES + RT_BVH_REF_OFF(2, 1), cfg.node_count + 9);
        Layout bl = place(acc, bad.data(), bad.size(), rays);
        uint64_t errs = 0;
        check_launch(&s, acc, cfg, bl, rays, "corrupt BVH", &errs);
        rt_check(&s, errs == rays.size() && acc.rd(RT_REG_ERR_STATUS) == RT_TRAV_ERR_NODE_INDEX &&
                         acc.rd(RT_REG_ERR_RAY) < rays.size() && (acc.rd(RT_REG_STATUS) & 4u),
                 "corrupt BVH: %llu errors, ERR_STATUS %u ERR_RAY %u", (unsigned long long)errs,
                 acc.rd(RT_REG_ERR_STATUS), acc.rd(RT_REG_ERR_RAY));
        std::free(image);
    }
    for (rt_scene &sc : scenes)
        rt_scene_free(&sc);
    return rt_suite_end(&s);
}
