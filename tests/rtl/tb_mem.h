// tb_mem.h - the behavioural device memory behind a Verilated memory port
// (rt_trav_core, rt_accel): it refuses requests at random, answers each after
// 1 to 40 cycles, in random order among those due, and flags accesses outside
// its bytes with the error bit.
//
// Per cycle: drive(m) before the model's clk=0 eval (it offers a response),
// then accept(m) after that eval (it takes the request handshake and retires
// the offered response if the port took it), then the rising edge.
#ifndef TB_MEM_H
#define TB_MEM_H

#include <cstdint>
#include <vector>

#include "rt_testgen.h"
#include "verilated.h"

// Byte b of a request's write data, for both port widths.
inline uint8_t tb_wbyte(uint64_t d, unsigned b) { return (uint8_t)(d >> (8 * b)); }
template <std::size_t N>
uint8_t tb_wbyte(const VlWide<N> &d, unsigned b)
{
    return (uint8_t)(d[b / 4] >> (8 * (b % 4)));
}

struct TbMemRequest {
    uint64_t ready;
    uint32_t tag, addr, size;
    bool we;
    std::vector<uint8_t> wdata;
};

class TbMemory {
  public:
    explicit TbMemory(uint64_t seed) { rt_rng_seed(&rng_, seed); }

    std::vector<uint8_t> bytes;
    uint64_t cycle = 0;
    unsigned refuse_one_in = 6;   // mem_req_ready_i low one cycle in this many
    // A planted fault (suite rtl-assertions): the next read response taken
    // is offered again a few cycles later, a duplicated response.
    bool duplicate_next_read = false;

    template <class M> void drive(M &m)
    {
        m.mem_req_ready_i = refuse_one_in == 0 || rt_rng_below(&rng_, refuse_one_in) != 0;
        offered_ = pick();
        m.mem_rsp_valid_i = offered_ >= 0;
        for (unsigned w = 0; w < 32; w++)
            m.mem_rsp_data_i[w] = 0;
        m.mem_rsp_err_i = 0;
        if (offered_ < 0)
            return;
        const TbMemRequest &p = pending_[(size_t)offered_];
        m.mem_rsp_tag_i = p.tag;
        bool ok = (uint64_t)p.addr + p.size <= bytes.size() && p.size <= 128;
        m.mem_rsp_err_i = !ok;
        if (!ok || p.we)
            return;
        for (uint32_t b = 0; b < p.size; b++)
            m.mem_rsp_data_i[b / 4] |= (uint32_t)bytes[p.addr + b] << (8 * (b % 4));
    }

    template <class M> void accept(M &m)
    {
        if (m.mem_req_valid_o && m.mem_req_ready_i) {
            TbMemRequest p;
            p.ready = cycle + 1 + rt_rng_below(&rng_, 40);
            p.tag = m.mem_req_tag_o;
            p.addr = m.mem_req_addr_o;
            p.size = m.mem_req_size_o;
            p.we = m.mem_req_we_o;
            if (p.we)
                for (uint32_t b = 0; b < p.size && b < 32; b++)
                    p.wdata.push_back(tb_wbyte(m.mem_req_wdata_o, b));
            pending_.push_back(p);
        }
        if (offered_ >= 0 && m.mem_rsp_ready_o) {
            TbMemRequest &p = pending_[(size_t)offered_];
            // a write lands when it is acknowledged
            if (p.we && (uint64_t)p.addr + p.size <= bytes.size())
                for (size_t b = 0; b < p.wdata.size(); b++)
                    bytes[p.addr + b] = p.wdata[b];
            if (duplicate_next_read && !p.we) {
                duplicate_next_read = false;
                p.ready = cycle + 3;
            } else {
                pending_[(size_t)offered_] = pending_.back();
                pending_.pop_back();
            }
        }
        offered_ = -1;
        cycle++;
    }

    bool idle() const { return pending_.empty(); }

  private:
    rt_rng rng_;
    std::vector<TbMemRequest> pending_;
    int offered_ = -1;

    // a random one among the requests whose latency has passed
    int pick()
    {
        int n = 0, sel = -1;
        for (size_t i = 0; i < pending_.size(); i++)
            if (pending_[i].ready <= cycle && rt_rng_below(&rng_, (uint32_t)++n) == 0)
                sel = (int)i;
        return sel;
    }
};

#endif
