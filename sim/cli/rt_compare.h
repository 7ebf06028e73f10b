// rt_compare.h - `rtsim compare`: one workload under several traversal and
// execution schemes and BVH arities, side by side.
//
//   rtsim compare --scene S [--traversal A,B,...] [--exec X,Y,...] [--bvh 2,4]
//                 [--vary KEY=V1,V2,...] [-j N] --out DIR [any rtsim option ...]
//
// Each combination is an rtsim run of its own (the same scene, resolution,
// samples, seed and settings: the same rays) in DIR/<combination>/, up to N
// at once (default: the cores). --vary adds one parameter as a further axis
// (--set KEY=V in each run); one that changes the image (render.seed) is
// caught by the image check below. --trace, --dump-hits and --dump-geometry
// are refused: every run would write the same file. When all have ended, compare checks that
// their images are bit-identical (stats image.digest), prints a table of
// the figures that tell the schemes apart and writes it as DIR/compare.csv
// and DIR/compare.json. Exit 0; 1 when a run failed or two images differ
// (the line names the pair); 2 on a bad command line (one line).
#ifndef RT_COMPARE_H
#define RT_COMPARE_H

#include <string>

namespace rtsim {

// argv[0] is "compare"; self is the path of the rtsim executable to run.
int compare_main(int argc, char **argv, const std::string &self);

}  // namespace rtsim

#endif
