// rt_scene_ply.cpp - structural check of PLY files (see rt_scene_ply.h).
#include "rt_scene_ply.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace rtsim {
namespace scene_ply {

namespace {

enum class Format { Ascii, LittleEndian, BigEndian };

struct Type {
    const char *name;
    int size;
    bool is_signed;
    bool is_float;
};

const Type kTypes[] = {
    {"char", 1, true, false},    {"int8", 1, true, false},     {"uchar", 1, false, false},
    {"uint8", 1, false, false},  {"short", 2, true, false},    {"int16", 2, true, false},
    {"ushort", 2, false, false}, {"uint16", 2, false, false},  {"int", 4, true, false},
    {"int32", 4, true, false},   {"uint", 4, false, false},    {"uint32", 4, false, false},
    {"float", 4, true, true},    {"float32", 4, true, true},   {"double", 8, true, true},
    {"float64", 8, true, true},
};

const Type *type_named(const std::string &name)
{
    for (const Type &t : kTypes)
        if (name == t.name) return &t;
    return nullptr;
}

struct Property {
    std::string name;
    const Type *count = nullptr;  // a list's length type; nullptr for a scalar
    const Type *item = nullptr;   // the value's (or the list items') type
    bool vertex_indices = false;  // a face's vertex index list
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> props;
};

std::vector<std::string> split(const std::string &line)
{
    std::vector<std::string> t;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) i++;
        size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t') j++;
        if (j > i) t.push_back(line.substr(i, j - i));
        i = j;
    }
    return t;
}

// A decimal count without sign, below 2^63; false otherwise.
bool parse_count(const std::string &s, uint64_t &v)
{
    if (s.empty() || s.size() > 18) return false;
    v = 0;
    for (char c : s) {
        if (c < '0' || c > '9') return false;
        v = v * 10 + (uint64_t)(c - '0');
    }
    return true;
}

uint64_t sat_mul(uint64_t a, uint64_t b) { return b && a > UINT64_MAX / b ? UINT64_MAX : a * b; }
uint64_t sat_add(uint64_t a, uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }

// Text from the file, for a message: control bytes as '?', at most 32
// characters (then "..."), so that a binary or hostile header cannot break
// the one-line message or flood it.
std::string shown(const std::string &text)
{
    std::string r;
    for (size_t i = 0; i < text.size() && i < 32; i++) {
        const unsigned char c = (unsigned char)text[i];
        r += c < 0x20 || c == 0x7f ? '?' : (char)c;
    }
    return text.size() > 32 ? r + "..." : r;
}

std::string quoted(const std::string &text) { return "\"" + shown(text) + "\""; }

// "" for a line of text (tabs allowed), else the first control byte.
std::string control_char(const std::string &line)
{
    for (char c : line) {
        const unsigned char u = (unsigned char)c;
        if ((u < 0x20 && c != '\t') || u == 0x7f) {
            char buf[48];
            std::snprintf(buf, sizeof buf, "a control character (0x%02x) in the line", u);
            return buf;
        }
    }
    return "";
}

