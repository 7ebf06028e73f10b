// rtsim: load a scene, boot the firmware renderer on the control CPU of the
// SystemC platform, let it launch ray batches on the accelerator (Verilated
// RTL or the golden C model), and write the image, the effective
// configuration and the statistics into --out.
#include <systemc.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <unistd.h>

#include "rt_atomic_file.h"
#include "rt_cli.h"
#include "rt_codes.h"
#include "rt_compare.h"
#include "rt_dump.h"
#include "rt_sweep.h"
#include "rt_exec.h"
#include "rt_image.h"
#include "rt_params.h"
#include "rt_platform.h"
#include "rt_bvh_build.h"
#include "rt_regs.h"
#include "rt_hal.h"
#include "rt_render.h"
#include "rt_rtl_cache.h"
#include "rt_report.h"
#include "rt_scene_loader.h"
#include "rt_stats.h"
#include "rt_trav.h"

namespace {

// Ctrl-C (SIGINT) or SIGTERM: the first one lets the firmware finish its
// pass (the images and stats of the passes done are written, exit 128 + the
// signal: 130 or 143); a second one ends the process at once, and removes
// the temporary file of an output being written.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_second_signal(int sig)
{
    if (const char *tmp = rtsim::atomic_file_in_progress())
        ::unlink(tmp);
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}
extern "C" void on_stop_signal(int sig)
{
    g_stop_signal = sig;
    std::signal(SIGINT, on_second_signal);
    std::signal(SIGTERM, on_second_signal);
}

const uint32_t kSceneAddr = 0x100;
const uint32_t kDataAddr = 0x1000;

// The build parameters of the Verilated accelerator these parameters ask
// for: the slots, the lanes, the units, the packets in flight, the slot-cycle counters
// and, for a full stack deeper than the 8 entries every build holds, the
// on-chip stack depth.
rtsim::RtlBuildParams rtl_params_of(const rtsim::Params &params)
{
    rtsim::RtlBuildParams p;
    p.slots = (uint32_t)params.get_int("accel.slots");
    const uint32_t onchip = (uint32_t)params.get_int("accel.stack_onchip");
    if (rtsim::param_code(params, rtsim::traversal_codes()) == RT_TRAV_FULL_STACK && onchip > p.stack_depth)
        p.stack_depth = onchip;
    p.packet_slots = (uint32_t)params.get_int("accel.packet_slots");
    // The lanes are the packet engine's: outside packets they need no build
    // (rtsim refuses them there on the RTL: engine_conflict).
    if (rtsim::exec_mode_of(rtsim::param_code(params, rtsim::exec_codes())) == RT_MODE_EXEC_PACKET) {
        p.box_lanes = (uint32_t)params.get_int("accel.box_lanes");
        p.tri_lanes = (uint32_t)params.get_int("accel.tri_lanes");
    } else {
        // The units are the slot array's (exec_conflict refuses them under packets).
        p.box_units = (uint32_t)params.get_int("accel.box_units");
        p.tri_units = (uint32_t)params.get_int("accel.tri_units");
    }
    p.slot_stats = params.get_bool("accel.slot_stats");
    // The linked build's slot-cycle counters cost nothing but speed: a run
    // that did not ask for them uses it as it is.
    rtsim::RtlBuildParams linked = rtsim::builtin_rtl_params();
    if (!p.slot_stats && linked.slot_stats) {
        p.slot_stats = 1;
        if (p != linked)
            p.slot_stats = 0;
    }
    return p;
}

// The exit code of an RTL build or area that failed: 128 + the signal that
// stopped it, else 1.
int rtl_failure_exit()
{
    const int sig = rtsim::rtl_cache_stop_signal();
    return sig ? 128 + sig : 1;
}

uint64_t align64(uint64_t a) { return (a + 63u) & ~(uint64_t)63u; }

void fput(rtsim::DeviceBytes &m, uint32_t addr, const void *src, size_t n)
{
    std::memcpy(m.data() + addr, src, n);
}

// The camera as the firmware takes it: the eye (lens centre), the vector to
// the top-left image corner on the plane in focus, the steps per pixel on
// that plane, and the lens disk's half-axes (0 for a pinhole).
// The camera's basis in double (a far target or a tiny or huge up vector
// stays exact enough), then the firmware's binary32 vectors; "" or why they
// do not hold in binary32 (not finite, or a pixel step that rounds to 0).
std::string camera(const rtsim::SceneCamera &c, int w, int h, rt_fw_scene &sc)
{
    double f[3], r[3], u[3], up[3];
    for (int k = 0; k < 3; k++) {
        f[k] = (double)c.target[k] - (double)c.eye[k];
        up[k] = c.up[k];
    }
    double fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    const double ul = std::max({std::fabs(up[0]), std::fabs(up[1]), std::fabs(up[2])});
    for (int k = 0; k < 3; k++) {
        f[k] /= fl;
        up[k] /= ul;   // scale first: a huge or tiny up vector keeps its direction
    }
    r[0] = f[1] * up[2] - f[2] * up[1];
    r[1] = f[2] * up[0] - f[0] * up[2];
    r[2] = f[0] * up[1] - f[1] * up[0];
    double rl = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (double &x : r)
        x /= rl;
    u[0] = r[1] * f[2] - r[2] * f[1];
    u[1] = r[2] * f[0] - r[0] * f[2];
    u[2] = r[0] * f[1] - r[1] * f[0];
    const double th = std::tan(c.fov_y_deg * 3.14159265358979323846 / 360.0);
    const double tw = th * w / h;
    // A pinhole's plane is at distance 1; a lens's is the focus plane.
    const double d = c.aperture > 0.0f ? c.focus_distance : 1.0;
    bool ok = true, du0 = true, dv0 = true;
    for (int k = 0; k < 3; k++) {
        sc.eye[k] = c.eye[k];
        sc.corner[k] = (float)(d * (f[k] - tw * r[k] + th * u[k]));
        sc.du[k] = (float)(d * 2.0 * tw * r[k] / w);
        sc.dv[k] = (float)(-d * 2.0 * th * u[k] / h);
        sc.lens_u[k] = (float)(0.5 * c.aperture * r[k]);
        sc.lens_v[k] = (float)(0.5 * c.aperture * u[k]);
        for (float v : {sc.corner[k], sc.du[k], sc.dv[k], sc.lens_u[k], sc.lens_v[k]})
            ok = ok && std::isfinite(v);
        du0 = du0 && sc.du[k] == 0.0f;
        dv0 = dv0 && sc.dv[k] == 0.0f;
    }
    if (!ok || !(rl > 0) || !std::isfinite(fl))
        return "the camera's view does not hold in binary32 (eye, target and up give no finite view "
               "basis)";
    if (du0 || dv0)
        return "the camera's pixel step rounds to 0 in binary32 (focus_distance too small for the image)";
    return "";
}

rt_fw_material fw_material(const rtsim::SceneMaterial &sm)
{
    rt_fw_material fm;
    std::memset(&fm, 0, sizeof fm);
    using T = rtsim::SceneMaterial::Type;
    switch (sm.type) {
    case T::Lambert: fm.type = RT_MAT_LAMBERT; break;
    case T::Mirror: fm.type = RT_MAT_MIRROR; break;
    case T::Dielectric: fm.type = RT_MAT_DIELECTRIC; break;
    case T::GGX: fm.type = RT_MAT_GGX; break;
    case T::Phong: fm.type = RT_MAT_PHONG; break;
    case T::PhongNormalized: fm.type = RT_MAT_PHONG_NORMALIZED; break;
    }
    for (int k = 0; k < 3; k++) {
        fm.albedo[k] = sm.albedo[k];
        fm.emission[k] = sm.emission[k];
    }
    fm.ior = sm.ior;
    fm.roughness = sm.roughness;
    fm.exponent = sm.phong_exponent;
    return fm;
}

// A light's power as the firmware's rt_light_power() computes it, in double:
// pi x mean radiance x area for an emitter, 4 pi x mean intensity for a point.
double light_power(const rtsim::SceneLight &l)
{
    const double pi = 3.14159265358979323846;
    const float *c = l.type == rtsim::SceneLight::Type::Point ? l.intensity : l.emission;
    const double m = ((double)c[0] + c[1] + c[2]) / 3.0;
    switch (l.type) {
    case rtsim::SceneLight::Type::Point:
        return 4.0 * pi * m;
    case rtsim::SceneLight::Type::Sphere:
        return 4.0 * pi * (double)l.radius * l.radius * pi * m;
    default: {
        // quad: corner, u, v; triangle: v0, v1, v2
        const bool quad = l.type == rtsim::SceneLight::Type::Quad;
        double e1[3], e2[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = quad ? l.p[1][k] : (double)l.p[1][k] - l.p[0][k];
            e2[k] = quad ? l.p[2][k] : (double)l.p[2][k] - l.p[0][k];
        }
        const double x = e1[1] * e2[2] - e1[2] * e2[1], y = e1[2] * e2[0] - e1[0] * e2[2],
                     z = e1[0] * e2[1] - e1[1] * e2[0];
        return (quad ? 1.0 : 0.5) * std::sqrt(x * x + y * y + z * z) * pi * m;
    }
    }
}
// The largest light power (and sum of powers) the path tracer takes: binary32
// holds 3.4e38, and the estimator multiplies a light's share by pdfs and
// BSDF values; 1e30 leaves it eight orders of magnitude.
const double kMaxLightPower = 1e30;

rt_fw_light fw_light(const rtsim::SceneLight &l)
{
    rt_fw_light fl;
    std::memset(&fl, 0, sizeof fl);
    using T = rtsim::SceneLight::Type;
    for (int k = 0; k < 3; k++) {
        switch (l.type) {
        case T::Point:
            fl.type = RT_LIGHT_POINT;
            fl.p[k] = l.position[k];
            fl.radiance[k] = l.intensity[k];
            break;
        case T::Quad:
            fl.type = RT_LIGHT_QUAD;
            fl.p[k] = l.p[0][k];
            fl.e1[k] = l.p[1][k];
            fl.e2[k] = l.p[2][k];
            fl.radiance[k] = l.emission[k];
            break;
        case T::Triangle:
            fl.type = RT_LIGHT_TRIANGLE;
            fl.p[k] = l.p[0][k];
            fl.e1[k] = l.p[1][k] - l.p[0][k];
            fl.e2[k] = l.p[2][k] - l.p[0][k];
            fl.radiance[k] = l.emission[k];
            break;
        case T::Sphere:
            fl.type = RT_LIGHT_SPHERE;
            fl.p[k] = l.center[k];
            fl.radiance[k] = l.emission[k];
            break;
        }
    }
    fl.radius = l.type == T::Sphere ? l.radius : 0.0f;
    fl.first_tri = l.first_tri;
    fl.tri_count = l.tri_count;
    fl.power = rt_light_power(&fl);
    return fl;
}

double ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

// The units the launches' tests were spread over: the slot array's under
// mimd and the stencil (the engine's UNITS register), one box and one
// triangle unit, as wide as the lanes, under packet:W. BOX_BUSY and TRI_BUSY
// count tests accepted by all units (unit-cycles), so a unit's share of the
// cycles divides by these.
struct ExecUnits {
    uint32_t box = 1, tri = 1;
};

ExecUnits exec_units(rtsim::AccelEngine &accel, const rtsim::Params &params)
{
    ExecUnits u;
    if (params.get_string("accel.exec").rfind("packet:", 0) == 0)
        return u;
    const uint32_t reg = accel.units();
    u.box = std::max(1u, reg >> RT_UNITS_BOX_SHIFT & 0xffu);
    u.tri = std::max(1u, reg >> RT_UNITS_TRI_SHIFT & 0xffu);
    return u;
}

// The step scheduler's counters (the STENCIL registers' order, rt_exec.h's
// rt_sched_counters) summed over the pass kinds.
struct SchedSums {
    uint64_t passes = 0, enabled = 0, occupied = 0;
};
SchedSums sched_sums(const uint64_t *c)
{
    SchedSums s;
    for (int k = 0; k < RT_STEP_KINDS; k++) {
        s.passes += c[k];
        s.enabled += c[RT_STEP_KINDS + k];
        s.occupied += c[2 * RT_STEP_KINDS + k];
    }
    return s;
}
// Useful lane-issues per lane-issue of `passes` issues of W lanes.
double lockstep_eff(uint64_t enabled, uint64_t passes, uint32_t w)
{
    return ratio((double)enabled, (double)w * (double)passes);
}

// The frame's execution-scheme totals over both ray kinds and the stencil's
// pass kinds, for the stats and the terminal summary.
struct ExecTotals {
    uint64_t box_issues = 0, box_useful = 0, tri_issues = 0, tri_useful = 0;
    uint64_t node_fetches = 0, tri_fetches = 0, packets = 0, passes = 0, enabled = 0;
};
ExecTotals exec_totals(const rt_render_stats &rs)
{
    ExecTotals t;
    for (int k = 0; k < 2; k++) {
        t.box_issues += rs.k_box_issues[k];
        t.box_useful += rs.k_box_useful[k];
        t.tri_issues += rs.k_tri_issues[k];
        t.tri_useful += rs.k_tri_useful[k];
        t.node_fetches += rs.k_node_fetches[k];
        t.tri_fetches += rs.k_tri_fetches[k];
        t.packets += rs.k_packets[k];
    }
    const SchedSums ss = sched_sums(rs.stencil);
    t.passes = ss.passes;
    t.enabled = ss.enabled;
    return t;
}

// Bytes moved to and from DRAM: the cache model's count, or (golden engine,
// no cache) every request's bytes.
uint64_t dram_bytes(const rt_render_stats &rs, const rtsim::MemStats *ms)
{
    return ms ? ms->dram_bytes : rs.mem_read_bytes + rs.mem_write_bytes;
}

// The full stack's bytes spilled to and filled from device memory.
uint64_t stack_bytes(const rt_render_stats &rs)
{
    return rs.ctr[RT_TRAV_CTR_INDEX(spill_bytes)] + rs.ctr[RT_TRAV_CTR_INDEX(fill_bytes)];
}

// The execution scheme's counters: lane use, node sharing, the stencil's
// passes, and the throughput bound beside the cycles (docs/execution-schemes.md).
// The share of a packet's W rays that take part in its node fetches: the
// rays' interior node visits over W x the node fetches (1 under mimd and the
// stencil, where each fetch serves one ray).
double node_occupancy(uint64_t visits, uint64_t fetches, uint32_t w)
{
    return ratio((double)visits, (double)(w ? w : 1) * (double)fetches);
}

// SIMD lockstep (simd:W): the lanes of the groups' passes by what they did
// (docs/execution-schemes.md). Every lane of a pass is useful (its step's
// kind), idle on divergence (a ray at another kind), or empty: waiting for
// its group or a ray on its way while the launch had rays left, or with no
// work left; they sum to W x the passes.
void add_lockstep_stats(rtsim::Stats &st, const rt_render_stats &rs, uint32_t w, uint32_t slots)
{
    const uint64_t *c = rs.stencil;
    const SchedSums all = sched_sums(c);
    const uint64_t passes = all.passes, enabled = all.enabled, occupied = all.occupied;
    st.add("lockstep.group_lanes", w, "lanes per lockstep group (simd:W)", "lanes");
    st.add("lockstep.groups", slots / w, "lockstep groups of the slot array", "groups");
    st.add("lockstep.issues", passes, "issues of the groups: one step kind for the lanes at it", "count");
    st.add("lockstep.lane_issues", (uint64_t)w * passes, "lane-issues: W per issue", "count");
    for (int k = 0; k < RT_STEP_KINDS; k++)
        st.add(std::string("lockstep.useful_") + rt_step_kind_name((rt_step_kind)k), c[RT_STEP_KINDS + k],
               std::string("lane-issues doing a ") + rt_step_kind_name((rt_step_kind)k) + " step", "count");
    st.add("lockstep.idle_divergence", occupied - enabled,
           "lane-issues of lanes whose ray waited for another step kind", "count");
    st.add("lockstep.idle_wait", c[3 * RT_STEP_KINDS],
           "lane-issues of lanes without a ray while the launch had rays left (waiting for the group, "
           "or for a ray on its way)", "count");
    st.add("lockstep.idle_no_work", c[3 * RT_STEP_KINDS + 1],
           "lane-issues of lanes without a ray after the launch's last ray was taken", "count");
    st.add("lockstep.efficiency", lockstep_eff(enabled, passes, w), "useful lane-issues per lane-issue", "fraction");
    for (int k = 0; k < RT_STEP_KINDS; k++) {
        const std::string p = std::string("lockstep.") + rt_step_kind_name((rt_step_kind)k) + ".";
        st.add(p + "issues", c[k], "issues of this step kind", "count");
        st.add(p + "efficiency", lockstep_eff(c[RT_STEP_KINDS + k], c[k], w),
               "useful lane-issues per lane-issue of this step kind", "fraction");
    }
    static const char *const kind[2] = {"extend", "shadow"};
    for (int r = 0; r < 2; r++) {
        const SchedSums ks = sched_sums(rs.k_stencil[r]);
        st.add(std::string("lockstep.") + kind[r] + ".efficiency", lockstep_eff(ks.enabled, ks.passes, w),
               std::string("useful lane-issues per lane-issue of the ") + kind[r] + " launches", "fraction");
    }
    for (uint32_t b = 0; b < RT_RENDER_BOUNCES && b < rs.deepest; b++)
        st.add("pt.bounce." + std::to_string(b) + ".lockstep_efficiency",
               lockstep_eff(rs.b_sched_enabled[b], rs.b_sched_passes[b], w),
               "useful lane-issues per lane-issue in the extend launches", "fraction");
}

void add_exec_stats(rtsim::Stats &st, const rt_render_stats &rs, const rtsim::PlatformConfig &pc,
                    const ExecUnits &units, uint64_t cycles, const rtsim::MemStats *ms, uint32_t exec_code)
{
    const uint32_t packet_w = rtsim::packet_width_of(exec_code);
    const double bl = pc.box_lanes, tl = pc.tri_lanes;
    const ExecTotals t = exec_totals(rs);
    const uint64_t bi = t.box_issues, bu = t.box_useful, ti = t.tri_issues, tu = t.tri_useful;
    const uint64_t nf = t.node_fetches, tf = t.tri_fetches, pk = t.packets;
    st.add("util.simd_efficiency", ratio((double)(bu + tu), bl * bi + tl * ti),
           "useful lane slots per issued lane slot, box and triangle units", "fraction");
    st.add("util.box_simd_efficiency", ratio((double)bu, bl * bi),
           "ray-box tests per issued box lane slot", "fraction");
    st.add("util.tri_simd_efficiency", ratio((double)tu, tl * ti),
           "ray-triangle tests per issued triangle lane slot", "fraction");
    st.add("exec.box_lanes", pc.box_lanes, "rays a box unit issue carries", "lanes");
    st.add("exec.tri_lanes", pc.tri_lanes, "rays a triangle unit issue carries", "lanes");
    st.add("exec.box_units", units.box,
           "box units the tests were spread over (the UNITS register; 1 under packet:W)", "units");
    st.add("exec.tri_units", units.tri,
           "triangle units the tests were spread over (the UNITS register; 1 under packet:W)", "units");
    if (rs.lanes)
        st.add("exec.hw_slots", rs.lanes >> RT_LANES_SLOTS_SHIFT & 0xffu,
               "ray slots of the accelerator as its LANES register reports them", "slots");
    st.add("exec.packets", pk, "packets traversed (0 unless --exec packet:W)", "count");
    st.add("exec.node_fetches", nf, "interior node fetches (a packet's serves its rays)", "count");
    st.add("exec.node_fetches_per_ray", ratio((double)nf, (double)rs.rays),
           "interior node fetches per ray", "nodes/ray");
    st.add("exec.node_fetches_per_packet", ratio((double)nf, (double)pk),
           "interior node fetches per packet", "nodes/packet");
    const uint64_t visits = rs.ctr[RT_TRAV_CTR_INDEX(nodes)];
    st.add("exec.node_occupancy", node_occupancy(visits, nf, packet_w),
           "rays of a packet taking part in its node fetches, over its width (trav.nodes over W x "
           "exec.node_fetches; 1 outside packets)", "fraction");
    st.add("exec.tri_fetches", tf, "triangle records fetched", "count");
    st.add("exec.box_issues", bi, "box unit issues", "count");
    st.add("exec.box_useful", bu, "ray-box tests carried by them (useful lane slots)", "count");
    st.add("exec.tri_issues", ti, "triangle unit issues", "count");
    st.add("exec.tri_useful", tu, "ray-triangle tests carried by them", "count");
    static const char *const kind[2] = {"extend", "shadow"};
    // The extend launches' cycles and unit busy cycles are the bounces' sums,
    // the shadow launches' the rest.
    uint64_t k_cycles[2] = {0, 0}, k_box_busy[2] = {0, 0}, k_tri_busy[2] = {0, 0};
    for (uint32_t b = 0; b < RT_RENDER_BOUNCES; b++) {
        k_cycles[0] += rs.b_cycles[b];
        k_box_busy[0] += rs.b_box_busy[b];
        k_tri_busy[0] += rs.b_tri_busy[b];
    }
    k_cycles[1] = rs.cycles - k_cycles[0];
    k_box_busy[1] = rs.box_busy - k_box_busy[0];
    k_tri_busy[1] = rs.tri_busy - k_tri_busy[0];
    for (int k = 0; k < 2; k++) {
        const std::string p = std::string("exec.") + kind[k] + ".";
        const std::string of = std::string(" of the ") + kind[k] + " launches";
        st.add(p + "cycles", k_cycles[k], "cycles" + of, "cycles");
        st.add(p + "util_box", ratio((double)k_box_busy[k], (double)k_cycles[k] * units.box),
               "box unit issue slots used, per unit" + of, "fraction");
        st.add(p + "util_tri", ratio((double)k_tri_busy[k], (double)k_cycles[k] * units.tri),
               "triangle unit issue slots used, per unit" + of, "fraction");
        st.add(p + "simd_efficiency",
               ratio((double)(rs.k_box_useful[k] + rs.k_tri_useful[k]),
                     bl * rs.k_box_issues[k] + tl * rs.k_tri_issues[k]),
               "useful lane slots per issued lane slot" + of, "fraction");
        st.add(p + "box_simd_efficiency", ratio((double)rs.k_box_useful[k], bl * rs.k_box_issues[k]),
               "ray-box tests per issued box lane slot" + of, "fraction");
        st.add(p + "tri_simd_efficiency", ratio((double)rs.k_tri_useful[k], tl * rs.k_tri_issues[k]),
               "ray-triangle tests per issued triangle lane slot" + of, "fraction");
        st.add(p + "node_fetches_per_ray", ratio((double)rs.k_node_fetches[k], (double)rs.k_rays[k]),
               "interior node fetches per ray" + of, "nodes/ray");
        uint64_t extend_visits = 0;
        for (uint32_t b = 0; b < RT_RENDER_BOUNCES; b++)
            extend_visits += rs.b_nodes[b];
        st.add(p + "node_occupancy",
               node_occupancy(k == 0 ? extend_visits : visits - extend_visits, rs.k_node_fetches[k], packet_w),
               "rays of a packet taking part in its node fetches, over its width," + of, "fraction");
        st.add(p + "mem_bytes_per_ray", ratio((double)rs.k_mem_bytes[k], (double)rs.k_rays[k]),
               "accelerator memory bytes (rays, nodes, triangles, stack, hits) per ray" + of,
               "bytes/ray");
    }
    for (uint32_t b = 0; b < RT_RENDER_BOUNCES && b < rs.deepest; b++) {
        const std::string p = "pt.bounce." + std::to_string(b) + ".";
        st.add(p + "simd_efficiency",
               ratio((double)(rs.b_box_useful[b] + rs.b_tri_useful[b]),
                     bl * rs.b_box_issues[b] + tl * rs.b_tri_issues[b]),
               "useful lane slots per issued lane slot in the extend launches", "fraction");
        st.add(p + "node_fetches_per_ray", ratio((double)rs.b_node_fetches[b], (double)rs.b_rays[b]),
               "interior node fetches per ray in the extend launches", "nodes/ray");
        st.add(p + "node_occupancy", node_occupancy(rs.b_nodes[b], rs.b_node_fetches[b], packet_w),
               "rays of a packet taking part in its node fetches, over its width, in the extend launches",
               "fraction");
        st.add(p + "mem_bytes_per_ray", ratio((double)rs.b_mem_bytes[b], (double)rs.b_rays[b]),
               "accelerator memory bytes per ray in the extend launches", "bytes/ray");
    }
    const uint64_t passes = t.passes, enabled = t.enabled;
    if (rtsim::exec_mode_of(exec_code) == RT_MODE_EXEC_SIMD)
        add_lockstep_stats(st, rs, rtsim::simd_width_of(exec_code), pc.slots);
    else if (passes > 0) {
        st.add("stencil.passes", passes, "passes of the slot array, all kinds", "count");
        st.add("stencil.enabled_fraction", ratio((double)enabled, (double)passes * pc.slots),
               "slots enabled per slot and pass", "fraction");
        for (int k = 0; k < RT_STEP_KINDS; k++) {
            const std::string p = std::string("stencil.") + rt_step_kind_name((rt_step_kind)k) + ".";
            const double slot_passes = (double)rs.stencil[k] * pc.slots;
            st.add(p + "passes", rs.stencil[k], "passes of this kind", "count");
            st.add(p + "steps", rs.stencil[RT_STEP_KINDS + k],
                   "steps of this kind run (slots enabled in its passes)", "count");
            st.add(p + "enabled_fraction", ratio((double)rs.stencil[RT_STEP_KINDS + k], slot_passes),
                   "slots enabled (tag matches) per slot in passes of this kind", "fraction");
            st.add(p + "occupied_fraction", ratio((double)rs.stencil[2 * RT_STEP_KINDS + k], slot_passes),
                   "slots holding a ray per slot in passes of this kind", "fraction");
        }
    }
    // Slot-cycles by what the slots did (an RTL built with SlotStats)
    uint64_t slot_cycles = 0;
    for (uint32_t k = 0; k < RT_REG_SLOTS_COUNT; k++)
        slot_cycles += rs.slots[k];
    if (rs.slot_stats) {
        st.add("slots.cycles", slot_cycles, "slot-cycles of the launches (slots x cycles)", "cycles");
        for (const rtsim::SlotCycleClass &c : rtsim::kSlotCycleClasses) {
            st.add(std::string("slots.") + c.stat, rs.slots[c.code], std::string("slot-cycles ") + c.what,
                   "cycles");
            st.add(std::string("slots.") + c.stat + "_fraction",
                   ratio((double)rs.slots[c.code], (double)slot_cycles),
                   std::string("share of slot-cycles ") + c.what, "fraction");
        }
    }
    // Throughput bound: each unit takes one issue per cycle, DRAM moves
    // dram.bytes_per_cycle per bank and cycle.
    const double dram = (double)dram_bytes(rs, ms);
    const uint64_t dram_c = (uint64_t)std::ceil(dram / ((double)pc.mem.dram.bytes_per_cycle * pc.mem.dram.banks));
    const uint64_t box_c = (bi + units.box - 1) / units.box, tri_c = (ti + units.tri - 1) / units.tri;
    const uint64_t bound = std::max(std::max(box_c, tri_c), dram_c);
    st.add("bound.box_cycles", box_c, "box unit issues at one per cycle and unit", "cycles");
    st.add("bound.tri_cycles", tri_c, "triangle unit issues at one per cycle and unit", "cycles");
    st.add("bound.dram_cycles", dram_c, "DRAM bytes at the banks' peak bandwidth", "cycles");
    st.add("bound.cycles", bound, "the largest of the three: no schedule is faster", "cycles");
    st.add("bound.achieved_over_bound", ratio((double)cycles, (double)bound),
           "simulated cycles per bound cycle (0 for the untimed golden engine)", "ratio");
}

// The memory port by request kind (rtsim::MemKind: what the platform names
// from each request's tag, write flag and size) and the latency histogram;
// each field sums over the kinds to its total (tests/sim/check_timing_goldens.sh).
void add_mem_kind_stats(rtsim::Stats &st, const rtsim::MemStats &ms)
{
    static const char *const what[rtsim::kMemKinds] = {
        "BVH node reads", "triangle record reads", "stack entries spilled", "stack entries filled",
        "ray record reads (launch engine)", "hit record writes (launch engine)", "other requests"};
    for (unsigned k = 0; k < rtsim::kMemKinds; k++) {
        const rtsim::MemKindStats &m = ms.kind[k];
        const std::string p = std::string("mem.") + rtsim::mem_kind_name((rtsim::MemKind)k) + ".";
        st.add(p + "requests", m.requests, what[k], "count");
        st.add(p + "bytes", m.bytes, std::string("bytes of the ") + what[k], "bytes");
        st.add(p + "line_accesses", m.line_accesses, std::string("cache line pieces of the ") + what[k],
               "count");
        st.add(p + "misses", m.misses, std::string("cache line misses of the ") + what[k], "count");
        st.add(p + "latency_cycles", m.latency_cycles,
               std::string("request to response, summed over the ") + what[k], "cycles");
        st.add(p + "mean_latency", ratio((double)m.latency_cycles, (double)m.requests),
               std::string("request to response, mean over the ") + what[k], "cycles");
    }
    st.add("mem.latency.samples", ms.accesses, "requests timed (all kinds)", "count");
    st.add("mem.latency.total_cycles", ms.latency_cycles, "request to response, summed", "cycles");
    st.add("mem.latency.mean", ratio((double)ms.latency_cycles, (double)ms.accesses),
           "request to response, mean", "cycles");
    st.add("mem.latency.max", ms.latency_max, "request to response, longest", "cycles");
    for (unsigned b = 0; b < rtsim::kMemLatencyBins; b++) {
        const uint64_t lo = b == 0 ? 1 : uint64_t(1) << b, hi = (uint64_t(2) << b) - 1;
        const bool last = b + 1 == rtsim::kMemLatencyBins;
        const std::string range = std::to_string(lo) + (last ? "_up" : "_" + std::to_string(hi));
        st.add("mem.latency.hist." + range, ms.latency_hist[b],
               "requests answered after " + std::to_string(lo) +
                   (last ? " cycles or more" : lo == hi ? " cycle" : " to " + std::to_string(hi) + " cycles"),
               "count");
    }
}

// The timeline's samples as intervals: the report's fractions (into
// `report`) and timeline.csv's counts (returned).
std::string timeline_intervals(const std::vector<rtsim::TimelineSample> &tl, const ExecUnits &units,
                               std::vector<rtsim::ReportSample> &report)
{
    std::string csv = "cycle,cycles,dram_bytes,cache_line_accesses,cache_hits,box_busy_cycles,"
                      "tri_busy_cycles\n";
    rtsim::TimelineSample prev;
    for (const rtsim::TimelineSample &t : tl) {
        const uint64_t dc = t.cycle - prev.cycle, dram = t.dram_bytes - prev.dram_bytes;
        const uint64_t la = t.line_accesses - prev.line_accesses, hits = t.cache_hits - prev.cache_hits;
        const uint64_t box = t.box_busy - prev.box_busy, tri = t.tri_busy - prev.tri_busy;
        report.push_back({(double)t.cycle, ratio((double)dram, (double)dc), la ? (double)hits / (double)la : -1.0,
                          ratio((double)box, (double)dc * units.box), ratio((double)tri, (double)dc * units.tri)});
        char line[192];
        std::snprintf(line, sizeof line, "%llu,%llu,%llu,%llu,%llu,%llu,%llu\n", (unsigned long long)t.cycle,
                      (unsigned long long)dc, (unsigned long long)dram, (unsigned long long)la,
                      (unsigned long long)hits, (unsigned long long)box, (unsigned long long)tri);
        csv += line;
        prev = t;
    }
    return csv;
}

// The terminal summary at the end of a run: the figures a user looks at
// first, aligned, one per line (stats.txt has them all).
uint64_t cpu_cycles(const std::vector<rtsim::CpuKernelStats> &ks)
{
    uint64_t cycles = 0;
    for (const rtsim::CpuKernelStats &k : ks)
        cycles += k.cycles;
    return cycles;
}

// The control CPU's kernels (rt_hal_cpu_kernel; docs/timing.md, "The
// control CPU"): per kernel its calls, items, modelled instructions and
// cycles, and the totals.
void add_cpu_stats(rtsim::Stats &st, const std::vector<rtsim::CpuKernelStats> &ks,
                   const rtsim::PlatformConfig &pc)
{
    static const char *const name[RT_CPU_KERNELS] = {
#define RT_CPU_KERNEL_NAME(e, n, items, inner) #n,
        RT_CPU_KERNEL_LIST(RT_CPU_KERNEL_NAME)
#undef RT_CPU_KERNEL_NAME
    };
    static const char *const items[RT_CPU_KERNELS] = {
#define RT_CPU_KERNEL_ITEMS(e, n, what, inner) what,
        RT_CPU_KERNEL_LIST(RT_CPU_KERNEL_ITEMS)
#undef RT_CPU_KERNEL_ITEMS
    };
    static const char *const inner[RT_CPU_KERNELS] = {
#define RT_CPU_KERNEL_INNER(e, n, items, what) what,
        RT_CPU_KERNEL_LIST(RT_CPU_KERNEL_INNER)
#undef RT_CPU_KERNEL_INNER
    };
    uint64_t instructions = 0;
    for (uint32_t k = 0; k < RT_CPU_KERNELS; k++) {
        const std::string key = std::string("cpu.") + name[k] + ".";
        st.add(key + "calls", ks[k].calls, std::string("calls of the firmware's ") + name[k] + " kernel",
               "count");
        st.add(key + "items", ks[k].items, std::string("items of its calls: ") + items[k], "count");
        if (*inner[k])
            st.add(key + "inner", ks[k].inner, std::string("inner items of its calls: ") + inner[k],
                   "count");
        st.add(key + "instructions", ks[k].instructions,
               "rv32imf instructions modelled (sim/platform/rt_cpu_costs.h)", "instructions");
        st.add(key + "cycles", ks[k].cycles, "control CPU cycles: its instructions times cpu.cpi",
               "cycles");
        instructions += ks[k].instructions;
    }
    const uint64_t cycles = cpu_cycles(ks);
    st.add("cpu.instructions", instructions, "rv32imf instructions modelled, all kernels",
           "instructions");
    st.add("cpu.cycles", cycles, "control CPU cycles, all kernels", "cycles");
    st.add("cpu.seconds", (double)cycles / (pc.cpu_clock_mhz * 1e6),
           "control CPU time: its cycles at cpu.clock_mhz", "s");
}

void print_summary(const rt_render_stats &rs, const rtsim::PlatformConfig &pc, const ExecUnits &units,
                   uint64_t cycles, double frame_s, double cpu_s, double host_s, const rtsim::MemStats *ms,
                   const rtsim::CliOptions &opt, uint64_t checked, uint32_t exec_code)
{
    const uint32_t packet_w = rtsim::packet_width_of(exec_code), simd_w = rtsim::simd_width_of(exec_code);
    const std::string &out = opt.out_dir;
    const double rays = (double)rs.rays;
    auto row = [](const char *name, const std::string &v) { std::printf("  %-24s %s\n", name, v.c_str()); };
    auto fmt = [](const char *f, auto... a) {
        char b[160];
        std::snprintf(b, sizeof b, f, a...);
        return std::string(b);
    };
    std::printf("rtsim: done\n");
    if (cycles)
        row("simulated cycles", fmt("%llu (%.3f ms at %.0f MHz)", (unsigned long long)cycles,
                                    cycles / pc.clock_mhz / 1e3, pc.clock_mhz));
    else
        row("simulated cycles", "none: the golden engine is untimed");
    row("frame time", fmt("%.3f ms simulated, %.3f ms of it on the control CPU", frame_s * 1e3,
                          cpu_s * 1e3));
    row("rays", fmt("%.0f (extend %llu, shadow %llu)", rays, (unsigned long long)rs.extend_rays,
                    (unsigned long long)rs.shadow_rays));
    if (cycles)
        row("simulated rays/s", fmt("%.2f M", rays / (cycles / (pc.clock_mhz * 1e6)) / 1e6));
    const ExecTotals t = exec_totals(rs);
    row("nodes per ray", fmt("%.2f visited, %.2f fetched",
                             ratio((double)rs.ctr[RT_TRAV_CTR_INDEX(nodes)], rays),
                             ratio((double)t.node_fetches, rays)));
    row("triangle tests per ray", fmt("%.2f", ratio((double)rs.ctr[RT_TRAV_CTR_INDEX(tri_tests)], rays)));
    if (cycles)
        row("unit busy", fmt("box %.1f %%, triangle %.1f %%", 100.0 * rs.box_busy / ((double)cycles * units.box),
                             100.0 * rs.tri_busy / ((double)cycles * units.tri)));
    row("simd efficiency", fmt("%.3f", ratio((double)(t.box_useful + t.tri_useful),
                                             (double)pc.box_lanes * t.box_issues +
                                                 (double)pc.tri_lanes * t.tri_issues)));
    if (packet_w > 1)
        row("rays per node fetch", fmt("%.2f of a packet's %u (node occupancy %.3f)",
                                       ratio((double)rs.ctr[RT_TRAV_CTR_INDEX(nodes)], (double)t.node_fetches),
                                       packet_w,
                                       node_occupancy(rs.ctr[RT_TRAV_CTR_INDEX(nodes)], t.node_fetches, packet_w)));
    const double dram = (double)dram_bytes(rs, ms);
    row("DRAM bytes per ray", fmt("%.1f (stack %.1f)%s", ratio(dram, rays),
                                  ratio((double)stack_bytes(rs), rays),
                                  ms ? "" : ", no cache model"));
    if (ms)
        row("cache hit rate", fmt("%.1f %%", 100.0 * ms->hit_rate()));
    if (simd_w && t.passes) {
        const SchedSums ext = sched_sums(rs.k_stencil[0]), shadow = sched_sums(rs.k_stencil[1]);
        row("lockstep efficiency", fmt("%.3f of %u lanes (camera %.3f, later bounces %.3f, shadow %.3f)",
                                       lockstep_eff(t.enabled, t.passes, simd_w), simd_w,
                                       lockstep_eff(rs.b_sched_enabled[0], rs.b_sched_passes[0], simd_w),
                                       lockstep_eff(ext.enabled - rs.b_sched_enabled[0],
                                                    ext.passes - rs.b_sched_passes[0], simd_w),
                                       lockstep_eff(shadow.enabled, shadow.passes, simd_w)));
    } else if (t.passes) {
        row("stencil", fmt("%llu passes, %.1f %% of the slots enabled", (unsigned long long)t.passes,
                           100.0 * ratio((double)t.enabled, (double)t.passes * pc.slots)));
    }
    row("host time", fmt("%.2f s", host_s));
    if (cycles)
        row("cycles per host second", fmt("%.0f", host_s > 0 ? cycles / host_s : 0.0));
    row("rays per host second", fmt("%.0f", host_s > 0 ? rays / host_s : 0.0));
    if (opt.check)
        row("check", fmt("passed: %llu hit records equal the C model's", (unsigned long long)checked));
    row("wrote", out + "/ (report.html, image.exr, image.png, heatmaps.exr, heat_*.png, stats.txt, "
                 "stats.json, config.json" + (cycles && pc.sample_cycles ? ", timeline.csv)" : ")"));
    for (const auto &[what, path] : {std::make_pair("hit dump", &opt.dump_hits),
                                     std::make_pair("geometry", &opt.dump_geometry),
                                     std::make_pair("waveform", &opt.trace)})
        if (!path->empty())
            row("wrote", *path + " (" + what + ")");
}

const char kRtlBuildUsage[] =
    "usage: rtsim rtl-build [--dry-run | --area] [rtsim options: --set K=V, --config F, --preset P, "
    "--traversal, --exec, ...]\n"
    "  Builds the Verilated accelerator these options ask for into the RTL cache, if it is not\n"
    "  there yet, and prints its directory; --dry-run only says whether it is there (exit 0 if\n"
    "  it is, 1 if it must be built or cannot be named, 2 for a bad command line). --area builds\n"
    "  nothing: it prints the yosys area (generic cells, flip-flops) of the engine the options run\n"
    "  on (rt_trav_core for mimd and the stencil, rt_packet_core for packet:W), synthesised once\n"
    "  into the cache (exit 1 when yosys fails). The cache is $RTSIM_CACHE_DIR, else\n"
    "  $XDG_CACHE_HOME/rtsim, else ~/.cache/rtsim (docs/platform.md).\n";

// rtsim rtl-build: a Verilated build made ahead of the runs that need it
// (before a sweep on a cluster, whose tasks would otherwise all wait for
// the first to build it).
int rtl_build_main(int argc, char **argv)
{
    bool dry = false, area = false;
    std::vector<char *> args = {argv[0]};
    for (int i = 1; i < argc; i++) {
        if (std::strcmp(argv[i], "--dry-run") == 0)
            dry = true;
        else if (std::strcmp(argv[i], "--area") == 0)
            area = true;
        else if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
            std::fputs(kRtlBuildUsage, stdout);
            return 0;
        } else
            args.push_back(argv[i]);
    }
    rtsim::Params params;
    rtsim::register_default_params(params);
    rtsim::CliOptions opt;
    std::string err;
    if (rtsim::parse_cli((int)args.size(), args.data(), opt, params, err) != 0) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    if (std::string xe = rtsim::engine_conflict(params, opt.engine);
        !xe.empty()) {
        std::fprintf(stderr, "%s\n", xe.c_str());
        return 2;
    }
    if (dry && area) {
        std::fprintf(stderr, "rtsim rtl-build: --dry-run and --area: give one (--area builds nothing)\n");
        return 2;
    }
    if (area) {
        // The area of the configuration, whichever engine runs it.
        rtsim::RtlCacheOptions co;
        co.quiet = opt.quiet;
        rtsim::RtlArea a;
        std::string entry;
        const bool packet = params.get_string("accel.exec").rfind("packet:", 0) == 0;
        if (!rtsim::rtl_area(rtl_params_of(params), packet, co, a, entry, err)) {
            std::fprintf(stderr, "%s\n", err.c_str());
            return rtl_failure_exit();
        }
        std::printf("%s %s: %llu cells, %llu flip-flops (%s %s)\n", a.engine.c_str(), a.params.c_str(),
                    (unsigned long long)a.cells, (unsigned long long)a.flops,
                    a.reused ? "cached in" : "computed by yosys into", entry.c_str());
        return 0;
    }
    if (opt.engine != "rtl") {
        std::printf("--engine %s: no RTL build needed\n", opt.engine.c_str());
        return 0;
    }
    const rtsim::RtlBuildParams p = rtl_params_of(params);
    rtsim::RtlCacheOptions co;
    co.quiet = opt.quiet;
    std::string entry, state;
    if (dry) {
        if (!rtsim::rtl_entry_state(p, co, entry, state, err)) {
            std::fprintf(stderr, "%s\n", err.c_str());
            return 1;
        }
        if (entry.empty())
            std::printf("%s: linked into rtsim, no build needed\n", p.verilator_names().c_str());
        else
            std::printf("%s: %s\n", entry.c_str(), state.empty() ? "built" : state.c_str());
        return state.empty() ? 0 : 1;
    }
    if (!rtsim::rtl_model_factory(p, co, entry, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return rtl_failure_exit();
    }
    if (entry.empty())
        std::printf("%s: linked into rtsim, no build needed\n", p.verilator_names().c_str());
    else
        std::printf("%s: built\n", entry.c_str());
    return 0;
}

}  // namespace

