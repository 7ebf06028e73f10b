// rt_params.cpp - typed parameter registry (see rt_params.h).
#include "rt_params.h"

#include "rt_read_file.h"

#include <cjson/cJSON.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rtsim {

const char *const kDefaultPresetsPath = "sim/configs/presets.json";

const char *param_type_name(ParamType t)
{
    switch (t) {
    case ParamType::Int: return "int";
    case ParamType::Bool: return "bool";
    case ParamType::Double: return "double";
    case ParamType::String: return "string";
    case ParamType::Enum: return "enum";
    }
    return "?";
}

// ---------------------------------------------------------------- parsing

bool parse_int64(const std::string &text, int64_t &v, bool *overflow)
{
    if (overflow) *overflow = false;
    size_t i = 0;
    bool neg = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
        neg = text[i] == '-';
        i++;
    }
    int base = 10;
    if (i + 1 < text.size() && text[i] == '0' && (text[i + 1] == 'x' || text[i + 1] == 'X')) {
        base = 16;
        i += 2;
    }
    if (i >= text.size()) return false;
    uint64_t mag = 0;
    bool big = false;
    for (; i < text.size(); i++) {
        char c = text[i];
        int dgt;
        if (c >= '0' && c <= '9') dgt = c - '0';
        else if (base == 16 && c >= 'a' && c <= 'f') dgt = c - 'a' + 10;
        else if (base == 16 && c >= 'A' && c <= 'F') dgt = c - 'A' + 10;
        else return false;
        if (mag > (std::numeric_limits<uint64_t>::max() - (uint64_t)dgt) / (uint64_t)base) big = true;
        else mag = mag * (uint64_t)base + (uint64_t)dgt;
    }
    const uint64_t lim = neg ? (uint64_t)1 << 63 : ((uint64_t)1 << 63) - 1;
    if (big || mag > lim) {
        if (overflow) *overflow = true;
        return false;
    }
    v = neg ? (int64_t)(0 - mag) : (int64_t)mag;
    return true;
}

bool parse_double(const std::string &text, double &v)
{
    if (text.empty() || std::isspace((unsigned char)text[0])) return false;
    errno = 0;
    char *end = nullptr;
    double x = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size()) return false;
    if (!std::isfinite(x)) return false;
    v = x;
    return true;
}

bool parse_bool(const std::string &text, bool &v)
{
    if (text == "true" || text == "1" || text == "yes" || text == "on") { v = true; return true; }
    if (text == "false" || text == "0" || text == "no" || text == "off") { v = false; return true; }
    return false;
}

std::string parse_resolution(const std::string &text, int &w, int &h)
{
    const std::string bad = "expected WxH with positive integers";
    size_t x = text.find('x');
    if (x == std::string::npos || x == 0 || x + 1 >= text.size()) return bad;
    long vals[2];
    const std::string parts[2] = {text.substr(0, x), text.substr(x + 1)};
    for (int k = 0; k < 2; k++) {
        const std::string &s = parts[k];
        if (s.empty() || s.size() > 6) return bad;
        for (char c : s)
            if (c < '0' || c > '9') return bad;
        vals[k] = std::strtol(s.c_str(), nullptr, 10);
        if (vals[k] < 1 || vals[k] > 65536) return bad;
    }
    w = (int)vals[0];
    h = (int)vals[1];
    return "";
}

