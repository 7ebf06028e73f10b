// rt_golden.h - the golden engine: the accelerator's CSR interface in front
// of the bit-exact C model (rt_traverse), untimed. The firmware cannot tell
// it from the Verilated engine: same registers, same hit records, same
// counters, same errors, same interrupt. A launch runs to completion inside
// the CSR write that starts it; CYCLES reads 0. It also runs the execution
// schemes (MODE exec: packets of W rays, the stencil schedule of the slot
// array, rt_exec.h) with the lanes and slots of PlatformConfig.
#ifndef RT_GOLDEN_H
#define RT_GOLDEN_H

#include <vector>

#include "rt_exec.h"
#include "rt_platform.h"
#include "rt_regs.h"
#include "rt_trav.h"

namespace rtsim {

// What the C model does with one ray of a launch, given the launch
// registers (indexed by byte offset / 4): shared by the golden engine and by
// --check on the Verilated one.
rt_trav_cfg launch_cfg(const uint32_t *regs);
bool onchip_exceeds_core(const rt_trav_cfg &cfg);
rt_trav_status golden_ray(const rt_mem &mem, const rt_trav_cfg &cfg, bool onchip_too_deep,
                          uint32_t ray_addr, rt_hit *h, rt_trav_counters *c);
// A ray record's set-up, 0 when it lies outside device memory.
bool golden_ray_prep(const rt_mem &mem, uint32_t ray_addr, rt_ray_prep *prep);
// The packet of the rays i0 .. i0 + g - 1 (g <= W) of a launch at ray_base,
// as the accelerator forms it: the rays whose records can be read, in
// order (id[0 .. *k)), traced by rt_traverse_packet(); hit, ctr and st are
// theirs. The others are returned in missing[0 .. *nmissing), the rays a
// launch reports as unreadable. Adds to ec.
void golden_packet(const rt_mem &mem, const rt_trav_cfg &cfg, uint32_t w, uint32_t box_lanes,
                   uint32_t tri_lanes, uint32_t ray_base, uint32_t i0, uint32_t g, uint32_t *id,
                   uint32_t *k, uint32_t *missing, uint32_t *nmissing, rt_hit *hit,
                   rt_trav_counters *ctr, rt_trav_status *st, rt_exec_counters *ec);
// The hit record (registers.md) of a result.
void golden_hit_record(const rt_hit &h, const rt_trav_counters &c, rt_trav_status st,
                       uint32_t rec[8]);

class GoldenAccelerator : public sc_core::sc_module, public AccelEngine {
  public:
    tlm_utils::simple_target_socket<GoldenAccelerator> csr_socket;

    GoldenAccelerator(sc_core::sc_module_name name, const PlatformConfig &cfg, DeviceMemory &mem);

    tlm::tlm_target_socket<> &csr_target() override { return csr_socket; }
    sc_core::sc_event &irq_event() override { return irq_event_; }
    bool irq() const override { return irq_; }
    uint64_t cycles() const override { return 0; }
    const MemStats *mem_stats() const override { return nullptr; }
    const std::string &error() const override { return error_; }
    bool stopped() const override { return false; }
    uint32_t units() override   // the configured counts
    {
        return cfg_.box_units << RT_UNITS_BOX_SHIFT | cfg_.tri_units << RT_UNITS_TRI_SHIFT;
    }

  private:
    const PlatformConfig cfg_;
    DeviceMemory &mem_;
    sc_core::sc_event irq_event_;
    std::string error_;
    bool irq_ = false, done_ = false, err_ = false, irq_en_ = false;
    uint32_t reg_[0x100 / 4] = {};   // the register file, by word offset
    uint32_t ctr_[RT_REG_CTR_COUNT] = {};
    uint32_t stencil_[RT_REG_STENCIL_COUNT] = {};   // passes, enabled, occupied per kind
    // launch scratch: the rays of a packet, the step traces of a stencil launch
    std::vector<uint8_t> steps_;
    std::vector<uint32_t> step_off_;

    void b_transport(tlm::tlm_generic_payload &gp, sc_core::sc_time &delay);
    // Whether offset is a register, and whether it is read-only.
    static bool known(uint32_t offset, bool *read_only);
    void launch();
    void clear_counters();
    // One ray's result: counters, error registers, hit record.
    void retire(uint32_t i, const rt_hit &h, const rt_trav_counters &c, rt_trav_status st,
                uint32_t hit_base, uint64_t &errors, uint64_t &reqs, uint64_t &wr);
    void mem_error(uint32_t addr, uint32_t unit);
};

}  // namespace rtsim

#endif
