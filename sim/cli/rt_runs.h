// rt_runs.h - what `rtsim compare` and `rtsim sweep` share: rtsim runs of
// their own as child processes, up to N at once, and their stats.txt.
#ifndef RT_RUNS_H
#define RT_RUNS_H

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace rtsim {

// "a,b,c" -> {"a", "b", "c"} (an empty field stays an empty string).
std::vector<std::string> split_list(const std::string &s);

// "KEY=V1,V2,..." (a --grid or --vary value) into its key and values: ""
// or why not ("expected KEY=V1,V2,...", "an empty value").
std::string split_key_values(const std::string &s, std::string &key, std::vector<std::string> &values);

// A subcommand's option NAME VALUE or NAME=VALUE at argv[i]: true with the
// value in v (i moves past a separate value); false when argv[i] is not it
// or its value is missing.
bool option_value(int argc, char **argv, int &i, const char *name, std::string &v);

// stats.txt as name -> value; empty when the file is missing.
std::map<std::string, std::string> read_stats(const std::string &path);

// The whole of `path` when it is a regular file of at most `limit` bytes
// (rt_read_file.h: a FIFO or a device is not read), else "": how rtsim's
// subcommands read the files their runs leave (stats.txt, logs, records).
std::string read_text_file(const std::string &path, uint64_t limit = 64u << 20);
// The value of stat k as a number, 0 when it is missing.
double stat_num(const std::map<std::string, std::string> &m, const std::string &k);

// One child run: argv (argv[0] the program), its log file (stdout and
// stderr); after run_children, its exit code (128 + signal when killed).
// argv[0] without a slash is looked up on PATH.
struct ChildRun {
    std::vector<std::string> argv;
    std::string log;
    std::string dir;   // made (one level) as the run starts, when not empty: the log's folder
    int status = -1;
    int pid = -1;
};

// Run every job of `runs`, up to `jobs` at once; done(i) is called as run i
// ends, in the order they end. Returns "" or one line saying why a run
// could not be started (the others that started are waited for).
std::string run_children(std::vector<ChildRun> &runs, long jobs,
                         const std::function<void(size_t)> &done);

// The last line of a run's log that starts with "rtsim: " (its error), or
// "see LOG" when there is none.
std::string run_error(const std::string &log);

}  // namespace rtsim

#endif
