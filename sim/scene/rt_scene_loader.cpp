// rt_scene_loader.cpp - the JSON scene format (docs/scenes.md) into a
// LoadedScene (see rt_scene_loader.h).
#include "rt_scene_loader.h"

#include "rt_scene_geom.h"
#include "rt_scene_json.h"
#include "rt_scene_mesh.h"

#include "rt_message.h"
#include "rt_read_file.h"

#include <cjson/cJSON.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <new>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rtsim {

const char *scene_material_type_name(SceneMaterial::Type t)
{
    switch (t) {
    case SceneMaterial::Type::Lambert: return "lambert";
    case SceneMaterial::Type::Mirror: return "mirror";
    case SceneMaterial::Type::Dielectric: return "dielectric";
    case SceneMaterial::Type::GGX: return "ggx";
    case SceneMaterial::Type::Phong: return "phong";
    case SceneMaterial::Type::PhongNormalized: return "phong-normalized";
    }
    return "?";
}

const char *scene_light_type_name(SceneLight::Type t)
{
    switch (t) {
    case SceneLight::Type::Point: return "point";
    case SceneLight::Type::Quad: return "quad";
    case SceneLight::Type::Triangle: return "triangle";
    case SceneLight::Type::Sphere: return "sphere";
    }
    return "?";
}

namespace {

using namespace scene_json;
using scene_geom::V3;

const int kSceneFormatVersion = 1;
const unsigned kSubdivisionDefault = 3;  // 1280 triangles per sphere
const unsigned kSubdivisionMax = 8;      // 1,310,720 triangles
const int64_t kRenderMax = 65536;        // as the rtsim command's --res and --spp

struct CjsonDelete {
    void operator()(cJSON *j) const { cJSON_Delete(j); }
};

// "type" of a shape, light or material: a string among `names`.
std::string type_of(const cJSON *obj, const std::string &ptr, const std::vector<std::string> &names,
                    const char *what)
{
    const std::string p = child(ptr, "type");
    const std::string t = string(required(obj, ptr, "type"), p);
    for (const std::string &n : names)
        if (t == n) return t;
    std::string near = closest(t, names);
    if (!near.empty()) fail(p, "unknown " + std::string(what) + " type \"" + t + "\" (did you mean " + near + "?)");
    std::string list;
    for (const std::string &n : names) list += (list.empty() ? "" : ", ") + n;
    fail(p, "unknown " + std::string(what) + " type \"" + t + "\" (expected " + list + ")");
}

void range_check(float v, const std::string &ptr, float lo, float hi, bool lo_open)
{
    if ((lo_open ? v <= lo : v < lo) || v > hi)
        fail(ptr, "out of range " + std::string(lo_open ? "(" : "[") + format_number(lo) + ", " +
                      format_number(hi) + "]: " + format_number(v));
}

// A vec3 whose components are in [lo, hi].
void vec3_in(const cJSON *v, const std::string &ptr, float out[3], float lo, float hi)
{
    vec3(v, ptr, out);
    for (int k = 0; k < 3; k++) range_check(out[k], child(ptr, k), lo, hi, false);
}

// A vec3 whose components are >= 0.
void vec3_nonneg(const cJSON *v, const std::string &ptr, float out[3])
{
    vec3(v, ptr, out);
    for (int k = 0; k < 3; k++)
        if (out[k] < 0) fail(child(ptr, k), "negative: " + format_number(out[k]));
}

// An array of n vec3s.
void points(const cJSON *v, const std::string &ptr, int n, float (*out)[3])
{
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != n)
        fail(ptr, "expected an array of " + std::to_string(n) + " points, got " +
                      (cJSON_IsArray(v) ? std::to_string(cJSON_GetArraySize(v)) + " elements" : kind(v)));
    int i = 0;
    for (const cJSON *e = v->child; e; e = e->next, i++) vec3(e, child(ptr, i), out[i]);
}

bool is_emissive(const float e[3]) { return e[0] > 0 || e[1] > 0 || e[2] > 0; }

// Double to binary32 for a vertex coordinate, rejecting overflow.
float vertex_coord(double d, const std::string &ptr)
{
    if (!(std::fabs(d) < 0x1.ffffffp+127)) fail(ptr, "a vertex is out of binary32 range");
    return (float)d;
}

