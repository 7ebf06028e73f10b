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
// the main statistics, DIR/sweep.html its plots; DIR/sweep-spec.txt the
// sweep itself (its working directory, rtsim's path, scenes, grids and
// options), from which a point's index gives the point. Exit 0, or 1 when
// a point failed.
//
//   rtsim sweep ... --slurm [--partition P] [--time T] [--mem M] [-j N]
//   rtsim sweep ... --slurm-script FILE
//
// write a Slurm batch script (DIR/sweep.sbatch or FILE) of one job array
// with a task per point not yet done (at most N at once), each task
// `rtsim sweep --spec DIR/sweep-spec.txt --task I`: point I run with the
// local sweep's command line in the sweep's working directory, its record
// written as a local sweep writes it. --slurm submits it with sbatch.
//
//   rtsim sweep --collect DIR
//
// merges the points done into DIR/sweep.csv, sweep.json and sweep.html and
// lists the failed and missing ones (a missing one with how its Slurm task
// ended, from DIR/slurm-task-I.log): exit 0 when every point is done, 1
// otherwise, 2 for a DIR that is not a sweep's.
#ifndef RT_SWEEP_H
#define RT_SWEEP_H

#include <string>

namespace rtsim {

// argv[0] is "sweep"; self is the path of the rtsim executable to run.
int sweep_main(int argc, char **argv, const std::string &self);

}  // namespace rtsim

#endif
