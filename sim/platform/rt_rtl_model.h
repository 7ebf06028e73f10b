// rt_rtl_model.h - one Verilated rt_accel, whatever its build parameters.
//
// Verilator turns each set of rt_accel's parameters (NumSlots, StackDepth,
// PacketSlots, BoxLanes, TriLanes, BoxUnits, TriUnits, SlotStats) into a
// different C++ class
// under the same name, so the platform (rt_platform.cpp) never includes
// Vrt_accel.h: it drives the model through this interface, which
// rt_rtl_model.cpp implements against one Verilated build. rtsim links the
// build of `make` (the default parameters) and loads any other from a
// shared library built on demand (rt_rtl_cache.h). The ports are pointers
// into the model's own port variables, so a cycle costs no call beyond the
// model's two evaluations.
#ifndef RT_RTL_MODEL_H
#define RT_RTL_MODEL_H

#include <cstdint>
#include <string>

namespace rtsim {

// rt_accel's build-time parameters (rtl_model/rtl/rt_accel.sv).
struct RtlBuildParams {
    uint32_t slots = 16;         // NumSlots
    uint32_t stack_depth = 8;    // StackDepth: on-chip stack entries per slot
    uint32_t packet_slots = 2;   // PacketSlots
    uint32_t box_lanes = 1;      // BoxLanes
    uint32_t tri_lanes = 1;      // TriLanes
    uint32_t box_units = 1;      // BoxUnits: the slot array's box units
    uint32_t tri_units = 1;      // TriUnits: the slot array's triangle units
    uint32_t slot_stats = 0;     // SlotStats: the slot-cycle counters built

    bool operator==(const RtlBuildParams &o) const
    {
        return slots == o.slots && stack_depth == o.stack_depth && packet_slots == o.packet_slots &&
               box_lanes == o.box_lanes && tri_lanes == o.tri_lanes && box_units == o.box_units &&
               tri_units == o.tri_units && slot_stats == o.slot_stats;
    }
    bool operator!=(const RtlBuildParams &o) const { return !(*this == o); }
    // "NumSlots=16 StackDepth=8 ...": the parameters as Verilator's -G
    // options name them (without the -G).
    std::string verilator_names() const;
};

// The ports of rt_accel (all of them; their widths do not depend on the
// parameters). 1-bit and 8-bit ports are bytes, wider ones 32-bit words,
// the 256- and 1024-bit buses arrays of 8 and 32 words (word 0 lowest).
struct RtlPorts {
    uint8_t *clk_i, *rst_ni;
    uint8_t *csr_valid_i, *csr_we_i;
    uint16_t *csr_addr_i;
    uint32_t *csr_wdata_i;
    const uint32_t *csr_rdata_o;
    const uint8_t *csr_err_o, *irq_o, *busy_o;
    const uint8_t *mem_req_valid_o;
    uint8_t *mem_req_ready_i;
    const uint32_t *mem_req_addr_o;
    const uint8_t *mem_req_size_o, *mem_req_tag_o, *mem_req_we_o;
    const uint32_t *mem_req_wdata_o;   // 8 words
    uint8_t *mem_rsp_valid_i;
    const uint8_t *mem_rsp_ready_o;
    uint8_t *mem_rsp_tag_i, *mem_rsp_err_i;
    uint32_t *mem_rsp_data_i;          // 32 words
};

class RtlModel {
  public:
    RtlPorts ports{};
    virtual ~RtlModel() = default;   // runs the model's final()
    virtual void eval() = 0;
    // An FST waveform of every signal: false (and `error` set) when the
    // file cannot be written.
    virtual bool open_trace(const std::string &path, std::string &error) = 0;
    virtual void dump_trace(uint64_t time) = 0;   // after open_trace
};

// The entry points of a model library (and of the model linked into
// rtsim): its interface version (the layout above; a library of another
// version is rebuilt), the parameters it was built with, and a new model.
constexpr uint32_t kRtlModelAbi = 2;   // 2: RtlBuildParams has the units
using RtlModelFactory = RtlModel *(*)();

}  // namespace rtsim

extern "C" {
uint32_t rt_rtl_model_abi(void);
void rt_rtl_model_params(rtsim::RtlBuildParams *p);
rtsim::RtlModel *rt_rtl_model_create(void);
}

#endif