size_t edit_distance(const std::string &a, const std::string &b)
{
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); j++) prev[j] = j;
    for (size_t i = 1; i <= a.size(); i++) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); j++) {
            size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

// Fewest significant digits (6..17) that read back as the same double.
static std::string format_double(double v)
{
    char buf[64];
    for (int prec = 6; prec <= 17; prec++) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

// ---------------------------------------------------------------- Param

std::string Param::value_text() const
{
    switch (type) {
    case ParamType::Int: return std::to_string(i);
    case ParamType::Bool: return i ? "true" : "false";
    case ParamType::Double: return format_double(d);
    default: return s;
    }
}

std::string Param::default_text() const
{
    switch (type) {
    case ParamType::Int: return std::to_string(def_i);
    case ParamType::Bool: return def_i ? "true" : "false";
    case ParamType::Double: return format_double(def_d);
    default: return def_s;
    }
}

std::string Param::range_text() const
{
    switch (type) {
    case ParamType::Int:
        if (imax == std::numeric_limits<int64_t>::max())
            return ">= " + std::to_string(imin);
        return std::to_string(imin) + ".." + std::to_string(imax);
    case ParamType::Double: {
        // Whole numbers without an exponent: "0..1000000", not "0..1e+06".
        auto f = [](double v) {
            return v == std::floor(v) && std::fabs(v) < 1e15 ? std::to_string((int64_t)v) : format_double(v);
        };
        if (dmax == std::numeric_limits<double>::max()) return ">= " + f(dmin);
        return f(dmin) + ".." + f(dmax);
    }
    case ParamType::Bool: return "true|false";
    case ParamType::Enum: {
        if (!choices_summary.empty())
            return choices_summary;
        std::string r;
        for (size_t k = 0; k < choices.size(); k++) r += (k ? "|" : "") + choices[k];
        return r;
    }
    case ParamType::String: return "";
    }
    return "";
}

// ---------------------------------------------------------------- registry

static bool valid_name(const std::string &n)
{
    if (n.empty() || n.front() == '.' || n.back() == '.') return false;
    for (size_t k = 0; k < n.size(); k++) {
        char c = n[k];
        if (c == '.') {
            if (n[k - 1] == '.') return false;
        } else if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) {
            return false;
        }
    }
    return true;
}

Param &Params::add(Param p)
{
    if (!valid_name(p.name)) throw std::logic_error("rt_params: bad parameter name '" + p.name + "'");
    if (index_.count(p.name)) throw std::logic_error("rt_params: parameter " + p.name + " registered twice");
    std::string problem = check_text_param(p, p.default_text());
    if (!problem.empty())
        throw std::logic_error("rt_params: default of " + p.name + ": " + problem);
    index_[p.name] = params_.size();
    params_.push_back(std::move(p));
    return params_.back();
}

void Params::add_int(const std::string &name, int64_t def, int64_t min, int64_t max,
                     const std::string &unit, const std::string &description)
{
    if (min > max) throw std::logic_error("rt_params: empty range for " + name);
    Param p;
    p.name = name; p.type = ParamType::Int; p.unit = unit; p.description = description;
    p.imin = min; p.imax = max; p.i = p.def_i = def;
    add(std::move(p));
}

void Params::add_bool(const std::string &name, bool def,
                      const std::string &unit, const std::string &description)
{
    Param p;
    p.name = name; p.type = ParamType::Bool; p.unit = unit; p.description = description;
    p.i = p.def_i = def ? 1 : 0;
    add(std::move(p));
}

void Params::add_double(const std::string &name, double def, double min, double max,
                        const std::string &unit, const std::string &description)
{
    if (!(min <= max) || !std::isfinite(min) || !std::isfinite(max))
        throw std::logic_error("rt_params: bad range for " + name);
    Param p;
    p.name = name; p.type = ParamType::Double; p.unit = unit; p.description = description;
    p.dmin = min; p.dmax = max; p.d = p.def_d = def;
    add(std::move(p));
}

void Params::add_string(const std::string &name, const std::string &def,
                        const std::string &unit, const std::string &description,
                        StringValidator validator)
{
    Param p;
    p.name = name; p.type = ParamType::String; p.unit = unit; p.description = description;
    p.validator = std::move(validator); p.s = p.def_s = def;
    add(std::move(p));
}

void Params::add_enum(const std::string &name, const std::string &def,
                      const std::vector<std::string> &choices,
                      const std::string &unit, const std::string &description,
                      const std::string &summary)
{
    if (choices.empty()) throw std::logic_error("rt_params: no choices for " + name);
    Param p;
    p.name = name; p.type = ParamType::Enum; p.unit = unit; p.description = description;
    p.choices = choices; p.choices_summary = summary; p.s = p.def_s = def;
    add(std::move(p));
}

const Param *Params::find(const std::string &name) const
{
    auto it = index_.find(name);
    return it == index_.end() ? nullptr : &params_[it->second];
}

Param *Params::find_mut(const std::string &name)
{
    auto it = index_.find(name);
    return it == index_.end() ? nullptr : &params_[it->second];
}

const Param &Params::get(const std::string &name, ParamType t1, ParamType t2) const
{
    const Param *p = find(name);
    if (!p) throw std::out_of_range("rt_params: no parameter " + name);
    if (p->type != t1 && p->type != t2)
        throw std::logic_error("rt_params: " + name + " is " + param_type_name(p->type) +
                               ", read as " + param_type_name(t1));
    return *p;
}

int64_t Params::get_int(const std::string &name) const
{
    return get(name, ParamType::Int, ParamType::Int).i;
}

bool Params::get_bool(const std::string &name) const
{
    return get(name, ParamType::Bool, ParamType::Bool).i != 0;
}

double Params::get_double(const std::string &name) const
{
    return get(name, ParamType::Double, ParamType::Double).d;
}

const std::string &Params::get_string(const std::string &name) const
{
    return get(name, ParamType::String, ParamType::Enum).s;
}

const std::string &Params::source(const std::string &name) const
{
    const Param *p = find(name);
    if (!p) throw std::out_of_range("rt_params: no parameter " + name);
    return p->source;
}

std::string Params::suggest(const std::string &name) const
{
    std::string best;
    size_t best_d = std::numeric_limits<size_t>::max();
    std::string tail_match;
    int tail_count = 0;
    for (const Param &p : params_) {
        size_t d = edit_distance(name, p.name);
        if (d < best_d) { best_d = d; best = p.name; }
        size_t dot = p.name.rfind('.');
        if (dot != std::string::npos && p.name.compare(dot + 1, std::string::npos, name) == 0) {
            tail_match = p.name;
            tail_count++;
        }
    }
    // Close: at most 3 edits, and fewer than half the name's length.
    if (!best.empty() && best_d <= 3 && best_d * 2 < std::max<size_t>(name.size(), 2)) return best;
    if (tail_count == 1) return tail_match;
    return "";
}

// Static so that add() can check a default before the parameter exists.
std::string Params::check_text_param(const Param &p, const std::string &text)
{
    switch (p.type) {
    case ParamType::Int: {
        int64_t v;
        bool ovf = false;
        if (!parse_int64(text, v, &ovf))
            return ovf ? "out of range (" + p.range_text() + ")" : "not an integer";
        if (v < p.imin || v > p.imax) return "out of range (" + p.range_text() + ")";
        return "";
    }
    case ParamType::Bool: {
        bool b;
        return parse_bool(text, b) ? "" : "not a boolean (true|false)";
    }
    case ParamType::Double: {
        double v;
        if (!parse_double(text, v)) return "not a number";
        if (v < p.dmin || v > p.dmax) return "out of range (" + p.range_text() + ")";
        return "";
    }
    case ParamType::Enum:
        if (std::find(p.choices.begin(), p.choices.end(), text) == p.choices.end())
            return "not one of " + p.range_text();
        return "";
    case ParamType::String:
        return p.validator ? p.validator(text) : "";
    }
    return "";
}

std::string Params::check_text(const std::string &name, const std::string &text) const
{
    const Param *p = find(name);
    if (!p) {
        std::string s = suggest(name);
        return s.empty() ? "unknown parameter" : "unknown parameter (did you mean " + s + "?)";
    }
    return check_text_param(*p, text);
}

std::string Params::set_text(const std::string &name, const std::string &text,
                             const std::string &source)
{
    std::string problem = check_text(name, text);
    if (!problem.empty()) return problem;
    Param &p = *find_mut(name);
    switch (p.type) {
    case ParamType::Int: parse_int64(text, p.i); break;
    case ParamType::Bool: { bool b = false; parse_bool(text, b); p.i = b; break; }
    case ParamType::Double: parse_double(text, p.d); break;
    default: p.s = text; break;
    }
    p.source = source;
    return "";
}

static bool split_assignment(const std::string &a, std::string &name, std::string &value)
{
    size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0) return false;
    name = a.substr(0, eq);
    value = a.substr(eq + 1);
    return true;
}

