// rt_sweep.h - `rtsim sweep`: a design-space sweep on the local cores.
//
//   rtsim sweep --scene S [--scene S2 ...] --grid KEY=V1,V2,... [--grid ...]
//               [-j N] [--quiet] --out DIR [any rtsim option ...]
//
// The points are every scene times the cross product of the grids (the last
// grid varies fastest); each is an rtsim run of its own with --set KEY=V for
// each grid, in DIR/<point>/, up to N at once (default: the cores), with a
// progress line on a terminal. Every point is checked as rtsim would check
// its command line before anything runs (a bad key or value: one line, exit
// 2). A point that fails is reported with its error as it ends and the
// others go on. A point whose directory holds the result of a finished run
// with the same command line is not run again, so an interrupted sweep
// resumes where it stopped. At the end DIR/sweep.csv and DIR/sweep.json
// hold one row per point: its scene, its grid values, its exit code and
// the main statistics. Exit 0, or 1 when a point failed.
#ifndef RT_SWEEP_H
#define RT_SWEEP_H

#include <string>

namespace rtsim {

// argv[0] is "sweep"; self is the path of the rtsim executable to run.
int sweep_main(int argc, char **argv, const std::string &self);

}  // namespace rtsim

#endif
