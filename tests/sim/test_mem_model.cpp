// test_mem_model.cpp - unit test of the memory-hierarchy timing model
// (sim/mem/rt_mem_model.h): hand-computed timings and counters, config
// validation, a randomized comparison with a brute-force reference model, and
// a speed measurement. Plain C++, no framework.
//
//   g++ -std=c++17 -O2 -Wall -Wextra -Werror -Isim/mem sim/mem/rt_mem_model.cpp
//       tests/sim/test_mem_model.cpp -o /tmp/test_mem_model && /tmp/test_mem_model
//   /tmp/test_mem_model --no-speed   skips the speed measurement
#include "rt_mem_model.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <list>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using rtsim::MemConfig;
using rtsim::MemModel;
using rtsim::MemStats;
using rtsim::kMemKinds;
using rtsim::kMemLatencyBins;
using rtsim::mem_kind_name;
using rtsim::MemKind;
using rtsim::MemKindStats;

#include "sim_check.h"

// splitmix64: deterministic on every platform (unlike <random> distributions).
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed) {}
    uint64_t next()
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    uint32_t below(uint32_t n) { return uint32_t(next() % n); }
};

static uint64_t bank_sum(const MemStats &s)
{
    uint64_t t = 0;
    for (uint64_t b : s.bank_busy_cycles) t += b;
    return t;
}

// Relations every counter set must satisfy.
static void check_consistent(const MemStats &s, const MemConfig &c, int line)
{
    check_eq(s.reads + s.writes, s.accesses, "reads + writes vs accesses", line);
    check_eq(s.read_bytes + s.write_bytes, s.bytes_requested, "read + write bytes", line);
    check_eq(s.hits + s.misses, s.line_accesses, "hits + misses vs line_accesses", line);
    check_true(s.write_hits <= s.hits && s.write_misses <= s.misses, "write subsets", line);
    check_true(s.merged_misses <= s.misses - s.write_misses, "merged within read misses", line);
    check_eq(s.dram_writes, s.write_hits + s.write_misses, "one DRAM write per write piece", line);
    check_eq(s.dram_write_bytes, s.write_bytes, "DRAM write bytes vs written bytes", line);
    check_eq(s.dram_read_bytes + s.dram_write_bytes, s.dram_bytes, "dram_bytes", line);
    check_eq(bank_sum(s), s.dram_busy_cycles, "sum of bank busy vs dram busy", line);
    // by kind: each field sums to its total; the histogram counts every access
    MemKindStats sum;
    for (const MemKindStats &k : s.kind) {
        sum.requests += k.requests;
        sum.bytes += k.bytes;
        sum.line_accesses += k.line_accesses;
        sum.misses += k.misses;
        sum.latency_cycles += k.latency_cycles;
    }
    check_eq(sum.requests, s.accesses, "requests by kind vs accesses", line);
    check_eq(sum.bytes, s.bytes_requested, "bytes by kind vs bytes_requested", line);
    check_eq(sum.line_accesses, s.line_accesses, "line pieces by kind vs line_accesses", line);
    check_eq(sum.misses, s.misses, "misses by kind vs misses", line);
    check_eq(sum.latency_cycles, s.latency_cycles, "latency by kind vs latency_cycles", line);
    uint64_t hist = 0;
    for (uint64_t h : s.latency_hist) hist += h;
    check_eq(hist, s.accesses, "latency histogram vs accesses", line);
    check_eq(s.bank_busy_cycles.size(), c.dram.banks, "bank_busy_cycles size", line);
    if (c.cache.enabled) {
        check_eq(s.line_fills, s.misses - s.write_misses - s.merged_misses,
                 "fills = read misses - merged", line);
        check_eq(s.dram_reads, s.line_fills, "DRAM reads vs fills", line);
        check_eq(s.dram_read_bytes, s.line_fills * c.cache.line_bytes, "fill bytes", line);
        check_true(s.evictions <= s.line_fills, "evictions <= fills", line);
    } else {
        check_eq(s.hits, 0, "no hits without a cache", line);
        check_eq(s.line_fills, 0, "no fills without a cache", line);
        check_eq(s.dram_read_bytes, s.read_bytes, "DRAM read bytes vs read bytes", line);
    }
}

// ---------------------------------------------------------------------------
// Hand-computed cases. Default config: DRAM latency 100, 16 B/cycle (64-byte
// line = 4 cycles), 1 bank; 32 KiB, 64-byte lines, 4 ways = 128 sets (lines
// 8192 bytes apart share a set); hit latency 2.

