// tb_latency.h - the single-ray latency derivation of docs/timing.md, shared
// by tb_trav_latency (the traversal core) and tb_accel (the accelerator top):
// the stage latencies read from rt_pkg.sv, the platform's memory timing
// model behind a Verilated memory port, the hand-built BVHs, and the
// prediction, a sum of named stages step by step.
#ifndef TB_LATENCY_H
#define TB_LATENCY_H

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <queue>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rt_bvh.h"
#include "rt_mem_model.h"
#include "rt_scenes.h"
#include "rt_testgen.h"
#include "rt_trav.h"
#include "tb_mem.h"

namespace tblat {

// ---- stage latencies, from rt_pkg.sv ----
struct Stages {
    unsigned fp_add = 0, fp_mul = 0, fp_det2 = 0, fp_cmp = 0, div_bits = 0, div_quot = 0;
    unsigned fp_div = 0, setup = 0, box = 0, tri = 0;
};

// The six base latencies as rt_pkg.sv states them; the composite ones as it
// computes them (RaySetupLatency, BoxLatency, TriLatency).
inline bool read_stages(const char *path, Stages *st, std::string *err)
{
    std::ifstream f(path);
    if (!f) {
        *err = std::string("cannot read ") + path;
        return false;
    }
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    struct Want {
        const char *name;
        unsigned *v;
    } want[] = {{"FpAddLatency", &st->fp_add}, {"FpMulLatency", &st->fp_mul},
                {"FpDet2Latency", &st->fp_det2}, {"FpCmpLatency", &st->fp_cmp},
                {"FpDivBitsPerStage", &st->div_bits}, {"FpDivQuotBits", &st->div_quot}};
    for (const Want &w : want) {
        std::smatch m;
        std::regex re(std::string("localparam int unsigned ") + w.name + R"(\s*=\s*([0-9]+)\s*;)");
        if (!std::regex_search(text, m, re)) {
            *err = std::string(path) + ": no integer localparam " + w.name;
            return false;
        }
        *w.v = (unsigned)std::stoul(m[1]);
    }
    st->fp_div = st->div_quot / st->div_bits + 2;
    st->setup = st->fp_div;
    st->box = st->fp_add + (3 * st->fp_cmp + st->fp_mul + st->fp_add) + st->fp_mul + 5 * st->fp_cmp +
              st->fp_mul;
    st->tri = 2 * st->fp_add + st->fp_mul + st->fp_det2 + 2 * st->fp_add + st->fp_div + st->fp_mul +
              st->fp_cmp;
    return true;
}

struct Access {
    uint64_t cycle, ready;
    uint32_t addr, size;
    bool we;
    bool dram;   // it waits on DRAM: a read or write went there, or it merged into a fill
};


// Device memory behind a Verilated memory port (rt_trav_core, rt_accel),
// timed as the platform's Accelerator::tick times it: a request accepted in
// cycle c is answered in the cycle model->access(c, ...) returns, the
// oldest due first; the port is always ready. Per cycle: drive(m) before
// the model's clk=0 eval, accept(m) after it, then the rising edge.
class TbTimedMemory {
  public:
    std::vector<uint8_t> bytes;
    rtsim::MemModel *model = nullptr;   // requests are taken only while set
    std::vector<Access> *log = nullptr; // every request, when set
    uint64_t cycle = 0;

    template <class M> void drive(M &m)
    {
        offer_ = !pending_.empty() && pending_.top().ready <= cycle;
        m.mem_rsp_valid_i = offer_;
        m.mem_rsp_err_i = 0;
        for (unsigned w = 0; w < 32; w++)
            m.mem_rsp_data_i[w] = 0;
        if (offer_) {
            const Pending &p = pending_.top();
            m.mem_rsp_tag_i = p.tag;
            bool ok = (uint64_t)p.addr + p.size <= bytes.size();
            m.mem_rsp_err_i = !ok;
            if (ok && p.we)
                std::memcpy(bytes.data() + p.addr, p.wdata.data(), p.wdata.size());
            for (uint32_t b = 0; ok && !p.we && b < p.size; b++)
                m.mem_rsp_data_i[b / 4] |= (uint32_t)bytes[p.addr + b] << (8 * (b % 4));
        }
        m.mem_req_ready_i = 1;
    }

