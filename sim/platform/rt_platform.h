// rt_platform.h - the SystemC / TLM-2.0 platform around the accelerator.
//
//   ControlCpu --csr_socket--> Accelerator (CSR target; Verilated rt_accel)
//   ControlCpu --mem_socket--> DeviceMemory (DMI: the firmware's pointer)
//   Accelerator --(direct calls)--> MemModel (cache + DRAM timing), DeviceMemory bytes
//
// The accelerator is a Verilated --cc model ticked in an SC_THREAD that
// keeps local time in a tlm_quantumkeeper: no SystemC event per cycle. The
// memory hierarchy's timing model is called directly from that loop for each
// request of the memory port, and the response is delivered at the cycle it
// returns. The control CPU runs the firmware (host-compiled C) in an
// SC_THREAD; the firmware reaches the CSRs only through the HAL
// (firmware/hal/rt_hal.h), which becomes b_transport calls with delay
// annotation, and device memory through a DMI pointer.
#ifndef RT_PLATFORM_H
#define RT_PLATFORM_H

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include <cstdint>
#include <cstdlib>
#include <functional>
#include <map>
#include <new>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include <sys/mman.h>   // the device memory's pages

#include "rt_hal.h"
#include "rt_mem_model.h"
#include "rt_rtl_model.h"

namespace rtsim {

struct PlatformConfig {
    std::string engine = "rtl";                 // "rtl" (Verilated) or "golden" (C model)
    uint32_t device_memory_bytes = 64u << 20;   // bytes
    double clock_mhz = 1000.0;                  // accelerator clock (MHz)
    uint64_t quantum_cycles = 1000;             // quantum keeper's quantum (cycles)
    double csr_latency_ns = 10.0;               // one CSR access on the bus (ns)
    double cpu_clock_mhz = 1000.0;              // control CPU clock (MHz)
    double cpu_cpi = 1.5;                       // control CPU cycles per instruction
    uint64_t max_cycles = 0;                    // watchdog per launch (cycles), 0 = none
    bool check = false;                         // rtl: compare every hit record with the C model
    std::string trace_path;                     // rtl: FST waveform file, "" = none
    uint64_t trace_begin = 0, trace_end = 0;    // trace cycles [begin, end); end 0 = no end
    MemConfig mem;                              // cache and DRAM timing
    // rtl: the Verilated build to run (rt_rtl_cache.h); nullptr = the one
    // linked into the binary
    RtlModelFactory rtl_model = nullptr;
    // The accelerator's build parameters as the golden engine models them.
    uint32_t slots = 16;                        // ray slots (stencil schedule)
    uint32_t box_lanes = 1, tri_lanes = 1;      // rays per box / triangle unit issue
    uint32_t box_units = 1, tri_units = 1;      // the slot array's box / triangle units (UNITS)
    uint64_t sample_cycles = 0;                 // rtl: timeline sample period (cycles), 0 = none
};

// One point of the accelerator's timeline (report.sample_cycles): running
// totals at the end of cycle `cycle`. The unit busy cycles are the BOX_BUSY
// and TRI_BUSY registers summed over the launches.
struct TimelineSample {
    uint64_t cycle = 0;
    uint64_t dram_bytes = 0, line_accesses = 0, cache_hits = 0;
    uint64_t box_busy = 0, tri_busy = 0;
};

// Storage that comes zero-filled as fresh anonymous pages from the OS (zero
// until first touched) instead of writing every byte; constructing an
// element without a value leaves it as it is. Device memory is hundreds of
// MiB of which a run touches a few. Transparent huge pages are asked for
// (MADV_HUGEPAGE, where Linux has them): one page fault per 2 MiB touched
// instead of one per 4 KiB, which matters inside the simulated run, where
// the firmware first touches its buffers.
template <class T>
struct ZeroedAllocator {
    using value_type = T;
    ZeroedAllocator() = default;
    template <class U>
    ZeroedAllocator(const ZeroedAllocator<U> &) {}
    T *allocate(std::size_t n)
    {
        void *p = mmap(nullptr, n * sizeof(T), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED)
            throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
        madvise(p, n * sizeof(T), MADV_HUGEPAGE);   // a hint: no error if refused
#endif
        return static_cast<T *>(p);
    }
    void deallocate(T *p, std::size_t n) { munmap(p, n * sizeof(T)); }
    template <class U>
    void construct(U *p) { ::new (static_cast<void *>(p)) U; }
    template <class U, class... Args>
    void construct(U *p, Args &&...args) { ::new (static_cast<void *>(p)) U(std::forward<Args>(args)...); }
};
template <class T, class U>
bool operator==(const ZeroedAllocator<T> &, const ZeroedAllocator<U> &) { return true; }
template <class T, class U>
bool operator!=(const ZeroedAllocator<T> &, const ZeroedAllocator<U> &) { return false; }

using DeviceBytes = std::vector<uint8_t, ZeroedAllocator<uint8_t>>;

// Device memory: a TLM target with DMI; an access outside it is answered
// with TLM_ADDRESS_ERROR_RESPONSE.
class DeviceMemory : public sc_core::sc_module {
  public:
    tlm_utils::simple_target_socket<DeviceMemory> socket;
    DeviceBytes bytes;   // zero at the start

