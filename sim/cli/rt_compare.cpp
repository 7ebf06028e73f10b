// rt_compare.cpp - see rt_compare.h.
#include "rt_compare.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "rt_atomic_file.h"
#include "rt_cli.h"
#include "rt_params.h"
#include "rt_runs.h"

namespace rtsim {

namespace {

const char *const kUsage =
    "usage: rtsim compare --scene S [--traversal A,B,...] [--exec X,Y,...] [--bvh 2,4] [-j N]\n"
    "                     --out DIR [rtsim options ...]\n"
    "Runs the same workload under every combination (default: the four traversal schemes, mimd,\n"
    "BVH2), each in DIR/<combination>/, checks that the images are bit-identical and prints the\n"
    "figures side by side (also DIR/compare.csv and DIR/compare.json).\n";

struct Run {
    std::string name, traversal, exec, bvh, dir;
    std::vector<std::string> args;
    double clock_mhz = 1000;
    int status = -1;                       // exit code, -1 not run
    std::map<std::string, std::string> stats;
};

double num(const std::map<std::string, std::string> &m, const std::string &k) { return stat_num(m, k); }

// The scheme-specific traversal state of a slot in bits (docs/traversal.md,
// State per ray): the stack or trail a scheme keeps on chip; "-" for packets.
std::string state_bits(const Run &r, const Params &p)
{
    if (r.exec.rfind("packet", 0) == 0)
        return "-";
    const std::string t = p.get_string("accel.traversal");
    long bits = 0;
    if (t == "full-stack")
        bits = 8 * 64 + 32;
    else if (t == "short-stack")
        bits = 73 * p.get_int("accel.short_stack_k") + 192;
    else if (t == "restart-trail")
        bits = 192;
    else
        bits = 42;
    return std::to_string(bits);
}

int fail2(const std::string &msg)
{
    std::fprintf(stderr, "%s\n", msg.c_str());
    return 2;
}

}  // namespace

int compare_main(int argc, char **argv, const std::string &self)
{
    std::vector<std::string> traversals = {"full-stack", "short-stack", "restart-trail",
                                           "parent-backtrack"};
    std::vector<std::string> execs = {"mimd"}, bvhs = {"2"}, pass;
    std::string out;
    long jobs = sysconf(_SC_NPROCESSORS_ONLN);
    bool quiet = false;
    for (int i = 1; i < argc; i++) {
        std::string a = argv[i], v;
        auto value = [&](const char *name) -> bool {
            const std::string n = name, eq = n + "=";
            if (a == n) {
                if (i + 1 >= argc)
                    return false;
                v = argv[++i];
                return true;
            }
            if (a.rfind(eq, 0) == 0) {
                v = a.substr(eq.size());
                return true;
            }
            return false;
        };
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (value("--traversal")) {
            traversals = split_list(v);
        } else if (value("--exec")) {
            execs = split_list(v);
        } else if (value("--bvh")) {
            bvhs = split_list(v);
        } else if (value("--out")) {
            out = v;
        } else if (value("-j") || value("--jobs")) {
            char *end = nullptr;
            jobs = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end || jobs < 1 || jobs > 256)
                return fail2("rtsim compare: -j " + v + ": expected a count of 1..256");
        } else if (a == "--quiet" || a == "-q") {
            quiet = true;
        } else {
            pass.push_back(a);
        }
    }
    if ((argc == 1) || out.empty())
        return fail2("rtsim compare: --out DIR is required (see rtsim compare --help)");
    if (jobs < 1)
        jobs = 1;

    // Every combination, checked as rtsim would check it before anything runs.
    std::vector<Run> runs;
    for (const std::string &b : bvhs)
        for (const std::string &x : execs)
            for (const std::string &t : traversals) {
                Run r;
                r.traversal = t;
                r.exec = x;
                r.bvh = b;
                r.name = t + "_" + x + "_bvh" + b;
                for (char &c : r.name)
                    if (c == ':')
                        c = '-';
                r.dir = out + "/" + r.name;
                r.args = {self};
                r.args.insert(r.args.end(), pass.begin(), pass.end());
                r.args.insert(r.args.end(), {"--traversal", t, "--exec", x, "--bvh", b, "--out", r.dir,
                                             "--quiet"});
                std::vector<char *> av;
                for (std::string &s : r.args)
                    av.push_back(&s[0]);
                CliOptions opt;
                Params params;
                std::string err;
                if (parse_cli((int)av.size(), av.data(), opt, params, err) != 0)
                    return fail2(err);
                if (opt.scene.empty())
                    return fail2("rtsim compare: --scene FILE is required");
                if (std::string e = exec_conflict(params, opt.engine); !e.empty())
                    return fail2(e + " (in rtsim compare's " + r.name + ")");
                r.clock_mhz = params.get_double("accel.clock_mhz");
                r.stats["state_bits"] = state_bits(r, params);
                runs.push_back(r);
            }

    // Run them, up to `jobs` at once.
    std::vector<ChildRun> kids(runs.size());
    for (size_t i = 0; i < runs.size(); i++) {
        kids[i].argv = runs[i].args;
        kids[i].log = runs[i].dir + "/rtsim.log";
    }
    size_t done = 0;
    std::string err = run_children(kids, jobs, [&](size_t i) {
        Run &r = runs[i];
        r.status = kids[i].status;
        std::map<std::string, std::string> st = read_stats(r.dir + "/stats.txt");
        st["state_bits"] = r.stats["state_bits"];
        r.stats = st;
        done++;
        if (!quiet && isatty(2))
            std::fprintf(stderr, "\rrtsim compare: %zu of %zu runs done%s", done, runs.size(),
                         done == runs.size() ? "\n" : "");
    });
    if (!err.empty()) {
        std::fprintf(stderr, "rtsim compare: %s\n", err.c_str());
        return 1;
    }