const char kAxis[3] = {'x', 'y', 'z'};

// " beyond the limit of |x| <= 2^53 = 9007199254740992 (...)": the coordinate
// limit and its reason, for the messages of vertices, the eye and lights.
std::string coord_limit_text()
{
    return " beyond the limit of |x| <= 2^53 = " + format_number(kSceneMaxCoord) +
           " (the triangle unit's binary32 t of a hit must stay finite)";
}

// A position the renderer uses (the eye, a point light): each component
// within kSceneMaxCoord, after adding `spread` (the lens radius).
void position_in_domain(const float p[3], double spread, const std::string &ptr)
{
    for (int k = 0; k < 3; k++)
        if (!(std::fabs((double)p[k]) + spread <= kSceneMaxCoord))
            fail(child(ptr, k), format_number(p[k]) +
                                    (spread > 0 ? " plus the lens radius " + format_number(spread) : "") +
                                    " is" + coord_limit_text());
}

struct Builder {
    LoadedScene s;
    std::string tri_ptr;    // the shape or light whose triangles add_tri() numbers
    uint64_t tri_index = 0; // the next triangle's number in it, zero-area ones counted
    uint32_t max_tris = kSceneMaxTris;
    MeshReaderLimits limits;
    std::string dir;  // the scene file's directory with a trailing '/', or ""
    std::map<std::string, uint32_t> material_index;
    std::vector<std::string> material_names;
    std::vector<SceneLight> shape_lights;  // appended after the "lights"

    // Adds one triangle of binary32 vertices unless it has zero area (then
    // counts it). Returns whether it was kept.
    bool add_tri(const std::string &ptr, const float t[9], uint32_t mat)
    {
        for (int i = 0; i < 9; i++)
            if (!std::isfinite(t[i])) fail(ptr, "a vertex is not finite");
        if (ptr != tri_ptr) tri_ptr = ptr, tri_index = 0;
        const uint64_t index = tri_index++;
        if (scene_geom::zero_area_exact(t) || scene_geom::zero_area_guard(t)) {
            s.dropped_degenerate++;
            return false;
        }
        in_domain(ptr, index, t);
        if (s.tri_count() >= max_tris)
            fail(ptr, "more than " + std::to_string(max_tris) + " triangles (the limit)");
        s.tris.insert(s.tris.end(), t, t + 9);
        s.tri_material.push_back(mat);
        return true;
    }

    // Refuses a kept triangle outside the domain in which it is hit and
    // shaded (rt_scene_loader.h: kSceneMaxCoord, kSceneMaxEdge), naming the
    // triangle by its number in the shape, the vertex or edge, and the axis.
    static void in_domain(const std::string &ptr, uint64_t index, const float t[9])
    {
        const std::string tri = "triangle " + std::to_string(index);
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                if (!(std::fabs((double)t[3 * j + k]) <= kSceneMaxCoord))
                    fail(ptr, tri + ", vertex " + std::to_string(j) + ": " + kAxis[k] + " = " +
                                  format_number(t[3 * j + k]) + " is" + coord_limit_text());
        const int ends[3][2] = {{0, 1}, {0, 2}, {1, 2}};
        for (const auto &e : ends)
            for (int k = 0; k < 3; k++) {
                const double span = std::fabs((double)t[3 * e[1] + k] - (double)t[3 * e[0] + k]);
                if (!(span <= kSceneMaxEdge))
                    fail(ptr, tri + ": the edge from vertex " + std::to_string(e[0]) + " to vertex " +
                                  std::to_string(e[1]) + " spans " + format_number(span) + " along " +
                                  kAxis[k] + ", above the limit of 2^31 = " + format_number(kSceneMaxEdge) +
                                  " (the path tracer's binary32 normal length must stay finite)");
            }
    }

    bool add_tri(const std::string &ptr, V3 a, V3 b, V3 c, uint32_t mat)
    {
        const V3 v[3] = {a, b, c};
        float t[9];
        for (int j = 0; j < 3; j++) {
            t[3 * j] = vertex_coord(v[j].x, ptr);
            t[3 * j + 1] = vertex_coord(v[j].y, ptr);
            t[3 * j + 2] = vertex_coord(v[j].z, ptr);
        }
        return add_tri(ptr, t, mat);
    }

