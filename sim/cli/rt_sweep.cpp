// rt_sweep.cpp - see rt_sweep.h.
#include "rt_sweep.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "rt_atomic_file.h"
#include "rt_cli.h"
#include "rt_params.h"
#include "rt_report.h"
#include "rt_runs.h"

namespace rtsim {

namespace {

const char *const kUsage =
    "usage: rtsim sweep --scene S [--scene S2 ...] --grid KEY=V1,V2,... [--grid ...] [-j N]\n"
    "                   [--quiet] --out DIR [rtsim options ...]\n"
    "Runs every scene under every combination of the grids' values (--set KEY=V each), one rtsim\n"
    "run per point in DIR/<point>/, up to N at once (default: the cores); points already done\n"
    "with the same command line are kept. Writes DIR/sweep.csv and DIR/sweep.json.\n";

struct Grid {
    std::string key;
    std::vector<std::string> values;
};

struct Point {
    std::string name, scene, dir;
    std::vector<std::string> values;   // one per grid
    std::vector<std::string> args;
    double clock_mhz = 1000;
    bool kept = false;                 // done by an earlier sweep
    int status = -1;
    std::string error;
    std::map<std::string, std::string> stats;
};

// A directory name part: letters, digits and . - + = kept, the rest '_'.
std::string clean(const std::string &s)
{
    std::string o;
    for (char c : s)
        o += (std::isalnum((unsigned char)c) || c == '.' || c == '-' || c == '+' || c == '=') ? c : '_';
    return o;
}

std::string stem(const std::string &path)
{
    std::string b = path.substr(path.find_last_of('/') + 1);
    size_t dot = b.find_last_of('.');
    return dot == std::string::npos || dot == 0 ? b : b.substr(0, dot);
}

std::string json_str(const std::string &s)
{
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += c;
        } else if ((unsigned char)c < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", (unsigned char)c);
            o += b;
        } else {
            o += c;
        }
    }
    return o + "\"";
}

std::string csv_field(const std::string &s)
{
    if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
    std::string o = "\"";
    for (char c : s)
        o += c == '"' ? std::string("\"\"") : std::string(1, c);
    return o + "\"";
}

// The record of a finished point: its command line, one argument per line,
// then "exit N".
std::string record_text(const Point &p, int status)
{
    std::string t;
    for (const std::string &a : p.args)
        t += a + "\n";
    return t + "exit " + std::to_string(status) + "\n";
}

std::string read_file(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::ostringstream o;
    o << f.rdbuf();
    return f ? o.str() : std::string();
}