static void test_cold_miss_hit_merge()
{
    MemModel m;
    CHECK_EQ(m.sets(), 128);
    CHECK_EQ(m.access(0, 0x1000, 64, false), 104);   // cold: 0 + 100 + 64/16
    CHECK_EQ(m.stats().misses, 1);
    CHECK_EQ(m.stats().line_fills, 1);
    CHECK_EQ(m.stats().dram_reads, 1);
    CHECK_EQ(m.stats().dram_read_bytes, 64);
    CHECK_EQ(m.stats().dram_busy_cycles, 4);
    CHECK(m.contains(0x1000) && m.contains(0x103F) && !m.contains(0x1040));
    CHECK_EQ(m.access(10, 0x1008, 8, false), 104);   // merged with the fill
    CHECK_EQ(m.access(103, 0x1000, 64, false), 105); // merged, but >= now + hit
    CHECK_EQ(m.stats().merged_misses, 2);
    CHECK_EQ(m.stats().misses, 3);
    CHECK_EQ(m.stats().line_fills, 1);
    CHECK_EQ(m.stats().dram_reads, 1);
    CHECK_EQ(m.access(104, 0x1000, 64, false), 106); // fill complete: hit
    CHECK_EQ(m.access(200, 0x1030, 16, false), 202);
    CHECK_EQ(m.stats().hits, 2);
    CHECK_EQ(m.stats().accesses, 5);
    CHECK_EQ(m.stats().line_accesses, 5);
    CHECK(m.stats().hit_rate() == 0.4);
    check_consistent(m.stats(), m.config(), __LINE__);

    // now is never allowed to go backwards: 50 is treated as 200.
    CHECK_EQ(m.access(50, 0x1000, 8, false), 202);
    // size 0 counts as one byte.
    CHECK_EQ(m.access(300, 0x1000, 0, false), 302);
    CHECK_EQ(m.stats().bytes_requested, 64 + 8 + 64 + 64 + 16 + 8 + 1);

    // reset_stats keeps the contents; reset empties them.
    m.reset_stats();
    CHECK_EQ(m.stats().accesses, 0);
    CHECK_EQ(m.stats().bank_busy_cycles.size(), 1);
    CHECK_EQ(m.access(400, 0x1000, 8, false), 402);
    CHECK_EQ(m.stats().hits, 1);
    m.reset();
    CHECK(!m.contains(0x1000));
    CHECK_EQ(m.bank_free(0), 0);
    CHECK_EQ(m.access(0, 0x1000, 8, false), 104);
}

static void test_line_spanning()
{
    MemModel m;
    // 48-byte triangle at 0x0FF0 covers lines 0x3F and 0x40: 104, then the
    // bank is busy, max(100, 104) + 4 = 108.
    CHECK_EQ(m.access(0, 0x0FF0, 48, false), 108);
    CHECK_EQ(m.stats().line_accesses, 2);
    CHECK_EQ(m.stats().line_fills, 2);
    CHECK_EQ(m.stats().accesses, 1);
    CHECK(m.contains(0x0FC0) && m.contains(0x1000));
    CHECK_EQ(m.access(200, 0x1000, 16, false), 202); // second line present
    // Aligned 128-byte BVH4 node: two lines.
    CHECK_EQ(m.access(300, 0x2000, 128, false), 408);
    // Misaligned 128 bytes: three lines, 404, 408, 412 from 300... now 500.
    CHECK_EQ(m.access(500, 0x3020, 128, false), 612);
    CHECK_EQ(m.stats().line_fills, 7);
    // A span where one line hits and one misses: ready when the miss is.
    CHECK_EQ(m.access(700, 0x2070, 32, false), 804); // 0x2040 hit, 0x2080 miss
    check_consistent(m.stats(), m.config(), __LINE__);

    // Two banks: lines 0x3F (bank 1) and 0x40 (bank 0) transfer in parallel.
    MemConfig c;
    c.dram.banks = 2;
    MemModel m2(c);
    CHECK_EQ(m2.access(0, 0x0FF0, 48, false), 104);
    CHECK_EQ(m2.stats().bank_busy_cycles[0], 4);
    CHECK_EQ(m2.stats().bank_busy_cycles[1], 4);

    // An access running past 4 GiB: lines beyond 2^32 are just more lines.
    MemModel m3;
    CHECK_EQ(m3.access(0, 0xFFFFFFF0u, 32, false), 108);
    CHECK_EQ(m3.stats().line_fills, 2);
}