    template <class M> void accept(M &m)
    {
        if (offer_ && m.mem_rsp_ready_o)
            pending_.pop();
        if (m.mem_req_valid_o && model) {
            Pending p;
            p.tag = m.mem_req_tag_o;
            p.addr = m.mem_req_addr_o;
            p.size = m.mem_req_size_o;
            p.we = m.mem_req_we_o;
            for (uint32_t b = 0; p.we && b < p.size && b < 32; b++)
                p.wdata.push_back(tb_wbyte(m.mem_req_wdata_o, b));
            const rtsim::MemStats &ms = model->stats();
            const uint64_t before = ms.dram_reads + ms.dram_writes + ms.merged_misses;
            p.ready = model->access(cycle, p.addr, p.size, p.we);
            p.seq = seq_++;
            if (log)
                log->push_back({cycle, p.ready, p.addr, p.size, p.we,
                                ms.dram_reads + ms.dram_writes + ms.merged_misses != before});
            pending_.push(p);
        }
        offer_ = false;
        cycle++;
    }

    bool idle() const { return pending_.empty(); }

  private:
    struct Pending {
        uint64_t ready, seq;
        uint32_t tag, addr, size;
        bool we;
        std::vector<uint8_t> wdata;
        bool operator>(const Pending &o) const
        {
            return ready != o.ready ? ready > o.ready : seq > o.seq;
        }
    };
    std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> pending_;
    uint64_t seq_ = 0;
    bool offer_ = false;
};

// ---- hand-built BVH2 and BVH4 images (docs/memory-formats.md) ----
struct Box {
    float lo[3], hi[3];
};
const Box kInterior = {{-4, -4, -2.5f}, {8, 8, 0.5f}};   // encloses a chain's rest
const Box kNearLeaf = {{-4, -4, -0.5f}, {8, 8, 0.5f}};   // the triangle at z = 0
const Box kSideLeaf = {{-4, -4, -2.5f}, {8, 8, -1.5f}};  // behind it, at z = -2

struct Child {
    Box box;
    uint32_t ref;
};

class Image {
  public:
    std::vector<uint8_t> bytes;
    uint32_t nodes = 0, tris = 0, tri_offset = 0;

    // node i: children in slots 0, 1 (slot 1 the near side for a ray along
    // -z: split axis z, so the parent scheme visits slot 1 first as well)
    void node(uint32_t parent, std::vector<Child> c) { nodes_.push_back({parent, c}); }
    void tri(float z, uint32_t prim) { tris_.push_back({z, prim}); }

