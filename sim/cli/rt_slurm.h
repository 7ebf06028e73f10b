// rt_slurm.h - what `rtsim sweep --slurm` hands to Slurm: a batch script
// of one job array (one task per point) and its submission with sbatch.
//
//   SlurmOptions o{"batch", "30", "2G", 0};
//   std::string e = slurm_check(o);                  // "" or one line
//   std::string s = slurm_script(o, slurm_array({0, 1, 2, 5}, 0), "/abs/DIR/slurm-task-%a.log",
//                                "exec /abs/rtsim sweep --spec ... --task \"$SLURM_ARRAY_TASK_ID\"");
//   std::string id, why = slurm_submit("/abs/DIR/sweep.sbatch", "/abs/DIR/sbatch.log", id);
#ifndef RT_SLURM_H
#define RT_SLURM_H

#include <string>
#include <vector>

namespace rtsim {

// sbatch's --partition, --time and --mem (empty: the cluster's default) and
// the array's throttle (the most tasks running at once, 0 = no limit).
struct SlurmOptions {
    std::string partition, time, mem;
    long throttle = 0;
};

// "" or one line naming the value that sbatch would not take (or that an
// #SBATCH line cannot carry): a partition list of [A-Za-z0-9_.-] names,
// a time of minutes[:seconds], H:M:S or D-H[:M[:S]], a memory size of
// digits with an optional K, M, G or T.
std::string slurm_check(const SlurmOptions &o);

// The --array value for these task indices (ascending): runs as ranges,
// "0-3,5,7-9", then "%N" for a throttle N.
std::string slurm_array(const std::vector<size_t> &tasks, long throttle);

// The batch script: #SBATCH lines (job name, array, one task of one CPU,
// the per-task log `log_pattern`, partition, time, memory), then `command`.
std::string slurm_script(const SlurmOptions &o, const std::string &array, const std::string &log_pattern,
                         const std::string &command);

// A word for the shell, single-quoted when it holds anything but
// [A-Za-z0-9_./=:+-].
std::string sh_quote(const std::string &s);

// sbatch --parsable SCRIPT with its output in LOG: "" and the job id, or
// one line saying why it was not submitted (sbatch's own error line).
std::string slurm_submit(const std::string &script, const std::string &log, std::string &job_id);

}  // namespace rtsim

#endif
