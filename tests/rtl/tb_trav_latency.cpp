// tb_trav_latency: the traversal core's single-ray latency, predicted by hand
// and asserted exactly (issue 18, docs/timing.md).
//
// One ray at a time goes through rt_trav_core, with the platform's memory
// timing model (sim/mem/rt_mem_model) behind the port, answering as the
// platform does: a request accepted in cycle c is answered in the cycle
// MemModel::access(c, ...) returns. The cycles from the ray's handshake on
// the ray port to its result's handshake on the result port must equal a sum
// of named stage latencies, step by step, written out below for each BVH:
//
//   one leaf      a root with one child, a leaf of one triangle
//   two leaves    a root with two leaf children, the near one hit
//   path of 8     eight interior nodes in a chain, each with a side leaf
//                 behind the hit, the near leaf at the bottom
//
// under each traversal scheme (full stack with spills and fills, short stack,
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
// usage: tb_trav_latency [rays of the real launch [path of rt_pkg.sv]]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <queue>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "Vrt_trav_core.h"
#include "tb_core.h"
#include "verilated.h"

#include "rt_bvh.h"
#include "rt_mem_model.h"
#include "rt_scenes.h"
#include "rt_testgen.h"
#include "rt_trav.h"

namespace {

// ---- stage latencies, from rt_pkg.sv ----
struct Stages {
    unsigned fp_add = 0, fp_mul = 0, fp_det2 = 0, fp_cmp = 0, div_bits = 0, div_quot = 0;
    unsigned fp_div = 0, setup = 0, box = 0, tri = 0;
};

// The six base latencies as rt_pkg.sv states them; the composite ones as it
// computes them (RaySetupLatency, BoxLatency, TriLatency).
bool read_stages(const char *path, Stages *st, std::string *err)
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

const uint32_t kImageAddr = 0x1000;
const uint32_t kSpillStride = 4096;

// ---- the core, one ray at a time, behind the memory timing model ----
struct Access {
    uint64_t cycle, ready;
    uint32_t addr, size;
    bool we;
    bool dram;   // it waits on DRAM: a read or write went there, or it merged into a fill
};

struct RayResult {
    uint64_t cycles;      // ray handshake to result handshake
    uint32_t status, hit, prim;
    uint32_t ctr[RT_TRAV_COUNTER_FIELDS];
    std::vector<Access> log;
};

class Bench {
  public:
    Bench() : m_(new Vrt_trav_core) {}
    ~Bench() { m_->final(); delete m_; }
    std::vector<uint8_t> mem;

    void reset()
    {
        m_->rst_ni = 0;
        m_->ray_valid_i = 0;
        m_->res_ready_i = 0;
        m_->mem_req_ready_i = 0;
        m_->mem_rsp_valid_i = 0;
        m_->stat_clear_i = 0;
        m_->stat_count_i = 0;
        m_->cfg_stencil_i = 0;
        m_->cfg_pass_switch_i = 2;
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
        model_ = &model;
        log_ = log;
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
        model_ = nullptr;
        *cycles = last - first;
        return done == rays.size() && pending_.empty();
    }

    // One ray through the core; false when no result comes within limit cycles.
    bool run(const rt_ray &r, rtsim::MemModel &model, RayResult *out, uint64_t limit = 200000)
    {
        Vrt_trav_core &m = *m_;
        model_ = &model;
        log_ = &out->log;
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
        model_ = nullptr;
        return done && pending_.empty();
    }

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
    Vrt_trav_core *m_;
    rtsim::MemModel *model_ = nullptr;
    std::vector<Access> *log_ = nullptr;
    std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> pending_;
    uint64_t cycle_ = 0, seq_ = 0;