    // arity 2 or 4 (unused BVH4 slots empty; every order byte names slot 1,
    // then slot 0: the -z octant's order, and the others' too)
    void finish(uint32_t arity)
    {
        const uint32_t nb = RT_BVH_NODE_BYTES(arity);
        nodes = (uint32_t)nodes_.size();
        tris = (uint32_t)tris_.size();
        tri_offset = RT_BVH_HEADER_BYTES + nb * nodes;
        bytes.assign(tri_offset + RT_BVH_TRI_BYTES * tris, 0);
        uint8_t *h = bytes.data();
        rt_put_le32(h + 0, RT_BVH_MAGIC);
        rt_put_le32(h + 4, RT_BVH_VERSION);
        rt_put_le32(h + 8, arity);
        rt_put_le32(h + 12, nodes);
        rt_put_le32(h + 16, tris);
        rt_put_le32(h + 20, RT_BVH_HEADER_BYTES);
        rt_put_le32(h + 24, tri_offset);
        rt_put_le32(h + 28, (uint32_t)bytes.size());
        rt_put_le32(h + 32, nodes);
        for (uint32_t i = 0; i < nodes; i++) {
            uint8_t *p = h + RT_BVH_HEADER_BYTES + nb * i;
            const NodeDef &d = nodes_[i];
            for (uint32_t k = 0; k < arity; k++) {
                for (int a = 0; a < 3; a++) {
                    float lo = k < d.c.size() ? d.c[k].box.lo[a] : INFINITY;
                    float hi = k < d.c.size() ? d.c[k].box.hi[a] : -INFINITY;
                    rt_put_le32(p + RT_BVH_BOX_OFF(arity, k) + 4 * a, rt_float_to_bits(lo));
                    rt_put_le32(p + RT_BVH_BOX_OFF(arity, k) + 12 + 4 * a, rt_float_to_bits(hi));
                }
                rt_put_le32(p + RT_BVH_REF_OFF(arity, k), k < d.c.size() ? d.c[k].ref : 0);
            }
            rt_put_le32(p + RT_BVH_PARENT_OFF(arity), d.parent);
            rt_put_le32(p + RT_BVH_META_OFF(arity), (uint32_t)d.c.size() | (arity == 2 ? 2u << 4 : 0u));
            for (uint32_t o = 0; arity == 4 && o < 8; o++)
                p[RT_BVH4_ORDER_OFF + o] = d.c.size() == 2 ? 1 : 0;   // slots 1, 0 (or 0 alone)
        }
        for (uint32_t i = 0; i < tris; i++) {
            uint8_t *p = h + tri_offset + RT_BVH_TRI_BYTES * i;
            const float v[9] = {-4, -4, tris_[i].z, 8, -4, tris_[i].z, -4, 8, tris_[i].z};
            for (int k = 0; k < 9; k++)
                rt_put_le32(p + 4 * k, rt_float_to_bits(v[k]));
            rt_put_le32(p + 36, tris_[i].prim);
        }
    }

  private:
    struct NodeDef {
        uint32_t parent;
        std::vector<Child> c;
    };
    struct TriDef {
        float z;
        uint32_t prim;
    };
    std::vector<NodeDef> nodes_;
    std::vector<TriDef> tris_;
};

inline uint32_t leaf_ref(uint32_t tri) { return rt_bvh_leaf_ref(tri, 1); }

// one leaf: the root's only child holds triangle 0
inline Image one_leaf(uint32_t arity)
{
    Image im;
    im.node(RT_BVH_NO_PARENT, {{kNearLeaf, leaf_ref(0)}});
    im.tri(0.0f, 0);
    im.finish(arity);
    return im;
}

// two leaves: slot 0 the far one (triangle 1, z = -2), slot 1 the near one
inline Image two_leaves(uint32_t arity)
{
    Image im;
    im.node(RT_BVH_NO_PARENT, {{kSideLeaf, leaf_ref(1)}, {kNearLeaf, leaf_ref(0)}});
    im.tri(0.0f, 0);
    im.tri(-2.0f, 1);
    im.finish(arity);
    return im;
}

// path of depth: node i (level i) has node i + 1 in slot 1 and a side leaf
// (triangle i + 1) in slot 0; the last node's slot 1 is the near leaf
inline Image path(uint32_t depth, uint32_t arity)
{
    Image im;
    for (uint32_t i = 0; i < depth; i++) {
        uint32_t near = i + 1 < depth ? i + 1 : leaf_ref(0);
        im.node(i == 0 ? RT_BVH_NO_PARENT : i - 1,
                {{kSideLeaf, leaf_ref(i + 1)}, {i + 1 < depth ? kInterior : kNearLeaf, near}});
    }
    im.tri(0.0f, 0);
    for (uint32_t i = 0; i < depth; i++)
        im.tri(-2.0f, i + 1);
    im.finish(arity);
    return im;
}


// ---- the prediction: named stages, summed step by step ----
class Predict {
  public:
    Predict(const Stages &st, const rtsim::MemConfig &mc, const rt_trav_cfg &cfg, uint32_t spill_base)
        : st_(st), mc_(mc), cfg_(cfg), spill_base_(spill_base)
    {
    }
    uint64_t cycles = 0;
    // the table of docs/timing.md: cycles by stage, in the order first met
    std::vector<std::pair<std::string, uint64_t>> by_stage;

