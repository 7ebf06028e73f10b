// rt_slurm.cpp - see rt_slurm.h.
#include "rt_slurm.h"

#include <cctype>
#include <sstream>

#include "rt_runs.h"

namespace rtsim {

namespace {

bool all_digits(const std::string &s)
{
    if (s.empty())
        return false;
    for (char c : s)
        if (!std::isdigit((unsigned char)c))
            return false;
    return true;
}

// sbatch's time formats: [D-]A[:B[:C]], every part digits.
bool slurm_time(const std::string &t)
{
    const size_t dash = t.find('-');
    if (dash != std::string::npos && !all_digits(t.substr(0, dash)))
        return false;
    std::string part;
    int parts = 0;
    for (char c : (dash == std::string::npos ? t : t.substr(dash + 1)) + ":") {
        if (c != ':') {
            part += c;
        } else if (!all_digits(part) || ++parts > 3) {
            return false;
        } else {
            part.clear();
        }
    }
    return true;
}

}  // namespace

std::string slurm_check(const SlurmOptions &o)
{
    if (!o.partition.empty()) {
        for (const std::string &p : split_list(o.partition)) {
            bool good = !p.empty();
            for (char c : p)
                good = good && (std::isalnum((unsigned char)c) || c == '_' || c == '.' || c == '-');
            if (!good)
                return "--partition " + o.partition + ": expected partition names of letters, digits, _ . - "
                       "(a comma between names)";
        }
    }
    if (!o.time.empty() && !slurm_time(o.time))
        return "--time " + o.time + ": expected minutes, M:S, H:M:S, D-H, D-H:M or D-H:M:S";
    if (!o.mem.empty()) {
        std::string digits = o.mem;
        if (std::string("KMGTkmgt").find(digits.back()) != std::string::npos)
            digits.pop_back();
        if (!all_digits(digits))
            return "--mem " + o.mem + ": expected a size in megabytes, or digits with K, M, G or T";
    }
    return "";
}

std::string slurm_array(const std::vector<size_t> &tasks, long throttle)
{
    std::string a;
    for (size_t i = 0; i < tasks.size();) {
        size_t j = i;
        while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1)
            j++;
        a += (a.empty() ? "" : ",") + std::to_string(tasks[i]);
        if (j > i)
            a += "-" + std::to_string(tasks[j]);
        i = j + 1;
    }
    return throttle > 0 ? a + "%" + std::to_string(throttle) : a;
}

std::string sh_quote(const std::string &s)
{
    bool plain = !s.empty();
    for (char c : s)
        plain = plain && (std::isalnum((unsigned char)c) || std::string("_./=:+-").find(c) != std::string::npos);
    if (plain)
        return s;
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string slurm_script(const SlurmOptions &o, const std::string &array, const std::string &log_pattern,
                         const std::string &command)
{
    std::string s = "#!/bin/bash\n"
                    "# rtsim sweep: a Slurm job array, one task per point of the sweep.\n"
                    "#SBATCH --job-name=rtsim-sweep\n"
                    "#SBATCH --array=" + array + "\n"
                    "#SBATCH --ntasks=1\n"
                    "#SBATCH --cpus-per-task=1\n"
                    "#SBATCH --output=" + log_pattern + "\n";
    if (!o.partition.empty())
        s += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.time.empty())
        s += "#SBATCH --time=" + o.time + "\n";
    if (!o.mem.empty())
        s += "#SBATCH --mem=" + o.mem + "\n";
    return s + command + "\n";
}

std::string slurm_submit(const std::string &script, const std::string &log, std::string &job_id)
{
    std::vector<ChildRun> run(1);
    run[0].argv = {"sbatch", "--parsable", script};
    run[0].log = log;
    std::string err = run_children(run, 1, [](size_t) {});
    if (!err.empty())
        return err;
    std::istringstream f(read_text_file(log));
    std::string line, last;
    while (std::getline(f, line))
        if (!line.empty())
            last = line;
    if (run[0].status == 127 && last.rfind("rtsim: ", 0) == 0)
        return last.substr(7) + " (Slurm's sbatch is not on PATH)";
    if (run[0].status != 0)
        return "sbatch failed (exit " + std::to_string(run[0].status) + "): " + (last.empty() ? "no message" : last);
    // --parsable prints "JOBID" or "JOBID;CLUSTER"
    job_id = last.substr(0, last.find(';'));
    if (!all_digits(job_id))
        return "sbatch printed no job id: " + last;
    return "";
}

}  // namespace rtsim
