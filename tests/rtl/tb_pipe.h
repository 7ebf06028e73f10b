// tb_pipe.h - drive a fixed-latency pipelined unit with one case per cycle and
// check every result against the C model, in order, with its latency.
#ifndef TB_PIPE_H
#define TB_PIPE_H

#include <cstdint>
#include <cstdlib>
#include <deque>
#include <string>

#include "rt_testgen.h"

template <class Model>
void tb_tick(Model &m)
{
    m.clk_i = 0;
    m.eval();
    m.clk_i = 1;
    m.eval();
}

template <class Model>
void tb_reset(Model &m)
{
    m.valid_i = 0;
    m.rst_ni = 0;
    tb_tick(m);
    tb_tick(m);
    m.rst_ni = 1;
    tb_tick(m);
}

// Case: a copyable struct holding inputs and the model's expected outputs.
// next(i, c) fills case i (returns false when there are no more),
// drive(m, c) sets the unit's inputs, check(m, c, s) compares the outputs.
// latency is the documented one (docs/datapath.md, rt_pkg.sv): a unit whose
// results arrive at any other cycle fails.
template <class Model, class Case, class Next, class Drive, class Check>
void tb_run_pipe(rt_suite *s, Model &m, unsigned latency, Next next, Drive drive, Check check)
{
    struct Pending {
        Case c;
        uint64_t cycle;
    };
    std::deque<Pending> pending;
    tb_reset(m);
    uint64_t cycle = 0, i = 0;
    Case c{};
    bool more = next(i, c);
    unsigned idle = 0;
    while (more || !pending.empty()) {
        // Leave a bubble every 97 cycles so gaps in valid_i are exercised too.
        bool issue = more && (cycle % 97 != 96);
        m.valid_i = issue;
        if (issue) {
            drive(m, c);
            pending.push_back({c, cycle});
            more = next(++i, c);
        }
        tb_tick(m);
        cycle++;
        if (m.valid_o) {
            if (!rt_check(s, !pending.empty(), "valid_o with no operation in flight (cycle %llu)",
                          (unsigned long long)cycle))
                std::exit(1);
            Pending p = pending.front();
            pending.pop_front();
            rt_check(s, cycle - p.cycle == latency, "latency %llu cycles, documented %u",
                     (unsigned long long)(cycle - p.cycle), latency);
            check(m, p.c, s);
            idle = 0;
        } else if (!pending.empty() && ++idle > latency + 1) {
            rt_check(s, 0, "no valid_o within %u cycles of an issue", latency);
            std::exit(1);
        }
    }
}

inline uint64_t tb_arg_count(int argc, char **argv, uint64_t dflt)
{
    return argc > 1 ? std::strtoull(argv[1], nullptr, 0) : dflt;
}

#endif