bool make_dir(const std::string &d, std::string &err)
{
    if (::mkdir(d.c_str(), 0755) == 0 || errno == EEXIST) {
        struct stat st;
        if (::stat(d.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
            return true;
        err = d + ": not a directory";
        return false;
    }
    err = "cannot create directory " + d + ": " + std::strerror(errno);
    return false;
}

int fail2(const std::string &msg)
{
    std::fprintf(stderr, "%s\n", msg.c_str());
    return 2;
}

// The statistics of a row: name, format, value from a point.
struct Col {
    const char *name, *fmt;
    double (*get)(const Point &);
};

double per_ray(const Point &p, const char *k)
{
    const double n = stat_num(p.stats, "rays.total");
    return n > 0 ? stat_num(p.stats, k) / n : 0.0;
}

const Col kCols[] = {
    {"cycles", "%.0f", [](const Point &p) { return stat_num(p.stats, "sim.cycles"); }},
    {"rays", "%.0f", [](const Point &p) { return stat_num(p.stats, "rays.total"); }},
    {"cycles_per_ray", "%.3f", [](const Point &p) { return per_ray(p, "sim.cycles"); }},
    {"mrays_per_s", "%.3f", [](const Point &p) {
         const double c = stat_num(p.stats, "sim.cycles");
         return c > 0 ? stat_num(p.stats, "rays.total") / (c / (p.clock_mhz * 1e6)) / 1e6 : 0.0; }},
    {"nodes_per_ray", "%.3f", [](const Point &p) { return stat_num(p.stats, "trav.nodes_per_ray"); }},
    {"node_fetches_per_ray", "%.3f",
     [](const Point &p) { return stat_num(p.stats, "exec.node_fetches_per_ray"); }},
    {"tri_tests_per_ray", "%.3f", [](const Point &p) { return stat_num(p.stats, "trav.tri_tests_per_ray"); }},
    {"dram_bytes_per_ray", "%.2f", [](const Point &p) { return per_ray(p, "mem.dram_bytes"); }},
    {"stack_bytes_per_ray", "%.3f", [](const Point &p) { return per_ray(p, "mem.stack_bytes"); }},
    {"cache_hit_rate", "%.4f", [](const Point &p) { return stat_num(p.stats, "mem.cache_hit_rate"); }},
    {"box_unit_busy", "%.4f", [](const Point &p) { return stat_num(p.stats, "util.box_unit"); }},
    {"simd_efficiency", "%.4f", [](const Point &p) { return stat_num(p.stats, "util.simd_efficiency"); }},
    {"host_seconds", "%.3f", [](const Point &p) { return stat_num(p.stats, "sim.host_seconds"); }},
};

// The statistics sweep.html plots, by their column names in kCols.
const char *const kPlotted[] = {"cycles_per_ray", "mrays_per_s", "node_fetches_per_ray",
                                "dram_bytes_per_ray", "cache_hit_rate", "box_unit_busy",
                                "simd_efficiency"};

const Col *col_named(const std::string &name)
{
    for (const Col &c : kCols)
        if (name == c.name)
            return &c;
    return nullptr;
}

// gnuplot script: for every grid and every plotted statistic, the statistic
// against the grid's values (in the order given, each a tick), one line per
// scene and combination of the other grids' values.
std::string sweep_script(const std::vector<Grid> &grids, const std::vector<Point> &points,
                         const std::string &dir, int &count, std::vector<std::string> &titles)
{
    std::ostringstream g;
    count = 0;
    g << "set terminal svg size 560,320 fixed noenhanced font 'DejaVu Sans,11' background rgb 'white'\n"
      << "set grid\nset key outside right top\nset offsets 0.2, 0.2, 0, 0\n";
    for (size_t gi = 0; gi < grids.size(); gi++)
        for (const char *stat : kPlotted) {
            const Col *c = col_named(stat);
            // series: the points grouped by everything but grid gi
            std::map<std::string, std::vector<std::pair<size_t, double>>> series;
            for (const Point &p : points) {
                if (p.status != 0)
                    continue;
                std::string key = stem(p.scene);
                for (size_t o = 0; o < grids.size(); o++)
                    if (o != gi)
                        key += " " + grids[o].key + "=" + p.values[o];
                size_t x = 0;
                while (grids[gi].values[x] != p.values[gi])
                    x++;
                series[key].push_back({x, c->get(p)});
            }
            if (series.empty())
                continue;
            g << "set output " << gp_str(dir + "/plot" + std::to_string(count) + ".svg") << "\n"
              << "set title " << gp_str(std::string(stat) + " against " + grids[gi].key) << "\n"
              << "set xlabel " << gp_str(grids[gi].key) << "\nset ylabel " << gp_str(stat) << "\n"
              << "set xtics (";
            for (size_t v = 0; v < grids[gi].values.size(); v++)
                g << (v ? ", " : "") << gp_str(grids[gi].values[v]) << " " << v;
            g << ")\nset xrange [-0.5:" << grids[gi].values.size() - 0.5 << "]\n";
            size_t k = 0;
            for (const auto &s : series) {
                g << "$d" << k++ << " << EOD\n";
                for (const auto &xy : s.second) {
                    char b[64];
                    std::snprintf(b, sizeof b, "%zu %.9g\n", xy.first, xy.second);
                    g << b;
                }
                g << "EOD\n";
            }
            g << "plot ";
            k = 0;
            for (const auto &s : series) {
                g << (k ? ", " : "") << "$d" << k << " using 1:2 with linespoints lw 2 pt 7 title "
                  << gp_str(s.first.empty() ? stat : s.first);
                k++;
            }
            g << "\n";
            titles.push_back(std::string(stat) + " against " + grids[gi].key);
            count++;
        }
    return g.str();
}

// sweep.html: the table and the plots, self-contained like report.html.
std::string sweep_html(const std::vector<std::string> &scenes, const std::vector<Grid> &grids,
                       const std::vector<Point> &points, const std::vector<std::string> &svgs,
                       const std::vector<std::string> &titles, const std::string &note)
{
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<title>rtsim sweep</title>\n<style>\nbody { font-family: sans-serif; margin: 1.5em; }\n"
      << "table { border-collapse: collapse; font-size: 90%; }\n"
      << "td, th { border: 1px solid #bbb; padding: 2px 6px; text-align: right; }\n"
      << "figure { display: inline-block; margin: 0.5em; }\n.failed { color: #a00; }\n</style>\n"
      << "</head>\n<body>\n<h1>rtsim sweep</h1>\n<p>" << points.size() << " points: ";
    for (size_t i = 0; i < scenes.size(); i++)
        h << (i ? ", " : "") << html_escape(scenes[i]);
    for (const Grid &g : grids) {
        h << "; " << html_escape(g.key) << " in {";
        for (size_t v = 0; v < g.values.size(); v++)
            h << (v ? ", " : "") << html_escape(g.values[v]);
        h << "}";
    }
    h << ".</p>\n";
    if (!note.empty())
        h << "<p class=\"failed\">No plots: " << html_escape(note) << "</p>\n";
    h << "<h2>Plots</h2>\n";
    for (size_t k = 0; k < svgs.size(); k++)
        h << "<figure>" << prefix_ids(svgs[k], "s" + std::to_string(k) + "_") << "<figcaption>"
          << html_escape(k < titles.size() ? titles[k] : "") << "</figcaption></figure>\n";
    h << "<h2>Points</h2>\n<table>\n<tr><th>point</th><th>scene</th>";
    for (const Grid &g : grids)
        h << "<th>" << html_escape(g.key) << "</th>";
    h << "<th>exit</th>";
    for (const Col &c : kCols)
        h << "<th>" << c.name << "</th>";
    h << "</tr>\n";
    for (const Point &p : points) {
        h << "<tr" << (p.status ? " class=\"failed\"" : "") << "><td>" << html_escape(p.name) << "</td><td>"
          << html_escape(p.scene) << "</td>";
        for (const std::string &v : p.values)
            h << "<td>" << html_escape(v) << "</td>";
        h << "<td>" << p.status << "</td>";
        for (const Col &c : kCols) {
            char b[64];
            std::snprintf(b, sizeof b, c.fmt, p.status == 0 ? c.get(p) : 0.0);
            h << "<td>" << (p.status == 0 ? b : "") << "</td>";
        }
        h << "</tr>\n";
        if (p.status != 0)
            h << "<tr class=\"failed\"><td colspan=\"" << 3 + grids.size() + sizeof kCols / sizeof kCols[0]
              << "\">" << html_escape(p.error) << "</td></tr>\n";
    }
    h << "</table>\n</body>\n</html>\n";
    return h.str();
}

}  // namespace

int sweep_main(int argc, char **argv, const std::string &self)
{
    std::vector<std::string> scenes, pass;
    std::vector<Grid> grids;
    std::string out;
    long jobs = sysconf(_SC_NPROCESSORS_ONLN);
    bool quiet = false;
    for (int i = 1; i < argc; i++) {
        std::string a = argv[i], v;
        auto value = [&](const char *name) { return option_value(argc, argv, i, name, v); };
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (value("--scene")) {
            scenes.push_back(v);
        } else if (value("--grid")) {
            const size_t eq = v.find('=');
            if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
                return fail2("rtsim sweep: --grid " + v + ": expected KEY=V1,V2,...");
            Grid g{v.substr(0, eq), split_list(v.substr(eq + 1))};
            for (const std::string &x : g.values)
                if (x.empty())
                    return fail2("rtsim sweep: --grid " + v + ": an empty value");
            for (const Grid &o : grids)
                if (o.key == g.key)
                    return fail2("rtsim sweep: --grid " + g.key + " given twice");
            grids.push_back(g);
        } else if (value("--out")) {
            out = v;
        } else if (value("-j") || value("--jobs")) {
            char *end = nullptr;
            jobs = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end || jobs < 1 || jobs > 256)
                return fail2("rtsim sweep: -j " + v + ": expected a count of 1..256");
        } else if (a == "--quiet" || a == "-q") {
            quiet = true;
        } else if (a == "--out" || a == "--scene" || a == "--grid" || a == "-j") {
            return fail2("rtsim sweep: " + a + " needs a value");
        } else {
            pass.push_back(a);
        }
    }
    if (out.empty())
        return fail2("rtsim sweep: --out DIR is required (see rtsim sweep --help)");
    if (scenes.empty())
        return fail2("rtsim sweep: --scene FILE is required");
    if (grids.empty())
        return fail2("rtsim sweep: at least one --grid KEY=V1,V2,... is required");
    if (jobs < 1)
        jobs = 1;

    // Every point, checked as rtsim would check it before anything runs
    // (which creates its directory: a refused sweep removes those it made).
    struct stat st0;
    const bool out_existed = ::stat(out.c_str(), &st0) == 0;
    std::vector<std::string> made;
    auto refuse = [&](const std::string &msg) {
        for (size_t k = made.size(); k-- > 0;)
            ::rmdir(made[k].c_str());
        if (!out_existed)
            ::rmdir(out.c_str());
        return fail2(msg);
    };
    std::vector<Point> points;
    size_t combos = 1;
    for (const Grid &g : grids)
        combos *= g.values.size();
    std::map<std::string, int> names;
    for (const std::string &sc : scenes)
        for (size_t c = 0; c < combos; c++) {
            Point p;
            p.scene = sc;
            p.name = clean(stem(sc));
            size_t rest = c;
            p.values.resize(grids.size());
            for (size_t gi = grids.size(); gi-- > 0;) {
                p.values[gi] = grids[gi].values[rest % grids[gi].values.size()];
                rest /= grids[gi].values.size();
            }
            for (size_t gi = 0; gi < grids.size(); gi++)
                p.name += "_" + clean(grids[gi].key + "=" + p.values[gi]);
            if (names[p.name]++)
                p.name += "_" + std::to_string(names[p.name]);
            p.dir = out + "/" + p.name;
            p.args = {self};
            p.args.insert(p.args.end(), pass.begin(), pass.end());
            p.args.insert(p.args.end(), {"--scene", sc});
            for (size_t gi = 0; gi < grids.size(); gi++)
                p.args.insert(p.args.end(), {"--set", grids[gi].key + "=" + p.values[gi]});
            p.args.insert(p.args.end(), {"--out", p.dir, "--quiet"});
            std::vector<char *> av;
            for (std::string &s : p.args)
                av.push_back(&s[0]);
            CliOptions opt;
            Params params;
            std::string err;
            struct stat st;
            const bool existed = ::stat(p.dir.c_str(), &st) == 0;
            const int prc = parse_cli((int)av.size(), av.data(), opt, params, err);
            if (!existed && ::stat(p.dir.c_str(), &st) == 0)
                made.push_back(p.dir);
            if (prc != 0)
                return refuse(err + " (in rtsim sweep's point " + p.name + ")");
            if (std::string e = exec_conflict(params, opt.engine); !e.empty())
                return refuse(e + " (in rtsim sweep's point " + p.name + ")");
            if (std::string f = single_run_output(opt); !f.empty())
                return refuse("rtsim sweep: " + f + ": every point would write the same file (give it to "
                              "one rtsim run)");
            p.clock_mhz = params.get_double("accel.clock_mhz");
            points.push_back(p);
        }

    std::string err;
    if (!make_dir(out, err))
        return fail2("rtsim sweep: " + err);
    // Points done before with the same command line are kept.
    std::vector<size_t> todo;
    size_t kept = 0;
    for (size_t i = 0; i < points.size(); i++) {
        Point &p = points[i];
        if (read_file(p.dir + "/sweep-point.txt") == record_text(p, 0) &&
            !read_stats(p.dir + "/stats.txt").empty()) {
            p.kept = true;
            p.status = 0;
            p.stats = read_stats(p.dir + "/stats.txt");
            kept++;
            continue;
        }
        if (!make_dir(p.dir, err))
            return fail2("rtsim sweep: " + err);
        ::unlink((p.dir + "/sweep-point.txt").c_str());
        todo.push_back(i);
    }

    std::vector<ChildRun> kids(todo.size());
    for (size_t k = 0; k < todo.size(); k++) {
        kids[k].argv = points[todo[k]].args;
        kids[k].log = points[todo[k]].dir + "/rtsim.log";
    }
    size_t done = 0, failed = 0;
    const bool progress = !quiet && isatty(2);
    auto show = [&]() {
        if (progress)
            std::fprintf(stderr, "\rrtsim sweep: %zu of %zu points done, %zu failed, %zu kept from before",
                         done + kept, points.size(), failed, kept);
    };
    show();
    err = run_children(kids, jobs, [&](size_t k) {
        Point &p = points[todo[k]];
        p.status = kids[k].status;
        p.stats = read_stats(p.dir + "/stats.txt");
        done++;
        if (p.status != 0) {
            failed++;
            p.error = run_error(kids[k].log);
            std::fprintf(stderr, "%srtsim sweep: point %s failed (exit %d): %s\n", progress ? "\r\033[K" : "",
                         p.name.c_str(), p.status, p.error.c_str());
        }
        const std::string rec = record_text(p, p.status);
        std::string e = write_file_atomic(p.dir + "/sweep-point.txt", rec.data(), rec.size());
        if (!e.empty())
            std::fprintf(stderr, "rtsim sweep: %s\n", e.c_str());
        show();
    });
    if (progress)
        std::fprintf(stderr, "\n");
    int rc = failed ? 1 : 0;
    if (!err.empty()) {
        std::fprintf(stderr, "rtsim sweep: %s\n", err.c_str());
        rc = 1;
    }

    // sweep.csv and sweep.json: one row per point.
    std::string csv = "point,scene";
    for (const Grid &g : grids)
        csv += "," + csv_field(g.key);
    csv += ",exit";
    for (const Col &c : kCols)
        csv += std::string(",") + c.name;
    csv += ",image_digest\n";
    std::string json = "{\n  \"scenes\": [";
    for (size_t i = 0; i < scenes.size(); i++)
        json += (i ? ", " : "") + json_str(scenes[i]);
    json += "],\n  \"grid\": {";
    for (size_t gi = 0; gi < grids.size(); gi++) {
        json += (gi ? ", " : "") + json_str(grids[gi].key) + ": [";
        for (size_t v = 0; v < grids[gi].values.size(); v++)
            json += (v ? ", " : "") + json_str(grids[gi].values[v]);
        json += "]";
    }
    json += "},\n  \"points\": [";
    for (size_t i = 0; i < points.size(); i++) {
        const Point &p = points[i];
        const bool ok = p.status == 0;
        auto dig = p.stats.find("image.digest");
        const std::string digest = ok && dig != p.stats.end() ? dig->second : "";
        csv += csv_field(p.name) + "," + csv_field(p.scene);
        json += std::string(i ? "," : "") + "\n    {\"point\": " + json_str(p.name) +
                ", \"scene\": " + json_str(p.scene) + ", \"params\": {";
        for (size_t gi = 0; gi < grids.size(); gi++) {
            csv += "," + csv_field(p.values[gi]);
            json += (gi ? ", " : "") + json_str(grids[gi].key) + ": " + json_str(p.values[gi]);
        }
        csv += "," + std::to_string(p.status);
        json += "}, \"exit\": " + std::to_string(p.status) +
                (ok ? std::string() : ", \"error\": " + json_str(p.error));
        for (const Col &c : kCols) {
            char b[64];
            std::snprintf(b, sizeof b, c.fmt, ok ? c.get(p) : 0.0);
            csv += std::string(",") + (ok ? b : "");
            json += std::string(", \"") + c.name + "\": " + (ok ? b : "null");
        }
        csv += "," + digest + "\n";
        json += ", \"image_digest\": " + (ok ? json_str(digest) : std::string("null")) + "}";
    }
    json += "\n  ]\n}\n";
    std::vector<std::string> svgs, titles;
    const std::string perr = gnuplot_svgs(
        [&](const std::string &dir, int &count) { return sweep_script(grids, points, dir, count, titles); },
        svgs);
    if (!perr.empty())
        std::fprintf(stderr, "rtsim sweep: warning: sweep.html has no plots: %s\n", perr.c_str());
    const std::string html = sweep_html(scenes, grids, points, svgs, titles, perr);
    for (const auto &f : {std::make_pair(std::string("sweep.csv"), csv),
                          std::make_pair(std::string("sweep.json"), json),
                          std::make_pair(std::string("sweep.html"), html)}) {
        std::string e = write_file_atomic(out + "/" + f.first, f.second.data(), f.second.size());
        if (!e.empty()) {
            std::fprintf(stderr, "rtsim sweep: %s\n", e.c_str());
            rc = 1;
        }
    }
    if (!quiet)
        std::printf("rtsim sweep: %zu points (%zu run, %zu kept from before, %zu failed); wrote %s/sweep.csv, "
                    "sweep.json, sweep.html (%zu plots)\n", points.size(), done, kept, failed, out.c_str(),
                    svgs.size());
    return rc;
}

}  // namespace rtsim