    // One cycle, as the platform's Accelerator::tick: offer the oldest due
    // response, evaluate, take the request (its ready cycle from the model),
    // then the rising edge. at_edge runs after the evaluation.
    template <class F> void tick(F at_edge)
    {
        Vrt_trav_core &m = *m_;
        bool offer = !pending_.empty() && pending_.top().ready <= cycle_;
        m.mem_rsp_valid_i = offer;
        m.mem_rsp_err_i = 0;
        for (unsigned w = 0; w < 32; w++)
            m.mem_rsp_data_i[w] = 0;
        if (offer) {
            const Pending &p = pending_.top();
            m.mem_rsp_tag_i = p.tag;
            bool ok = (uint64_t)p.addr + p.size <= mem.size();
            m.mem_rsp_err_i = !ok;
            if (ok && p.we)
                std::memcpy(mem.data() + p.addr, p.wdata.data(), p.wdata.size());
            for (uint32_t b = 0; ok && !p.we && b < p.size; b++)
                m.mem_rsp_data_i[b / 4] |= (uint32_t)mem[p.addr + b] << (8 * (b % 4));
        }
        m.mem_req_ready_i = 1;
        m.clk_i = 0;
        m.eval();
        if constexpr (!std::is_same<F, std::nullptr_t>::value)
            at_edge();
        if (offer && m.mem_rsp_ready_o)
            pending_.pop();
        if (m.mem_req_valid_o && model_) {
            Pending p;
            p.tag = m.mem_req_tag_o;
            p.addr = m.mem_req_addr_o;
            p.size = m.mem_req_size_o;
            p.we = m.mem_req_we_o;
            for (uint32_t b = 0; p.we && b < p.size && b < 8; b++)
                p.wdata.push_back((uint8_t)(m.mem_req_wdata_o >> (8 * b)));
            const rtsim::MemStats &ms = model_->stats();
            const uint64_t before = ms.dram_reads + ms.dram_writes + ms.merged_misses;
            p.ready = model_->access(cycle_, p.addr, p.size, p.we);
            p.seq = seq_++;
            log_->push_back({cycle_, p.ready, p.addr, p.size, p.we,
                             ms.dram_reads + ms.dram_writes + ms.merged_misses != before});
            pending_.push(p);
        }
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

// ---- hand-built BVH2 images (docs/memory-formats.md) ----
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

    void finish()
    {
        nodes = (uint32_t)nodes_.size();
        tris = (uint32_t)tris_.size();
        tri_offset = RT_BVH_HEADER_BYTES + 64 * nodes;
        bytes.assign(tri_offset + RT_BVH_TRI_BYTES * tris, 0);
        uint8_t *h = bytes.data();
        rt_put_le32(h + 0, RT_BVH_MAGIC);
        rt_put_le32(h + 4, RT_BVH_VERSION);
        rt_put_le32(h + 8, 2);
        rt_put_le32(h + 12, nodes);
        rt_put_le32(h + 16, tris);
        rt_put_le32(h + 20, RT_BVH_HEADER_BYTES);
        rt_put_le32(h + 24, tri_offset);
        rt_put_le32(h + 28, (uint32_t)bytes.size());
        rt_put_le32(h + 32, nodes);
        for (uint32_t i = 0; i < nodes; i++) {
            uint8_t *p = h + RT_BVH_HEADER_BYTES + 64 * i;
            const NodeDef &d = nodes_[i];
            for (uint32_t k = 0; k < 2; k++) {
                for (int a = 0; a < 3; a++) {
                    float lo = k < d.c.size() ? d.c[k].box.lo[a] : INFINITY;
                    float hi = k < d.c.size() ? d.c[k].box.hi[a] : -INFINITY;
                    rt_put_le32(p + RT_BVH_BOX_OFF(2, k) + 4 * a, rt_float_to_bits(lo));
                    rt_put_le32(p + RT_BVH_BOX_OFF(2, k) + 12 + 4 * a, rt_float_to_bits(hi));
                }
                rt_put_le32(p + RT_BVH_REF_OFF(2, k), k < d.c.size() ? d.c[k].ref : 0);
            }
            rt_put_le32(p + RT_BVH_PARENT_OFF(2), d.parent);
            rt_put_le32(p + RT_BVH_META_OFF(2), (uint32_t)d.c.size() | (2u << 4));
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

uint32_t leaf(uint32_t tri) { return rt_bvh_leaf_ref(tri, 1); }

// one leaf: the root's only child holds triangle 0
Image one_leaf()
{
    Image im;
    im.node(RT_BVH_NO_PARENT, {{kNearLeaf, leaf(0)}});
    im.tri(0.0f, 0);
    im.finish();
    return im;
}

// two leaves: slot 0 the far one (triangle 1, z = -2), slot 1 the near one
Image two_leaves()
{
    Image im;
    im.node(RT_BVH_NO_PARENT, {{kSideLeaf, leaf(1)}, {kNearLeaf, leaf(0)}});
    im.tri(0.0f, 0);
    im.tri(-2.0f, 1);
    im.finish();
    return im;
}

// path of depth: node i (level i) has node i + 1 in slot 1 and a side leaf
// (triangle i + 1) in slot 0; the last node's slot 1 is the near leaf
Image path(uint32_t depth)
{
    Image im;
    for (uint32_t i = 0; i < depth; i++) {
        uint32_t near = i + 1 < depth ? i + 1 : leaf(0);
        im.node(i == 0 ? RT_BVH_NO_PARENT : i - 1,
                {{kSideLeaf, leaf(i + 1)}, {i + 1 < depth ? kInterior : kNearLeaf, near}});
    }
    im.tri(0.0f, 0);
    for (uint32_t i = 0; i < depth; i++)
        im.tri(-2.0f, i + 1);
    im.finish();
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
        add("node memory", read(cfg_.node_base + 64 * index, 64));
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
    uint64_t read(uint32_t addr, uint32_t size) { return access(addr, size, false); }
    uint64_t write(uint32_t addr, uint32_t size) { return access(addr, size, true); }
};

// The steps of the ray (org (0.1, 0.2, 10), direction -z, hits triangle 0
// at t = 10) on each BVH under each scheme, as docs/timing.md derives them.
// depth: 0 for one leaf, 1 for two leaves, else the path's depth.
void steps(Predict &p, uint32_t depth, const rt_trav_cfg &cfg)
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

struct MemSetup {
    const char *name;
    rtsim::MemConfig cfg;
};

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

    std::vector<MemSetup> mems(3);
    mems[0].name = "cache";
    mems[1].name = "no cache";
    mems[1].cfg.cache.enabled = false;
    mems[2].name = "cache, DRAM 37 at 8 B";
    mems[2].cfg.dram.latency = 37;
    mems[2].cfg.dram.bytes_per_cycle = 8;

    struct Bvh {
        const char *name;
        uint32_t depth;
        Image im;
    } bvhs[] = {{"one leaf", 0, one_leaf()}, {"two leaves", 1, two_leaves()}, {"path of 8", 8, path(8)}};

    const float org[3] = {0.1f, 0.2f, 10.0f}, dir[3] = {0, 0, -1};
    const rt_ray ray = rt_make_ray(org, dir, 100.0f);
    Bench tb;
    tb.reset();
    unsigned cases = 0, agree = 0;
    // the stages of the one leaf and the path, full stack, default cache
    std::vector<std::pair<std::string, uint64_t>> table[2];
    uint64_t table_total[2] = {0, 0};
    for (Bvh &b : bvhs) {
        rt_trav_cfg base;
        const uint32_t spill_base = load(tb, b.im.bytes.data(), b.im.bytes.size(), &base);
        for (uint32_t scheme = 0; scheme < 4; scheme++) {
            for (uint32_t k : {2u, 8u}) {
                if (k == 8 && scheme != RT_TRAV_SHORT_STACK)
                    continue;
                for (uint32_t any = 0; any < 2; any++) {
                    for (const MemSetup &ms : mems) {
                        rt_trav_cfg cfg = base;
                        cfg.scheme = scheme;
                        cfg.short_k = k;
                        cfg.any_hit = any;
                        char what[128];
                        std::snprintf(what, sizeof what, "%s, %s%s%s, %s", b.name,
                                      rt_trav_scheme_name((rt_trav_scheme)scheme),
                                      scheme == RT_TRAV_SHORT_STACK ? (k == 2 ? " k=2" : " k=8") : "",
                                      any ? " any-hit" : "", ms.name);
                        // the C model: the image is well formed and the ray hits triangle 0
                        rt_mem cm = {tb.mem.data(), tb.mem.size()};
                        rt_ray_prep prep = rt_ray_setup(&ray);
                        rt_hit h;
                        rt_trav_counters c;
                        rt_trav_status cst = rt_traverse(&cm, &cfg, &prep, &h, &c);
                        rt_check(&s, cst == RT_TRAV_OK && h.hit && h.prim == 0 &&
                                         h.t == rt_float_to_bits(10.0f),
                                 "%s: C model status %s hit %u prim %u", what,
                                 rt_trav_status_name(cst), h.hit, h.prim);
                        tb.configure(cfg, spill_base);
                        rtsim::MemModel model(ms.cfg);
                        RayResult r;
                        if (!rt_check(&s, tb.run(ray, model, &r), "%s: no result, or a response left over",
                                      what))
                            return rt_suite_end(&s);
                        Predict p(st, ms.cfg, cfg, spill_base);
                        steps(p, b.depth, cfg);
                        rt_check(&s, r.status == 0 && r.hit == 1 && r.prim == 0,
                                 "%s: RTL status %u hit %u prim %u", what, r.status, r.hit, r.prim);
                        agree += rt_check(&s, r.cycles == p.cycles, "%s: %llu cycles, predicted %llu",
                                          what, (unsigned long long)r.cycles, (unsigned long long)p.cycles);
                        std::printf("  %-44s %5llu cycles, predicted %5llu\n", what,
                                    (unsigned long long)r.cycles, (unsigned long long)p.cycles);
                        cases++;
                        if (b.depth != 1 && scheme == RT_TRAV_FULL_STACK && !any && &ms == &mems[0]) {
                            table[b.depth != 0] = p.by_stage;
                            table_total[b.depth != 0] = p.cycles;
                        }
                    }
                }
            }
        }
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
