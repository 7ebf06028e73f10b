// rt_cli.cpp - the rtsim command line (see rt_cli.h).
#include "rt_cli.h"

#include "rt_codes.h"
#include "rt_exec.h"
#include "rt_hit_dump.h"
#include "rt_message.h"
#include "rt_read_file.h"
#include "rt_stats.h"
#include "rt_trav.h"

#include <cjson/cJSON.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <fcntl.h>
#include <getopt.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef RTSIM_VERSION
#define RTSIM_VERSION "0.1.0-dev"
#endif
// The source tree's commit, set by the Makefile (git describe)
#ifndef RTSIM_SOURCE_ID
#define RTSIM_SOURCE_ID "unknown"
#endif

namespace rtsim {

const char *rtsim_version()
{
    return "rtsim " RTSIM_VERSION " (source " RTSIM_SOURCE_ID ")";
}

namespace {

enum OptId {
    O_HELP = 'h',
    O_VERSION = 'V',
    O_QUIET = 'q',
    O_SCENE = 256,
    O_RES,
    O_SPP,
    O_SEED,
    O_OUT,
    O_CONFIG,
    O_SET,
    O_ENGINE,
    O_TRAVERSAL,
    O_EXEC,
    O_BVH,
    O_MAX_CYCLES,
    O_TRACE,
    O_SCENE_BLOCK,
    O_TRACE_WINDOW,
    O_CHECK,
    O_CHECKPOINT,
    O_DUMP_HITS,
    O_DUMP_KINDS,
    O_DUMP_GEOMETRY,
};

struct OptSpec {
    const char *name;
    int id;
    const char *metavar; // nullptr: no value
    const char *param;   // parameter whose default is the option's default, or nullptr
    const char *deflt;   // default text when param is nullptr
    const char *help;
};

const OptSpec kOpts[] = {
    {"scene", O_SCENE, "FILE", nullptr, "none", "scene file to render"},
    {"res", O_RES, "WxH", "render.res", nullptr, "image resolution; sets render.res"},
    {"spp", O_SPP, "N", "render.spp", nullptr, "samples per pixel; sets render.spp"},
    {"seed", O_SEED, "N", "render.seed", nullptr, "random seed; sets render.seed"},
    {"checkpoint-every", O_CHECKPOINT, "N", "render.checkpoint_every", nullptr,
     "write the images every N passes, 0 = only at the end; sets render.checkpoint_every"},
    {"out", O_OUT, "DIR", nullptr, "out", "output directory, created if missing"},
    {"config", O_CONFIG, "FILE[:PRESET]", nullptr, "none",
     "load PRESET (default: default) of a JSON presets file (empty FILE: sim/configs/presets.json); repeatable"},
    {"set", O_SET, "NAME=VALUE", nullptr, "none", "set a parameter (below); repeatable; wins over --config"},
    {"engine", O_ENGINE, "rtl|golden", nullptr, "rtl", "traversal engine: RTL core or golden C model"},
    {"traversal", O_TRAVERSAL, "SCHEME", "accel.traversal", nullptr,
     "traversal scheme, a value of accel.traversal (below); short-stack:K also sets accel.short_stack_k = K"},
    {"exec", O_EXEC, "mimd|packet:W|stencil|simd:W", "accel.exec", nullptr,
     "execution scheme: mimd | packet:W (W = 4, 8, 16) | stencil | simd:W[:while-while|:if-if][+persistent] "
     "(W = 4, 8, 16, 32 lanes in lockstep); sets accel.exec (mimd, the stencil and simd "
     "share accel.box_units/tri_units; packet:W's units are its lanes, accel.box_lanes/tri_lanes)"},
    {"bvh", O_BVH, "2|4", "accel.bvh", nullptr, "BVH arity; sets accel.bvh"},
    {"max-cycles", O_MAX_CYCLES, "N", "sim.max_cycles", nullptr, "stop after N cycles, 0 = no limit; sets sim.max_cycles"},
    {"trace", O_TRACE, "FILE.fst", nullptr, "none", "write an FST waveform trace"},
    {"trace-window", O_TRACE_WINDOW, "A:B", nullptr, "whole run", "trace cycles A to B only (A < B); needs --trace"},
    {"dump-hits", O_DUMP_HITS, "FILE", nullptr, "none",
     "write every ray of --dump-kinds and its hit record to FILE (binary, docs/reports.md)"},
    {"dump-kinds", O_DUMP_KINDS, "LIST", nullptr, "camera,extend,shadow",
     "the ray kinds --dump-hits writes: camera, extend (bounce 1 and up), shadow"},
    {"dump-geometry", O_DUMP_GEOMETRY, "FILE.obj|.ply", nullptr, "none",
     "write the scene's triangles as loaded, in the order hits name them"},
    {"write-scene-block", O_SCENE_BLOCK, "FILE", nullptr, "none",
     "also write device memory up to the firmware's heap (its input) to FILE, for the CPU calibration"},
    {"check", O_CHECK, nullptr, nullptr, "off", "check every result against the golden model"},
    {"quiet", O_QUIET, nullptr, nullptr, "off", "no progress output (-q)"},
    {"help", O_HELP, nullptr, nullptr, nullptr, "print this help and exit (-h)"},
    {"version", O_VERSION, nullptr, nullptr, nullptr, "print the version and exit (-V)"},
};
const size_t kNumOpts = sizeof kOpts / sizeof kOpts[0];

const OptSpec *spec_by_id(int id)
{
    for (const OptSpec &o : kOpts)
        if (o.id == id) return &o;
    return nullptr;
}

// A parameter change, applied after every --config.
struct Op {
    std::string flag;   // "--spp 4", for messages
    std::string name;   // parameter
    std::string value;
    std::string source; // "--set", "--spp"
};

std::string errno_text(int e)
{
    return std::strerror(e);
}

// mkdir -p; "" or the reason.
std::string make_dirs(const std::string &dir)
{
    std::string cur;
    size_t pos = 0;
    while (pos <= dir.size()) {
        size_t slash = dir.find('/', pos);
        if (slash == std::string::npos) slash = dir.size();
        cur = dir.substr(0, slash);
        pos = slash + 1;
        if (cur.empty() || cur == "." || cur == ".." || cur.back() == '/') continue;
        if (::mkdir(cur.c_str(), 0777) != 0) {
            int e = errno;
            struct stat st;
            if (e == EEXIST && ::stat(cur.c_str(), &st) == 0) {
                if (!S_ISDIR(st.st_mode)) return "cannot create directory: " + errno_text(ENOTDIR);
                continue;
            }
            return "cannot create directory: " + errno_text(e);
        }
    }
    return "";
}

// make_dirs(dir)'s answer without making anything: "" when dir is a
// writable directory or could be made (its deepest existing ancestor a
// writable directory), else the problem as make_dirs words it.
std::string check_dirs(const std::string &dir)
{
    std::string cur, last = ".";
    for (size_t pos = 0; pos <= dir.size();) {
        size_t slash = dir.find('/', pos);
        if (slash == std::string::npos) slash = dir.size();
        cur = dir.substr(0, slash);
        pos = slash + 1;
        if (cur.empty() || cur.back() == '/') {
            if (cur == "/" || (cur.empty() && slash == 0)) last = "/";
            continue;
        }
        struct stat st;
        if (::stat(cur.c_str(), &st) != 0) {
            if (errno != ENOENT) return "cannot create directory: " + errno_text(errno);
            if (::access(last.c_str(), W_OK | X_OK) != 0) return "cannot create directory: " + errno_text(errno);
            return "";
        }
        if (!S_ISDIR(st.st_mode)) return "cannot create directory: " + errno_text(ENOTDIR);
        last = cur;
    }
    return "";
}

std::string parent_dir(const std::string &path)
{
    size_t slash = path.rfind('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

bool ends_with(const std::string &s, const std::string &suf)
{
    return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
}

bool starts_with(const std::string &s, const std::string &pre)
{
    return s.compare(0, pre.size(), pre) == 0;
}

std::string json_str(const std::string &s)
{
    cJSON *j = cJSON_CreateString(s.c_str());
    char *t = cJSON_PrintUnformatted(j);
    std::string r = t ? t : "\"\"";
    cJSON_free(t);
    cJSON_Delete(j);
    return r;
}

// Ray kinds from "camera,extend,shadow" (a non-empty subset, any order)
// into a bit mask (bit k = rt_hit_dump.h's kind k); "" or the problem.
std::string parse_dump_kinds(const std::string &list, uint32_t &mask)
{
    uint32_t m = 0;
    size_t at = 0;
    while (true) {
        const size_t comma = list.find(',', at);
        const std::string k = list.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        uint32_t i = 0;
        while (i < RT_HIT_DUMP_KINDS && k != rt_hit_dump_kind_name(i))
            i++;
        if (i == RT_HIT_DUMP_KINDS)
            return (k.empty() ? std::string("an empty ray kind") : "unknown ray kind " + k) +
                   " (expected camera, extend or shadow)";
        m |= 1u << i;
        if (comma == std::string::npos)
            break;
        at = comma + 1;
    }
    mask = m;
    return "";
}

// The files a run writes into its output directory (rtsim_main.cpp,
// rt_report.cpp, rt_image.cpp; heat_<counter>.png are the heatmaps): no other
// output of the run may take one of these names there.
bool is_run_file_name(const std::string &name)
{
    static const char *const kNames[] = {"config.json", "heatmaps.exr", "image.exr", "image.png",
                                         "report.html", "stats.json",   "stats.txt", "timeline.csv"};
    for (const char *n : kNames)
        if (name == n)
            return true;
    return starts_with(name, "heat_") && ends_with(name, ".png");
}

}  // namespace

// The file `path` names, as one string two outputs can be compared by: the
// real path of its deepest existing ancestor (symbolic links and ".."
// resolved there), then the components below it, "." and ".." taken
// lexically (they do not exist yet).
std::string file_key(const std::string &path)
{
    std::string abs = path;
    if (abs.empty() || abs[0] != '/') {
        char cwd[4096];
        abs = std::string(::getcwd(cwd, sizeof cwd) ? cwd : ".") + "/" + abs;
    }
    std::vector<std::string> parts;   // abs's components
    for (size_t i = 0; i < abs.size();) {
        size_t j = abs.find('/', i);
        if (j == std::string::npos) j = abs.size();
        if (j > i) parts.push_back(abs.substr(i, j - i));
        i = j + 1;
    }
    for (size_t n = parts.size(); ; n--) {
        std::string prefix;
        for (size_t k = 0; k < n; k++) prefix += "/" + parts[k];
        char real[PATH_MAX];
        if (::realpath(prefix.empty() ? "/" : prefix.c_str(), real)) {
            std::vector<std::string> below;
            for (size_t k = n; k < parts.size(); k++) {
                if (parts[k] == "..") {
                    if (!below.empty()) below.pop_back();
                } else if (parts[k] != ".") {
                    below.push_back(parts[k]);
                }
            }
            std::string key = std::strcmp(real, "/") == 0 ? "" : real;
            for (const std::string &b : below) key += "/" + b;
            return key.empty() ? "/" : key;
        }
        if (n == 0) return abs;
    }
}

namespace {

// An output file the run will write (--trace, --dump-hits, --dump-geometry):
// its directory exists and is writable, and an existing path is a regular
// file the run may replace. "" or the problem.
std::string check_output_path(const std::string &path)
{
    struct stat st;
    const std::string dir = parent_dir(path);
    if (::stat(dir.c_str(), &st) != 0)
        return "directory " + dir + ": " + errno_text(errno);
    if (!S_ISDIR(st.st_mode))
        return dir + " is not a directory";
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        return "directory " + dir + " not writable: " + errno_text(errno);
    if (::stat(path.c_str(), &st) == 0 && (!S_ISREG(st.st_mode) || ::access(path.c_str(), W_OK) != 0))
        return S_ISREG(st.st_mode) ? "not writable: " + errno_text(errno) : std::string("not a regular file");
    return "";
}

std::string unknown_option(const std::string &arg)
{
    std::string name = arg;
    size_t eq = name.find('=');
    if (eq != std::string::npos) name = name.substr(0, eq);
    std::string bare = starts_with(name, "--") ? name.substr(2) : name;
    // Prefix of several options: ambiguous abbreviation.
    if (starts_with(name, "--") && !bare.empty()) {
        std::vector<std::string> hits;
        for (const OptSpec &o : kOpts)
            if (starts_with(o.name, bare)) hits.push_back(std::string("--") + o.name);
        if (hits.size() > 1) {
            std::string l;
            for (size_t k = 0; k < hits.size(); k++) l += (k ? ", " : "") + hits[k];
            return "rtsim: option " + name + " is ambiguous (" + l + ")";
        }
    }
    std::string msg = "rtsim: unknown option " + name;
    // A parameter given as a flag: point at --set.
    Params defaults;
    register_default_params(defaults);
    if (defaults.has(bare)) {
        std::string v = eq != std::string::npos ? arg.substr(eq + 1) : "VALUE";
        return msg + " (use --set " + bare + "=" + v + ")";
    }
    std::string best;
    size_t best_d = 3;
    for (const OptSpec &o : kOpts) {
        size_t d = edit_distance(bare, o.name);
        if (d < best_d) { best_d = d; best = o.name; }
    }
    if (!best.empty()) msg += " (did you mean --" + best + "?)";
    return msg;
}

} // namespace

int parse_cli(int argc, char **argv, CliOptions &out, Params &params, std::string &err, bool make_out)
{
    err.clear();
    CliOptions o;
    o.presets_path = out.presets_path;
    for (int k = 0; k < argc; k++) o.argv.push_back(argv[k] ? argv[k] : "");
    Params work = params;
    if (work.all().empty()) register_default_params(work);

    std::vector<option> longs;
    for (const OptSpec &s : kOpts)
        longs.push_back(option{s.name, s.metavar ? required_argument : no_argument, nullptr, s.id});
    longs.push_back(option{nullptr, 0, nullptr, 0});

    std::vector<Op> ops;
    auto fail = [&](const std::string &m) {
        err = message_line(m);   // a flag's text of great length shortened
        return 2;
    };

    opterr = 0;
    optind = 0; // glibc: full re-initialisation
    bool stop = false;
    while (!stop) {
        int idx = -1;
        int c = getopt_long(argc, argv, "-:hVq", longs.data(), &idx);
        if (c == -1) break;
        if (c == 1) return fail(std::string("rtsim: unexpected argument ") + optarg);
        if (c == '?') {
            const OptSpec *s = optopt ? spec_by_id(optopt) : nullptr;
            if (s && !s->metavar) return fail(std::string("rtsim: --") + s->name + ": takes no value");
            if (optopt && !s) return fail(std::string("rtsim: unknown option -") + (char)optopt);
            return fail(unknown_option(argv[optind - 1]));
        }
        if (c == ':') {
            const OptSpec *s = spec_by_id(optopt);
            return fail(std::string("rtsim: --") + (s ? s->name : "?") + ": missing value");
        }
        const OptSpec *s = spec_by_id(c);
        if (!s) return fail("rtsim: internal error: unhandled option");
        std::string val;
        if (s->metavar) {
            val = optarg ? optarg : "";
            bool detached = optarg == argv[optind - 1];
            if (val.empty() || (detached && starts_with(val, "--")))
                return fail(std::string("rtsim: --") + s->name + ": missing value");
        }
        const std::string flag = std::string("--") + s->name;
        const std::string fv = flag + " " + val;
        auto param_op = [&](const char *pname, const std::string &v) -> std::string {
            std::string problem = work.check_text(pname, v);
            if (!problem.empty()) return "rtsim: " + fv + ": " + problem;
            ops.push_back(Op{fv, pname, v, flag});
            return "";
        };
        std::string e;
        switch (c) {
        case O_SCENE: o.scene = val; break;
        case O_RES: e = param_op("render.res", val); break;
        case O_SPP: e = param_op("render.spp", val); break;
        case O_SEED: e = param_op("render.seed", val); break;
        case O_CHECKPOINT: e = param_op("render.checkpoint_every", val); break;
        case O_BVH: e = param_op("accel.bvh", val); break;
        case O_MAX_CYCLES: e = param_op("sim.max_cycles", val); break;
        case O_OUT: o.out_dir = val; break;
        case O_CONFIG: o.configs.push_back(val); break;
        case O_SET: {
            e = work.check_assignment(val);
            if (e.empty()) {
                size_t eq = val.find('=');
                ops.push_back(Op{fv, val.substr(0, eq), val.substr(eq + 1), "--set"});
                o.sets.push_back(val);
            }
            break;
        }
        case O_ENGINE:
            if (!engine_codes().has(val)) e = "rtsim: " + fv + ": expected " + engine_codes().choices_prose();
            else o.engine = val;
            break;
        case O_TRAVERSAL: {
            size_t colon = val.find(':');
            std::string scheme = val.substr(0, colon);
            const CodeTable &schemes = traversal_codes();
            const char *short_stack = schemes.name_of(RT_TRAV_SHORT_STACK);
            if (!schemes.has(scheme)) {
                std::string list;
                for (size_t i = 0; i < schemes.entries().size(); i++) {
                    const NamedCode &s = schemes.entries()[i];
                    list += std::string(i == 0 ? "" : i + 1 == schemes.entries().size() ? " or " : ", ") + s.name +
                            (s.code == RT_TRAV_SHORT_STACK ? ":K" : "");
                }
                e = "rtsim: " + fv + ": expected " + list;
            } else if (colon != std::string::npos && scheme != short_stack) {
                e = "rtsim: " + fv + ": only " + short_stack + " takes :K";
            } else if (colon != std::string::npos) {
                std::string k = val.substr(colon + 1);
                int64_t kv;
                if (!parse_int64(k, kv)) {
                    e = "rtsim: " + fv + ": K is not an integer";
                } else {
                    std::string problem = work.check_text("accel.short_stack_k", k);
                    if (!problem.empty()) e = "rtsim: " + fv + ": K " + problem;
                }
                if (e.empty()) {
                    ops.push_back(Op{fv, "accel.traversal", scheme, flag});
                    ops.push_back(Op{fv, "accel.short_stack_k", k, flag});
                }
            } else {
                ops.push_back(Op{fv, "accel.traversal", scheme, flag});
            }
            break;
        }
        case O_EXEC: {
            std::string head = val.substr(0, val.find(':'));
            const std::string name = exec_canonical(val);
            if (exec_codes().has(name))
                e = param_op("accel.exec", name);
            else if (head == "packet")
                e = "rtsim: " + fv + ": expected packet:4, packet:8 or packet:16";
            else if (head == "simd" && val.find("+speculative") != std::string::npos)
                e = "rtsim: " + fv + ": +speculative is not implemented yet (simd:W[:while-while|:if-if]"
                    "[+persistent] are)";
            else if (head == "simd")
                e = "rtsim: " + fv + ": expected simd:W[:while-while|:if-if][+persistent] with W = 4, 8, 16 "
                    "or 32";
            else
                e = "rtsim: " + fv + ": expected mimd, packet:W, stencil or simd:W[:while-while|:if-if]"
                    "[+persistent]";
            break;
        }
        case O_TRACE:
            if (!ends_with(val, ".fst") || val.size() == 4 || ends_with(val, "/.fst"))
                e = "rtsim: " + fv + ": expected a file name ending in .fst";
            else
                o.trace = val;
            break;
        case O_TRACE_WINDOW: {
            size_t colon = val.find(':');
            int64_t a = -1, b = -1;
            if (colon == std::string::npos || !parse_int64(val.substr(0, colon), a) ||
                !parse_int64(val.substr(colon + 1), b) || a < 0 || b < 0 ||
                val[0] == '+' || val[colon + 1] == '+') {
                e = "rtsim: " + fv + ": expected A:B with non-negative integers";
            } else if (a >= b) {
                e = "rtsim: " + fv + ": A must be less than B";
            } else {
                o.trace_window = true;
                o.trace_begin = (uint64_t)a;
                o.trace_end = (uint64_t)b;
            }
            break;
        }
        case O_DUMP_HITS:
            if (ends_with(val, "/"))
                e = "rtsim: " + fv + ": expected a file name";
            else
                o.dump_hits = val;
            break;
        case O_DUMP_KINDS: {
            std::string problem = parse_dump_kinds(val, o.dump_kinds);
            if (!problem.empty())
                e = "rtsim: " + fv + ": " + problem;
            o.dump_kinds_text = val;
            break;
        }
        case O_DUMP_GEOMETRY:
            if (!(ends_with(val, ".obj") || ends_with(val, ".ply")) || val.size() == 4 ||
                ends_with(val, "/.obj") || ends_with(val, "/.ply"))
                e = "rtsim: " + fv + ": expected a file name ending in .obj or .ply";
            else
                o.dump_geometry = val;
            break;
        case O_SCENE_BLOCK:
            if (val.empty())
                e = "rtsim: " + fv + ": expected a file name";
            else
                o.scene_block = val;
            break;
        case O_CHECK: o.check = true; break;
        case O_QUIET: o.quiet = true; break;
        case O_HELP: o.help = true; stop = true; break;
        case O_VERSION: o.version = true; stop = true; break;
        default: e = "rtsim: internal error: unhandled option"; break;
        }
        if (!e.empty()) return fail(e);
    }

    if (!stop && optind < argc) // after "--"
        return fail(std::string("rtsim: unexpected argument ") + argv[optind]);

    if (o.help || o.version) {
        out = o;
        return 0;
    }

    // Cross-option checks.
    if (o.trace_window && o.trace.empty())
        return fail("rtsim: --trace-window " + std::to_string(o.trace_begin) + ":" +
                    std::to_string(o.trace_end) + ": needs --trace FILE.fst");
    if (!o.dump_kinds_text.empty() && o.dump_hits.empty())
        return fail("rtsim: --dump-kinds " + o.dump_kinds_text + ": needs --dump-hits FILE");
    if (!o.scene.empty()) {
        // The loader's own checks, without its limit (it reports that).
        const std::string problem = check_regular_file(o.scene, UINT64_MAX);
        if (!problem.empty()) return fail("rtsim: --scene " + o.scene + ": " + problem);
    }

    // Presets, then every parameter option in command-line order.
    for (const std::string &spec : o.configs) {
        std::string file, preset;
        Params::split_config_spec(spec, o.presets_path, file, preset);
        std::string e = work.load_preset(file, preset, spec);
        if (!e.empty()) return fail(e);
    }
    for (const Op &op : ops) {
        std::string problem = work.set_text(op.name, op.value, op.source);
        if (!problem.empty()) return fail("rtsim: " + op.flag + ": " + problem);
    }
    parse_resolution(work.get_string("render.res"), o.width, o.height);

    // No two outputs of the run share a file, checked before anything is made.
    {
        const std::string out_key = file_key(o.out_dir);
        std::vector<std::pair<std::string, std::string>> seen;   // flag and path of each output
        for (const auto &f : {std::make_pair("--trace", &o.trace), std::make_pair("--dump-hits", &o.dump_hits),
                              std::make_pair("--dump-geometry", &o.dump_geometry)}) {
            if (f.second->empty()) continue;
            const std::string key = file_key(*f.second);
            for (const auto &[flag, path] : seen)
                if (file_key(path) == key)
                    return fail("rtsim: " + flag + " " + path + " and " + f.first + " " + *f.second +
                                " name one file (each output needs its own)");
            const size_t slash = key.rfind('/');
            if (key.substr(0, slash == 0 ? 1 : slash) == out_key && is_run_file_name(key.substr(slash + 1)))
                return fail(std::string("rtsim: ") + f.first + " " + *f.second + ": the run writes its own " +
                            key.substr(slash + 1) + " in --out " + o.out_dir + " (each output needs its own file)");
            seen.emplace_back(f.first, *f.second);
        }
    }

    // Output directory last, so a bad command line creates nothing.
    std::string problem = make_out ? make_dirs(o.out_dir) : check_dirs(o.out_dir);
    if (!problem.empty()) return fail("rtsim: --out " + o.out_dir + ": " + problem);
    struct stat st;
    const bool out_exists = ::stat(o.out_dir.c_str(), &st) == 0;
    if (!make_out && !out_exists) {   // it could be made: the checks below need it
        out = o;
        params = work;
        return 0;
    }
    if (!out_exists)
        return fail("rtsim: --out " + o.out_dir + ": " + errno_text(errno));
    if (!S_ISDIR(st.st_mode)) return fail("rtsim: --out " + o.out_dir + ": not a directory");
    if (::access(o.out_dir.c_str(), W_OK | X_OK) != 0)
        return fail("rtsim: --out " + o.out_dir + ": not writable: " + errno_text(errno));

    // The output files may go into the output directory, so they are checked after.
    for (const auto &f : {std::make_pair("--trace", &o.trace), std::make_pair("--dump-hits", &o.dump_hits),
                          std::make_pair("--dump-geometry", &o.dump_geometry)})
        if (!f.second->empty()) {
            const std::string problem = check_output_path(*f.second);
            if (!problem.empty()) return fail(std::string("rtsim: ") + f.first + " " + *f.second + ": " + problem);
        }

    out = o;
    params = work;
    return 0;
}

std::string single_run_output(const CliOptions &opt)
{
    return !opt.trace.empty() ? "--trace" : !opt.dump_hits.empty() ? "--dump-hits"
         : !opt.dump_geometry.empty() ? "--dump-geometry" : "";
}

std::string exec_conflict(const Params &params)
{
    const std::string exec = params.get_string("accel.exec");
    const int64_t w = packet_width_of(param_code(params, exec_codes()));
    for (const char *key : {"accel.box_lanes", "accel.tri_lanes"}) {
        const int64_t l = params.get_int(key);
        const std::string set = "rtsim: --set " + std::string(key) + "=" + std::to_string(l);
        if (l & (l - 1))
            return set + ": not a power of two";
        if (w > 1 && w % l != 0)
            return set + ": does not divide the packet width of --exec " + exec;
    }
    // Units are the slot array's (mimd, stencil); a packet's lanes are its units.
    const int64_t slots = params.get_int("accel.slots");
    if (const int64_t sw = simd_width_of(param_code(params, exec_codes())); sw && slots % sw != 0)
        return "rtsim: --exec " + exec + ": accel.slots=" + std::to_string(slots) + " does not form groups of " +
               std::to_string(sw) + " lanes (set accel.slots to a multiple of " + std::to_string(sw) + ")";
    for (const char *key : {"accel.box_units", "accel.tri_units"}) {
        const int64_t u = params.get_int(key);
        const std::string set = "rtsim: --set " + std::string(key) + "=" + std::to_string(u);
        if (u > slots)
            return set + ": more units than accel.slots=" + std::to_string(slots) +
                   " (a unit serves one slot at a time)";
        if (w > 1 && u != 1)
            return set + ": --exec " + exec + " has one box and one triangle unit, its lanes (set "
                   "accel.box_lanes and accel.tri_lanes); units are the slot array's (mimd, stencil)";
    }
    if (const uint32_t scheme = param_code(params, traversal_codes()); w > 1 && !rt_exec_packet_scheme_ok(scheme)) {
        std::vector<NamedCode> ok;   // the schemes the C model's packets run
        for (const NamedCode &e : traversal_codes().entries())
            if (rt_exec_packet_scheme_ok(e.code))
                ok.push_back(e);
        return "rtsim: --exec " + exec + " cannot use --traversal " + traversal_codes().name_of(scheme) +
               " (packets run " + CodeTable("accel.traversal", ok).choices_prose() + ")";
    }
    return "";
}

bool timing_only(const std::string &key)
{
    static const char *const kKeys[] = {"accel.slots", "accel.box_units", "accel.tri_units", "accel.packet_slots",
                                        "accel.slot_stats", "accel.pass_switch_cycles", "accel.clock_mhz",
                                        "report.sample_cycles"};
    for (const char *k : kKeys)
        if (key == k)
            return true;
    return starts_with(key, "cache.") || starts_with(key, "dram.");
}

std::vector<std::string> timing_params_set(const Params &params)
{
    std::vector<std::string> v;
    for (const Param &p : params.all())
        if (timing_only(p.name) && params.source(p.name) != "default")
            v.push_back(p.name + "=" + p.value_text());
    return v;
}

std::string engine_conflict(const Params &params, const std::string &engine)
{
    if (std::string e = exec_conflict(params); !e.empty())
        return e;
    const std::string exec = params.get_string("accel.exec");
    if (engine != "rtl" || exec_mode_of(param_code(params, exec_codes())) == RT_MODE_EXEC_PACKET)
        return "";
    for (const char *key : {"accel.box_lanes", "accel.tri_lanes"})
        if (const int64_t l = params.get_int(key); l != 1)
            return "rtsim: --set " + std::string(key) + "=" + std::to_string(l) + ": the RTL's lanes are its "
                   "packet engine's; --exec " + exec + " issues one ray per unit (use --exec packet:W, or "
                   "--engine golden)";
    return "";
}

std::string cli_help(const Params &params_in)
{
    Params defaults;
    const Params *p = &params_in;
    if (p->all().empty()) {
        register_default_params(defaults);
        p = &defaults;
    }
    std::string o;
    o += "Usage: rtsim [OPTION]...\n";
    o += "       rtsim compare --scene S [--traversal A,B,...] [--exec X,Y,...] [--bvh 2,4] "
         "[--vary KEY=V1,V2,...] [--area] [-j N] --out DIR [OPTION]...   (--area: each configuration's yosys "
         "area, minutes the first time)\n";
    o += "       rtsim sweep --scene S [--scene S2 ...] --grid KEY=V1,V2,... [--grid ...] [-j N] "
         "--out DIR [--slurm] [OPTION]...\n";
    o += "       rtsim sweep --collect DIR\n";
    o += "       rtsim rtl-build [--dry-run] [OPTION]...   (the Verilated accelerator for OPTIONs, built "
         "once into the RTL cache)\n";
    o += "       rtsim rtl-build --area [OPTION]...   (the yosys area of the engine OPTIONs run on, computed "
         "once into the RTL cache)\n";
    o += "Cycle-approximate simulator of a ray-traversal accelerator.\n";
    o += "Each VALUE may be given as --opt VALUE or --opt=VALUE.\n\n";
    o += "Options:\n";
    size_t w = 0;
    std::vector<std::string> heads;
    for (const OptSpec &s : kOpts) {
        std::string h = std::string("--") + s.name + (s.metavar ? std::string(" ") + s.metavar : "");
        heads.push_back(h);
        w = std::max(w, h.size());
    }
    for (size_t k = 0; k < kNumOpts; k++) {
        const OptSpec &s = kOpts[k];
        std::string line = "  " + heads[k] + std::string(w - heads[k].size() + 2, ' ') + s.help;
        std::string def;
        if (s.param) {
            const Param *q = p->find(s.param);
            if (q) def = q->default_text();
        } else if (s.deflt) {
            def = s.deflt;
        }
        if (!def.empty()) line += " (default: " + def + ")";
        o += line + "\n";
    }
    o += "\nParameters (--set NAME=VALUE, or a --config preset; --set wins over presets):\n";
    o += p->help_text();
    o += "\nValues come from, in rising precedence: the default, --config presets in order,\n"
         "--set and the parameter options above in command-line order. config.json in the\n"
         "output directory records every effective value and its source.\n";
    o += "\nExit status: 0 on success, 2 on a bad command line.\n";
    return o;
}

std::string config_json(const CliOptions &opt, const Params &params)
{
    auto arr = [](const std::vector<std::string> &v) {
        std::string r = "[";
        for (size_t k = 0; k < v.size(); k++) r += (k ? ", " : "") + json_str(v[k]);
        return r + "]";
    };
    std::string run = "{\n";
    run += "    \"rtsim\": " + json_str(rtsim_version()) + ",\n";
    run += "    \"argv\": " + arr(opt.argv) + ",\n";
    run += "    \"scene\": " + json_str(opt.scene) + ",\n";
    run += "    \"engine\": " + json_str(opt.engine) + ",\n";
    run += "    \"out\": " + json_str(opt.out_dir) + ",\n";
    run += "    \"configs\": " + arr(opt.configs) + ",\n";
    run += "    \"trace\": " + json_str(opt.trace) + ",\n";
    run += "    \"trace_window\": " +
           (opt.trace_window ? "[" + std::to_string(opt.trace_begin) + ", " + std::to_string(opt.trace_end) + "]"
                             : std::string("null")) + ",\n";
    run += "    \"dump_hits\": " + json_str(opt.dump_hits) + ",\n";
    run += "    \"dump_kinds\": " + json_str(opt.dump_hits.empty() ? "" : opt.dump_kinds_text.empty()
                                                                        ? "camera,extend,shadow"
                                                                        : opt.dump_kinds_text) + ",\n";
    run += "    \"dump_geometry\": " + json_str(opt.dump_geometry) + ",\n";
    run += std::string("    \"check\": ") + (opt.check ? "true" : "false") + ",\n";
    run += std::string("    \"quiet\": ") + (opt.quiet ? "true" : "false") + "\n  }";
    // The parameters another setting switched off: what the run used, and why.
    std::string effective = "{";
    for (const Param &p : params.all()) {
        std::string because;
        if (p.type != ParamType::Bool) continue;
        const bool used = effective_bool(params, p.name, &because);
        if (used == (p.i != 0)) continue;
        effective += std::string(effective.size() > 1 ? "," : "") + "\n    " + json_str(p.name) +
                     ": {\"value\": " + (used ? "true" : "false") + ", \"because\": " + json_str(because) + "}";
    }
    effective += effective.size() > 1 ? "\n  }" : "}";
    return params.to_json({{"run", run}, {"effective", effective}});
}

std::string write_config_json(const CliOptions &opt, const Params &params)
{
    return write_text(opt.out_dir + "/config.json", config_json(opt, params));
}

} // namespace rtsim