static void test_lru()
{
    MemModel m;
    const uint32_t S = 8192; // same set 0
    for (uint32_t i = 0; i < 4; ++i) CHECK_EQ(m.access(1000 * i, i * S, 64, false), 1000 * i + 104);
    for (uint32_t i = 0; i < 4; ++i) CHECK(m.contains(i * S));
    CHECK_EQ(m.stats().evictions, 0);
    // Fifth line: evicts the least recently used, line 0.
    CHECK_EQ(m.access(4000, 4 * S, 64, false), 4104);
    CHECK(!m.contains(0));
    CHECK(m.contains(S) && m.contains(2 * S) && m.contains(3 * S) && m.contains(4 * S));
    CHECK_EQ(m.stats().evictions, 1);
    // Touch line 1: recency now 1, 4, 3, 2. Line 0 back evicts line 2.
    CHECK_EQ(m.access(5000, S, 64, false), 5002);
    CHECK_EQ(m.access(6000, 0, 64, false), 6104);
    CHECK(!m.contains(2 * S));
    CHECK(m.contains(0) && m.contains(S) && m.contains(3 * S) && m.contains(4 * S));
    // Touch 3: recency 3, 0, 1, 4. Line 2 back evicts line 4.
    CHECK_EQ(m.access(7000, 3 * S, 64, false), 7002);
    CHECK_EQ(m.access(8000, 2 * S, 64, false), 8104);
    CHECK(!m.contains(4 * S));
    CHECK(m.contains(0) && m.contains(S) && m.contains(2 * S) && m.contains(3 * S));
    // Other sets are untouched by all this.
    CHECK(!m.contains(64));
    CHECK_EQ(m.stats().evictions, 3);
    CHECK_EQ(m.stats().hits, 2);
    check_consistent(m.stats(), m.config(), __LINE__);

    // Direct-mapped: an in-flight fill evicted by a conflicting miss is not
    // merged with later: it is fetched again.
    MemConfig c;
    c.cache.ways = 1;
    MemModel d(c);
    CHECK_EQ(d.sets(), 512);
    const uint32_t D = 512 * 64;
    CHECK_EQ(d.access(0, 0, 8, false), 104);
    CHECK_EQ(d.access(1, D, 8, false), 108);
    CHECK_EQ(d.access(2, 0, 8, false), 112);
    CHECK_EQ(d.stats().merged_misses, 0);
    CHECK_EQ(d.stats().line_fills, 3);
}

static void test_write_through_no_allocate()
{
    MemModel m;
    // Write miss: straight to DRAM, 8 bytes = 1 cycle; no fill.
    CHECK_EQ(m.access(0, 0x100, 8, true), 101);
    CHECK(!m.contains(0x100));
    CHECK_EQ(m.stats().line_fills, 0);
    CHECK_EQ(m.stats().dram_writes, 1);
    CHECK_EQ(m.stats().dram_write_bytes, 8);
    CHECK_EQ(m.stats().dram_reads, 0);
    CHECK_EQ(m.stats().write_misses, 1);
    CHECK_EQ(m.stats().misses, 1);
    CHECK_EQ(m.bank_free(0), 101);
    // The read afterwards misses.
    CHECK_EQ(m.access(200, 0x100, 8, false), 304);
    CHECK_EQ(m.stats().line_fills, 1);
    // Write to a present line: counted as a write hit, still goes to DRAM.
    CHECK_EQ(m.access(400, 0x108, 8, true), 501);
    CHECK_EQ(m.stats().write_hits, 1);
    CHECK_EQ(m.stats().hits, 1);
    CHECK_EQ(m.stats().line_fills, 1);
    CHECK(m.contains(0x100));
    // Write across a line boundary: two 4-byte pieces, line 4 present (hit),
    // line 5 absent (miss): 600+100+1 = 701, then max(700, 701) + 1 = 702.
    CHECK_EQ(m.access(600, 0x13C, 8, true), 702);
    CHECK_EQ(m.stats().write_hits, 2);
    CHECK_EQ(m.stats().write_misses, 2);
    CHECK_EQ(m.stats().dram_writes, 4);
    CHECK_EQ(m.stats().dram_write_bytes, 24);
    CHECK(!m.contains(0x140));
    check_consistent(m.stats(), m.config(), __LINE__);

    // A write hit does not refresh LRU: lines 0..3 of set 0, write line 0,
    // a fifth line still evicts line 0.
    MemModel l;
    const uint32_t S = 8192;
    for (uint32_t i = 0; i < 4; ++i) l.access(1000 * i, i * S, 64, false);
    l.access(4000, 0, 8, true);
    CHECK_EQ(l.stats().write_hits, 1);
    l.access(5000, 4 * S, 64, false);
    CHECK(!l.contains(0));
    CHECK(l.contains(S));

    // A write to a line whose fill is in flight is a write hit and queues
    // behind the fill on the bank: max(110, 104) + 1 = 111.
    MemModel f;
    CHECK_EQ(f.access(0, 0x4000, 64, false), 104);
    CHECK_EQ(f.access(10, 0x4000, 8, true), 111);
    CHECK_EQ(f.stats().write_hits, 1);
    CHECK_EQ(f.access(20, 0x4000, 8, false), 104); // the read still merges
    CHECK_EQ(f.stats().merged_misses, 1);
}

