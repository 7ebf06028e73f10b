// rt_golden.cpp - see rt_golden.h. The register semantics are those of
// rtl_model/rtl/rt_accel.sv (docs/registers.md).
#include "rt_golden.h"

#include <cstdio>
#include <cstring>

#include "rt_regs.h"
#include "rt_trav.h"

namespace rtsim {

namespace {
const uint32_t kStackDepth = 8;   // the RTL core's on-chip entries (rt_trav_core StackDepth)

uint32_t &reg(uint32_t *file, uint32_t offset) { return file[offset / 4]; }
uint32_t reg(const uint32_t *file, uint32_t offset) { return file[offset / 4]; }
}  // namespace

rt_trav_cfg launch_cfg(const uint32_t *regs)
{
    const uint32_t mode = reg(regs, RT_REG_MODE);
    rt_trav_cfg cfg;
    cfg.node_base = reg(regs, RT_REG_NODE_BASE);
    cfg.tri_base = reg(regs, RT_REG_TRI_BASE);
    cfg.node_count = reg(regs, RT_REG_NODE_COUNT);
    cfg.tri_count = reg(regs, RT_REG_TRI_COUNT);
    cfg.arity = RT_MODE_GET(mode, ARITY4) ? 4 : 2;
    cfg.scheme = RT_MODE_GET(mode, SCHEME);
    cfg.short_k = RT_MODE_GET(mode, SHORT_K);
    cfg.stack_onchip = reg(regs, RT_REG_STACK_ONCHIP) & 0xffu;   // the RTL's port widths
    cfg.stack_capacity = reg(regs, RT_REG_STACK_CAPACITY) & 0xffffu;
    cfg.any_hit = RT_MODE_GET(mode, ANY_HIT);
    cfg.max_visits = reg(regs, RT_REG_MAX_VISITS);
    return cfg;
}

bool onchip_exceeds_core(const rt_trav_cfg &cfg)
{
    // The RTL slot also rejects more on-chip entries than it has.
    return cfg.scheme == RT_TRAV_FULL_STACK && cfg.stack_onchip > kStackDepth;
}

bool golden_ray_prep(const rt_mem &mem, uint32_t ray_addr, rt_ray_prep *prep)
{
    if ((uint64_t)ray_addr + RT_RAY_BYTES > mem.size)
        return false;
    rt_ray ray;
    uint32_t w[8];
    for (int k = 0; k < 8; k++)
        w[k] = rt_le32(mem.base + ray_addr + 4 * k);
    for (int k = 0; k < 3; k++) {
        ray.org[k] = w[k];
        ray.dir[k] = w[3 + k];
    }
    ray.tmin = w[6];
    ray.tmax = w[7];
    *prep = rt_ray_setup(&ray);
    return true;
}

rt_trav_status golden_ray(const rt_mem &mem, const rt_trav_cfg &cfg, bool onchip_too_deep,
                          uint32_t ray_addr, rt_hit *h, rt_trav_counters *c)
{
    rt_ray_prep prep;
    golden_ray_prep(mem, ray_addr, &prep);
    if (!onchip_too_deep)
        return rt_traverse(&mem, &cfg, &prep, h, c);
    std::memset(c, 0, sizeof *c);
    *h = {0, 0xffffffffu, prep.tmax, 0, 0};
    return RT_TRAV_ERR_STACK;
}

void golden_packet(const rt_mem &mem, const rt_trav_cfg &cfg, uint32_t w, uint32_t box_lanes,
                   uint32_t tri_lanes, uint32_t ray_base, uint32_t i0, uint32_t g, uint32_t *id,
                   uint32_t *k, uint32_t *missing, uint32_t *nmissing, rt_hit *hit,
                   rt_trav_counters *ctr, rt_trav_status *st, rt_exec_counters *ec)
{
    rt_ray_prep prep[RT_EXEC_PACKET_MAX];
    *k = 0;
    *nmissing = 0;
    for (uint32_t j = 0; j < g; j++) {
        if (golden_ray_prep(mem, ray_base + 32u * (i0 + j), &prep[*k]))
            id[(*k)++] = i0 + j;
        else
            missing[(*nmissing)++] = i0 + j;
    }
    if (*k > 0)
        rt_traverse_packet(&mem, &cfg, w, box_lanes, tri_lanes, prep, *k, hit, ctr, st, ec);
}

void golden_hit_record(const rt_hit &h, const rt_trav_counters &c, rt_trav_status st,
                       uint32_t rec[8])
{
    const uint32_t r[8] = {h.t, h.u, h.v, h.prim, RT_HIT_FLAGS(h.hit, st), c.nodes, c.leaves,
                           c.tri_tests};
    std::memcpy(rec, r, sizeof r);
}

GoldenAccelerator::GoldenAccelerator(sc_core::sc_module_name name, const PlatformConfig &cfg,
                                     DeviceMemory &mem)
    : sc_module(name), csr_socket("csr_socket"), cfg_(cfg), mem_(mem)
{
    csr_socket.register_b_transport(this, &GoldenAccelerator::b_transport);
    reg(reg_, RT_REG_STACK_ONCHIP) = 8;
    reg(reg_, RT_REG_STACK_CAPACITY) = 256;
    reg(reg_, RT_REG_MAX_VISITS) = 1u << 20;
    reg(reg_, RT_REG_PASS_SWITCH) = 2;
}

bool GoldenAccelerator::known(uint32_t off, bool *read_only)
{
    static const uint32_t rw[] = {RT_REG_CTRL, RT_REG_IRQ_ENABLE, RT_REG_MODE, RT_REG_NODE_BASE,
                                  RT_REG_NODE_COUNT, RT_REG_TRI_BASE, RT_REG_TRI_COUNT,
                                  RT_REG_RAY_BASE, RT_REG_RAY_COUNT, RT_REG_HIT_BASE,
                                  RT_REG_SPILL_BASE, RT_REG_SPILL_STRIDE, RT_REG_STACK_ONCHIP,
                                  RT_REG_STACK_CAPACITY, RT_REG_MAX_VISITS, RT_REG_PASS_SWITCH};
    static const uint32_t ro[] = {RT_REG_ID, RT_REG_VERSION, RT_REG_STATUS, RT_REG_ERR_STATUS,
                                  RT_REG_ERR_RAY, RT_REG_ERR_ADDR, RT_REG_ERR_UNIT, RT_REG_CYCLES,
                                  RT_REG_RAYS, RT_REG_ERRORS, RT_REG_BOX_BUSY, RT_REG_TRI_BUSY,
                                  RT_REG_MEM_REQS, RT_REG_MEM_READ_BYTES, RT_REG_MEM_WRITE_BYTES,
                                  RT_REG_EXEC_NODE_FETCHES, RT_REG_EXEC_LEAF_VISITS,
                                  RT_REG_EXEC_TRI_FETCHES, RT_REG_EXEC_BOX_ISSUES,
                                  RT_REG_EXEC_BOX_USEFUL, RT_REG_EXEC_TRI_ISSUES,
                                  RT_REG_EXEC_TRI_USEFUL, RT_REG_EXEC_PACKETS, RT_REG_LANES,
                                  RT_REG_UNITS};
    *read_only = false;
    for (uint32_t r : rw)
        if (off == r)
            return true;
    *read_only = true;
    for (uint32_t r : ro)
        if (off == r)
            return true;
    return off % 4 == 0 &&
           ((off >= RT_REG_CTR_BASE && off < RT_REG_CTR_BASE + 4 * RT_REG_CTR_COUNT) ||
            (off >= RT_REG_STENCIL_BASE && off < RT_REG_STENCIL_BASE + 4 * RT_REG_STENCIL_COUNT) ||
            (off >= RT_REG_SLOTS_BASE && off < RT_REG_SLOTS_BASE + 4 * RT_REG_SLOTS_COUNT));
}

void GoldenAccelerator::b_transport(tlm::tlm_generic_payload &gp, sc_core::sc_time &delay)
{
    delay += sc_core::sc_time(cfg_.csr_latency_ns, sc_core::SC_NS);
    uint64_t off = gp.get_address();
    bool write = gp.is_write(), read_only = false;
    if (gp.get_data_length() != 4 || off > 0xfff || !known((uint32_t)off, &read_only) ||
        (write && read_only)) {
        char msg[112];
        std::snprintf(msg, sizeof msg, "accelerator CSR %s at 0x%llx: no such register%s",
                      write ? "write" : "read", (unsigned long long)off,
                      write ? " or read-only" : "");
        if (error_.empty())
            error_ = msg;
        gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    uint32_t v = 0;
    if (write) {
        std::memcpy(&v, gp.get_data_ptr(), 4);
        if (off == RT_REG_CTRL) {
            if (v & (1u << RT_CTRL_IRQ_ACK))
                irq_ = false;
            if (v & (1u << RT_CTRL_START)) {
                launch();
                if (irq_en_) {
                    irq_ = true;
                    irq_event_.notify(delay);
                }
            } else if (v & (1u << RT_CTRL_CLEAR_STATS)) {
                clear_counters();
            }
        } else if (off == RT_REG_IRQ_ENABLE) {
            irq_en_ = v & 1u;
            reg(reg_, (uint32_t)off) = v & 1u;
        } else if (off == RT_REG_PASS_SWITCH) {
            reg(reg_, (uint32_t)off) = v & 0xffu;
        } else if (off == RT_REG_MODE) {
            reg(reg_, (uint32_t)off) = v & RT_MODE_MASK;
        } else {
            reg(reg_, (uint32_t)off) = v;
        }
    } else {
        if (off == RT_REG_ID)
            v = RT_ID_VALUE;
        else if (off == RT_REG_VERSION)
            v = RT_VERSION_VALUE;
        else if (off == RT_REG_CTRL)
            v = 0;
        else if (off == RT_REG_STATUS)
            v = (uint32_t)done_ << RT_STATUS_DONE | (uint32_t)err_ << RT_STATUS_ERROR;
        else if (off == RT_REG_LANES)
            v = cfg_.box_lanes << RT_LANES_BOX_SHIFT | cfg_.tri_lanes << RT_LANES_TRI_SHIFT |
                cfg_.slots << RT_LANES_SLOTS_SHIFT;
        else if (off == RT_REG_UNITS)
            v = units();
        else if (off >= RT_REG_SLOTS_BASE)
            v = 0;   // slot-cycles: untimed (LANES says they are not built)
        else if (off >= RT_REG_STENCIL_BASE)
            v = stencil_[(off - RT_REG_STENCIL_BASE) / 4];
        else if (off >= RT_REG_CTR_BASE && off < RT_REG_CTR_BASE + 4 * RT_REG_CTR_COUNT)
            v = ctr_[(off - RT_REG_CTR_BASE) / 4];
        else
            v = reg(reg_, (uint32_t)off);
        std::memcpy(gp.get_data_ptr(), &v, 4);
    }
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

void GoldenAccelerator::mem_error(uint32_t addr, uint32_t unit)
{
    if (reg(reg_, RT_REG_ERR_UNIT) == 0) {   // the first failed access only
        reg(reg_, RT_REG_ERR_ADDR) = addr;
        reg(reg_, RT_REG_ERR_UNIT) = unit;
    }
    err_ = true;
}

void GoldenAccelerator::clear_counters()
{
    for (uint32_t o = RT_REG_ERR_STATUS; o < 0x100; o += 4)
        if (o != RT_REG_LANES && o != RT_REG_PASS_SWITCH)
            reg(reg_, o) = 0;
    std::memset(ctr_, 0, sizeof ctr_);
    std::memset(stencil_, 0, sizeof stencil_);
    err_ = false;
}

void GoldenAccelerator::retire(uint32_t i, const rt_hit &h, const rt_trav_counters &c,
                               rt_trav_status st, uint32_t hit_base, uint64_t &errors,
                               uint64_t &reqs, uint64_t &wr)
{
    DeviceBytes &m = mem_.bytes;
    const uint32_t *cc = &c.nodes;
    for (int k = 0; k < RT_TRAV_COUNTER_FIELDS; k++)
        ctr_[k] += cc[k];
    if (st != RT_TRAV_OK) {
        errors++;
        if (reg(reg_, RT_REG_ERR_STATUS) == 0) {
            reg(reg_, RT_REG_ERR_STATUS) = st;
            reg(reg_, RT_REG_ERR_RAY) = i;
        }
        err_ = true;
        if (st == RT_TRAV_ERR_MEM)
            mem_error(c.fault_addr, RT_UNIT_TRAVERSAL);
    }
    const uint32_t ha = hit_base + 32u * i;
    reqs++;
    wr += RT_HIT_BYTES;
    if ((uint64_t)ha + RT_HIT_BYTES > m.size()) {
        mem_error(ha, RT_UNIT_HIT_WRITE);
        return;
    }
    uint32_t rec[8];
    golden_hit_record(h, c, st, rec);
    for (int k = 0; k < 8; k++)
        rt_put_le32(m.data() + ha + 4 * k, rec[k]);
}

void GoldenAccelerator::launch()
{
    clear_counters();
    done_ = false;

    const uint32_t mode = reg(reg_, RT_REG_MODE);
    const uint32_t exec = RT_MODE_GET(mode, EXEC), w = 4u << RT_MODE_GET(mode, PACKET_WCODE);
    const rt_trav_cfg cfg = launch_cfg(reg_);
    const bool onchip_too_deep = onchip_exceeds_core(cfg);
    DeviceBytes &m = mem_.bytes;
    const rt_mem mem = {m.data(), m.size()};
    const uint32_t n = reg(reg_, RT_REG_RAY_COUNT), ray_base = reg(reg_, RT_REG_RAY_BASE);
    const uint32_t hit_base = reg(reg_, RT_REG_HIT_BASE);
    const uint32_t node_bytes = RT_BVH_NODE_BYTES(cfg.arity);
    uint64_t rays = 0, errors = 0, reqs = 0, rd = 0, wr = 0;
    rt_exec_counters ec = {};
    // (a packet with a scheme it cannot use reports an error on every ray)
    const bool packets = exec == RT_MODE_EXEC_PACKET && !onchip_too_deep;
    // the stencil and simd:W replay the rays' step traces on the slot array
    const bool stencil = exec == RT_MODE_EXEC_STENCIL || exec == RT_MODE_EXEC_SIMD;
    if (stencil) {
        steps_.clear();
        step_off_.assign(1, 0);
    }
    // The rays in groups: a packet's W consecutive rays, or one at a time.
    const uint32_t group = packets ? w : 1;
    for (uint32_t i0 = 0; i0 < n; i0 += group) {
        const uint32_t g = n - i0 < group ? n - i0 : group;
        rt_ray_prep prep[RT_EXEC_PACKET_MAX];
        uint32_t id[RT_EXEC_PACKET_MAX], k = 0;
        rt_hit h[RT_EXEC_PACKET_MAX];
        rt_trav_counters c[RT_EXEC_PACKET_MAX];
        rt_trav_status st[RT_EXEC_PACKET_MAX];
        reqs += g;
        rd += (uint64_t)g * RT_RAY_BYTES;
        if (packets) {
            uint32_t missing[RT_EXEC_PACKET_MAX], nm = 0;
            golden_packet(mem, cfg, w, cfg_.box_lanes, cfg_.tri_lanes, ray_base, i0, g, id, &k,
                          missing, &nm, h, c, st, &ec);
            for (uint32_t j = 0; j < nm; j++)
                mem_error(ray_base + 32u * missing[j], RT_UNIT_RAY_FETCH);
        } else if (golden_ray_prep(mem, ray_base + 32u * i0, &prep[0])) {
            id[k++] = i0;
        } else {
            mem_error(ray_base + 32u * i0, RT_UNIT_RAY_FETCH);
        }
        rays += k;
        if (!packets && k > 0) {
            if (onchip_too_deep) {
                std::memset(&c[0], 0, sizeof c[0]);
                h[0] = {0, 0xffffffffu, prep[0].tmax, 0, 0};
                st[0] = RT_TRAV_ERR_STACK;
            } else if (stencil) {
                uint8_t buf[4096];
                rt_step_trace tr = {buf, sizeof buf, sizeof buf};
                st[0] = rt_traverse_steps(&mem, &cfg, &prep[0], &h[0], &c[0], &tr);
                const size_t at = steps_.size();
                steps_.resize(at + tr.len);
                if (tr.len <= tr.cap) {
                    std::memcpy(steps_.data() + at, buf, tr.len);
                } else {   // a long ray: again, into the whole of its trace
                    rt_step_trace all = {steps_.data() + at, tr.len, tr.len};
                    st[0] = rt_traverse_steps(&mem, &cfg, &prep[0], &h[0], &c[0], &all);
                }
                step_off_.push_back((uint32_t)steps_.size());
            } else {
                st[0] = rt_traverse(&mem, &cfg, &prep[0], &h[0], &c[0]);
            }
            // the work of one ray on its own: one lane per issue
            ec.node_fetches += c[0].nodes;
            ec.leaf_visits += c[0].leaves;
            ec.tri_fetches += c[0].tri_tests;
            ec.box_issues += c[0].box_tests;
            ec.box_useful += c[0].box_tests;
            ec.tri_issues += c[0].tri_tests;
            ec.tri_useful += c[0].tri_tests;
            ec.spill_entries += c[0].spill_bytes / RT_TRAV_FULL_ENTRY_BYTES;
            ec.fill_entries += c[0].fill_bytes / RT_TRAV_FULL_ENTRY_BYTES;
        }
        for (uint32_t j = 0; j < k; j++)
            retire(id[j], h[j], c[j], st[j], hit_base, errors, reqs, wr);
    }
    if (packets) {
        // the packets' stacks (masks included) are the launch's stack traffic
        ctr_[RT_TRAV_CTR_INDEX(restarts)] = (uint32_t)ec.restarts;
        ctr_[RT_TRAV_CTR_INDEX(max_depth)] = (uint32_t)ec.max_depth;
        ctr_[RT_TRAV_CTR_INDEX(push_bytes)] = (uint32_t)ec.push_bytes;
        ctr_[RT_TRAV_CTR_INDEX(pop_bytes)] = (uint32_t)ec.pop_bytes;
        ctr_[RT_TRAV_CTR_INDEX(spill_bytes)] = (uint32_t)ec.spill_bytes;
        ctr_[RT_TRAV_CTR_INDEX(fill_bytes)] = (uint32_t)ec.fill_bytes;
    }
    // the memory traffic the hardware makes: one request per node fetch,
    // triangle record and stack entry moved
    reqs += ec.node_fetches + ec.tri_fetches + ec.spill_entries + ec.fill_entries;
    rd += ec.node_fetches * node_bytes + ec.tri_fetches * RT_BVH_TRI_BYTES +
          ctr_[RT_TRAV_CTR_INDEX(fill_bytes)];
    wr += ctr_[RT_TRAV_CTR_INDEX(spill_bytes)];
    if (stencil && rays > 0) {
        std::vector<rt_step_trace> tr(rays);
        for (uint64_t r = 0; r < rays; r++) {
            const uint32_t len = step_off_[r + 1] - step_off_[r];
            tr[r] = {steps_.data() + step_off_[r], len, len};
        }
        const rt_sched_cfg sched = exec == RT_MODE_EXEC_SIMD
            ? rt_sched_simd(cfg_.slots, w, RT_MODE_GET(mode, SIMD_RULE), RT_MODE_GET(mode, SIMD_REFILL))
            : rt_sched_stencil(cfg_.slots);
        rt_sched_counters sc = {};
        rt_sched_run(tr.data(), (uint32_t)rays, &sched, &sc);
        for (int k = 0; k < RT_STEP_KINDS; k++) {
            stencil_[k] = (uint32_t)sc.passes[k];
            stencil_[RT_STEP_KINDS + k] = (uint32_t)sc.enabled[k];
            stencil_[2 * RT_STEP_KINDS + k] = (uint32_t)sc.occupied[k];
        }
        stencil_[3 * RT_STEP_KINDS] = (uint32_t)sc.empty_wait;
        stencil_[3 * RT_STEP_KINDS + 1] = (uint32_t)sc.empty_done;
    }
    reg(reg_, RT_REG_RAYS) = (uint32_t)rays;
    reg(reg_, RT_REG_ERRORS) = (uint32_t)errors;
    reg(reg_, RT_REG_BOX_BUSY) = (uint32_t)ec.box_issues;
    reg(reg_, RT_REG_TRI_BUSY) = (uint32_t)ec.tri_issues;
    reg(reg_, RT_REG_MEM_REQS) = (uint32_t)reqs;
    reg(reg_, RT_REG_MEM_READ_BYTES) = (uint32_t)rd;
    reg(reg_, RT_REG_MEM_WRITE_BYTES) = (uint32_t)wr;
    reg(reg_, RT_REG_EXEC_NODE_FETCHES) = (uint32_t)ec.node_fetches;
    reg(reg_, RT_REG_EXEC_LEAF_VISITS) = (uint32_t)ec.leaf_visits;
    reg(reg_, RT_REG_EXEC_TRI_FETCHES) = (uint32_t)ec.tri_fetches;
    reg(reg_, RT_REG_EXEC_BOX_ISSUES) = (uint32_t)ec.box_issues;
    reg(reg_, RT_REG_EXEC_BOX_USEFUL) = (uint32_t)ec.box_useful;
    reg(reg_, RT_REG_EXEC_TRI_ISSUES) = (uint32_t)ec.tri_issues;
    reg(reg_, RT_REG_EXEC_TRI_USEFUL) = (uint32_t)ec.tri_useful;
    reg(reg_, RT_REG_EXEC_PACKETS) = (uint32_t)ec.packets;
    reg(reg_, RT_REG_CYCLES) = 0;
    done_ = true;
}

}  // namespace rtsim