    uint32_t add_material(SceneMaterial m)
    {
        const uint32_t i = (uint32_t)s.materials.size();
        material_index[m.name] = i;
        material_names.push_back(m.name);
        s.materials.push_back(std::move(m));
        return i;
    }

    uint32_t material_ref(const cJSON *obj, const std::string &ptr)
    {
        const std::string p = child(ptr, "material");
        const std::string name = string(required(obj, ptr, "material"), p);
        auto it = material_index.find(name);
        if (it != material_index.end()) return it->second;
        if (material_names.empty()) fail(p, "unknown material \"" + name + "\" (no materials defined)");
        std::string near = closest(name, material_names);
        fail(p, "unknown material \"" + name + "\"" + (near.empty() ? "" : " (did you mean " + near + "?)"));
    }

    // The quad corner, corner + u, corner + u + v, corner + v as two
    // triangles with normal u x v. Returns the triangles kept.
    uint32_t add_parallelogram(const std::string &ptr, const float c[3], const float u[3],
                               const float v[3], uint32_t mat)
    {
        const V3 p0 = scene_geom::v3(c), eu = scene_geom::v3(u), ev = scene_geom::v3(v);
        const V3 p1 = p0 + eu, p2 = p0 + eu + ev, p3 = p0 + ev;
        return (uint32_t)add_tri(ptr, p0, p1, p2, mat) + (uint32_t)add_tri(ptr, p0, p2, p3, mat);
    }

    // The icosphere of a sphere shape or light. Returns the triangles kept.
    uint32_t add_sphere(const std::string &ptr, const float center[3], float radius,
                        unsigned level, uint32_t mat)
    {
        std::vector<V3> unit;
        std::vector<uint32_t> idx;
        scene_geom::icosphere(level, unit, idx);
        // Each vertex rounded once, so neighbouring triangles share its bits.
        std::vector<float> pos(unit.size() * 3);
        const V3 c = scene_geom::v3(center);
        for (size_t i = 0; i < unit.size(); i++) {
            const V3 p = c + (double)radius * unit[i];
            pos[3 * i] = vertex_coord(p.x, ptr);
            pos[3 * i + 1] = vertex_coord(p.y, ptr);
            pos[3 * i + 2] = vertex_coord(p.z, ptr);
        }
        uint32_t kept = 0;
        for (size_t t = 0; t < idx.size(); t += 3) {
            float tri[9];
            for (int j = 0; j < 3; j++)
                for (int k = 0; k < 3; k++) tri[3 * j + k] = pos[3 * idx[t + j] + k];
            kept += add_tri(ptr, tri, mat);
        }
        return kept;
    }

    void camera(const cJSON *cam)
    {
        const std::string ptr = "/camera";
        expect_object(cam, ptr);
        check_keys(cam, ptr, {"eye", "target", "up", "fov", "aperture", "focus_distance", "comment"},
                   "the camera");
        SceneCamera &c = s.camera;
        vec3(required(cam, ptr, "eye"), ptr + "/eye", c.eye);
        vec3(required(cam, ptr, "target"), ptr + "/target", c.target);
        vec3(required(cam, ptr, "up"), ptr + "/up", c.up);
        c.fov_y_deg = real32(required(cam, ptr, "fov"), ptr + "/fov");
        if (!(c.fov_y_deg > 0 && c.fov_y_deg < 180))
            fail(ptr + "/fov", "out of range (0, 180) degrees: " + format_number(c.fov_y_deg));
        const V3 view = scene_geom::v3(c.target) - scene_geom::v3(c.eye);
        const double dist = std::sqrt(scene_geom::dot(view, view));
        if (!(dist > 0)) fail(ptr + "/target", "equal to the eye");
        const V3 up = scene_geom::v3(c.up);
        const double up_len = std::sqrt(scene_geom::dot(up, up));
        if (!(up_len > 0)) fail(ptr + "/up", "zero vector");
        const V3 side = scene_geom::cross(view, up);
        if (!(std::sqrt(scene_geom::dot(side, side)) > 1e-6 * dist * up_len))
            fail(ptr + "/up", "parallel to the view direction");
        c.aperture = 0;
        if (const cJSON *a = member(cam, "aperture")) {
            c.aperture = real32(a, ptr + "/aperture");
            if (c.aperture < 0) fail(ptr + "/aperture", "negative: " + format_number(c.aperture));
        }
        // The eye and every lens point are ray origins; the target gives only
        // the view direction (in double, sim/rtsim_main.cpp), so it has no limit.
        position_in_domain(c.eye, 0.5 * (double)c.aperture, ptr + "/eye");
        c.focus_distance = (float)dist;
        if (const cJSON *f = member(cam, "focus_distance")) {
            c.focus_distance = real32(f, ptr + "/focus_distance");
            if (!(c.focus_distance > 0))
                fail(ptr + "/focus_distance", "not positive: " + format_number(c.focus_distance));
        }
    }