    // Results: the table, the files, the image check.
    int rc = 0;
    const Run *ref = nullptr;
    for (const Run &r : runs) {
        if (r.status != 0) {
            std::fprintf(stderr, "rtsim compare: %s failed (exit %d): %s\n", r.name.c_str(), r.status,
                         run_error(r.dir + "/rtsim.log").c_str());
            rc = 1;
        } else if (!ref) {
            ref = &r;
        } else if (r.stats.at("image.digest") != ref->stats.at("image.digest")) {
            std::fprintf(stderr, "rtsim compare: images differ: %s (digest %s) and %s (digest %s)\n",
                         ref->name.c_str(), ref->stats.at("image.digest").c_str(), r.name.c_str(),
                         r.stats.at("image.digest").c_str());
            rc = 1;
        }
    }
    struct Col {
        const char *head, *fmt;
        double (*get)(const Run &);
    };
    static const Col cols[] = {
        {"cycles", "%.0f", [](const Run &r) { return num(r.stats, "sim.cycles"); }},
        {"Mrays/s", "%.2f", [](const Run &r) {
             double c = num(r.stats, "sim.cycles");
             return c > 0 ? num(r.stats, "rays.total") / (c / (r.clock_mhz * 1e6)) / 1e6 : 0.0; }},
        {"nodes/ray", "%.2f", [](const Run &r) { return num(r.stats, "trav.nodes_per_ray"); }},
        {"fetch/ray", "%.2f", [](const Run &r) { return num(r.stats, "exec.node_fetches_per_ray"); }},
        {"tris/ray", "%.2f", [](const Run &r) { return num(r.stats, "trav.tri_tests_per_ray"); }},
        {"restart/ray", "%.3f", [](const Run &r) {
             double n = num(r.stats, "rays.total");
             return n > 0 ? num(r.stats, "trav.restarts") / n : 0.0; }},
        {"DRAM B/ray", "%.1f", [](const Run &r) {
             double n = num(r.stats, "rays.total");
             return n > 0 ? num(r.stats, "mem.dram_bytes") / n : 0.0; }},
        {"stack B/ray", "%.2f", [](const Run &r) {
             double n = num(r.stats, "rays.total");
             return n > 0 ? num(r.stats, "mem.stack_bytes") / n : 0.0; }},
        {"box busy %", "%.1f", [](const Run &r) { return 100.0 * num(r.stats, "util.box_unit"); }},
        {"simd eff", "%.3f", [](const Run &r) { return num(r.stats, "util.simd_efficiency"); }},
    };
    std::string csv = "run,traversal,exec,bvh,state_bits,image_digest";
    std::printf("%-36s %10s", "run", "state bits");
    for (const Col &c : cols) {
        std::printf(" %11s", c.head);
        csv += std::string(",") + c.head;
    }
    std::printf("\n");
    csv += "\n";
    std::string json = "{\n  \"runs\": [";
    for (size_t i = 0; i < runs.size(); i++) {
        const Run &r = runs[i];
        auto dig = r.stats.find("image.digest");
        const std::string digest = dig == r.stats.end() ? "" : dig->second;
        const std::string sb = r.stats.count("state_bits") ? r.stats.at("state_bits") : "-";
        std::printf("%-36s %10s", r.name.c_str(), sb.c_str());
        csv += r.name + "," + r.traversal + "," + r.exec + "," + r.bvh + "," + sb + "," + digest;
        json += std::string(i ? "," : "") + "\n    {\"run\": \"" + r.name + "\", \"traversal\": \"" +
                r.traversal + "\", \"exec\": \"" + r.exec + "\", \"bvh\": " + r.bvh +
                ", \"exit\": " + std::to_string(r.status) + ", \"state_bits\": " +
                (sb == "-" ? "null" : sb) + ", \"image_digest\": \"" + digest + "\"";
        for (const Col &c : cols) {
            char b[64];
            std::snprintf(b, sizeof b, c.fmt, r.status == 0 ? c.get(r) : 0.0);
            std::printf(" %11s", r.status == 0 ? b : "failed");
            csv += std::string(",") + (r.status == 0 ? b : "");
            json += std::string(", \"") + c.head + "\": " + (r.status == 0 ? b : "null");
        }
        std::printf("\n");
        csv += "\n";
        json += "}";
    }
    json += "\n  ],\n  \"images_identical\": " + std::string(rc == 0 ? "true" : "false") + "\n}\n";
    for (const auto &f : {std::make_pair(std::string("compare.csv"), csv),
                          std::make_pair(std::string("compare.json"), json)}) {
        std::string e = write_file_atomic(out + "/" + f.first, f.second.data(), f.second.size());
        if (!e.empty()) {
            std::fprintf(stderr, "rtsim compare: %s\n", e.c_str());
            rc = 1;
        }
    }
    if (rc == 0 && ref)
        std::printf("rtsim compare: %zu runs, the same image (digest %s); wrote %s/compare.csv, "
                    "compare.json\n", runs.size(), ref->stats.at("image.digest").c_str(), out.c_str());
    return rc;
}

}  // namespace rtsim
