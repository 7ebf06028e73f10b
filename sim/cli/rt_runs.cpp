// rt_runs.cpp - see rt_runs.h.
#include "rt_runs.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "rt_read_file.h"

namespace rtsim {

std::vector<std::string> split_list(const std::string &s)
{
    std::vector<std::string> v;
    std::string cur;
    for (char c : s) {
        if (c == ',') {
            v.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    v.push_back(cur);
    return v;
}

std::string split_key_values(const std::string &s, std::string &key, std::vector<std::string> &values)
{
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
        return "expected KEY=V1,V2,...";
    key = s.substr(0, eq);
    values = split_list(s.substr(eq + 1));
    for (const std::string &x : values)
        if (x.empty())
            return "an empty value";
    return "";
}

bool option_value(int argc, char **argv, int &i, const char *name, std::string &v)
{
    const std::string a = argv[i], n = name, eq = n + "=";
    if (a == n) {
        if (i + 1 >= argc)
            return false;
        v = argv[++i];
        return true;
    }
    if (a.rfind(eq, 0) == 0) {
        v = a.substr(eq.size());
        return true;
    }
    return false;
}

std::string read_text_file(const std::string &path, uint64_t limit)
{
    std::string t;
    return read_regular_file(path, limit, t).empty() ? t : std::string();
}

std::map<std::string, std::string> read_stats(const std::string &path)
{
    std::map<std::string, std::string> m;
    std::istringstream f(read_text_file(path));
    std::string line;
    while (std::getline(f, line)) {
        std::istringstream is(line);
        std::string k, v;
        if (is >> k >> v && k[0] != '#')
            m[k] = v;
    }
    return m;
}

double stat_num(const std::map<std::string, std::string> &m, const std::string &k)
{
    auto it = m.find(k);
    return it == m.end() ? 0.0 : std::strtod(it->second.c_str(), nullptr);
}

std::string run_children(std::vector<ChildRun> &runs, long jobs,
                         const std::function<void(size_t)> &done)
{
    size_t next = 0, running = 0;
    std::string err;
    while (next < runs.size() || running > 0) {
        while (err.empty() && running < (size_t)(jobs < 1 ? 1 : jobs) && next < runs.size()) {
            ChildRun &r = runs[next++];
            pid_t pid = fork();
            if (pid == 0) {
                if (!r.dir.empty())
                    ::mkdir(r.dir.c_str(), 0777);   // (an existing one is fine; else the log says why)
                int fd = ::open(r.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
                if (fd >= 0) {
                    dup2(fd, 1);
                    dup2(fd, 2);
                    close(fd);
                }
                std::vector<char *> av;
                for (std::string &s : r.argv)
                    av.push_back(&s[0]);
                av.push_back(nullptr);
                execvp(r.argv[0].c_str(), av.data());
                std::fprintf(stderr, "rtsim: cannot run %s: %s\n", r.argv[0].c_str(), std::strerror(errno));
                _exit(127);
            }
            if (pid < 0) {
                err = std::string("cannot start a run: ") + std::strerror(errno);
                next = runs.size();
                break;
            }
            r.pid = pid;
            running++;
        }
        if (running == 0)
            break;
        int st = 0;
        pid_t pid = wait(&st);
        if (pid < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (size_t i = 0; i < runs.size(); i++)
            if (runs[i].pid == pid && runs[i].status < 0) {
                runs[i].status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
                running--;
                done(i);
            }
    }
    return err;
}

std::string run_error(const std::string &log)
{
    std::istringstream f(read_text_file(log));
    std::string line, why;
    while (std::getline(f, line))
        if (line.rfind("rtsim: ", 0) == 0)
            why = line;
    return why.empty() ? "see " + log : why;
}

}  // namespace rtsim
