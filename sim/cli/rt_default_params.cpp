// rt_default_params.cpp - every parameter of the rtsim platform, in one place.
//
// Ranges follow what the models accept: the traversal C model and RTL core
// (rtl_model/cmodel/rt_trav.h), the BVH builder (firmware/bvh/rt_bvh_build.h)
// and the memory model (sim/mem/rt_mem_model.h, which validates the
// cross-field rules such as power-of-two line sizes itself).
#include "rt_params.h"

#include "rt_codes.h"

#include <cstdint>
#include <limits>

namespace rtsim {

void register_default_params(Params &p)
{
    const int64_t u32max = 0xffffffffLL;
    const int64_t i64max = std::numeric_limits<int64_t>::max();

    // Traversal accelerator.
    p.add_int("accel.slots", 16, 1, 64, "slots",
              "ray slots in the traversal core (rays in flight)");
    p.add_int("accel.stack_onchip", 8, 1, 64, "entries",
              "full-stack entries kept on chip per slot; more spill to memory");
    p.add_int("accel.stack_capacity", 256, 1, 512, "entries",
              "full-stack entries per ray in all (on chip + spill) before stack overflow");
    p.add_int("accel.max_visits", 1048576, 1, u32max, "visits",
              "node + leaf visits per ray before the ray is aborted");
    add_code_enum(p, traversal_codes(), "short-stack", "", "traversal scheme (docs/traversal.md)");
    p.add_int("accel.short_stack_k", 8, 1, 8, "entries",
              "short-stack ring entries per slot (short-stack only)");
    add_code_enum(p, bvh_codes(), "2", "children", "BVH arity: BVH2 or BVH4 nodes");
    add_code_enum(p, exec_codes(), "mimd", "",
                  "execution scheme (docs/execution-schemes.md): mimd = every slot issues "
                  "independently, packet:W = W rays traverse as one, stencil = one step kind at a time, "
                  "simd:W[:if-if][+persistent] = lockstep groups of W slots (while-while by default)");
    p.add_int("accel.box_lanes", 1, 1, 16, "rays",
              "rays a box unit issue carries (a power of two dividing the packet width)");
    p.add_int("accel.tri_lanes", 1, 1, 16, "rays",
              "rays a triangle unit issue carries (a power of two dividing the packet width)");
    p.add_int("accel.box_units", 1, 1, 64, "units",
              "box units of the slot array (mimd, stencil), at most accel.slots; packet:W has one, "
              "accel.box_lanes wide");
    p.add_int("accel.tri_units", 1, 1, 64, "units",
              "triangle units of the slot array (mimd, stencil), at most accel.slots; packet:W has "
              "one, accel.tri_lanes wide");
    p.add_int("accel.packet_slots", 2, 1, 32, "packets",
              "packets in flight in the packet engine (RTL; the golden engine is untimed)");
    p.add_bool("accel.slot_stats", false, "",
               "build the RTL's slot-cycle counters (slots.* statistics; the simulation runs slower)");
    p.add_int("accel.pass_switch_cycles", 2, 0, 255, "cycles",
              "stencil: cycles from the end of a pass to the next tally of the slots' tags");
    p.add_double("accel.clock_mhz", 1000, 1, 100000, "MHz",
                 "core clock; converts cycles to time");

    // Control CPU (rv32imf, running the firmware; docs/timing.md, "The control CPU").
    p.add_double("cpu.clock_mhz", 1000, 1, 100000, "MHz",
                 "control CPU clock; converts its cycles to time");
    p.add_double("cpu.cpi", 1.5, 0, 1000, "cycles/instruction",
                 "control CPU cycles per firmware instruction (0 = the firmware takes no time)");

    // Cache in front of DRAM.
    p.add_bool("cache.enabled", true, "",
               "node/triangle cache between the core and DRAM");
    p.add_int("cache.capacity_bytes", 32768, 64, 1LL << 30, "bytes",
              "cache data capacity; a multiple of line_bytes * ways, power-of-two sets");
    p.add_int("cache.line_bytes", 64, 4, 4096, "bytes",
              "cache line size, a power of two; also the DRAM bank interleave");
    p.add_int("cache.ways", 4, 1, 1024, "ways",
              "cache associativity (LRU replacement)");
    p.add_int("cache.hit_latency", 2, 1, 1000, "cycles",
              "cycles from request to response on a cache hit");
    p.add_int("cache.mshrs", 0, 0, 1024, "entries",
              "line fills in flight at once (0 = unlimited)");

    // DRAM.
    p.add_int("dram.latency", 100, 0, 100000, "cycles",
              "cycles from issue until a bank starts moving data (pipelined)");
    p.add_int("dram.bytes_per_cycle", 16, 1, 4096, "bytes/cycle",
              "peak bandwidth of one bank");
    p.add_int("dram.banks", 1, 1, 256, "banks",
              "DRAM banks, a power of two; consecutive lines go to consecutive banks");

    // SystemC platform.
    p.add_int("platform.quantum_cycles", 1000, 1, 1000000000, "cycles",
              "TLM-2.0 temporal decoupling quantum");
    p.add_double("platform.csr_latency_ns", 10, 0, 1000000, "ns",
                 "latency of one control-register access from the control CPU");
    // At most 2^32 - 1: the platform holds sizes and addresses in 32 bits.
    p.add_int("platform.device_memory_bytes", 268435456, 65536, u32max, "bytes",
              "device memory size (32-bit sizes and device addresses)");

    // Run control.
    p.add_int("sim.max_cycles", 0, 0, i64max, "cycles",
              "stop the simulation after this many cycles (0 = no limit)");

    // Reports.
    p.add_int("report.sample_cycles", 1000, 0, 1000000000, "cycles",
              "timeline of report.html and timeline.csv: DRAM bytes, cache hits and unit busy "
              "sampled every N accelerator cycles (RTL engine; 0 = no timeline)");

    // BVH builder (firmware).
    p.add_int("bvh.bins", 16, 2, 64, "bins",
              "binned-SAH bins per axis");
    p.add_int("bvh.leaf_max", 4, 1, 16, "triangles",
              "most triangles per leaf");

    // Renderer (firmware path tracer).
    p.add_string("render.res", "128x128", "pixels",
                 "image resolution WxH",
                 [](const std::string &v) {
                     int w, h;
                     return parse_resolution(v, w, h);
                 });
    p.add_int("render.spp", 2, 1, 65536, "samples/pixel",
              "samples per pixel");
    p.add_int("render.seed", 1, 0, u32max, "",
              "random seed of the path tracer");
    p.add_int("render.max_depth", 0, 0, 1000000, "segments",
              "most segments per path (1 = direct lighting only); 0 = no limit (Russian roulette ends paths)");
    add_code_enum(p, rr_codes(), "max", "",
                  "Russian roulette survival: off, 0.5, clamp(avg(rgb), 0.1, 0.9) or clamp(max(rgb), 0, 1)");
    add_code_enum(p, rr_of_codes(), "albedo", "",
                  "what Russian roulette's rgb is: the last vertex's albedo or the path throughput");
    add_code_enum(p, hemisphere_codes(), "cosine", "",
                  "diffuse bounce sampling: cosine-weighted or uniform hemisphere");
    p.add_bool("render.nee", true, "",
               "next event estimation (one shadow ray per diffuse vertex)");
    p.add_bool("render.mis", true, "",
               "multiple importance sampling (power heuristic) of NEE and BSDF sampling; needs render.nee");
    add_code_enum(p, light_select_codes(), "power", "",
                  "many-light selection probability: uniform or proportional to power");
    p.add_bool("render.learned_occlusion", false, "",
               "learn per screen tile each light's unoccluded contribution and select by it");
    p.add_int("render.occlusion_tile", 16, 1, 65536, "pixels",
              "tile size of the learned occlusion estimates");
    p.add_double("render.occlusion_floor", 0.05, 1e-6, 1, "",
                 "learned weights' floor, relative to the tile's largest (keeps every p_i > 0)");
    add_code_enum(p, sphere_sampling_codes(), "cap", "",
                  "sphere lights: the visible cap by cone sampling, or the whole sphere's area");
    add_code_enum(p, wavefront_codes(), "compact", "",
                  "live paths between bounces: compacted (dense launches) or under a stencil (dead lanes masked)");
    p.add_int("render.checkpoint_every", 0, 0, 65536, "passes",
              "write the images every N passes (0 = only at the end)");
    p.add_double("render.ray_eps", 1e-4, 0, 0.01, "",
                 "secondary ray origin offset along the normal, relative to max(1, |position|)");
}

bool effective_bool(const Params &p, const std::string &name, std::string *because)
{
    if (because) because->clear();
    const bool own = p.get_bool(name);
    if (name == "render.mis" && own && !p.get_bool("render.nee")) {
        if (because) *because = "render.nee=false";
        return false;
    }
    return own;
}

} // namespace rtsim
