// rt_cli.h - the rtsim command line.
//
//   rtsim [OPTION]...   (GNU long options; a value as --opt VALUE or --opt=VALUE;
//                        unambiguous abbreviations accepted; -h, -V, -q short forms)
//
//   --scene FILE              scene file (must exist and be readable)
//   --res WxH                 image size; sets render.res
//   --spp N                   samples per pixel; sets render.spp
//   --seed N                  random seed; sets render.seed
//   --out DIR                 output directory, created like mkdir -p
//   --config FILE[:PRESET]    load a preset (default preset "default"; empty
//                             FILE = CliOptions::presets_path); repeatable,
//                             applied in order
//   --set NAME=VALUE          set one parameter; repeatable
//   --engine rtl|golden       traversal engine
//   --traversal SCHEME        full-stack | short-stack[:K] | restart-trail |
//                             parent-backtrack; sets accel.traversal (and
//                             accel.short_stack_k when :K is given, K = 1..8)
//   --exec mimd|packet:W|stencil  execution scheme, W = 4, 8, 16; sets
//                             accel.exec (simd:W is not implemented yet)
//   --bvh 2|4                 BVH arity; sets accel.bvh
//   --max-cycles N            sets sim.max_cycles (0 = no limit)
//   --trace FILE.fst          waveform trace (name must end in .fst, its
//                             directory must exist once --out is created)
//   --trace-window A:B        trace cycles [A, B) only, A < B; needs --trace
//   --dump-hits FILE          every ray of --dump-kinds with its hit record,
//                             streamed to FILE (format: rt_hit_dump.h)
//   --dump-kinds LIST         camera,extend,shadow or a subset (default all
//                             three); needs --dump-hits
//   --dump-geometry FILE      the scene's triangles as loaded, in scene order
//                             (name must end in .obj or .ply)
//   --write-scene-block FILE  also write device memory [0, heap) (the
//                             firmware's input) to FILE (CPU calibration)
//   --check                   compare against the golden model
//   --quiet                   no progress output
//   --help, --version
//
// Precedence of parameter values: defaults < every --config (in order) <
// every --set and parameter flag (--res, --spp, --seed, --traversal,
// --exec, --bvh, --max-cycles) in command-line order; the later of two
// options wins. Sources recorded in Params: "preset:NAME", "--set", or the
// flag name ("--spp").
//
// --help and --version stop the parsing where they appear: later
// arguments are not looked at, earlier ones must be valid.
//
// Errors: ONE line, no trailing newline, "rtsim: " + the flag as
// "--flag VALUE" (canonical name, whatever the spelling) + ": " + problem:
//   rtsim: unknown option --quite (did you mean --quiet?)
//   rtsim: unknown option --cache.ways (use --set cache.ways=4)
//   rtsim: option --s is ambiguous (--scene, --seed, --set, --spp)
//   rtsim: --scene: missing value
//   rtsim: --check: takes no value
//   rtsim: unexpected argument foo
//   rtsim: --res 128by128: expected WxH with positive integers
//   rtsim: --spp 0: out of range (1..65536)
//   rtsim: --set cache.ways=abc: not an integer
//   rtsim: --set cache.wayz=4: unknown parameter (did you mean cache.ways?)
//   rtsim: --exec simd:8: not implemented yet (mimd, packet:W and stencil are)
//   rtsim: --out /proc/x: cannot create directory: No such file or directory
//   rtsim: --scene x.obj: cannot open: No such file or directory
//   rtsim: --scene /dev/zero: not a regular file (a character device)
//   rtsim: --trace-window 10:20: needs --trace FILE.fst
//   rtsim: --dump-kinds camera,bounce: unknown ray kind bounce (expected camera, extend or shadow)
//   rtsim: --dump-kinds shadow: needs --dump-hits FILE
//   rtsim: --dump-geometry g.stl: expected a file name ending in .obj or .ply
//   rtsim: --dump-hits /nonexistent/h.rthd: directory /nonexistent: No such file or directory
// and the --config errors of Params::load_preset().
#ifndef RT_CLI_H
#define RT_CLI_H

#include <cstdint>
#include <string>
#include <vector>

#include "rt_params.h"

