// rt_compare.cpp - see rt_compare.h.
#include "rt_compare.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <cjson/cJSON.h>

#include <unistd.h>

#include "rt_atomic_file.h"
#include "rt_cli.h"
#include "rt_codes.h"
#include "rt_params.h"
#include "rt_read_file.h"
#include "rt_report.h"
#include "rt_runs.h"
#include "rt_trav.h"

namespace rtsim {

namespace {

const char *const kUsage =
    "usage: rtsim compare --scene S [--preset [FILE:]NAME] [--traversal A,B,...] [--exec X,Y,...]\n"
    "                     [--bvh 2,4] [--vary KEY=V1,V2,...] [--area] [-j N] --out DIR [rtsim options ...]\n"
    "Runs the same workload under every combination (default: the four traversal schemes, mimd,\n"
    "BVH2), each in DIR/<combination>/, checks that the images are bit-identical and prints the\n"
    "figures side by side, and as ratios to the first run (also DIR/compare.csv, compare.json and\n"
    "compare.html). --preset takes the lists from a comparison of the presets file\n"
    "(\"comparisons\" in sim/configs/presets.json, e.g. barringer2013). --vary adds a parameter\n"
    "as one more axis (--set KEY=V per run): one that leaves the image alone (cache.*, dram.*,\n"
    "bvh.*, accel.*) compares like the schemes; one that changes it (render.seed, render.spp)\n"
    "makes compare name the runs whose images differ and exit 1. --area adds each configuration's\n"
    "area: yosys's generic cells and flip-flops of the engine it runs on (rt_trav_core for mimd and\n"
    "the stencil, rt_packet_core for packet:W), synthesised once per configuration into the RTL\n"
    "cache (rtsim rtl-build --area; minutes the first time); a configuration whose synthesis fails\n"
    "is one line and has no area, and the compare goes on.\n";

// A comparison of a presets file: its lists into the arguments. "" or the
// problem in one line.
std::string load_comparison(const std::string &spec, std::vector<std::string> &traversals,
                            std::vector<std::string> &execs, std::vector<std::string> &bvhs)
{
    std::string file, name;
    Params::split_config_spec(spec, kDefaultPresetsPath, file, name);
    if (spec.find(':') == std::string::npos) {   // a name alone: the default file
        file = kDefaultPresetsPath;
        name = spec;
    }
    std::string text;
    std::string e = read_regular_file(file, 1u << 20, text);
    if (!e.empty())
        return "rtsim compare: --preset " + spec + ": " + file + ": " + e;
    cJSON *root = cJSON_ParseWithLength(text.data(), text.size());
    if (!root)
        return "rtsim compare: --preset " + spec + ": " + file + ": not valid JSON";
    std::string err;
    const cJSON *all = cJSON_GetObjectItemCaseSensitive(root, "comparisons");
    const cJSON *c = cJSON_IsObject(all) ? cJSON_GetObjectItemCaseSensitive(all, name.c_str()) : nullptr;
    if (!cJSON_IsObject(c)) {
        std::string known;
        for (const cJSON *k = cJSON_IsObject(all) ? all->child : nullptr; k; k = k->next)
            known += std::string(known.empty() ? "" : ", ") + k->string;
        err = "rtsim compare: --preset " + spec + ": no comparison \"" + name + "\" in " + file +
              (known.empty() ? "" : " (it has " + known + ")");
    } else {
        for (const cJSON *k = c->child; k && err.empty(); k = k->next) {
            const std::string key = k->string ? k->string : "";
            std::vector<std::string> *list = key == "traversal" ? &traversals : key == "exec" ? &execs
                                           : key == "bvh" ? &bvhs : nullptr;
            if (!list)
                err = "rtsim compare: --preset " + spec + ": unknown key \"" + key +
                      "\" (traversal, exec, bvh)";
            else if (!cJSON_IsString(k))
                err = "rtsim compare: --preset " + spec + ": \"" + key + "\" is not a string";
            else
                *list = split_list(k->valuestring);
        }
    }
    cJSON_Delete(root);
    return err;
}

struct Run {
    std::string name, traversal, exec, bvh, vary, dir;   // vary: "KEY=V" or ""
    std::vector<std::string> args;
    double clock_mhz = 1000;
    int status = -1;                       // exit code, -1 not run
    std::map<std::string, std::string> stats;
};

double num(const std::map<std::string, std::string> &m, const std::string &k) { return stat_num(m, k); }

// The scheme-specific traversal state of a slot in bits (docs/traversal.md,
// State per ray): the stack or trail a scheme keeps on chip; "-" for packets.
std::string state_bits(const Params &p)
{
    if (exec_mode_of(param_code(p, exec_codes())) == RT_MODE_EXEC_PACKET)
        return "-";
    return std::to_string(rt_trav_state_bits((rt_trav_scheme)param_code(p, traversal_codes()),
                                             (uint32_t)p.get_int("accel.short_stack_k")));
}

// `rtsim rtl-build --area`'s answer, "ENGINE PARAMS: N cells, M flip-flops
// (...)", into the run's stats (area.cells, area.flops): false when the log
// has no such line.
bool read_area(const std::string &log, Run &r)
{
    std::istringstream in(read_text_file(log));
    for (std::string line; std::getline(in, line);) {
        const size_t colon = line.find(": ");
        unsigned long long cells = 0, flops = 0;
        if (line.compare(0, 7, "rtsim: ") != 0 && colon != std::string::npos &&
            std::sscanf(line.c_str() + colon + 2, "%llu cells, %llu flip-flops", &cells, &flops) == 2) {
            r.stats["area.cells"] = std::to_string(cells);
            r.stats["area.flops"] = std::to_string(flops);
            return true;
        }
    }
    return false;
}

int fail2(const std::string &msg)
{
    std::fprintf(stderr, "%s\n", msg.c_str());
    return 2;
}

}  // namespace

int compare_main(int argc, char **argv, const std::string &self)
{
    std::vector<std::string> traversals = traversal_codes().names();
    std::vector<std::string> execs = {"mimd"}, bvhs = {"2"}, pass;
    std::string out, vary_key;
    std::vector<std::string> vary_values = {""};
    long jobs = sysconf(_SC_NPROCESSORS_ONLN);
    bool quiet = false, area = false;
    for (int i = 1; i < argc; i++) {
        std::string a = argv[i], v;
        auto value = [&](const char *name) { return option_value(argc, argv, i, name, v); };
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (value("--preset")) {
            if (std::string e = load_comparison(v, traversals, execs, bvhs); !e.empty())
                return fail2(e);
        } else if (value("--traversal")) {
            traversals = split_list(v);
        } else if (value("--exec")) {
            execs = split_list(v);
        } else if (value("--bvh")) {
            bvhs = split_list(v);
        } else if (value("--vary")) {
            if (!vary_key.empty())
                return fail2("rtsim compare: --vary " + v + ": one --vary only (rtsim sweep takes several grids)");
            if (std::string e = split_key_values(v, vary_key, vary_values); !e.empty())
                return fail2("rtsim compare: --vary " + v + ": " + e);
        } else if (value("--out")) {
            out = v;
        } else if (value("-j") || value("--jobs")) {
            char *end = nullptr;
            jobs = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end || jobs < 1 || jobs > 256)
                return fail2("rtsim compare: -j " + v + ": expected a count of 1..256");
        } else if (a == "--quiet" || a == "-q") {
            quiet = true;
        } else if (a == "--area") {
            area = true;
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
    for (const std::string &y : vary_values)
    for (const std::string &b : bvhs)
        for (const std::string &x : execs)
            for (const std::string &t : traversals) {
                Run r;
                r.traversal = t;
                r.exec = x;
                r.bvh = b;
                r.vary = vary_key.empty() ? "" : vary_key + "=" + y;
                r.name = t + "_" + x + "_bvh" + b + (r.vary.empty() ? "" : "_" + r.vary);
                for (char &c : r.name)
                    if (c == ':' || c == '/')
                        c = '-';
                r.dir = out + "/" + r.name;
                r.args = {self};
                r.args.insert(r.args.end(), pass.begin(), pass.end());
                r.args.insert(r.args.end(), {"--traversal", t, "--exec", x, "--bvh", b, "--out", r.dir,
                                             "--quiet"});
                if (!r.vary.empty())
                    r.args.insert(r.args.end(), {"--set", r.vary});
                std::vector<char *> av;
                for (std::string &s : r.args)
                    av.push_back(&s[0]);
                CliOptions opt;
                Params params;
                std::string err;
                if (parse_cli((int)av.size(), av.data(), opt, params, err) != 0)
                    return fail2(r.vary.empty() ? err : err + " (in rtsim compare's --vary)");
                if (opt.scene.empty())
                    return fail2("rtsim compare: --scene FILE is required");
                if (std::string f = single_run_output(opt); !f.empty())
                    return fail2("rtsim compare: " + f + ": every run would write the same file (give it to "
                                 "one rtsim run)");
                if (std::string e = engine_conflict(params, opt.engine); !e.empty())
                    return fail2(e + " (in rtsim compare's " + r.name + ")");
                r.clock_mhz = params.get_double("accel.clock_mhz");
                r.stats["state_bits"] = state_bits(params);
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
    // The areas: rtsim rtl-build --area per run (the cache's lock lets one
    // yosys run per configuration; the others wait for it and reuse it).
    if (area) {
        std::vector<ChildRun> akids(runs.size());
        for (size_t i = 0; i < runs.size(); i++) {
            akids[i].argv = {self, "rtl-build", "--area"};
            for (size_t k = 1; k < runs[i].args.size(); k++)
                if (runs[i].args[k] != "--quiet")
                    akids[i].argv.push_back(runs[i].args[k]);
            akids[i].log = runs[i].dir + "/area.log";
        }
        err = run_children(akids, jobs, [&](size_t) {});
        if (!err.empty()) {
            std::fprintf(stderr, "rtsim compare: %s\n", err.c_str());
            return 1;
        }
        for (size_t i = 0; i < runs.size(); i++)
            if (akids[i].status != 0 || !read_area(akids[i].log, runs[i]))
                std::fprintf(stderr, "rtsim compare: %s has no area: %s\n", runs[i].name.c_str(),
                             run_error(akids[i].log).c_str());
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
        const char *needs = nullptr;   // a stat the figure needs (the area's), else none
    };
    std::vector<Col> cols = {
        {"cycles", "%.0f", [](const Run &r) { return num(r.stats, "sim.cycles"); }},
        {"cycles/ray", "%.2f", [](const Run &r) {
             double n = num(r.stats, "rays.total");
             return n > 0 ? num(r.stats, "sim.cycles") / n : 0.0; }},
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
    // SIMD lockstep (simd:W): useful lane-issues, in all and by ray kind,
    // when a run has them
    if (std::any_of(runs.begin(), runs.end(), [](const Run &r) { return r.stats.count("lockstep.efficiency"); })) {
        const std::vector<Col> lock = {
            {"lockstep eff", "%.3f", [](const Run &r) { return num(r.stats, "lockstep.efficiency"); },
             "lockstep.efficiency"},
            {"camera", "%.3f", [](const Run &r) { return num(r.stats, "pt.bounce.0.lockstep_efficiency"); },
             "pt.bounce.0.lockstep_efficiency"},
            {"bounce 1", "%.3f", [](const Run &r) { return num(r.stats, "pt.bounce.1.lockstep_efficiency"); },
             "pt.bounce.1.lockstep_efficiency"},
            {"shadow", "%.3f", [](const Run &r) { return num(r.stats, "lockstep.shadow.efficiency"); },
             "lockstep.shadow.efficiency"},
        };
        cols.insert(cols.end(), lock.begin(), lock.end());
    }
    if (area) {
        cols.push_back({"cells", "%.0f", [](const Run &r) { return num(r.stats, "area.cells"); }, "area.cells"});
        cols.push_back({"flip-flops", "%.0f", [](const Run &r) { return num(r.stats, "area.flops"); },
                        "area.flops"});
    }
    // A figure is there when its run succeeded and it has what it needs.
    auto has = [](const Run &r, const Col &c) { return r.status == 0 && (!c.needs || r.stats.count(c.needs)); };
    // Each figure also as a ratio to the first run's (the first column of
    // the comparison).
    const Run *first = runs.empty() || runs[0].status != 0 ? nullptr : &runs[0];
    const size_t ncols = cols.size();
    auto ratio = [&](const Run &r, const Col &c, char *b, size_t n) -> bool {
        if (!has(r, c) || !first || !has(*first, c))
            return false;
        const double base = c.get(*first);
        if (base == 0.0)
            return false;
        std::snprintf(b, n, "%.3f", c.get(r) / base);
        return true;
    };
    std::string csv = "run,traversal,exec,bvh,vary,state_bits,image_digest";
    for (const Col &c : cols)
        csv += std::string(",") + c.head;
    for (const Col &c : cols)
        csv += std::string(",") + c.head + " ratio";
    csv += "\n";
    std::vector<std::vector<std::string>> rows, ratio_rows;
    std::string json = "{\n  \"runs\": [";
    for (size_t i = 0; i < runs.size(); i++) {
        const Run &r = runs[i];
        auto dig = r.stats.find("image.digest");
        const std::string digest = dig == r.stats.end() ? "" : dig->second;
        const std::string sb = r.stats.count("state_bits") ? r.stats.at("state_bits") : "-";
        std::vector<std::string> row = {r.name, sb}, rrow = {r.name};
        csv += r.name + "," + r.traversal + "," + r.exec + "," + r.bvh + "," + r.vary + "," + sb + "," + digest;
        json += std::string(i ? "," : "") + "\n    {\"run\": \"" + r.name + "\", \"traversal\": \"" +
                r.traversal + "\", \"exec\": \"" + r.exec + "\", \"bvh\": " + r.bvh +
                ", \"vary\": " + (r.vary.empty() ? std::string("null") : "\"" + r.vary + "\"") +
                ", \"exit\": " + std::to_string(r.status) + ", \"state_bits\": " +
                (sb == "-" ? "null" : sb) + ", \"image_digest\": \"" + digest + "\"";
        std::string rj = ", \"ratio\": {";
        for (size_t k = 0; k < ncols; k++) {
            const Col &c = cols[k];
            char b[64], q[64];
            const bool there = has(r, c);
            std::snprintf(b, sizeof b, c.fmt, there ? c.get(r) : 0.0);
            row.push_back(there ? b : r.status == 0 ? "-" : "failed");
            csv += std::string(",") + (there ? b : "");
            json += std::string(", \"") + c.head + "\": " + (there ? b : "null");
            const bool has = ratio(r, c, q, sizeof q);
            rrow.push_back(has ? q : "-");
            rj += std::string(k ? ", \"" : "\"") + c.head + "\": " + (has ? q : "null");
        }
        for (size_t k = 0; k < ncols; k++) {
            char q[64];
            csv += std::string(",") + (ratio(r, cols[k], q, sizeof q) ? q : "");
        }
        csv += "\n";
        json += rj + "}}";
        rows.push_back(row);
        ratio_rows.push_back(rrow);
    }
    json += "\n  ],\n  \"images_identical\": " + std::string(rc == 0 ? "true" : "false") + "\n}\n";
    // the terminal: the figures, then their ratios to the first run
    std::printf("%-36s %10s", "run", "state bits");
    for (const Col &c : cols)
        std::printf(" %11s", c.head);
    std::printf("\n");
    for (const auto &row : rows) {
        std::printf("%-36s %10s", row[0].c_str(), row[1].c_str());
        for (size_t k = 2; k < row.size(); k++)
            std::printf(" %11s", row[k].c_str());
        std::printf("\n");
    }
    if (first) {
        std::printf("%-36s %10s", ("ratio to " + first->name).c_str(), "");
        for (const Col &c : cols)
            std::printf(" %11s", c.head);
        std::printf("\n");
        for (const auto &row : ratio_rows) {
            std::printf("%-36s %10s", row[0].c_str(), "");
            for (size_t k = 1; k < row.size(); k++)
                std::printf(" %11s", row[k].c_str());
            std::printf("\n");
        }
    }

    // compare.html: a bar chart per figure (gnuplot), then both tables.
    std::vector<std::string> svgs;
    const std::string perr = gnuplot_svgs([&](const std::string &dir, int &count) {
        std::ostringstream g;
        count = 0;
        g << "set terminal svg size 560,360 fixed noenhanced font 'DejaVu Sans,11' background rgb 'white'\n"
          << "set style fill solid 0.8 border -1\nset boxwidth 0.7\nset grid ytics\nset key off\n"
          << "set xtics rotate by -35 left\nset yrange [0:*]\nset bmargin 9\n";
        for (size_t k = 0; k < ncols; k++) {
            g << "$d" << k << " << EOD\n";
            size_t n = 0;
            for (const Run &r : runs)
                if (has(r, cols[k])) {
                    char b[64];
                    std::snprintf(b, sizeof b, "%zu %.9g ", n++, cols[k].get(r));
                    g << b << "\"" << r.name << "\"\n";
                }
            g << "EOD\n";
            if (n == 0)
                continue;
            g << "set output " << gp_str(dir + "/plot" + std::to_string(count++) + ".svg") << "\n"
              << "set title " << gp_str(cols[k].head) << "\n"
              << "plot $d" << k << " using 1:2:xtic(3) with boxes lc rgb '#3b6ea8'\n";
        }
        return g.str();
    }, svgs);
    if (!perr.empty())
        std::fprintf(stderr, "rtsim compare: warning: compare.html has no plots: %s\n", perr.c_str());
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<title>rtsim compare</title>\n<style>\nbody { font-family: sans-serif; margin: 1.5em; }\n"
      << "table { border-collapse: collapse; font-size: 90%; margin-bottom: 1em; }\n"
      << "td, th { border: 1px solid #bbb; padding: 2px 6px; text-align: right; }\n"
      << "figure { display: inline-block; margin: 0.5em; }\n</style>\n</head>\n<body>\n"
      << "<h1>rtsim compare</h1>\n<p>" << runs.size() << " runs; "
      << (rc == 0 && ref ? "the same image in every run (digest " + html_escape(ref->stats.at("image.digest")) + ")"
                         : std::string("not every run gave the same image, or a run failed"))
      << ".</p>\n";
    if (!perr.empty())
        h << "<p>No plots: " << html_escape(perr) << "</p>\n";
    for (size_t k = 0; k < svgs.size(); k++)
        h << "<figure>" << prefix_ids(svgs[k], "c" + std::to_string(k) + "_") << "</figure>\n";
    auto html_table = [&](const std::string &corner, const std::vector<std::vector<std::string>> &rs,
                          bool bits) {
        h << "<table>\n<tr><th>" << html_escape(corner) << "</th>" << (bits ? "<th>state bits</th>" : "");
        for (const Col &c : cols)
            h << "<th>" << html_escape(c.head) << "</th>";
        h << "</tr>\n";
        for (const auto &row : rs) {
            h << "<tr>";
            for (const std::string &cell : row)
                h << "<td>" << html_escape(cell) << "</td>";
            h << "</tr>\n";
        }
        h << "</table>\n";
    };
    html_table("run", rows, true);
    if (first)
        html_table("ratio to " + first->name, ratio_rows, false);
    h << "</body>\n</html>\n";
    for (const auto &f : {std::make_pair(std::string("compare.csv"), csv),
                          std::make_pair(std::string("compare.json"), json),
                          std::make_pair(std::string("compare.html"), h.str())}) {
        std::string e = write_file_atomic(out + "/" + f.first, f.second.data(), f.second.size());
        if (!e.empty()) {
            std::fprintf(stderr, "rtsim compare: %s\n", e.c_str());
            rc = 1;
        }
    }
    if (rc == 0 && ref)
        std::printf("rtsim compare: %zu runs, the same image (digest %s); wrote %s/compare.csv, "
                    "compare.json, compare.html\n", runs.size(), ref->stats.at("image.digest").c_str(),
                    out.c_str());
    return rc;
}

}  // namespace rtsim
