// rt_params.h - typed parameter registry of the rtsim command.
//
// Every tunable of the platform is one parameter with a dotted name
// ("cache.ways"), a type, a default, a unit and a one-line description.
// The platform's parameters are registered by register_default_params()
// (rt_default_params.cpp). A value can come from three places, in rising
// precedence:
//
//   default    the registered default;
//   preset     a named preset of a JSON presets file (load_preset(),
//              `--config FILE[:PRESET]`); source "preset:NAME";
//   option     `--set NAME=VALUE` or a dedicated flag such as `--spp`;
//              source "--set" or the flag ("--spp").
//
// parse_cli() applies every preset before every option, whatever their
// order on the command line, so `--set` always wins over a preset.
//
// Types and their text forms (set_text(), `--set`):
//   int     decimal, optional sign, or 0x hexadecimal; range [min, max]
//   bool    true|false, also 1|0, yes|no, on|off
//   double  strtod syntax, finite; range [min, max]
//   string  any text; a parameter may carry a validator
//   enum    one of the registered values, exact match
// In a presets file, ints are JSON numbers with no fractional part (exact
// up to 2^53), bools are true/false, doubles are numbers, strings are
// strings, enums are strings (or integers when the choice is numeric:
// "accel.bvh": 4).
//
// Errors are returned as text, never thrown; the registry itself throws
// std::logic_error / std::out_of_range only for programming errors
// (duplicate registration, a default out of range, reading a parameter
// that does not exist or with the wrong type).
//
// No SystemC dependency: the C++17 standard library and cJSON only.
#ifndef RT_PARAMS_H
#define RT_PARAMS_H

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

namespace rtsim {

// Presets file used when `--config` names no file (`--config :PRESET`),
// relative to the working directory.
extern const char *const kDefaultPresetsPath; // "sim/configs/presets.json"

enum class ParamType { Int, Bool, Double, String, Enum };

// "int", "bool", "double", "string", "enum".
const char *param_type_name(ParamType t);

// Optional check of a string parameter's value: "" when fine, else the
// problem, e.g. "expected WxH with positive integers".
using StringValidator = std::function<std::string(const std::string &)>;

struct Param {
    std::string name;
    ParamType type = ParamType::Int;
    std::string unit;        // "" when dimensionless
    std::string description; // one line

    // Range of Int and Double parameters (inclusive).
    int64_t imin = 0, imax = 0;
    double dmin = 0, dmax = 0;
    std::vector<std::string> choices; // Enum values, in registration order
    std::string choices_summary;      // Enum: range_text() instead of the list, when not empty
    StringValidator validator;        // String only, may be empty

    // Effective value: i for Int and Bool (0/1), d for Double, s for
    // String and Enum. def_* hold the default.
    int64_t i = 0, def_i = 0;
    double d = 0, def_d = 0;
    std::string s, def_s;

    std::string source = "default"; // "default", "preset:NAME", "--set", "--spp", ...

    // Value / default as text, in the form set_text() accepts
    // ("4", "true", "10", "short-stack").
    std::string value_text() const;
    std::string default_text() const;
    // "1..64", ">= 0", "2|4", "true|false", "" (unconstrained string).
    std::string range_text() const;
};

class Params {
public:
    // Registration; throws std::logic_error on a duplicate or malformed
    // name (must be dotted lower-case segments [a-z0-9_]), an empty range,
    // a default outside the range / not in choices / rejected by the
    // validator.
    void add_int(const std::string &name, int64_t def, int64_t min, int64_t max,
                 const std::string &unit, const std::string &description);
    void add_bool(const std::string &name, bool def,
                  const std::string &unit, const std::string &description);
    void add_double(const std::string &name, double def, double min, double max,
                    const std::string &unit, const std::string &description);
    void add_string(const std::string &name, const std::string &def,
                    const std::string &unit, const std::string &description,
                    StringValidator validator = StringValidator());
    // summary: how range_text() names a long list of choices (a pattern),
    // "" to list them
    void add_enum(const std::string &name, const std::string &def,
                  const std::vector<std::string> &choices,
                  const std::string &unit, const std::string &description,
                  const std::string &summary = "");

    // Lookup; nullptr when not registered.
    const Param *find(const std::string &name) const;
    bool has(const std::string &name) const { return find(name) != nullptr; }
    // All parameters, in registration order.
    const std::vector<Param> &all() const { return params_; }