static void test_bandwidth()
{
    // One bank: 8 misses at cycle 0 finish 4 cycles apart.
    {
        MemModel m;
        for (uint32_t i = 0; i < 8; ++i) CHECK_EQ(m.access(0, i * 64, 64, false), 104 + 4 * i);
        CHECK_EQ(m.stats().dram_busy_cycles, 32);
        CHECK_EQ(m.bank_free(0), 132);
        // Issued one per cycle: the same, the latency overlaps.
        MemModel n;
        for (uint32_t i = 0; i < 8; ++i) CHECK_EQ(n.access(i, i * 64, 64, false), 104 + 4 * i);
        // Once the bank has drained, a miss sees the bare latency again.
        CHECK_EQ(n.access(50, 0x8000, 64, false), 154);
        CHECK_EQ(n.access(1000, 0x9000, 64, false), 1104);
    }
    // Two banks overlap: pairs finish together.
    {
        MemConfig c;
        c.dram.banks = 2;
        MemModel m(c);
        for (uint32_t i = 0; i < 8; ++i) CHECK_EQ(m.access(0, i * 64, 64, false), 104 + 4 * (i / 2));
        CHECK_EQ(m.stats().bank_busy_cycles[0], 16);
        CHECK_EQ(m.stats().bank_busy_cycles[1], 16);
        CHECK_EQ(m.stats().dram_busy_cycles, 32);
        // Lines of the same bank (128 bytes apart) still serialise.
        MemModel n(c);
        for (uint32_t i = 0; i < 4; ++i) CHECK_EQ(n.access(0, i * 128, 64, false), 104 + 4 * i);
        CHECK_EQ(n.stats().bank_busy_cycles[1], 0);
    }
    // Four banks.
    {
        MemConfig c;
        c.dram.banks = 4;
        MemModel m(c);
        for (uint32_t i = 0; i < 8; ++i) CHECK_EQ(m.access(0, i * 64, 64, false), 104 + 4 * (i / 4));
    }
    // Bandwidth that does not divide the line: ceil(64 / 24) = 3 cycles.
    {
        MemConfig c;
        c.dram.bytes_per_cycle = 24;
        MemModel m(c);
        for (uint32_t i = 0; i < 5; ++i) CHECK_EQ(m.access(0, i * 64, 64, false), 103 + 3 * i);
        // A 20-byte uncached-size write: ceil(20 / 24) = 1 cycle.
        CHECK_EQ(m.access(0, 0x10000, 20, true), 116);
    }
    // Wide bus: one cycle per line; zero DRAM latency still gives >= now + 1.
    {
        MemConfig c;
        c.dram.bytes_per_cycle = 128;
        c.dram.latency = 0;
        MemModel m(c);
        CHECK_EQ(m.access(5, 0, 64, false), 6);
        CHECK_EQ(m.access(5, 64, 64, false), 7);
    }
}

