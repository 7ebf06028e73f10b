// rt_mem_model.h - timing and statistics model of the memory hierarchy behind
// the traversal core's memory port (docs/memory-formats.md, "Memory port"):
// an optional set-associative cache in front of a banked DRAM.
//
// The platform calls access() once per memory request, as a plain C++ call,
// and gets back the cycle at which the response is ready; it delivers the
// response when that cycle comes (so responses leave in any order). The model
// holds no data: data comes from the flat device-memory array. It is timing
// and counters only, deterministic, and costs a few tens of ns per access.
//
// Timing rules (every duration in core clock cycles):
//
//  * An access covers bytes [addr, addr + size) (size 0 counts as 1 byte).
//    It is split at cache.line_bytes boundaries into line pieces, handled in
//    address order, all at time `now`; the access is ready when its last
//    piece is: ready = max over pieces, and never earlier than now + 1.
//    Calls must come in non-decreasing `now`; a smaller `now` than an earlier
//    call's is raised to that earlier value.
//
//  * DRAM. Bank of a piece: (addr / cache.line_bytes) mod dram.banks. A
//    transfer of B bytes issued at cycle t to bank k:
//        xfer     = ceil(B / dram.bytes_per_cycle)
//        done     = max(t + dram.latency, bank_free[k]) + xfer
//        bank_free[k] = done
//    i.e. the latency overlaps with other transfers (pipelined DRAM), each
//    bank serialises its own data transfers, in call order, and the
//    transfer's data is complete at `done`. busy cycles of bank k += xfer.
//
//  * Read piece, cache enabled. The line is looked up in its set
//    (set = line index mod number of sets):
//      - hit (line present and its fill complete, fill_ready <= now):
//            ready = now + cache.hit_latency; the line becomes most recent.
//      - merged miss (line present, its fill still in flight, fill_ready >
//        now): no second fetch; ready = max(fill_ready, now + hit_latency);
//        the line becomes most recent. Counted as a miss and a merged miss.
//      - miss: the least recently used way of the set is replaced (invalid
//        ways first, ties to the lowest way). The line is fetched whole:
//        one DRAM read of line_bytes issued at t (t = now, or later when all
//        MSHRs are busy, below); ready = fill_ready = done of that read. The
//        new line is most recent, and present (in flight) from `now` on, so
//        later reads before fill_ready merge with it.
//    A miss's tag lookup is folded into the DRAM latency: a cold miss at
//    `now` with idle DRAM is ready at now + latency + ceil(line/bpc).
//    A line whose fill is still in flight can be evicted like any other
//    (pure LRU); its requesters keep the ready cycles they already got and
//    later reads of it miss again.
//
//  * MSHRs (cache.mshrs > 0): each line fill holds one MSHR from its issue
//    until its fill_ready. A miss that finds all MSHRs busy waits for the
//    one that frees first: t = max(now, earliest MSHR free cycle). Merged
//    misses, hits and writes need no MSHR. cache.mshrs = 0: unlimited.
//
//  * Write piece: write-through, no write-allocate (stack spills are 8-byte
//    writes of entries that may never be read back; allocating would evict
//    BVH nodes for them). The cache is looked up only for the counters: a
//    present line (complete or in flight) is a write hit, else a write
//    miss; neither changes the cache (no allocation, no LRU update). Every
//    write piece goes to DRAM as a write of its own bytes (not a whole
//    line), and the write response is ready at the DRAM `done` of that
//    write (the write is acknowledged when it has reached DRAM).
//
//  * Cache disabled: every piece, read or write, is a DRAM transfer of the
//    piece's own bytes issued at `now`, ready at its `done`; each piece
//    counts as a miss, nothing is filled or merged. cache.line_bytes still
//    sets the piece size and bank interleave.
//
//  * No port contention inside the cache (the core issues at most one
//    request per cycle) and no refresh, row-buffer or bus-turnaround effects.
#ifndef RT_MEM_MODEL_H
#define RT_MEM_MODEL_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rtsim {