    // ray port to the slot's first step: set-up, then the first tmax product
    void setup()
    {
        add("ray set-up (RaySetupLatency + 1)", st_.setup + 1);
        add("tmax product (FpMulLatency)", st_.fp_mul);
        add("check", 1);
    }
    // request (granted in its cycle), memory, box phase: one test per cycle,
    // the last result BoxLatency later, the wake-up a cycle after it
    void node(uint32_t index, unsigned boxes)
    {
        add("node request", 1);
        const uint32_t nb = RT_BVH_NODE_BYTES(cfg_.arity);
        add("node memory", read(cfg_.node_base + nb * index, nb));
        add("box phase (boxes + BoxLatency + 1)", boxes + st_.box + 1);
    }
    void decide() { add("decide", 1); }
    // push scan: one cycle per position after the chosen one, one to leave
    void push_scan(unsigned cnt, unsigned q) { add("push scan", cnt - q); }
    // a spill: the scan's cycle that finds the on-chip part full, the
    // request, the write's latency
    void spill(uint32_t entry)
    {
        add("spill", 2);
        add("spill memory", write(spill_base_ + 8 * entry, 8));
    }
    void child() { add("child", 1); }
    // a leaf: fetch and issue each triangle, the last result TriLatency
    // later, a cycle to see it; a closer hit waits for its tmax product
    void leaf(uint32_t first, unsigned count, bool closer)
    {
        add("leaf", 1);
        for (unsigned i = 0; i < count; i++) {
            add("triangle request", 1);
            add("triangle memory", read(cfg_.tri_base + RT_BVH_TRI_BYTES * (first + i), RT_BVH_TRI_BYTES));
            add("triangle issue", 1);
        }
        add("triangle drain (TriLatency + 1)", st_.tri + 1);
        add("leaf end", 1);
        if (closer)
            add("tmax product (FpMulLatency)", st_.fp_mul);
    }
    void pop() { add("pop / restart / done", 1); }
    // a fill: the pop that finds the on-chip part empty, the request, the read
    void fill(uint32_t entry)
    {
        add("pop / restart / done", 1);
        add("fill", 1);
        add("fill memory", read(spill_base_ + 8 * entry, 8));
    }
    void scan() { add("parent scan / climb", 1); }

    // The accelerator top's launch engine around the core (rt_accel.sv), for
    // a launch of one ray: the ray fetch, granted in the first busy cycle;
    // its record ready for the core the cycle after the response; the core
    // from its ray port to its result port (the cycles before); the result
    // into the write buffer in the result's cycle, the hit write requested
    // the cycle after; the write's response retiring the ray, done at that
    // edge. Its cycles are what CYCLES counts.
    void ray_fetch(uint32_t addr)
    {
        add("ray fetch request", 1);
        add("ray record memory", read(addr, 32u));   // RT_RAY_BYTES
    }
    void hit_write(uint32_t addr)
    {
        add("result into the write buffer", 1);
        add("hit write request", 1);
        add("hit record memory", write(addr, 32u));  // RT_HIT_BYTES
        add("retire, done", 1);
    }

    uint64_t read(uint32_t addr, uint32_t size) { return access(addr, size, false); }
    uint64_t write(uint32_t addr, uint32_t size) { return access(addr, size, true); }

  private:
    const Stages &st_;
    const rtsim::MemConfig &mc_;
    const rt_trav_cfg &cfg_;
    uint32_t spill_base_;
    std::set<uint64_t> lines_;   // lines the cache holds (it holds them all)