std::string Params::check_assignment(const std::string &assignment) const
{
    std::string name, value;
    if (!split_assignment(assignment, name, value))
        return "rtsim: --set " + assignment + ": expected NAME=VALUE";
    std::string problem = check_text(name, value);
    return problem.empty() ? "" : "rtsim: --set " + assignment + ": " + problem;
}

std::string Params::apply_assignment(const std::string &assignment, const std::string &source)
{
    std::string err = check_assignment(assignment);
    if (!err.empty()) return err;
    std::string name, value;
    split_assignment(assignment, name, value);
    set_text(name, value, source);
    return "";
}

// ---------------------------------------------------------------- presets

void Params::split_config_spec(const std::string &spec, const std::string &default_file,
                               std::string &file, std::string &preset)
{
    size_t colon = spec.rfind(':');
    if (colon == std::string::npos || spec.find('/', colon) != std::string::npos) {
        file = spec;
        preset = "default";
    } else {
        file = spec.substr(0, colon);
        preset = spec.substr(colon + 1);
        if (preset.empty()) preset = "default";
    }
    if (file.empty()) file = default_file;
}

// RFC 6901 JSON pointer segment.
static std::string pointer_seg(const std::string &s)
{
    std::string r = "/";
    for (char c : s) {
        if (c == '~') r += "~0";
        else if (c == '/') r += "~1";
        else r += c;
    }
    return r;
}