    void render(const cJSON *r)
    {
        const std::string ptr = "/render";
        expect_object(r, ptr);
        check_keys(r, ptr, {"width", "height", "spp", "comment"}, "render");
        if (const cJSON *v = member(r, "width")) s.width = (uint32_t)integer(v, ptr + "/width", 1, kRenderMax);
        if (const cJSON *v = member(r, "height")) s.height = (uint32_t)integer(v, ptr + "/height", 1, kRenderMax);
        if (const cJSON *v = member(r, "spp")) s.spp = (uint32_t)integer(v, ptr + "/spp", 1, kRenderMax);
    }

    void materials(const cJSON *mats)
    {
        const std::string ptr = "/materials";
        expect_object(mats, ptr);
        static const std::vector<std::string> types = {"lambert", "mirror", "dielectric",
                                                       "ggx", "phong", "phong-normalized"};
        for (const cJSON *a = mats->child; a; a = a->next) {
            const std::string name = a->string ? a->string : "";
            const std::string mp = child(ptr, name);
            // the names before this one are in material_index: linear in the materials
            if (a->string && material_index.count(name)) fail(mp, "duplicate key");
            if (name.empty()) fail(mp, "empty material name");
            if (name[0] == '/') fail(mp, "material names beginning with / are reserved for lights");
            expect_object(a, mp);
            const std::string t = type_of(a, mp, types, "material");
            SceneMaterial m;
            m.name = name;
            for (int k = 0; k < 3; k++) m.albedo[k] = 1, m.emission[k] = 0;
            m.ior = 1;
            m.roughness = 0;
            m.phong_exponent = 0;
            std::vector<std::string> keys = {"type", "albedo", "emission", "comment"};
            bool need_albedo = true;
            if (t == "lambert") {
                m.type = SceneMaterial::Type::Lambert;
            } else if (t == "mirror") {
                m.type = SceneMaterial::Type::Mirror;
                need_albedo = false;
            } else if (t == "dielectric") {
                m.type = SceneMaterial::Type::Dielectric;
                need_albedo = false;
                keys.push_back("ior");
            } else if (t == "ggx") {
                m.type = SceneMaterial::Type::GGX;
                keys.push_back("roughness");
            } else {
                m.type = t == "phong" ? SceneMaterial::Type::Phong : SceneMaterial::Type::PhongNormalized;
                keys.push_back("exponent");
            }
            check_keys(a, mp, keys, "a " + t + " material");
            if (need_albedo || member(a, "albedo"))
                vec3_in(required(a, mp, "albedo"), mp + "/albedo", m.albedo, 0, 1);
            if (const cJSON *e = member(a, "emission"))
                vec3_nonneg(e, mp + "/emission", m.emission);
            if (m.type == SceneMaterial::Type::Dielectric) {
                m.ior = real32(required(a, mp, "ior"), mp + "/ior");
                if (!(m.ior > 0)) fail(mp + "/ior", "not positive: " + format_number(m.ior));
            }
            if (m.type == SceneMaterial::Type::GGX) {
                m.roughness = real32(required(a, mp, "roughness"), mp + "/roughness");
                range_check(m.roughness, mp + "/roughness", 0, 1, true);
            }
            if (m.type == SceneMaterial::Type::Phong || m.type == SceneMaterial::Type::PhongNormalized) {
                m.phong_exponent = real32(required(a, mp, "exponent"), mp + "/exponent");
                if (m.phong_exponent < 0)
                    fail(mp + "/exponent", "negative: " + format_number(m.phong_exponent));
            }
            add_material(std::move(m));
        }
    }

