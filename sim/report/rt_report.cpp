// rt_report.cpp - report.html (rt_report.h).
#include "rt_report.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

#include <csignal>
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include "rt_codes.h"
#include "rt_exec.h"

extern char **environ;

namespace rtsim {

namespace {

const char *const kRayKinds[3] = {"camera", "secondary", "shadow"};

double stat_value(const Stats &st, const std::string &name)
{
    const Stats::Stat *s = st.find(name);
    if (!s)
        return std::nan("");
    switch (s->kind) {
    case Stats::Kind::Int: return (double)s->i;
    case Stats::Kind::UInt: return (double)s->u;
    default: return s->d;
    }
}

}  // namespace

std::string html_escape(const std::string &s)
{
    std::string o;
    for (char c : s) {
        switch (c) {
        case '&': o += "&amp;"; break;
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '"': o += "&quot;"; break;
        default: o += c;
        }
    }
    return o;
}

namespace {

std::string base64(const std::string &bytes)
{
    static const char *const digits =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string o;
    o.reserve((bytes.size() + 2) / 3 * 4);
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const size_t n = bytes.size() - i < 3 ? bytes.size() - i : 3;
        uint32_t v = 0;
        for (size_t k = 0; k < 3; k++)
            v = v << 8 | (k < n ? (unsigned char)bytes[i + k] : 0u);
        for (size_t k = 0; k < 4; k++)
            o += k <= n ? digits[v >> (18 - 6 * k) & 63u] : '=';
    }
    return o;
}

// A whole small file ("" when it cannot be read).
std::string slurp(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::ostringstream ss;
    ss << f.rdbuf();
    return f ? ss.str() : std::string();
}

std::string fmt(const char *f, double v)
{
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

}  // namespace

std::string gp_str(const std::string &s)
{
    std::string o = "'";
    for (char c : s)
        o += c == '\'' ? std::string("''") : std::string(1, c);
    return o + "'";
}

namespace {

// The label of histogram bin b (rt_render.h, RT_RENDER_HIST_BINS).
std::string bin_label(int b, int bins)
{
    if (b == 0)
        return "0";
    const long lo = 1L << (b - 1), hi = (1L << b) - 1;
    if (b == bins - 1)
        return ">=" + std::to_string(lo);
    return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

}  // namespace

std::string prefix_ids(std::string svg, const std::string &prefix)
{
    const size_t start = svg.find("<svg");
    if (start == std::string::npos)
        return "";
    svg = svg.substr(start);
    for (const char *pat : {" id=\"", " id='", "href=\"#", "href='#", "url(#"}) {
        const std::string p = pat;
        for (size_t at = svg.find(p); at != std::string::npos; at = svg.find(p, at + p.size() + prefix.size()))
            svg.insert(at + p.size(), prefix);
    }
    return svg;
}

namespace {

// Runs `gnuplot script` with its output into `log`; "" or why it failed.
std::string run_gnuplot(const std::string &script, const std::string &log)
{
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    char arg0[] = "gnuplot";
    std::string s = script;
    char *argv[] = {arg0, &s[0], nullptr};
    pid_t pid;
    const int rc = posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return rc == ENOENT ? "gnuplot not found (Debian package gnuplot-nox)"
                            : std::string("cannot run gnuplot: ") + std::strerror(rc);
    // A gnuplot that hangs (a broken install) costs the run at most a minute.
    int status = 0;
    for (int waited_ms = 0;; waited_ms += 10) {
        const pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid || (r < 0 && errno != EINTR))
            break;
        if (waited_ms >= 60000) {
            kill(pid, SIGKILL);
            while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
            return "gnuplot did not finish within 60 s";
        }
        usleep(10000);
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
        return "";
    std::string first = slurp(log);
    first = first.substr(0, first.find('\n'));
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
        return "gnuplot not found (Debian package gnuplot-nox)";
    return "gnuplot failed" + (first.empty() ? std::string() : ": " + first);
}

}  // namespace

std::string plot_script(const ReportInput &in, const std::string &dir, int &count)
{
    const Stats &st = *in.stats;
    std::ostringstream g;
    count = 0;
    g << "set terminal svg size 620,340 fixed noenhanced font 'DejaVu Sans,11' background rgb 'white'\n";
    auto begin = [&](const std::string &title) {
        g << "reset\nset output " << gp_str(dir + "/plot" + std::to_string(count++) + ".svg") << "\n"
          << "set title " << gp_str(title) << "\nset key below\nset grid ytics\n";
    };
    const int deepest = (int)std::lround(std::isnan(stat_value(st, "pt.deepest")) ? 0 : stat_value(st, "pt.deepest"));
    const int bounces = deepest < 16 ? deepest : 16;
    const bool timed = stat_value(st, "sim.cycles") > 0;

    if (bounces > 0) {
        // Per bounce: unit busy and simd efficiency of the extend launches.
        g << "$bounce << EOD\n";
        for (int b = 0; b < bounces; b++) {
            const std::string p = "pt.bounce." + std::to_string(b) + ".";
            g << b << " " << stat_value(st, p + "util_box") << " " << stat_value(st, p + "util_tri") << " "
              << stat_value(st, p + "simd_efficiency") << " " << stat_value(st, p + "slots") << " "
              << stat_value(st, p + "live") << " " << stat_value(st, p + "live_fraction") << "\n";
        }
        g << "EOD\n";
        begin(std::string("Extend launches per bounce") + (timed ? "" : " (golden engine: untimed, no busy)"));
        g << "set xlabel 'bounce (0: camera rays)'\nset ylabel 'fraction'\nset yrange [0:1.05]\n"
             "set xtics 1\nset style data linespoints\n"
             "plot $bounce using 1:2 title 'box unit busy' lw 2 pt 7, "
             "'' using 1:3 title 'triangle unit busy' lw 2 pt 5, "
             "'' using 1:4 title 'simd efficiency' lw 2 pt 9 dt 2\n";
        begin("Live paths per bounce");
        g << "set xlabel 'bounce'\nset ylabel 'rays'\nset y2label 'live fraction'\nset y2range [0:1.05]\n"
             "set y2tics\nset ytics nomirror\nset yrange [0:*]\nset xtics 1\nset boxwidth 0.4\n"
          << "set xrange [-0.6:" << bounces - 0.4 << "]\n"
             "set style fill solid 0.6 border -1\n"
             "plot $bounce using ($1-0.2):5 with boxes title 'ray slots launched', "
             "'' using ($1+0.2):6 with boxes title 'live paths', "
             "'' using 1:7 axes x1y2 with linespoints lw 2 pt 7 title 'live fraction'\n";
    }

    // Per ray kind: unit busy and simd efficiency.
    g << "$kind << EOD\n";
    for (const char *k : {"extend", "shadow"}) {
        const std::string p = std::string("exec.") + k + ".";
        g << k << " " << stat_value(st, p + "util_box") << " " << stat_value(st, p + "util_tri") << " "
          << stat_value(st, p + "simd_efficiency") << "\n";
    }
    g << "EOD\n";
    begin("Unit busy and simd efficiency by ray kind");
    g << "set ylabel 'fraction'\nset yrange [0:1.05]\nset style data histograms\n"
         "set style histogram clustered gap 1\nset style fill solid 0.7 border -1\n"
         "plot $kind using 2:xtic(1) title 'box unit busy', '' using 3 title 'triangle unit busy', "
         "'' using 4 title 'simd efficiency'\n";

    // Histograms of the per-ray counters, as shares of each kind's rays.
    for (const std::string what : {"nodes", "tri_tests", "cycles"}) {
        if (!st.has("hist.camera." + what + ".0"))
            continue;
        const int bins = 16;
        double total[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++)
            for (int b = 0; b < bins; b++) {
                const double v = stat_value(st, "hist." + std::string(kRayKinds[k]) + "." + what + "." + std::to_string(b));
                total[k] += std::isnan(v) ? 0 : v;
            }
        int last = 0;
        for (int b = 0; b < bins; b++)
            for (int k = 0; k < 3; k++)
                if (stat_value(st, "hist." + std::string(kRayKinds[k]) + "." + what + "." + std::to_string(b)) > 0)
                    last = b;
        g << "$hist_" << what << " << EOD\n";
        for (int b = 0; b <= last; b++) {
            g << "\"" << bin_label(b, bins) << "\"";
            for (int k = 0; k < 3; k++) {
                const double v = stat_value(st, "hist." + std::string(kRayKinds[k]) + "." + what + "." + std::to_string(b));
                g << " " << (total[k] > 0 && !std::isnan(v) ? v / total[k] : 0.0);
            }
            g << "\n";
        }
        g << "EOD\n";
        const bool nodes = what == "nodes", tris = what == "tri_tests";
        begin(std::string(nodes ? "Interior nodes visited" : tris ? "Triangle tests" : "Cycles from issue to result") +
              " per ray, by ray kind");
        g << "set xlabel " << gp_str(nodes ? "interior nodes visited by the ray" : tris ? "triangle tests of the ray"
                                                                                      : "cycles from the ray's fetch to its hit write")
          << "\nset ylabel 'share of the kind''s rays'\nset yrange [0:*]\nset style data histograms\n"
             "set style histogram clustered gap 1\nset style fill solid 0.7 border -1\nset xtics rotate by -45\n"
             "plot $hist_" << what << " using 2:xtic(1) title 'camera', '' using 3 title 'secondary', "
             "'' using 4 title 'shadow'\n";
    }

    // Where the slot-cycles went, or the units' busy and idle cycles.
    if (st.has("slots.cycles")) {
        g << "$slots << EOD\n";
        for (const SlotCycleClass &c : kSlotCycleClasses)
            g << c.stat << " " << stat_value(st, std::string("slots.") + c.stat + "_fraction") << "\n";
        g << "EOD\n";
        begin("Slot-cycles by what the slots did");
        g << "set ylabel 'share of slot-cycles'\nset yrange [0:*]\nset style fill solid 0.7 border -1\n"
             "set boxwidth 0.6\nplot $slots using 0:2:xtic(1) with boxes notitle\n";
    } else if (timed) {
        const double box = stat_value(st, "util.box_unit"), tri = stat_value(st, "util.tri_unit");
        g << "$units << EOD\n\"box unit\" " << box << " " << 1 - box << "\n\"triangle unit\" " << tri << " "
          << 1 - tri << "\nEOD\n";
        begin("Unit cycles: busy or waiting (slot-cycle counters not built)");
        g << "set ylabel 'share of the cycles'\nset yrange [0:1.05]\nset style data histograms\n"
             "set style histogram rowstacked\nset style fill solid 0.7 border -1\nset boxwidth 0.5\n"
             "plot $units using 2:xtic(1) title 'busy (an issue)', '' using 3 title 'waiting'\n";
    }

    // SIMD lockstep: the lane-issues of each step kind's issues by outcome.
    if (st.has("lockstep.lane_issues")) {
        const double w = stat_value(st, "lockstep.group_lanes");
        g << "$lockstep << EOD\n";
        for (int k = 0; k < RT_STEP_KINDS; k++) {
            const std::string kind = rt_step_kind_name((rt_step_kind)k);
            const double useful = stat_value(st, "lockstep.useful_" + kind);
            g << kind << " " << useful << " " << w * stat_value(st, "lockstep." + kind + ".issues") - useful << "\n";
        }
        g << "EOD\n";
        begin("SIMD lockstep: lane-issues of each step kind's issues, useful or idle (" +
              fmt("%.3f", stat_value(st, "lockstep.efficiency")) + " useful in all)");
        g << "set ylabel 'lane-issues'\nset yrange [0:*]\nset style data histograms\n"
             "set style histogram rowstacked\nset style fill solid 0.7 border -1\nset boxwidth 0.5\n"
             "plot $lockstep using 2:xtic(1) title 'useful (the lane does the step)', "
             "'' using 3 title 'idle (other kind, waiting for its group, or no work)'\n";
    }

    // The platform's timeline.
    if (!in.timeline.empty()) {
        g << "$timeline << EOD\n";
        for (const ReportSample &s : in.timeline)
            g << s.cycle << " " << s.dram_bytes_per_cycle << " "
              << (s.cache_hit_rate < 0 ? std::string("NaN") : std::to_string(s.cache_hit_rate)) << " "
              << s.box_busy << " " << s.tri_busy << "\n";
        g << "EOD\n";
        begin("Timeline, one point per report.sample_cycles");
        g << "set xlabel 'cycle'\nset format x '%.0s%c'\nset ylabel 'DRAM bytes per cycle'\nset yrange [0:"
          << (in.dram_peak_bytes_per_cycle > 0 ? std::to_string(in.dram_peak_bytes_per_cycle * 1.05) : "*")
          << "]\nset y2label 'fraction'\nset y2range [0:1.05]\nset y2tics\nset ytics nomirror\n"
             "set style data lines\n"
             "plot $timeline using 1:2 title 'DRAM bandwidth' lw 2, "
             "'' using 1:3 axes x1y2 title 'cache hit rate' lw 1, "
             "'' using 1:4 axes x1y2 title 'box unit busy' lw 1, "
             "'' using 1:5 axes x1y2 title 'triangle unit busy' lw 1\n";
    }
    g << "unset output\n";
    return g.str();
}

std::string report_html(const ReportInput &in, const std::vector<std::string> &plots,
                        const std::string &plot_note)
{
    const Stats &st = *in.stats;
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<title>rtsim report: " << html_escape(in.title) << "</title>\n<style>\n"
      << "body { font-family: 'DejaVu Sans', sans-serif; margin: 1.5em; color: #222; max-width: 1300px; }\n"
      << "table { border-collapse: collapse; margin: 0.5em 0 1em; }\n"
      << "td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: left; }\n"
      << "td.n { text-align: right; font-variant-numeric: tabular-nums; }\n"
      << "img.px { image-rendering: pixelated; border: 1px solid #888; }\n"
      << "figure { display: inline-block; margin: 0 1.5em 1em 0; vertical-align: top; }\n"
      << "figcaption { font-size: 90%; max-width: 300px; }\n"
      << "</style>\n</head>\n<body>\n";
    h << "<h1>rtsim report</h1>\n<p>" << html_escape(in.title) << "</p>\n";

    // The image and the heatmaps.
    h << "<h2>Image and heatmaps of the camera rays</h2>\n";
    const std::string png = slurp(in.out_dir + "/image.png");
    if (!png.empty()) {
        const double w = stat_value(st, "image.width");
        const int shown = w > 0 && w < 256 ? (int)(w * std::ceil(256 / w)) : 256;
        h << "<figure><img class=\"px\" alt=\"the rendered image\" width=\"" << shown
          << "\" src=\"data:image/png;base64," << base64(png) << "\">"
          << "<figcaption>image.png (sRGB); image.exr holds the linear radiance</figcaption></figure>\n";
    }
    for (const ReportHeatmap &m : in.heatmaps) {
        const std::string hp = slurp(in.out_dir + "/" + m.file);
        if (hp.empty())
            continue;
        h << "<figure><img class=\"px\" alt=\"heatmap: " << html_escape(m.title)
          << "\" src=\"data:image/png;base64," << base64(hp) << "\"><figcaption>" << html_escape(m.title)
          << " per camera ray: " << fmt("%.3g", m.lo) << " (dark violet) to " << fmt("%.3g", m.hi)
          << " (yellow); " << html_escape(m.file) << ", raw sums in heatmaps.exr</figcaption></figure>\n";
    }

    // Headline figures.
    h << "<h2>Figures</h2>\n<table>\n";
    auto row = [&](const std::string &what, const std::string &name, const char *f, double scale = 1) {
        const double v = stat_value(st, name);
        if (std::isnan(v))
            return;
        h << "<tr><td>" << html_escape(what) << "</td><td class=\"n\">" << fmt(f, v * scale)
          << "</td><td>" << html_escape(name) << "</td></tr>\n";
    };
    row("simulated cycles", "sim.cycles", "%.0f");
    row("rays", "rays.total", "%.0f");
    row("extend rays", "rays.extend", "%.0f");
    row("shadow rays", "rays.shadow", "%.0f");
    row("interior nodes visited per ray", "trav.nodes_per_ray", "%.2f");
    row("triangle tests per ray", "trav.tri_tests_per_ray", "%.2f");
    row("box unit busy (%)", "util.box_unit", "%.1f", 100);
    row("triangle unit busy (%)", "util.tri_unit", "%.1f", 100);
    row("simd efficiency", "util.simd_efficiency", "%.3f");
    row("DRAM bytes", "mem.dram_bytes", "%.0f");
    row("stack bytes", "mem.stack_bytes", "%.0f");
    row("cache hit rate (%)", "mem.cache_hit_rate", "%.1f", 100);
    row("host seconds", "sim.host_seconds", "%.2f");
    h << "</table>\n<p>Every statistic, with its description and unit, is in stats.txt and stats.json.</p>\n";

    // Configuration that differs from the defaults.
    h << "<h2>Configuration that differs from the defaults</h2>\n";
    for (const std::string &n : in.run_notes)
        h << "<p>" << html_escape(n) << "</p>\n";
    std::ostringstream rows;
    int changed = 0;
    for (const Param &p : in.params->all()) {
        std::string because;
        const bool switched = p.type == ParamType::Bool && effective_bool(*in.params, p.name, &because) != (p.i != 0);
        if (p.value_text() == p.default_text() && !switched)
            continue;
        changed++;
        rows << "<tr><td>" << html_escape(p.name) << "</td><td>" << html_escape(p.value_text())
             << (switched ? " (in effect: " + std::string(p.i ? "false" : "true") + ", because " + because + ")" : "")
             << "</td><td>" << html_escape(p.default_text()) << "</td><td>" << html_escape(p.source) << "</td></tr>\n";
    }
    if (changed)
        h << "<table>\n<tr><th>parameter</th><th>value</th><th>default</th><th>set by</th></tr>\n" << rows.str()
          << "</table>\n";
    else
        h << "<p>Every parameter has its default value.</p>\n";
    h << "<p>config.json lists every parameter with its value and source.</p>\n";

    // Plots.
    h << "<h2>Plots</h2>\n";
    if (!plot_note.empty())
        h << "<p>No plots: " << html_escape(plot_note) << ".</p>\n";
    static const char *const kHowToRead =
        "Box and triangle unit busy: issue slots used per cycle of the launches; simd efficiency: "
        "useful lane slots per issued lane slot (1 under mimd). Live fraction: live paths per ray slot "
        "launched (below 1 under the stencil, whose dead paths keep their slots). Histograms: each ray "
        "kind's share of rays per bin of its own counter (bins double in width).";
    for (size_t k = 0; k < plots.size(); k++)
        if (!plots[k].empty())
            h << "<figure>" << prefix_ids(plots[k], "p" + std::to_string(k) + "_") << "</figure>\n";
    if (!plots.empty())
        h << "<p>" << kHowToRead << "</p>\n";
    h << "</body>\n</html>\n";
    return h.str();
}

std::string gnuplot_svgs(const std::function<std::string(const std::string &, int &)> &make_script,
                         std::vector<std::string> &svgs)
{
    svgs.clear();
    const char *tmpenv = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmpenv && *tmpenv ? tmpenv : "/tmp") + "/rtsim-plots.XXXXXX";
    if (!mkdtemp(&tmpl[0]))
        return "cannot make a temporary directory " + tmpl + ": " + std::strerror(errno);
    int count = 0;
    const std::string script = tmpl + "/plots.gp", log = tmpl + "/gnuplot.log";
    std::string err = write_text(script, make_script(tmpl, count));
    if (err.empty())
        err = run_gnuplot(script, log);
    for (int k = 0; k < count; k++) {
        const std::string f = tmpl + "/plot" + std::to_string(k) + ".svg";
        if (err.empty())
            svgs.push_back(slurp(f));
        ::unlink(f.c_str());
    }
    ::unlink(script.c_str());
    ::unlink(log.c_str());
    ::rmdir(tmpl.c_str());
    if (!err.empty())
        svgs.clear();
    return err;
}

std::string write_report(const ReportInput &in, std::string &warning)
{
    warning.clear();
    std::vector<std::string> plots;
    std::string err = gnuplot_svgs([&](const std::string &dir, int &count) { return plot_script(in, dir, count); },
                                   plots);
    if (!err.empty())
        warning = "report.html has no plots: " + err;
    const std::string note = warning.empty() ? "" : warning.substr(warning.find(": ") + 2);
    return write_text(in.out_dir + "/report.html", report_html(in, plots, note));
}

} // namespace rtsim
