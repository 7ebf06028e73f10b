// rt_sweep.cpp - see rt_sweep.h.
#include "rt_sweep.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <cjson/cJSON.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rt_atomic_file.h"
#include "rt_cli.h"
#include "rt_params.h"
#include "rt_read_file.h"
#include "rt_report.h"
#include "rt_runs.h"
#include "rt_slurm.h"

namespace rtsim {

namespace {

const char *const kUsage =
    "usage: rtsim sweep --scene S [--scene S2 ...] --grid KEY=V1,V2,... [--grid ...] [-j N]\n"
    "                   [--quiet] --out DIR [--slurm] [--slurm-script FILE] [--partition P]\n"
    "                   [--time T] [--mem M] [rtsim options ...]\n"
    "       rtsim sweep --collect DIR [--quiet]\n"
    "       rtsim sweep --spec DIR/sweep-spec.txt --task I   (a Slurm array task: point I)\n"
    "Runs every scene under every combination of the grids' values (--set KEY=V each), one rtsim\n"
    "run per point in DIR/<point>/, up to N at once (default: the cores); points already done\n"
    "with the same command line are kept. Writes DIR/sweep.csv, sweep.json and sweep.html.\n"
    "--slurm writes DIR/sweep.sbatch, a Slurm job array with one task per point not yet done\n"
    "(at most N running at once with -j N; sbatch's --partition, --time and --mem), and submits\n"
    "it with sbatch; --slurm-script FILE without --slurm only writes it (to FILE). --collect DIR\n"
    "merges the points done into DIR/sweep.csv, sweep.json and sweep.html and lists those that\n"
    "failed or are missing: exit 0 when every point is done, 1 otherwise.\n";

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
    // what its RTL build depends on, as text (check_points): its engine and
    // the parameters rtl_params_of (rtsim_main.cpp) reads; "" when its engine
    // needs no RTL. Points with the same key need the same build (a key that
    // missed a parameter would only make a point build on demand as it starts).
    std::string rtl_key;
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

// The most rtsim sweep reads of a spec, a point's record or its config.json,
// and of a log it scans.
const uint64_t kRecordLimit = 1u << 20;
const uint64_t kLogLimit = 64u << 20;

// A spec, record or config.json: "" when it is not a regular file of at most
// kRecordLimit bytes (a FIFO or a device named as a record is not read).
std::string read_file(const std::string &path)
{
    return read_text_file(path, kRecordLimit);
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
        h << "<td>" << (p.status < 0 ? std::string("missing") : std::to_string(p.status)) << "</td>";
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

// What the points follow from. DIR/sweep-spec.txt records it with the
// sweep's working directory and rtsim's path, so that a Slurm array task
// and --collect make the same points, in the same order, with the same
// command lines.
struct Sweep {
    std::vector<std::string> scenes, pass;   // pass: the options every point gets
    std::vector<Grid> grids;
    std::string out;
};

const char *const kSpecFile = "sweep-spec.txt";
const char *const kSpecHead = "# rtsim sweep spec 1";

// --grid KEY=V1,V2,...: "" or why it is refused.
std::string add_grid(std::vector<Grid> &grids, const std::string &v)
{
    Grid g;
    if (std::string e = split_key_values(v, g.key, g.values); !e.empty())
        return "--grid " + v + ": " + e;
    for (const Grid &o : grids)
        if (o.key == g.key)
            return "--grid " + g.key + " given twice";
    grids.push_back(g);
    return "";
}

// Every scene times the cross product of the grids, the last grid varying
// fastest; a point's index is its Slurm array task's.
std::vector<Point> make_points(const Sweep &s, const std::string &self)
{
    std::vector<Point> points;
    size_t combos = 1;
    for (const Grid &g : s.grids)
        combos *= g.values.size();
    std::map<std::string, int> names;
    for (const std::string &sc : s.scenes)
        for (size_t c = 0; c < combos; c++) {
            Point p;
            p.scene = sc;
            p.name = clean(stem(sc));
            size_t rest = c;
            p.values.resize(s.grids.size());
            for (size_t gi = s.grids.size(); gi-- > 0;) {
                p.values[gi] = s.grids[gi].values[rest % s.grids[gi].values.size()];
                rest /= s.grids[gi].values.size();
            }
            for (size_t gi = 0; gi < s.grids.size(); gi++)
                p.name += "_" + clean(s.grids[gi].key + "=" + p.values[gi]);
            if (names[p.name]++)
                p.name += "_" + std::to_string(names[p.name]);
            p.dir = s.out + "/" + p.name;
            p.args = {self};
            p.args.insert(p.args.end(), s.pass.begin(), s.pass.end());
            p.args.insert(p.args.end(), {"--scene", sc});
            for (size_t gi = 0; gi < s.grids.size(); gi++)
                p.args.insert(p.args.end(), {"--set", s.grids[gi].key + "=" + p.values[gi]});
            p.args.insert(p.args.end(), {"--out", p.dir, "--quiet"});
            points.push_back(p);
        }
    return points;
}

// A point's command line parsed as rtsim parses it, without making anything
// (parse_cli's make_out = false): 0, or 2 with the refusal in err.
int parse_point(const Point &p, CliOptions &opt, Params &params, std::string &err)
{
    std::vector<std::string> args = p.args;
    std::vector<char *> av;
    for (std::string &a : args)
        av.push_back(&a[0]);
    return parse_cli((int)av.size(), av.data(), opt, params, err, false);
}

// Every point's command line checked as rtsim checks it, and its RTL build
// key set: "" or the first refusal.
std::string check_points(std::vector<Point> &points)
{
    for (Point &p : points) {
        CliOptions opt;
        Params params;
        std::string err;
        const int prc = parse_point(p, opt, params, err);
        if (prc == 0)
            err = engine_conflict(params, opt.engine);
        p.rtl_key.clear();
        if (prc == 0 && opt.engine == "rtl")
            for (const char *k : {"accel.slots", "accel.stack_onchip", "accel.traversal", "accel.packet_slots",
                                  "accel.exec", "accel.box_lanes", "accel.tri_lanes", "accel.box_units",
                                  "accel.tri_units", "accel.slot_stats"})
                p.rtl_key += params.find(k)->value_text() + "\n";
        if (prc == 0 && err.empty())
            if (std::string f = single_run_output(opt); !f.empty())
                err = "rtsim sweep: " + f + ": every point would write the same file (give it to one rtsim run)";
        if (!err.empty())
            return err + " (in rtsim sweep's point " + p.name + ")";
    }
    return "";
}

// The most points a sweep makes: "" or why it has more (counted before any
// point is made, without overflow).
const uint64_t kMaxPoints = 100000;
std::string check_point_count(const Sweep &s)
{
    uint64_t n = s.scenes.size();
    std::string how = std::to_string(s.scenes.size()) + (s.scenes.size() == 1 ? " scene" : " scenes");
    for (const Grid &g : s.grids) {
        n = g.values.size() && n > kMaxPoints / g.values.size() ? kMaxPoints + 1 : n * g.values.size();
        how += " x " + std::to_string(g.values.size()) + " " + g.key;
    }
    if (n <= kMaxPoints)
        return "";
    return "rtsim sweep: " + how + " make more than the limit of " + std::to_string(kMaxPoints) +
           " points (split the sweep)";
}

std::string spec_text(const Sweep &s, const std::string &self, const std::string &cwd)
{
    std::string t = std::string(kSpecHead) + ": working directory, rtsim, --out, scenes, grids, options\n";
    t += "cwd " + cwd + "\nrtsim " + self + "\nout " + s.out + "\n";
    for (const std::string &sc : s.scenes)
        t += "scene " + sc + "\n";
    for (const Grid &g : s.grids) {
        t += "grid " + g.key + "=";
        for (size_t v = 0; v < g.values.size(); v++)
            t += (v ? "," : "") + g.values[v];
        t += "\n";
    }
    for (const std::string &a : s.pass)
        t += "arg " + a + "\n";
    return t;
}

// "" or why `path` is not a spec spec_text wrote. A spec is data: each of cwd,
// rtsim and out once, out the folder the spec is in, and rtsim, when `runner`
// is given (a task about to run points), the program reading it: a spec
// cannot choose the program a task runs, nor where its points go.
std::string read_spec(const std::string &path, Sweep &s, std::string &self, std::string &cwd,
                      const std::string *runner)
{
    std::string text;
    if (std::string e = read_regular_file(path, kRecordLimit, text); !e.empty())
        return path + ": " + e;
    std::istringstream f(text);
    std::map<std::string, int> once;   // cwd, rtsim, out: the line that gave it
    std::string line;
    for (int n = 1; std::getline(f, line); n++) {
        const std::string where = path + ":" + std::to_string(n) + ": ";
        if (n == 1) {
            if (line.rfind(kSpecHead, 0) != 0)
                return where + "not an rtsim sweep spec (it starts \"" + kSpecHead + "\")";
            continue;
        }
        const size_t sp = line.find(' ');
        const std::string k = line.substr(0, sp), v = sp == std::string::npos ? "" : line.substr(sp + 1);
        if ((k == "cwd" || k == "rtsim" || k == "out") && once[k]++)
            return where + "a second " + k + " entry (a spec names each of cwd, rtsim and out once)";
        std::string e;
        if (k == "cwd")
            cwd = v;
        else if (k == "rtsim")
            self = v;
        else if (k == "out")
            s.out = v;
        else if (k == "scene")
            s.scenes.push_back(v);
        else if (k == "grid")
            e = add_grid(s.grids, v);
        else if (k == "arg")
            s.pass.push_back(v);
        else
            e = "unknown entry " + k;
        if (!e.empty())
            return where + e;
    }
    if (cwd.empty() || self.empty() || s.out.empty() || s.scenes.empty() || s.grids.empty())
        return path + ": incomplete (it needs cwd, rtsim, out, a scene and a grid)";
    if (std::string why = check_point_count(s); !why.empty())
        return path + ": " + why.substr(std::strlen("rtsim sweep: "));
    if (cwd[0] != '/')
        return path + ": cwd " + cwd + " is not an absolute path";
    const std::string out = s.out[0] == '/' ? s.out : cwd + "/" + s.out;
    const size_t slash = path.rfind('/');
    const std::string folder = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
    if (file_key(out) != file_key(folder))
        return path + ": out " + s.out + " is not the folder the spec is in (" + folder + ")";
    if (runner) {
        struct stat a, b;
        if (::stat(self.c_str(), &a) != 0 || ::stat(runner->c_str(), &b) != 0 || a.st_dev != b.st_dev ||
            a.st_ino != b.st_ino)
            return path + ": rtsim " + self + " is not this rtsim (" + *runner +
                   "); a task runs the rtsim that wrote its spec";
    }
    return "";
}

// The clock a finished run used (its config.json), for simulated Mrays/s;
// the registered default when config.json does not say.
double run_clock_mhz(const std::string &dir)
{
    const std::string text = read_file(dir + "/config.json");
    cJSON *root = cJSON_ParseWithLength(text.data(), text.size());
    const cJSON *ps = root ? cJSON_GetObjectItemCaseSensitive(root, "params") : nullptr;
    const cJSON *c = ps ? cJSON_GetObjectItemCaseSensitive(ps, "accel.clock_mhz") : nullptr;
    double mhz = 0;
    if (cJSON_IsNumber(c)) {
        mhz = c->valuedouble;
    } else {
        Params defaults;
        register_default_params(defaults);
        mhz = defaults.get_double("accel.clock_mhz");
    }
    cJSON_Delete(root);
    return mhz;
}

// A finished point's results in dir: statistics and clock, or its error.
void read_results(Point &p, const std::string &dir)
{
    if (p.status == 0) {
        p.stats = read_stats(dir + "/stats.txt");
        p.clock_mhz = run_clock_mhz(dir);
    } else {
        p.error = run_error(dir + "/rtsim.log");
    }
}

// True when dir holds a finished run of this point's command line (its
// record), with p.status its exit code and the results read; a record of
// exit 0 whose stats.txt is gone does not count.
bool load_record(Point &p, const std::string &dir)
{
    const std::string rec = read_file(dir + "/sweep-point.txt"), head = record_text(p, 0);
    const std::string prefix = head.substr(0, head.size() - std::strlen("0\n"));   // ... "exit "
    if (rec.size() < prefix.size() + 2 || rec.compare(0, prefix.size(), prefix) != 0 || rec.back() != '\n')
        return false;
    const std::string code = rec.substr(prefix.size(), rec.size() - prefix.size() - 1);
    char *end = nullptr;
    const long status = std::strtol(code.c_str(), &end, 10);
    if (code.empty() || *end || !std::isdigit((unsigned char)code[0]) || status > 255)
        return false;
    p.status = (int)status;
    read_results(p, dir);
    if (p.status == 0 && p.stats.empty()) {
        p.status = -1;
        return false;
    }
    return true;
}

// Runs points[todo[k]], up to `jobs` at once, each in its directory with
// its log; as one ends its record is written, its results read and
// ended(point) called. Returns "" or why a run could not be started.
std::string run_points(std::vector<Point> &points, const std::vector<size_t> &todo, long jobs,
                       const std::function<void(Point &)> &ended)
{
    std::vector<ChildRun> kids(todo.size());
    size_t unrecorded = 0;   // points whose record could not be written
    for (size_t k = 0; k < todo.size(); k++) {
        kids[k].argv = points[todo[k]].args;
        kids[k].log = points[todo[k]].dir + "/rtsim.log";
        kids[k].dir = points[todo[k]].dir;
    }
    const std::string e = run_children(kids, jobs, [&](size_t k) {
        Point &p = points[todo[k]];
        p.status = kids[k].status;
        read_results(p, p.dir);
        const std::string rec = record_text(p, p.status);
        if (std::string w = write_file_atomic(p.dir + "/sweep-point.txt", rec.data(), rec.size()); !w.empty()) {
            std::fprintf(stderr, "rtsim sweep: %s\n", w.c_str());
            unrecorded++;
        }
        ended(p);
    });
    if (!e.empty() || !unrecorded)
        return e;
    return "the record" + std::string(unrecorded > 1 ? "s of " + std::to_string(unrecorded) + " points" : " of 1 point") +
           " could not be written (above); a resume runs " + (unrecorded > 1 ? "them" : "it") + " again";
}

// The first line of a file, "" when there is none.
std::string first_line_of(const std::string &path)
{
    const std::string t = read_file(path);
    return t.substr(0, t.find('\n'));
}

// Before the points of `todo` run: every Verilated accelerator they need
// that the RTL cache does not hold yet (platform.md, "RTL configurations on
// demand") is built, each once, up to `jobs` at once, so that the points
// do not wait for one another's builds (and a cluster's tasks find them
// built). `rtsim rtl-build --dry-run` with a point's command line names its
// entry; one point of each missing entry builds it. A point whose build
// fails is failed with that error (and not run). Returns "" or why a build
// could not be started.
std::string prebuild_rtl(std::vector<Point> &points, std::vector<size_t> &todo, long jobs, bool quiet)
{
    auto rtl_build = [&](const Point &p, bool dry) {
        ChildRun r;
        r.argv = {p.args[0], "rtl-build"};
        if (dry)
            r.argv.push_back("--dry-run");
        r.argv.insert(r.argv.end(), p.args.begin() + 1, p.args.end());
        r.log = p.dir + (dry ? "/rtl-entry.txt" : "/rtl-build.log");
        r.dir = p.dir;
        return r;
    };
    // One dry run per RTL configuration, not per point: the points that agree
    // on everything the RTL build depends on share its answer.
    std::map<std::string, size_t> group_of;   // build key -> group
    std::vector<std::vector<size_t>> groups;  // each group's points
    for (size_t i : todo) {
        const std::string &key = points[i].rtl_key;
        if (key.empty())
            continue;
        const auto it = group_of.emplace(key, groups.size()).first;
        if (it->second == groups.size())
            groups.emplace_back();
        groups[it->second].push_back(i);
    }
    std::vector<ChildRun> dry;
    for (const std::vector<size_t> &g : groups)
        dry.push_back(rtl_build(points[g[0]], true));
    std::string err = run_children(dry, jobs, [](size_t) {});
    if (!err.empty())
        return err;
    std::map<std::string, std::vector<size_t>> missing;   // entry -> its points
    for (size_t k = 0; k < groups.size(); k++) {
        const std::string line = first_line_of(dry[k].log);
        ::unlink(dry[k].log.c_str());
        const size_t colon = line.find(": ");   // the entry's path, then its state
        if (dry[k].status == 1 && colon != std::string::npos && line.compare(0, 7, "rtsim: ") != 0)
            for (size_t i : groups[k])
                missing[line.substr(0, colon)].push_back(i);
    }
    if (missing.empty())
        return "";
    if (!quiet)
        std::fprintf(stderr, "rtsim sweep: building %zu RTL configuration%s first (minutes each, once)\n",
                     missing.size(), missing.size() == 1 ? "" : "s");
    std::vector<ChildRun> builds;
    std::vector<std::vector<size_t>> users;
    for (const auto &m : missing) {
        builds.push_back(rtl_build(points[m.second[0]], false));
        users.push_back(m.second);
    }
    std::vector<bool> failed(points.size(), false);
    err = run_children(builds, jobs, [&](size_t k) {
        if (builds[k].status == 0)
            return;
        const std::string why = run_error(builds[k].log);
        for (size_t i : users[k]) {
            points[i].status = builds[k].status;
            points[i].error = why;
            failed[i] = true;
        }
    });
    std::vector<size_t> left;
    for (size_t i : todo)
        if (!failed[i])
            left.push_back(i);
    todo = left;
    return err;
}

std::string failed_line(const Point &p)
{
    return "rtsim sweep: point " + p.name + " failed (exit " + std::to_string(p.status) + "): " + p.error;
}

// sweep.csv, sweep.json and sweep.html into dir, one row per point (a
// missing point, status -1: no exit code, its reason as the error).
// Returns 0, or 1 when a file could not be written.
int write_results(const Sweep &s, const std::vector<Point> &points, const std::string &dir, size_t &plots)
{
    std::string csv = "point,scene";
    for (const Grid &g : s.grids)
        csv += "," + csv_field(g.key);
    csv += ",exit";
    for (const Col &c : kCols)
        csv += std::string(",") + c.name;
    csv += ",image_digest\n";
    std::string json = "{\n  \"scenes\": [";
    for (size_t i = 0; i < s.scenes.size(); i++)
        json += (i ? ", " : "") + json_str(s.scenes[i]);
    json += "],\n  \"grid\": {";
    for (size_t gi = 0; gi < s.grids.size(); gi++) {
        json += (gi ? ", " : "") + json_str(s.grids[gi].key) + ": [";
        for (size_t v = 0; v < s.grids[gi].values.size(); v++)
            json += (v ? ", " : "") + json_str(s.grids[gi].values[v]);
        json += "]";
    }
    json += "},\n  \"points\": [";
    for (size_t i = 0; i < points.size(); i++) {
        const Point &p = points[i];
        const bool ok = p.status == 0;
        const std::string exit_code = p.status < 0 ? "" : std::to_string(p.status);
        auto dig = p.stats.find("image.digest");
        const std::string digest = ok && dig != p.stats.end() ? dig->second : "";
        csv += csv_field(p.name) + "," + csv_field(p.scene);
        json += std::string(i ? "," : "") + "\n    {\"point\": " + json_str(p.name) +
                ", \"scene\": " + json_str(p.scene) + ", \"params\": {";
        for (size_t gi = 0; gi < s.grids.size(); gi++) {
            csv += "," + csv_field(p.values[gi]);
            json += (gi ? ", " : "") + json_str(s.grids[gi].key) + ": " + json_str(p.values[gi]);
        }
        csv += "," + exit_code;
        json += "}, \"exit\": " + (exit_code.empty() ? "null" : exit_code) +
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
        [&](const std::string &tmp, int &count) { return sweep_script(s.grids, points, tmp, count, titles); },
        svgs);
    if (!perr.empty())
        std::fprintf(stderr, "rtsim sweep: warning: sweep.html has no plots: %s\n", perr.c_str());
    plots = svgs.size();
    const std::string html = sweep_html(s.scenes, s.grids, points, svgs, titles, perr);
    int rc = 0;
    for (const auto &f : {std::make_pair(std::string("sweep.csv"), csv),
                          std::make_pair(std::string("sweep.json"), json),
                          std::make_pair(std::string("sweep.html"), html)}) {
        std::string e = write_file_atomic(dir + "/" + f.first, f.second.data(), f.second.size());
        if (!e.empty()) {
            std::fprintf(stderr, "rtsim sweep: %s\n", e.c_str());
            rc = 1;
        }
    }
    return rc;
}

// --slurm / --slurm-script: the job array of the points not done yet,
// written to `script` (default DIR/sweep.sbatch) and submitted unless
// only_write.
int slurm_sweep(const Sweep &s, std::vector<Point> &points, const std::vector<size_t> &todo,
                const SlurmOptions &so, std::string script, bool only_write, bool quiet, const std::string &self)
{
    if (todo.empty()) {
        size_t plots = 0;
        const int rc = write_results(s, points, s.out, plots);
        if (!quiet)
            std::printf("rtsim sweep: all %zu points were done before, nothing for Slurm; wrote %s/sweep.csv, "
                        "sweep.json, sweep.html (%zu plots)\n", points.size(), s.out.c_str(), plots);
        return rc;
    }
    char *abs = ::realpath(s.out.c_str(), nullptr);
    const std::string dir = abs ? abs : s.out;
    std::free(abs);
    if (dir.find_first_of(" \t'\"\\%#") != std::string::npos)
        return fail2("rtsim sweep: " + dir + ": a space, quote, % or # in the sweep's path, which an #SBATCH "
                     "line cannot carry");
    const std::string command = "exec " + sh_quote(self) + " sweep --spec " + sh_quote(dir + "/" + kSpecFile) +
                                " --task \"$SLURM_ARRAY_TASK_ID\"";
    const std::string array = slurm_array(todo, so.throttle);
    const std::string text = slurm_script(so, array, dir + "/slurm-task-%a.log", command);
    if (script.empty())
        script = s.out + "/sweep.sbatch";
    std::string e = write_file_atomic(script, text.data(), text.size());
    if (!e.empty()) {
        std::fprintf(stderr, "rtsim sweep: %s\n", e.c_str());
        return 1;
    }
    if (only_write) {
        if (!quiet)
            std::printf("rtsim sweep: wrote %s, a Slurm job array of %zu task%s (%s) of %zu points; submit it "
                        "with sbatch %s, then rtsim sweep --collect %s\n", script.c_str(), todo.size(),
                        todo.size() == 1 ? "" : "s", array.c_str(), points.size(), script.c_str(),
                        s.out.c_str());
        return 0;
    }
    std::string job;
    e = slurm_submit(script, s.out + "/sbatch.log", job);
    if (!e.empty()) {
        std::fprintf(stderr, "rtsim sweep: --slurm: %s (the script is %s)\n", e.c_str(), script.c_str());
        return 1;
    }
    if (!quiet)
        std::printf("rtsim sweep: submitted Slurm job %s: %zu array task%s (%s) of %zu points, logs "
                    "%s/slurm-task-N.log; when it has ended: rtsim sweep --collect %s\n", job.c_str(),
                    todo.size(), todo.size() == 1 ? "" : "s", array.c_str(), points.size(), s.out.c_str(),
                    s.out.c_str());
    return 0;
}

// --spec FILE --task I: one array task, point I of the spec, run in the
// sweep's working directory with the local sweep's command line. Exit 0
// when the point is done (now or before), 1 when it failed, 2 for a bad
// spec or index.
int task_main(const std::string &spec, const std::string &task, const std::string &runner)
{
    Sweep s;
    std::string self, cwd;
    std::string e = read_spec(spec, s, self, cwd, &runner);
    if (!e.empty())
        return fail2("rtsim sweep: --spec " + e);
    if (::chdir(cwd.c_str()) != 0)
        return fail2("rtsim sweep: --spec " + spec + ": cannot enter the sweep's directory " + cwd + ": " +
                     std::strerror(errno));
    std::vector<Point> points = make_points(s, self);
    char *end = nullptr;
    const unsigned long i = std::strtoul(task.c_str(), &end, 10);
    if (task.empty() || *end || !std::isdigit((unsigned char)task[0]) || i >= points.size())
        return fail2("rtsim sweep: --task " + task + ": expected a point's index, 0.." +
                     std::to_string(points.size() - 1));
    Point &p = points[i];
    if (load_record(p, p.dir) && p.status == 0) {
        std::printf("rtsim sweep: task %lu: point %s was done before\n", i, p.name.c_str());
        return 0;
    }
    // the point's command line checked as the sweep that wrote the spec checked it
    std::vector<Point> one = {p};
    if (std::string why = check_points(one); !why.empty())
        return fail2(why);
    p.status = -1;
    p.error.clear();
    if (!make_dir(p.dir, e))
        return fail2("rtsim sweep: " + e);
    ::unlink((p.dir + "/sweep-point.txt").c_str());
    e = run_points(points, {i}, 1, [](Point &q) {
        if (q.status != 0)
            std::fprintf(stderr, "%s\n", failed_line(q).c_str());
    });
    if (!e.empty()) {
        std::fprintf(stderr, "rtsim sweep: %s\n", e.c_str());
        return 1;
    }
    const char *job = std::getenv("SLURM_ARRAY_JOB_ID");
    std::printf("rtsim sweep: task %lu%s%s: point %s: exit %d\n", i, job ? " of Slurm job " : "", job ? job : "",
                p.name.c_str(), p.status);
    return p.status == 0 ? 0 : 1;
}

// Why a point of a collected sweep has no record: its Slurm task's log
// says how it ended, if it has one.
std::string missing_reason(const std::string &dir, size_t task, const std::string &point_dir, const Point &p)
{
    const std::string full = record_text(p, 0), head = full.substr(0, full.size() - std::strlen("0\n"));
    const std::string log = dir + "/slurm-task-" + std::to_string(task) + ".log";
    std::string text;
    const std::string problem = read_regular_file(log, kLogLimit, text);
    if (problem.empty()) {
        std::istringstream f(text);
        std::string line, last;
        while (std::getline(f, line))
            if (!line.empty())
                last = line;
        return last.empty() ? "its Slurm task has not ended (" + log + " is empty)"
                            : "its Slurm task ended without it: " + last;
    }
    if (problem.rfind("cannot open", 0) != 0)
        return "its Slurm log " + log + " cannot be read: " + problem;
    const std::string record = point_dir + "/sweep-point.txt";
    std::string rec;
    if (const std::string e = read_regular_file(record, kRecordLimit, rec); e.rfind("cannot open", 0) == 0)
        return "never ran (no " + record + ", no " + log + ")";
    else if (!e.empty())
        return "its record " + record + " cannot be read: " + e;
    if (rec.compare(0, head.size(), head) != 0)
        return "its record " + record + " is of another command line";
    return "its record says it ended, but " + point_dir + "/stats.txt, which a finished point leaves, is "
           "missing or unreadable";
}

// --collect DIR: the points done merged into DIR's sweep.csv, sweep.json
// and sweep.html; the failed and missing ones listed, one line each.
int collect_main(const std::string &dir, bool quiet)
{
    struct stat st;
    if (::stat(dir.c_str(), &st) != 0)
        return fail2("rtsim sweep: --collect " + dir + ": " + std::strerror(errno));
    if (!S_ISDIR(st.st_mode))
        return fail2("rtsim sweep: --collect " + dir + ": not a directory");
    const std::string spec = dir + "/" + kSpecFile;
    if (::stat(spec.c_str(), &st) != 0)
        return fail2("rtsim sweep: --collect " + dir + ": no " + kSpecFile + " (not the directory of a sweep)");
    Sweep s;
    std::string self, cwd;
    std::string e = read_spec(spec, s, self, cwd, nullptr);
    if (!e.empty())
        return fail2("rtsim sweep: --collect " + e);
    std::vector<Point> points = make_points(s, self);
    size_t failed = 0, missing = 0;
    for (size_t i = 0; i < points.size(); i++) {
        Point &p = points[i];
        const std::string pd = dir + "/" + p.name;
        if (!load_record(p, pd)) {
            missing++;
            p.status = -1;
            p.error = missing_reason(dir, i, pd, p);
            std::fprintf(stderr, "rtsim sweep: point %s (task %zu) missing: %s\n", p.name.c_str(), i,
                         p.error.c_str());
        } else if (p.status != 0) {
            failed++;
            std::fprintf(stderr, "%s\n", failed_line(p).c_str());
        }
    }
    size_t plots = 0;
    const int rc = write_results(s, points, dir, plots);
    if (!quiet)
        std::printf("rtsim sweep: collected %zu points (%zu done, %zu failed, %zu missing); wrote %s/sweep.csv, "
                    "sweep.json, sweep.html (%zu plots)\n", points.size(), points.size() - failed - missing,
                    failed, missing, dir.c_str(), plots);
    return failed || missing || rc ? 1 : 0;
}

}  // namespace

int sweep_main(int argc, char **argv, const std::string &self)
{
    Sweep s;
    SlurmOptions so;
    std::string collect, spec, task, script, other, slurm_opt;
    long jobs = sysconf(_SC_NPROCESSORS_ONLN);
    bool quiet = false, slurm = false, jobs_given = false;
    for (int i = 1; i < argc; i++) {
        std::string a = argv[i], v;
        auto value = [&](const char *name) { return option_value(argc, argv, i, name, v); };
        if (a.find('\n') != std::string::npos)
            return fail2("rtsim sweep: an argument holds a line break, which " + std::string(kSpecFile) +
                         " cannot record");
        const std::string name = a.substr(0, a.find('='));
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (value("--collect")) {
            collect = v;
            continue;
        } else if (value("--spec")) {
            spec = v;
            continue;
        } else if (value("--task")) {
            task = v;
            continue;
        } else if (a == "--quiet" || a == "-q") {
            quiet = true;
            continue;
        } else if (value("--scene")) {
            s.scenes.push_back(v);
        } else if (value("--grid")) {
            const std::string e = add_grid(s.grids, v);
            if (!e.empty())
                return fail2("rtsim sweep: " + e);
        } else if (value("--out")) {
            s.out = v;
        } else if (value("-j") || value("--jobs")) {
            char *end = nullptr;
            jobs = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end || jobs < 1 || jobs > 256)
                return fail2("rtsim sweep: -j " + v + ": expected a count of 1..256");
            jobs_given = true;
        } else if (a == "--slurm") {
            slurm = true;
        } else if (value("--slurm-script")) {
            script = v;
        } else if (value("--partition") || value("--time") || value("--mem")) {
            (name == "--partition" ? so.partition : name == "--time" ? so.time : so.mem) = v;
            if (slurm_opt.empty())
                slurm_opt = name;
        } else if (a == "--out" || a == "--scene" || a == "--grid" || a == "-j" || a == "--collect" ||
                   a == "--spec" || a == "--task" || a == "--slurm-script" || a == "--partition" ||
                   a == "--time" || a == "--mem") {
            return fail2("rtsim sweep: " + a + " needs a value");
        } else {
            s.pass.push_back(a);
        }
        if (other.empty())
            other = name;
    }
    if (!spec.empty() || !task.empty()) {
        if (spec.empty() || task.empty() || !collect.empty() || !other.empty())
            return fail2("rtsim sweep: --spec FILE --task I (a Slurm array task's command) go together, alone");
        return task_main(spec, task, self);
    }
    if (!collect.empty()) {
        if (!other.empty())
            return fail2("rtsim sweep: --collect DIR takes no other option (" + other + " given)");
        return collect_main(collect, quiet);
    }
    const bool cluster = slurm || !script.empty();
    if (!slurm_opt.empty() && !cluster)
        return fail2("rtsim sweep: " + slurm_opt + " needs --slurm or --slurm-script");
    if (s.out.empty())
        return fail2("rtsim sweep: --out DIR is required (see rtsim sweep --help)");
    if (s.scenes.empty())
        return fail2("rtsim sweep: --scene FILE is required");
    if (s.grids.empty())
        return fail2("rtsim sweep: at least one --grid KEY=V1,V2,... is required");
    if (std::string e = slurm_check(so); !e.empty())
        return fail2("rtsim sweep: " + e);
    so.throttle = jobs_given ? jobs : 0;
    if (jobs < 1)
        jobs = 1;

