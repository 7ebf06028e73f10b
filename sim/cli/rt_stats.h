// rt_stats.h - statistics registry of the rtsim command, gem5 style.
//
//   Stats st;
//   st.add("sim.cycles", cycles, "simulated cycles", "cycles");
//   st.add("cache.hit_rate", 0.93, "hits per line access");
//   st.write_txt(out + "/stats.txt");   // "" or an error line
//   st.write_json(out + "/stats.json");
//
// Values are integers (any integral type, kept exactly, signed or unsigned
// 64-bit) or doubles. Names are dotted ("cache.hits"): segments of
// [A-Za-z0-9_], no empty segment. A name may not be added twice, and a
// name may not be both a value and a group ("sim.cycles" and
// "sim.cycles.x"); both throw std::invalid_argument (programming errors).
//
// Order: everything is written in insertion order (stats.txt line order;
// in stats.json a group appears where its first member was added).
//
// stats.txt, one line per stat, columns aligned over the whole file:
//   NAME  VALUE  # DESCRIPTION (UNIT)
// NAME left-aligned and padded to the longest name, VALUE right-aligned to
// the widest value, then two spaces and the comment; "(UNIT)" is left out
// when the unit is empty, the whole comment when both are empty (no
// trailing blanks). Integers print exactly, doubles with %.6g ("nan",
// "inf", "-inf" for non-finite values).
//
// stats.json: the nested tree {"sim": {"cycles": 1234}, ...}, 2-space
// indent; integers exact, doubles with the fewest digits that read back
// equal (up to 17), non-finite doubles as null.
//
// Files are written by write_file_atomic (sim/io/rt_atomic_file.h): into
// PATH.tmp.XXXXXX in the same directory, checked end to end, then renamed
// over PATH, so a failed or interrupted write leaves the old file whole.
#ifndef RT_STATS_H
#define RT_STATS_H

#include <cstdint>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace rtsim {

class Stats {
public:
    enum class Kind { Int, UInt, Double };
    struct Stat {
        std::string name;
        Kind kind = Kind::Int;
        int64_t i = 0;   // Kind::Int
        uint64_t u = 0;  // Kind::UInt
        double d = 0;    // Kind::Double
        std::string description;
        std::string unit;
    };

    // Integral values (bool, char, int, size_t, uint64_t, ...): exact.
    template <class T, typename std::enable_if<std::is_integral<T>::value, int>::type = 0>
    void add(const std::string &name, T value, const std::string &description = "",
             const std::string &unit = "")
    {
        Stat s;
        s.name = name;
        if (std::is_signed<T>::value) {
            s.kind = Kind::Int;
            s.i = (int64_t)value;
        } else {
            s.kind = Kind::UInt;
            s.u = (uint64_t)value;
        }
        s.description = description;
        s.unit = unit;
        insert(std::move(s));
    }
    // Floating-point values.
    void add(const std::string &name, double value, const std::string &description = "",
             const std::string &unit = "");

    bool has(const std::string &name) const { return index_.count(name) != 0; }
    // nullptr when absent.
    const Stat *find(const std::string &name) const;
    const std::vector<Stat> &all() const { return stats_; }
    size_t size() const { return stats_.size(); }
    void clear();

    // Value as written to stats.txt ("1234", "0.93") / to stats.json.
    static std::string txt_value(const Stat &s);
    static std::string json_value(const Stat &s);

    std::string to_txt() const;
    std::string to_json() const;
    // Atomic writes (write_file_atomic, rt_atomic_file.h); "" or the error
    // line "rtsim: cannot write PATH: REASON".
    std::string write_txt(const std::string &path) const;
    std::string write_json(const std::string &path) const;

private:
    void insert(Stat s);

    std::vector<Stat> stats_;
    std::unordered_map<std::string, size_t> index_;
    std::unordered_set<std::string> groups_; // every proper prefix ("sim")
};

// Writes `text` to `path` with write_file_atomic (sim/io/rt_atomic_file.h).
// Returns "" or "rtsim: cannot write PATH: REASON".
std::string write_text(const std::string &path, const std::string &text);

} // namespace rtsim

#endif
