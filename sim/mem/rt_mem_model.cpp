// rt_mem_model.cpp - see rt_mem_model.h for the timing rules.
#include "rt_mem_model.h"

#include <stdexcept>

namespace rtsim {

namespace {

constexpr uint64_t kInvalid = ~uint64_t(0);

bool is_pow2(uint64_t v) { return v != 0 && (v & (v - 1)) == 0; }

uint32_t log2u(uint64_t v)
{
    uint32_t s = 0;
    while ((uint64_t(1) << s) < v) ++s;
    return s;
}

std::string bad(const char *key, const char *what, uint64_t got)
{
    return std::string(key) + " " + what + ", got " + std::to_string(got);
}

} // namespace

std::string validate(const MemConfig &cfg)
{
    const MemCacheConfig &c = cfg.cache;
    const MemDramConfig &d = cfg.dram;
    if (!is_pow2(c.line_bytes))
        return bad("cache.line_bytes", "must be a power of two", c.line_bytes);
    if (c.enabled) {
        if (c.ways == 0) return bad("cache.ways", "must be at least 1", c.ways);
        if (c.capacity_bytes == 0)
            return bad("cache.capacity_bytes", "must be nonzero", c.capacity_bytes);
        uint64_t set_bytes = uint64_t(c.line_bytes) * c.ways;
        if (c.capacity_bytes % set_bytes != 0)
            return "cache.capacity_bytes must be a multiple of cache.line_bytes * cache.ways (" +
                   std::to_string(set_bytes) + "), got " + std::to_string(c.capacity_bytes);
        uint64_t sets = c.capacity_bytes / set_bytes;
        if (!is_pow2(sets))
            return "cache.capacity_bytes / (cache.line_bytes * cache.ways) (the number of sets) "
                   "must be a power of two, got " + std::to_string(sets) + " sets from " +
                   std::to_string(c.capacity_bytes);
        if (c.hit_latency == 0)
            return bad("cache.hit_latency", "must be at least 1 cycle", c.hit_latency);
    }
    if (d.bytes_per_cycle == 0)
        return bad("dram.bytes_per_cycle", "must be at least 1", d.bytes_per_cycle);
    if (!is_pow2(d.banks)) return bad("dram.banks", "must be a power of two", d.banks);
    return std::string();
}

const char *mem_kind_name(MemKind k)
{
    static const char *const names[kMemKinds] = {"node", "tri", "spill", "fill", "ray", "hit", "other"};
    return names[unsigned(k) < kMemKinds ? unsigned(k) : kMemKinds - 1];
}

unsigned mem_latency_bin(uint64_t latency)
{
    unsigned b = 0;
    while (b + 1 < kMemLatencyBins && (uint64_t(2) << b) <= latency) ++b;
    return b;
}

double MemStats::hit_rate() const
{
    return line_accesses ? double(hits) / double(line_accesses) : 0.0;
}

double MemStats::read_hit_rate() const
{
    uint64_t rl = line_accesses - write_hits - write_misses;
    return rl ? double(hits - write_hits) / double(rl) : 0.0;
}

MemModel::MemModel(const MemConfig &cfg) : cfg_(cfg)
{
    std::string err = validate(cfg);
    if (!err.empty()) throw std::invalid_argument(err);
    line_shift_ = log2u(cfg.cache.line_bytes);
    if (cfg.cache.enabled) {
        nways_ = cfg.cache.ways;
        nsets_ = cfg.cache.capacity_bytes / (cfg.cache.line_bytes * cfg.cache.ways);
        set_mask_ = nsets_ - 1;
    }
    bank_mask_ = cfg.dram.banks - 1;
    line_xfer_ = (uint64_t(cfg.cache.line_bytes) + cfg.dram.bytes_per_cycle - 1) /
                 cfg.dram.bytes_per_cycle;
    reset();
}

void MemModel::reset_stats()
{
    st_ = MemStats();
    st_.bank_busy_cycles.assign(cfg_.dram.banks, 0);
}

void MemModel::reset()
{
    tag_.assign(size_t(nsets_) * nways_, kInvalid);
    ready_.assign(size_t(nsets_) * nways_, 0);
    stamp_.assign(size_t(nsets_) * nways_, 0);
    bank_free_.assign(cfg_.dram.banks, 0);
    mshr_free_.assign(cfg_.cache.enabled ? cfg_.cache.mshrs : 0, 0);
    clock_ = 0;
    last_now_ = 0;
    reset_stats();
}

bool MemModel::contains(uint32_t addr) const
{
    if (!cfg_.cache.enabled) return false;
    uint64_t line = addr >> line_shift_;
    return find(size_t(line & set_mask_) * nways_, line) >= 0;
}

inline uint64_t MemModel::dram(uint64_t t, uint64_t line, uint32_t bytes, bool write)
{
    uint32_t k = uint32_t(line & bank_mask_);
    uint64_t xfer = bytes == cfg_.cache.line_bytes
                        ? line_xfer_
                        : (uint64_t(bytes) + cfg_.dram.bytes_per_cycle - 1) / cfg_.dram.bytes_per_cycle;
    uint64_t start = t + cfg_.dram.latency;
    if (bank_free_[k] > start) start = bank_free_[k];
    uint64_t done = start + xfer;
    bank_free_[k] = done;
    st_.bank_busy_cycles[k] += xfer;
    st_.dram_busy_cycles += xfer;
    st_.dram_bytes += bytes;
    if (write) {
        ++st_.dram_writes;
        st_.dram_write_bytes += bytes;
    } else {
        ++st_.dram_reads;
        st_.dram_read_bytes += bytes;
    }
    return done;
}

inline int MemModel::find(size_t base, uint64_t line) const
{
    // No early exit: a compare per way without data-dependent branches
    // beats a loop that leaves at an unpredictable way.
    const uint64_t *tag = &tag_[base];
    int hit = -1;
    for (uint32_t w = 0; w < nways_; ++w) hit = tag[w] == line ? int(w) : hit;
    return hit;
}

inline uint64_t MemModel::read_line(uint64_t now, uint64_t line)
{
    const size_t base = size_t(line & set_mask_) * nways_;
    const int w = find(base, line);
    if (w >= 0) {
        stamp_[base + w] = ++clock_;
        const uint64_t hit = now + cfg_.cache.hit_latency;
        const uint64_t fill = ready_[base + w];
        if (fill > now) {
            ++st_.misses;
            ++st_.merged_misses;
            return fill > hit ? fill : hit;
        }
        ++st_.hits;
        return hit;
    }
    // Victim: the smallest stamp (empty ways have 0), lowest way on ties.
    const uint64_t *stamp = &stamp_[base];
    uint32_t victim = 0;
    for (uint32_t v = 1; v < nways_; ++v)
        if (stamp[v] < stamp[victim]) victim = v;
    ++st_.misses;
    ++st_.line_fills;
    if (tag_[base + victim] != kInvalid) ++st_.evictions;
    uint64_t t = now;
    uint64_t *mshr = nullptr;
    if (!mshr_free_.empty()) {
        mshr = &mshr_free_[0];
        for (uint64_t &m : mshr_free_)
            if (m < *mshr) mshr = &m;
        if (*mshr > now) {
            ++st_.mshr_stalls;
            st_.mshr_stall_cycles += *mshr - now;
            t = *mshr;
        }
    }
    const uint64_t done = dram(t, line, cfg_.cache.line_bytes, false);
    if (mshr) *mshr = done;
    tag_[base + victim] = line;
    ready_[base + victim] = done;
    stamp_[base + victim] = ++clock_;
    return done;
}

inline void MemModel::write_lookup(uint64_t line)
{
    if (find(size_t(line & set_mask_) * nways_, line) >= 0) {
        ++st_.hits;
        ++st_.write_hits;
    } else {
        ++st_.misses;
        ++st_.write_misses;
    }
}

uint64_t MemModel::access(uint64_t now, uint32_t addr, uint32_t size, bool write, MemKind kind)
{
    if (now < last_now_) now = last_now_;
    last_now_ = now;
    if (size == 0) size = 1;
    MemKindStats &ks = st_.kind[unsigned(kind) < kMemKinds ? unsigned(kind) : kMemKinds - 1];
    const uint64_t lines0 = st_.line_accesses, misses0 = st_.misses;
    ++ks.requests;
    ks.bytes += size;
    ++st_.accesses;
    st_.bytes_requested += size;
    if (write) {
        ++st_.writes;
        st_.write_bytes += size;
    } else {
        ++st_.reads;
        st_.read_bytes += size;
    }

    const uint64_t begin = addr;
    const uint64_t end = begin + size; // exclusive; may pass 2^32
    const uint64_t first = begin >> line_shift_;
    const uint64_t last = (end - 1) >> line_shift_;
    const bool cached = cfg_.cache.enabled;
    uint64_t ready = now + 1;
    for (uint64_t line = first; line <= last; ++line) {
        ++st_.line_accesses;
        uint64_t r;
        if (!write && cached) {
            r = read_line(now, line);
        } else {
            uint64_t lo = line << line_shift_, hi = lo + cfg_.cache.line_bytes;
            if (lo < begin) lo = begin;
            if (hi > end) hi = end;
            if (!cached) {
                ++st_.misses;
                if (write) ++st_.write_misses;
            } else {
                write_lookup(line);
            }
            r = dram(now, line, uint32_t(hi - lo), write);
        }
        if (r > ready) ready = r;
    }
    const uint64_t latency = ready - now;
    ks.line_accesses += st_.line_accesses - lines0;
    ks.misses += st_.misses - misses0;
    ks.latency_cycles += latency;
    st_.latency_cycles += latency;
    if (latency > st_.latency_max) st_.latency_max = latency;
    ++st_.latency_hist[mem_latency_bin(latency)];
    return ready;
}

} // namespace rtsim
