// rt_rtl_cache.h - Verilated accelerators for any build parameters, built
// once and cached.
//
// rtsim links the Verilated rt_accel of `make` (the default parameters).
// Any other parameters (accel.slots, accel.stack_onchip above 8,
// accel.packet_slots, accel.box_lanes, accel.tri_lanes, accel.slot_stats)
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

#include <string>

#include "rt_rtl_model.h"

namespace rtsim {

// The parameters of the model linked into this binary.
RtlBuildParams builtin_rtl_params();

struct RtlCacheOptions {
    std::string dir;          // the cache: "" = $RTSIM_CACHE_DIR, $XDG_CACHE_HOME/rtsim, ~/.cache/rtsim
    std::string source_dir;   // the RTL sources: "" = $RTSIM_SOURCE_DIR or the tree rtsim was built in
    bool quiet = false;       // no "building ..." lines on stderr
};

// The cache directory the options name.
std::string rtl_cache_dir(const RtlCacheOptions &o);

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

}  // namespace rtsim

#endif
