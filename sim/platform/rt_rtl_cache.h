// rt_rtl_cache.h - Verilated accelerators for any build parameters, built
// once and cached.
//
// rtsim links the Verilated rt_accel of `make` (the default parameters).
// Any other parameters (accel.slots, accel.stack_onchip above 8,
// accel.packet_slots, accel.box_lanes, accel.tri_lanes, accel.box_units,
// accel.tri_units, accel.slot_stats)
// name an entry of the cache: a shared library holding that build of the
// RTL and rt_rtl_model.cpp, made by Verilator from the RTL sources the
// first time it is asked for, then loaded with dlopen. An entry's name
// carries the parameters and a hash of everything the build reads (the
// RTL, the glue, the flags, Verilator's version), so an edited RTL makes a
// new entry. Building holds a lock (flock) on the entry: a second process
// asking for it waits and then loads it. An entry whose library does not
// match its manifest (size, hash), cannot be loaded or answers with other
// parameters or another interface version is rebuilt. docs/platform.md,
// "RTL configurations on demand".
#ifndef RT_RTL_CACHE_H
#define RT_RTL_CACHE_H

#include <cstdint>
#include <string>

#include "rt_rtl_model.h"

namespace rtsim {

// The parameters of the model linked into this binary.
RtlBuildParams builtin_rtl_params();

struct RtlCacheOptions {
    std::string dir;          // the cache: "" = $RTSIM_CACHE_DIR, $XDG_CACHE_HOME/rtsim, ~/.cache/rtsim
    std::string source_dir;   // the RTL sources: "" = $RTSIM_SOURCE_DIR or the tree rtsim was built in
    bool quiet = false;       // only the one line that says a build or synthesis of minutes starts
};

// The cache directory the options name.
std::string rtl_cache_dir(const RtlCacheOptions &o);

// The signal (SIGINT, SIGTERM, SIGHUP) that stopped a build or an area
// synthesis of this process, 0 if none did. While verilator, make or yosys
// runs (in a process group of its own) such a signal ends that group, the
// staging folder is removed and the call returns its error naming the
// signal; the caller exits 128 + the signal.
int rtl_cache_stop_signal();

// A factory for models with parameters `p`: the linked one when `p` is
// builtin_rtl_params(), else the cache's entry, built first if it is
// missing, stale or corrupt. nullptr with `error` set (one line) when the
// build or the load fails. `entry` is set to the library's directory ("" for
// the linked model).
RtlModelFactory rtl_model_factory(const RtlBuildParams &p, const RtlCacheOptions &o, std::string &entry,
                                  std::string &error);

// What the cache holds for `p`, building nothing: false with `error` set
// when the entry cannot be named (no sources, no Verilator). Else `entry`
// is its directory ("" for the linked model) and `state` "" when it is
// built and loads, "missing", or why it is stale or corrupt.
bool rtl_entry_state(const RtlBuildParams &p, const RtlCacheOptions &o, std::string &entry, std::string &state,
                     std::string &error);

// The area of the traversal engine a configuration runs on, from yosys's
// generic cells: rt_trav_core with NumSlots, StackDepth, BoxUnits, TriUnits
// and SlotStats (mimd, stencil), or rt_packet_core with NumPackets
// (PacketSlots), BoxLanes, TriLanes and StackDepth (packet:W), each set
// with chparam, synthesised as a hierarchy (synth: each module once, counted
// per instance, as tests/area.sh does). Computed once per
// parameters, RTL and yosys version into the cache beside the RTL builds
// (area-<engine>-<parameters>-<hash>, its .lock and .log), under the same
// lock discipline. docs/platform.md, "Area per configuration".
struct RtlArea {
    std::string engine;    // "rt_trav_core" or "rt_packet_core"
    std::string params;    // its parameters as chparam sets them: "NumSlots=2 ..."
    uint64_t cells = 0;    // yosys generic cells
    uint64_t flops = 0;    // of which flip-flops ($_*DFF*_ cells)
    double seconds = 0;    // how long yosys took (when it ran)
    bool reused = false;   // read from the cache, yosys not run
};

// `packet`: the configuration runs packet:W (the packet engine). false with
// `error` set (one line: the parameters and the log, or why yosys could not
// start) when yosys fails; nothing is cached then. `entry` is the cached
// file's path.
bool rtl_area(const RtlBuildParams &p, bool packet, const RtlCacheOptions &o, RtlArea &area, std::string &entry,
              std::string &error);

}  // namespace rtsim

#endif