    void add(const std::string &stage, uint64_t c)
    {
        cycles += c;
        for (auto &kv : by_stage)
            if (kv.first == stage) {
                kv.second += c;
                return;
            }
        by_stage.push_back({stage, c});
    }
    // rt_mem_model.h for one request at a time: pieces per line in address
    // order; a held line answers after hit_latency; a missed one after the
    // DRAM latency and its transfer, the bank's transfers one after another
    uint64_t access(uint32_t addr, uint32_t size, bool write)
    {
        const uint64_t lb = mc_.cache.line_bytes, bpc = mc_.dram.bytes_per_cycle;
        std::map<uint64_t, uint64_t> bank_free;
        uint64_t ready = 1;
        for (uint64_t line = addr / lb; line <= (addr + size - 1) / lb; line++) {
            uint64_t lo = std::max<uint64_t>(line * lb, addr), hi = std::min<uint64_t>(line * lb + lb, addr + size);
            uint64_t r;
            if (!write && mc_.cache.enabled && lines_.count(line)) {
                r = mc_.cache.hit_latency;
            } else {
                uint64_t bytes = (!write && mc_.cache.enabled) ? lb : hi - lo;
                uint64_t &free = bank_free[line % mc_.dram.banks];
                r = std::max<uint64_t>(mc_.dram.latency, free) + (bytes + bpc - 1) / bpc;
                free = r;
                if (!write && mc_.cache.enabled)
                    lines_.insert(line);
            }
            ready = std::max(ready, r);
        }
        return ready;
    }

};

// The steps of the ray (org (0.1, 0.2, 10), direction -z, hits triangle 0
// at t = 10) on each BVH under each scheme, as docs/timing.md derives them.
// depth: 0 for one leaf, 1 for two leaves, else the path's depth.
inline void steps(Predict &p, uint32_t depth, const rt_trav_cfg &cfg)
{
    const bool any = cfg.any_hit != 0;
    const unsigned cnt = depth == 0 ? 1 : 2;
    const uint32_t levels = depth == 0 ? 1 : depth;   // interior nodes on the way down
    p.setup();
    // down: every node's boxes hit (tmax still the ray's); the near child
    // (slot 1, or the only one) is first
    uint32_t pushed = 0;
    for (uint32_t l = 0; l < levels; l++) {
        p.node(l, cnt);
        if (cfg.scheme == RT_TRAV_PARENT_BACKTRACK) {
            p.scan();
        } else {
            p.decide();
            if (cfg.scheme == RT_TRAV_FULL_STACK || cfg.scheme == RT_TRAV_SHORT_STACK) {
                if (cnt == 2 && cfg.scheme == RT_TRAV_FULL_STACK && pushed >= cfg.stack_onchip)
                    p.spill(pushed - cfg.stack_onchip);
                p.push_scan(cnt, 0);
                pushed += cnt - 1;
            }
            p.child();
        }
    }
    p.leaf(0, 1, true);
    if (any)
        return;   // the first hit ends a shadow ray
    if (cnt == 1) {
        // nothing left: an empty stack, a last trail entry, no parent
        if (cfg.scheme == RT_TRAV_PARENT_BACKTRACK) {
            p.scan();
            p.scan();
        } else {
            p.pop();
        }
        return;
    }
    switch (cfg.scheme) {
    case RT_TRAV_FULL_STACK: {
        // the side leaves, behind the hit: culled as they are popped; the
        // spilled ones read back first
        uint32_t onchip = std::min<uint32_t>(pushed, cfg.stack_onchip);
        for (uint32_t i = 0; i < onchip; i++)
            p.pop();
        for (uint32_t e = pushed - onchip; e-- > 0;)
            p.fill(e);
        p.pop();   // empty: done
        break;
    }
    case RT_TRAV_SHORT_STACK:
    case RT_TRAV_RESTART_TRAIL: {
        // the short stack pops (and culls) its last k entries; the trail
        // then restarts at the deepest level left with a child to visit and
        // comes down again (the side boxes now miss: each level is its
        // last), to find nothing more there
        uint32_t popped = cfg.scheme == RT_TRAV_SHORT_STACK ? std::min(cfg.short_k, levels) : 0;
        for (uint32_t i = 0; i < popped; i++)
            p.pop();
        if (popped == levels) {
            p.pop();
            break;
        }
        uint32_t restart_level = levels - 1 - popped;
        p.pop();   // restart
        for (uint32_t l = 0; l <= restart_level; l++) {
            p.node(l, cnt);
            p.decide();
            if (l == restart_level)
                break;
            if (cfg.scheme == RT_TRAV_SHORT_STACK)
                p.push_scan(cnt, 0);
            p.child();
        }
        p.pop();   // nothing found at the restart level: done
        break;
    }
    default: {
        // parent: the side leaf is not worth a visit; climb to the root,
        // each node fetched again, its side box missing now
        p.scan();
        p.scan();
        for (uint32_t l = levels - 1; l-- > 0;) {
            p.node(l, cnt);
            p.scan();   // find the child climbed from
            p.scan();   // nothing after it
            p.scan();   // climb
        }
        break;
    }
    }
}


// ---- the cases ----
struct MemSetup {
    const char *name;
    rtsim::MemConfig cfg;
};
// the default cache (cold), no cache, a DRAM of latency 37 at 8 bytes a cycle
inline std::vector<MemSetup> latency_mems()
{
    std::vector<MemSetup> mems(3);
    mems[0].name = "cache";
    mems[1].name = "no cache";
    mems[1].cfg.cache.enabled = false;
    mems[2].name = "cache, DRAM 37 at 8 B";
    mems[2].cfg.dram.latency = 37;
    mems[2].cfg.dram.bytes_per_cycle = 8;
    return mems;
}

struct Bvh {
    const char *name;
    uint32_t depth;   // for steps(): 0 one leaf, 1 two leaves, else the path's
    uint32_t arity;
    Image im;
};
inline std::vector<Bvh> latency_bvhs()
{
    return {{"one leaf", 0, 2, one_leaf(2)},           {"two leaves", 1, 2, two_leaves(2)},
            {"path of 8", 8, 2, path(8, 2)},           {"BVH4 one leaf", 0, 4, one_leaf(4)},
            {"BVH4 two leaves", 1, 4, two_leaves(4)}, {"BVH4 path of 8", 8, 4, path(8, 4)}};
}

// The ray of every case: from (0.1, 0.2, 10) along -z, hitting triangle 0 at t = 10.
inline rt_ray latency_ray()
{
    const float org[3] = {0.1f, 0.2f, 10.0f}, dir[3] = {0, 0, -1};
    return rt_make_ray(org, dir, 100.0f);
}

// f(cfg, name) for each scheme (short stack with k = 2 and 8), closest and
// any hit, from base.
inline void for_each_variant(const rt_trav_cfg &base,
                             const std::function<void(const rt_trav_cfg &, const std::string &)> &f)
{
    for (uint32_t scheme = 0; scheme < 4; scheme++)
        for (uint32_t k : {2u, 8u}) {
            if (k == 8 && scheme != RT_TRAV_SHORT_STACK)
                continue;
            for (uint32_t any = 0; any < 2; any++) {
                rt_trav_cfg cfg = base;
                cfg.scheme = scheme;
                cfg.short_k = k;
                cfg.any_hit = any;
                std::string name = rt_trav_scheme_name((rt_trav_scheme)scheme);
                if (scheme == RT_TRAV_SHORT_STACK)
                    name += k == 2 ? " k=2" : " k=8";
                f(cfg, name + (any ? " any-hit" : ""));
            }
        }
}

// The C model on the case: the image is well formed and the ray hits
// triangle 0 at t = 10.
inline bool latency_cmodel_ok(const std::vector<uint8_t> &mem, const rt_trav_cfg &cfg)
{
    rt_mem cm = {mem.data(), mem.size()};
    const rt_ray ray = latency_ray();
    rt_ray_prep prep = rt_ray_setup(&ray);
    rt_hit h;
    rt_trav_counters c;
    return rt_traverse(&cm, &cfg, &prep, &h, &c) == RT_TRAV_OK && h.hit && h.prim == 0 &&
           h.t == rt_float_to_bits(10.0f);
}

}  // namespace tblat

#endif