struct MemCacheConfig {
    // true: the cache described below sits in front of the DRAM.
    // false: every access goes to DRAM (the other cache fields except
    // line_bytes are then ignored and not validated). Default true.
    bool enabled = true;
    // Data capacity in bytes. Must be a multiple of line_bytes * ways, and
    // the number of sets, capacity_bytes / (line_bytes * ways), a power of
    // two. Default 32768 (32 KiB).
    uint32_t capacity_bytes = 32768;
    // Line size in bytes, a power of two. Also the DRAM bank interleave
    // granule and the unit an access is split into (even when the cache is
    // disabled). Default 64.
    uint32_t line_bytes = 64;
    // Associativity (ways per set), >= 1, any value. Replacement is LRU.
    // Default 4.
    uint32_t ways = 4;
    // Cycles from a request to its response on a hit, >= 1. Default 2.
    uint32_t hit_latency = 2;
    // Miss status holding registers: the most line fills in flight at once.
    // 0 = unlimited. Default 0.
    uint32_t mshrs = 0;
};

struct MemDramConfig {
    // Cycles from issuing a transfer until its bank can start moving its
    // data (overlaps with other transfers). May be 0. Default 100.
    uint32_t latency = 100;
    // Peak bandwidth of one bank, in bytes per cycle, >= 1. A transfer of B
    // bytes occupies its bank for ceil(B / bytes_per_cycle) cycles. Default 16.
    uint32_t bytes_per_cycle = 16;
    // Number of banks, a power of two; consecutive lines go to consecutive
    // banks (bank = line index mod banks). Default 1.
    uint32_t banks = 1;
};

struct MemConfig {
    MemCacheConfig cache;
    MemDramConfig dram;
};

// Empty string when cfg is usable, else one message naming the first bad
// key, e.g. "cache.line_bytes must be a power of two, got 48".
std::string validate(const MemConfig &cfg);

// What a request is for. The model only counts by it; the platform names
// each request's kind from the port's tag, write flag and size
// (docs/registers.md, "Memory port tags"; docs/memory-formats.md).
enum class MemKind : uint8_t {
    Node,    // a BVH node (traversal slot, 64 or 128 bytes)
    Tri,     // a triangle record (traversal slot, 48 bytes)
    Spill,   // a stack entry written (traversal slot, 8 bytes)
    Fill,    // a stack entry read back (traversal slot, 8 bytes)
    Ray,     // a ray record read (launch engine)
    Hit,     // a hit record written (launch engine)
    Other    // anything else (a caller that does not say)
};
constexpr unsigned kMemKinds = 7;
// "node", "tri", "spill", "fill", "ray", "hit", "other": the stat names' segment.
const char *mem_kind_name(MemKind k);

// Latency histogram: bin 0 holds latency 1, bin b >= 1 latencies
// [2^b, 2^(b+1)), the last bin everything from 2^(kMemLatencyBins-1) up.
constexpr unsigned kMemLatencyBins = 16;
unsigned mem_latency_bin(uint64_t latency);

struct MemKindStats {
    uint64_t requests = 0;        // calls to access() of this kind
    uint64_t bytes = 0;           // their sizes (size 0 counted as 1)
    uint64_t line_accesses = 0;   // their line pieces
    uint64_t misses = 0;          // pieces that missed (merged ones included)
    uint64_t latency_cycles = 0;  // sum of ready - now
};