static void test_mshr()
{
    MemConfig c;
    c.cache.mshrs = 2;
    MemModel m(c);
    CHECK_EQ(m.access(0, 0, 64, false), 104);
    CHECK_EQ(m.access(0, 64, 64, false), 108);
    // Both MSHRs busy: waits for the first to free (104), then DRAM latency:
    // max(104 + 100, 108) + 4 = 208.
    CHECK_EQ(m.access(0, 128, 64, false), 208);
    CHECK_EQ(m.stats().mshr_stalls, 1);
    CHECK_EQ(m.stats().mshr_stall_cycles, 104);
    // A merged miss needs no MSHR.
    CHECK_EQ(m.access(0, 64 + 8, 8, false), 108);
    CHECK_EQ(m.stats().mshr_stalls, 1);
    // Neither does a write.
    CHECK_EQ(m.access(0, 0x8000, 8, true), 209);
    // Next fill waits for the MSHR freeing at 108: max(208, 209) + 4 = 213.
    CHECK_EQ(m.access(0, 192, 64, false), 213);
    CHECK_EQ(m.stats().mshr_stalls, 2);
    CHECK_EQ(m.stats().mshr_stall_cycles, 104 + 108);
    // Once the fills are done nothing waits.
    CHECK_EQ(m.access(1000, 256, 64, false), 1104);
    CHECK_EQ(m.stats().mshr_stalls, 2);
    check_consistent(m.stats(), m.config(), __LINE__);

    // One MSHR serialises misses even across banks.
    MemConfig c1;
    c1.cache.mshrs = 1;
    c1.dram.banks = 2;
    MemModel s(c1);
    CHECK_EQ(s.access(0, 0, 64, false), 104);
    CHECK_EQ(s.access(0, 64, 64, false), 208);
    // A two-line access waits for the MSHR twice.
    CHECK_EQ(s.access(0, 128, 128, false), 416);
}

static void test_cache_disabled()
{
    MemConfig c;
    c.cache.enabled = false;
    c.cache.ways = 0; // ignored when disabled
    CHECK_STR(rtsim::validate(c), "");
    MemModel m(c);
    CHECK_EQ(m.access(0, 0x100, 8, false), 101); // 8 bytes: 1 cycle
    CHECK_EQ(m.access(200, 0x100, 8, false), 301);
    CHECK_EQ(m.stats().dram_reads, 2);
    CHECK_EQ(m.stats().dram_read_bytes, 16);
    CHECK_EQ(m.stats().hits, 0);
    CHECK_EQ(m.stats().misses, 2);
    CHECK(!m.contains(0x100));
    // 128 bytes: two 64-byte pieces on the one bank: 504, 508.
    CHECK_EQ(m.access(400, 0x1000, 128, false), 508);
    // 48 bytes across a line: 16 + 32 bytes, 1 + 2 cycles: 701, 703.
    CHECK_EQ(m.access(600, 0x0FF0, 48, false), 703);
    CHECK_EQ(m.access(800, 0x200, 8, true), 901);
    CHECK_EQ(m.stats().line_fills, 0);
    CHECK_EQ(m.stats().dram_writes, 1);
    CHECK_EQ(m.stats().dram_reads, 6);
    CHECK_EQ(m.stats().dram_read_bytes, 16 + 128 + 48);
    CHECK(m.stats().hit_rate() == 0.0);
    check_consistent(m.stats(), m.config(), __LINE__);
}

static void test_validate()
{
    MemConfig ok;
    CHECK_STR(rtsim::validate(ok), "");
    auto msg = [](void (*edit)(MemConfig &)) {
        MemConfig c;
        edit(c);
        return rtsim::validate(c);
    };
    CHECK_STR(msg([](MemConfig &c) { c.cache.line_bytes = 48; }),
              "cache.line_bytes must be a power of two, got 48");
    CHECK_STR(msg([](MemConfig &c) { c.cache.line_bytes = 0; }),
              "cache.line_bytes must be a power of two, got 0");
    CHECK_STR(msg([](MemConfig &c) { c.cache.ways = 0; }), "cache.ways must be at least 1, got 0");
    CHECK_STR(msg([](MemConfig &c) { c.cache.capacity_bytes = 0; }),
              "cache.capacity_bytes must be nonzero, got 0");
    CHECK_STR(msg([](MemConfig &c) { c.cache.capacity_bytes = 30000; }),
              "cache.capacity_bytes must be a multiple of cache.line_bytes * cache.ways (256), got 30000");
    CHECK_STR(msg([](MemConfig &c) { c.cache.capacity_bytes = 768; }),
              "cache.capacity_bytes / (cache.line_bytes * cache.ways) (the number of sets) must be a "
              "power of two, got 3 sets from 768");
    CHECK_STR(msg([](MemConfig &c) { c.cache.hit_latency = 0; }),
              "cache.hit_latency must be at least 1 cycle, got 0");
    CHECK_STR(msg([](MemConfig &c) { c.dram.bytes_per_cycle = 0; }),
              "dram.bytes_per_cycle must be at least 1, got 0");
    CHECK_STR(msg([](MemConfig &c) { c.dram.banks = 3; }), "dram.banks must be a power of two, got 3");
    CHECK_STR(msg([](MemConfig &c) { c.dram.banks = 0; }), "dram.banks must be a power of two, got 0");
    // Legal corner cases: 3 ways (4 sets), zero DRAM latency, one set.
    CHECK_STR(msg([](MemConfig &c) { c.cache.ways = 3; c.cache.capacity_bytes = 768; }), "");
    CHECK_STR(msg([](MemConfig &c) { c.dram.latency = 0; }), "");
    CHECK_STR(msg([](MemConfig &c) { c.cache.capacity_bytes = 256; }), "");
    // Disabled cache: line_bytes is still used (interleave), so still checked.
    CHECK_STR(msg([](MemConfig &c) { c.cache.enabled = false; c.cache.line_bytes = 48; }),
              "cache.line_bytes must be a power of two, got 48");
    // The constructor refuses a bad config with the same message.
    MemConfig bad;
    bad.dram.banks = 6;
    std::string what;
    try {
        MemModel m(bad);
    } catch (const std::invalid_argument &e) {
        what = e.what();
    }
    CHECK_STR(what, "dram.banks must be a power of two, got 6");
}

