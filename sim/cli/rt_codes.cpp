// rt_codes.cpp - the name-to-code tables (rt_codes.h).
#include "rt_codes.h"

#include <stdexcept>
#include <string_view>
#include <utility>

#include "rt_exec.h"
#include "rt_hit_dump.h"
#include "rt_render.h"
#include "rt_trav.h"

namespace rtsim {

CodeTable::CodeTable(const char *key, std::vector<NamedCode> entries, const char *summary)
    : key_(key), entries_(std::move(entries)), summary_(summary)
{
}

std::vector<std::string> CodeTable::names() const
{
    std::vector<std::string> v;
    for (const NamedCode &e : entries_)
        v.push_back(e.name);
    return v;
}

std::string CodeTable::choices_text() const
{
    if (summary_)
        return summary_;
    std::string s;
    for (const NamedCode &e : entries_)
        s += (s.empty() ? "" : "|") + std::string(e.name);
    return s;
}

std::string CodeTable::choices_prose() const
{
    std::string s;
    for (size_t i = 0; i < entries_.size(); i++)
        s += (i == 0 ? "" : i + 1 == entries_.size() ? " or " : ", ") + std::string(entries_[i].name);
    return s;
}

bool CodeTable::has(const std::string &name) const
{
    uint32_t code;
    return code_of(name, code).empty();
}

std::string CodeTable::code_of(const std::string &name, uint32_t &code) const
{
    for (const NamedCode &e : entries_) {
        if (name == e.name) {
            code = e.code;
            return "";
        }
    }
    return "rtsim: " + std::string(key_) + "=" + name + ": not one of " + choices_text();
}

const char *CodeTable::name_of(uint32_t code) const
{
    for (const NamedCode &e : entries_)
        if (e.code == code)
            return e.name;
    return nullptr;
}

const CodeTable &traversal_codes()
{
    // rt_pkg::trav_scheme_e's members, named in kebab-case (TravFullStack:
    // full-stack)
    static const CodeTable t("accel.traversal", {
#define RT_TRAVERSAL_CODE(name, code, cli_name, note) {cli_name, RT_TRAV_##name},
        RT_PKG_TRAV_SCHEME_E(RT_TRAVERSAL_CODE)
#undef RT_TRAVERSAL_CODE
    });
    return t;
}

const CodeTable &bvh_codes()
{
    static const CodeTable t("accel.bvh", {{"2", 2}, {"4", 4}});
    return t;
}

const CodeTable &exec_codes()
{
    // simd:W[:if-if][+persistent]: while-while (the default) or if-if, group
    // or lane refill; W = 4 << wcode
    static const CodeTable t("accel.exec", [] {
        // the entries' names outlive the table's construction (reserved: no
        // reallocation moves them)
        static std::vector<std::string> names;
        names.reserve(16);
        std::vector<NamedCode> e = {{"mimd", RT_MODE_EXEC(RT_MODE_EXEC_MIMD, 0)},
                                    {"packet:4", RT_MODE_EXEC(RT_MODE_EXEC_PACKET, 0)},
                                    {"packet:8", RT_MODE_EXEC(RT_MODE_EXEC_PACKET, 1)},
                                    {"packet:16", RT_MODE_EXEC(RT_MODE_EXEC_PACKET, 2)},
                                    {"stencil", RT_MODE_EXEC(RT_MODE_EXEC_STENCIL, 0)}};
        for (uint32_t refill : {RT_SCHED_REFILL_GROUP, RT_SCHED_REFILL_LANE})
            for (uint32_t rule : {RT_SCHED_RULE_LEAF_LAST, RT_SCHED_RULE_MAJORITY})
                for (uint32_t wcode = 0; wcode < 4; wcode++) {
                    names.push_back("simd:" + std::to_string(4u << wcode) +
                                    (rule == RT_SCHED_RULE_MAJORITY ? ":if-if" : "") +
                                    (refill == RT_SCHED_REFILL_LANE ? "+persistent" : ""));
                    e.push_back({names.back().c_str(), RT_MODE_EXEC(RT_MODE_EXEC_SIMD, wcode) |
                                                           RT_MODE_PUT(SIMD_RULE, rule) |
                                                           RT_MODE_PUT(SIMD_REFILL, refill)});
                }
        return e;
    }(), "mimd|packet:4|packet:8|packet:16|stencil|simd:W[:if-if][+persistent] (W = 4, 8, 16, 32)");
    return t;
}

std::string exec_canonical(const std::string &value)
{
    const std::string ww = ":while-while";
    const size_t at = value.find(ww);
    if (value.rfind("simd:", 0) != 0 || at == std::string::npos)
        return value;
    return value.substr(0, at) + value.substr(at + ww.size());
}

const CodeTable &rr_codes()
{
    static const CodeTable t("render.rr", {{"off", RT_RR_OFF}, {"half", RT_RR_HALF},
                                           {"avg", RT_RR_AVG}, {"max", RT_RR_MAX}});
    return t;
}

const CodeTable &rr_of_codes()
{
    static const CodeTable t("render.rr_of", {{"albedo", RT_RR_OF_ALBEDO},
                                              {"throughput", RT_RR_OF_THROUGHPUT}});
    return t;
}

const CodeTable &hemisphere_codes()
{
    static const CodeTable t("render.hemisphere", {{"cosine", RT_HEMI_COSINE},
                                                   {"uniform", RT_HEMI_UNIFORM}});
    return t;
}

const CodeTable &light_select_codes()
{
    static const CodeTable t("render.light_select", {{"uniform", RT_LSEL_UNIFORM},
                                                     {"power", RT_LSEL_POWER}});
    return t;
}

const CodeTable &sphere_sampling_codes()
{
    static const CodeTable t("render.sphere_sampling", {{"cap", RT_SPHERE_SAMPLE_CAP},
                                                        {"area", RT_SPHERE_SAMPLE_AREA}});
    return t;
}

const CodeTable &wavefront_codes()
{
    static const CodeTable t("render.wavefront", {{"compact", RT_WAVE_COMPACT},
                                                  {"stencil", RT_WAVE_STENCIL}});
    return t;
}

const CodeTable &engine_codes()
{
    static const CodeTable t("--engine", {{"rtl", RT_HIT_DUMP_ENGINE_RTL}, {"golden", RT_HIT_DUMP_ENGINE_GOLDEN}});
    return t;
}

const std::vector<const CodeTable *> &code_tables()
{
    static const std::vector<const CodeTable *> all = {
        &traversal_codes(), &bvh_codes(), &exec_codes(), &rr_codes(), &rr_of_codes(),
        &hemisphere_codes(), &light_select_codes(), &sphere_sampling_codes(), &wavefront_codes(),
        &engine_codes()};
    return all;
}

void add_code_enum(Params &p, const CodeTable &table, const std::string &def,
                   const std::string &unit, const std::string &description)
{
    p.add_enum(table.key(), def, table.names(), unit, description,
               table.summary() ? table.choices_text() : std::string());
}

std::string param_code(const Params &p, const CodeTable &table, uint32_t &code)
{
    return table.code_of(p.get_string(table.key()), code);
}

uint32_t param_code(const Params &p, const CodeTable &table)
{
    uint32_t code = 0;
    if (std::string e = param_code(p, table, code); !e.empty())
        throw std::logic_error(e);
    return code;
}

// tests/check_codes.sh reads this table (one entry a line, code order)
// against rt_pkg.sv's slot_cycle_e.
const SlotCycleClass kSlotCycleClasses[RT_REG_SLOTS_COUNT] = {
    {RT_CYC_BUSY, "busy", "stepping its state machine"},
    {RT_CYC_MEM, "memory", "waiting for a memory response"},
    {RT_CYC_GRANT, "grant", "waiting for the memory port or the triangle unit"},
    {RT_CYC_UNIT, "unit", "waiting for box or triangle unit results"},
    {RT_CYC_RESULT, "result", "holding a result for the result port"},
    {RT_CYC_HELD, "held", "held by the stencil"},
    {RT_CYC_IDLE, "idle", "holding no ray"},
};

// rt_pkg::trav_ctr_t's fields, least significant first; a field named *_bytes
// counts bytes.
namespace {
constexpr const char *counter_unit(std::string_view field)
{
    constexpr std::string_view suffix = "_bytes";
    return field.size() >= suffix.size() && field.substr(field.size() - suffix.size()) == suffix ? "bytes"
                                                                                                 : "count";
}
}  // namespace

const CounterStat kTravCounterStats[RT_REG_CTR_COUNT] = {
#define RT_COUNTER_STAT(field, lsb, bits, note) {#field, counter_unit(#field), "sum over rays: " note},
    RT_PKG_TRAV_CTR_T(RT_COUNTER_STAT)
#undef RT_COUNTER_STAT
};

}  // namespace rtsim