    DeviceMemory(sc_core::sc_module_name name, uint32_t size);

  private:
    void b_transport(tlm::tlm_generic_payload &gp, sc_core::sc_time &delay);
    bool get_direct_mem_ptr(tlm::tlm_generic_payload &gp, tlm::tlm_dmi &dmi);
};

// What the control CPU sees of an accelerator engine, whichever it is.
class AccelEngine {
  public:
    virtual ~AccelEngine() = default;
    virtual tlm::tlm_target_socket<> &csr_target() = 0;
    virtual sc_core::sc_event &irq_event() = 0;   // notified when the interrupt rises
    virtual bool irq() const = 0;
    virtual uint64_t cycles() const = 0;          // simulated cycles (0 for an untimed engine)
    virtual const MemStats *mem_stats() const = 0; // nullptr for an untimed engine
    // Every sample_cycles cycles, and a last point at the current cycle;
    // empty for an untimed engine or without sampling.
    virtual std::vector<TimelineSample> timeline() const { return {}; }
    // rt_hal_ray_cycles: ray `ray`'s cycles from its record's fetch request
    // to its hit record's write request in the last launch (0 untimed).
    virtual uint32_t ray_cycles(uint32_t) const { return 0; }
    // The UNITS register as the engine answers it: the slot array's box
    // units [7:0] and triangle units [15:8] (RT_UNITS_*_SHIFT). Read
    // between launches.
    virtual uint32_t units() = 0;
    // Set when the run must stop (watchdog) or a CSR access failed.
    virtual const std::string &error() const = 0;
    virtual bool stopped() const = 0;
};

// The Verilated accelerator with its CSR target socket.
class Accelerator : public sc_core::sc_module, public AccelEngine {
  public:
    tlm_utils::simple_target_socket<Accelerator> csr_socket;

    Accelerator(sc_core::sc_module_name name, const PlatformConfig &cfg, DeviceMemory &mem);
    ~Accelerator() override;

    tlm::tlm_target_socket<> &csr_target() override { return csr_socket; }
    sc_core::sc_event &irq_event() override { return irq_event_; }
    bool irq() const override;
    uint64_t cycles() const override { return cycle_; }
    const MemStats *mem_stats() const override { return &model_mem_.stats(); }
    const std::string &error() const override { return error_; }
    bool stopped() const override { return stopped_; }
    uint64_t checked() const { return checked_; }   // hit records compared (--check)
    uint32_t units() override;
    std::vector<TimelineSample> timeline() const override;
    uint32_t ray_cycles(uint32_t ray) const override
    {
        return ray < ray_cycles_.size() ? ray_cycles_[ray] : 0;
    }

  private:
    struct Pending {
        uint64_t ready, seq;
        uint32_t tag, addr, size;
        bool we;
        uint8_t wdata[32];
        bool operator>(const Pending &o) const
        {
            return ready != o.ready ? ready > o.ready : seq > o.seq;
        }
    };

    const PlatformConfig cfg_;
    DeviceMemory &mem_;
    MemModel model_mem_;
    sc_core::sc_event irq_event_;
    RtlModel *model_;
    RtlPorts m_;   // model_'s ports
    bool tracing_ = false;
    tlm_utils::tlm_quantumkeeper qk_;
    sc_core::sc_time period_;
    sc_core::sc_event kick_;
    std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> pending_;
    uint64_t cycle_ = 0, seq_ = 0, launch_start_ = 0, checked_ = 0;
    uint64_t trace_t0_ = 0;             // trace time of cycle 0: after the reset's cycles
    uint32_t shadow_[0x100 / 4] = {};   // CSR values written, for --check
    // --check under packets: the C model's records of the packets whose
    // records are being written, by their first ray
    struct CheckPacket {
        uint32_t rec[16][8];
        uint32_t left;   // records not yet compared
    };
    std::map<uint32_t, CheckPacket> check_packets_;
    bool irq_prev_ = false, stopped_ = false;
    std::string error_;
    // The timeline: samples so far, and the unit busy cycles of the launches
    // before the current one and of the current one when last read.
    std::vector<TimelineSample> timeline_;
    uint64_t box_busy_done_ = 0, tri_busy_done_ = 0;
    uint32_t box_busy_seen_ = 0, tri_busy_seen_ = 0;
    bool busy_prev_ = false;
    // Per ray of the current launch: its record's fetch request (cycles
    // after the start), then the cycles until its hit record's write request.
    std::vector<uint32_t> ray_fetch_, ray_cycles_;