std::string number_text(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string where(const Element &e, uint64_t entry)
{
    return "element " + shown(e.name) + ", entry " + std::to_string(entry);
}

// The body's entries, one value at a time, in binary or ASCII. An ASCII
// entry is one line (as assimp reads it): its values separated by spaces or
// tabs, integers as plain decimal digits, reals as decimal numbers.
class Body {
public:
    Body(const std::string &b, size_t at, Format f) : b_(b), p_(at), f_(f) {}

    // ASCII: starts the next entry's line; "" or the problem ("end" at the
    // end of the file). Binary: "".
    std::string begin_entry()
    {
        if (f_ != Format::Ascii) return std::string();
        if (p_ >= b_.size()) return "end";
        size_t nl = b_.find('\n', p_);
        if (nl == std::string::npos) nl = b_.size();
        tok_ = p_;
        end_ = nl > p_ && b_[nl - 1] == '\r' ? nl - 1 : nl;
        p_ = nl + 1;
        for (size_t i = tok_; i < end_; i++) {
            const unsigned char u = (unsigned char)b_[i];
            if ((u < 0x20 && u != '\t') || u == 0x7f) return control_char(std::string(1, (char)u));
        }
        skip_blanks();
        if (tok_ == end_) return "an empty line";
        return std::string();
    }

    // ASCII: "" when the entry's line has no values left.
    std::string end_entry()
    {
        if (f_ != Format::Ascii) return std::string();
        skip_blanks();
        return tok_ < end_ ? "more values on the line than the header declares" : std::string();
    }

    // Reads one value of type t into v (integers exactly, floats as
    // double). Returns false at the end of the file (binary) or of the line
    // (ASCII). `bad` gets a problem with the value.
    bool next(const Type &t, double &v, std::string &bad)
    {
        if (f_ != Format::Ascii) {
            if (b_.size() - p_ < (size_t)t.size) return false;
            uint64_t u = 0;
            for (int k = 0; k < t.size; k++) {
                const int at = f_ == Format::LittleEndian ? k : t.size - 1 - k;
                u |= (uint64_t)(unsigned char)b_[p_ + (size_t)at] << (8 * k);
            }
            p_ += (size_t)t.size;
            v = to_double(t, u);
            return true;
        }
        skip_blanks();
        if (tok_ == end_) return false;
        size_t q = tok_;
        while (q < end_ && b_[q] != ' ' && b_[q] != '\t') q++;
        const char *s = b_.data() + tok_;
        const size_t n = q - tok_;
        tok_ = q;
        if (!(t.is_float ? real_value(s, n, v) : integer_value(s, n, t.is_signed, v)))
            bad = quoted(std::string(s, n)) + (t.is_float ? " is not a number" : " is not an integer");
        return true;
    }

private:
    void skip_blanks()
    {
        while (tok_ < end_ && (b_[tok_] == ' ' || b_[tok_] == '\t')) tok_++;
    }

    // [-]digits (the sign only for signed types), at most 20 characters.
    static bool integer_value(const char *s, size_t n, bool is_signed, double &v)
    {
        size_t i = is_signed && n && s[0] == '-' ? 1 : 0;
        if (i == n || n > 20) return false;
        double m = 0;
        for (; i < n; i++) {
            if (s[i] < '0' || s[i] > '9') return false;
            m = m * 10 + (s[i] - '0');
        }
        v = s[0] == '-' ? -m : m;
        return true;
    }

    // [+-]digits[.digits][(e|E)[+-]digits], with a digit before or after
    // the point; at most 64 characters.
    static bool real_value(const char *s, size_t n, double &v)
    {
        if (n > 64) return false;
        size_t i = n && (s[0] == '-' || s[0] == '+') ? 1 : 0;
        size_t digits = 0;
        while (i < n && s[i] >= '0' && s[i] <= '9') i++, digits++;
        if (i < n && s[i] == '.') {
            i++;
            while (i < n && s[i] >= '0' && s[i] <= '9') i++, digits++;
        }
        if (digits == 0) return false;
        if (i < n && (s[i] == 'e' || s[i] == 'E')) {
            i++;
            if (i < n && (s[i] == '-' || s[i] == '+')) i++;
            size_t exp = 0;
            while (i < n && s[i] >= '0' && s[i] <= '9') i++, exp++;
            if (exp == 0) return false;
        }
        if (i != n) return false;
        char buf[72];
        std::memcpy(buf, s, n);
        buf[n] = '\0';
        v = std::strtod(buf, nullptr);
        return true;
    }

    static double to_double(const Type &t, uint64_t u)
    {
        if (t.is_float) {
            if (t.size == 4) {
                uint32_t w = (uint32_t)u;
                float f;
                std::memcpy(&f, &w, 4);
                return f;
            }
            double d;
            std::memcpy(&d, &u, 8);
            return d;
        }
        if (t.is_signed && (u >> (8 * t.size - 1)) & 1) return (double)(int64_t)(u | (~0ull << (8 * t.size)));
        return (double)u;
    }

    const std::string &b_;
    size_t p_;   // binary: the next value; ASCII: the next line
    Format f_;
    size_t tok_ = 0, end_ = 0;  // ASCII: the rest of the entry's line
};

}  // namespace

