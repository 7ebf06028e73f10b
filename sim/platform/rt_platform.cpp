// rt_platform.cpp - see rt_platform.h.
#include "rt_platform.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "rt_bvh.h"
#include "rt_cpu_costs.h"
#include "rt_golden.h"
#include "rt_hal.h"
#include "rt_regs.h"

namespace rtsim {

using sc_core::sc_time;
using sc_core::SC_NS;

// What a memory port request is for, from its tag (docs/registers.md,
// "Memory port tags": bit 7 the launch engine, bit 6 its hit writes), write
// flag and size (docs/memory-formats.md, "Memory port": a traversal slot
// reads 64- or 128-byte nodes, 48-byte triangle records and 8-byte stack
// entries, and writes only stack entries; a packet slot's entries are 9 or
// 10 bytes, execution-schemes.md).
namespace {

MemKind port_kind(uint32_t tag, bool we, uint32_t size)
{
    if (tag & 0x80u)
        return (tag & 0x40u) ? MemKind::Hit : MemKind::Ray;
    if (we)
        return size >= 8 && size <= 10 ? MemKind::Spill : MemKind::Other;
    switch (size) {
    case 64:
    case 128: return MemKind::Node;
    case RT_BVH_TRI_BYTES: return MemKind::Tri;
    case 8:
    case 9:
    case 10: return MemKind::Fill;
    default: return MemKind::Other;
    }
}

}  // namespace

// ---- device memory ----

DeviceMemory::DeviceMemory(sc_core::sc_module_name name, uint32_t size)
    : sc_module(name), socket("socket"), bytes(size)
{
    socket.register_b_transport(this, &DeviceMemory::b_transport);
    socket.register_get_direct_mem_ptr(this, &DeviceMemory::get_direct_mem_ptr);
}

void DeviceMemory::b_transport(tlm::tlm_generic_payload &gp, sc_time &delay)
{
    uint64_t addr = gp.get_address();
    unsigned len = gp.get_data_length();
    if (addr + len > bytes.size()) {
        gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    if (gp.is_write())
        std::memcpy(bytes.data() + addr, gp.get_data_ptr(), len);
    else
        std::memcpy(gp.get_data_ptr(), bytes.data() + addr, len);
    gp.set_dmi_allowed(true);
    delay += sc_time(1, SC_NS);
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

bool DeviceMemory::get_direct_mem_ptr(tlm::tlm_generic_payload &, tlm::tlm_dmi &dmi)
{
    dmi.allow_read_write();
    dmi.set_dmi_ptr(bytes.data());
    dmi.set_start_address(0);
    dmi.set_end_address(bytes.size() - 1);
    dmi.set_read_latency(sc_time(1, SC_NS));
    dmi.set_write_latency(sc_time(1, SC_NS));
    return true;
}

// ---- accelerator ----

Accelerator::Accelerator(sc_core::sc_module_name name, const PlatformConfig &cfg,
                         DeviceMemory &mem)
    : sc_module(name), csr_socket("csr_socket"), cfg_(cfg), mem_(mem), model_mem_(cfg.mem),
      model_((cfg.rtl_model ? cfg.rtl_model : rt_rtl_model_create)()), m_(model_->ports),
      period_(1000.0 / cfg.clock_mhz, SC_NS)
{
    csr_socket.register_b_transport(this, &Accelerator::b_transport);
    qk_.reset();
    if (!cfg.trace_path.empty())
        tracing_ = model_->open_trace(cfg.trace_path, error_);
    *m_.csr_valid_i = 0;
    *m_.mem_req_ready_i = 1;
    *m_.mem_rsp_valid_i = 0;
    *m_.rst_ni = 0;
    tick();
    tick();
    *m_.rst_ni = 1;
    tick();
    trace_t0_ = cycle_;   // the reset's cycles stay at the start of the trace
    cycle_ = 0;
    timeline_.clear();    // nor in the timeline
    box_busy_done_ = tri_busy_done_ = 0;
    box_busy_seen_ = tri_busy_seen_ = 0;
    SC_HAS_PROCESS(Accelerator);
    SC_THREAD(run);
}

Accelerator::~Accelerator() { delete model_; }

bool Accelerator::irq() const { return *m_.irq_o; }

// One accelerator cycle: offer the oldest due response, evaluate, take the
// memory request (its ready cycle from the timing model), clock edge.
void Accelerator::tick()
{
    const RtlPorts &m = m_;
    bool offer = !pending_.empty() && pending_.top().ready <= cycle_;
    *m.mem_rsp_valid_i = offer;
    *m.mem_rsp_err_i = 0;
    if (offer) {
        const Pending &p = pending_.top();
        bool ok = (uint64_t)p.addr + p.size <= mem_.bytes.size() && p.size <= 128;
        *m.mem_rsp_tag_i = p.tag;
        *m.mem_rsp_err_i = !ok;
        if (ok && p.we)
            std::memcpy(mem_.bytes.data() + p.addr, p.wdata, p.size > 32 ? 32 : p.size);
        // A read's bytes, little-endian words (byte b at bits 8 * (b % 4) of
        // word b / 4), zero beyond its size; a write's response carries none.
        bool read = ok && !p.we;
        uint32_t words = read ? p.size / 4 : 0;
        const uint8_t *src = mem_.bytes.data() + p.addr;
        for (uint32_t w = 0; w < words; w++)
            m.mem_rsp_data_i[w] = rt_le32(src + 4 * w);
        uint32_t tail = 0;
        for (uint32_t b = 4 * words; read && b < p.size; b++)
            tail |= (uint32_t)src[b] << (8 * (b % 4));
        for (uint32_t w = words; w < 32; w++)
            m.mem_rsp_data_i[w] = w == words ? tail : 0;
    }
    *m.mem_req_ready_i = 1;
    *m.clk_i = 0;
    model_->eval();
    dump(2 * (trace_t0_ + cycle_));
    if (offer && *m.mem_rsp_ready_o)
        pending_.pop();
    if (*m.mem_req_valid_o) {
        Pending p;
        p.tag = *m.mem_req_tag_o;
        p.addr = *m.mem_req_addr_o;
        p.size = *m.mem_req_size_o;
        p.we = *m.mem_req_we_o;
        for (unsigned w = 0; w < 8; w++)
            rt_put_le32(p.wdata + 4 * w, m.mem_req_wdata_o[w]);
        p.ready = model_mem_.access(cycle_, p.addr, p.size, p.we, port_kind(p.tag, p.we, p.size));
        if (p.tag & 0x80u) {
            // The launch engine (registers.md, tags): a ray fetch or a hit write.
            const bool hit = p.tag & 0x40u;
            const uint32_t off = p.addr - shadow_[(hit ? RT_REG_HIT_BASE : RT_REG_RAY_BASE) / 4];
            const uint32_t ray = off / RT_RAY_BYTES, at = (uint32_t)(cycle_ - launch_start_);
            if (off % RT_RAY_BYTES == 0 && ray < ray_fetch_.size()) {
                if (hit)
                    ray_cycles_[ray] = at - ray_fetch_[ray];
                else
                    ray_fetch_[ray] = at;
            }
        }
        p.seq = seq_++;
        pending_.push(p);
        if (cfg_.check && p.we && (p.tag & 0xc0u) == 0xc0u)
            check_hit(p);   // a hit record of the launch engine
    }
    *m.clk_i = 1;
    model_->eval();
    dump(2 * (trace_t0_ + cycle_) + 1);
    cycle_++;
    if (cfg_.sample_cycles && cycle_ % cfg_.sample_cycles == 0) {
        read_busy();
        timeline_.push_back(sample_now());
    }
}

// A read through the CSR port while the clock is high: the read mux is
// combinational and the port drives no state until the next rising edge,
// which comes after the port is released.
uint32_t Accelerator::peek_csr(uint32_t offset)
{
    const RtlPorts &m = m_;
    *m.csr_valid_i = 1;
    *m.csr_we_i = 0;
    *m.csr_addr_i = offset;
    model_->eval();
    const uint32_t v = *m.csr_rdata_o;
    *m.csr_valid_i = 0;
    model_->eval();
    return v;
}

uint32_t Accelerator::units() { return peek_csr(RT_REG_UNITS); }

// The busy registers count the current launch from its start; a value
// below the last one read means a new launch began.
void Accelerator::read_busy()
{
    const uint32_t box = peek_csr(RT_REG_BOX_BUSY), tri = peek_csr(RT_REG_TRI_BUSY);
    if (box < box_busy_seen_ || tri < tri_busy_seen_) {
        box_busy_seen_ = 0;
        tri_busy_seen_ = 0;
    }
    box_busy_done_ += box - box_busy_seen_;
    tri_busy_done_ += tri - tri_busy_seen_;
    box_busy_seen_ = box;
    tri_busy_seen_ = tri;
}

TimelineSample Accelerator::sample_now() const
{
    TimelineSample t;
    const MemStats &ms = model_mem_.stats();
    t.cycle = cycle_;
    t.dram_bytes = ms.dram_bytes;
    t.line_accesses = ms.line_accesses;
    t.cache_hits = ms.hits;
    t.box_busy = box_busy_done_;
    t.tri_busy = tri_busy_done_;
    return t;
}

std::vector<TimelineSample> Accelerator::timeline() const
{
    std::vector<TimelineSample> t = timeline_;
    if (cfg_.sample_cycles && (t.empty() || t.back().cycle < cycle_))
        t.push_back(sample_now());
    return t;
}

// Waveform samples at both clock phases, inside the trace window.
void Accelerator::dump(uint64_t t)
{
    if (tracing_ && cycle_ >= cfg_.trace_begin && (cfg_.trace_end == 0 || cycle_ < cfg_.trace_end))
        model_->dump_trace(t);
}

void Accelerator::b_transport(tlm::tlm_generic_payload &gp, sc_time &delay)
{
    delay += sc_time(cfg_.csr_latency_ns, SC_NS);
    uint64_t addr = gp.get_address();
    if (gp.get_data_length() != 4 || addr > 0xfff) {
        char msg[96];
        std::snprintf(msg, sizeof msg, "accelerator CSR access at 0x%llx (%u bytes): out of range",
                      (unsigned long long)addr, gp.get_data_length());
        if (error_.empty())
            error_ = msg;
        gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    const RtlPorts &m = m_;
    uint32_t value = 0;
    if (gp.is_write())
        std::memcpy(&value, gp.get_data_ptr(), 4);
    *m.csr_valid_i = 1;
    *m.csr_we_i = gp.is_write();
    *m.csr_addr_i = (uint32_t)addr;
    *m.csr_wdata_i = value;
    *m.clk_i = 0;
    model_->eval();
    bool err = *m.csr_err_o;
    uint32_t rdata = *m.csr_rdata_o;
    if (gp.is_write() && !err)
        tick();   // a write takes effect at a clock edge
    *m.csr_valid_i = 0;
    *m.clk_i = 0;
    model_->eval();
    if (err) {
        char msg[96];
        std::snprintf(msg, sizeof msg, "accelerator CSR %s at 0x%03llx: no such register%s",
                      gp.is_write() ? "write" : "read", (unsigned long long)addr,
                      gp.is_write() ? " or read-only" : "");
        if (error_.empty())
            error_ = msg;
        gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    if (!gp.is_write())
        std::memcpy(gp.get_data_ptr(), &rdata, 4);
    if (gp.is_write() && addr < 0x100)
        shadow_[addr / 4] = value;
    if (gp.is_write() && addr == RT_REG_CTRL && (value & (1u << RT_CTRL_START))) {
        launch_start_ = cycle_;
        check_packets_.clear();
        box_busy_seen_ = tri_busy_seen_ = 0;   // the start cleared the busy registers
        ray_fetch_.assign(shadow_[RT_REG_RAY_COUNT / 4], 0);
        ray_cycles_.assign(shadow_[RT_REG_RAY_COUNT / 4], 0);
        kick_.notify(delay);
    }
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

void Accelerator::stop(const std::string &why)
{
    if (error_.empty())
        error_ = why;
    stopped_ = true;
    irq_event_.notify(sc_core::SC_ZERO_TIME);   // wake the CPU so it sees the stop
    sc_core::sc_stop();
}

std::string compare_hit_record(uint32_t ray, const uint32_t got[8], const uint32_t want[8])
{
    bool error_status = RT_HIT_FLAGS_STATUS(want[4]) != RT_TRAV_OK;
    bool same = true;
    for (int k = 0; k < (error_status ? 5 : 8); k++)
        same = same && got[k] == want[k];
    if (same)
        return "";
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "--check: ray %u differs: RTL hit %u prim %u t %08x u %08x v %08x status %u "
                  "nodes %u leaves %u tris %u; C model hit %u prim %u t %08x u %08x v %08x "
                  "status %u nodes %u leaves %u tris %u",
                  ray, RT_HIT_FLAGS_HIT(got[4]), got[3], got[0], got[1], got[2], RT_HIT_FLAGS_STATUS(got[4]),
                  got[5], got[6], got[7], RT_HIT_FLAGS_HIT(want[4]), want[3], want[0], want[1], want[2],
                  RT_HIT_FLAGS_STATUS(want[4]), want[5], want[6], want[7]);
    return msg;
}

void Accelerator::check_hit(const Pending &p)
{
    const uint32_t hit_base = shadow_[RT_REG_HIT_BASE / 4], ray_base = shadow_[RT_REG_RAY_BASE / 4];
    uint32_t ray = (p.addr - hit_base) / RT_HIT_BYTES;
    uint32_t ray_addr = ray_base + ray * RT_RAY_BYTES;
    if ((uint64_t)ray_addr + RT_RAY_BYTES > mem_.bytes.size())
        return;   // the ray record itself was unreadable: nothing to recompute
    const rt_mem mem = {mem_.bytes.data(), mem_.bytes.size()};
    const rt_trav_cfg cfg = launch_cfg(shadow_);
    const uint32_t mode = shadow_[RT_REG_MODE / 4];
    uint32_t want[8], got[8];
    if (RT_MODE_GET(mode, EXEC) == RT_MODE_EXEC_PACKET && !onchip_exceeds_core(cfg)) {
        // the ray's packet, traced once when its first record is checked
        const uint32_t w = 4u << RT_MODE_GET(mode, PACKET_WCODE), i0 = ray / w * w;
        auto it = check_packets_.find(i0);
        if (it == check_packets_.end()) {
            const uint32_t n = shadow_[RT_REG_RAY_COUNT / 4];
            uint32_t id[RT_EXEC_PACKET_MAX], k, missing[RT_EXEC_PACKET_MAX], nm;
            rt_hit h[RT_EXEC_PACKET_MAX];
            rt_trav_counters c[RT_EXEC_PACKET_MAX];
            rt_trav_status st[RT_EXEC_PACKET_MAX];
            rt_exec_counters ec = {};
            golden_packet(mem, cfg, w, 1, 1, ray_base, i0, std::min(w, n - i0), id, &k, missing,
                          &nm, h, c, st, &ec);
            CheckPacket &cp = check_packets_[i0];
            cp.left = k;
            for (uint32_t j = 0; j < k; j++)
                golden_hit_record(h[j], c[j], st[j], cp.rec[id[j] - i0]);
            it = check_packets_.find(i0);
        }
        std::memcpy(want, it->second.rec[ray - i0], sizeof want);
        if (--it->second.left == 0)
            check_packets_.erase(it);
    } else {
        rt_hit h;
        rt_trav_counters c;
        rt_trav_status st = golden_ray(mem, cfg, onchip_exceeds_core(cfg), ray_addr, &h, &c);
        golden_hit_record(h, c, st, want);
    }
    for (int k = 0; k < 8; k++)
        got[k] = rt_le32(p.wdata + 4 * k);
    checked_++;
    std::string diff = compare_hit_record(ray, got, want);
    if (!diff.empty())
        stop(diff);
}

void Accelerator::run()
{
    for (;;) {
        if (!*m_.busy_o && pending_.empty()) {
            // Idle. The sync may itself wait, and a launch started meanwhile
            // (its kick_ then already fired) shows as busy_o: look again
            // before sleeping until the next start.
            qk_.sync();
            if (!*m_.busy_o && pending_.empty())
                wait(kick_);
            qk_.reset();
            continue;
        }
        tick();
        qk_.inc(period_);
        // A launch's last busy cycles, before the next start clears the registers.
        if (cfg_.sample_cycles && busy_prev_ && !*m_.busy_o)
            read_busy();
        busy_prev_ = *m_.busy_o;
        bool irq = *m_.irq_o;
        if (irq && !irq_prev_)
            irq_event_.notify(qk_.get_local_time());
        irq_prev_ = irq;
        if (cfg_.max_cycles && *m_.busy_o && cycle_ - launch_start_ > cfg_.max_cycles) {
            char msg[128];
            std::snprintf(msg, sizeof msg,
                          "accelerator watchdog: launch still busy after %llu cycles (--max-cycles)",
                          (unsigned long long)cfg_.max_cycles);
            qk_.sync();
            stop(msg);
            return;
        }
        if (stopped_)
            return;
        if (qk_.need_sync())
            qk_.sync();
    }
}

// ---- control CPU ----

namespace {
ControlCpu *g_cpu = nullptr;   // the HAL's platform (one CPU per process)
}

ControlCpu::ControlCpu(sc_core::sc_module_name name, const PlatformConfig &cfg,
                       AccelEngine &accel, std::function<int()> firmware)
    : sc_module(name), csr_socket("csr_socket"), mem_socket("mem_socket"), cfg_(cfg),
      accel_(accel), firmware_(std::move(firmware)), kernels_(RT_CPU_KERNELS),
      cpu_period_(1000.0 / cfg.cpu_clock_mhz, SC_NS)
{
    g_cpu = this;
    SC_HAS_PROCESS(ControlCpu);
    SC_THREAD(run);
}

void ControlCpu::run()
{
    qk_.reset();
    tlm::tlm_generic_payload gp;
    tlm::tlm_dmi dmi;
    gp.set_address(0);
    if (mem_socket->get_direct_mem_ptr(gp, dmi)) {
        dmi_ptr_ = dmi.get_dmi_ptr();
        dmi_size_ = (uint32_t)(dmi.get_end_address() + 1);
    }
    exit_code_ = firmware_();
    finished_ = true;
    qk_.sync();
    sc_core::sc_stop();
}

int ControlCpu::csr_access(bool write, uint32_t offset, uint32_t *value)
{
    tlm::tlm_generic_payload gp;
    uint32_t data = write ? *value : 0;
    gp.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
    gp.set_address(offset);
    gp.set_data_ptr(reinterpret_cast<unsigned char *>(&data));
    gp.set_data_length(4);
    gp.set_streaming_width(4);
    gp.set_byte_enable_ptr(nullptr);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_time delay = qk_.get_local_time();
    csr_socket->b_transport(gp, delay);
    qk_.set(delay);
    if (qk_.need_sync())
        qk_.sync();
    if (gp.is_response_error()) {
        if (error_.empty())
            error_ = accel_.error();
        return -1;
    }
    if (!write)
        *value = data;
    return 0;
}

int ControlCpu::wait_irq()
{
    qk_.sync();
    while (!accel_.irq() && !accel_.stopped())
        wait(accel_.irq_event());
    qk_.reset();
    return accel_.stopped() ? -1 : 0;
}

double cpu_kernel_instructions(uint32_t kernel, uint64_t items, uint64_t inner)
{
    const double *c = rt_cpu_costs[kernel];
    const double n = (double)items;
    return c[0] + c[1] * n + c[2] * (double)inner + (items > 1 ? c[3] * n * std::log2(n) : 0.0);
}

void ControlCpu::cpu_kernel(uint32_t kernel, uint32_t items, uint32_t inner)
{
    if (kernel >= RT_CPU_KERNELS) {
        if (error_.empty())
            error_ = "firmware: rt_hal_cpu_kernel: no kernel " + std::to_string(kernel);
        return;
    }
    CpuKernelStats &k = kernels_[kernel];
    k.calls++;
    k.items += items;
    k.inner += inner;
    const double instructions = cpu_kernel_instructions(kernel, items, inner);
    k.instructions += (uint64_t)std::max(0.0, std::round(instructions));
    // The kernel's cycles as a whole, rounded once: the time advanced sums
    // to the cycles reported.
    const uint64_t cycles = (uint64_t)std::llround((double)k.instructions * cfg_.cpu_cpi);
    if (cycles > k.cycles) {
        qk_.inc(cpu_period_ * (double)(cycles - k.cycles));
        k.cycles = cycles;
        if (qk_.need_sync())
            qk_.sync();
    }
}

uint8_t *ControlCpu::mem() { return dmi_ptr_; }
uint32_t ControlCpu::mem_size() { return dmi_size_; }

// ---- platform ----

namespace {
AccelEngine &make_engine(const PlatformConfig &cfg, DeviceMemory &memory)
{
    if (cfg.engine == "golden")
        return *new GoldenAccelerator("accel", cfg, memory);
    return *new Accelerator("accel", cfg, memory);
}
}  // namespace

Platform::Platform(sc_core::sc_module_name name, const PlatformConfig &cfg,
                   std::function<int()> firmware)
    : sc_module(name), memory("memory", cfg.device_memory_bytes),
      accel(make_engine(cfg, memory)), cpu("cpu", cfg, accel, std::move(firmware))
{
    tlm_utils::tlm_quantumkeeper::set_global_quantum(
        sc_time((double)cfg.quantum_cycles * 1000.0 / cfg.clock_mhz, SC_NS));
    cpu.csr_socket.bind(accel.csr_target());
    cpu.mem_socket.bind(memory.socket);
}

Platform::~Platform() { delete &accel; }

std::string Platform::error() const
{
    if (!accel.error().empty())
        return accel.error();
    return cpu.error();
}

}  // namespace rtsim

// ---- the HAL, for the firmware ----

extern "C" {

int rt_hal_csr_read(uint32_t offset, uint32_t *value)
{
    return rtsim::g_cpu->csr_access(false, offset, value);
}

int rt_hal_csr_write(uint32_t offset, uint32_t value)
{
    return rtsim::g_cpu->csr_access(true, offset, &value);
}

int rt_hal_wait_irq(void) { return rtsim::g_cpu->wait_irq(); }

uint8_t *rt_hal_mem(void) { return rtsim::g_cpu->mem(); }

uint32_t rt_hal_mem_size(void) { return rtsim::g_cpu->mem_size(); }

int rt_hal_pass_done(uint32_t passes) { return rtsim::g_cpu->pass_done(passes); }

uint32_t rt_hal_ray_cycles(uint32_t ray) { return rtsim::g_cpu->ray_cycles(ray); }

uint32_t rt_hal_dump_kinds(void) { return rtsim::g_cpu->dump_kinds; }

void rt_hal_ray_done(const rt_hal_ray_info *ray) { rtsim::g_cpu->ray_done(*ray); }

void rt_hal_cpu_kernel(uint32_t kernel, uint32_t items, uint32_t inner)
{
    rtsim::g_cpu->cpu_kernel(kernel, items, inner);
}
}
