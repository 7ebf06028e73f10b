// test_cli.cpp - tests of the rtsim command line, parameter registry, presets,
// config.json and statistics files (sim/cli/).
//
//   g++ -std=c++17 -O2 -Wall -Wextra -Werror -Isim/cli -Isim/io sim/cli/*.cpp sim/io/*.cpp
//       tests/sim/test_cli.cpp -lcjson -o /tmp/test_cli && /tmp/test_cli
//
// Run from the repository root (the shipped presets are read from
// sim/configs/presets.json), or pass the presets path as the first argument.
// Every file it writes lives under a fresh /tmp directory, removed at the end.
#include "rt_cli.h"
#include "rt_codes.h"
#include "rt_hit_dump.h"
#include "rt_params.h"
#include "rt_render.h"
#include "rt_stats.h"
#include "rt_trav.h"

#include <cjson/cJSON.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <dirent.h>
#include <ftw.h>
#include <sys/stat.h>
#include <unistd.h>

using namespace rtsim;

static int g_checks = 0;
static int g_failed = 0;

static void check(bool ok, const char *what, int line)
{
    g_checks++;
    if (!ok) {
        g_failed++;
        std::fprintf(stderr, "FAIL line %d: %s\n", line, what);
    }
}

static void check_eq(const std::string &got, const std::string &want, const char *what, int line)
{
    g_checks++;
    if (got != want) {
        g_failed++;
        std::fprintf(stderr, "FAIL line %d: %s\n  got:  [%s]\n  want: [%s]\n", line, what, got.c_str(),
                     want.c_str());
    }
}

template <class T>
static void check_num(T got, T want, const char *what, int line)
{
    g_checks++;
    if (!(got == want)) {
        g_failed++;
        std::ostringstream s;
        s << "got " << got << ", want " << want;
        std::fprintf(stderr, "FAIL line %d: %s: %s\n", line, what, s.str().c_str());
    }
}

#define CHECK(c) check((c), #c, __LINE__)
#define CHECK_EQ(got, want) check_eq((got), (want), #got, __LINE__)
#define CHECK_NUM(got, want) check_num((got), (want), #got, __LINE__)