    void b_transport(tlm::tlm_generic_payload &gp, sc_core::sc_time &delay);
    void run();
    void tick();
    void dump(uint64_t t);
    void check_hit(const Pending &p);
    uint32_t peek_csr(uint32_t offset);   // a CSR read between clock edges
    void read_busy();                     // BOX_BUSY / TRI_BUSY into the running totals
    TimelineSample sample_now() const;
    void stop(const std::string &why);
};

// --check: "" when the hit record of ray `ray` the RTL wrote (got) is the C
// model's (want), else one line with both. Records of a ray that ended with
// an error status are compared without their counters.
std::string compare_hit_record(uint32_t ray, const uint32_t got[8], const uint32_t want[8]);

// The control CPU's work by kernel (rt_hal_cpu_kernel): calls, items and
// the modelled instructions and cycles (docs/timing.md, "The control CPU").
struct CpuKernelStats {
    uint64_t calls = 0, items = 0, inner = 0, instructions = 0, cycles = 0;
};

// The instructions the firmware built for rv32imf executes in one call of
// `kernel` on `items` items with `inner` inner items, from the calibrated
// table (rt_cpu_costs.h).
double cpu_kernel_instructions(uint32_t kernel, uint64_t items, uint64_t inner);

// The control CPU: runs `firmware` in an SC_THREAD, then stops the
// simulation. Its HAL calls (rt_hal.h) come here.
class ControlCpu : public sc_core::sc_module {
  public:
    tlm_utils::simple_initiator_socket<ControlCpu> csr_socket;
    tlm_utils::simple_initiator_socket<ControlCpu> mem_socket;

    ControlCpu(sc_core::sc_module_name name, const PlatformConfig &cfg, AccelEngine &accel,
               std::function<int()> firmware);

    int exit_code() const { return exit_code_; }
    bool finished() const { return finished_; }
    const std::string &error() const { return error_; }

    int csr_access(bool write, uint32_t offset, uint32_t *value);
    int wait_irq();
    // The host's mailbox (rt_hal_pass_done): called with the passes done;
    // non-zero asks the firmware to stop. Unset: always 0.
    std::function<int(uint32_t)> on_pass;
    int pass_done(uint32_t passes) { return on_pass ? on_pass(passes) : 0; }
    uint8_t *mem();
    uint32_t mem_size();
    uint32_t ray_cycles(uint32_t ray) const { return accel_.ray_cycles(ray); }
    // The host's ray dump (rt_hal_dump_kinds, rt_hal_ray_done): the ray
    // kinds wanted (bit k = kind k; 0 = none) and what takes each ray with
    // its cycles from issue to result (ray_cycles). Unset: nothing.
    uint32_t dump_kinds = 0;
    std::function<void(const rt_hal_ray_info &, uint32_t)> on_ray;
    void ray_done(const rt_hal_ray_info &r)
    {
        if (on_ray)
            on_ray(r, accel_.ray_cycles(r.ray));
    }
    // rt_hal_cpu_kernel: the kernel's modelled cycles pass on the CPU's clock.
    void cpu_kernel(uint32_t kernel, uint32_t items, uint32_t inner);
    const std::vector<CpuKernelStats> &kernel_stats() const { return kernels_; }

  private:
    const PlatformConfig cfg_;
    AccelEngine &accel_;
    std::function<int()> firmware_;
    tlm_utils::tlm_quantumkeeper qk_;
    uint8_t *dmi_ptr_ = nullptr;
    uint32_t dmi_size_ = 0;
    int exit_code_ = -1;
    bool finished_ = false;
    std::string error_;
    std::vector<CpuKernelStats> kernels_;
    sc_core::sc_time cpu_period_;

    void run();
};

// The whole platform. Construct it in sc_main, fill device memory, then
// sc_start(); afterwards read the results and counters.
class Platform : public sc_core::sc_module {
  public:
    DeviceMemory memory;
    AccelEngine &accel;   // the engine cfg.engine names
    ControlCpu cpu;

    Platform(sc_core::sc_module_name name, const PlatformConfig &cfg,
             std::function<int()> firmware);
    ~Platform() override;
    // "" when the run ended normally, else the first error (CPU or accelerator).
    std::string error() const;
};

}  // namespace rtsim

#endif