// ---------------------------------------------------------------------------
// Reference model: a brute-force LRU list per set (front = most recent), a
// multiset of MSHR busy-until times, and the timing rules of rt_mem_model.h
// written out plainly, byte range by byte range.

struct RefModel {
    struct Line {
        uint64_t line, ready;
    };
    MemConfig c;
    uint64_t nsets = 0;
    std::vector<std::list<Line>> sets;
    std::vector<uint64_t> bank_free;
    std::multiset<uint64_t> mshr;
    uint64_t last = 0;
    uint64_t hits = 0, misses = 0, merged = 0, fills = 0, evictions = 0, stalls = 0;

    explicit RefModel(const MemConfig &cfg) : c(cfg)
    {
        if (c.cache.enabled) {
            nsets = c.cache.capacity_bytes / c.cache.line_bytes / c.cache.ways;
            sets.resize(nsets);
            for (uint32_t i = 0; i < c.cache.mshrs; ++i) mshr.insert(0);
        }
        bank_free.assign(c.dram.banks, 0);
    }

    uint64_t transfer(uint64_t t, uint64_t line, uint64_t bytes)
    {
        uint64_t cycles = bytes / c.dram.bytes_per_cycle + (bytes % c.dram.bytes_per_cycle ? 1 : 0);
        uint64_t &bf = bank_free[line % c.dram.banks];
        bf = std::max(t + c.dram.latency, bf) + cycles;
        return bf;
    }

    uint64_t access(uint64_t now, uint32_t addr, uint32_t size, bool write)
    {
        now = std::max(now, last);
        last = now;
        if (size == 0) size = 1;
        const uint64_t L = c.cache.line_bytes;
        uint64_t ready = now + 1;
        uint64_t pos = addr, end = uint64_t(addr) + size;
        while (pos < end) {
            uint64_t line = pos / L;
            uint64_t piece = std::min(end, (line + 1) * L) - pos;
            pos += piece;
            uint64_t r;
            if (!c.cache.enabled) {
                ++misses;
                r = transfer(now, line, piece);
            } else {
                std::list<Line> &s = sets[line % nsets];
                auto it = std::find_if(s.begin(), s.end(), [&](const Line &x) { return x.line == line; });
                if (write) {
                    if (it != s.end()) ++hits;
                    else ++misses;
                    r = transfer(now, line, piece);
                } else if (it != s.end()) {
                    uint64_t fr = it->ready;
                    s.splice(s.begin(), s, it);
                    if (fr > now) {
                        ++misses;
                        ++merged;
                        r = std::max(fr, now + c.cache.hit_latency);
                    } else {
                        ++hits;
                        r = now + c.cache.hit_latency;
                    }
                } else {
                    ++misses;
                    ++fills;
                    if (s.size() == c.cache.ways) {
                        s.pop_back();
                        ++evictions;
                    }
                    uint64_t t = now;
                    if (!mshr.empty()) {
                        uint64_t f = *mshr.begin();
                        mshr.erase(mshr.begin());
                        if (f > now) {
                            ++stalls;
                            t = f;
                        }
                    }
                    r = transfer(t, line, L);
                    if (c.cache.mshrs) mshr.insert(r);
                    s.push_front(Line{line, r});
                }
            }
            ready = std::max(ready, r);
        }
        return ready;
    }
};

