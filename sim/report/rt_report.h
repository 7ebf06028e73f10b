// rt_report.h - report.html of an rtsim run: one self-contained page.
//
// The page holds the image (image.png, embedded as a base64 data URI), the
// camera rays' heatmaps (heat_*.png, likewise, with their value ranges),
// the headline figures, the parameters whose value differs from the
// registered default (and those another setting switched off), and plots
// drawn by gnuplot's svg terminal and embedded as inline SVG. It loads
// nothing: no script, no style sheet, no image from elsewhere.
//
// gnuplot runs as a child process (`gnuplot FILE`, found on PATH) on a
// script with the data inline, in a temporary directory under $TMPDIR (or
// /tmp) that is removed afterwards. When it is missing, fails or runs over
// 60 s (then it is killed), the page is written without plots and
// `warning` says so in one line.
//
// Everything the page shows comes from the run's Stats (the same values as
// stats.txt) and Params; no SystemC.
#ifndef RT_REPORT_H
#define RT_REPORT_H

#include <functional>
#include <string>
#include <vector>

#include "rt_params.h"
#include "rt_stats.h"

namespace rtsim {

struct ReportHeatmap {
    std::string title;   // "interior nodes visited"
    std::string file;    // "heat_nodes.png", in the output directory
    double lo = 0, hi = 0;   // the legend's range, per camera ray
};

// One sample of the platform's timeline (report.sample_cycles): the
// fractions over the cycles since the previous sample.
struct ReportSample {
    double cycle = 0;        // the sample's end
    double dram_bytes_per_cycle = 0;
    double cache_hit_rate = 0;   // line hits per line access, -1 without accesses
    double box_busy = 0, tri_busy = 0;
};

struct ReportInput {
    std::string out_dir;
    std::string title;                    // the run in one line (scene, size, schemes)
    const Stats *stats = nullptr;
    const Params *params = nullptr;
    std::vector<std::string> run_notes;   // lines about the run (engine, presets, ...)
    std::vector<ReportHeatmap> heatmaps;
    std::vector<ReportSample> timeline;
    double dram_peak_bytes_per_cycle = 0;
};

// The page's HTML; `plots` are the SVG documents to embed, in the order
// plot_script() draws them (missing ones are left out).
std::string report_html(const ReportInput &in, const std::vector<std::string> &plots,
                        const std::string &plot_note);

// The gnuplot script that draws every plot into DIR/plotN.svg (N = 0, 1,
// ...), with the data inline; `count` receives how many plots it draws.
std::string plot_script(const ReportInput &in, const std::string &dir, int &count);

// Runs gnuplot on plot_script(), reads the SVGs, writes OUT/report.html.
// Returns "" or the one-line write error; `warning` receives "" or one line
// about the plots (gnuplot missing or failing).
std::string write_report(const ReportInput &in, std::string &warning);

// gnuplot on the script make_script(dir, count) returns for a temporary
// directory dir (removed afterwards), which draws dir/plotN.svg for N <
// count: the SVGs into `svgs` and "", or none and one line why (gnuplot
// missing, failing, or over 60 s).
std::string gnuplot_svgs(const std::function<std::string(const std::string &, int &)> &make_script,
                         std::vector<std::string> &svgs);

// One SVG of gnuplot_svgs() with every id prefixed (gnuplot names its canvas
// and point symbols the same in every file), to inline several in a page.
std::string prefix_ids(std::string svg, const std::string &prefix);
std::string html_escape(const std::string &s);
// A gnuplot string literal (single quotes; a quote is doubled).
std::string gp_str(const std::string &s);

} // namespace rtsim

#endif