static std::string json_kind(const cJSON *v)
{
    if (cJSON_IsBool(v)) return "a boolean";
    if (cJSON_IsNull(v)) return "null";
    if (cJSON_IsString(v)) return "a string";
    if (cJSON_IsArray(v)) return "an array";
    if (cJSON_IsObject(v)) return "an object";
    if (cJSON_IsNumber(v)) {
        double d = v->valuedouble;
        return d == std::floor(d) ? "an integer" : "a number with a fraction";
    }
    return "an unknown value";
}

// JSON value of a preset entry as the text set_text() takes, or a problem.
static std::string json_to_text(const Param &p, const cJSON *v, std::string &text)
{
    switch (p.type) {
    case ParamType::Int: {
        if (!cJSON_IsNumber(v)) return "expected an integer, got " + json_kind(v);
        double d = v->valuedouble;
        if (d != std::floor(d)) return "expected an integer, got " + format_double(d);
        if (!(std::fabs(d) < 9.2e18)) {
            text = format_double(d);
            return "";
        }
        text = std::to_string((int64_t)d);
        return "";
    }
    case ParamType::Bool:
        if (!cJSON_IsBool(v)) return "expected true or false, got " + json_kind(v);
        text = cJSON_IsTrue(v) ? "true" : "false";
        return "";
    case ParamType::Double:
        if (!cJSON_IsNumber(v)) return "expected a number, got " + json_kind(v);
        text = format_double(v->valuedouble);
        return "";
    case ParamType::Enum:
        // Numeric choices ("2", "4") may be written as JSON integers.
        if (cJSON_IsNumber(v) && v->valuedouble == std::floor(v->valuedouble) &&
            std::fabs(v->valuedouble) < 1e15) {
            text = std::to_string((int64_t)v->valuedouble);
            return "";
        }
        if (!cJSON_IsString(v)) return "expected a string, got " + json_kind(v);
        text = v->valuestring;
        return "";
    case ParamType::String:
        if (!cJSON_IsString(v)) return "expected a string, got " + json_kind(v);
        text = v->valuestring;
        return "";
    }
    return "unsupported type";
}