    unsigned subdivision(const cJSON *obj, const std::string &ptr)
    {
        const cJSON *v = member(obj, "subdivision");
        return v ? (unsigned)integer(v, ptr + "/subdivision", 0, kSubdivisionMax) : kSubdivisionDefault;
    }

    float radius(const cJSON *obj, const std::string &ptr)
    {
        const float r = real32(required(obj, ptr, "radius"), ptr + "/radius");
        if (!(r > 0)) fail(ptr + "/radius", "not positive: " + format_number(r));
        return r;
    }

    // Lights for the triangles [first, end) of a shape of emissive material m.
    void shape_triangle_lights(uint32_t first, uint32_t end, const SceneMaterial &m)
    {
        for (uint32_t i = first; i < end; i++) {
            SceneLight l{};
            l.type = SceneLight::Type::Triangle;
            std::memcpy(l.p, &s.tris[9 * (size_t)i], sizeof l.p);
            std::memcpy(l.emission, m.emission, sizeof l.emission);
            l.first_tri = i;
            l.tri_count = 1;
            shape_lights.push_back(l);
        }
    }

    void shape(const cJSON *sh, const std::string &ptr)
    {
        expect_object(sh, ptr);
        static const std::vector<std::string> types = {"quad", "triangle", "box", "sphere", "mesh"};
        const std::string t = type_of(sh, ptr, types, "shape");
        const uint32_t first = s.tri_count();
        bool quad_light = false;
        float qc[3], qu[3], qv[3];
        uint32_t mat;
        if (t == "quad") {
            check_keys(sh, ptr, {"type", "material", "corner", "u", "v", "vertices", "comment"}, "a quad");
            mat = material_ref(sh, ptr);
            const bool by_edges = member(sh, "corner") || member(sh, "u") || member(sh, "v");
            if (by_edges && member(sh, "vertices"))
                fail(ptr, "give either vertices or corner, u and v, not both");
            if (const cJSON *vs = member(sh, "vertices")) {
                float p[4][3];
                points(vs, ptr + "/vertices", 4, p);
                // The diagonal p0-p2 splits it; the quad need not be planar.
                add_tri(ptr, scene_geom::v3(p[0]), scene_geom::v3(p[1]), scene_geom::v3(p[2]), mat);
                add_tri(ptr, scene_geom::v3(p[0]), scene_geom::v3(p[2]), scene_geom::v3(p[3]), mat);
            } else {
                if (!by_edges) fail(ptr, "a quad needs corner, u and v, or vertices");
                vec3(required(sh, ptr, "corner"), ptr + "/corner", qc);
                vec3(required(sh, ptr, "u"), ptr + "/u", qu);
                vec3(required(sh, ptr, "v"), ptr + "/v", qv);
                quad_light = add_parallelogram(ptr, qc, qu, qv, mat) == 2;
            }
        } else if (t == "triangle") {
            check_keys(sh, ptr, {"type", "material", "vertices", "comment"}, "a triangle");
            mat = material_ref(sh, ptr);
            float p[3][3];
            points(required(sh, ptr, "vertices"), ptr + "/vertices", 3, p);
            add_tri(ptr, scene_geom::v3(p[0]), scene_geom::v3(p[1]), scene_geom::v3(p[2]), mat);
        } else if (t == "box") {
            check_keys(sh, ptr, {"type", "material", "min", "max", "rotate_y", "translate", "comment"}, "a box");
            mat = material_ref(sh, ptr);
            float lo[3], hi[3], tr[3] = {0, 0, 0}, deg = 0;
            vec3(required(sh, ptr, "min"), ptr + "/min", lo);
            vec3(required(sh, ptr, "max"), ptr + "/max", hi);
            for (int k = 0; k < 3; k++)
                if (!(lo[k] < hi[k])) fail(ptr + "/max", "not greater than min on every axis");
            if (const cJSON *r = member(sh, "rotate_y")) deg = real32(r, ptr + "/rotate_y");
            if (const cJSON *v = member(sh, "translate")) vec3(v, ptr + "/translate", tr);
            double sn, cs;
            scene_geom::sincos_deg(deg, sn, cs);
            V3 corner[8];
            const V3 l = scene_geom::v3(lo), h = scene_geom::v3(hi);
            scene_geom::box_corners(l, h, corner);
            const V3 pivot = 0.5 * (l + h);
            for (V3 &c : corner) c = scene_geom::rotate_y(c, sn, cs, pivot) + scene_geom::v3(tr);
            // Corners rounded once: the 12 triangles share their bits.
            float cf[8][3];
            for (int k = 0; k < 8; k++) {
                cf[k][0] = vertex_coord(corner[k].x, ptr);
                cf[k][1] = vertex_coord(corner[k].y, ptr);
                cf[k][2] = vertex_coord(corner[k].z, ptr);
            }
            for (const auto &f : scene_geom::kBoxFaces) {
                const int tri_corners[2][3] = {{f[0], f[1], f[2]}, {f[0], f[2], f[3]}};
                for (const auto &tc : tri_corners) {
                    float tri[9];
                    for (int j = 0; j < 3; j++) std::memcpy(&tri[3 * j], cf[tc[j]], sizeof cf[0]);
                    add_tri(ptr, tri, mat);
                }
            }
        } else if (t == "sphere") {
            check_keys(sh, ptr, {"type", "material", "center", "radius", "subdivision", "comment"}, "a sphere");
            mat = material_ref(sh, ptr);
            float c[3];
            vec3(required(sh, ptr, "center"), ptr + "/center", c);
            add_sphere(ptr, c, radius(sh, ptr), subdivision(sh, ptr), mat);
        } else {
            check_keys(sh, ptr, {"type", "material", "file", "scale", "rotate_y", "translate", "comment"}, "a mesh");
            mat = material_ref(sh, ptr);
            mesh(sh, ptr, mat);
        }
        const SceneMaterial &m = s.materials[mat];
        if (!is_emissive(m.emission)) return;
        if (quad_light) {
            SceneLight l{};
            l.type = SceneLight::Type::Quad;
            std::memcpy(l.p[0], qc, sizeof qc);
            std::memcpy(l.p[1], qu, sizeof qu);
            std::memcpy(l.p[2], qv, sizeof qv);
            std::memcpy(l.emission, m.emission, sizeof l.emission);
            l.first_tri = first;
            l.tri_count = 2;
            shape_lights.push_back(l);
        } else {
            shape_triangle_lights(first, s.tri_count(), m);
        }
    }