    if (std::string why = check_point_count(s); !why.empty())
        return fail2(why);
    std::vector<Point> points = make_points(s, self);
    if (std::string why = check_points(points); !why.empty())
        return fail2(why);
    if (points[0].rtl_key.empty())   // an untimed engine
        for (const Grid &g : s.grids)
            if (timing_only(g.key))
                std::fprintf(stderr, "rtsim sweep: warning: --grid %s: the golden engine is untimed and ignores "
                             "it, so the points differ only in their other parameters (--engine rtl uses it)\n",
                             g.key.c_str());
    std::string err;
    if (!make_dir(s.out, err))
        return fail2("rtsim sweep: " + err);
    char cwd[4096];
    if (!::getcwd(cwd, sizeof cwd))
        return fail2(std::string("rtsim sweep: cannot read the working directory: ") + std::strerror(errno));
    const std::string spec_body = spec_text(s, self, cwd);
    if (std::string e = write_file_atomic(s.out + "/" + kSpecFile, spec_body.data(), spec_body.size());
        !e.empty()) {
        std::fprintf(stderr, "rtsim sweep: %s\n", e.c_str());
        return 1;
    }
    // Points done before with the same command line are kept.
    std::vector<size_t> todo;
    size_t kept = 0;
    for (size_t i = 0; i < points.size(); i++) {
        Point &p = points[i];
        if (load_record(p, p.dir) && p.status == 0) {
            p.kept = true;
            kept++;
            continue;
        }
        p.status = -1;
        p.error.clear();
        // A local point's folder is made as it starts (so a sweep stopped
        // before then leaves none behind); a cluster's tasks need theirs now.
        if (cluster && !make_dir(p.dir, err))
            return fail2("rtsim sweep: " + err);
        ::unlink((p.dir + "/sweep-point.txt").c_str());
        todo.push_back(i);
    }
    // The RTL builds the points need, first (for a cluster: on this host,
    // into the cache its tasks read, $RTSIM_CACHE_DIR on a shared disk).
    const std::vector<size_t> all_todo = todo;
    err = prebuild_rtl(points, todo, jobs, quiet);
    if (!err.empty())
        return fail2("rtsim sweep: " + err);
    size_t done = 0, failed = 0;
    for (size_t i : all_todo)
        if (points[i].status > 0) {   // its RTL did not build
            done++;
            failed++;
            std::fprintf(stderr, "%s\n", failed_line(points[i]).c_str());
        }
    if (cluster) {
        // The points whose RTL built go to Slurm; those whose build failed
        // were named above and make the exit 1.
        if (failed && todo.empty()) {
            std::fprintf(stderr, "rtsim sweep: no point left for Slurm (every RTL build it needed failed)\n");
            return 1;
        }
        const int rc = slurm_sweep(s, points, todo, so, script, !slurm, quiet, self);
        return failed ? 1 : rc;
    }

    const bool progress = !quiet && isatty(2);
    auto show = [&]() {
        if (progress)
            std::fprintf(stderr, "\rrtsim sweep: %zu of %zu points done, %zu failed, %zu kept from before",
                         done + kept, points.size(), failed, kept);
    };
    show();
    err = run_points(points, todo, jobs, [&](Point &p) {
        done++;
        if (p.status != 0) {
            failed++;
            std::fprintf(stderr, "%s%s\n", progress ? "\r\033[K" : "", failed_line(p).c_str());
        }
        show();
    });
    if (progress)
        std::fprintf(stderr, "\n");
    int rc = failed ? 1 : 0;
    if (!err.empty()) {
        std::fprintf(stderr, "rtsim sweep: %s\n", err.c_str());
        rc = 1;
    }
    size_t plots = 0;
    if (write_results(s, points, s.out, plots))
        rc = 1;
    if (!quiet)
        std::printf("rtsim sweep: %zu points (%zu run, %zu kept from before, %zu failed); wrote %s/sweep.csv, "
                    "sweep.json, sweep.html (%zu plots)\n", points.size(), done, kept, failed, s.out.c_str(),
                    plots);
    return rc;
}

}  // namespace rtsim