namespace rtsim {

// "rtsim VERSION (source ID)", printed by --version and kept in config.json;
// the build may define RTSIM_VERSION and defines RTSIM_SOURCE_ID (git describe).
const char *rtsim_version();

struct CliOptions {
    std::string scene;                 // --scene, "" when not given
    int width = 128, height = 128;     // render.res after all parameters
    std::string out_dir = "out";       // --out (exists and is writable after parse_cli)
    std::vector<std::string> configs;  // every --config, as given
    std::vector<std::string> sets;     // every --set, as given
    std::string engine = "rtl";        // --engine: "rtl" or "golden"
    std::string trace;                 // --trace, "" = no trace
    bool trace_window = false;         // --trace-window given
    uint64_t trace_begin = 0, trace_end = 0; // its A and B
    std::string dump_hits;             // --dump-hits, "" = no hit dump
    uint32_t dump_kinds = 7;           // --dump-kinds as a mask: bit k = rt_hit_dump.h's kind k
    std::string dump_kinds_text;       // --dump-kinds as given, "" when not given
    std::string dump_geometry;         // --dump-geometry, "" = none
    std::string scene_block;           // --write-scene-block, "" = none
    bool check = false;
    bool quiet = false;
    bool help = false;                 // caller prints cli_help() and exits 0
    bool version = false;              // caller prints rtsim_version() and exits 0
    std::vector<std::string> argv;     // the whole command line

    // Input, kept by parse_cli(): the presets file of `--config :PRESET`.
    std::string presets_path = kDefaultPresetsPath;
};

// Parses argv[0..argc). `params` must hold the registered parameters; when
// it is empty, register_default_params() is called on it first.
// Returns 0 on success: `out` and `params` hold the result (when out.help
// or out.version is set nothing past that flag was parsed, no preset was
// loaded and --out was not created). Returns 2 on a bad command line: `err`
// is the one-line message, `out` and `params` are unchanged.
// Not thread-safe (getopt_long state).
// make_out = false checks the command line without making --out (a sweep
// checking its points): a --out that could be made passes, and the output
// files, which would go into it, are checked only when it exists.
int parse_cli(int argc, char **argv, CliOptions &out, Params &params, std::string &err, bool make_out = true);

// --help text: usage, every option with its default, every parameter with
// its default, unit, range and description (from `params`).
std::string cli_help(const Params &params);

// The first option of `opt` that names one output file for the run
// (--trace, --dump-hits, --dump-geometry), "" when none: rtsim compare and
// sweep refuse them, as their runs would all write that one file.
std::string single_run_output(const CliOptions &opt);

// The file `path` names, as one string that two names of one file share: the
// real path of its deepest existing ancestor, then the components below it
// with "." and ".." taken lexically (rtsim's outputs, a sweep's folder).
std::string file_key(const std::string &path);

// "" when the execution scheme, its lanes, its units and the traversal
// scheme go together, else the one-line error (rtsim: ...): the units
// (accel.box_units, accel.tri_units) at most accel.slots, and 1 under
// packet:W, whose one box and one triangle unit are as wide as its lanes.
std::string exec_conflict(const Params &params);

// exec_conflict's error, else "" unless the RTL engine is given lanes
// outside packets: the RTL's lanes are its packet engine's (MODE exec 1),
// mimd and the stencil issue one ray per unit, so accel.box_lanes or
// accel.tri_lanes other than 1 there is the one-line error (the golden
// engine models lanes under any scheme).
std::string engine_conflict(const Params &params, const std::string &engine);

// The parameters only the RTL engine's timing reads (the accelerator's slots,
// units and clock, the cache, DRAM, the stencil's pass switch, the slot-cycle
// counters and the timeline's sampling): the golden engine is untimed and
// ignores them.
bool timing_only(const std::string &key);
// The timing-only parameters `params` has from a flag, --set or a preset
// rather than their defaults, "KEY=VALUE" each (a golden run names them in
// one warning line).
std::vector<std::string> timing_params_set(const Params &params);

// config.json: Params::to_json() plus a "run" object with the command line
// (argv), scene, engine, out, configs, trace, trace_window ([A, B] or
// null), dump_hits, dump_kinds, dump_geometry, check and quiet, and an "effective" object with every parameter
// that another setting switches off (effective_bool()), as the run uses it:
//   "effective": {"render.mis": {"value": false, "because": "render.nee=false"}}
// ({} when there is none; "params" keeps the value as set).
std::string config_json(const CliOptions &opt, const Params &params);
// Writes config_json() to OUT/config.json atomically; "" or the error line.
std::string write_config_json(const CliOptions &opt, const Params &params);

} // namespace rtsim

#endif