    void mesh(const cJSON *sh, const std::string &ptr, uint32_t mat)
    {
        const std::string fp = ptr + "/file";
        const std::string file = string(required(sh, ptr, "file"), fp);
        if (file.empty()) fail(fp, "empty file name");
        double scale[3] = {1, 1, 1};
        if (const cJSON *sc = member(sh, "scale")) {
            if (cJSON_IsNumber(sc)) {
                scale[0] = scale[1] = scale[2] = real32(sc, ptr + "/scale");
            } else {
                float f[3];
                vec3(sc, ptr + "/scale", f);
                for (int k = 0; k < 3; k++) scale[k] = f[k];
            }
            for (double d : scale)
                if (d == 0) fail(ptr + "/scale", "zero scale");
        }
        float deg = 0, tr[3] = {0, 0, 0};
        if (const cJSON *r = member(sh, "rotate_y")) deg = real32(r, ptr + "/rotate_y");
        if (const cJSON *v = member(sh, "translate")) vec3(v, ptr + "/translate", tr);

        const std::string full = (!file.empty() && file[0] == '/') ? file : dir + file;
        struct stat st;
        if (::stat(full.c_str(), &st) != 0)
            fail(fp, "cannot open mesh \"" + file + "\": " + std::strerror(errno));
        if (S_ISDIR(st.st_mode)) fail(fp, "cannot open mesh \"" + file + "\": is a directory");
        std::vector<float> raw;
        uint64_t count = 0;
        const std::string err = scene_mesh::read_mesh(full, max_tris, limits, raw, count);
        if (!err.empty()) fail(fp, "cannot read mesh \"" + file + "\": " + err);

        double sn, cs;
        scene_geom::sincos_deg(deg, sn, cs);
        const V3 origin{0, 0, 0}, t = scene_geom::v3(tr);
        for (size_t i = 0; i < raw.size(); i += 9) {
            V3 v[3];
            for (int j = 0; j < 3; j++) {
                const V3 p{scale[0] * raw[i + 3 * j], scale[1] * raw[i + 3 * j + 1],
                           scale[2] * raw[i + 3 * j + 2]};
                v[j] = scene_geom::rotate_y(p, sn, cs, origin) + t;
            }
            add_tri(ptr, v[0], v[1], v[2], mat);
        }
    }