struct MemStats {
    // Requests.
    uint64_t accesses = 0;        // calls to access()
    uint64_t reads = 0;           // read accesses
    uint64_t writes = 0;          // write accesses
    uint64_t bytes_requested = 0; // sum of sizes (size 0 counted as 1)
    uint64_t read_bytes = 0;      // bytes_requested of reads
    uint64_t write_bytes = 0;     // bytes_requested of writes
    // Line pieces (an access spanning k lines counts k), reads and writes.
    // Always hits + misses == line_accesses.
    uint64_t line_accesses = 0;
    uint64_t hits = 0;            // pieces that hit (reads and writes)
    uint64_t misses = 0;          // pieces that missed, merged ones included
    uint64_t merged_misses = 0;   // read misses merged into an in-flight fill
    uint64_t write_hits = 0;      // write pieces to a present line (in hits)
    uint64_t write_misses = 0;    // write pieces to an absent line (in misses)
    uint64_t line_fills = 0;      // lines fetched: read misses - merged misses
    uint64_t evictions = 0;       // fills that replaced a valid line
    uint64_t mshr_stalls = 0;     // fills that waited for a free MSHR
    uint64_t mshr_stall_cycles = 0; // sum of those waits
    // DRAM.
    uint64_t dram_reads = 0;        // read transfers (fills, or pieces when disabled)
    uint64_t dram_writes = 0;       // write transfers (one per write piece)
    uint64_t dram_read_bytes = 0;
    uint64_t dram_write_bytes = 0;
    uint64_t dram_bytes = 0;        // dram_read_bytes + dram_write_bytes
    uint64_t dram_busy_cycles = 0;  // transfer cycles, summed over banks
    std::vector<uint64_t> bank_busy_cycles; // transfer cycles per bank
    // By kind; each field sums over the kinds to the total above
    // (accesses, bytes_requested, line_accesses, misses, latency_cycles).
    MemKindStats kind[kMemKinds];
    uint64_t latency_cycles = 0;    // sum over accesses of ready - now
    uint64_t latency_max = 0;
    uint64_t latency_hist[kMemLatencyBins] = {};  // accesses per latency bin

    // hits / line_accesses over reads and writes (0 when there are none).
    double hit_rate() const;
    // Same over read pieces only.
    double read_hit_rate() const;
};

class MemModel {
public:
    // Throws std::invalid_argument with validate()'s message when cfg is bad.
    explicit MemModel(const MemConfig &cfg = MemConfig());

    // One request: returns the cycle its response is ready, >= now + 1.
    // kind only selects the counters of MemStats::kind it adds to.
    uint64_t access(uint64_t now, uint32_t addr, uint32_t size, bool write,
                    MemKind kind = MemKind::Other);

    const MemStats &stats() const { return st_; }
    // Zero the counters; the cache contents, fills in flight, bank and MSHR
    // state are kept (e.g. to measure after a warm-up).
    void reset_stats();
    // Back to the constructed state: empty cache, idle DRAM, zero counters.
    void reset();

    const MemConfig &config() const { return cfg_; }
    uint32_t sets() const { return nsets_; }
    // True when addr's line is in the cache (fill complete or in flight).
    bool contains(uint32_t addr) const;
    // Cycle from which bank k has no transfer left (0 if never used).
    uint64_t bank_free(uint32_t k) const { return bank_free_[k]; }

private:
    uint64_t dram(uint64_t t, uint64_t line, uint32_t bytes, bool write);
    uint64_t read_line(uint64_t now, uint64_t line);
    void write_lookup(uint64_t line);
    int find(size_t base, uint64_t line) const; // way holding line, or -1

    MemConfig cfg_;
    MemStats st_;
    uint32_t line_shift_ = 0;
    uint64_t set_mask_ = 0;
    uint32_t nsets_ = 0;
    uint32_t nways_ = 0;
    uint64_t bank_mask_ = 0;
    uint64_t line_xfer_ = 0; // ceil(line_bytes / bytes_per_cycle)
    uint64_t clock_ = 0;     // LRU stamp source
    uint64_t last_now_ = 0;
    // Per way, set-major (set * nways_ + way), in separate arrays so a
    // lookup scans only the tags:
    std::vector<uint64_t> tag_;   // full line index, ~0 when empty
    std::vector<uint64_t> ready_; // cycle its fill completes (completed)
    std::vector<uint64_t> stamp_; // last use, from clock_; 0 = never (empty)
    std::vector<uint64_t> bank_free_;
    std::vector<uint64_t> mshr_free_; // busy-until per MSHR, empty = unlimited
};

} // namespace rtsim

#endif
