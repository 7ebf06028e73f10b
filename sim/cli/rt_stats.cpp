// rt_stats.cpp - statistics registry (see rt_stats.h).
#include "rt_stats.h"

#include "rt_atomic_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rtsim {

static bool valid_stat_name(const std::string &n)
{
    if (n.empty() || n.front() == '.' || n.back() == '.') return false;
    for (size_t k = 0; k < n.size(); k++) {
        char c = n[k];
        if (c == '.') {
            if (n[k - 1] == '.') return false;
        } else if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                     c == '_')) {
            return false;
        }
    }
    return true;
}

void Stats::insert(Stat s)
{
    const std::string &n = s.name;
    if (!valid_stat_name(n)) throw std::invalid_argument("rt_stats: bad stat name '" + n + "'");
    if (index_.count(n)) throw std::invalid_argument("rt_stats: stat " + n + " added twice");
    if (groups_.count(n)) throw std::invalid_argument("rt_stats: " + n + " is already a group");
    for (size_t dot = n.find('.'); dot != std::string::npos; dot = n.find('.', dot + 1))
        if (index_.count(n.substr(0, dot)))
            throw std::invalid_argument("rt_stats: " + n.substr(0, dot) + " is already a value, cannot hold " + n);
    for (size_t dot = n.find('.'); dot != std::string::npos; dot = n.find('.', dot + 1))
        groups_.insert(n.substr(0, dot));
    index_[n] = stats_.size();
    stats_.push_back(std::move(s));
}

void Stats::add(const std::string &name, double value, const std::string &description,
                const std::string &unit)
{
    Stat s;
    s.name = name;
    s.kind = Kind::Double;
    s.d = value;
    s.description = description;
    s.unit = unit;
    insert(std::move(s));
}

const Stats::Stat *Stats::find(const std::string &name) const
{
    auto it = index_.find(name);
    return it == index_.end() ? nullptr : &stats_[it->second];
}

void Stats::clear()
{
    stats_.clear();
    index_.clear();
    groups_.clear();
}

std::string Stats::txt_value(const Stat &s)
{
    switch (s.kind) {
    case Kind::Int: return std::to_string(s.i);
    case Kind::UInt: return std::to_string(s.u);
    case Kind::Double: break;
    }
    if (std::isnan(s.d)) return "nan";
    if (std::isinf(s.d)) return s.d > 0 ? "inf" : "-inf";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", s.d);
    return buf;
}

std::string Stats::json_value(const Stat &s)
{
    switch (s.kind) {
    case Kind::Int: return std::to_string(s.i);
    case Kind::UInt: return std::to_string(s.u);
    case Kind::Double: break;
    }
    if (!std::isfinite(s.d)) return "null";
    char buf[64];
    for (int prec = 6; prec <= 17; prec++) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, s.d);
        if (std::strtod(buf, nullptr) == s.d) break;
    }
    return buf;
}

std::string Stats::to_txt() const
{
    size_t wn = 0, wv = 0;
    std::vector<std::string> vals;
    vals.reserve(stats_.size());
    for (const Stat &s : stats_) {
        vals.push_back(txt_value(s));
        wn = std::max(wn, s.name.size());
        wv = std::max(wv, vals.back().size());
    }
    std::string o;
    for (size_t k = 0; k < stats_.size(); k++) {
        const Stat &s = stats_[k];
        std::string line = s.name + std::string(wn - s.name.size(), ' ') + "  " +
                           std::string(wv - vals[k].size(), ' ') + vals[k];
        std::string comment = s.description;
        if (!s.unit.empty()) comment += (comment.empty() ? "(" : " (") + s.unit + ")";
        if (!comment.empty()) line += "  # " + comment;
        o += line + "\n";
    }
    return o;
}

namespace {
struct Node {
    std::string key;
    long leaf = -1; // index into stats_, or -1 for a group
    std::vector<std::unique_ptr<Node>> kids;
    std::map<std::string, Node *> by_key;
};

std::string quote(const std::string &s)
{
    std::string r = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') { r += '\\'; r += c; }
        else if ((unsigned char)c < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", (unsigned)(unsigned char)c);
            r += b;
        } else r += c;
    }
    return r + "\"";
}

void emit(const Node &n, const std::vector<Stats::Stat> &stats, int depth, std::string &o)
{
    if (n.leaf >= 0) {
        o += Stats::json_value(stats[(size_t)n.leaf]);
        return;
    }
    if (n.kids.empty()) {
        o += "{}";
        return;
    }
    o += "{";
    for (size_t k = 0; k < n.kids.size(); k++) {
        o += k ? ",\n" : "\n";
        o += std::string((size_t)(depth + 1) * 2, ' ') + quote(n.kids[k]->key) + ": ";
        emit(*n.kids[k], stats, depth + 1, o);
    }
    o += "\n" + std::string((size_t)depth * 2, ' ') + "}";
}
} // namespace

std::string Stats::to_json() const
{
    Node root;
    for (size_t k = 0; k < stats_.size(); k++) {
        const std::string &name = stats_[k].name;
        Node *cur = &root;
        size_t start = 0;
        for (;;) {
            size_t dot = name.find('.', start);
            std::string seg = name.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
            auto it = cur->by_key.find(seg);
            Node *next;
            if (it == cur->by_key.end()) {
                cur->kids.push_back(std::make_unique<Node>());
                next = cur->kids.back().get();
                next->key = seg;
                cur->by_key[seg] = next;
            } else {
                next = it->second;
            }
            cur = next;
            if (dot == std::string::npos) break;
            start = dot + 1;
        }
        cur->leaf = (long)k;
    }
    std::string o;
    emit(root, stats_, 0, o);
    return o + "\n";
}

std::string write_text(const std::string &path, const std::string &text)
{
    const std::string e = write_file_atomic(path, text.data(), text.size());
    return e.empty() ? e : "rtsim: " + e;
}

std::string Stats::write_txt(const std::string &path) const
{
    return write_text(path, to_txt());
}

std::string Stats::write_json(const std::string &path) const
{
    return write_text(path, to_json());
}

} // namespace rtsim