// Checks that `expr` throws exception type E.
#define CHECK_THROWS(E, expr)                                                   \
    do {                                                                        \
        bool thrown_ = false;                                                   \
        try {                                                                   \
            expr;                                                               \
        } catch (const E &) {                                                   \
            thrown_ = true;                                                     \
        } catch (...) {                                                         \
        }                                                                       \
        check(thrown_, "throws " #E ": " #expr, __LINE__);                      \
    } while (0)

// ------------------------------------------------------------------ helpers

static std::string g_tmp;     // scratch directory
static std::string g_presets; // shipped presets file

static std::string read_text(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

static bool exists(const std::string &path)
{
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
}

static bool is_dir(const std::string &path)
{
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// A new file under /tmp with `content` (mkstemp); removed with g_tmp's
// siblings at the end.
static std::vector<std::string> g_tempfiles;
static std::string temp_file(const std::string &content)
{
    char name[] = "/tmp/test_cli_cfg.XXXXXX";
    int fd = ::mkstemp(name);
    if (fd < 0) {
        std::perror("mkstemp");
        std::exit(1);
    }
    size_t off = 0;
    while (off < content.size()) {
        ssize_t n = ::write(fd, content.data() + off, content.size() - off);
        if (n <= 0) {
            std::perror("write");
            std::exit(1);
        }
        off += (size_t)n;
    }
    ::close(fd);
    g_tempfiles.push_back(name);
    return name;
}

static int rm_entry(const char *path, const struct stat *, int, struct FTW *)
{
    return ::remove(path);
}

static void rm_rf(const std::string &path)
{
    ::nftw(path.c_str(), rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static std::vector<std::string> list_dir(const std::string &dir)
{
    std::vector<std::string> r;
    DIR *d = ::opendir(dir.c_str());
    if (!d) return r;
    while (struct dirent *e = ::readdir(d)) {
        std::string n = e->d_name;
        if (n != "." && n != "..") r.push_back(n);
    }
    ::closedir(d);
    return r;
}

struct Run {
    int rc = -1;
    std::string err;
    CliOptions opt;
    Params params;
};

// Runs parse_cli on "rtsim ARGS..."; adds "--out TMP/out" unless ARGS has
// an --out of its own.
static Run run(std::vector<std::string> args, bool add_out = true)
{
    bool has_out = false;
    for (const std::string &a : args)
        if (a.compare(0, 5, "--out") == 0) has_out = true;
    if (add_out && !has_out) {
        args.push_back("--out");
        args.push_back(g_tmp + "/out");
    }
    std::vector<std::string> store;
    store.push_back("rtsim");
    for (const std::string &a : args) store.push_back(a);
    std::vector<char *> argv;
    for (std::string &s : store) argv.push_back(&s[0]);
    argv.push_back(nullptr);
    Run r;
    register_default_params(r.params);
    r.opt.presets_path = g_presets;
    r.rc = parse_cli((int)store.size(), argv.data(), r.opt, r.params, r.err);
    return r;
}

// Expects exit code 2 and exactly `want` as the message.
static void expect_err(const std::vector<std::string> &args, const std::string &want, int line)
{
    Run r = run(args);
    std::string what = "error of:";
    for (const std::string &a : args) what += " " + a;
    check_num(r.rc, 2, what.c_str(), line);
    check_eq(r.err, want, what.c_str(), line);
}
#define EXPECT_ERR(want, ...) expect_err({__VA_ARGS__}, want, __LINE__)

// Expects exit code 2 and a message starting with `prefix`.
static void expect_err_prefix(const std::vector<std::string> &args, const std::string &prefix, int line)
{
    Run r = run(args);
    std::string what = "error prefix of:";
    for (const std::string &a : args) what += " " + a;
    check_num(r.rc, 2, what.c_str(), line);
    check_eq(r.err.substr(0, prefix.size()), prefix, what.c_str(), line);
    check(r.err.find('\n') == std::string::npos, "error is one line", line);
}
#define EXPECT_ERR_PREFIX(prefix, ...) expect_err_prefix({__VA_ARGS__}, prefix, __LINE__)

// A device or a FIFO given to `flag` is refused at once, not read (a FIFO
// without a writer would block an ordinary open).
static void expect_not_regular(const std::string &flag, int line)
{
    const std::string fifo = g_tmp + "/input.fifo";
    check(::mkfifo(fifo.c_str(), 0600) == 0, "mkfifo", line);
    expect_err({flag, "/dev/zero"}, "rtsim: " + flag + " /dev/zero: not a regular file (a character device)", line);
    expect_err({flag, fifo}, "rtsim: " + flag + " " + fifo + ": not a regular file (a FIFO)", line);
    ::unlink(fifo.c_str());
}

static Run run_ok(const std::vector<std::string> &args, int line)
{
    Run r = run(args);
    std::string what = "success of:";
    for (const std::string &a : args) what += " " + a;
    check_num(r.rc, 0, what.c_str(), line);
    if (r.rc != 0) std::fprintf(stderr, "  message: %s\n", r.err.c_str());
    check_eq(r.err, "", what.c_str(), line);
    return r;
}
#define RUN_OK(...) run_ok({__VA_ARGS__}, __LINE__)

// ------------------------------------------------------------------ params

static void test_registry()
{
    Params p;
    register_default_params(p);

    struct Def { const char *name; const char *value; const char *unit; };
    const Def defs[] = {
        {"accel.slots", "16", "slots"},
        {"accel.stack_onchip", "8", "entries"},
        {"accel.stack_capacity", "256", "entries"},
        {"accel.max_visits", "1048576", "visits"},
        {"accel.traversal", "short-stack", ""},
        {"accel.short_stack_k", "8", "entries"},
        {"accel.bvh", "2", "children"},
        {"accel.exec", "mimd", ""},
        {"accel.box_lanes", "1", "rays"},
        {"accel.tri_lanes", "1", "rays"},
        {"accel.box_units", "1", "units"},
        {"accel.tri_units", "1", "units"},
        {"accel.packet_slots", "2", "packets"},
        {"accel.slot_stats", "false", ""},
        {"accel.pass_switch_cycles", "2", "cycles"},
        {"accel.clock_mhz", "1000", "MHz"},
        {"cpu.clock_mhz", "1000", "MHz"},
        {"cpu.cpi", "1.5", "cycles/instruction"},
        {"cache.enabled", "true", ""},
        {"cache.capacity_bytes", "32768", "bytes"},
        {"cache.line_bytes", "64", "bytes"},
        {"cache.ways", "4", "ways"},
        {"cache.hit_latency", "2", "cycles"},
        {"cache.mshrs", "0", "entries"},
        {"dram.latency", "100", "cycles"},
        {"dram.bytes_per_cycle", "16", "bytes/cycle"},
        {"dram.banks", "1", "banks"},
        {"platform.quantum_cycles", "1000", "cycles"},
        {"platform.csr_latency_ns", "10", "ns"},
        {"platform.device_memory_bytes", "268435456", "bytes"},
        {"sim.max_cycles", "0", "cycles"},
        {"report.sample_cycles", "1000", "cycles"},
        {"bvh.bins", "16", "bins"},
        {"bvh.leaf_max", "4", "triangles"},
        {"render.res", "128x128", "pixels"},
        {"render.spp", "2", "samples/pixel"},
        {"render.seed", "1", ""},
        {"render.max_depth", "0", "segments"},
        {"render.rr", "max", ""},
        {"render.rr_of", "albedo", ""},
        {"render.hemisphere", "cosine", ""},
        {"render.nee", "true", ""},
        {"render.mis", "true", ""},
        {"render.light_select", "power", ""},
        {"render.learned_occlusion", "false", ""},
        {"render.occlusion_tile", "16", "pixels"},
        {"render.occlusion_floor", "0.05", ""},
        {"render.sphere_sampling", "cap", ""},
        {"render.wavefront", "compact", ""},
        {"render.checkpoint_every", "0", "passes"},
        {"render.ray_eps", "0.0001", ""},
    };
    CHECK_NUM(p.all().size(), sizeof defs / sizeof defs[0]);
    for (const Def &d : defs) {
        const Param *q = p.find(d.name);
        check(q != nullptr, d.name, __LINE__);
        if (!q) continue;
        check_eq(q->value_text(), d.value, d.name, __LINE__);
        check_eq(q->default_text(), d.value, d.name, __LINE__);
        check_eq(q->unit, d.unit, d.name, __LINE__);
        check_eq(q->source, "default", d.name, __LINE__);
        check(!q->description.empty() && q->description.find('\n') == std::string::npos,
              d.name, __LINE__);
    }
    CHECK_EQ(p.find("accel.traversal")->range_text(), "full-stack|short-stack|restart-trail|parent-backtrack");
    CHECK_EQ(p.find("accel.slots")->range_text(), "1..64");
    CHECK_EQ(p.find("sim.max_cycles")->range_text(), ">= 0");
    CHECK(p.find("cache.enabled")->type == ParamType::Bool);
    CHECK(p.find("accel.clock_mhz")->type == ParamType::Double);
    CHECK(p.find("render.res")->type == ParamType::String);
    CHECK(p.find("accel.bvh")->type == ParamType::Enum);

    // Typed reads.
    CHECK_NUM(p.get_int("accel.slots"), (int64_t)16);
    CHECK_NUM(p.get_int("platform.device_memory_bytes"), (int64_t)268435456);
    // The documented maximum is what the platform's 32-bit sizes hold.
    {
        Params q;
        register_default_params(q);
        CHECK_EQ(q.set_text("platform.device_memory_bytes", "4294967295", "--set"), "");
        CHECK_NUM(q.get_int("platform.device_memory_bytes"), (int64_t)4294967295);
        CHECK_NUM((uint32_t)q.get_int("platform.device_memory_bytes"), (uint32_t)4294967295u);
        CHECK_EQ(q.set_text("platform.device_memory_bytes", "4294967296", "--set"),
                 "out of range (65536..4294967295)");
        CHECK_EQ(q.find("platform.device_memory_bytes")->range_text(), "65536..4294967295");
    }
    CHECK(p.get_bool("cache.enabled"));
    CHECK_NUM(p.get_double("accel.clock_mhz"), 1000.0);
    CHECK_EQ(p.get_string("render.res"), "128x128");
    CHECK_EQ(p.get_string("accel.traversal"), "short-stack");
    CHECK_THROWS(std::out_of_range, p.get_int("no.such"));
    CHECK_THROWS(std::logic_error, p.get_bool("accel.slots"));
    CHECK_THROWS(std::logic_error, p.get_string("accel.slots"));
    CHECK_THROWS(std::logic_error, p.get_int("render.res"));

    // Registration errors are programming errors.
    CHECK_THROWS(std::logic_error, p.add_int("accel.slots", 1, 0, 2, "", "dup"));
    CHECK_THROWS(std::logic_error, p.add_int("x.y", 5, 0, 2, "", "default out of range"));
    CHECK_THROWS(std::logic_error, p.add_int("x.z", 1, 3, 2, "", "empty range"));
    CHECK_THROWS(std::logic_error, p.add_int("Bad.Name", 1, 0, 2, "", "upper case"));
    CHECK_THROWS(std::logic_error, p.add_int("x..y", 1, 0, 2, "", "empty segment"));
    CHECK_THROWS(std::logic_error, p.add_enum("x.e", "c", {"a", "b"}, "", "default not a choice"));
    CHECK_THROWS(std::logic_error, p.add_string("x.s", "bad", "", "rejected",
                                                [](const std::string &v) { return v == "bad" ? "no" : ""; }));
    CHECK(!p.has("x.y") && !p.has("x.e") && !p.has("x.s"));

    // Text values.
    CHECK_EQ(p.set_text("accel.slots", "32", "t"), "");
    CHECK_NUM(p.get_int("accel.slots"), (int64_t)32);
    CHECK_EQ(p.source("accel.slots"), "t");
    CHECK_EQ(p.set_text("cache.capacity_bytes", "0x4000", "t"), "");
    CHECK_NUM(p.get_int("cache.capacity_bytes"), (int64_t)16384);
    CHECK_EQ(p.set_text("dram.latency", "+0", "t"), "");
    CHECK_NUM(p.get_int("dram.latency"), (int64_t)0);
    const char *falses[] = {"false", "0", "no", "off"};
    const char *trues[] = {"true", "1", "yes", "on"};
    for (const char *f : falses) {
        CHECK_EQ(p.set_text("cache.enabled", f, "t"), "");
        CHECK(!p.get_bool("cache.enabled"));
    }
    for (const char *t : trues) {
        CHECK_EQ(p.set_text("cache.enabled", t, "t"), "");
        CHECK(p.get_bool("cache.enabled"));
    }
    CHECK_EQ(p.set_text("accel.clock_mhz", "1500.5", "t"), "");
    CHECK_NUM(p.get_double("accel.clock_mhz"), 1500.5);
    CHECK_EQ(p.find("accel.clock_mhz")->value_text(), "1500.5");
    CHECK_EQ(p.set_text("platform.csr_latency_ns", "2.5e1", "t"), "");
    CHECK_NUM(p.get_double("platform.csr_latency_ns"), 25.0);
    CHECK_EQ(p.set_text("accel.traversal", "parent-backtrack", "t"), "");
    CHECK_EQ(p.get_string("accel.traversal"), "parent-backtrack");
    CHECK_EQ(p.set_text("render.res", "640x480", "t"), "");
    CHECK_EQ(p.get_string("render.res"), "640x480");
    CHECK_EQ(p.set_text("sim.max_cycles", "9223372036854775807", "t"), "");
    CHECK_NUM(p.get_int("sim.max_cycles"), std::numeric_limits<int64_t>::max());

    // Text errors (nothing changes).
    CHECK_EQ(p.set_text("accel.slots", "abc", "u"), "not an integer");
    CHECK_EQ(p.set_text("accel.slots", "", "u"), "not an integer");
    CHECK_EQ(p.set_text("accel.slots", "4.0", "u"), "not an integer");
    CHECK_EQ(p.set_text("accel.slots", " 4", "u"), "not an integer");
    CHECK_EQ(p.set_text("accel.slots", "0x", "u"), "not an integer");
    CHECK_EQ(p.set_text("accel.slots", "0", "u"), "out of range (1..64)");
    CHECK_EQ(p.set_text("accel.slots", "65", "u"), "out of range (1..64)");
    CHECK_EQ(p.set_text("accel.slots", "99999999999999999999", "u"), "out of range (1..64)");
    CHECK_EQ(p.set_text("sim.max_cycles", "-1", "u"), "out of range (>= 0)");
    CHECK_EQ(p.set_text("sim.max_cycles", "9223372036854775808", "u"), "out of range (>= 0)");
    CHECK_EQ(p.set_text("cache.enabled", "maybe", "u"), "not a boolean (true|false)");
    CHECK_EQ(p.set_text("cache.enabled", "TRUE", "u"), "not a boolean (true|false)");
    CHECK_EQ(p.set_text("accel.clock_mhz", "fast", "u"), "not a number");
    CHECK_EQ(p.set_text("accel.clock_mhz", "inf", "u"), "not a number");
    CHECK_EQ(p.set_text("accel.clock_mhz", "nan", "u"), "not a number");
    CHECK_EQ(p.set_text("accel.clock_mhz", "1e3x", "u"), "not a number");
    CHECK_EQ(p.set_text("accel.clock_mhz", "0.5", "u"), "out of range (1..100000)");
    CHECK_EQ(p.set_text("accel.bvh", "3", "u"), "not one of 2|4");
    CHECK_EQ(p.set_text("accel.traversal", "Full-Stack", "u"),
             "not one of full-stack|short-stack|restart-trail|parent-backtrack");
    CHECK_EQ(p.set_text("render.res", "128", "u"), "expected WxH with positive integers");
    CHECK_EQ(p.set_text("cache.wayz", "4", "u"), "unknown parameter (did you mean cache.ways?)");
    CHECK_EQ(p.set_text("zzzzzz", "4", "u"), "unknown parameter");
    CHECK_NUM(p.get_int("accel.slots"), (int64_t)32);
    CHECK_EQ(p.source("accel.slots"), "t");
    CHECK_EQ(p.get_string("render.res"), "640x480");

    // Suggestions.
    CHECK_EQ(p.suggest("cache.wayz"), "cache.ways");
    CHECK_EQ(p.suggest("accel.slot"), "accel.slots");
    CHECK_EQ(p.suggest("dram.latancy"), "dram.latency");
    CHECK_EQ(p.suggest("slots"), "accel.slots");   // unique last segment
    CHECK_EQ(p.suggest("latency"), "dram.latency");
    CHECK_EQ(p.suggest("qwertyuiop"), "");
    CHECK_NUM(edit_distance("kitten", "sitting"), (size_t)3);
    CHECK_NUM(edit_distance("", "abc"), (size_t)3);
    CHECK_NUM(edit_distance("abc", "abc"), (size_t)0);

    // Assignments.
    CHECK_EQ(p.apply_assignment("cache.ways=8"), "");
    CHECK_NUM(p.get_int("cache.ways"), (int64_t)8);
    CHECK_EQ(p.source("cache.ways"), "--set");
    CHECK_EQ(p.apply_assignment("cache.ways=abc"), "rtsim: --set cache.ways=abc: not an integer");
    CHECK_EQ(p.apply_assignment("cache.ways"), "rtsim: --set cache.ways: expected NAME=VALUE");
    CHECK_EQ(p.apply_assignment("=4"), "rtsim: --set =4: expected NAME=VALUE");
    CHECK_EQ(p.check_assignment("render.res=a=b"), "rtsim: --set render.res=a=b: expected WxH with positive integers");

    // Resolution parser.
    int w = 0, h = 0;
    CHECK_EQ(parse_resolution("1x1", w, h), "");
    CHECK(w == 1 && h == 1);
    CHECK_EQ(parse_resolution("1920x1080", w, h), "");
    CHECK(w == 1920 && h == 1080);
    // The bounds: 65536 on each side (rtsim then refuses the pixel count,
    // computed in 64 bits, against the renderer's limit).
    CHECK_EQ(parse_resolution("65536x65536", w, h), "");
    CHECK(w == 65536 && h == 65536);
    CHECK_NUM((uint64_t)w * (uint64_t)h, (uint64_t)1 << 32);
    const char *bad_res[] = {"128by128", "x128", "128x", "0x128", "128x0", "-1x5", "12x12x12",
                             "128X128", " 1x1", "1x1 ", "65537x1", "1.5x2", ""};
    for (const char *b : bad_res)
        check_eq(parse_resolution(b, w, h), "expected WxH with positive integers", b, __LINE__);

    // Spec splitting.
    std::string f, pr;
    Params::split_config_spec("a.json:fast", "D", f, pr);
    CHECK(f == "a.json" && pr == "fast");
    Params::split_config_spec("a.json", "D", f, pr);
    CHECK(f == "a.json" && pr == "default");
    Params::split_config_spec(":fast", "D", f, pr);
    CHECK(f == "D" && pr == "fast");
    Params::split_config_spec("a.json:", "D", f, pr);
    CHECK(f == "a.json" && pr == "default");
    Params::split_config_spec("dir:x/a.json", "D", f, pr);
    CHECK(f == "dir:x/a.json" && pr == "default");
    Params::split_config_spec("dir:x/a.json:p", "D", f, pr);
    CHECK(f == "dir:x/a.json" && pr == "p");
}

// ------------------------------------------------------------------ cli

static void test_cli_good()
{
    const std::string out = g_tmp + "/out";

    Run r = RUN_OK();
    CHECK(is_dir(out));
    CHECK_EQ(r.opt.out_dir, out);
    CHECK_EQ(r.opt.scene, "");
    CHECK_EQ(r.opt.engine, "rtl");
    CHECK(r.opt.width == 128 && r.opt.height == 128);
    CHECK(!r.opt.check && !r.opt.quiet && !r.opt.help && !r.opt.version && !r.opt.trace_window);
    CHECK_EQ(r.opt.trace, "");
    CHECK_NUM(r.opt.argv.size(), (size_t)3);
    for (const Param &q : r.params.all()) check_eq(q.source, "default", q.name.c_str(), __LINE__);

    // Default --out.
    {
        CliOptions d;
        CHECK_EQ(d.out_dir, "out");
        CHECK_EQ(d.presets_path, "sim/configs/presets.json");
    }

    // --out: mkdir -p, existing directory.
    r = RUN_OK("--out", g_tmp + "/deep/er/dir");
    CHECK(is_dir(g_tmp + "/deep/er/dir"));
    r = RUN_OK("--out=" + g_tmp + "/deep/er/dir/");
    CHECK_EQ(r.opt.out_dir, g_tmp + "/deep/er/dir/");
    r = RUN_OK("--out", g_tmp + "//deep//x");
    CHECK(is_dir(g_tmp + "/deep/x"));

    // --scene.
    std::string scene = temp_file("o 1\n");
    r = RUN_OK("--scene", scene);
    CHECK_EQ(r.opt.scene, scene);
    r = RUN_OK("--scene=" + scene);
    CHECK_EQ(r.opt.scene, scene);

    // --res.
    r = RUN_OK("--res", "640x480");
    CHECK(r.opt.width == 640 && r.opt.height == 480);
    CHECK_EQ(r.params.get_string("render.res"), "640x480");
    CHECK_EQ(r.params.source("render.res"), "--res");
    r = RUN_OK("--res=1x2");
    CHECK(r.opt.width == 1 && r.opt.height == 2);

    // --checkpoint-every.
    r = RUN_OK("--checkpoint-every", "8");
    CHECK_NUM(r.params.get_int("render.checkpoint_every"), (int64_t)8);
    CHECK_EQ(r.params.source("render.checkpoint_every"), "--checkpoint-every");
    EXPECT_ERR_PREFIX("rtsim: --checkpoint-every -1: ", "--checkpoint-every", "-1");
    EXPECT_ERR_PREFIX("rtsim: --set render.wavefront=sideways: ", "--set", "render.wavefront=sideways");

    // --spp, --seed, --max-cycles, --bvh.
    r = RUN_OK("--spp", "16", "--seed=7", "--max-cycles", "5000", "--bvh", "4");
    CHECK_NUM(r.params.get_int("render.spp"), (int64_t)16);
    CHECK_EQ(r.params.source("render.spp"), "--spp");
    CHECK_NUM(r.params.get_int("render.seed"), (int64_t)7);
    CHECK_EQ(r.params.source("render.seed"), "--seed");
    CHECK_NUM(r.params.get_int("sim.max_cycles"), (int64_t)5000);
    CHECK_EQ(r.params.source("sim.max_cycles"), "--max-cycles");
    CHECK_EQ(r.params.get_string("accel.bvh"), "4");
    CHECK_EQ(r.params.source("accel.bvh"), "--bvh");
    r = RUN_OK("--spp=1", "--seed", "0", "--max-cycles=0", "--bvh=2", "--seed", "4294967295");
    CHECK_NUM(r.params.get_int("render.spp"), (int64_t)1);
    CHECK_NUM(r.params.get_int("render.seed"), (int64_t)4294967295LL);
    CHECK_EQ(r.params.get_string("accel.bvh"), "2");

    // --engine.
    r = RUN_OK("--engine", "golden");
    CHECK_EQ(r.opt.engine, "golden");
    r = RUN_OK("--engine=rtl");
    CHECK_EQ(r.opt.engine, "rtl");

    // --traversal.
    const char *schemes[] = {"full-stack", "restart-trail", "parent-backtrack", "short-stack"};
    for (const char *s : schemes) {
        r = run({"--traversal", s});
        check_num(r.rc, 0, s, __LINE__);
        check_eq(r.params.get_string("accel.traversal"), s, s, __LINE__);
        check_eq(r.params.source("accel.traversal"), "--traversal", s, __LINE__);
        check_num(r.params.get_int("accel.short_stack_k"), (int64_t)8, s, __LINE__);
        check_eq(r.params.source("accel.short_stack_k"), "default", s, __LINE__);
    }
    for (int k = 1; k <= 8; k++) {
        std::string v = "short-stack:" + std::to_string(k);
        r = run({"--traversal=" + v});
        check_num(r.rc, 0, v.c_str(), __LINE__);
        check_eq(r.params.get_string("accel.traversal"), "short-stack", v.c_str(), __LINE__);
        check_num(r.params.get_int("accel.short_stack_k"), (int64_t)k, v.c_str(), __LINE__);
        check_eq(r.params.source("accel.short_stack_k"), "--traversal", v.c_str(), __LINE__);
    }

    // --exec.
    r = RUN_OK("--exec", "mimd");
    CHECK_EQ(r.params.get_string("accel.exec"), "mimd");
    CHECK_EQ(r.params.source("accel.exec"), "--exec");
    r = RUN_OK("--exec=mimd");
    CHECK_EQ(r.params.get_string("accel.exec"), "mimd");
    for (const char *x : {"packet:4", "packet:8", "packet:16", "stencil", "simd:4", "simd:16:if-if",
                          "simd:8+persistent", "simd:32:if-if+persistent"}) {
        r = RUN_OK("--exec", x, "--set", "accel.slots=32");
        CHECK_EQ(r.params.get_string("accel.exec"), x);
        CHECK_EQ(r.params.source("accel.exec"), "--exec");
    }
    // simd's default rule may be spelled out; the parameter holds the table's name
    r = RUN_OK("--exec", "simd:8:while-while+persistent");
    CHECK_EQ(r.params.get_string("accel.exec"), "simd:8+persistent");
    r = RUN_OK("--exec", "simd:16:while-while");
    CHECK_EQ(r.params.get_string("accel.exec"), "simd:16");
    EXPECT_ERR("rtsim: --exec simd:64: expected simd:W[:while-while|:if-if][+persistent] with W = 4, 8, 16 or 32",
               "--exec", "simd:64");
    EXPECT_ERR("rtsim: --exec simd:8:if-if+speculative: +speculative is not implemented yet "
               "(simd:W[:while-while|:if-if][+persistent] are)",
               "--exec", "simd:8:if-if+speculative");

    // The execution scheme against its lanes and the traversal (either
    // engine: the RTL is built on demand for any lane count).
    struct Conflict { std::vector<std::string> args; const char *want; };
    const Conflict conflicts[] = {
        {{"--exec", "packet:8"}, ""},
        {{"--exec", "packet:8", "--set", "accel.box_lanes=8", "--set", "accel.tri_lanes=4"}, ""},
        {{"--exec", "stencil", "--set", "accel.box_lanes=4"}, ""},
        {{"--exec", "mimd"}, ""},
        {{"--exec", "packet:4", "--set", "accel.box_lanes=8"},
         "rtsim: --set accel.box_lanes=8: does not divide the packet width of --exec packet:4"},
        {{"--set", "accel.tri_lanes=6"}, "rtsim: --set accel.tri_lanes=6: not a power of two"},
        {{"--exec", "packet:16", "--traversal", "parent-backtrack"},
         "rtsim: --exec packet:16 cannot use --traversal parent-backtrack (packets run full-stack, "
         "short-stack or restart-trail)"},
        {{"--exec", "packet:8", "--traversal", "restart-trail"}, ""},
        {{"--exec", "stencil", "--traversal", "parent-backtrack"}, ""},
        {{"--exec", "stencil"}, ""},
        {{"--exec", "packet:4"}, ""},
        {{"--exec", "packet:16", "--traversal", "restart-trail"}, ""},
        {{"--exec", "packet:8", "--traversal", "parent-backtrack"},
         "rtsim: --exec packet:8 cannot use --traversal parent-backtrack (packets run full-stack, "
         "short-stack or restart-trail)"},
        {{"--exec", "packet:8", "--set", "accel.box_lanes=2"}, ""},
        // simd: groups of W of the slots, any traversal scheme
        {{"--exec", "simd:8", "--traversal", "parent-backtrack"}, ""},
        {{"--exec", "simd:16:if-if", "--set", "accel.box_units=4"}, ""},
        {{"--exec", "simd:32"}, "rtsim: --exec simd:32: accel.slots=16 does not form groups of 32 lanes (set "
                                "accel.slots to a multiple of 32)"},
        {{"--exec", "simd:8+persistent", "--set", "accel.slots=12"},
         "rtsim: --exec simd:8+persistent: accel.slots=12 does not form groups of 8 lanes (set accel.slots to "
         "a multiple of 8)"},
        // Units: the slot array's, at most one per slot; none under packets.
        {{"--set", "accel.box_units=2"}, ""},
        {{"--exec", "stencil", "--set", "accel.box_units=4", "--set", "accel.tri_units=2"}, ""},
        {{"--set", "accel.slots=4", "--set", "accel.box_units=4", "--set", "accel.tri_units=4"}, ""},
        {{"--set", "accel.box_units=17"},
         "rtsim: --set accel.box_units=17: more units than accel.slots=16 (a unit serves one slot at a time)"},
        {{"--set", "accel.slots=2", "--set", "accel.tri_units=3", "--exec", "stencil"},
         "rtsim: --set accel.tri_units=3: more units than accel.slots=2 (a unit serves one slot at a time)"},
        {{"--exec", "packet:8", "--set", "accel.box_units=4"},
         "rtsim: --set accel.box_units=4: --exec packet:8 has one box and one triangle unit, its lanes (set "
         "accel.box_lanes and accel.tri_lanes); units are the slot array's (mimd, stencil)"},
        {{"--exec", "packet:4", "--set", "accel.tri_units=2", "--set", "accel.box_lanes=4"},
         "rtsim: --set accel.tri_units=2: --exec packet:4 has one box and one triangle unit, its lanes (set "
         "accel.box_lanes and accel.tri_lanes); units are the slot array's (mimd, stencil)"},
    };
    for (const Conflict &c : conflicts) {
        Run rc = run(c.args);
        check(rc.rc == 0, c.want, __LINE__);
        CHECK_EQ(rtsim::exec_conflict(rc.params), c.want);
        CHECK_EQ(rtsim::engine_conflict(rc.params, "golden"), c.want);
    }
    // The RTL's lanes are its packet engine's: none outside packets.
    {
        Run rc = run({"--exec", "stencil", "--set", "accel.box_lanes=4"});
        CHECK_EQ(rtsim::engine_conflict(rc.params, "rtl"),
                 "rtsim: --set accel.box_lanes=4: the RTL's lanes are its packet engine's; --exec stencil "
                 "issues one ray per unit (use --exec packet:W, or --engine golden)");
        rc = run({"--set", "accel.tri_lanes=2"});
        CHECK_EQ(rtsim::engine_conflict(rc.params, "rtl"),
                 "rtsim: --set accel.tri_lanes=2: the RTL's lanes are its packet engine's; --exec mimd "
                 "issues one ray per unit (use --exec packet:W, or --engine golden)");
        rc = run({"--exec", "packet:8", "--set", "accel.box_lanes=4", "--set", "accel.tri_lanes=2"});
        CHECK_EQ(rtsim::engine_conflict(rc.params, "rtl"), "");
        rc = run({"--set", "accel.tri_lanes=6"});
        CHECK_EQ(rtsim::engine_conflict(rc.params, "rtl"), "rtsim: --set accel.tri_lanes=6: not a power of two");
        // Units on the RTL: the slot array's under mimd and the stencil.
        rc = run({"--set", "accel.box_units=4", "--set", "accel.tri_units=2"});
        CHECK_EQ(rtsim::engine_conflict(rc.params, "rtl"), "");
        CHECK_NUM(rc.params.get_int("accel.box_units"), (int64_t)4);
        CHECK_NUM(rc.params.get_int("accel.tri_units"), (int64_t)2);
        rc = run({"--exec", "packet:16", "--set", "accel.box_units=2"});
        CHECK_EQ(rtsim::engine_conflict(rc.params, "rtl"),
                 "rtsim: --set accel.box_units=2: --exec packet:16 has one box and one triangle unit, its lanes "
                 "(set accel.box_lanes and accel.tri_lanes); units are the slot array's (mimd, stencil)");
    }
    // The units' range: 1..64 (accel.slots' own), then at most accel.slots.
    EXPECT_ERR("rtsim: --set accel.box_units=0: out of range (1..64)", "--set", "accel.box_units=0");
    EXPECT_ERR("rtsim: --set accel.tri_units=65: out of range (1..64)", "--set", "accel.tri_units=65");

    // --trace, --trace-window.
    r = RUN_OK("--trace", g_tmp + "/wave.fst", "--trace-window", "10:20");
    CHECK_EQ(r.opt.trace, g_tmp + "/wave.fst");
    CHECK(r.opt.trace_window && r.opt.trace_begin == 10 && r.opt.trace_end == 20);
    r = RUN_OK("--trace-window=0:1", "--trace=wave.fst");
    CHECK(r.opt.trace_window && r.opt.trace_begin == 0 && r.opt.trace_end == 1);
    CHECK_EQ(r.opt.trace, "wave.fst");
    r = RUN_OK("--trace", g_tmp + "/w.fst");
    CHECK(!r.opt.trace_window);

    // --dump-hits, --dump-kinds (a mask, bit k = kind k), --dump-geometry.
    r = RUN_OK("--dump-hits", g_tmp + "/h.rthd", "--dump-kinds", "shadow,camera", "--dump-geometry",
               g_tmp + "/g.ply");
    CHECK_EQ(r.opt.dump_hits, g_tmp + "/h.rthd");
    CHECK_NUM((int64_t)r.opt.dump_kinds, (int64_t)5);
    CHECK_EQ(r.opt.dump_geometry, g_tmp + "/g.ply");
    CHECK_EQ(rtsim::single_run_output(r.opt), "--dump-hits");
    r = RUN_OK("--dump-hits=h.rthd", "--dump-kinds=extend");
    CHECK_NUM((int64_t)r.opt.dump_kinds, (int64_t)2);
    r = RUN_OK("--dump-hits", "h.rthd");
    CHECK_NUM((int64_t)r.opt.dump_kinds, (int64_t)7);
    CHECK_EQ(rtsim::single_run_output(RUN_OK().opt), "");
    EXPECT_ERR("rtsim: --dump-kinds camera,secondary: unknown ray kind secondary (expected camera, extend or "
               "shadow)", "--dump-hits", "h.rthd", "--dump-kinds", "camera,secondary");
    EXPECT_ERR("rtsim: --dump-kinds Camera: unknown ray kind Camera (expected camera, extend or shadow)",
               "--dump-hits", "h.rthd", "--dump-kinds", "Camera");
    EXPECT_ERR("rtsim: --dump-kinds shadow,: an empty ray kind (expected camera, extend or shadow)", "--dump-hits",
               "h.rthd", "--dump-kinds", "shadow,");
    EXPECT_ERR("rtsim: --dump-kinds camera: needs --dump-hits FILE", "--dump-kinds", "camera");
    EXPECT_ERR("rtsim: --dump-geometry g.stl: expected a file name ending in .obj or .ply", "--dump-geometry",
               "g.stl");
    EXPECT_ERR("rtsim: --dump-geometry .obj: expected a file name ending in .obj or .ply", "--dump-geometry", ".obj");
    EXPECT_ERR("rtsim: --dump-hits " + g_tmp + "/: expected a file name", "--dump-hits", g_tmp + "/");
    EXPECT_ERR("rtsim: --dump-hits /nonexistent/h.rthd: directory /nonexistent: No such file or directory",
               "--dump-hits", "/nonexistent/h.rthd");

    // Two outputs of one run never share a file, refused before anything is made.
    EXPECT_ERR("rtsim: --dump-hits " + g_tmp + "/x.ply and --dump-geometry " + g_tmp + "/./x.ply name one file "
               "(each output needs its own)", "--dump-hits", g_tmp + "/x.ply", "--dump-geometry", g_tmp + "/./x.ply");
    CHECK(::symlink(g_tmp.c_str(), (g_tmp + "/link").c_str()) == 0);
    EXPECT_ERR("rtsim: --trace " + g_tmp + "/link/w.fst and --dump-hits " + g_tmp + "/sub/../w.fst name one file "
               "(each output needs its own)", "--trace", g_tmp + "/link/w.fst", "--dump-hits",
               g_tmp + "/sub/../w.fst");
    EXPECT_ERR("rtsim: --dump-hits " + g_tmp + "/o9/image.exr: the run writes its own image.exr in --out " + g_tmp +
               "/o9 (each output needs its own file)", "--out", g_tmp + "/o9", "--dump-hits", g_tmp + "/o9/image.exr");
    EXPECT_ERR("rtsim: --dump-hits heat_nodes.png: the run writes its own heat_nodes.png in --out . (each output "
               "needs its own file)", "--out", ".", "--dump-hits", "heat_nodes.png");
    {
        struct stat st;
        CHECK(::stat((g_tmp + "/o9").c_str(), &st) != 0);   // nothing made
    }
    r = RUN_OK("--out", g_tmp + "/o9", "--dump-hits", g_tmp + "/o9/hits.rthd", "--dump-geometry",
               g_tmp + "/o9/image.exr.ply");
    CHECK_EQ(r.opt.dump_hits, g_tmp + "/o9/hits.rthd");

    // Flags.
    r = RUN_OK("--check", "--quiet");
    CHECK(r.opt.check && r.opt.quiet);
    r = RUN_OK("-q");
    CHECK(r.opt.quiet && !r.opt.check);

    // --set, repeatable, last wins; every type.
    r = RUN_OK("--set", "cache.ways=8", "--set=cache.enabled=false", "--set", "accel.clock_mhz=500.25",
               "--set", "cache.ways=2", "--set", "accel.traversal=restart-trail", "--set", "render.res=64x32");
    CHECK_NUM(r.params.get_int("cache.ways"), (int64_t)2);
    CHECK_EQ(r.params.source("cache.ways"), "--set");
    CHECK(!r.params.get_bool("cache.enabled"));
    CHECK_NUM(r.params.get_double("accel.clock_mhz"), 500.25);
    CHECK_EQ(r.params.get_string("accel.traversal"), "restart-trail");
    CHECK(r.opt.width == 64 && r.opt.height == 32);
    CHECK_NUM(r.opt.sets.size(), (size_t)6);
    CHECK_EQ(r.opt.sets[0], "cache.ways=8");

    // A flag and --set on one parameter: command-line order.
    r = RUN_OK("--spp", "3", "--set", "render.spp=5");
    CHECK_NUM(r.params.get_int("render.spp"), (int64_t)5);
    CHECK_EQ(r.params.source("render.spp"), "--set");
    r = RUN_OK("--set", "render.spp=5", "--spp", "3");
    CHECK_NUM(r.params.get_int("render.spp"), (int64_t)3);
    CHECK_EQ(r.params.source("render.spp"), "--spp");
    r = RUN_OK("--traversal", "short-stack:2", "--set", "accel.traversal=full-stack");
    CHECK_EQ(r.params.get_string("accel.traversal"), "full-stack");
    CHECK_NUM(r.params.get_int("accel.short_stack_k"), (int64_t)2);

    // Unambiguous abbreviations.
    r = RUN_OK("--sp", "6", "--eng", "golden");
    CHECK_NUM(r.params.get_int("render.spp"), (int64_t)6);
    CHECK_EQ(r.opt.engine, "golden");

    // "--" ends the options.
    r = RUN_OK("--out", g_tmp + "/out", "--spp", "2", "--");

    // --help / --version stop parsing; nothing else happens.
    rm_rf(g_tmp + "/never");
    r = run({"--help", "--out", g_tmp + "/never", "--bogus"});
    CHECK_NUM(r.rc, 0);
    CHECK(r.opt.help && !r.opt.version);
    CHECK(!exists(g_tmp + "/never"));
    r = run({"-h"});
    CHECK(r.rc == 0 && r.opt.help);
    r = run({"--version"});
    CHECK(r.rc == 0 && r.opt.version && !r.opt.help);
    r = run({"-V", "--spp", "zero"});
    CHECK(r.rc == 0 && r.opt.version);
    r = run({"--config", "/nonexistent/presets.json", "--help"});
    CHECK(r.rc == 0 && r.opt.help);
    CHECK_EQ(std::string(rtsim_version()).substr(0, 6), "rtsim ");
    CHECK(std::string(rtsim_version()).find(" (source ") != std::string::npos);

    // parse_cli on an empty Params registers the defaults.
    {
        std::string a0 = "rtsim", a1 = "--spp", a2 = "9", a3 = "--out", a4 = g_tmp + "/out";
        char *argv[] = {&a0[0], &a1[0], &a2[0], &a3[0], &a4[0], nullptr};
        CliOptions o;
        Params p;
        std::string err;
        CHECK_NUM(parse_cli(5, argv, o, p, err), 0);
        CHECK_NUM(p.get_int("render.spp"), (int64_t)9);
        CHECK(p.all().size() > 20);
    }
}

static void test_cli_errors()
{
    const std::string out = g_tmp + "/out";

    // Exact texts of the brief.
    EXPECT_ERR("rtsim: --set cache.ways=abc: not an integer", "--set", "cache.ways=abc");
    EXPECT_ERR("rtsim: --set cache.wayz=4: unknown parameter (did you mean cache.ways?)", "--set", "cache.wayz=4");
    // a flag's text of great length is shortened in the message
    const std::string longkey = std::string(3000, 'a') + "=1";
    EXPECT_ERR("rtsim: --set " + std::string(60, 'a') + "... (3002 bytes): unknown parameter", "--set", longkey);
    EXPECT_ERR("rtsim: --res 128by128: expected WxH with positive integers", "--res", "128by128");
    EXPECT_ERR("rtsim: --res 128by128: expected WxH with positive integers", "--res=128by128");

    // Unknown options, arguments.
    EXPECT_ERR("rtsim: unknown option --bogus", "--bogus");
    EXPECT_ERR("rtsim: unknown option --bogus", "--bogus=1");
    EXPECT_ERR("rtsim: unknown option --quite (did you mean --quiet?)", "--quite");
    EXPECT_ERR("rtsim: unknown option --seeds (did you mean --seed?)", "--seeds", "3");
    EXPECT_ERR("rtsim: unknown option --cache.ways (use --set cache.ways=4)", "--cache.ways=4");
    EXPECT_ERR("rtsim: unknown option --cache.ways (use --set cache.ways=VALUE)", "--cache.ways", "4");
    EXPECT_ERR("rtsim: option --trac is ambiguous (--trace, --trace-window)", "--trac", "x.fst");
    EXPECT_ERR("rtsim: option --s is ambiguous (--scene, --spp, --seed, --set)", "--s", "1");
    EXPECT_ERR("rtsim: unknown option -x", "-x");
    EXPECT_ERR("rtsim: unexpected argument scene.obj", "scene.obj");
    EXPECT_ERR("rtsim: unexpected argument extra", "--", "extra");

    // Missing values, values on flags.
    EXPECT_ERR("rtsim: --spp: missing value", "--spp");
    EXPECT_ERR("rtsim: --spp: missing value", "--spp=");
    EXPECT_ERR("rtsim: --scene: missing value", "--scene", "--spp", "4");
    EXPECT_ERR("rtsim: --set: missing value", "--set");
    EXPECT_ERR("rtsim: --config: missing value", "--config");
    EXPECT_ERR("rtsim: --check: takes no value", "--check=1");
    EXPECT_ERR("rtsim: --quiet: takes no value", "--quiet=yes");
    EXPECT_ERR("rtsim: --help: takes no value", "--help=x");

    // Out of range / malformed values of every option.
    EXPECT_ERR("rtsim: --res 0x128: expected WxH with positive integers", "--res", "0x128");
    EXPECT_ERR("rtsim: --spp 0: out of range (1..65536)", "--spp", "0");
    EXPECT_ERR("rtsim: --spp abc: not an integer", "--spp", "abc");
    EXPECT_ERR("rtsim: --seed -1: out of range (0..4294967295)", "--seed", "-1");
    EXPECT_ERR("rtsim: --seed 4294967296: out of range (0..4294967295)", "--seed=4294967296");
    EXPECT_ERR("rtsim: --max-cycles -5: out of range (>= 0)", "--max-cycles", "-5");
    EXPECT_ERR("rtsim: --max-cycles 1e6: not an integer", "--max-cycles", "1e6");
    EXPECT_ERR("rtsim: --bvh 3: not one of 2|4", "--bvh", "3");
    EXPECT_ERR("rtsim: --bvh bvh4: not one of 2|4", "--bvh=bvh4");
    EXPECT_ERR("rtsim: --engine verilator: expected rtl or golden", "--engine", "verilator");
    EXPECT_ERR("rtsim: --traversal short-stack:9: K out of range (1..8)", "--traversal", "short-stack:9");
    EXPECT_ERR("rtsim: --traversal short-stack:0: K out of range (1..8)", "--traversal", "short-stack:0");
    EXPECT_ERR("rtsim: --traversal short-stack:x: K is not an integer", "--traversal", "short-stack:x");
    EXPECT_ERR("rtsim: --traversal short-stack:: K is not an integer", "--traversal", "short-stack:");
    EXPECT_ERR("rtsim: --traversal full-stack:4: only short-stack takes :K", "--traversal", "full-stack:4");
    EXPECT_ERR("rtsim: --traversal bfs: expected full-stack, short-stack:K, restart-trail or parent-backtrack",
               "--traversal", "bfs");
    EXPECT_ERR("rtsim: --exec packet:32: expected packet:4, packet:8 or packet:16", "--exec", "packet:32");
    EXPECT_ERR("rtsim: --exec simd: expected simd:W[:while-while|:if-if][+persistent] with W = 4, 8, 16 or 32",
               "--exec=simd");
    EXPECT_ERR("rtsim: --exec packet: expected packet:4, packet:8 or packet:16", "--exec", "packet");
    EXPECT_ERR("rtsim: --exec simt: expected mimd, packet:W, stencil or simd:W[:while-while|:if-if][+persistent]",
               "--exec", "simt");
    EXPECT_ERR("rtsim: --set accel.slots=65: out of range (1..64)", "--set", "accel.slots=65");
    EXPECT_ERR("rtsim: --set cache.enabled=2: not a boolean (true|false)", "--set", "cache.enabled=2");
    EXPECT_ERR("rtsim: --set accel.exec=simd: not one of " + exec_codes().choices_text(), "--set",
               "accel.exec=simd");
    CHECK_EQ(exec_codes().choices_text(),
             "mimd|packet:4|packet:8|packet:16|stencil|simd:W[:if-if][+persistent] (W = 4, 8, 16, 32)");
    EXPECT_ERR("rtsim: --set accel.box_lanes=32: out of range (1..16)", "--set", "accel.box_lanes=32");
    EXPECT_ERR("rtsim: --set cache.ways: expected NAME=VALUE", "--set", "cache.ways");
    EXPECT_ERR("rtsim: --trace wave.vcd: expected a file name ending in .fst", "--trace", "wave.vcd");
    EXPECT_ERR("rtsim: --trace .fst: expected a file name ending in .fst", "--trace", ".fst");
    EXPECT_ERR("rtsim: --trace /nonexistent-dir/w.fst: directory /nonexistent-dir: No such file or directory",
               "--trace", "/nonexistent-dir/w.fst");
    EXPECT_ERR("rtsim: --trace-window 20:10: A must be less than B", "--trace", "w.fst", "--trace-window", "20:10");
    EXPECT_ERR("rtsim: --trace-window 7:7: A must be less than B", "--trace", "w.fst", "--trace-window", "7:7");
    const char *bad_windows[] = {"5", "a:b", "-1:5", "1:-5", "1:", ":5", "1:2:3", "0x:1", "+1:2"};
    for (const char *w : bad_windows) {
        Run r = run({"--trace", "w.fst", "--trace-window", w});
        check_num(r.rc, 2, w, __LINE__);
        check_eq(r.err, std::string("rtsim: --trace-window ") + w + ": expected A:B with non-negative integers",
                 w, __LINE__);
    }
    EXPECT_ERR("rtsim: --trace-window 10:20: needs --trace FILE.fst", "--trace-window", "10:20");

    // --scene must be an existing readable file.
    EXPECT_ERR("rtsim: --scene /nonexistent/x.obj: cannot open: No such file or directory",
               "--scene", "/nonexistent/x.obj");
    EXPECT_ERR("rtsim: --scene " + g_tmp + ": is a directory", "--scene", g_tmp);
    expect_not_regular("--scene", __LINE__);

    // --out that cannot be created.
    std::string file = temp_file("not a directory");
    EXPECT_ERR("rtsim: --out " + file + "/sub: cannot create directory: Not a directory", "--out", file + "/sub");
    EXPECT_ERR("rtsim: --out " + file + ": cannot create directory: Not a directory", "--out", file);
    EXPECT_ERR_PREFIX("rtsim: --out /proc/x/y: cannot create directory: ", "--out", "/proc/x/y");
    if (::geteuid() != 0) {
        // Root ignores permissions; as an ordinary user test both cases.
        std::string ro = g_tmp + "/ro";
        ::mkdir(ro.c_str(), 0555);
        EXPECT_ERR("rtsim: --out " + ro + "/x: cannot create directory: Permission denied", "--out", ro + "/x");
        EXPECT_ERR("rtsim: --out " + ro + ": not writable: Permission denied", "--out", ro);
        ::chmod(ro.c_str(), 0755);
    }

    // A failed command line changes nothing and creates nothing.
    {
        rm_rf(g_tmp + "/never");
        std::vector<std::string> store = {"rtsim", "--spp", "7", "--out", g_tmp + "/never", "--bvh", "8"};
        std::vector<char *> argv;
        for (std::string &s : store) argv.push_back(&s[0]);
        argv.push_back(nullptr);
        CliOptions o;
        o.scene = "keep";
        Params p;
        register_default_params(p);
        std::string err;
        CHECK_NUM(parse_cli((int)store.size(), argv.data(), o, p, err), 2);
        CHECK_EQ(err, "rtsim: --bvh 8: not one of 2|4");
        CHECK_EQ(o.scene, "keep");
        CHECK_NUM(p.get_int("render.spp"), (int64_t)2);
        CHECK(!exists(g_tmp + "/never"));
    }

    // Every error is one line starting with "rtsim: ".
    const std::vector<std::vector<std::string>> bad = {
        {"--bogus"}, {"--spp"}, {"--res", "1"}, {"--set", "x=1"}, {"--exec", "simd:4+speculative"},
        {"--config", "/nonexistent.json"}, {"--scene", "/nonexistent"}, {"--trace-window", "1:2"}};
    for (const auto &args : bad) {
        Run r = run(args);
        check(r.rc == 2 && r.err.compare(0, 7, "rtsim: ") == 0 && r.err.find('\n') == std::string::npos,
              args[0].c_str(), __LINE__);
    }
}

// ------------------------------------------------------------------ presets

static void test_presets()
{
    // Every shipped preset loads and the expected ones exist.
    std::string text = read_text(g_presets);
    cJSON *root = cJSON_Parse(text.c_str());
    CHECK(root != nullptr);
    const cJSON *ps = cJSON_GetObjectItemCaseSensitive(root, "presets");
    const cJSON *desc = cJSON_GetObjectItemCaseSensitive(root, "description");
    CHECK(cJSON_IsObject(ps));
    const char *required[] = {"default", "small-cache", "no-cache", "wide-dram", "big-stack"};
    for (const char *name : required)
        check(cJSON_GetObjectItemCaseSensitive(ps, name) != nullptr, name, __LINE__);
    int count = 0;
    for (const cJSON *m = ps ? ps->child : nullptr; m; m = m->next) {
        count++;
        std::string spec = g_presets + ":" + m->string;
        Run r = run({"--config", spec});
        check_num(r.rc, 0, spec.c_str(), __LINE__);
        if (r.rc) std::fprintf(stderr, "  %s\n", r.err.c_str());
        int changed = 0;
        for (const Param &q : r.params.all())
            if (q.source != "default") {
                changed++;
                check_eq(q.source, std::string("preset:") + m->string, q.name.c_str(), __LINE__);
            }
        check(changed == cJSON_GetArraySize(m), m->string, __LINE__);
        check(cJSON_IsString(cJSON_GetObjectItemCaseSensitive(desc, m->string)), m->string, __LINE__);
    }
    CHECK(count >= 8);
    cJSON_Delete(root);

    // Values and sources of some shipped presets.
    Run r = RUN_OK("--config", g_presets + ":small-cache");
    CHECK_NUM(r.params.get_int("cache.capacity_bytes"), (int64_t)8192);
    CHECK_EQ(r.params.source("cache.capacity_bytes"), "preset:small-cache");
    CHECK_EQ(r.params.source("cache.ways"), "default");
    CHECK_EQ(r.opt.configs[0], g_presets + ":small-cache");
    r = RUN_OK("--config=" + g_presets + ":no-cache");
    CHECK(!r.params.get_bool("cache.enabled"));
    r = RUN_OK("--config", g_presets + ":wide-dram");
    CHECK_NUM(r.params.get_int("dram.bytes_per_cycle"), (int64_t)64);
    r = RUN_OK("--config", g_presets + ":big-stack");
    CHECK_NUM(r.params.get_int("accel.stack_onchip"), (int64_t)32);
    r = RUN_OK("--config", g_presets + ":bvh4");
    CHECK_EQ(r.params.get_string("accel.bvh"), "4");
    // Default preset, default file.
    r = RUN_OK("--config", g_presets);
    for (const Param &q : r.params.all()) check_eq(q.source, "default", q.name.c_str(), __LINE__);
    r = RUN_OK("--config", ":wide-dram");
    CHECK_NUM(r.params.get_int("dram.bytes_per_cycle"), (int64_t)64);
    CHECK_EQ(r.params.source("dram.bytes_per_cycle"), "preset:wide-dram");

    // Precedence: --set and flags over presets, whatever the order.
    r = RUN_OK("--set", "cache.capacity_bytes=4096", "--config", g_presets + ":small-cache");
    CHECK_NUM(r.params.get_int("cache.capacity_bytes"), (int64_t)4096);
    CHECK_EQ(r.params.source("cache.capacity_bytes"), "--set");
    r = RUN_OK("--config", g_presets + ":small-cache", "--set", "cache.capacity_bytes=4096");
    CHECK_NUM(r.params.get_int("cache.capacity_bytes"), (int64_t)4096);
    r = RUN_OK("--spp", "8", "--config", g_presets + ":quick");
    CHECK_NUM(r.params.get_int("render.spp"), (int64_t)8);
    CHECK_EQ(r.params.source("render.spp"), "--spp");
    CHECK_EQ(r.params.source("render.res"), "preset:quick");
    CHECK(r.opt.width == 32 && r.opt.height == 32);
    r = RUN_OK("--traversal", "parent-backtrack", "--config", g_presets + ":short-stack-2");
    CHECK_EQ(r.params.get_string("accel.traversal"), "parent-backtrack");
    CHECK_NUM(r.params.get_int("accel.short_stack_k"), (int64_t)2);
    // Two presets: the later wins.
    r = RUN_OK("--config", g_presets + ":small-cache", "--config", g_presets + ":big-cache");
    CHECK_NUM(r.params.get_int("cache.capacity_bytes"), (int64_t)131072);
    CHECK_EQ(r.params.source("cache.capacity_bytes"), "preset:big-cache");

    // A file of our own: every type, enum as integer.
    std::string f = temp_file(
        "{\"presets\": {\"all\": {\"accel.slots\": 2, \"cache.enabled\": false, \"accel.clock_mhz\": 750.5,\n"
        " \"render.res\": \"16x8\", \"accel.traversal\": \"full-stack\", \"accel.bvh\": 4,\n"
        " \"sim.max_cycles\": 1e6}, \"default\": {\"render.spp\": 3}}}\n");
    r = RUN_OK("--config", f + ":all");
    CHECK_NUM(r.params.get_int("accel.slots"), (int64_t)2);
    CHECK(!r.params.get_bool("cache.enabled"));
    CHECK_NUM(r.params.get_double("accel.clock_mhz"), 750.5);
    CHECK(r.opt.width == 16 && r.opt.height == 8);
    CHECK_EQ(r.params.get_string("accel.traversal"), "full-stack");
    CHECK_EQ(r.params.get_string("accel.bvh"), "4");
    CHECK_NUM(r.params.get_int("sim.max_cycles"), (int64_t)1000000);
    r = RUN_OK("--config", f);
    CHECK_NUM(r.params.get_int("render.spp"), (int64_t)3);
    CHECK_EQ(r.params.source("render.spp"), "preset:default");

    // Errors.
    EXPECT_ERR("rtsim: --config /nonexistent/p.json: cannot open: No such file or directory",
               "--config", "/nonexistent/p.json");
    EXPECT_ERR("rtsim: --config /nonexistent/p.json:fast: cannot open: No such file or directory",
               "--config", "/nonexistent/p.json:fast");
    {
        // `--config :PRESET` reads CliOptions::presets_path, named in the message.
        std::vector<std::string> store = {"rtsim", "--config", ":x", "--out", g_tmp + "/out"};
        std::vector<char *> argv;
        for (std::string &s : store) argv.push_back(&s[0]);
        CliOptions o;
        o.presets_path = "/nonexistent/p.json";
        Params p;
        std::string err;
        CHECK_NUM(parse_cli((int)store.size(), argv.data(), o, p, err), 2);
        CHECK_EQ(err, "rtsim: --config :x: /nonexistent/p.json: cannot open: No such file or directory");
    }
    EXPECT_ERR("rtsim: --config " + g_tmp + ": is a directory", "--config", g_tmp);
    expect_not_regular("--config", __LINE__);
    {
        // A presets file over the limit.
        const std::string big = temp_file("");
        check(::truncate(big.c_str(), (off_t)kPresetsMaxBytes + 1) == 0, "truncate", __LINE__);
        EXPECT_ERR("rtsim: --config " + big + ": larger than the limit of 1048576 bytes (1048577 bytes)",
                   "--config", big);
    }

    std::string syn = temp_file("{\n  \"presets\": {\n    \"a\": {\"cache.ways\": 2,}\n  }\n}\n");
    EXPECT_ERR_PREFIX("rtsim: --config " + syn + ":a: JSON syntax error at line 3, column ", "--config", syn + ":a");
    std::string syn2 = temp_file("{\"presets\": {\n\"a\": {}\n\"b\": {}\n}}\n");
    EXPECT_ERR("rtsim: --config " + syn2 + ": JSON syntax error at line 3, column 1", "--config", syn2);
    std::string syn3 = temp_file("{\"presets\": {}}\n\n\ngarbage\n");
    EXPECT_ERR("rtsim: --config " + syn3 + ": JSON syntax error at line 4, column 1", "--config", syn3);
    std::string empty = temp_file("");
    EXPECT_ERR("rtsim: --config " + empty + ": JSON syntax error at line 1, column 1", "--config", empty);

    std::string two = temp_file("{\"presets\": {\"default\": {}, \"a\": {}}}");
    EXPECT_ERR("rtsim: --config " + two + ":nope: unknown preset nope (available: default, a)",
               "--config", two + ":nope");
    std::string none = temp_file("{\"presets\": {}}");
    EXPECT_ERR("rtsim: --config " + none + ": unknown preset default (available: none)", "--config", none);

    std::string uk = temp_file("{\"presets\": {\"a\": {\"cache.ways\": 2, \"cache.wayz\": 4}}}");
    EXPECT_ERR("rtsim: --config " + uk + ":a: unknown key /presets/a/cache.wayz (did you mean cache.ways?)",
               "--config", uk + ":a");
    // JSON pointer escapes (a preset name with '/' is reachable through load_preset only).
    std::string uk2 = temp_file("{\"presets\": {\"x/y~z\": {\"qqqqqqqq\": 4}}}");
    {
        Params p;
        register_default_params(p);
        CHECK_EQ(p.load_preset(uk2, "x/y~z", uk2 + ":x/y~z"),
                 "rtsim: --config " + uk2 + ":x/y~z: unknown key /presets/x~1y~0z/qqqqqqqq");
    }
    std::string top = temp_file("{\"presets\": {}, \"presetz\": {}}");
    EXPECT_ERR("rtsim: --config " + top + ": unknown key /presetz (expected presets, description, comparisons, "
               "comparison_description)",
               "--config", top);
    std::string nop = temp_file("{\"description\": {}}");
    EXPECT_ERR("rtsim: --config " + nop + ": no \"presets\" object", "--config", nop);
    std::string arr = temp_file("[1, 2]");
    EXPECT_ERR("rtsim: --config " + arr + ": expected a JSON object at the top level", "--config", arr);
    std::string pso = temp_file("{\"presets\": [1]}");
    EXPECT_ERR("rtsim: --config " + pso + ": /presets: expected an object, got an array", "--config", pso);
    std::string pno = temp_file("{\"presets\": {\"a\": 5}}");
    EXPECT_ERR("rtsim: --config " + pno + ":a: /presets/a: expected an object, got an integer", "--config", pno + ":a");

    struct TypeCase { const char *json; const char *want; };
    const TypeCase types[] = {
        {"\"cache.ways\": \"8\"", "/presets/a/cache.ways: expected an integer, got a string"},
        {"\"cache.ways\": 2.5", "/presets/a/cache.ways: expected an integer, got 2.5"},
        {"\"cache.ways\": true", "/presets/a/cache.ways: expected an integer, got a boolean"},
        {"\"cache.ways\": null", "/presets/a/cache.ways: expected an integer, got null"},
        {"\"cache.enabled\": 1", "/presets/a/cache.enabled: expected true or false, got an integer"},
        {"\"cache.enabled\": \"false\"", "/presets/a/cache.enabled: expected true or false, got a string"},
        {"\"accel.clock_mhz\": \"fast\"", "/presets/a/accel.clock_mhz: expected a number, got a string"},
        {"\"render.res\": 128", "/presets/a/render.res: expected a string, got an integer"},
        {"\"accel.traversal\": [\"full-stack\"]", "/presets/a/accel.traversal: expected a string, got an array"},
        {"\"accel.traversal\": {}", "/presets/a/accel.traversal: expected a string, got an object"},
        {"\"cache.ways\": 0", "/presets/a/cache.ways = 0: out of range (1..1024)"},
        {"\"accel.short_stack_k\": 9", "/presets/a/accel.short_stack_k = 9: out of range (1..8)"},
        {"\"accel.bvh\": 3", "/presets/a/accel.bvh = 3: not one of 2|4"},
        {"\"accel.traversal\": \"dfs\"",
         "/presets/a/accel.traversal = dfs: not one of full-stack|short-stack|restart-trail|parent-backtrack"},
        {"\"render.res\": \"big\"", "/presets/a/render.res = big: expected WxH with positive integers"},
        {"\"accel.clock_mhz\": 0.5", "/presets/a/accel.clock_mhz = 0.5: out of range (1..100000)"},
    };
    for (const TypeCase &t : types) {
        std::string path = temp_file(std::string("{\"presets\": {\"a\": {") + t.json + "}}}");
        Run e = run({"--config", path + ":a"});
        check_num(e.rc, 2, t.json, __LINE__);
        check_eq(e.err, "rtsim: --config " + path + ":a: " + t.want, t.json, __LINE__);
    }

    // A failing preset changes nothing (even its good keys).
    {
        std::string path = temp_file("{\"presets\": {\"a\": {\"accel.slots\": 2, \"cache.ways\": \"x\"}}}");
        Params p;
        register_default_params(p);
        std::string e = p.load_preset(path, "a", "SPEC");
        CHECK_EQ(e, "rtsim: --config SPEC: " + path + ": /presets/a/cache.ways: expected an integer, got a string");
        CHECK_NUM(p.get_int("accel.slots"), (int64_t)16);
        CHECK_EQ(p.source("accel.slots"), "default");
        CHECK_EQ(p.load_preset(path, "b", path + ":b"),
                 "rtsim: --config " + path + ":b: unknown preset b (available: a)");
    }
}

// ------------------------------------------------------------------ config.json

static const cJSON *member(const cJSON *o, const char *name)
{
    return cJSON_GetObjectItemCaseSensitive(o, name);
}

static void test_config_json()
{
    const std::string out = g_tmp + "/cfgout";
    Run r = RUN_OK("--out", out, "--config", g_presets + ":small-cache", "--set", "cache.ways=8", "--spp", "3",
                   "--traversal", "short-stack:4", "--engine", "golden", "--max-cycles", "9007199254740993",
                   "--set", "accel.clock_mhz=333.3", "--trace", out + "/t.fst", "--trace-window", "5:9");
    CHECK_EQ(write_config_json(r.opt, r.params), "");
    std::string text = read_text(out + "/config.json");
    CHECK(!text.empty() && text.back() == '\n');
    for (const std::string &n : list_dir(out)) CHECK(n.find(".tmp") == std::string::npos);
    // Integers are written exactly, even beyond 2^53.
    CHECK(text.find("\"sim.max_cycles\": 9007199254740993") != std::string::npos);

    cJSON *root = cJSON_Parse(text.c_str());
    CHECK(root != nullptr);
    const cJSON *params = member(root, "params");
    const cJSON *source = member(root, "source");
    const cJSON *runo = member(root, "run");
    CHECK(cJSON_IsObject(params) && cJSON_IsObject(source) && cJSON_IsObject(runo));

    // Every parameter, in registration order, in both objects.
    size_t k = 0;
    const cJSON *pv = params ? params->child : nullptr;
    const cJSON *sv = source ? source->child : nullptr;
    for (const Param &q : r.params.all()) {
        check(pv && sv && q.name == pv->string && q.name == sv->string, q.name.c_str(), __LINE__);
        if (!pv || !sv) break;
        check(cJSON_IsString(sv) && q.source == sv->valuestring, q.name.c_str(), __LINE__);
        switch (q.type) {
        case ParamType::Int: check(cJSON_IsNumber(pv), q.name.c_str(), __LINE__); break;
        case ParamType::Bool: check(cJSON_IsBool(pv), q.name.c_str(), __LINE__); break;
        case ParamType::Double: check(cJSON_IsNumber(pv) && pv->valuedouble == q.d, q.name.c_str(), __LINE__); break;
        default: check(cJSON_IsString(pv) && q.s == pv->valuestring, q.name.c_str(), __LINE__); break;
        }
        pv = pv->next;
        sv = sv->next;
        k++;
    }
    CHECK(pv == nullptr && sv == nullptr);
    CHECK_NUM(k, r.params.all().size());

    // Nothing switched off: "effective" is empty.
    CHECK(cJSON_IsObject(member(root, "effective")) && member(root, "effective")->child == nullptr);
    CHECK_NUM(member(params, "cache.capacity_bytes")->valuedouble, 8192.0);
    CHECK_EQ(member(source, "cache.capacity_bytes")->valuestring, "preset:small-cache");
    CHECK_NUM(member(params, "cache.ways")->valuedouble, 8.0);
    CHECK_EQ(member(source, "cache.ways")->valuestring, "--set");
    CHECK_NUM(member(params, "render.spp")->valuedouble, 3.0);
    CHECK_EQ(member(source, "render.spp")->valuestring, "--spp");
    CHECK_NUM(member(params, "accel.short_stack_k")->valuedouble, 4.0);
    CHECK_EQ(member(source, "accel.short_stack_k")->valuestring, "--traversal");
    CHECK_NUM(member(params, "accel.slots")->valuedouble, 16.0);
    CHECK_EQ(member(source, "accel.slots")->valuestring, "default");
    CHECK_NUM(member(params, "accel.clock_mhz")->valuedouble, 333.3);
    CHECK(cJSON_IsTrue(member(params, "cache.enabled")));
    CHECK_EQ(member(params, "render.res")->valuestring, "128x128");
    CHECK_EQ(member(params, "accel.bvh")->valuestring, "2");
    CHECK_EQ(member(params, "accel.traversal")->valuestring, "short-stack");

    CHECK_EQ(member(runo, "engine")->valuestring, "golden");
    CHECK_EQ(member(runo, "out")->valuestring, out);
    CHECK_EQ(member(runo, "scene")->valuestring, "");
    CHECK_EQ(member(runo, "trace")->valuestring, out + "/t.fst");
    CHECK(cJSON_GetArraySize(member(runo, "trace_window")) == 2 &&
          cJSON_GetArrayItem(member(runo, "trace_window"), 1)->valuedouble == 9.0);
    CHECK(cJSON_IsFalse(member(runo, "check")) && cJSON_IsFalse(member(runo, "quiet")));
    CHECK_NUM(cJSON_GetArraySize(member(runo, "argv")), (int)r.opt.argv.size());
    CHECK_EQ(cJSON_GetArrayItem(member(runo, "argv"), 0)->valuestring, "rtsim");
    CHECK_NUM(cJSON_GetArraySize(member(runo, "configs")), 1);
    cJSON_Delete(root);

    // Params::to_json alone; string escaping.
    Params p;
    p.add_string("a.s", "q\"uote\\back\nline", "", "odd string");
    p.add_double("a.d", 0.1, 0, 1, "", "a double");
    p.add_bool("a.b", false, "", "a bool");
    root = cJSON_Parse(p.to_json().c_str());
    CHECK(root != nullptr);
    CHECK_EQ(member(member(root, "params"), "a.s")->valuestring, "q\"uote\\back\nline");
    CHECK_NUM(member(member(root, "params"), "a.d")->valuedouble, 0.1);
    CHECK(cJSON_IsFalse(member(member(root, "params"), "a.b")));
    CHECK(member(root, "run") == nullptr);
    cJSON_Delete(root);

    // render.mis under render.nee=false: kept as set in "params", false in "effective".
    {
        Run e = RUN_OK("--out", out, "--set", "render.nee=false");
        CHECK(effective_bool(e.params, "render.mis") == false);
        std::string because;
        CHECK(effective_bool(e.params, "render.nee", &because) == false && because.empty());
        cJSON *c = cJSON_Parse(config_json(e.opt, e.params).c_str());
        const cJSON *mis = member(member(c, "effective"), "render.mis");
        CHECK(cJSON_IsTrue(member(member(c, "params"), "render.mis")));
        CHECK(cJSON_IsFalse(member(mis, "value")));
        CHECK_EQ(cJSON_IsString(member(mis, "because")) ? member(mis, "because")->valuestring : "",
                 "render.nee=false");
        CHECK(member(c, "effective")->child == mis && mis->next == nullptr);
        cJSON_Delete(c);
        Run f = RUN_OK("--out", out, "--set", "render.nee=false", "--set", "render.mis=false");
        CHECK(effective_bool(f.params, "render.mis", &because) == false && because.empty());
        Run g = RUN_OK("--out", out);
        CHECK(effective_bool(g.params, "render.mis", &because) == true && because.empty());
    }

    // Write error.
    CliOptions bad = r.opt;
    bad.out_dir = "/nonexistent-dir";
    CHECK_EQ(write_config_json(bad, r.params),
             "rtsim: cannot write /nonexistent-dir/config.json: No such file or directory");
}

// ------------------------------------------------------------------ stats

static void test_stats()
{
    // The known line.
    {
        Stats s;
        s.add("sim.cycles", 1234, "simulated cycles", "cycles");
        CHECK_EQ(s.to_txt(), "sim.cycles  1234  # simulated cycles (cycles)\n");
    }

    // Alignment, order, value formats, comments.
    Stats s;
    s.add("sim.cycles", (uint64_t)1234, "simulated cycles", "cycles");
    s.add("sim.rays", 7, "rays traced", "rays");
    s.add("cache.hit_rate", 0.5, "hits per line access");
    s.add("cache.third", 1.0 / 3.0, "", "ratio");
    s.add("cache.big", std::numeric_limits<uint64_t>::max(), "max u64");
    s.add("sim.neg", (int64_t)-42);
    s.add("sim.huge", 1e20, "large double", "x");
    s.add("sim.nan", std::nan(""), "not a number");
    s.add("sim.inf", -HUGE_VAL);
    s.add("a.b.c.deep", true, "nested", "flag");
    s.add("sim.float", 0.25f);
    CHECK_NUM(s.size(), (size_t)11);
    CHECK(s.has("cache.third") && !s.has("cache") && !s.has("nope"));
    CHECK(s.find("sim.rays")->kind == Stats::Kind::Int && s.find("sim.rays")->i == 7);
    CHECK(s.find("cache.big")->kind == Stats::Kind::UInt);
    CHECK(s.find("sim.float")->kind == Stats::Kind::Double);
    const std::string want =
        "sim.cycles                      1234  # simulated cycles (cycles)\n"
        "sim.rays                           7  # rays traced (rays)\n"
        "cache.hit_rate                   0.5  # hits per line access\n"
        "cache.third                 0.333333  # (ratio)\n"
        "cache.big       18446744073709551615  # max u64\n"
        "sim.neg                          -42\n"
        "sim.huge                       1e+20  # large double (x)\n"
        "sim.nan                          nan  # not a number\n"
        "sim.inf                         -inf\n"
        "a.b.c.deep                         1  # nested (flag)\n"
        "sim.float                       0.25\n";
    CHECK_EQ(s.to_txt(), want);
    CHECK_EQ(Stats().to_txt(), "");

    // JSON tree.
    std::string js = s.to_json();
    CHECK(js.find("\"big\": 18446744073709551615") != std::string::npos);
    CHECK(js.find("\"nan\": null") != std::string::npos);
    cJSON *root = cJSON_Parse(js.c_str());
    CHECK(root != nullptr);
    const cJSON *sim = member(root, "sim");
    const cJSON *cache = member(root, "cache");
    CHECK(cJSON_IsObject(sim) && cJSON_IsObject(cache));
    CHECK_NUM(member(sim, "cycles")->valuedouble, 1234.0);
    CHECK_NUM(member(sim, "rays")->valuedouble, 7.0);
    CHECK_NUM(member(sim, "neg")->valuedouble, -42.0);
    CHECK_NUM(member(sim, "huge")->valuedouble, 1e20);
    CHECK(cJSON_IsNull(member(sim, "nan")) && cJSON_IsNull(member(sim, "inf")));
    CHECK_NUM(member(cache, "hit_rate")->valuedouble, 0.5);
    CHECK_NUM(member(cache, "third")->valuedouble, 1.0 / 3.0); // round-trips exactly
    CHECK_NUM(member(member(member(member(root, "a"), "b"), "c"), "deep")->valuedouble, 1.0);
    // Groups in order of their first member; members in insertion order.
    CHECK(root && root->child && std::string(root->child->string) == "sim");
    CHECK(root && root->child && root->child->next && std::string(root->child->next->string) == "cache");
    CHECK(root && root->child && root->child->next && root->child->next->next &&
          std::string(root->child->next->next->string) == "a");
    CHECK_NUM(cJSON_GetArraySize(sim), 7);
    CHECK(sim && sim->child && std::string(sim->child->string) == "cycles");
    cJSON_Delete(root);
    {
        Stats one;
        one.add("sim.cycles", 5);
        CHECK_EQ(one.to_json(), "{\n  \"sim\": {\n    \"cycles\": 5\n  }\n}\n");
        CHECK_EQ(Stats().to_json(), "{}\n");
    }

    // Programming errors.
    CHECK_THROWS(std::invalid_argument, s.add("sim.cycles", 1));
    CHECK_THROWS(std::invalid_argument, s.add("sim", 1));            // already a group
    CHECK_THROWS(std::invalid_argument, s.add("sim.cycles.x", 1));   // below a value
    CHECK_THROWS(std::invalid_argument, s.add("", 1));
    CHECK_THROWS(std::invalid_argument, s.add("a..b", 1));
    CHECK_THROWS(std::invalid_argument, s.add(".a", 1));
    CHECK_THROWS(std::invalid_argument, s.add("a b", 1));
    CHECK_NUM(s.size(), (size_t)11);
    Stats c = s;
    c.clear();
    CHECK(c.size() == 0 && !c.has("sim.cycles"));
    c.add("sim", 1); // allowed again after clear
    CHECK(c.has("sim"));

    // Atomic writes.
    mode_t old_mask = ::umask(022);
    const std::string dir = g_tmp + "/stats";
    ::mkdir(dir.c_str(), 0755);
    CHECK_EQ(s.write_txt(dir + "/stats.txt"), "");
    CHECK_EQ(s.write_json(dir + "/stats.json"), "");
    CHECK_EQ(read_text(dir + "/stats.txt"), s.to_txt());
    CHECK_EQ(read_text(dir + "/stats.json"), s.to_json());
    struct stat st;
    CHECK(::stat((dir + "/stats.txt").c_str(), &st) == 0 && (st.st_mode & 0777) == 0644);
    // Overwrite an existing file.
    Stats s2;
    s2.add("sim.cycles", 1);
    CHECK_EQ(s2.write_txt(dir + "/stats.txt"), "");
    CHECK_EQ(read_text(dir + "/stats.txt"), "sim.cycles  1\n");
    std::vector<std::string> names = list_dir(dir);
    CHECK_NUM(names.size(), (size_t)2);
    for (const std::string &n : names) check(n.find(".tmp") == std::string::npos, n.c_str(), __LINE__);
    // A failed write leaves neither the file nor a temporary.
    CHECK_EQ(s.write_txt(dir + "/missing/stats.txt"),
             "rtsim: cannot write " + dir + "/missing/stats.txt: No such file or directory");
    CHECK_EQ(write_text(dir, "x").substr(0, 21 + dir.size()), "rtsim: cannot write " + dir + ":");
    CHECK(is_dir(dir));
    names = list_dir(dir);
    CHECK_NUM(names.size(), (size_t)2);
    for (const std::string &n : names) check(n.find(".tmp") == std::string::npos, n.c_str(), __LINE__);
    CHECK_EQ(write_text(dir + "/empty.txt", ""), "");
    CHECK_EQ(read_text(dir + "/empty.txt"), "");
    ::umask(old_mask);
}

// ------------------------------------------------------------------ help

static void test_help()
{
    Params p;
    register_default_params(p);
    std::string h = cli_help(p);
    CHECK_EQ(h.substr(0, 24), "Usage: rtsim [OPTION]...");
    for (const Param &q : p.all()) {
        check(h.find(q.name) != std::string::npos, q.name.c_str(), __LINE__);
        // The parameter's line holds its default, unit and description.
        size_t at = h.find("  " + q.name + " ");
        check(at != std::string::npos, q.name.c_str(), __LINE__);
        if (at == std::string::npos) continue;
        std::string line = h.substr(at, h.find('\n', at) - at);
        check(line.find(" " + q.default_text() + " ") != std::string::npos, q.name.c_str(), __LINE__);
        if (!q.unit.empty()) check(line.find(" " + q.unit + " ") != std::string::npos, q.name.c_str(), __LINE__);
        check(line.find(q.description) != std::string::npos, q.name.c_str(), __LINE__);
    }
    const char *opts[] = {"--scene FILE", "--res WxH", "--spp N", "--seed N", "--out DIR",
                          "--config FILE[:PRESET]", "--set NAME=VALUE", "--engine rtl|golden",
                          "--traversal SCHEME", "--exec mimd|packet:W|stencil", "--bvh 2|4", "--max-cycles N",
                          "--trace FILE.fst", "--trace-window A:B", "--dump-hits FILE", "--dump-kinds LIST",
                          "--dump-geometry FILE.obj|.ply", "--check", "--quiet", "--help", "--version"};
    for (const char *o : opts) check(h.find(o) != std::string::npos, o, __LINE__);
    CHECK(h.find("(default: 128x128)") != std::string::npos);
    CHECK(h.find("(default: rtl)") != std::string::npos);
    CHECK(h.find("(default: out)") != std::string::npos);
    CHECK(h.find("(default: short-stack)") != std::string::npos);
    CHECK(h.find("(default: 0)") != std::string::npos);
    // Help shows the registered defaults whatever the current values.
    CHECK_EQ(p.set_text("render.spp", "99", "--set"), "");
    CHECK_EQ(cli_help(p), h);
    CHECK_EQ(cli_help(Params()), h);
}

// ------------------------------------------------------------------ codes

// The name-to-code tables (rt_codes.h): each registered enum's choices are its
// table's names, each name gives its code, and an unknown name is refused.
static void test_codes()
{
    Params p;
    register_default_params(p);
    const std::vector<std::pair<const CodeTable *, std::vector<std::pair<std::string, uint32_t>>>> want = {
        {&traversal_codes(), {{"full-stack", RT_TRAV_FULL_STACK}, {"short-stack", RT_TRAV_SHORT_STACK},
                              {"restart-trail", RT_TRAV_RESTART_TRAIL},
                              {"parent-backtrack", RT_TRAV_PARENT_BACKTRACK}}},
        {&bvh_codes(), {{"2", 2}, {"4", 4}}},
        {&exec_codes(), {{"mimd", 0x000}, {"packet:4", 0x400}, {"packet:8", 0x1400}, {"packet:16", 0x2400},
                         {"stencil", 0x800},
                         // simd: exec 3, W = 4 << [13:12], [14] 1 while-while / 0 if-if, [15] 1 persistent
                         {"simd:4", 0x4c00}, {"simd:8", 0x5c00}, {"simd:16", 0x6c00}, {"simd:32", 0x7c00},
                         {"simd:4:if-if", 0x0c00}, {"simd:8:if-if", 0x1c00}, {"simd:16:if-if", 0x2c00},
                         {"simd:32:if-if", 0x3c00}, {"simd:4+persistent", 0xcc00}, {"simd:8+persistent", 0xdc00},
                         {"simd:16+persistent", 0xec00}, {"simd:32+persistent", 0xfc00},
                         {"simd:4:if-if+persistent", 0x8c00}, {"simd:8:if-if+persistent", 0x9c00},
                         {"simd:16:if-if+persistent", 0xac00}, {"simd:32:if-if+persistent", 0xbc00}}},
        {&rr_codes(), {{"off", RT_RR_OFF}, {"half", RT_RR_HALF}, {"avg", RT_RR_AVG}, {"max", RT_RR_MAX}}},
        {&rr_of_codes(), {{"albedo", RT_RR_OF_ALBEDO}, {"throughput", RT_RR_OF_THROUGHPUT}}},
        {&hemisphere_codes(), {{"cosine", RT_HEMI_COSINE}, {"uniform", RT_HEMI_UNIFORM}}},
        {&light_select_codes(), {{"uniform", RT_LSEL_UNIFORM}, {"power", RT_LSEL_POWER}}},
        {&sphere_sampling_codes(), {{"cap", RT_SPHERE_SAMPLE_CAP}, {"area", RT_SPHERE_SAMPLE_AREA}}},
        {&wavefront_codes(), {{"compact", RT_WAVE_COMPACT}, {"stencil", RT_WAVE_STENCIL}}},
        {&engine_codes(), {{"rtl", RT_HIT_DUMP_ENGINE_RTL}, {"golden", RT_HIT_DUMP_ENGINE_GOLDEN}}},
    };
    CHECK_NUM(code_tables().size(), want.size());
    for (size_t i = 0; i < want.size() && i < code_tables().size(); i++) {
        const CodeTable &t = *want[i].first;
        CHECK(code_tables()[i] == &t);
        // a parameter's table, or a flag's (--engine)
        const bool is_param = t.key()[0] != '-';
        const Param *reg = p.find(t.key());
        CHECK(is_param == (reg != nullptr && reg->type == ParamType::Enum));
        if (reg)
            CHECK(reg->choices == t.names());
        CHECK_NUM(t.entries().size(), want[i].second.size());
        for (const auto &[name, code] : want[i].second) {
            uint32_t got = 0xdeadbeefu;
            CHECK_EQ(t.code_of(name, got), "");
            CHECK_NUM(got, code);
            CHECK_EQ(std::string(t.name_of(code) ? t.name_of(code) : "(none)"), name);
            if (is_param) {
                Params q;
                register_default_params(q);
                CHECK_EQ(q.set_text(t.key(), name, "t"), "");
                CHECK_NUM(param_code(q, t), code);
            }
        }
        uint32_t got = 7;
        CHECK_EQ(t.code_of("bogus", got),
                 "rtsim: " + std::string(t.key()) + "=bogus: not one of " + t.choices_text());
        CHECK_NUM(got, 7u);
        CHECK(!t.has("bogus"));
        CHECK(!t.has(""));
    }
    CHECK_EQ(traversal_codes().choices_text(), "full-stack|short-stack|restart-trail|parent-backtrack");
    CHECK_EQ(exec_codes().choices_prose().substr(0, 54), "mimd, packet:4, packet:8, packet:16, stencil, simd:4, ");
    CHECK(traversal_codes().name_of(4) == nullptr);

    // the exec codes are the MODE register's exec and packet width fields
    const std::vector<std::tuple<std::string, uint32_t, uint32_t>> execs = {
        {"mimd", RT_MODE_EXEC_MIMD, 1}, {"packet:4", RT_MODE_EXEC_PACKET, 4},
        {"packet:8", RT_MODE_EXEC_PACKET, 8}, {"packet:16", RT_MODE_EXEC_PACKET, 16},
        {"stencil", RT_MODE_EXEC_STENCIL, 1}, {"simd:32:if-if", RT_MODE_EXEC_SIMD, 1}};
    for (const auto &[name, mode, width] : execs) {
        uint32_t c = 0;
        CHECK_EQ(exec_codes().code_of(name, c), "");
        CHECK_NUM(exec_mode_of(c), mode);
        CHECK_NUM(packet_width_of(c), width);
        CHECK_NUM(simd_width_of(c), mode == RT_MODE_EXEC_SIMD ? 32u : 0u);
        CHECK_NUM(c & ~RT_MODE_MASK, 0u);
    }

    // a table that lost a name the registry accepts fails loudly, naming both
    const CodeTable short_rr("render.rr", {{"off", RT_RR_OFF}});
    uint32_t c = 9;
    CHECK_EQ(param_code(p, short_rr, c), "rtsim: render.rr=max: not one of off");
    CHECK_NUM(c, 9u);
    CHECK_THROWS(std::logic_error, param_code(p, short_rr));

    // the MODE and hit flag helpers of rt_regs.h
    const uint32_t mode = RT_MODE(RT_TRAV_PARENT_BACKTRACK, 8, 1, 1) | RT_MODE_EXEC(RT_MODE_EXEC_PACKET, 2);
    CHECK_NUM(mode, 0x2783u);
    CHECK_NUM(RT_MODE_GET(mode, SCHEME), 3u);
    CHECK_NUM(RT_MODE_GET(mode, SHORT_K), 8u);
    CHECK_NUM(RT_MODE_GET(mode, ARITY4), 1u);
    CHECK_NUM(RT_MODE_GET(mode, ANY_HIT), 1u);
    CHECK_NUM(RT_MODE_GET(mode, EXEC), RT_MODE_EXEC_PACKET);
    CHECK_NUM(RT_MODE_GET(mode, PACKET_WCODE), 2u);
    CHECK_NUM(RT_MODE_GET(0xffffffffu, SHORT_K), 15u);
    CHECK_NUM(RT_HIT_FLAGS(1, RT_TRAV_ERR_VISITS), 0x801u);
    CHECK_NUM(RT_HIT_FLAGS_HIT(0x801u), 1u);
    CHECK_NUM(RT_HIT_FLAGS_STATUS(0x801u), (uint32_t)RT_TRAV_ERR_VISITS);
    CHECK_NUM(RT_HIT_FLAGS_HIT(0xf00u), 0u);
    CHECK_NUM(RT_HIT_FLAGS_STATUS(0xf0ffu), 0u);

    // the stat tables: slot-cycle classes in code order, counters named once
    for (uint32_t k = 0; k < RT_REG_SLOTS_COUNT; k++)
        CHECK_NUM(kSlotCycleClasses[k].code, k);
    CHECK_EQ(std::string(kSlotCycleClasses[RT_CYC_MEM].stat), "memory");
    CHECK_EQ(std::string(kSlotCycleClasses[RT_CYC_IDLE].stat), "idle");
    for (uint32_t a = 0; a < RT_REG_CTR_COUNT; a++)
        for (uint32_t b = a + 1; b < RT_REG_CTR_COUNT; b++)
            CHECK(std::string(kTravCounterStats[a].name) != kTravCounterStats[b].name);
    CHECK_EQ(std::string(kTravCounterStats[0].name), "nodes");
    CHECK_EQ(std::string(kTravCounterStats[RT_REG_CTR_COUNT - 1].name), "fill_bytes");
}

int main(int argc, char **argv)
{
    // A read that blocks (a FIFO taken for a scene) ends the suite as a failure.
    ::alarm(120);
    g_presets = argc > 1 ? argv[1] : kDefaultPresetsPath;
    if (!exists(g_presets)) {
        std::fprintf(stderr, "test_cli: %s not found (run from the repository root or pass the presets path)\n",
                     g_presets.c_str());
        std::printf("sim-cli: 0 checks, 0 failed -> FAIL\n");
        return 1;
    }
    char tmpl[] = "/tmp/test_cli.XXXXXX";
    if (!::mkdtemp(tmpl)) {
        std::perror("mkdtemp");
        return 1;
    }
    g_tmp = tmpl;

    test_registry();
    test_cli_good();
    test_cli_errors();
    test_presets();
    test_config_json();
    test_stats();
    test_help();
    test_codes();

    rm_rf(g_tmp);
    for (const std::string &f : g_tempfiles) ::unlink(f.c_str());

    bool pass = g_checks > 0 && g_failed == 0;
    std::printf("sim-cli: %d checks, %d failed -> %s\n", g_checks, g_failed, pass ? "PASS" : "FAIL");
    return pass ? 0 : 1;
}