bool looks_like_ply(const std::string &bytes)
{
    // Assimp parses any file as PLY whose first three bytes are "ply" in
    // any case, whatever its name.
    if (bytes.size() < 3) return false;
    for (int k = 0; k < 3; k++)
        if (std::tolower((unsigned char)bytes[(size_t)k]) != "ply"[k]) return false;
    return true;
}

std::string check_ply(const std::string &b)
{
    const std::string H = "PLY header: ";
    if (b.compare(0, 4, "ply\n") != 0 && b.compare(0, 5, "ply\r\n") != 0)
        return H + "the file does not begin with the line \"ply\"";

    // ---- the header, line by line, within kPlyMaxHeaderBytes ----
    bool have_format = false, in_element = false;
    Format format = Format::Ascii;
    std::vector<Element> els;
    size_t pos = 0, body = std::string::npos;
    for (unsigned line_no = 1; body == std::string::npos; line_no++) {
        const size_t nl = b.find('\n', pos);
        const size_t end = nl == std::string::npos ? b.size() : nl;
        if (pos >= b.size() || end >= kPlyMaxHeaderBytes)
            return b.size() > kPlyMaxHeaderBytes
                       ? H + "no end_header in the first " + std::to_string(kPlyMaxHeaderBytes) + " bytes"
                       : H + "no end_header in the file's " + std::to_string(b.size()) + " bytes";
        std::string line = b.substr(pos, end - pos);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        pos = end + 1;
        const std::string at = H + "line " + std::to_string(line_no) + ": ";
        // Assimp also ends a line at CR, NUL and form feed: such a byte
        // inside a line would show it lines (and elements) this check
        // does not see.
        if (std::string bad = control_char(line); !bad.empty()) return at + bad;
        if (line_no == 1) continue;  // "ply"
        const std::vector<std::string> t = split(line);
        if (t.empty()) return at + "empty line";
        const std::string &key = t[0];
        // Assimp (5.2) ends an element's property list at the first line
        // that is not a property, a comment included: a later property line
        // is no element's there, so it is refused here.
        if (key != "property") in_element = key == "element";
        if (key == "comment" || key == "obj_info") continue;
        if (key == "format") {
            if (have_format) return at + "a second format line";
            if (t.size() != 3) return at + "expected \"format TYPE 1.0\"";
            if (t[1] == "ascii") format = Format::Ascii;
            else if (t[1] == "binary_little_endian") format = Format::LittleEndian;
            else if (t[1] == "binary_big_endian") format = Format::BigEndian;
            else return at + "unknown format " + quoted(t[1]);
            if (t[2] != "1.0") return at + "unsupported version " + quoted(t[2]);
            have_format = true;
        } else if (key == "element") {
            Element e;
            if (t.size() != 3) return at + "expected \"element NAME COUNT\"";
            e.name = t[1];
            if (!parse_count(t[2], e.count)) return at + "element count " + quoted(t[2]) + " is not a count";
            els.push_back(e);
        } else if (key == "property") {
            if (els.empty()) return at + "property before any element";
            if (!in_element) return at + "property after other lines than its element's";
            Property p;
            if (t.size() >= 2 && t[1] == "list") {
                if (t.size() != 5) return at + "expected \"property list COUNT_TYPE ITEM_TYPE NAME\"";
                p.count = type_named(t[2]);
                p.item = type_named(t[3]);
                p.name = t[4];
                if (!p.count || p.count->is_float) return at + "list length type " + quoted(t[2]) + " is not an integer type";
                if (!p.item) return at + "unknown type " + quoted(t[3]);
                p.vertex_indices = els.back().name == "face" &&
                                   (p.name == "vertex_indices" || p.name == "vertex_index");
                if (p.vertex_indices && p.item->is_float) return at + "vertex indices of type " + shown(t[3]);
            } else {
                if (t.size() != 3) return at + "expected \"property TYPE NAME\"";
                p.item = type_named(t[1]);
                p.name = t[2];
                if (!p.item) return at + "unknown type " + quoted(t[1]);
            }
            els.back().props.push_back(p);
        } else if (key == "end_header") {
            if (!have_format) return H + "no format line";
            body = std::min(pos, b.size());
        } else {
            return at + "unknown keyword " + quoted(key);
        }
    }

    // ---- the least the declared entries take, against the file's size ----
    const uint64_t body_bytes = b.size() - body;
    uint64_t need = 0, vertices = 0;
    for (size_t k = 0; k < els.size(); k++) {
        const Element &e = els[k];
        if (e.count && e.props.empty())
            return H + "element " + shown(e.name) + " has " + std::to_string(e.count) + " entries but no properties";
        // Assimp 5.2 reads the faces after an element of another name as
        // empty, and its triangulation then aborts; tristrips go unchecked.
        if (e.count && e.name != "vertex" && e.name != "face" && e.name != "edge" && e.name != "material")
            return H + "element " + shown(e.name) + " (" + std::to_string(e.count) +
                   " entries): only vertex, face, edge and material elements are read";
        for (size_t j = 0; j < k; j++)
            if (els[j].name == e.name) return H + "a second element " + shown(e.name);
        uint64_t least = 0;  // bytes per entry
        for (const Property &p : e.props)
            least += format == Format::Ascii ? 2 : (uint64_t)(p.count ? p.count->size : p.item->size);
        need = sat_add(need, sat_mul(e.count, least));
        // In ASCII the last value needs no separator after it.
        if (need > body_bytes + (format == Format::Ascii ? 1 : 0))
            return H + "element " + shown(e.name) + " claims " + std::to_string(e.count) + " entries, at least " +
                   (need == UINT64_MAX ? std::string("2^64") : std::to_string(need)) +
                   " bytes, but the file has " + std::to_string(body_bytes) + " bytes after the header";
        if (e.name == "vertex") vertices = e.count;
    }

    // ---- every entry, value by value ----
    Body in(b, body, format);
    // Built only on a failure: the walk takes a few ns per value.
    auto short_entry = [format](const Element &e, uint64_t i) {
        return format == Format::Ascii ? "PLY body: " + where(e, i) + ": the line ends before its values do"
                                       : "PLY body: the file ends in " + where(e, i);
    };
    for (const Element &e : els) {
        for (uint64_t i = 0; i < e.count; i++) {
            if (std::string bad = in.begin_entry(); !bad.empty())
                return bad == "end" ? "PLY body: the file ends in " + where(e, i) : "PLY body: " + where(e, i) + ": " + bad;
            for (const Property &p : e.props) {
                double v = 0;
                std::string bad;
                uint64_t n = 1;
                if (p.count) {
                    if (!in.next(*p.count, v, bad)) return short_entry(e, i);
                    if (!bad.empty()) return "PLY body: " + where(e, i) + ": " + bad;
                    if (!(v >= 0 && v < 0x1p63 && v == (double)(uint64_t)v))
                        return "PLY body: " + where(e, i) + ": list length " + number_text(v) +
                               " is not a count";
                    n = (uint64_t)v;
                    // Assimp's triangulation aborts on a face of no vertices.
                    if (p.vertex_indices && n == 0) return "PLY body: " + where(e, i) + ": a face without vertices";
                }
                for (uint64_t k = 0; k < n; k++) {
                    if (!in.next(*p.item, v, bad)) return short_entry(e, i);
                    if (!bad.empty()) return "PLY body: " + where(e, i) + ": " + bad;
                    if (p.vertex_indices && !(v >= 0 && v < (double)vertices && v == (double)(uint64_t)v))
                        return "PLY body: " + where(e, i) + ": vertex index " + number_text(v) +
                               " out of range (" + std::to_string(vertices) + " vertices)";
                }
            }
            if (std::string bad = in.end_entry(); !bad.empty()) return "PLY body: " + where(e, i) + ": " + bad;
        }
    }
    return "";
}

}  // namespace scene_ply
}  // namespace rtsim