    // Typed reads. Throw std::out_of_range for an unknown name and
    // std::logic_error for the wrong type (get_string reads String and Enum).
    int64_t get_int(const std::string &name) const;
    bool get_bool(const std::string &name) const;
    double get_double(const std::string &name) const;
    const std::string &get_string(const std::string &name) const;
    const std::string &source(const std::string &name) const;

    // Checks `text` as a value of parameter `name` without changing
    // anything. Returns "" when valid, else the problem, one of
    //   "unknown parameter" / "unknown parameter (did you mean X?)"
    //   "not an integer" / "not a number" / "not a boolean (true|false)"
    //   "out of range (1..64)" / "out of range (>= 0)"
    //   "not one of 2|4" / a string validator's message
    std::string check_text(const std::string &name, const std::string &text) const;
    // check_text(), then stores the value with the given source. Returns
    // "" on success, else the problem (nothing changed).
    std::string set_text(const std::string &name, const std::string &text,
                         const std::string &source);

    // "NAME=VALUE" as given to --set: returns "" or the full error line
    // "rtsim: --set NAME=VALUE: PROBLEM" (or "...: expected NAME=VALUE").
    // check_assignment() validates only; apply_assignment() also stores.
    std::string check_assignment(const std::string &assignment) const;
    std::string apply_assignment(const std::string &assignment,
                                 const std::string &source = "--set");

    // Loads preset `preset` of the JSON presets file `path` and applies its
    // values with source "preset:PRESET". `spec` is the text used in error
    // messages (normally the --config argument). Returns "" or the full
    // error line "rtsim: --config SPEC: PROBLEM"; on error nothing changed.
    // File format:
    //   {"presets": {"NAME": {"param.name": VALUE, ...}, ...},
    //    "description": {"NAME": "one line", ...}}      (optional)
    std::string load_preset(const std::string &path, const std::string &preset,
                            const std::string &spec);
    // Splits a --config argument FILE[:PRESET] at its last ':' (a ':'
    // followed by a '/' is part of the file name). Empty FILE means
    // default_file, missing PRESET means "default".
    static void split_config_spec(const std::string &spec, const std::string &default_file,
                                  std::string &file, std::string &preset);

    // The closest registered name to `name` (edit distance, or an exact
    // match of the last segment), "" when nothing is close.
    std::string suggest(const std::string &name) const;

    // config.json text:
    //   {"params": {"accel.slots": 4, ...}, "source": {"accel.slots": "default", ...}}
    // Flat dotted keys, registration order, values in their JSON type
    // (ints exact, doubles with the fewest digits that read back equal).
    std::string to_json() const;
    // Same, with extra top-level members after "source": each pair is a
    // member name and its value as JSON text (not checked), e.g.
    // {"run", "{\"engine\": \"rtl\"}"}.
    std::string to_json(const std::vector<std::pair<std::string, std::string>> &extra) const;

    // Text block for --help: one line per parameter with default, unit,
    // range and description.
    std::string help_text() const;

private:
    Param &add(Param p);
    Param *find_mut(const std::string &name);
    const Param &get(const std::string &name, ParamType t1, ParamType t2) const;
    static std::string check_text_param(const Param &p, const std::string &text);

    std::vector<Param> params_;
    std::unordered_map<std::string, size_t> index_;
};

// The largest presets file load_preset() reads (1 MiB).
constexpr uint64_t kPresetsMaxBytes = 1ull << 20;

// Registers every parameter of the platform (rt_default_params.cpp).
void register_default_params(Params &p);

// A boolean parameter of the defaults that another one can switch off, as
// the run uses it: render.mis is false under render.nee=false (MIS weighs
// NEE's samples against the BSDF's). Any other name is its own value.
// `because`, when given, gets the setting that switched it off
// ("render.nee=false"), or "" when the value is the parameter's own.
bool effective_bool(const Params &p, const std::string &name, std::string *because = nullptr);

// Parses "WxH" (positive decimal integers, each <= 65536). Returns "" and
// sets w, h, or returns "expected WxH with positive integers".
std::string parse_resolution(const std::string &text, int &w, int &h);

// Text parsers shared by the registry and the command line. Return true on
// success. parse_int64: optional sign, decimal or 0x hex, whole string;
// sets *overflow when the digits are valid but do not fit.
bool parse_int64(const std::string &text, int64_t &v, bool *overflow = nullptr);
bool parse_double(const std::string &text, double &v);
bool parse_bool(const std::string &text, bool &v);

// Levenshtein distance.
size_t edit_distance(const std::string &a, const std::string &b);

} // namespace rtsim

#endif