    void light(const cJSON *li, const std::string &ptr, size_t index)
    {
        expect_object(li, ptr);
        static const std::vector<std::string> types = {"point", "quad", "triangle", "sphere"};
        const std::string t = type_of(li, ptr, types, "light");
        SceneLight l{};
        if (t == "point") {
            check_keys(li, ptr, {"type", "position", "intensity", "comment"}, "a point light");
            l.type = SceneLight::Type::Point;
            vec3(required(li, ptr, "position"), ptr + "/position", l.position);
            position_in_domain(l.position, 0, ptr + "/position");
            vec3_nonneg(required(li, ptr, "intensity"), ptr + "/intensity", l.intensity);
            s.lights.push_back(l);
            return;
        }
        if (t == "quad")
            check_keys(li, ptr, {"type", "corner", "u", "v", "emission", "comment"}, "a quad light");
        else if (t == "triangle")
            check_keys(li, ptr, {"type", "vertices", "emission", "comment"}, "a triangle light");
        else
            check_keys(li, ptr, {"type", "center", "radius", "emission", "subdivision", "comment"},
                       "a sphere light");
        vec3_nonneg(required(li, ptr, "emission"), ptr + "/emission", l.emission);
        // The material rays see when they hit the light: black, emitting.
        SceneMaterial m;
        m.name = "/lights/" + std::to_string(index);
        m.type = SceneMaterial::Type::Lambert;
        for (int k = 0; k < 3; k++) m.albedo[k] = 0, m.emission[k] = l.emission[k];
        m.ior = 1;
        m.roughness = 0;
        m.phong_exponent = 0;
        l.first_tri = s.tri_count();
        if (t == "quad") {
            l.type = SceneLight::Type::Quad;
            vec3(required(li, ptr, "corner"), ptr + "/corner", l.p[0]);
            vec3(required(li, ptr, "u"), ptr + "/u", l.p[1]);
            vec3(required(li, ptr, "v"), ptr + "/v", l.p[2]);
            const uint32_t mat = add_material(m);
            l.tri_count = add_parallelogram(ptr, l.p[0], l.p[1], l.p[2], mat);
        } else if (t == "triangle") {
            l.type = SceneLight::Type::Triangle;
            points(required(li, ptr, "vertices"), ptr + "/vertices", 3, l.p);
            const uint32_t mat = add_material(m);
            l.tri_count = add_tri(ptr, scene_geom::v3(l.p[0]), scene_geom::v3(l.p[1]),
                                  scene_geom::v3(l.p[2]), mat);
        } else {
            l.type = SceneLight::Type::Sphere;
            vec3(required(li, ptr, "center"), ptr + "/center", l.center);
            l.radius = radius(li, ptr);
            const unsigned level = subdivision(li, ptr);
            const uint32_t mat = add_material(m);
            l.tri_count = add_sphere(ptr, l.center, l.radius, level, mat);
        }
        if (l.tri_count == 0) fail(ptr, "zero-area light");
        s.lights.push_back(l);
    }