static void random_vs_reference(const char *name, const MemConfig &c, uint32_t span, uint32_t max_step,
                                uint64_t seed, unsigned n = 100000)
{
    MemModel m(c);
    RefModel ref(c);
    Rng rng(seed);
    static const uint32_t sizes[] = {8, 48, 64, 128};
    uint64_t now = 0;
    unsigned bad_ready = 0, bad_count = 0, early = 0;
    // what the counters by kind and the histogram must hold, from the calls
    uint64_t want_req[kMemKinds] = {}, want_bytes[kMemKinds] = {}, want_lat[kMemKinds] = {};
    uint64_t want_miss[kMemKinds] = {};
    uint64_t want_hist[kMemLatencyBins] = {}, want_max = 0;
    for (unsigned i = 0; i < n; ++i) {
        now += rng.below(max_step + 1);
        if (rng.below(1000) == 0) now += 2000; // let everything drain now and then
        uint32_t k = rng.below(8);
        uint32_t size = k < 4 ? sizes[k] : k < 7 ? 1 + rng.below(128) : 0;
        uint32_t align = k < 4 ? 16 : 1 + rng.below(8);
        // Half the accesses in a hot eighth of the span (hits), half anywhere.
        uint32_t addr = (rng.below(rng.below(2) ? span / 8 : span) / align) * align;
        if (rng.below(64) == 0) addr = 0xFFFFFF00u + rng.below(256); // top of the space
        bool write = rng.below(100) < 15;
        uint64_t want = ref.access(now, addr, size, write);
        const unsigned kind = rng.below(kMemKinds);
        const uint64_t before = m.stats().misses;
        uint64_t got = m.access(now, addr, size, write, MemKind(kind));
        if (got < now + 1) ++early;
        want_req[kind]++;
        want_bytes[kind] += size ? size : 1;
        want_lat[kind] += got - now;
        if (got - now > want_max) want_max = got - now;
        uint64_t lo = 1;   // the bin: [1, 2), [2, 4), ... the last one open
        unsigned bin = 0;
        while (bin + 1 < kMemLatencyBins && 2 * lo <= got - now) lo *= 2, bin++;
        want_hist[bin]++;
        want_miss[kind] += m.stats().misses - before;
        if (got != want && bad_ready++ < 3)
            std::printf("  %s: access %u (now %llu addr 0x%x size %u %s): ready %llu, reference %llu\n", name,
                        i, (unsigned long long)now, addr, size, write ? "W" : "R", (unsigned long long)got,
                        (unsigned long long)want);
        const MemStats &s = m.stats();
        if ((s.hits != ref.hits || s.misses != ref.misses || s.merged_misses != ref.merged ||
             s.line_fills != ref.fills || s.evictions != ref.evictions || s.mshr_stalls != ref.stalls) &&
            bad_count++ < 3)
            std::printf("  %s: access %u: counters hits %llu/%llu misses %llu/%llu merged %llu/%llu\n", name, i,
                        (unsigned long long)s.hits, (unsigned long long)ref.hits, (unsigned long long)s.misses,
                        (unsigned long long)ref.misses, (unsigned long long)s.merged_misses,
                        (unsigned long long)ref.merged);
    }
    const MemStats &s = m.stats();
    check_eq(bad_ready, 0, (std::string(name) + ": ready cycles differing from the reference").c_str(), __LINE__);
    check_eq(bad_count, 0, (std::string(name) + ": counters differing from the reference").c_str(), __LINE__);
    check_eq(early, 0, (std::string(name) + ": responses earlier than now + 1").c_str(), __LINE__);
    check_eq(s.accesses, n, (std::string(name) + ": accesses").c_str(), __LINE__);
    for (unsigned k = 0; k < kMemKinds; ++k) {
        const std::string what = std::string(name) + ": " + mem_kind_name(MemKind(k));
        check_eq(s.kind[k].requests, want_req[k], (what + " requests").c_str(), __LINE__);
        check_eq(s.kind[k].bytes, want_bytes[k], (what + " bytes").c_str(), __LINE__);
        check_eq(s.kind[k].latency_cycles, want_lat[k], (what + " latency cycles").c_str(), __LINE__);
        check_eq(s.kind[k].misses, want_miss[k], (what + " misses").c_str(), __LINE__);
    }
    for (unsigned b = 0; b < kMemLatencyBins; ++b)
        check_eq(s.latency_hist[b], want_hist[b], (std::string(name) + ": latency bin").c_str(), __LINE__);
    check_eq(s.latency_max, want_max, (std::string(name) + ": longest latency").c_str(), __LINE__);
    check_consistent(s, c, __LINE__);
    std::printf("  random %-12s %u accesses: hit rate %.3f, merged %llu, fills %llu, mshr stalls %llu\n", name, n,
                s.hit_rate(), (unsigned long long)s.merged_misses, (unsigned long long)s.line_fills,
                (unsigned long long)s.mshr_stalls);
    // The run must exercise what it compares.
    if (c.cache.enabled) {
        check_true(s.hits > n / 20 && s.line_fills > n / 20, (std::string(name) + ": hits and misses").c_str(),
                   __LINE__);
        check_true(s.merged_misses > 0 && s.evictions > 0, (std::string(name) + ": merges, evictions").c_str(),
                   __LINE__);
    }
}

