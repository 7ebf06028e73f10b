// rt_rtl_model.cpp - RtlModel for the Verilated rt_accel this file is
// compiled against (its Vrt_accel.h). Compiled into rtsim with the default
// build (`make`), and into each shared library rt_rtl_cache builds.
#include "rt_rtl_model.h"

#include <string>

#include "Vrt_accel.h"
#include "verilated.h"
#include "verilated_fst_c.h"

// The parameters this build was made with, by rt_accel's names (-D by
// whoever compiles it: -DRT_RTL_NumSlots=16 ..., RtlBuildParams's
// verilator_names() with the prefix).
#if !defined(RT_RTL_NumSlots) || !defined(RT_RTL_StackDepth) || !defined(RT_RTL_PacketSlots) || \
    !defined(RT_RTL_BoxLanes) || !defined(RT_RTL_TriLanes) || !defined(RT_RTL_BoxUnits) || \
    !defined(RT_RTL_TriUnits) || !defined(RT_RTL_SlotStats)
#error "define RT_RTL_NumSlots, RT_RTL_StackDepth, RT_RTL_PacketSlots, RT_RTL_BoxLanes, RT_RTL_TriLanes, RT_RTL_BoxUnits, RT_RTL_TriUnits, RT_RTL_SlotStats"
#endif

namespace {

class VerilatedAccel final : public rtsim::RtlModel {
  public:
    VerilatedAccel()
    {
        Vrt_accel &m = m_;
        ports.clk_i = &m.clk_i;
        ports.rst_ni = &m.rst_ni;
        ports.csr_valid_i = &m.csr_valid_i;
        ports.csr_we_i = &m.csr_we_i;
        ports.csr_addr_i = &m.csr_addr_i;
        ports.csr_wdata_i = &m.csr_wdata_i;
        ports.csr_rdata_o = &m.csr_rdata_o;
        ports.csr_err_o = &m.csr_err_o;
        ports.irq_o = &m.irq_o;
        ports.busy_o = &m.busy_o;
        ports.mem_req_valid_o = &m.mem_req_valid_o;
        ports.mem_req_ready_i = &m.mem_req_ready_i;
        ports.mem_req_addr_o = &m.mem_req_addr_o;
        ports.mem_req_size_o = &m.mem_req_size_o;
        ports.mem_req_tag_o = &m.mem_req_tag_o;
        ports.mem_req_we_o = &m.mem_req_we_o;
        ports.mem_req_wdata_o = m.mem_req_wdata_o.data();
        ports.mem_rsp_valid_i = &m.mem_rsp_valid_i;
        ports.mem_rsp_ready_o = &m.mem_rsp_ready_o;
        ports.mem_rsp_tag_i = &m.mem_rsp_tag_i;
        ports.mem_rsp_err_i = &m.mem_rsp_err_i;
        ports.mem_rsp_data_i = m.mem_rsp_data_i.data();
    }
    ~VerilatedAccel() override
    {
        if (trace_) {
            trace_->close();
            delete trace_;
        }
        m_.final();
    }
    void eval() override { m_.eval(); }
    bool open_trace(const std::string &path, std::string &error) override
    {
        Verilated::traceEverOn(true);
        trace_ = new VerilatedFstC;
        m_.trace(trace_, 99);
        trace_->open(path.c_str());
        if (trace_->isOpen())
            return true;
        error = "cannot write the trace " + path;
        delete trace_;
        trace_ = nullptr;
        return false;
    }
    void dump_trace(uint64_t time) override
    {
        if (trace_)
            trace_->dump(time);
    }

  private:
    Vrt_accel m_;
    VerilatedFstC *trace_ = nullptr;
};

}  // namespace

extern "C" {

__attribute__((visibility("default"))) uint32_t rt_rtl_model_abi(void) { return rtsim::kRtlModelAbi; }

__attribute__((visibility("default"))) void rt_rtl_model_params(rtsim::RtlBuildParams *p)
{
    p->slots = RT_RTL_NumSlots;
    p->stack_depth = RT_RTL_StackDepth;
    p->packet_slots = RT_RTL_PacketSlots;
    p->box_lanes = RT_RTL_BoxLanes;
    p->tri_lanes = RT_RTL_TriLanes;
    p->box_units = RT_RTL_BoxUnits;
    p->tri_units = RT_RTL_TriUnits;
    p->slot_stats = RT_RTL_SlotStats;
}

__attribute__((visibility("default"))) rtsim::RtlModel *rt_rtl_model_create(void)
{
    return new VerilatedAccel;
}
}