    void scene(const cJSON *root, const std::string &path)
    {
        expect_object(root, "");
        check_keys(root, "",
                   {"version", "name", "comment", "camera", "render", "materials", "shapes", "lights"},
                   "a scene");
        if (const cJSON *v = member(root, "version")) {
            const int64_t ver = integer(v, "/version", 0, INT32_MAX);
            if (ver != kSceneFormatVersion)
                fail("/version", "unsupported version " + std::to_string(ver) + " (this loader reads " +
                                     std::to_string(kSceneFormatVersion) + ")");
        }
        if (const cJSON *v = member(root, "name")) {
            s.name = string(v, "/name");
        } else {
            const size_t slash = path.find_last_of('/');
            s.name = slash == std::string::npos ? path : path.substr(slash + 1);
            const size_t dot = s.name.find_last_of('.');
            if (dot != std::string::npos && dot > 0) s.name.resize(dot);
        }
        camera(required(root, "", "camera"));
        if (const cJSON *r = member(root, "render")) render(r);
        if (const cJSON *m = member(root, "materials")) materials(m);
        if (const cJSON *sh = member(root, "shapes")) {
            expect_array(sh, "/shapes");
            size_t i = 0;
            for (const cJSON *e = sh->child; e; e = e->next, i++) shape(e, child("/shapes", i));
        }
        if (const cJSON *li = member(root, "lights")) {
            expect_array(li, "/lights");
            size_t i = 0;
            for (const cJSON *e = li->child; e; e = e->next, i++) light(e, child("/lights", i), i);
        }
        s.lights.insert(s.lights.end(), shape_lights.begin(), shape_lights.end());
        if (s.tris.empty())
            throw SceneError(s.dropped_degenerate
                                 ? "no triangles in the scene (" + std::to_string(s.dropped_degenerate) +
                                       " of zero area dropped)"
                                 : std::string("no triangles in the scene"));
    }
};

// "line L, column C" of byte offset `pos` (columns count characters: UTF-8
// continuation bytes are skipped).
std::string line_column(const std::string &text, size_t pos)
{
    size_t line = 1, col = 1;
    for (size_t i = 0; i < pos && i < text.size(); i++) {
        if (text[i] == '\n') {
            line++;
            col = 1;
        } else if (((unsigned char)text[i] & 0xC0) != 0x80) {
            col++;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// What follows the error position on its line, for the message.
std::string near_text(const std::string &text, size_t pos)
{
    if (pos >= text.size()) return " at the end of the file";
    std::string t;
    for (size_t i = pos; i < text.size() && t.size() < 16 && text[i] != '\n' && text[i] != '\r'; i++) {
        const unsigned char c = (unsigned char)text[i];
        t += (c < 0x20 || c == 0x7f) ? '?' : (char)c;
    }
    while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.pop_back();
    return t.empty() ? "" : " near \"" + t + "\"";
}

}  // namespace

std::string load_scene(const std::string &path, LoadedScene &out, uint32_t max_tris,
                       const MeshReaderLimits &limits)
{
    out = LoadedScene{};
    std::string text;
    if (std::string e = read_regular_file(path, kSceneMaxBytes, text); !e.empty())
        return path + ": " + e;
    try {
        // A UTF-8 byte order mark is not JSON; skip it but keep offsets.
        const size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
        const size_t nul = text.find('\0', start);
        if (nul != std::string::npos)
            return path + ": " + line_column(text, nul) + ": NUL byte in the file";
        const char *end = nullptr;
        // The length includes the terminating NUL, which cJSON's
        // require_null_terminated check expects; trailing text is an error.
        std::unique_ptr<cJSON, CjsonDelete> root(
            cJSON_ParseWithLengthOpts(text.c_str() + start, text.size() - start + 1, &end, 1));
        if (!root) {
            const size_t pos = end ? (size_t)(end - text.c_str()) : start;
            return path + ": " + line_column(text, pos) + ": JSON syntax error" + near_text(text, pos);
        }
        Builder b;
        b.max_tris = max_tris;
        b.limits = limits;
        const size_t slash = path.find_last_of('/');
        if (slash != std::string::npos) b.dir = path.substr(0, slash + 1);
        b.scene(root.get(), path);
        out = std::move(b.s);
        return "";
    } catch (const SceneError &e) {
        // Its keys and strings come from the file: cJSON takes raw control
        // bytes (a newline included) inside a JSON string, which broke the
        // message into two lines (found by the fuzzer,
        // tests/fuzz/corpus/crash-e75cd07a...), and a key of great length
        // made a message of that length; message_line() mends both.
        out = LoadedScene{};
        return path + ": " + message_line(e.what());
    } catch (const std::bad_alloc &) {
        out = LoadedScene{};
        return path + ": out of memory";
    }
}

}  // namespace rtsim