std::string Params::load_preset(const std::string &path, const std::string &preset,
                                const std::string &spec)
{
    // The file is named when the spec does not show it (`--config :PRESET`).
    const std::string head = "rtsim: --config " + spec + ": " +
                             (spec.compare(0, path.size(), path) == 0 ? "" : path + ": ");
    std::string text;
    std::string problem = read_regular_file(path, kPresetsMaxBytes, text);
    if (!problem.empty()) return head + problem;

    const char *end = nullptr;
    cJSON *root = cJSON_ParseWithOpts(text.c_str(), &end, 1);
    if (!root) {
        size_t pos = end ? (size_t)(end - text.c_str()) : 0;
        if (pos > text.size()) pos = text.size();
        size_t line = 1, col = 1;
        for (size_t k = 0; k < pos; k++) {
            if (text[k] == '\n') { line++; col = 1; }
            else col++;
        }
        return head + "JSON syntax error at line " + std::to_string(line) +
               ", column " + std::to_string(col);
    }
    struct Guard { cJSON *j; ~Guard() { cJSON_Delete(j); } } guard{root};

    if (!cJSON_IsObject(root)) return head + "expected a JSON object at the top level";
    const cJSON *presets = nullptr;
    for (const cJSON *m = root->child; m; m = m->next) {
        std::string key = m->string ? m->string : "";
        if (key == "presets") {
            if (!cJSON_IsObject(m)) return head + "/presets: expected an object, got " + json_kind(m);
            presets = m;
        } else if (key == "description" || key == "comparisons" || key == "comparison_description") {
            // (comparisons: rtsim compare --preset reads them)
            if (!cJSON_IsObject(m)) return head + "/" + key + ": expected an object, got " + json_kind(m);
        } else {
            return head + "unknown key " + pointer_seg(key) +
                   " (expected presets, description, comparisons, comparison_description)";
        }
    }
    if (!presets) return head + "no \"presets\" object";

    const cJSON *sel = nullptr;
    std::string names;
    for (const cJSON *m = presets->child; m; m = m->next) {
        std::string key = m->string ? m->string : "";
        names += (names.empty() ? "" : ", ") + key;
        if (key == preset) sel = m;
    }
    if (!sel)
        return head + "unknown preset " + preset + " (available: " +
               (names.empty() ? "none" : names) + ")";
    const std::string base = "/presets" + pointer_seg(preset);
    if (!cJSON_IsObject(sel)) return head + base + ": expected an object, got " + json_kind(sel);

    std::vector<std::pair<std::string, std::string>> todo;
    for (const cJSON *m = sel->child; m; m = m->next) {
        std::string key = m->string ? m->string : "";
        const std::string where = base + pointer_seg(key);
        const Param *p = find(key);
        if (!p) {
            std::string s = suggest(key);
            return head + "unknown key " + where + (s.empty() ? "" : " (did you mean " + s + "?)");
        }
        std::string vtext;
        problem = json_to_text(*p, m, vtext);
        if (!problem.empty()) return head + where + ": " + problem;
        problem = check_text_param(*p, vtext);
        if (!problem.empty()) return head + where + " = " + vtext + ": " + problem;
        todo.emplace_back(key, vtext);
    }
    for (const auto &kv : todo) set_text(kv.first, kv.second, "preset:" + preset);
    return "";
}

// ---------------------------------------------------------------- dump

static std::string json_value(const Param &p)
{
    switch (p.type) {
    case ParamType::Int: return std::to_string(p.i);
    case ParamType::Bool: return p.i ? "true" : "false";
    case ParamType::Double: return format_double(p.d);
    default: break;
    }
    cJSON *s = cJSON_CreateString(p.s.c_str());
    char *t = cJSON_PrintUnformatted(s);
    std::string r = t ? t : "\"\"";
    cJSON_free(t);
    cJSON_Delete(s);
    return r;
}

static std::string json_quote(const std::string &str)
{
    cJSON *s = cJSON_CreateString(str.c_str());
    char *t = cJSON_PrintUnformatted(s);
    std::string r = t ? t : "\"\"";
    cJSON_free(t);
    cJSON_Delete(s);
    return r;
}

std::string Params::to_json() const
{
    return to_json({});
}

std::string Params::to_json(const std::vector<std::pair<std::string, std::string>> &extra) const
{
    std::string o = "{\n  \"params\": {";
    for (size_t k = 0; k < params_.size(); k++)
        o += std::string(k ? "," : "") + "\n    " + json_quote(params_[k].name) + ": " + json_value(params_[k]);
    o += "\n  },\n  \"source\": {";
    for (size_t k = 0; k < params_.size(); k++)
        o += std::string(k ? "," : "") + "\n    " + json_quote(params_[k].name) + ": " + json_quote(params_[k].source);
    o += "\n  }";
    for (const auto &e : extra) o += ",\n  " + json_quote(e.first) + ": " + e.second;
    o += "\n}\n";
    return o;
}

std::string Params::help_text() const
{
    size_t wn = 4, wd = 7, wu = 4;
    for (const Param &p : params_) {
        wn = std::max(wn, p.name.size());
        wd = std::max(wd, p.default_text().size());
        wu = std::max(wu, p.unit.size());
    }
    auto pad = [](const std::string &s, size_t w) { return s + std::string(w > s.size() ? w - s.size() : 0, ' '); };
    std::string o = "  " + pad("NAME", wn) + "  " + pad("DEFAULT", wd) + "  " + pad("UNIT", wu) +
                    "  DESCRIPTION [ALLOWED VALUES]\n";
    for (const Param &p : params_) {
        std::string r = p.range_text();
        o += "  " + pad(p.name, wn) + "  " + pad(p.default_text(), wd) + "  " +
             pad(p.unit.empty() ? "-" : p.unit, wu) + "  " + p.description +
             (r.empty() ? "" : " [" + r + "]") + "\n";
    }
    return o;
}

} // namespace rtsim