static void test_random()
{
    MemConfig a; // 8 sets x 4 ways, 2 banks
    a.cache.capacity_bytes = 2048;
    a.dram.banks = 2;
    random_vs_reference("small-4way", a, 8192, 12, 1);

    MemConfig b; // direct-mapped, 32-byte lines, odd bandwidth
    b.cache.capacity_bytes = 1024;
    b.cache.line_bytes = 32;
    b.cache.ways = 1;
    b.cache.hit_latency = 3;
    b.dram.latency = 20;
    b.dram.bytes_per_cycle = 24;
    random_vs_reference("direct", b, 4096, 8, 2);

    MemConfig d; // 8 ways, 4 MSHRs, 4 banks
    d.cache.capacity_bytes = 4096;
    d.cache.ways = 8;
    d.cache.mshrs = 4;
    d.dram.latency = 50;
    d.dram.banks = 4;
    random_vs_reference("8way-mshr4", d, 16384, 40, 3);

    MemConfig e; // 3 ways, 1 MSHR, 8 banks, zero DRAM latency
    e.cache.capacity_bytes = 768;
    e.cache.ways = 3;
    e.cache.mshrs = 1;
    e.dram.latency = 0;
    e.dram.banks = 8;
    e.dram.bytes_per_cycle = 8;
    random_vs_reference("3way-mshr1", e, 2048, 30, 4);

    MemConfig f; // the default 32 KiB cache on a 128 KiB working set
    random_vs_reference("default", f, 131072, 12, 5);

    MemConfig g; // no cache, 2 banks
    g.cache.enabled = false;
    g.dram.banks = 2;
    random_vs_reference("uncached", g, 65536, 8, 6);
}

// ---------------------------------------------------------------------------

static void speed(const char *name, const MemConfig &c, uint32_t span, unsigned n)
{
    MemModel m(c);
    Rng rng(42);
    static const uint32_t sizes[] = {128, 64, 48, 8};
    uint64_t sink = 0, now = 0;
    auto t0 = std::chrono::steady_clock::now();
    for (unsigned i = 0; i < n; ++i) {
        uint64_t r = rng.next();
        uint32_t addr = uint32_t(r % span) & ~15u;
        uint32_t size = sizes[(r >> 40) & 3];
        bool write = ((r >> 44) & 15) == 0; // 1 in 16
        sink += m.access(now, addr, size, write);
        now += 8; // one access per 8 cycles: the one default bank keeps up
    }
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  speed %-28s %u accesses in %.3f s: %.1f M accesses/s, %.1f ns/access (hit rate %.3f)%s\n",
                name, n, s, n / s / 1e6, s / n * 1e9, m.stats().hit_rate(), sink == 0 ? " !" : "");
}

int main(int argc, char **argv)
{
    bool run_speed = !(argc > 1 && std::strcmp(argv[1], "--no-speed") == 0);
    test_cold_miss_hit_merge();
    test_line_spanning();
    test_lru();
    test_write_through_no_allocate();
    test_bandwidth();
    test_mshr();
    test_cache_disabled();
    test_validate();
    test_random();
    if (run_speed) {
        MemConfig c;
        speed("default, 4 MiB working set", c, 4u << 20, 10000000);
        speed("default, 16 KiB working set", c, 16u << 10, 10000000);
        MemConfig w;
        w.cache.capacity_bytes = 262144;
        w.cache.ways = 16;
        w.cache.mshrs = 16;
        w.dram.banks = 8;
        speed("256K 16-way 16 MSHR, 4 MiB", w, 4u << 20, 10000000);
    }
    return check_end("mem-model");
}