// rtsim's own main: SystemC prints its banner as it starts unless
// SYSTEMC_DISABLE_COPYRIGHT_MESSAGE is set, so set it (the user's value, if
// any, stays), then run SystemC, which calls sc_main.
int main(int argc, char **argv)
{
    if (argc > 1 && (std::strcmp(argv[1], "compare") == 0 || std::strcmp(argv[1], "sweep") == 0)) {
        // run rtsim itself once per combination or point (rt_compare.h, rt_sweep.h)
        char self[4096];
        ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
        const std::string me = n > 0 ? std::string(self, (size_t)n) : argv[0];
        return std::strcmp(argv[1], "compare") == 0 ? rtsim::compare_main(argc - 1, argv + 1, me)
                                                    : rtsim::sweep_main(argc - 1, argv + 1, me);
    }
    if (argc > 1 && std::strcmp(argv[1], "rtl-build") == 0)
        return rtl_build_main(argc - 1, argv + 1);
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0);
    return sc_core::sc_elab_and_sim(argc, argv);
}

int sc_main(int argc, char **argv)
{
    // rtsim's own output only: no note that sc_stop() ran.
    sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO,
                                            sc_core::SC_DO_NOTHING);
    rtsim::Params params;
    rtsim::register_default_params(params);
    rtsim::CliOptions opt;
    std::string err;
    if (rtsim::parse_cli(argc, argv, opt, params, err) != 0) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    if (opt.help) {
        std::fputs(rtsim::cli_help(params).c_str(), stdout);
        return 0;
    }
    if (opt.version) {
        std::printf("%s\n", rtsim::rtsim_version());
        return 0;
    }
    if (opt.scene.empty()) {
        std::fprintf(stderr, "rtsim: --scene FILE is required (see --help)\n");
        return 2;
    }
    if (std::string xe = rtsim::engine_conflict(params, opt.engine);
        !xe.empty()) {
        std::fprintf(stderr, "%s\n", xe.c_str());
        return 2;
    }
    if (opt.engine == "golden" && params.get_int("sim.max_cycles") != 0) {
        std::fprintf(stderr, "rtsim: --max-cycles %lld: the golden engine is untimed, there are no "
                     "cycles to limit (needs --engine rtl)\n", (long long)params.get_int("sim.max_cycles"));
        return 2;
    }
    if (!opt.trace.empty() && opt.engine != "rtl") {
        std::fprintf(stderr, "rtsim: --trace: a waveform of the RTL, needs --engine rtl\n");
        return 2;
    }
    if (opt.check && opt.engine != "rtl") {
        std::fprintf(stderr, "rtsim: --check: compares the RTL with the C model, needs --engine rtl\n");
        return 2;
    }
    if (opt.engine == "golden") {
        const std::vector<std::string> ignored = rtsim::timing_params_set(params);
        std::string list;
        for (size_t k = 0; k < ignored.size() && k < 4; k++)
            list += (k ? ", " : "") + ignored[k];
        if (ignored.size() > 4)
            list += " and " + std::to_string(ignored.size() - 4) + " more";
        if (!ignored.empty())
            std::fprintf(stderr, "rtsim: warning: the golden engine is untimed and ignores %s (--engine rtl "
                         "uses %s)\n", list.c_str(), ignored.size() > 1 ? "them" : "it");
    }

    if (params.get_string("render.rr") == "off" && params.get_int("render.max_depth") == 0) {
        std::fprintf(stderr, "rtsim: --set render.rr=off needs render.max_depth > 0: without "
                     "Russian roulette nothing ends a path in a closed scene\n");
        return 2;
    }

    rtsim::LoadedScene scene;
    err = rtsim::load_scene(opt.scene, scene);
    if (!err.empty()) {
        std::fprintf(stderr, "rtsim: %s\n", err.c_str());
        return 1;
    }

    // The triangles as loaded, in the order hits name them (before the run:
    // they do not depend on it).
    if (!opt.dump_geometry.empty()) {
        err = rtsim::write_geometry(opt.dump_geometry, scene.tris);
        if (!err.empty()) {
            std::fprintf(stderr, "rtsim: --dump-geometry %s\n", err.c_str());
            return 1;
        }
    }

    rtsim::PlatformConfig pc;
    pc.engine = opt.engine;
    pc.device_memory_bytes = (uint32_t)params.get_int("platform.device_memory_bytes");
    pc.clock_mhz = params.get_double("accel.clock_mhz");
    pc.quantum_cycles = (uint64_t)params.get_int("platform.quantum_cycles");
    pc.csr_latency_ns = params.get_double("platform.csr_latency_ns");
    pc.cpu_clock_mhz = params.get_double("cpu.clock_mhz");
    pc.cpu_cpi = params.get_double("cpu.cpi");
    pc.max_cycles = (uint64_t)params.get_int("sim.max_cycles");
    pc.sample_cycles = (uint64_t)params.get_int("report.sample_cycles");
    pc.check = opt.check;
    pc.trace_path = opt.trace;
    if (opt.trace_window) {
        pc.trace_begin = opt.trace_begin;
        pc.trace_end = opt.trace_end;
    }
    pc.slots = (uint32_t)params.get_int("accel.slots");
    pc.box_lanes = (uint32_t)params.get_int("accel.box_lanes");
    pc.tri_lanes = (uint32_t)params.get_int("accel.tri_lanes");
    pc.box_units = (uint32_t)params.get_int("accel.box_units");
    pc.tri_units = (uint32_t)params.get_int("accel.tri_units");
    pc.mem.cache.enabled = params.get_bool("cache.enabled");
    pc.mem.cache.capacity_bytes = (uint32_t)params.get_int("cache.capacity_bytes");
    pc.mem.cache.line_bytes = (uint32_t)params.get_int("cache.line_bytes");
    pc.mem.cache.ways = (uint32_t)params.get_int("cache.ways");
    pc.mem.cache.hit_latency = (uint32_t)params.get_int("cache.hit_latency");
    pc.mem.cache.mshrs = (uint32_t)params.get_int("cache.mshrs");
    pc.mem.dram.latency = (uint32_t)params.get_int("dram.latency");
    pc.mem.dram.bytes_per_cycle = (uint32_t)params.get_int("dram.bytes_per_cycle");
    pc.mem.dram.banks = (uint32_t)params.get_int("dram.banks");
    std::string bad = rtsim::validate(pc.mem);
    if (!bad.empty()) {
        std::fprintf(stderr, "rtsim: --set %s\n", bad.c_str());
        return 2;
    }

    // The scene file's render settings apply where the command line left the defaults.
    int w = opt.width, h = opt.height;
    if (params.source("render.res") == "default" && scene.width && scene.height) {
        w = (int)scene.width;
        h = (int)scene.height;
    }
    uint32_t spp = (uint32_t)params.get_int("render.spp");
    if (params.source("render.spp") == "default" && scene.spp)
        spp = scene.spp;

    const uint64_t pixels = (uint64_t)w * (uint64_t)h;
    if (pixels > RT_RENDER_MAX_PIXELS) {
        std::fprintf(stderr, "rtsim: the %dx%d image has %llu pixels, more than the renderer's limit "
                     "of %u\n", w, h, (unsigned long long)pixels, RT_RENDER_MAX_PIXELS);
        return 2;
    }

    // ---- the scene block in device memory ----
    // The layout is computed in 64 bits, and every part is checked against
    // device memory before its address is narrowed to the block's 32 bits.
    const uint32_t n = (uint32_t)(scene.tris.size() / 9);
    const uint64_t mem_bytes = pc.device_memory_bytes;
    const uint64_t mat_ids_at = align64(kDataAddr + 36ull * n);
    const uint64_t materials_at = align64(mat_ids_at + 4ull * n);
    const uint64_t tri_light_at = align64(materials_at + sizeof(rt_fw_material) * scene.materials.size());
    const uint64_t lights_at = align64(tri_light_at + 4ull * n);
    const uint64_t fb_at = align64(lights_at + sizeof(rt_fw_light) * scene.lights.size());
    const uint64_t fb_bytes = 12ull * pixels;
    const uint64_t heap_at = align64(fb_at + fb_bytes);
    if (fb_at >= mem_bytes) {
        std::fprintf(stderr, "rtsim: %s: the scene (%u triangles) does not fit in device memory "
                     "(platform.device_memory_bytes = %llu)\n", opt.scene.c_str(), n,
                     (unsigned long long)mem_bytes);
        return 1;
    }
    if (heap_at >= mem_bytes) {
        std::fprintf(stderr, "rtsim: the frame buffer of the %dx%d image (%llu bytes) does not fit in "
                     "device memory after the scene (%llu of platform.device_memory_bytes = %llu "
                     "bytes free): lower --res or raise platform.device_memory_bytes\n", w, h,
                     (unsigned long long)fb_bytes, (unsigned long long)(mem_bytes - fb_at),
                     (unsigned long long)mem_bytes);
        return 2;
    }
    rt_fw_scene sc;
    std::memset(&sc, 0, sizeof sc);
    sc.magic = RT_SCENE_MAGIC;
    sc.version = RT_SCENE_VERSION;
    sc.tri_count = n;
    sc.tris_addr = kDataAddr;
    sc.mat_ids_addr = (uint32_t)mat_ids_at;
    sc.material_count = (uint32_t)scene.materials.size();
    sc.materials_addr = (uint32_t)materials_at;
    sc.tri_light_addr = (uint32_t)tri_light_at;
    std::vector<rt_fw_light> lights;
    std::vector<uint32_t> tri_light(n, RT_NO_LIGHT);
    double total_power = 0;
    for (const rtsim::SceneLight &l : scene.lights) {
        const double pw = light_power(l);
        total_power += pw;
        if (!(pw <= kMaxLightPower) || !(total_power <= kMaxLightPower)) {
            std::fprintf(stderr, "rtsim: %s: light %zu: power %.3g W%s above the limit of %.0e W (the "
                         "path tracer's binary32 must hold the lights' powers and their sum)\n",
                         opt.scene.c_str(), lights.size(), pw, pw <= kMaxLightPower ? " brings the total" : "",
                         kMaxLightPower);
            return 1;
        }
        for (uint32_t t = l.first_tri; t < l.first_tri + l.tri_count && t < n; t++)
            tri_light[t] = (uint32_t)lights.size();
        lights.push_back(fw_light(l));
    }
    sc.light_count = (uint32_t)lights.size();
    sc.lights_addr = (uint32_t)lights_at;
    if (std::string ce = camera(scene.camera, w, h, sc); !ce.empty()) {
        std::fprintf(stderr, "rtsim: %s: %s\n", opt.scene.c_str(), ce.c_str());
        return 1;
    }
    sc.width = (uint32_t)w;
    sc.height = (uint32_t)h;
    sc.spp = spp;
    sc.seed = (uint32_t)params.get_int("render.seed");
    sc.fb_addr = (uint32_t)fb_at;
    sc.heap_addr = (uint32_t)heap_at;
    sc.heap_bytes = (uint32_t)(mem_bytes - heap_at);
    // the enum parameters' codes, each through its table (rt_codes.h)
    std::string code_err;
    auto code = [&](const rtsim::CodeTable &t) {
        uint32_t c = 0;
        if (std::string e = rtsim::param_code(params, t, c); !e.empty() && code_err.empty())
            code_err = e;
        return c;
    };
    sc.arity = code(rtsim::bvh_codes());
    sc.bins = (uint32_t)params.get_int("bvh.bins");
    sc.leaf_max = (uint32_t)params.get_int("bvh.leaf_max");
    sc.scheme = code(rtsim::traversal_codes());
    sc.short_k = (uint32_t)params.get_int("accel.short_stack_k");
    sc.stack_onchip = (uint32_t)params.get_int("accel.stack_onchip");
    sc.stack_capacity = (uint32_t)params.get_int("accel.stack_capacity");
    sc.max_visits = (uint32_t)params.get_int("accel.max_visits");
    const std::string exec = params.get_string("accel.exec");
    const uint32_t exec_code = code(rtsim::exec_codes());
    sc.exec_mode = exec_code;   // MODE's execution fields
    const uint32_t packet_w = rtsim::packet_width_of(exec_code);
    sc.pass_switch = (uint32_t)params.get_int("accel.pass_switch_cycles");
    sc.max_depth = (uint32_t)params.get_int("render.max_depth");
    sc.rr_policy = code(rtsim::rr_codes());
    sc.rr_of = code(rtsim::rr_of_codes());
    sc.hemi_mode = code(rtsim::hemisphere_codes());
    sc.nee = params.get_bool("render.nee");
    sc.mis = rtsim::effective_bool(params, "render.mis");
    sc.light_select = code(rtsim::light_select_codes());
    sc.learned_occlusion = params.get_bool("render.learned_occlusion");
    sc.tile_px = (uint32_t)params.get_int("render.occlusion_tile");
    sc.occlusion_floor = (float)params.get_double("render.occlusion_floor");
    sc.sphere_mode = code(rtsim::sphere_sampling_codes());
    sc.wavefront = code(rtsim::wavefront_codes());
    sc.ray_eps = (float)params.get_double("render.ray_eps");
    if (!code_err.empty()) {
        std::fprintf(stderr, "%s\n", code_err.c_str());
        return 1;
    }

    // Last of the checks: the Verilated build these parameters need, built
    // now if the cache does not hold it (minutes, once).
    if (opt.engine == "rtl") {
        rtsim::RtlCacheOptions co;
        co.quiet = opt.quiet;
        std::string entry;
        pc.rtl_model = rtsim::rtl_model_factory(rtl_params_of(params), co, entry, err);
        if (!pc.rtl_model) {
            std::fprintf(stderr, "%s\n", err.c_str());
            return rtl_failure_exit();
        }
    }

    rt_render_stats rs;
    std::memset(&rs, 0, sizeof rs);
    int fw_rc = -1;
    rtsim::Platform p("rtsim", pc, [&] {
        fw_rc = rt_render(kSceneAddr, &rs);
        return fw_rc;
    });
    rtsim::DeviceBytes &m = p.memory.bytes;
    fput(m, kSceneAddr, &sc, sizeof sc);
    fput(m, sc.tris_addr, scene.tris.data(), 36ull * n);
    fput(m, sc.mat_ids_addr, scene.tri_material.data(), 4ull * n);
    for (uint32_t i = 0; i < sc.material_count; i++) {
        rt_fw_material fm = fw_material(scene.materials[i]);
        fput(m, sc.materials_addr + (uint32_t)sizeof fm * i, &fm, sizeof fm);
    }
    fput(m, sc.tri_light_addr, tri_light.data(), 4ull * n);
    if (!lights.empty())
        fput(m, sc.lights_addr, lights.data(), sizeof(rt_fw_light) * lights.size());
    if (!opt.scene_block.empty()) {
        const std::string e = rtsim::write_file_atomic(opt.scene_block, m.data(), sc.heap_addr);
        if (!e.empty()) {
            std::fprintf(stderr, "rtsim: --write-scene-block: %s\n", e.c_str());
            return 1;
        }
    }

    // The mean radiance of the passes done, and the images of it.
    auto mean_image = [&](uint32_t passes) {
        std::vector<float> fb(3ull * w * h);
        std::memcpy(fb.data(), m.data() + sc.fb_addr, 12ull * w * h);
        const float inv = passes ? 1.0f / (float)passes : 0.0f;
        for (float &v : fb)
            v *= inv;
        return fb;
    };
    auto write_image = [&](uint32_t passes, const std::vector<float> &fb) {
        rtsim::ImageOptions io;
        io.attributes["rtsim:spp"] = std::to_string(passes);
        return rtsim::write_images(opt.out_dir, "image", w, h, fb, io);
    };
    const uint32_t ckpt = (uint32_t)params.get_int("render.checkpoint_every");
    // A checkpoint that cannot be written (a full disk) stops the render
    // after its pass: the previous images stay, and rtsim exits 1.
    std::string ckpt_err;
    uint32_t ckpt_pass = 0;
    const auto t_render = std::chrono::steady_clock::now();
    p.cpu.on_pass = [&](uint32_t passes) {
        if (ckpt && passes % ckpt == 0 && passes < sc.spp && ckpt_err.empty()) {
            ckpt_err = write_image(passes, mean_image(passes));
            ckpt_pass = passes;
        }
        if (!opt.quiet && isatty(2)) {
            const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_render).count();
            const double eta = passes ? el / passes * (sc.spp - passes) : 0.0;
            std::fprintf(stderr, "\rrtsim: pass %u of %u, %.2f M rays/s, ETA %.0f s   %s", passes, sc.spp,
                         el > 0 ? (double)rs.rays / el / 1e6 : 0.0, eta, passes == sc.spp ? "\n" : "");
        }
        return g_stop_signal || !ckpt_err.empty() ? 1 : 0;
    };
    // The hit dump, streamed as the firmware hands over each launch's rays
    // (its kinds are the firmware's ray kinds).
    static_assert((int)RT_HIT_DUMP_CAMERA == RT_RAY_CAMERA && (int)RT_HIT_DUMP_EXTEND == RT_RAY_SECONDARY &&
                      (int)RT_HIT_DUMP_SHADOW == RT_RAY_SHADOW && (int)RT_HIT_DUMP_KINDS == RT_RAY_KINDS,
                  "rt_hit_dump.h's kinds are rt_render.h's RT_RAY_*");
    rtsim::HitDump hit_dump;
    if (!opt.dump_hits.empty()) {
        rt_hit_dump_header dh;
        std::memset(&dh, 0, sizeof dh);
        dh.kinds = opt.dump_kinds;
        dh.tri_count = n;
        dh.width = sc.width;
        dh.height = sc.height;
        dh.spp = sc.spp;
        dh.seed = sc.seed;
        if (std::string e = rtsim::engine_codes().code_of(opt.engine, dh.engine); !e.empty()) {
            std::fprintf(stderr, "%s\n", e.c_str());
            return 1;
        }
        dh.arity = sc.arity;
        dh.bins = sc.bins;
        dh.leaf_max = sc.leaf_max;
        dh.scheme = sc.scheme;
        dh.short_k = sc.short_k;
        dh.stack_onchip = sc.stack_onchip;
        dh.stack_capacity = sc.stack_capacity;
        dh.max_visits = sc.max_visits;
        dh.exec = rtsim::exec_mode_of(exec_code);
        dh.packet_w = packet_w;
        dh.box_lanes = pc.box_lanes;
        dh.tri_lanes = pc.tri_lanes;
        dh.wavefront = sc.wavefront;
        err = hit_dump.open(opt.dump_hits, dh);
        if (!err.empty()) {
            std::fprintf(stderr, "rtsim: --dump-hits %s\n", err.c_str());
            return 1;
        }
        p.cpu.dump_kinds = opt.dump_kinds;
        p.cpu.on_ray = [&](const rt_hal_ray_info &r, uint32_t cycles) {
            if ((uint64_t)r.ray_addr + 32 <= m.size() && (uint64_t)r.hit_addr + 32 <= m.size())
                hit_dump.add(m.data() + r.ray_addr, m.data() + r.hit_addr, r, cycles);
        };
        auto on_pass = p.cpu.on_pass;
        p.cpu.on_pass = [&hit_dump, on_pass](uint32_t passes) {
            hit_dump.flush();   // the file holds every pass done
            return on_pass(passes);
        };
    }
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);

    if (!opt.quiet)
        std::printf("rtsim: %s, %u triangles, %dx%d, %u spp, engine %s, traversal %s, BVH%u, exec %s\n",
                    opt.scene.c_str(), n, w, h, sc.spp, opt.engine.c_str(),
                    params.get_string("accel.traversal").c_str(), sc.arity, exec.c_str());
    auto t0 = std::chrono::steady_clock::now();
    sc_core::sc_start();
    double host_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // ---- results, whatever happened ----
    int exit_code = 0;
    std::string problem = p.error();
    if (problem.empty() && !p.cpu.finished())
        problem = "the simulation ran out of events before the firmware finished "
                  "(a launch that never completes)";
    if (problem.empty() && fw_rc != 0) {
        char msg[320];
        switch (rs.status) {
        case RT_RENDER_ERR_MEMORY:
            if (rs.bvh_bytes == 0) {
                // The BVH was not built: its image and build scratch, as the
                // firmware sizes them, did not fit.
                rt_bvh_build_cfg bc;
                rt_bvh_build_cfg_for(&bc, sc.arity, sc.bins, sc.leaf_max);
                const unsigned long long need = (unsigned long long)rt_bvh_image_bytes_max(sc.tri_count, &bc) +
                                                rt_bvh_build_scratch_bytes(sc.tri_count, &bc);
                std::snprintf(msg, sizeof msg,
                              "firmware: device memory too small for the BVH of %u triangles: its image and "
                              "build scratch need up to %llu bytes, %u bytes are free after the scene and "
                              "the frame buffer: raise platform.device_memory_bytes",
                              sc.tri_count, need, sc.heap_bytes);
                break;
            }
            std::snprintf(msg, sizeof msg,
                          "firmware: device memory too small for the path tracer's buffers of a %dx%d "
                          "frame (%u bytes free after the scene and the frame buffer, of which the BVH "
                          "took %u; the buffers need about 280 bytes per pixel): lower --res or raise "
                          "platform.device_memory_bytes",
                          w, h, sc.heap_bytes, rs.bvh_bytes);
            break;
        case RT_RENDER_ERR_ACCEL: {
            // In words: the first ray's status (with the limit it ran into)
            // and the first access outside device memory.
            std::string why;
            if (rs.err_status != RT_TRAV_OK) {
                why = "ray " + std::to_string(rs.err_ray) + " of a launch: " +
                      rt_trav_status_name((rt_trav_status)rs.err_status);
                if (rs.err_status == RT_TRAV_ERR_VISITS)
                    why += " (accel.max_visits = " + std::to_string(sc.max_visits) + ")";
                else if (rs.err_status == RT_TRAV_ERR_STACK)
                    why += " (accel.stack_capacity = " + std::to_string(sc.stack_capacity) + ")";
            }
            static const char *const unit[] = {"", "a traversal access", "a ray fetch", "a hit write"};
            if (rs.err_unit >= RT_UNIT_TRAVERSAL && rs.err_unit <= RT_UNIT_HIT_WRITE) {
                char at[96];
                std::snprintf(at, sizeof at, "%s at 0x%08x, outside device memory",
                              unit[rs.err_unit], rs.err_addr);
                why += (why.empty() ? "" : "; ") + std::string(at);
            }
            std::snprintf(msg, sizeof msg, "firmware: the accelerator reported errors: %s",
                          why.empty() ? "no cause recorded" : why.c_str());
            break;
        }
        default: {
            static const char *const why[] = {"error", "malformed scene block",
                                              "device memory too small", "BVH build failed",
                                              "a launch failed"};
            std::snprintf(msg, sizeof msg, "firmware: %s (status %u)",
                          rs.status < 5 ? why[rs.status] : "error", rs.status);
        }
        }
        problem = msg;
    }
    if (!problem.empty()) {
        std::fprintf(stderr, "rtsim: %s\n", problem.c_str());
        exit_code = 3;
    }

    // From here on a signal ends the process (without a temporary file left).
    std::signal(SIGINT, on_second_signal);
    std::signal(SIGTERM, on_second_signal);
    const bool interrupted = g_stop_signal && exit_code == 0 && ckpt_err.empty() && rs.passes < sc.spp;
    if (interrupted) {
        std::fprintf(stderr, "rtsim: interrupted by %s: %u of %u passes done; writing the image and stats\n",
                     g_stop_signal == SIGTERM ? "SIGTERM" : "SIGINT", rs.passes, sc.spp);
        exit_code = 128 + g_stop_signal;
    }
    std::vector<float> fb = mean_image(rs.passes);
    // Pixels that are not finite numbers (an overflow in the path tracer's
    // binary32) would show as black in the PNG: count them and say so.
    uint64_t nonfinite = 0;
    for (size_t i = 0; i + 2 < fb.size(); i += 3)
        nonfinite += !(std::isfinite(fb[i]) && std::isfinite(fb[i + 1]) && std::isfinite(fb[i + 2]));
    if (nonfinite)
        std::fprintf(stderr, "rtsim: warning: %llu of %zu pixels are not finite numbers (NaN or "
                     "infinity; black in image.png): a light or material overflows binary32\n",
                     (unsigned long long)nonfinite, fb.size() / 3);
    // The output writes that failed, reported together as one line at the end.
    std::string write_err;
    if (!ckpt_err.empty()) {
        write_err = "checkpoint after pass " + std::to_string(ckpt_pass) + ": " + ckpt_err +
                    " (the render stopped; the images are the previous ones)";
    } else if (exit_code == 0 || (interrupted && rs.passes > 0)) {
        write_err = write_image(rs.passes, fb);
    }
    // The hit dump keeps the rays of every launch done, whatever happened.
    if (const std::string de = hit_dump.close(); !de.empty())
        write_err += (write_err.empty() ? "" : "; ") + de;
    // The camera rays' heatmaps: the sums over the passes done (EXR), per
    // camera ray in the PNGs' legends.
    // The cycles from issue to result only where they are simulated (RTL).
    const bool timed = p.accel.cycles() > 0;
    std::vector<rtsim::HeatmapChannel> heat(timed ? 3 : 2);
    heat[0].name = "nodes";
    heat[1].name = "tri_tests";
    if (timed)
        heat[2].name = "cycles";
    if (ckpt_err.empty() && rs.heat_addr && rs.passes > 0 && (exit_code == 0 || interrupted)) {
        const uint32_t *hp = reinterpret_cast<const uint32_t *>(m.data() + rs.heat_addr);
        for (size_t c = 0; c < heat.size(); c++) {
            heat[c].values.resize((size_t)w * h);
            for (size_t px = 0; px < heat[c].values.size(); px++)
                heat[c].values[px] = (float)hp[3 * px + c];
        }
        rtsim::ImageOptions io;
        io.attributes["rtsim:spp"] = std::to_string(rs.passes);
        const std::string he = rtsim::write_heatmaps(opt.out_dir, "heatmaps", w, h, heat, rs.passes, io);
        if (!he.empty())
            write_err += (write_err.empty() ? "" : "; ") + he;
    }

    // A digest of the image's float bits: runs that must render the same
    // image (engines, traversal schemes, quantum sizes) compare it.
    uint64_t digest = 1469598103934665603ull;
    for (float v : fb) {
        uint32_t u;
        std::memcpy(&u, &v, 4);
        digest = (digest ^ u) * 1099511628211ull;
    }
    const uint64_t cycles = p.accel.cycles();
    const ExecUnits units = exec_units(p.accel, params);
    const double rays = (double)rs.rays;
    rtsim::Stats st;
    st.add("sim.cycles", cycles, "simulated accelerator cycles", "cycles");
    st.add("sim.host_seconds", host_s, "host time of the simulation", "s");
    st.add("sim.cycles_per_host_second", host_s > 0 ? (double)cycles / host_s : 0.0,
           "simulation speed", "cycles/s");
    st.add("sim.rays_per_host_second", host_s > 0 ? rays / host_s : 0.0, "simulation speed",
           "rays/s");
    st.add("sim.launches", rs.launches, "accelerator launches", "count");
    st.add("sim.launch_cycles", rs.cycles, "cycles the accelerator was busy with launches", "cycles");
    st.add("sim.seconds", sc_core::sc_time_stamp().to_seconds(),
           "simulated time of the frame: the control CPU's kernels, CSR accesses and launches, "
           "one after another", "s");
    st.add("sim.ticks", (uint64_t)sc_core::sc_time_stamp().value(),
           "simulated time of the frame in SystemC ticks", "ps");
    add_cpu_stats(st, p.cpu.kernel_stats(), pc);
    st.add("rays.total", rs.rays, "rays traversed", "count");
    st.add("rays.extend", rs.extend_rays, "path segments (closest hit), live lanes only", "count");
    st.add("rays.shadow", rs.shadow_rays, "shadow rays of NEE, live lanes only", "count");
    st.add("bvh.nodes", rs.bvh_nodes, "BVH nodes", "count");
    st.add("bvh.bytes", rs.bvh_bytes, "BVH image size", "bytes");
    st.add("scene.triangles", n, "triangles", "count");
    st.add("image.width", (uint32_t)w, "image width", "pixels");
    st.add("image.height", (uint32_t)h, "image height", "pixels");
    st.add("image.spp", spp, "samples per pixel", "count");
    st.add("image.digest", digest, "FNV-1a hash of the image's float bits", "hash");
    st.add("image.nonfinite_pixels", nonfinite, "pixels with a NaN or infinite channel", "count");
    st.add("image.passes", rs.passes, "passes (samples per pixel) in the image", "count");
    st.add("rays.masked", rs.masked_rays, "masked-off lanes launched under the stencil", "count");
    st.add("scene.lights", sc.light_count, "lights", "count");
    st.add("pt.deepest", rs.deepest, "most extend launches in one pass", "count");
    st.add("pt.paths_capped", rs.capped, "paths ended at the firmware's segment cap (4096)", "count");
    for (uint32_t b = 0; b < RT_RENDER_BOUNCES && b < rs.deepest; b++) {
        const std::string k = "pt.bounce." + std::to_string(b) + ".";
        const bool last = b + 1 == RT_RENDER_BOUNCES;
        const std::string which = last ? " (this bounce and deeper)" : "";
        st.add(k + "live", rs.b_live[b], "live paths at this bounce" + which, "count");
        st.add(k + "slots", rs.b_slots[b], "extend ray slots launched (live + masked)" + which,
               "count");
        st.add(k + "live_fraction", rs.b_slots[b] ? (double)rs.b_live[b] / (double)rs.b_slots[b] : 0.0,
               "live paths per launched slot" + which, "fraction");
        st.add(k + "cycles", rs.b_cycles[b], "cycles of the extend launches" + which, "cycles");
        st.add(k + "util_box", ratio((double)rs.b_box_busy[b], (double)rs.b_cycles[b] * units.box),
               "box unit issue slots used, per unit, in the extend launches" + which, "fraction");
        st.add(k + "util_tri", ratio((double)rs.b_tri_busy[b], (double)rs.b_cycles[b] * units.tri),
               "triangle unit issue slots used, per unit, in the extend launches" + which, "fraction");
        st.add(k + "nodes", rs.b_nodes[b], "interior nodes visited by the extend rays" + which, "count");
        st.add(k + "tri_tests", rs.b_tri_tests[b], "triangle tests of the extend rays" + which, "count");
    }
    // Histograms of the hit records' per-ray counters by ray kind.
    static const char *const ray_kind[RT_RAY_KINDS] = {"camera", "secondary", "shadow"};
    static const char *const hist_name[3] = {".nodes.", ".tri_tests.", ".cycles."};
    static const char *const hist_what[3] = {"interior nodes visited", "triangle tests",
                                             "cycles from issue to result"};
    for (int k = 0; k < RT_RAY_KINDS; k++)
        for (int c = 0; c < (cycles ? 3 : 2); c++) {
            const uint64_t *hist = c == 0 ? rs.hist_nodes[k] : c == 1 ? rs.hist_tri_tests[k] : rs.hist_cycles[k];
            for (int b = 0; b < RT_RENDER_HIST_BINS; b++) {
                const std::string range =
                    b == 0 ? "0" : b + 1 == RT_RENDER_HIST_BINS ? std::to_string(1u << (b - 1)) + " or more"
                                 : std::to_string(1u << (b - 1)) + ".." + std::to_string((1u << b) - 1);
                st.add(std::string("hist.") + ray_kind[k] + hist_name[c] + std::to_string(b), hist[b],
                       std::string(ray_kind[k]) + " rays with " + range + " " + hist_what[c], "rays");
            }
        }
    for (uint32_t k = 0; k < RT_REG_CTR_COUNT; k++)
        st.add(std::string("trav.") + rtsim::kTravCounterStats[k].name, rs.ctr[k], rtsim::kTravCounterStats[k].what,
               rtsim::kTravCounterStats[k].unit);
    st.add("trav.nodes_per_ray", rays > 0 ? (double)rs.ctr[RT_TRAV_CTR_INDEX(nodes)] / rays : 0.0,
           "interior node fetches per ray", "nodes/ray");
    st.add("trav.tri_tests_per_ray", rays > 0 ? (double)rs.ctr[RT_TRAV_CTR_INDEX(tri_tests)] / rays : 0.0,
           "triangle tests per ray", "tests/ray");
    st.add("util.box_unit", cycles ? (double)rs.box_busy / ((double)cycles * units.box) : 0.0,
           "box unit issue slots used, per unit (0 for the untimed golden engine)", "fraction");
    st.add("util.tri_unit", cycles ? (double)rs.tri_busy / ((double)cycles * units.tri) : 0.0,
           "triangle unit issue slots used, per unit (0 for the untimed golden engine)", "fraction");
    add_exec_stats(st, rs, pc, units, cycles, p.accel.mem_stats(), exec_code);
    if (opt.check) {
        const auto &rtl = dynamic_cast<const rtsim::Accelerator &>(p.accel);
        st.add("check.hits_compared", rtl.checked(),
               "hit records compared with the C model (--check)", "count");
    }
    const rtsim::MemStats *ms = p.accel.mem_stats();
    st.add("mem.requests", rs.mem_reqs, "accelerator memory requests", "count");
    st.add("mem.read_bytes", rs.mem_read_bytes, "bytes the accelerator read", "bytes");
    st.add("mem.write_bytes", rs.mem_write_bytes, "bytes the accelerator wrote", "bytes");
    st.add("mem.dram_bytes", dram_bytes(rs, ms),
           "bytes moved to and from DRAM (golden engine: every request, no cache)", "bytes");
    st.add("mem.stack_bytes", stack_bytes(rs), "traversal stack bytes spilled and filled", "bytes");
    st.add("mem.cache_hit_rate", ms ? ms->hit_rate() : 0.0, "cache hits per line access", "fraction");
    if (ms) {
        st.add("mem.cache_hits", ms->hits, "cache line hits", "count");
        st.add("mem.cache_misses", ms->misses, "cache line misses", "count");
        st.add("mem.dram_busy_cycles", ms->dram_busy_cycles, "DRAM busy cycles, all banks", "cycles");
        add_mem_kind_stats(st, *ms);
    }
    std::string werr = st.write_txt(opt.out_dir + "/stats.txt");
    if (werr.empty())
        werr = st.write_json(opt.out_dir + "/stats.json");
    if (werr.empty())
        werr = rtsim::write_config_json(opt, params);
    if (werr.empty()) {
        rtsim::ReportInput ri;
        ri.out_dir = opt.out_dir;
        char title[512];
        std::snprintf(title, sizeof title, "%s, %u triangles, %dx%d, %u of %u spp, engine %s, traversal %s, BVH%u, exec %s",
                      opt.scene.c_str(), n, w, h, rs.passes, sc.spp, opt.engine.c_str(),
                      params.get_string("accel.traversal").c_str(), sc.arity, exec.c_str());
        ri.title = title;
        ri.stats = &st;
        ri.params = &params;
        ri.run_notes.push_back("engine: " + opt.engine + (opt.engine == "golden" ? " (untimed: no cycles, no busy)" : ""));
        for (const std::string &c : opt.configs)
            ri.run_notes.push_back("--config " + c);
        static const char *const heat_title[3] = {"interior nodes visited", "triangle tests",
                                                  "cycles from issue to result"};
        for (size_t c = 0; c < heat.size() && !heat[0].values.empty(); c++)
            ri.heatmaps.push_back({heat_title[c], "heat_" + heat[c].name + ".png", heat[c].lo / rs.passes,
                                   heat[c].hi / rs.passes});
        const std::vector<rtsim::TimelineSample> tl = p.accel.timeline();
        const std::string csv = timeline_intervals(tl, units, ri.timeline);
        ri.dram_peak_bytes_per_cycle = (double)pc.mem.dram.bytes_per_cycle * pc.mem.dram.banks;
        if (!tl.empty())
            werr = rtsim::write_text(opt.out_dir + "/timeline.csv", csv);
        std::string warning;
        if (werr.empty())
            werr = rtsim::write_report(ri, warning);
        if (!warning.empty())
            std::fprintf(stderr, "rtsim: warning: %s\n", warning.c_str());
    }
    if (!werr.empty()) {
        const std::string why = werr.compare(0, 7, "rtsim: ") == 0 ? werr.substr(7) : werr;
        write_err += (write_err.empty() ? "" : "; ") + why;
    }
    if (!write_err.empty()) {
        std::fprintf(stderr, "rtsim: %s\n", write_err.c_str());
        return exit_code == 0 || exit_code == 128 + g_stop_signal ? 1 : exit_code;
    }
    if (!opt.quiet && exit_code == 0)
        print_summary(rs, pc, units, cycles, sc_core::sc_time_stamp().to_seconds(),
                      (double)cpu_cycles(p.cpu.kernel_stats()) / (pc.cpu_clock_mhz * 1e6), host_s, ms, opt,
                      opt.check ? dynamic_cast<const rtsim::Accelerator &>(p.accel).checked() : 0, exec_code);
    return exit_code;
}
