// rt_codes.h - every name-to-code mapping of rtsim in one table each.
//
// An enum parameter ("accel.traversal") registers its choices from its
// table (add_code_enum) and the run turns the chosen name into the code the
// firmware and the accelerator take (param_code) through the same table, so
// the names the registry accepts and the names that have a code cannot
// drift; a name without a code is an error, never a default.
//
// The codes are the C side's (rt_trav.h's RT_TRAV_*, rt_regs.h's MODE
// fields, the firmware's RT_RR_* ...); tests/check_codes.sh checks those
// against rtl_model/rtl/rt_pkg.sv, and the slot-cycle and counter stat
// tables below against its slot_cycle_e and trav_ctr_t.
#ifndef RT_CODES_H
#define RT_CODES_H

#include <cstdint>
#include <string>
#include <vector>

#include "rt_params.h"
#include "rt_regs.h"

namespace rtsim {

struct NamedCode {
    const char *name;
    uint32_t code;
};

class CodeTable {
public:
    // summary: how choices_text() names the choices when their list is
    // long (a pattern), else nullptr
    CodeTable(const char *key, std::vector<NamedCode> entries, const char *summary = nullptr);

    const char *key() const { return key_; }
    const std::vector<NamedCode> &entries() const { return entries_; }
    const char *summary() const { return summary_; }
    // The names in table order (the parameter's choices).
    std::vector<std::string> names() const;
    // "a|b|c", as the registry lists choices (or the summary).
    std::string choices_text() const;
    // "a, b or c", for a flag's message.
    std::string choices_prose() const;
    bool has(const std::string &name) const;
    // "" and the code of `name`, or the one-line error
    // "rtsim: KEY=NAME: not one of a|b|c" (code unchanged).
    std::string code_of(const std::string &name, uint32_t &code) const;
    // The name of `code`; nullptr when no entry has it.
    const char *name_of(uint32_t code) const;

private:
    const char *key_;
    std::vector<NamedCode> entries_;
    const char *summary_;
};

// accel.traversal: rt_trav_scheme (RT_TRAV_*).
const CodeTable &traversal_codes();
// accel.bvh: the arity.
const CodeTable &bvh_codes();
// accel.exec: the MODE register's exec and packet width fields
// (RT_MODE_EXEC(exec, wcode)); read them with exec_mode_of / packet_width_of.
const CodeTable &exec_codes();
// render.*: the firmware's RT_RR_*, RT_RR_OF_*, RT_HEMI_*, RT_LSEL_*,
// RT_SPHERE_SAMPLE_*, RT_WAVE_*.
const CodeTable &rr_codes();
const CodeTable &rr_of_codes();
const CodeTable &hemisphere_codes();
const CodeTable &light_select_codes();
const CodeTable &sphere_sampling_codes();
const CodeTable &wavefront_codes();
// --engine: the hit dump header's engine (RT_HIT_DUMP_ENGINE_*).
const CodeTable &engine_codes();
// Every table above.
const std::vector<const CodeTable *> &code_tables();

// An exec code's execution scheme (RT_MODE_EXEC_*) and packet width (1
// outside packets).
inline uint32_t exec_mode_of(uint32_t exec_code) { return RT_MODE_GET(exec_code, EXEC); }
inline uint32_t packet_width_of(uint32_t exec_code)
{
    return exec_mode_of(exec_code) == RT_MODE_EXEC_PACKET ? 4u << RT_MODE_GET(exec_code, PACKET_WCODE) : 1u;
}
// The table's name for an --exec value: simd's default rule spelled out
// (simd:8:while-while is simd:8), else the value itself
std::string exec_canonical(const std::string &value);
// simd:W's W (the group's lanes; 0 outside simd)
inline uint32_t simd_width_of(uint32_t exec_code)
{
    return exec_mode_of(exec_code) == RT_MODE_EXEC_SIMD ? 4u << RT_MODE_GET(exec_code, PACKET_WCODE) : 0u;
}

// Registers enum parameter table.key() with the table's names as choices.
void add_code_enum(Params &p, const CodeTable &table, const std::string &def,
                   const std::string &unit, const std::string &description);
// The code of the parameter table.key()'s value: "" and `code`, or
// table.code_of()'s error.
std::string param_code(const Params &p, const CodeTable &table, uint32_t &code);
// The same for a value the registry has already accepted (its choices are
// the table's): throws std::logic_error naming the key and value if not.
uint32_t param_code(const Params &p, const CodeTable &table);

// The slot-cycle classes in code order (RT_CYC_*; stats slots.NAME).
struct SlotCycleClass {
    uint32_t code;
    const char *stat;   // slots.<stat>
    const char *what;   // "slot-cycles <what>"
};
extern const SlotCycleClass kSlotCycleClasses[RT_REG_SLOTS_COUNT];

// The per-ray counters in rt_trav_counters order (stats trav.NAME).
struct CounterStat {
    const char *name;   // rt_trav_counters' field
    const char *unit;
    const char *what;   // the stat's description: its comment in rt_pkg.sv
};
extern const CounterStat kTravCounterStats[RT_REG_CTR_COUNT];

}  // namespace rtsim

#endif
