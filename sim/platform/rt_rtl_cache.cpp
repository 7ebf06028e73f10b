// rt_rtl_cache.cpp - see rt_rtl_cache.h.
#include "rt_rtl_cache.h"

#include <cerrno>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include "rt_atomic_file.h"
#include "rt_read_file.h"

// Set by the Makefile: the tree rtsim was built in, and the Verilator flags
// and C++ optimisation of its accelerator build, which the cache's builds
// repeat (the default build's -GSlotStats is a parameter here).
#ifndef RTSIM_SOURCE_DIR
#define RTSIM_SOURCE_DIR "."
#endif
#ifndef RTSIM_ACCEL_VFLAGS
#define RTSIM_ACCEL_VFLAGS ""
#endif
#ifndef RTSIM_ACCEL_OPT
#define RTSIM_ACCEL_OPT "-O2"
#endif

extern "C" void rt_rtl_model_params(rtsim::RtlBuildParams *p);

namespace rtsim {

namespace fs = std::filesystem;

std::string RtlBuildParams::verilator_names() const
{
    return "NumSlots=" + std::to_string(slots) + " StackDepth=" + std::to_string(stack_depth) +
           " PacketSlots=" + std::to_string(packet_slots) + " BoxLanes=" + std::to_string(box_lanes) +
           " TriLanes=" + std::to_string(tri_lanes) + " BoxUnits=" + std::to_string(box_units) +
           " TriUnits=" + std::to_string(tri_units) + " SlotStats=" + std::to_string(slot_stats);
}

RtlBuildParams builtin_rtl_params()
{
    RtlBuildParams p;
    rt_rtl_model_params(&p);
    return p;
}

namespace {

const char kLibName[] = "rt_accel_model.so";
const char kManifest[] = "manifest";
const uint64_t kMaxSource = 16u << 20;   // bytes of one RTL source file, at most
const uint64_t kMaxLib = 1u << 30;

// FNV-1a, 64 bits: a cache key and a check of a library's bytes, not a
// defence against anyone.
struct Fnv {
    uint64_t h = 1469598103934665603ull;
    void add(const void *p, size_t n)
    {
        const unsigned char *b = static_cast<const unsigned char *>(p);
        for (size_t i = 0; i < n; i++)
            h = (h ^ b[i]) * 1099511628211ull;
    }
    void add(const std::string &s)
    {
        add(s.data(), s.size());
        add("\0", 1);   // so that ("ab","c") and ("a","bc") differ
    }
};

std::string hex64(uint64_t v)
{
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", (unsigned long long)v);
    return b;
}

std::vector<std::string> words(const std::string &s)
{
    std::vector<std::string> w;
    std::istringstream in(s);
    for (std::string x; in >> x;)
        w.push_back(x);
    return w;
}

// The first line a command prints, "" if it cannot run.
std::string first_line(const char *cmd)
{
    std::string out;
    if (FILE *f = popen(cmd, "r")) {
        char buf[256];
        if (std::fgets(buf, sizeof buf, f))
            out = buf;
        pclose(f);
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r'))
        out.pop_back();
    return out;
}

// The RTL as rt_files.f lists it, relative to the source tree (appended).
std::string rtl_files(const std::string &src, std::vector<std::string> &files)
{
    std::string list;
    std::string e = read_regular_file(src + "/rtl_model/rtl/rt_files.f", kMaxSource, list);
    if (!e.empty())
        return src + "/rtl_model/rtl/rt_files.f: " + e;
    std::istringstream in(list);
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> w = words(line);
        if (!w.empty() && w[0].compare(0, 2, "//") != 0)
            files.push_back(w[0]);
    }
    return "";
}

// The files a build reads, relative to the source tree: the file list, the
// lint waivers, the glue and the RTL.
std::string build_inputs(const std::string &src, std::vector<std::string> &files)
{
    files = {"rtl_model/rtl/rt_files.f", "rtl_model/rtl/lint_waivers.vlt", "sim/platform/rt_rtl_model.h",
             "sim/platform/rt_rtl_model.cpp", "sim/platform/rt_rtl_model.map"};
    return rtl_files(src, files);
}

// Adds each file's name and bytes to `h`: "" or the first that cannot be read.
std::string hash_files(const std::string &src, const std::vector<std::string> &files, Fnv &h)
{
    for (const std::string &f : files) {
        std::string bytes;
        std::string err = read_regular_file(src + "/" + f, kMaxSource, bytes);
        if (!err.empty())
            return src + "/" + f + ": " + err;
        h.add(f);
        h.add(bytes);
    }
    return "";
}

struct Entry {
    std::string src, root;            // the sources it is built from, the cache it is in
    std::string name, dir, key_text;
};

std::string make_entry(const RtlBuildParams &p, const std::string &src, const std::string &root, Entry &e)
{
    std::vector<std::string> files;
    const std::string hint = " (set RTSIM_SOURCE_DIR to rtsim's source tree)";
    std::string err = build_inputs(src, files);
    if (!err.empty())
        return err + hint;
    Fnv h;
    h.add(std::to_string(kRtlModelAbi));
    h.add(p.verilator_names());
    h.add(RTSIM_ACCEL_VFLAGS);
    h.add(RTSIM_ACCEL_OPT);
    const std::string vl = first_line("verilator --version 2>/dev/null");
    if (vl.empty())
        return "cannot run verilator (the RTL for these parameters is built with it)";
    h.add(vl);
    err = hash_files(src, files, h);
    if (!err.empty())
        return err + hint;
    e.src = src;
    e.root = root;
    e.name = "rt_accel-slots" + std::to_string(p.slots) + "-stack" + std::to_string(p.stack_depth) + "-pkt" +
             std::to_string(p.packet_slots) + "-box" + std::to_string(p.box_lanes) + "-tri" +
             std::to_string(p.tri_lanes) + "-boxu" + std::to_string(p.box_units) + "-triu" +
             std::to_string(p.tri_units) + "-stats" + std::to_string(p.slot_stats) + "-" + hex64(h.h);
    e.dir = root + "/" + e.name;
    e.key_text = p.verilator_names() + "\n" + vl + "\n";
    return "";
}

std::string lib_digest(const std::string &path, std::string &digest)
{
    std::string bytes;
    std::string e = read_regular_file(path, kMaxLib, bytes);
    if (!e.empty())
        return e;
    Fnv h;
    h.add(bytes.data(), bytes.size());
    digest = std::to_string(bytes.size()) + " " + hex64(h.h);
    return "";
}

// "" when the entry's library matches its manifest, else why not.
std::string entry_problem(const Entry &e)
{
    std::error_code ec;
    if (!fs::exists(e.dir, ec))
        return "missing";
    std::string manifest, digest;
    std::string err = read_regular_file(e.dir + "/" + kManifest, 1 << 16, manifest);
    if (!err.empty())
        return "manifest: " + err;
    err = lib_digest(e.dir + "/" + kLibName, digest);
    if (!err.empty())
        return std::string(kLibName) + ": " + err;
    if (manifest != e.key_text + "library " + digest + "\n")
        return "the library does not match its manifest";
    return "";
}

// Loads the entry's library: its factory, or nullptr and why.
RtlModelFactory load(const Entry &e, const RtlBuildParams &p, std::string &why)
{
    const std::string lib = e.dir + "/" + kLibName;
    void *h = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *d = dlerror();
        why = std::string("cannot load it: ") + (d ? d : "unknown error");
        return nullptr;
    }
    auto abi = reinterpret_cast<uint32_t (*)()>(dlsym(h, "rt_rtl_model_abi"));
    auto params = reinterpret_cast<void (*)(RtlBuildParams *)>(dlsym(h, "rt_rtl_model_params"));
    auto create = reinterpret_cast<RtlModelFactory>(dlsym(h, "rt_rtl_model_create"));
    if (!abi || !params || !create) {
        why = "not a model library (rt_rtl_model_* missing)";
        dlclose(h);
        return nullptr;
    }
    if (abi() != kRtlModelAbi) {
        why = "interface version " + std::to_string(abi()) + ", not " + std::to_string(kRtlModelAbi);
        dlclose(h);
        return nullptr;
    }
    RtlBuildParams got;
    params(&got);
    if (got != p) {
        why = "built with " + got.verilator_names();
        dlclose(h);
        return nullptr;
    }
    return create;   // the library stays loaded for the process's life
}

// The signal (SIGINT, SIGTERM, SIGHUP) that stopped the last build or
// synthesis run_logged ran, 0 if none did.
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_build_signal(int sig)
{
    g_stop = sig;
}

const char *signal_name(int sig)
{
    return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "a signal";
}

// Runs argv in `cwd` with stdout and stderr to `log` (appended to, or
// truncated first): its exit status, -1 when it cannot start, or -2 when a
// SIGINT, SIGTERM or SIGHUP reached rtsim meanwhile (g_stop). The child is a
// process group of its own (make, the compilers it starts), so a terminal's
// Ctrl-C reaches rtsim alone, and rtsim ends the whole group on such a
// signal: SIGTERM, then SIGKILL after 5 s, and waits for it, so that no
// compiler goes on after rtsim has gone.
int run_logged(const std::vector<std::string> &argv, const std::string &cwd, const std::string &log, bool append)
{
    const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    struct sigaction on = {}, old[3];
    on.sa_handler = on_build_signal;   // no SA_RESTART: waitpid returns EINTR
    sigemptyset(&on.sa_mask);
    for (int k = 0; k < 3; k++)
        sigaction(sigs[k], &on, &old[k]);
    auto restore = [&]() {
        for (int k = 0; k < 3; k++)
            sigaction(sigs[k], &old[k], nullptr);
    };
    if (g_stop) {
        restore();
        return -2;
    }
    pid_t pid = fork();
    if (pid < 0) {
        restore();
        return -1;
    }
    if (pid == 0) {
        setpgid(0, 0);
        for (int k = 0; k < 3; k++)
            sigaction(sigs[k], &old[k], nullptr);
        int fd = open(log.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
        if (fd < 0 || chdir(cwd.c_str()) != 0)
            _exit(127);
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
        std::vector<char *> a;
        for (const std::string &s : argv)
            a.push_back(const_cast<char *>(s.c_str()));
        a.push_back(nullptr);
        execvp(a[0], a.data());
        std::fprintf(stderr, "cannot run %s: %s\n", a[0], std::strerror(errno));
        _exit(127);
    }
    setpgid(pid, pid);   // as the child does, whichever runs first
    int st = 0;
    bool ended = false;
    while (!ended && !g_stop) {
        if (waitpid(pid, &st, 0) == pid)
            ended = true;
        else if (errno != EINTR) {
            restore();
            return -1;
        }
    }
    if (!ended) {
        kill(-pid, SIGTERM);
        for (int t = 0; t < 50 && waitpid(pid, &st, WNOHANG) == 0; t++)
            usleep(100000);
        kill(-pid, SIGKILL);   // what is left of the group, the child included if it lingers
        while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
        }
        restore();
        return -2;
    }
    restore();
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

// Builds the entry into a directory beside it, then renames it into place.
std::string build(const Entry &e, const RtlBuildParams &p)
{
    const std::string &src = e.src;
    const std::string tmp = e.dir + ".build";
    std::error_code ec;
    fs::remove_all(tmp, ec);   // a build that was killed (we hold the lock)
    fs::create_directories(tmp, ec);
    if (ec)
        return "cannot create " + tmp + ": " + ec.message();
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    std::vector<std::string> argv = {"verilator", "--cc", "--exe", "-Wall"};
    for (const std::string &w : words(RTSIM_ACCEL_VFLAGS))
        argv.push_back(w);
    std::string defs;   // the parameters again, for the glue: -DRT_RTL_NumSlots=16 ...
    for (const std::string &g : words(p.verilator_names())) {
        argv.push_back("-G" + g);
        defs += " -DRT_RTL_" + g;
    }
    for (const char *a : {"rtl_model/rtl/lint_waivers.vlt", "-f", "rtl_model/rtl/rt_files.f", "--top-module",
                          "rt_accel"})
        argv.push_back(a);
    argv.insert(argv.end(), {"-Mdir", tmp, "-o", kLibName, "-CFLAGS", "-fPIC -I" + src + "/sim/platform" + defs,
                             "-LDFLAGS", "-shared -Wl,--version-script=" + src + "/sim/platform/rt_rtl_model.map",
                             src + "/sim/platform/rt_rtl_model.cpp"});
    // Verilator writes the C++ and its makefile; make compiles them (the
    // model with the linked build's optimisation) and links the library.
    const std::vector<std::string> make = {"make", "-C", tmp, "-f", "Vrt_accel.mk", "-j",
                                           std::to_string(cores > 0 ? cores : 1),
                                           std::string("OPT_FAST=") + RTSIM_ACCEL_OPT, kLibName};
    const std::string log = e.root + "/" + e.name + ".log";
    int rc = run_logged(argv, src, log, false);
    if (rc == 0)
        rc = run_logged(make, src, log, true);
    if (rc == -2) {
        fs::remove_all(tmp, ec);
        return std::string("stopped by ") + signal_name(g_stop) + " while building the RTL with " +
               p.verilator_names() + " (the partial build " + tmp + " is removed)";
    }
    if (rc < 0) {
        fs::remove_all(tmp, ec);
        return "building the RTL with " + p.verilator_names() + ": cannot start verilator or make: " +
               std::strerror(errno);
    }
    if (rc != 0) {
        fs::remove_all(tmp, ec);
        return "building the RTL with " + p.verilator_names() + " failed (exit " + std::to_string(rc) +
               "; its log: " + log + ")";
    }
    // Keep the library and its manifest; the build's objects go.
    const std::string staged = e.dir + ".new";
    fs::remove_all(staged, ec);
    fs::create_directories(staged, ec);
    fs::rename(tmp + "/" + kLibName, staged + "/" + kLibName, ec);
    std::error_code ec2;
    fs::remove_all(tmp, ec2);
    std::string digest;
    std::string err = ec ? ec.message() : lib_digest(staged + "/" + kLibName, digest);
    if (!err.empty()) {
        fs::remove_all(staged, ec2);
        return "the RTL build left no library: " + err;
    }
    const std::string manifest = e.key_text + "library " + digest + "\n";
    err = write_file_atomic(staged + "/" + kManifest, manifest.data(), manifest.size());
    if (!err.empty()) {
        fs::remove_all(staged, ec2);
        return err;
    }
    fs::remove_all(e.dir, ec);
    fs::rename(staged, e.dir, ec);
    if (ec)
        return "cannot move the RTL build into " + e.dir + ": " + ec.message();
    return "";
}

}  // namespace

int rtl_cache_stop_signal()
{
    return g_stop;
}

std::string rtl_cache_dir(const RtlCacheOptions &o)
{
    if (!o.dir.empty())
        return o.dir;
    if (const char *d = std::getenv("RTSIM_CACHE_DIR"); d && *d)
        return d;
    if (const char *d = std::getenv("XDG_CACHE_HOME"); d && *d)
        return std::string(d) + "/rtsim";
    const char *home = std::getenv("HOME");
    return std::string(home && *home ? home : ".") + "/.cache/rtsim";
}

namespace {

std::string source_dir(const RtlCacheOptions &o)
{
    if (!o.source_dir.empty())
        return o.source_dir;
    const char *s = std::getenv("RTSIM_SOURCE_DIR");
    return s && *s ? s : RTSIM_SOURCE_DIR;
}

// Names the entry of `p` (creating the cache directory): "" or the error.
std::string name_entry(const RtlBuildParams &p, const RtlCacheOptions &o, Entry &e)
{
    const std::string root = rtl_cache_dir(o);
    std::error_code ec;
    fs::create_directories(root, ec);
    if (ec)
        return "rtsim: cannot create the RTL cache " + root + ": " + ec.message();
    std::string err = make_entry(p, source_dir(o), root, e);
    if (!err.empty())
        return "rtsim: the RTL with " + p.verilator_names() + " needs a build, but " + err;
    return "";
}

}  // namespace

bool rtl_entry_state(const RtlBuildParams &p, const RtlCacheOptions &o, std::string &entry, std::string &state,
                     std::string &error)
{
    entry.clear();
    state.clear();
    if (p == builtin_rtl_params())
        return true;
    Entry e;
    error = name_entry(p, o, e);
    if (!error.empty())
        return false;
    entry = e.dir;
    state = entry_problem(e);
    if (state.empty())
        load(e, p, state);
    return true;
}

RtlModelFactory rtl_model_factory(const RtlBuildParams &p, const RtlCacheOptions &o, std::string &entry,
                                  std::string &error)
{
    entry.clear();
    if (p == builtin_rtl_params())
        return rt_rtl_model_create;
    Entry e;
    error = name_entry(p, o, e);
    if (!error.empty())
        return nullptr;
    std::string err;
    entry = e.dir;
    // One builder at a time; the others wait here, then find the entry built.
    const std::string lock_path = e.dir + ".lock";
    int lock = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock < 0) {
        error = "rtsim: cannot open " + lock_path + ": " + std::strerror(errno);
        return nullptr;
    }
    if (flock(lock, LOCK_EX | LOCK_NB) != 0) {
        if (!o.quiet)
            std::fprintf(stderr, "rtsim: waiting for another rtsim building %s\n", e.dir.c_str());
        while (flock(lock, LOCK_EX) != 0 && errno == EINTR) {
        }
    }
    RtlModelFactory f = nullptr;
    std::string problem = entry_problem(e);
    if (problem.empty())
        f = load(e, p, problem);
    if (!f) {
        // one line even under --quiet: what follows takes minutes
        if (!o.quiet && problem != "missing")
            std::fprintf(stderr, "rtsim: the cached RTL build %s is stale or corrupt (%s); rebuilding\n",
                         e.dir.c_str(), problem.c_str());
        std::fprintf(stderr, "rtsim: building the RTL with %s (once; a few minutes) into %s\n",
                     p.verilator_names().c_str(), e.dir.c_str());
        const auto t0 = std::chrono::steady_clock::now();
        err = build(e, p);
        if (err.empty() && !(f = load(e, p, err)))
            err = "the RTL just built in " + e.dir + ": " + err;
        if (!f)
            error = "rtsim: " + err;
        else if (!o.quiet)
            std::fprintf(stderr, "rtsim: built the RTL in %.0f s\n",
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    close(lock);   // releases the lock
    return f;
}

namespace {

const char kAreaVersion[] = "area 1";   // the script and the entry's format below

// The engine a configuration runs on and the parameters chparam sets.
void area_engine(const RtlBuildParams &p, bool packet, std::string &top,
                 std::vector<std::pair<std::string, uint32_t>> &set)
{
    if (packet) {
        top = "rt_packet_core";
        set = {{"NumPackets", p.packet_slots}, {"BoxLanes", p.box_lanes}, {"TriLanes", p.tri_lanes},
               {"StackDepth", p.stack_depth}};
    } else {
        top = "rt_trav_core";
        set = {{"NumSlots", p.slots}, {"StackDepth", p.stack_depth}, {"BoxUnits", p.box_units},
               {"TriUnits", p.tri_units}, {"SlotStats", p.slot_stats}};
    }
}

// yosys's stat: the cell count of the design and the flip-flops among them
// (cell types $_..DFF.._), from its last "design hierarchy" section (the
// modules' cells times their instances) or, for a design of one module,
// from that module's; false when the text has no cell count.
bool parse_stat(const std::string &text, uint64_t &cells, uint64_t &flops)
{
    bool found = false;
    cells = flops = 0;
    const size_t h = text.rfind("=== design hierarchy ===");
    std::istringstream in(h == std::string::npos ? text : text.substr(h));
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> w = words(line);
        if (w.size() == 4 && w[0] == "Number" && w[1] == "of" && w[2] == "cells:") {
            cells = std::strtoull(w[3].c_str(), nullptr, 10);
            found = true;
        } else if (w.size() == 2 && w[0].compare(0, 2, "$_") == 0 && w[0].find("DFF") != std::string::npos) {
            flops += std::strtoull(w[1].c_str(), nullptr, 10);
        }
    }
    return found;
}

// The cached area: "" when `text` is an entry for `key` (filling `a`), else why not.
std::string read_area(const std::string &text, const std::string &key, RtlArea &a)
{
    if (text.compare(0, key.size(), key) != 0)
        return "it is not for these parameters";
    std::istringstream in(text.substr(key.size()));
    std::string w1, w2, w3;
    uint64_t cells = 0, flops = 0;
    double secs = 0;
    if (!(in >> w1 >> cells >> w2 >> flops >> w3 >> secs) || w1 != "cells" || w2 != "flops" || w3 != "seconds")
        return "it has no cells, flops and seconds";
    a.cells = cells;
    a.flops = flops;
    a.seconds = secs;
    return "";
}

// ": <yosys's first ERROR line>" from its log, or "".
std::string yosys_error(const std::string &log)
{
    std::string text;
    if (!read_regular_file(log, 1u << 26, text).empty())
        return "";
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (line.find("ERROR: ") != std::string::npos)
            return ": " + line;
    return "";
}

}  // namespace

bool rtl_area(const RtlBuildParams &p, bool packet, const RtlCacheOptions &o, RtlArea &area, std::string &entry,
              std::string &error)
{
    std::vector<std::pair<std::string, uint32_t>> set;
    area = RtlArea();
    area_engine(p, packet, area.engine, set);
    std::string chparam, tag;
    for (const auto &kv : set) {
        area.params += (area.params.empty() ? "" : " ") + kv.first + "=" + std::to_string(kv.second);
        chparam += " -set " + kv.first + " " + std::to_string(kv.second);
        tag += "-" + kv.first + std::to_string(kv.second);
    }
    const std::string what = area.engine + " with " + area.params;
    const std::string src = source_dir(o), root = rtl_cache_dir(o);
    const std::string hint = " (set RTSIM_SOURCE_DIR to rtsim's source tree)";
    std::vector<std::string> files = {"rtl_model/rtl/rt_files.f"};
    std::string err = rtl_files(src, files);
    if (!err.empty()) {
        error = "rtsim: the area of " + what + " needs the RTL, but " + err + hint;
        return false;
    }
    const std::string yosys = first_line("yosys -V 2>/dev/null");
    if (yosys.empty()) {
        error = "rtsim: the area of " + what + " needs yosys, which cannot run";
        return false;
    }
    std::string sources;
    for (size_t i = 1; i < files.size(); i++)
        sources += " " + files[i];
    const std::string script_tail = "; chparam" + chparam + " " + area.engine + "; synth -top " +
                                    area.engine + "; tee -q -o ";
    Fnv h;
    h.add(kAreaVersion);
    h.add(script_tail);
    h.add(yosys);
    err = hash_files(src, files, h);
    if (!err.empty()) {
        error = "rtsim: the area of " + what + " needs the RTL, but " + err + hint;
        return false;
    }
    std::error_code ec;
    fs::create_directories(root, ec);
    if (ec) {
        error = "rtsim: cannot create the RTL cache " + root + ": " + ec.message();
        return false;
    }
    const std::string name = "area-" + area.engine + tag + "-" + hex64(h.h);
    entry = root + "/" + name;
    const std::string key = kAreaVersion + std::string("\n") + what + "\n" + yosys + "\n";
    const std::string lock_path = entry + ".lock";
    int lock = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock < 0) {
        error = "rtsim: cannot open " + lock_path + ": " + std::strerror(errno);
        return false;
    }
    if (flock(lock, LOCK_EX | LOCK_NB) != 0) {
        if (!o.quiet)
            std::fprintf(stderr, "rtsim: waiting for another rtsim computing %s\n", entry.c_str());
        while (flock(lock, LOCK_EX) != 0 && errno == EINTR) {
        }
    }
    std::string text, problem = "missing";
    if (fs::exists(entry, ec)) {
        problem = read_regular_file(entry, 1 << 16, text);
        if (problem.empty())
            problem = read_area(text, key, area);
    }
    if (problem.empty()) {
        area.reused = true;
    } else {
        // one line even under --quiet: yosys takes minutes
        if (!o.quiet && problem != "missing")
            std::fprintf(stderr, "rtsim: the cached area %s is stale or corrupt (%s); recomputing\n",
                         entry.c_str(), problem.c_str());
        std::fprintf(stderr, "rtsim: synthesising %s in yosys for its area (once) into %s\n", what.c_str(),
                     entry.c_str());
        const std::string stat = entry + ".stat", log = entry + ".log";
        fs::remove(stat, ec);
        const auto t0 = std::chrono::steady_clock::now();
        const int rc = run_logged({"yosys", "-p", "read_verilog -sv" + sources + script_tail + stat +
                                   " stat"}, src, log, false);
        area.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::string st;
        if (rc == -2)
            error = std::string("rtsim: stopped by ") + signal_name(g_stop) + " while yosys computed the area of " +
                    what;
        else if (rc < 0)
            error = "rtsim: the area of " + what + ": cannot start yosys: " + std::strerror(errno);
        else if (rc != 0)
            error = "rtsim: the area of " + what + ": yosys failed (exit " + std::to_string(rc) + yosys_error(log) +
                    "; its log: " + log + ")";
        else if (!read_regular_file(stat, 1 << 24, st).empty() || !parse_stat(st, area.cells, area.flops))
            error = "rtsim: the area of " + what + ": yosys wrote no cell count (its log: " + log + ")";
        fs::remove(stat, ec);
        if (error.empty()) {
            char figures[96];
            std::snprintf(figures, sizeof figures, "cells %llu\nflops %llu\nseconds %.1f\n",
                          (unsigned long long)area.cells, (unsigned long long)area.flops, area.seconds);
            text = key + figures;
            if (std::string e = write_file_atomic(entry, text.data(), text.size()); !e.empty())
                error = "rtsim: " + e;
        }
        if (error.empty() && !o.quiet)
            std::fprintf(stderr, "rtsim: yosys took %.0f s\n", area.seconds);
    }
    close(lock);
    return error.empty();
}

}  // namespace rtsim
