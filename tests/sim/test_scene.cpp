// test_scene.cpp - unit test of the scene loader (sim/scene/rt_scene_loader.h):
// the Cornell box file, every error message, meshes through assimp (OBJ, PLY,
// glTF), zero-area triangles, transforms, tessellated spheres and quads, and
// every shipped scene in scenes/ with the counts its file implies.
// Plain C++, no framework. Run from the repository root (or give it as the
// first argument):
//
//   g++ -std=c++17 -O2 -Wall -Wextra -Werror -Isim/scene -Isim/io -Itests/sim sim/scene/*.cpp
//       sim/io/*.cpp tests/sim/test_scene.cpp -lcjson -lassimp -o /tmp/test_scene && /tmp/test_scene
#include "rt_scene_geom.h"
#include "rt_scene_loader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <cjson/cJSON.h>
#include <ftw.h>
#include <sys/stat.h>
#include <unistd.h>

using rtsim::LoadedScene;
using rtsim::SceneLight;
using rtsim::SceneMaterial;
using rtsim::load_scene;

#include "sim_check.h"

// ------------------------------------------------------------------ helpers

static std::string g_tmp;  // mkdtemp directory

static void write_file(const std::string &path, const std::string &text)
{
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f) {
        std::printf("cannot write %s\n", path.c_str());
        std::exit(2);
    }
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
}

static const char *kCamera =
    "\"camera\": {\"eye\": [0, 0, -10], \"target\": [0, 0, 0], \"up\": [0, 1, 0], \"fov\": 40}";

// A scene with the standard camera and the given members (text after it).
static std::string scene_text(const std::string &rest)
{
    return std::string("{") + kCamera + (rest.empty() ? "" : ", " + rest) + "}";
}

static const char *kWhite = "\"materials\": {\"white\": {\"type\": \"lambert\", \"albedo\": [0.5, 0.5, 0.5]}}";

// Loads `text` written to name (in the temp dir); returns the error.
static std::string load_text(const std::string &name, const std::string &text, LoadedScene &s,
                             uint32_t max_tris = rtsim::kSceneMaxTris)
{
    const std::string path = g_tmp + "/" + name;
    write_file(path, text);
    return load_scene(path, s, max_tris);
}

static bool scene_is_empty(const LoadedScene &s)
{
    return s.name.empty() && s.materials.empty() && s.tris.empty() && s.tri_material.empty() &&
           s.lights.empty() && s.dropped_degenerate == 0 && s.width == 0 && s.height == 0 &&
           s.spp == 0;
}

// A scene pre-filled with junk, to see that an error resets it.
static LoadedScene junk_scene()
{
    LoadedScene s;
    s.name = "junk";
    s.tris.assign(9, 1.0f);
    s.tri_material.assign(1, 0);
    s.materials.resize(1);
    s.lights.resize(1);
    s.dropped_degenerate = 7;
    s.width = 3;
    return s;
}

// The scene in `text` must fail with "<path>: " + want, leaving it empty.
static void expect_error(const std::string &text, const std::string &want, int line,
                         uint32_t max_tris = rtsim::kSceneMaxTris)
{
    LoadedScene s = junk_scene();
    const std::string err = load_text("err.json", text, s, max_tris);
    check_str(err, g_tmp + "/err.json: " + want, "error message", line);
    check_true(scene_is_empty(s), "scene left empty after the error", line);
}
#define EXPECT_ERROR(text, want) expect_error((text), (want), __LINE__)

struct Vec {
    double x, y, z;
};
static Vec vsub(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
static Vec vcross(Vec a, Vec b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
static double vdot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static Vec vert(const LoadedScene &s, uint32_t tri, int j)
{
    const float *p = &s.tris[9 * (size_t)tri + 3 * j];
    return {p[0], p[1], p[2]};
}
// Unit geometric normal (v1 - v0) x (v2 - v0).
static Vec tri_normal(const LoadedScene &s, uint32_t tri)
{
    Vec n = vcross(vsub(vert(s, tri, 1), vert(s, tri, 0)), vsub(vert(s, tri, 2), vert(s, tri, 0)));
    double l = std::sqrt(vdot(n, n));
    return {n.x / l, n.y / l, n.z / l};
}

// Bounds of triangles [first, end).
static void bounds(const LoadedScene &s, uint32_t first, uint32_t end, double lo[3], double hi[3])
{
    for (int k = 0; k < 3; k++) lo[k] = INFINITY, hi[k] = -INFINITY;
    for (size_t i = 9 * (size_t)first; i < 9 * (size_t)end; i++) {
        lo[i % 3] = std::fmin(lo[i % 3], s.tris[i]);
        hi[i % 3] = std::fmax(hi[i % 3], s.tris[i]);
    }
}

// Every edge of triangles [first, end), keyed by the bits of its two
// vertices, used exactly once in each direction: a closed, consistently wound
// mesh.
static bool closed_mesh(const LoadedScene &s, uint32_t first, uint32_t end)
{
    typedef std::tuple<uint32_t, uint32_t, uint32_t> Key;
    auto key = [&](uint32_t tri, int j) {
        uint32_t b[3];
        std::memcpy(b, &s.tris[9 * (size_t)tri + 3 * j], sizeof b);
        return Key(b[0], b[1], b[2]);
    };
    std::map<std::pair<Key, Key>, int> directed;
    for (uint32_t t = first; t < end; t++)
        for (int j = 0; j < 3; j++) directed[{key(t, j), key(t, (j + 1) % 3)}]++;
    for (const auto &e : directed) {
        if (e.second != 1) return false;
        auto rev = directed.find({e.first.second, e.first.first});
        if (rev == directed.end() || rev->second != 1) return false;
    }
    return !directed.empty();
}

static std::string f2s(float f)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", (double)f);  // exact value of the float
    return buf;
}

// ------------------------------------------------------------------ tests

static void test_cornell(const std::string &root)
{
    LoadedScene s;
    const std::string err = load_scene(root + "scenes/cornell.json", s);
    CHECK_STR(err, "");
    if (!err.empty()) return;
    CHECK_STR(s.name, "cornell");
    // 5 walls, 5 faces per block, the light: 16 quads.
    CHECK_EQ(s.tri_count(), 32);
    CHECK_EQ(s.tri_material.size(), 32);
    CHECK_EQ(s.dropped_degenerate, 0);
    double lo[3], hi[3];
    bounds(s, 0, s.tri_count(), lo, hi);
    CHECK_NEAR(lo[0], 0, 0);
    CHECK_NEAR(lo[1], 0, 0);
    CHECK_NEAR(lo[2], 0, 0);
    CHECK_NEAR(hi[0], 556.0, 0);
    CHECK_NEAR(hi[1], 548.8f, 0);
    CHECK_NEAR(hi[2], 559.2f, 0);

    // The file's render defaults (the spp is a quick-look choice that may change).
    CHECK_EQ(s.width, 128);
    CHECK_EQ(s.height, 128);
    CHECK(s.spp >= 1 && s.spp <= 65536);
    const float eye[3] = {278, 273, -800};
    for (int k = 0; k < 3; k++) CHECK_NEAR(s.camera.eye[k], eye[k], 0);
    CHECK_NEAR(s.camera.up[1], 1, 0);
    CHECK(s.camera.target[2] > s.camera.eye[2] && s.camera.target[0] == 278 && s.camera.target[1] == 273);
    CHECK_NEAR(s.camera.fov_y_deg, 2 * std::atan(12.5 / 35.0) * 180 / M_PI, 1e-3);
    CHECK_NEAR(s.camera.aperture, 0, 0);
    CHECK_NEAR(s.camera.focus_distance, 800, 0);

    CHECK_EQ(s.materials.size(), 4);
    std::map<std::string, uint32_t> mi;
    for (uint32_t i = 0; i < s.materials.size(); i++) mi[s.materials[i].name] = i;
    CHECK(mi.count("white") && mi.count("red") && mi.count("green") && mi.count("/lights/0"));
    const SceneMaterial &white = s.materials[mi["white"]], &red = s.materials[mi["red"]],
                        &green = s.materials[mi["green"]], &lm = s.materials[mi["/lights/0"]];
    CHECK(white.type == SceneMaterial::Type::Lambert && red.type == SceneMaterial::Type::Lambert);
    CHECK_NEAR(white.albedo[1], 0.73, 1e-6);
    CHECK(red.albedo[0] > 0.5 && red.albedo[1] < 0.1 && red.albedo[2] < 0.1);
    CHECK(green.albedo[1] > 0.4 && green.albedo[0] < 0.2 && green.albedo[2] < 0.2);
    CHECK_NEAR(white.emission[0] + red.emission[0] + green.emission[0], 0, 0);
    CHECK_NEAR(lm.albedo[0] + lm.albedo[1] + lm.albedo[2], 0, 0);

    // The light: the quad 343..213 x 227..332 just below the ceiling, facing down.
    CHECK_EQ(s.lights.size(), 1);
    const SceneLight &l = s.lights[0];
    CHECK(l.type == SceneLight::Type::Quad);
    CHECK_NEAR(l.p[0][0], 343, 0);
    CHECK_NEAR(l.p[0][2], 227, 0);
    CHECK_NEAR(l.p[0][1], 548.7f, 0);
    CHECK(l.p[0][1] < 548.8f && l.p[0][1] > 548.0f);
    CHECK_NEAR(l.p[1][2], 105, 0);
    CHECK_NEAR(l.p[2][0], -130, 0);
    const float em[3] = {17, 12, 4};
    for (int k = 0; k < 3; k++) {
        CHECK_NEAR(l.emission[k], em[k], 0);
        CHECK_NEAR(lm.emission[k], em[k], 0);
    }
    CHECK_EQ(l.tri_count, 2);
    if (l.tri_count == 2 && l.first_tri + 2 <= s.tri_count()) {
        double llo[3], lhi[3];
        bounds(s, l.first_tri, l.first_tri + 2, llo, lhi);
        CHECK_NEAR(llo[0], 213, 0);
        CHECK_NEAR(lhi[0], 343, 0);
        CHECK_NEAR(llo[2], 227, 0);
        CHECK_NEAR(lhi[2], 332, 0);
        CHECK_NEAR(llo[1], 548.7f, 0);
        CHECK_NEAR(lhi[1], 548.7f, 0);
        for (uint32_t t = l.first_tri; t < l.first_tri + 2; t++) {
            CHECK_EQ(s.tri_material[t], mi["/lights/0"]);
            CHECK_NEAR(tri_normal(s, t).y, -1, 1e-12);
        }
    }
    // The red wall on the image's left (+x, since the image's right is
    // forward x up = -x), the green wall at x = 0; the floor first, from the data.
    uint32_t red_tris = 0, green_tris = 0, light_tris = 0;
    for (uint32_t t = 0; t < s.tri_count(); t++) {
        const uint32_t m = s.tri_material[t];
        CHECK(m < s.materials.size());
        if (m == mi["red"]) {
            red_tris++;
            for (int j = 0; j < 3; j++) CHECK(vert(s, t, j).x >= 549.6f);
        }
        if (m == mi["green"]) {
            green_tris++;
            for (int j = 0; j < 3; j++) CHECK_NEAR(vert(s, t, j).x, 0, 0);
        }
        if (m == mi["/lights/0"]) light_tris++;
    }
    CHECK_EQ(red_tris, 2);
    CHECK_EQ(green_tris, 2);
    CHECK_EQ(light_tris, 2);
    const float floor0[9] = {552.8f, 0, 0, 0, 0, 0, 0, 0, 559.2f};
    CHECK(std::memcmp(&s.tris[0], floor0, sizeof floor0) == 0);
    CHECK_NEAR(tri_normal(s, 0).y, 1, 0);  // the data winds the floor towards the inside
    // The tall block's top at 330, the short block's at 165.
    int tops_330 = 0, tops_165 = 0;
    for (uint32_t t = 0; t < s.tri_count(); t++) {
        if (vert(s, t, 0).y == 330 && vert(s, t, 1).y == 330 && vert(s, t, 2).y == 330) tops_330++;
        if (vert(s, t, 0).y == 165 && vert(s, t, 1).y == 165 && vert(s, t, 2).y == 165) tops_165++;
    }
    CHECK_EQ(tops_330, 2);
    CHECK_EQ(tops_165, 2);
}

// ------------------------------------------------------------ shipped scenes

// The triangles of a binary little-endian PLY with float x y z vertices and
// "list uchar int" faces (what scenes/meshes/ holds): sum of (n - 2) over
// the faces; -1 if the file is not of that form.
static long long ply_triangles(const std::string &path)
{
    FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) return -1;
    char line[256];
    long long verts = -1, faces = -1;
    int vprops = 0;
    bool binary_le = false, list_ok = false;
    while (std::fgets(line, sizeof line, f)) {
        long long n;
        if (std::sscanf(line, "element vertex %lld", &n) == 1) verts = n;
        else if (std::sscanf(line, "element face %lld", &n) == 1) faces = n;
        else if (std::strncmp(line, "property float ", 15) == 0 && faces < 0) vprops++;
        else if (std::strcmp(line, "property list uchar int vertex_indices\n") == 0) list_ok = true;
        else if (std::strcmp(line, "format binary_little_endian 1.0\n") == 0) binary_le = true;
        else if (std::strcmp(line, "end_header\n") == 0) break;
    }
    long long tris = -1;
    if (binary_le && list_ok && vprops == 3 && verts >= 0 && faces >= 0 &&
        std::fseek(f, (long)(12 * verts), SEEK_CUR) == 0) {
        tris = 0;
        for (long long i = 0; i < faces && tris >= 0; i++) {
            const int k = std::fgetc(f);
            if (k < 3 || std::fseek(f, 4L * k, SEEK_CUR) != 0) tris = -1;
            else tris += k - 2;
        }
        if (tris >= 0 && std::fgetc(f) != EOF) tris = -1;  // trailing bytes
    }
    std::fclose(f);
    return tris;
}

struct ExpectedCounts {
    long long tris = 0, lights = 0, materials = 0;
};

// What the loader must make of a scene file, by the rules of docs/scenes.md,
// read from the file itself: triangles per shape and light, the lights (the
// file's, plus one per emissive corner/u/v quad and one per triangle of any
// other emissive shape) and the materials (the file's plus one per area or
// sphere light). Meshes are counted from their PLY files.
static ExpectedCounts expected_counts(const std::string &path)
{
    ExpectedCounts e;
    std::string text;
    if (FILE *f = std::fopen(path.c_str(), "rb")) {
        char buf[65536];
        size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
        std::fclose(f);
    }
    cJSON *root = cJSON_Parse(text.c_str());
    if (!root) {
        e.tris = -1;
        return e;
    }
    const std::string dir = path.substr(0, path.rfind('/') + 1);
    auto sphere_tris = [](const cJSON *o) {
        const cJSON *sub = cJSON_GetObjectItemCaseSensitive(o, "subdivision");
        return 20LL << (2 * (sub ? sub->valueint : 3));
    };
    std::set<std::string> emissive;
    const cJSON *mats = cJSON_GetObjectItemCaseSensitive(root, "materials");
    for (const cJSON *m = mats ? mats->child : nullptr; m; m = m->next) {
        e.materials++;
        const cJSON *em = cJSON_GetObjectItemCaseSensitive(m, "emission");
        for (const cJSON *c = em ? em->child : nullptr; c; c = c->next)
            if (c->valuedouble > 0) emissive.insert(m->string);
    }
    const cJSON *shapes = cJSON_GetObjectItemCaseSensitive(root, "shapes");
    for (const cJSON *sh = shapes ? shapes->child : nullptr; sh; sh = sh->next) {
        const std::string type = cJSON_GetObjectItemCaseSensitive(sh, "type")->valuestring;
        long long t = type == "quad" ? 2 : type == "triangle" ? 1 : type == "box" ? 12 : 0;
        if (type == "sphere") t = sphere_tris(sh);
        if (type == "mesh") t = ply_triangles(dir + cJSON_GetObjectItemCaseSensitive(sh, "file")->valuestring);
        if (t < 0) e.tris = -1000000000;  // an unreadable mesh: no match
        e.tris += t;
        if (emissive.count(cJSON_GetObjectItemCaseSensitive(sh, "material")->valuestring))
            e.lights += type == "quad" && cJSON_GetObjectItemCaseSensitive(sh, "corner") ? 1 : t;
    }
    const cJSON *lights = cJSON_GetObjectItemCaseSensitive(root, "lights");
    for (const cJSON *l = lights ? lights->child : nullptr; l; l = l->next) {
        const std::string type = cJSON_GetObjectItemCaseSensitive(l, "type")->valuestring;
        e.lights++;
        if (type == "point") continue;
        e.materials++;
        e.tris += type == "quad" ? 2 : type == "triangle" ? 1 : sphere_tris(l);
    }
    cJSON_Delete(root);
    return e;
}

// Loads scenes/<name>.json and checks the counts its file implies.
static bool load_shipped(const std::string &root, const std::string &name, LoadedScene &s)
{
    const std::string path = root + "scenes/" + name + ".json";
    const std::string err = load_scene(path, s);
    check_str(err, "", ("loading scenes/" + name + ".json").c_str(), __LINE__);
    if (!err.empty()) return false;
    const ExpectedCounts e = expected_counts(path);
    check_eq(s.tri_count(), e.tris, (name + ": triangles").c_str(), __LINE__);
    check_eq((long long)s.lights.size(), e.lights, (name + ": lights").c_str(), __LINE__);
    check_eq((long long)s.materials.size(), e.materials, (name + ": materials").c_str(), __LINE__);
    check_eq(s.dropped_degenerate, 0, (name + ": zero-area triangles").c_str(), __LINE__);
    check_str(s.name, name, "the scene's name", __LINE__);
    bool materials_ok = s.tri_material.size() == s.tri_count();
    for (uint32_t m : s.tri_material) materials_ok = materials_ok && m < s.materials.size();
    check_true(materials_ok, (name + ": a valid material per triangle").c_str(), __LINE__);
    return true;
}

// Triangles of material `name`.
static uint32_t tris_of(const LoadedScene &s, const std::string &name)
{
    uint32_t n = 0;
    for (uint32_t m : s.tri_material) n += s.materials[m].name == name;
    return n;
}

static const SceneMaterial *find_material(const LoadedScene &s, const std::string &name)
{
    for (const SceneMaterial &m : s.materials)
        if (m.name == name) return &m;
    return nullptr;
}

static void test_shipped(const std::string &root)
{
    LoadedScene s;
    // The bunny: the mesh's 3674 triangles where the tall block stood, on
    // the floor and inside the box; the rest of the Cornell box as it is.
    CHECK_EQ(ply_triangles(root + "scenes/meshes/bunny.ply"), 3674);
    if (load_shipped(root, "cornell-bunny", s)) {
        CHECK_EQ(s.tri_count(), 22 + 3674);
        CHECK_EQ(tris_of(s, "bunny"), 3674);
        CHECK_EQ(s.lights.size(), 1);
        double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
        for (uint32_t t = 0; t < s.tri_count(); t++)
            if (s.materials[s.tri_material[t]].name == "bunny")
                for (int j = 0; j < 3; j++) {
                    const Vec v = vert(s, t, j);
                    const double c[3] = {v.x, v.y, v.z};
                    for (int k = 0; k < 3; k++) lo[k] = std::fmin(lo[k], c[k]), hi[k] = std::fmax(hi[k], c[k]);
                }
        CHECK(lo[1] > 0 && lo[1] < 0.01);  // standing on the floor
        CHECK(hi[1] > 200 && hi[1] < 330);  // no taller than the tall block was
        // Clear of the short block (x <= 290, z <= 272, its far corner at
        // x = 240, z = 272) and of the walls.
        CHECK(lo[0] > 250 && hi[0] < 549 && lo[2] > 0 && hi[2] < 559);
        double blo[3], bhi[3];
        bounds(s, 0, s.tri_count(), blo, bhi);
        CHECK(blo[0] == 0 && blo[1] == 0 && blo[2] == 0 && bhi[0] == 556 && bhi[1] == 548.8f && bhi[2] == 559.2f);
    }

    // Many lights: at least 64 small quads facing down above everything,
    // powers (the largest emission channel) spread over a factor of 100 or
    // more, and occluders between them and the floor.
    if (load_shipped(root, "many-lights", s)) {
        CHECK(s.lights.size() >= 64);
        std::set<float> powers;
        double max_power = 0, min_power = 1e30, highest_shape = 0;
        bool quads_down = true;
        for (const SceneLight &l : s.lights) {
            if (l.type != SceneLight::Type::Quad || l.tri_count != 2) quads_down = false;
            for (uint32_t t = l.first_tri; t < l.first_tri + l.tri_count; t++)
                if (!(tri_normal(s, t).y < -0.999)) quads_down = false;
            const float p = std::fmax(l.emission[0], std::fmax(l.emission[1], l.emission[2]));
            powers.insert(p);
            max_power = std::fmax(max_power, p), min_power = std::fmin(min_power, p);
        }
        CHECK(quads_down);
        CHECK(powers.size() >= 8);
        CHECK(max_power >= 100 * min_power && min_power > 0);
        const uint32_t first_light_tri = s.lights.empty() ? 0 : s.lights[0].first_tri;
        for (uint32_t t = 0; t < first_light_tri; t++)
            for (int j = 0; j < 3; j++) highest_shape = std::fmax(highest_shape, vert(s, t, j).y);
        CHECK(highest_shape > 1 && highest_shape < s.lights[0].p[0][1]);
        CHECK(tris_of(s, "wall") + tris_of(s, "wood") + tris_of(s, "pillar") >= 12 * 5);
    }

    // Sphere lights over a Lambert scene.
    if (load_shipped(root, "sphere-light", s)) {
        uint32_t sphere_lights = 0;
        for (const SceneLight &l : s.lights) {
            sphere_lights += l.type == SceneLight::Type::Sphere;
            CHECK(l.center[1] - l.radius > 0);  // above the floor
        }
        CHECK_EQ(sphere_lights, 2);
        CHECK_EQ(s.lights.size(), 2);
        CHECK_EQ(s.tri_count(), 2 + 2 + 12 + 2 * 1280 + 2 * 1280);
        bool lambert = true;
        for (const SceneMaterial &m : s.materials) lambert = lambert && m.type == SceneMaterial::Type::Lambert;
        CHECK(lambert);
    }

    // Glossy: GGX at several roughnesses and metal colours under an area
    // light; classic and normalized Phong with the same albedo and exponent.
    if (load_shipped(root, "glossy", s)) {
        std::set<float> roughness;
        std::set<std::vector<float>> colours;
        for (const SceneMaterial &m : s.materials)
            if (m.type == SceneMaterial::Type::GGX && tris_of(s, m.name) > 0) {
                roughness.insert(m.roughness);
                colours.insert({m.albedo[0], m.albedo[1], m.albedo[2]});
            }
        CHECK(roughness.size() >= 5);
        CHECK(colours.size() >= 5);
        for (int n : {10, 100}) {
            const SceneMaterial *p = find_material(s, "phong-" + std::to_string(n));
            const SceneMaterial *q = find_material(s, "phong-norm-" + std::to_string(n));
            CHECK(p && q);
            if (!p || !q) continue;
            CHECK(p->type == SceneMaterial::Type::Phong && q->type == SceneMaterial::Type::PhongNormalized);
            CHECK(p->phong_exponent == n && q->phong_exponent == n);
            CHECK(std::memcmp(p->albedo, q->albedo, sizeof p->albedo) == 0);
            CHECK_EQ(tris_of(s, p->name), 5120);
            CHECK_EQ(tris_of(s, q->name), 5120);
        }
        CHECK(s.lights.size() == 1 && s.lights[0].type == SceneLight::Type::Quad);
        if (!s.lights.empty()) CHECK_NEAR(tri_normal(s, s.lights[0].first_tri).y, -1, 1e-12);
        CHECK_EQ(s.tri_count(), 2 + 2 + 14 * 5120 + 2);
    }

    // Glass: a dielectric sphere of ior 1.5 and a mirror block in the
    // Cornell walls under the Cornell light.
    if (load_shipped(root, "glass", s)) {
        const SceneMaterial *g = find_material(s, "glass"), *m = find_material(s, "mirror");
        CHECK(g && g->type == SceneMaterial::Type::Dielectric && g->ior == 1.5f);
        CHECK(m && m->type == SceneMaterial::Type::Mirror);
        CHECK_EQ(tris_of(s, "glass"), 5120);
        CHECK_EQ(tris_of(s, "mirror"), 10);
        CHECK_EQ(s.tri_count(), 10 + 5120 + 10 + 2);
        double lo[3], hi[3];
        bounds(s, 0, s.tri_count(), lo, hi);
        CHECK(lo[0] == 0 && lo[1] == 0 && lo[2] == 0 && hi[0] == 556 && hi[1] == 548.8f && hi[2] == 559.2f);
    }

    // The white furnace: a closed cube, every face of the one Lambert
    // material of albedo a = 0.5 emitting Le = 1, wound to emit inwards (6
    // quad lights), the eye inside. The expected radiance, Le / (1 - a) = 2,
    // is what docs/scenes.md quotes.
    if (load_shipped(root, "furnace", s)) {
        CHECK_EQ(s.tri_count(), 12);
        CHECK_EQ(s.lights.size(), 6);
        CHECK_EQ(s.materials.size(), 1);
        CHECK(closed_mesh(s, 0, s.tri_count()));
        bool inward = true;
        for (uint32_t t = 0; t < s.tri_count(); t++) {
            const Vec c = vert(s, t, 0), n = tri_normal(s, t);
            if (!(vdot(n, c) < 0)) inward = false;  // the centre is on the normal's side
        }
        CHECK(inward);
        const SceneMaterial &m = s.materials[0];
        CHECK(m.type == SceneMaterial::Type::Lambert);
        for (int k = 0; k < 3; k++) {
            CHECK_NEAR(m.albedo[k], 0.5, 0);
            CHECK_NEAR(m.emission[k], 1, 0);
            CHECK_NEAR(m.emission[k] / (1 - m.albedo[k]), 2, 0);
        }
        bool lights_ok = true;
        for (uint32_t i = 0; i < s.lights.size(); i++)
            lights_ok = lights_ok && s.lights[i].type == SceneLight::Type::Quad && s.lights[i].first_tri == 2 * i &&
                        s.lights[i].tri_count == 2 && s.lights[i].emission[0] == 1;
        CHECK(lights_ok);
        double lo[3], hi[3];
        bounds(s, 0, s.tri_count(), lo, hi);
        for (int k = 0; k < 3; k++) CHECK(lo[k] < s.camera.eye[k] && s.camera.eye[k] < hi[k]);
    }

    // And the Cornell box by the same rule.
    load_shipped(root, "cornell", s);
}

static void test_file_errors()
{
    LoadedScene s = junk_scene();
    const std::string missing = g_tmp + "/no-such.json";
    CHECK_STR(load_scene(missing, s), missing + ": cannot open: No such file or directory");
    CHECK(scene_is_empty(s));
    s = junk_scene();
    const std::string dir = g_tmp + "/adir";
    ::mkdir(dir.c_str(), 0755);
    CHECK_STR(load_scene(dir, s), dir + ": is a directory");
    CHECK(scene_is_empty(s));

    // JSON syntax: line and column of where cJSON stopped.
    EXPECT_ERROR("", "line 1, column 1: JSON syntax error at the end of the file");
    EXPECT_ERROR("{\n  \"camera\": {\n    \"eye\": [1, 2,, 3]\n  }\n}\n",
                 "line 3, column 18: JSON syntax error near \", 3]\"");
    EXPECT_ERROR("{\n  \"name\": \"x\"\n  \"camera\": {}\n}\n",
                 "line 3, column 3: JSON syntax error near \"\"camera\": {}\"");
    EXPECT_ERROR("{\"name\": nan}", "line 1, column 10: JSON syntax error near \"nan}\"");
    EXPECT_ERROR(scene_text("") + " trailing", "line 1, column 83: JSON syntax error near \"trailing\"");
    EXPECT_ERROR(std::string("{\"name\": \"a\0b\"}", 15), "line 1, column 12: NUL byte in the file");
    // Columns count characters, not bytes (the e-acute is 2 bytes); cJSON
    // stops just after the bad key's first character.
    EXPECT_ERROR("{\"name\": \"\xC3\xA9\", x}", "line 1, column 16: JSON syntax error near \"}\"");
    // A UTF-8 byte order mark is skipped.
    LoadedScene b;
    CHECK_STR(load_text("bom.json", "\xEF\xBB\xBF" + scene_text(std::string(kWhite) +
              ", \"shapes\": [{\"type\": \"box\", \"material\": \"white\", \"min\": [0,0,0], \"max\": [1,1,1]}]"), b), "");
    CHECK_EQ(b.tri_count(), 12);
}

static void test_schema_errors()
{
    const std::string box = "{\"type\": \"box\", \"material\": \"white\", \"min\": [0, 0, 0], \"max\": [1, 1, 1]}";
    const std::string ok_shapes = std::string(kWhite) + ", \"shapes\": [" + box + "]";
    {
        LoadedScene s;
        CHECK_STR(load_text("ok.json", scene_text(ok_shapes), s), "");
        CHECK_EQ(s.tri_count(), 12);
    }
    // Unknown keys, with the path, a suggestion or the keys the object takes.
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [" + box + ", " + box + ", " + box +
                            ", {\"type\": \"box\", \"materail\": \"white\", \"min\": [0,0,0], \"max\": [1,1,1]}]"),
                 "/shapes/3/materail: unknown key (did you mean material?)");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"box\", \"material\": \"white\", "
                            "\"min\": [0,0,0], \"max\": [1,1,1], \"colour\": 1}]"),
                 "/shapes/0/colour: unknown key (a box takes type, material, min, max, rotate_y, translate, comment)");
    EXPECT_ERROR(scene_text("\"shape\": []"), "/shape: unknown key (did you mean shapes?)");
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,0], \"target\": [0,0,1], \"up\": [0,1,0], \"fow\": 40}}",
                 "/camera/fow: unknown key (did you mean fov?)");
    // cJSON takes raw control bytes in a string: a key or a material type
    // with a newline, a tab or a DEL still gives a one-line message, each
    // such byte shown as '?' (found by the fuzzer).
    EXPECT_ERROR("{\"camera\": {\"eye\n\n\": [0,0,0]}}",
                 "/camera/eye??: unknown key (the camera takes eye, target, up, fov, aperture, focus_distance, comment)");
    EXPECT_ERROR(scene_text("\"materials\": {\"m\": {\"type\": \"lam\tb\r\x7f\"}}"),
                 "/materials/m/type: unknown material type \"lam?b??\" (expected lambert, mirror, dielectric, ggx, phong, "
                 "phong-normalized)");
    // A key or a name of great length is shortened in the message: its
    // first 60 bytes, "...", and its length.
    EXPECT_ERROR(scene_text(std::string("\"materials\": {\"m\": {\"type\": \"") + std::string(5000, 'x') + "\"}}"),
                 "/materials/m/type: unknown material type \"" + std::string(59, 'x') + "...\" (5002 bytes) "
                 "(expected lambert, mirror, dielectric, ggx, phong, phong-normalized)");
    EXPECT_ERROR("{\"camera\": {\"" + std::string(3000, 'k') + "\": [0,0,0]}}",
                 "/camera/" + std::string(52, 'k') + "... (3008 bytes): unknown key (the camera takes eye, target, up, "
                 "fov, aperture, focus_distance, comment)");
    EXPECT_ERROR(scene_text("\"materials\": {\"m\": {\"type\": \"lambert\", \"albedo\": [1,1,1], \"ior\": 1.5}}"),
                 "/materials/m/ior: unknown key (a lambert material takes type, albedo, emission, comment)");
    EXPECT_ERROR(scene_text("\"materials\": {\"a/b\": {\"type\": \"lambert\", \"albdo\": [1,1,1]}}"),
                 "/materials/a~1b/albdo: unknown key (did you mean albedo?)");
    EXPECT_ERROR(scene_text("\"lights\": [{\"type\": \"point\", \"position\": [0,0,0], \"intensity\": [1,1,1], \"radius\": 1}]"),
                 "/lights/0/radius: unknown key (a point light takes type, position, intensity, comment)");
    EXPECT_ERROR(scene_text("\"name\": \"a\", \"name\": \"b\""), "/name: duplicate key");
    // Missing required keys.
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,0], \"target\": [0,0,1], \"up\": [0,1,0]}}",
                 "/camera/fov: required key missing");
    EXPECT_ERROR("{\"shapes\": []}", "/camera: required key missing");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"box\", \"material\": \"white\", \"min\": [0,0,0]}]"),
                 "/shapes/0/max: required key missing");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"material\": \"white\"}]"),
                 "/shapes/0/type: required key missing");
    EXPECT_ERROR(scene_text("\"materials\": {\"m\": {\"type\": \"ggx\", \"albedo\": [1,1,1]}}"),
                 "/materials/m/roughness: required key missing");
    EXPECT_ERROR(scene_text("\"lights\": [{\"type\": \"sphere\", \"center\": [0,0,0], \"emission\": [1,1,1]}]"),
                 "/lights/0/radius: required key missing");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"quad\", \"material\": \"white\"}]"),
                 "/shapes/0: a quad needs corner, u and v, or vertices");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"quad\", \"material\": \"white\", "
                            "\"corner\": [0,0,0], \"u\": [1,0,0], \"v\": [0,1,0], \"vertices\": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]]}]"),
                 "/shapes/0: give either vertices or corner, u and v, not both");
    // Wrong types and sizes.
    EXPECT_ERROR("[1, 2]", "top level: expected an object, got an array");
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,0], \"target\": [0,0,1], \"up\": [0,1,0], \"fov\": \"40\"}}",
                 "/camera/fov: expected a number, got a string");
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0], \"target\": [0,0,1], \"up\": [0,1,0], \"fov\": 40}}",
                 "/camera/eye: expected an array of 3 numbers, got 2 elements");
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,true], \"target\": [0,0,1], \"up\": [0,1,0], \"fov\": 40}}",
                 "/camera/eye/2: expected a number, got a boolean");
    EXPECT_ERROR(scene_text("\"shapes\": {}"), "/shapes: expected an array, got an object");
    EXPECT_ERROR(scene_text("\"materials\": []"), "/materials: expected an object, got an array");
    EXPECT_ERROR(scene_text("\"render\": {\"spp\": 1.5}"), "/render/spp: expected an integer, got 1.5");
    EXPECT_ERROR(scene_text("\"render\": {\"width\": 0}"), "/render/width: out of range (1..65536): 0");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"triangle\", \"material\": \"white\", "
                            "\"vertices\": [[0,0,0],[1,0,0]]}]"),
                 "/shapes/0/vertices: expected an array of 3 points, got 2 elements");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"cylinder\", \"material\": \"white\"}]"),
                 "/shapes/0/type: unknown shape type \"cylinder\" (expected quad, triangle, box, sphere, mesh)");
    EXPECT_ERROR(scene_text("\"lights\": [{\"type\": \"quads\"}]"),
                 "/lights/0/type: unknown light type \"quads\" (did you mean quad?)");
    EXPECT_ERROR(scene_text("\"materials\": {\"m\": {\"type\": \"lamber\", \"albedo\": [1,1,1]}}"),
                 "/materials/m/type: unknown material type \"lamber\" (did you mean lambert?)");
    EXPECT_ERROR(scene_text("\"materials\": {\"m\": {\"type\": \"lambertian\", \"albedo\": [1,1,1]}}"),
                 "/materials/m/type: unknown material type \"lambertian\" "
                 "(expected lambert, mirror, dielectric, ggx, phong, phong-normalized)");
    EXPECT_ERROR(scene_text("\"version\": 2"), "/version: unsupported version 2 (this loader reads 1)");
    // Non-finite numbers: cJSON reads 1e999 as infinity; 1e39 is finite in
    // double but not in binary32.
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,1e999], \"target\": [0,0,1], \"up\": [0,1,0], \"fov\": 40}}",
                 "/camera/eye/2: not a finite number");
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,0], \"target\": [0,0,1], \"up\": [0,1,0], \"fov\": -1e999}}",
                 "/camera/fov: not a finite number");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"box\", \"material\": \"white\", "
                            "\"min\": [0,0,0], \"max\": [1,1e39,1]}]"),
                 "/shapes/0/max/1: out of binary32 range: 1e+39");
    // Values out of range.
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,0], \"target\": [0,0,1], \"up\": [0,1,0], \"fov\": 180}}",
                 "/camera/fov: out of range (0, 180) degrees: 180");
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,0], \"target\": [0,0,0], \"up\": [0,1,0], \"fov\": 40}}",
                 "/camera/target: equal to the eye");
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,0], \"target\": [0,3,0], \"up\": [0,1,0], \"fov\": 40}}",
                 "/camera/up: parallel to the view direction");
    EXPECT_ERROR("{\"camera\": {\"eye\": [0,0,0], \"target\": [0,0,1], \"up\": [0,1,0], \"fov\": 40, \"aperture\": -1}}",
                 "/camera/aperture: negative: -1");
    EXPECT_ERROR(scene_text("\"materials\": {\"m\": {\"type\": \"lambert\", \"albedo\": [0.5, 1.5, 0.5]}}"),
                 "/materials/m/albedo/1: out of range [0, 1]: 1.5");
    EXPECT_ERROR(scene_text("\"materials\": {\"m\": {\"type\": \"ggx\", \"albedo\": [1,1,1], \"roughness\": 0}}"),
                 "/materials/m/roughness: out of range (0, 1]: 0");
    EXPECT_ERROR(scene_text("\"materials\": {\"m\": {\"type\": \"dielectric\", \"ior\": 0}}"),
                 "/materials/m/ior: not positive: 0");
    EXPECT_ERROR(scene_text("\"materials\": {\"m\": {\"type\": \"lambert\", \"albedo\": [1,1,1], \"emission\": [1,-1,1]}}"),
                 "/materials/m/emission/1: negative: -1");
    EXPECT_ERROR(scene_text("\"materials\": {\"/lights/0\": {\"type\": \"mirror\"}}"),
                 "/materials/~1lights~10: material names beginning with / are reserved for lights");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"box\", \"material\": \"white\", "
                            "\"min\": [0,0,0], \"max\": [1,0,1]}]"),
                 "/shapes/0/max: not greater than min on every axis");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"sphere\", \"material\": \"white\", "
                            "\"center\": [0,0,0], \"radius\": 1, \"subdivision\": 9}]"),
                 "/shapes/0/subdivision: out of range (0..8): 9");
    EXPECT_ERROR(scene_text("\"lights\": [{\"type\": \"quad\", \"corner\": [0,0,0], \"u\": [1,0,0], \"v\": [2,0,0], \"emission\": [1,1,1]}]"),
                 "/lights/0: zero-area light");
    // Material references.
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [" + box +
                            ", {\"type\": \"box\", \"material\": \"whte\", \"min\": [0,0,0], \"max\": [1,1,1]}]"),
                 "/shapes/1/material: unknown material \"whte\" (did you mean white?)");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"box\", \"material\": \"steel\", "
                            "\"min\": [0,0,0], \"max\": [1,1,1]}]"),
                 "/shapes/0/material: unknown material \"steel\"");
    EXPECT_ERROR(scene_text("\"shapes\": [" + box + "]"),
                 "/shapes/0/material: unknown material \"white\" (no materials defined)");
    // Empty and too large.
    EXPECT_ERROR(scene_text(kWhite), "no triangles in the scene");
    EXPECT_ERROR(scene_text("\"lights\": [{\"type\": \"point\", \"position\": [0,0,0], \"intensity\": [1,1,1]}]"),
                 "no triangles in the scene");
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"triangle\", \"material\": \"white\", "
                            "\"vertices\": [[0,0,0],[1,1,1],[2,2,2]]}]"),
                 "no triangles in the scene (1 of zero area dropped)");
    expect_error(scene_text(ok_shapes), "/shapes/0: more than 10 triangles (the limit)", __LINE__, 10);
    expect_error(scene_text(ok_shapes + ", \"lights\": [{\"type\": \"sphere\", \"center\": [0,0,0], "
                            "\"radius\": 1, \"emission\": [1,1,1], \"subdivision\": 0}]"),
                 "/lights/0: more than 31 triangles (the limit)", __LINE__, 31);
    {
        LoadedScene s;
        CHECK_STR(load_text("limit.json", scene_text(ok_shapes), s, 12), "");  // exactly the limit
        CHECK_EQ(s.tri_count(), 12);
    }
}

// Scene with one mesh shape of file `mesh` and extra keys.
static std::string mesh_scene(const std::string &mesh, const std::string &extra = "")
{
    return scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"mesh\", \"material\": \"white\", \"file\": \"" +
                      mesh + "\"" + extra + "}]");
}

static std::string base64(const std::vector<unsigned char> &d)
{
    static const char *abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string r;
    for (size_t i = 0; i < d.size(); i += 3) {
        uint32_t v = (uint32_t)d[i] << 16;
        if (i + 1 < d.size()) v |= (uint32_t)d[i + 1] << 8;
        if (i + 2 < d.size()) v |= d[i + 2];
        r += abc[(v >> 18) & 63];
        r += abc[(v >> 12) & 63];
        r += i + 1 < d.size() ? abc[(v >> 6) & 63] : '=';
        r += i + 2 < d.size() ? abc[v & 63] : '=';
    }
    return r;
}

static void test_meshes()
{
    // OBJ: a quad face (triangulated) and a triangle, 3 triangles.
    write_file(g_tmp + "/quad.obj",
               "# test mesh\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf 1 2 5\n");
    LoadedScene s;
    CHECK_STR(load_text("obj.json", mesh_scene("quad.obj"), s), "");
    CHECK_EQ(s.tri_count(), 3);
    double lo[3], hi[3];
    bounds(s, 0, s.tri_count(), lo, hi);
    CHECK(lo[0] == 0 && lo[1] == 0 && lo[2] == 0 && hi[0] == 1 && hi[1] == 1 && hi[2] == 1);
    CHECK_EQ(s.tri_material[0], 0);
    CHECK_STR(s.name, "obj");

    // Scale, rotate_y (90: exact) and translate: (x, y, z) -> (2z + 1, 2y + 1, -2x + 1).
    write_file(g_tmp + "/tri.obj", "v 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
    CHECK_STR(load_text("objx.json", mesh_scene("tri.obj", ", \"scale\": 2, \"rotate_y\": 90, \"translate\": [1, 1, 1]"), s), "");
    CHECK_EQ(s.tri_count(), 1);
    if (s.tri_count() == 1) {
        const float want[9] = {1, 1, -1, 1, 3, 1, 3, 1, 1};
        for (int i = 0; i < 9; i++) CHECK_NEAR(s.tris[i], want[i], 0);
    }
    // Per-axis scale.
    CHECK_STR(load_text("objs.json", mesh_scene("tri.obj", ", \"scale\": [1, 2, 3]"), s), "");
    if (s.tri_count() == 1) {
        const float want[9] = {1, 0, 0, 0, 2, 0, 0, 0, 3};
        for (int i = 0; i < 9; i++) CHECK_NEAR(s.tris[i], want[i], 0);
    }
    // A mesh in a subdirectory, relative to the scene file.
    ::mkdir((g_tmp + "/sub").c_str(), 0755);
    write_file(g_tmp + "/sub/tri.obj", "v 5 0 0\nv 0 5 0\nv 0 0 5\nf 1 2 3\n");
    write_file(g_tmp + "/sub/scene.json", mesh_scene("tri.obj"));
    CHECK_STR(load_scene(g_tmp + "/sub/scene.json", s), "");
    CHECK(s.tri_count() == 1 && s.tris[0] == 5);

    // PLY (ASCII): a tetrahedron, 4 triangles, one of them degenerate: 3 kept.
    write_file(g_tmp + "/tet.ply",
               "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
               "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
               "0 0 0\n2 0 0\n0 2 0\n0 0 2\n4 0 0\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 0 1 4\n");
    CHECK_STR(load_text("ply.json", mesh_scene("tet.ply"), s), "");
    CHECK_EQ(s.tri_count(), 3);
    CHECK_EQ(s.dropped_degenerate, 1);
    bounds(s, 0, s.tri_count(), lo, hi);
    CHECK(lo[0] == 0 && hi[0] == 2 && hi[1] == 2 && hi[2] == 2);

    // glTF 2.0 with an embedded buffer and a node translation (applied).
    std::vector<unsigned char> buf;
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    buf.resize(sizeof pos);
    std::memcpy(buf.data(), pos, sizeof pos);
    const std::string gltf =
        "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0, \"scenes\": [{\"nodes\": [0]}],"
        " \"nodes\": [{\"mesh\": 0, \"translation\": [10, 20, 30]}],"
        " \"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0}}]}],"
        " \"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC3\","
        " \"min\": [0, 0, 0], \"max\": [1, 1, 0]}],"
        " \"bufferViews\": [{\"buffer\": 0, \"byteOffset\": 0, \"byteLength\": 36}],"
        " \"buffers\": [{\"byteLength\": 36, \"uri\": \"data:application/octet-stream;base64," +
        base64(buf) + "\"}]}";
    write_file(g_tmp + "/tri.gltf", gltf);
    CHECK_STR(load_text("gltf.json", mesh_scene("tri.gltf"), s), "");
    CHECK_EQ(s.tri_count(), 1);
    if (s.tri_count() == 1) {
        bounds(s, 0, 1, lo, hi);
        CHECK(lo[0] == 10 && hi[0] == 11 && lo[1] == 20 && hi[1] == 21 && lo[2] == 30 && hi[2] == 30);
    }

    // Files assimp cannot read: its message is in the error.
    write_file(g_tmp + "/bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
    EXPECT_ERROR(mesh_scene("bad.obj"),
                 "/shapes/0/file: cannot read mesh \"bad.obj\": OBJ: vertex index out of range");
    write_file(g_tmp + "/mesh.xyz", "1 2 3\n");
    EXPECT_ERROR(mesh_scene("mesh.xyz"),
                 "/shapes/0/file: cannot read mesh \"mesh.xyz\": No suitable reader found for the file format of file \"" +
                     g_tmp + "/mesh.xyz\".");
    write_file(g_tmp + "/noface.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "end_header\n0 0 0\n1 0 0\n0 1 0\n");
    LoadedScene e = junk_scene();
    const std::string err = load_text("err.json", mesh_scene("noface.ply"), e);
    CHECK(err.rfind(g_tmp + "/err.json: /shapes/0/file: cannot read mesh \"noface.ply\": ", 0) == 0);
    CHECK(err.size() > (g_tmp + "/err.json: /shapes/0/file: cannot read mesh \"noface.ply\": ").size());
    CHECK(scene_is_empty(e));
    EXPECT_ERROR(mesh_scene("nope.obj"), "/shapes/0/file: cannot open mesh \"nope.obj\": No such file or directory");
    EXPECT_ERROR(mesh_scene("quad.obj", ", \"scale\": [1, 0, 1]"), "/shapes/0/scale: zero scale");
    // A transform that overflows binary32.
    LoadedScene o = junk_scene();
    write_file(g_tmp + "/big.obj", "v 1e30 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
    CHECK_STR(load_text("err.json", mesh_scene("big.obj", ", \"scale\": 1e10"), o),
              g_tmp + "/err.json: /shapes/0: a vertex is out of binary32 range");
    CHECK(scene_is_empty(o));
    // The triangle limit counts the mesh's triangles too.
    expect_error(mesh_scene("quad.obj"), "/shapes/0/file: cannot read mesh \"quad.obj\": more than 2 triangles", __LINE__, 2);
}

// A binary little-endian PLY: 3 vertices (float x, y, z) and one face
// (uchar count, int indices) with the given indices.
static std::string binary_ply(const std::string &vertex_count, const std::vector<int> &face)
{
    std::string b = "ply\nformat binary_little_endian 1.0\ncomment test\nelement vertex " + vertex_count +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n";
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    b.append(reinterpret_cast<const char *>(v), sizeof v);
    b += (char)face.size();
    for (int i : face) b.append(reinterpret_cast<const char *>(&i), 4);
    return b;
}

// Inputs that must be refused with one line, quickly, whatever the reader
// would do with them: lying or truncated PLY files, FIFOs and devices, files
// over the limits (docs/scenes.md, "Bad input").
static void test_bad_input()
{
    const std::string pre = "/shapes/0/file: cannot read mesh ";
    // The good file first, so that the bad ones differ from it only in the lie.
    const std::string good = binary_ply("3", {0, 1, 2});
    write_file(g_tmp + "/good.ply", good);
    LoadedScene s;
    CHECK_STR(load_text("good.json", mesh_scene("good.ply"), s), "");
    CHECK_EQ(s.tri_count(), 1);

    // The same file big-endian (every value's bytes reversed) loads to the
    // same triangle: the check reads the indices in the file's byte order.
    {
        std::string be = binary_ply("3", {0, 1, 2});
        be.replace(be.find("binary_little_endian"), 20, "binary_big_endian");
        const size_t body = be.find("end_header\n") + 11;
        for (size_t k = 0; k < 9; k++) std::reverse(be.begin() + (long)(body + 4 * k), be.begin() + (long)(body + 4 * k + 4));
        for (size_t k = 0; k < 3; k++)
            std::reverse(be.begin() + (long)(body + 37 + 4 * k), be.begin() + (long)(body + 41 + 4 * k));
        write_file(g_tmp + "/be.ply", be);
        LoadedScene b;
        CHECK_STR(load_text("be.json", mesh_scene("be.ply"), b), "");
        CHECK(b.tris == s.tris);
    }

    // Truncated: in the face list (the header's sizes still fit), and in the vertices.
    write_file(g_tmp + "/cut.ply", good.substr(0, good.size() - 3));
    EXPECT_ERROR(mesh_scene("cut.ply"), pre + "\"cut.ply\": PLY body: the file ends in element face, entry 0");
    const size_t header = good.size() - 36 - 13;
    write_file(g_tmp + "/cut2.ply", good.substr(0, header + 20));
    EXPECT_ERROR(mesh_scene("cut2.ply"),
                 pre + "\"cut2.ply\": PLY header: element vertex claims 3 entries, at least 36 bytes, but the file "
                       "has 20 bytes after the header");
    // 500M vertices claimed in a file of about 200 bytes.
    const std::string liar = binary_ply("500000000", {0, 1, 2});
    CHECK(liar.size() < 250);
    write_file(g_tmp + "/liar.ply", liar);
    EXPECT_ERROR(mesh_scene("liar.ply"),
                 pre + "\"liar.ply\": PLY header: element vertex claims 500000000 entries, at least 6000000000 bytes, "
                       "but the file has 49 bytes after the header");
    // A count past any integer type.
    write_file(g_tmp + "/huge.ply", binary_ply("99999999999999999999", {0, 1, 2}));
    EXPECT_ERROR(mesh_scene("huge.ply"),
                 pre + "\"huge.ply\": PLY header: line 4: element count \"99999999999999999999\" is not a count");
    // A face index past the vertices, and a negative one.
    write_file(g_tmp + "/index.ply", binary_ply("3", {0, 1, 3}));
    EXPECT_ERROR(mesh_scene("index.ply"),
                 pre + "\"index.ply\": PLY body: element face, entry 0: vertex index 3 out of range (3 vertices)");
    // A face of no vertices (assimp's triangulation aborts on it).
    write_file(g_tmp + "/empty.ply", binary_ply("3", {}));
    EXPECT_ERROR(mesh_scene("empty.ply"), pre + "\"empty.ply\": PLY body: element face, entry 0: a face without vertices");
    write_file(g_tmp + "/neg.ply", binary_ply("3", {0, -1, 2}));
    EXPECT_ERROR(mesh_scene("neg.ply"),
                 pre + "\"neg.ply\": PLY body: element face, entry 0: vertex index -1 out of range (3 vertices)");
    // No end_header: in a short file, and in a header longer than the bound.
    const std::string open_header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n";
    write_file(g_tmp + "/noend.ply", open_header);
    EXPECT_ERROR(mesh_scene("noend.ply"), pre + "\"noend.ply\": PLY header: no end_header in the file's " +
                                             std::to_string(open_header.size()) + " bytes");
    std::string comments = open_header;
    while (comments.size() < 70000) comments += "comment a header that never ends\n";
    write_file(g_tmp + "/long.ply", comments + "end_header\n");
    EXPECT_ERROR(mesh_scene("long.ply"), pre + "\"long.ply\": PLY header: no end_header in the first 65536 bytes");
    // ASCII: a truncated body, a word for a number, an unknown type, and
    // a header without a format line.
    const std::string ascii_head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    write_file(g_tmp + "/acut.ply", ascii_head + "0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n");
    EXPECT_ERROR(mesh_scene("acut.ply"), pre + "\"acut.ply\": PLY body: the file ends in element face, entry 0");
    // An ASCII entry is one line, as assimp reads it: a line short of
    // values, one with more, an empty line, a CR inside a line, an integer
    // written as a real.
    const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
    const std::pair<std::string, std::string> lines[] = {
        {v3 + "3 0 1\n", "element face, entry 0: the line ends before its values do"},
        {v3 + "3 0 1 2 2\n", "element face, entry 0: more values on the line than the header declares"},
        {"0 0 0\n\n1 0 0\n0 1 0\n3 0 1 2\n", "element vertex, entry 1: an empty line"},
        {"0 0 0\n1 0\r0\n0 1 0\n3 0 1 2\n", "element vertex, entry 1: a control character (0x0d) in the line"},
        {v3 + "3.0 0 1 2\n", "element face, entry 0: \"3.0\" is not an integer"},
        {v3 + "-3 0 1 2\n", "element face, entry 0: \"-3\" is not an integer"},
        {"0 0 0\n1 0x1 0\n0 1 0\n3 0 1 2\n", "element vertex, entry 1: \"0x1\" is not a number"},
    };
    for (const auto &l : lines) {
        write_file(g_tmp + "/aline.ply", ascii_head + l.first);
        expect_error(mesh_scene("aline.ply"), pre + "\"aline.ply\": PLY body: " + l.second, __LINE__);
    }
    // CR LF line ends, and reals in every decimal form, load.
    std::string crlf = ascii_head + "0 0 0\n1.5e0 -0 +0.\n.0 1 0E+0\n3 0 1 2\n";
    for (size_t at = 0; (at = crlf.find('\n', at)) != std::string::npos; at += 2) crlf.insert(at, "\r");
    write_file(g_tmp + "/crlf.ply", crlf);
    CHECK_STR(load_text("crlf.json", mesh_scene("crlf.ply"), s), "");
    CHECK(s.tri_count() == 1 && s.tris[3] == 1.5f);
    write_file(g_tmp + "/aword.ply", ascii_head + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n");
    EXPECT_ERROR(mesh_scene("aword.ply"), pre + "\"aword.ply\": PLY body: element vertex, entry 1: \"zero\" is not a number");
    write_file(g_tmp + "/atype.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty real x\nend_header\n");
    EXPECT_ERROR(mesh_scene("atype.ply"), pre + "\"atype.ply\": PLY header: line 4: unknown type \"real\"");
    // Text from the file in a message is shortened; a control byte in the
    // header is refused (assimp ends lines at CR, NUL and form feed, so a
    // comment could hide an element from this check: raw assimp crashes on
    // this file's second face element).
    write_file(g_tmp + "/akey.ply", "ply\nformat ascii 1.0\nwipe" + std::string(100, 'x') + " 1\nend_header\n");
    EXPECT_ERROR(mesh_scene("akey.ply"),
                 pre + "\"akey.ply\": PLY header: line 3: unknown keyword \"wipexxxxxxxxxxxxxxxxxxxxxxxxxxxx...\"");
    std::string hidden = good;
    hidden.insert(hidden.find("end_header"), "comment x\relement face 50000000\nproperty list uchar int vertex_indices\n");
    write_file(g_tmp + "/hidden.ply", hidden);
    EXPECT_ERROR(mesh_scene("hidden.ply"), pre + "\"hidden.ply\": PLY header: line 10: a control character (0x0d) in the line");
    // A property after an obj_info or a comment line: assimp gives it to no
    // element (and its triangulation then aborts on these files).
    for (const char *line : {"obj_info made by hand\n", "comment y follows\n"}) {
        std::string info = good;
        info.insert(info.find("property float y"), line);
        write_file(g_tmp + "/info.ply", info);
        EXPECT_ERROR(mesh_scene("info.ply"),
                     pre + "\"info.ply\": PLY header: line 7: property after other lines than its element's");
    }
    // An element of another name with entries (assimp then reads the faces
    // as empty and aborts), and a second vertex element.
    std::string other = good;
    other.insert(other.find("element vertex"), "element u 1\nproperty float x\n");
    other.insert(other.find("end_header\n") + 11, std::string(4, '\0'));
    write_file(g_tmp + "/other.ply", other);
    EXPECT_ERROR(mesh_scene("other.ply"), pre + "\"other.ply\": PLY header: element u (1 entries): only vertex, "
                                              "face, edge and material elements are read");
    std::string twice = good;
    twice.insert(twice.find("element face"), "element vertex 0\nproperty float x\n");
    write_file(g_tmp + "/twice.ply", twice);
    EXPECT_ERROR(mesh_scene("twice.ply"), pre + "\"twice.ply\": PLY header: a second element vertex");
    // Assimp reads any file beginning with "ply" in any case as PLY, so the
    // check runs on it too, whatever its name (assimp aborts on this one's
    // face of no vertices).
    for (const char *magic : {"ply \n", "PLY\n", "Ply\t\n"}) {
        std::string named = binary_ply("3", {});
        named.replace(0, 4, magic);
        write_file(g_tmp + "/named.bin", named);
        EXPECT_ERROR(mesh_scene("named.bin"),
                     pre + "\"named.bin\": PLY header: the file does not begin with the line \"ply\"");
    }
    write_file(g_tmp + "/nofmt.ply", "ply\nelement vertex 0\nend_header\n");
    EXPECT_ERROR(mesh_scene("nofmt.ply"), pre + "\"nofmt.ply\": PLY header: no format line");
    // The same ASCII file, whole, loads.
    write_file(g_tmp + "/aok.ply", ascii_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2");
    CHECK_STR(load_text("aok.json", mesh_scene("aok.ply"), s), "");
    CHECK_EQ(s.tri_count(), 1);

    // The files a mesh refers to go through the same reads: a glTF whose
    // buffer is a file beside it loads, and a missing material library of an
    // OBJ is assimp's to skip.
    {
        const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        write_file(g_tmp + "/side.bin", std::string(reinterpret_cast<const char *>(pos), sizeof pos));
        const std::string gltf =
            "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0, \"scenes\": [{\"nodes\": [0]}],"
            " \"nodes\": [{\"mesh\": 0}], \"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0}}]}],"
            " \"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC3\","
            " \"min\": [0, 0, 0], \"max\": [1, 1, 0]}],"
            " \"bufferViews\": [{\"buffer\": 0, \"byteOffset\": 0, \"byteLength\": 36}],"
            " \"buffers\": [{\"byteLength\": 36, \"uri\": \"side.bin\"}]}";
        write_file(g_tmp + "/side.gltf", gltf);
        CHECK_STR(load_text("side.json", mesh_scene("side.gltf"), s), "");
        CHECK_EQ(s.tri_count(), 1);
        write_file(g_tmp + "/nomtl.obj", "mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        CHECK_STR(load_text("nomtl.json", mesh_scene("nomtl.obj"), s), "");
        CHECK_EQ(s.tri_count(), 1);
        // The glTF's buffer as a FIFO.
        ::unlink((g_tmp + "/side.bin").c_str());
        CHECK(::mkfifo((g_tmp + "/side.bin").c_str(), 0600) == 0);
        LoadedScene f = junk_scene();
        const std::string err = load_text("side.json", mesh_scene("side.gltf"), f);
        CHECK_STR(err, g_tmp + "/side.json: " + pre + "\"side.gltf\": \"" + g_tmp + "/side.bin\": not a regular file (a FIFO)");
        CHECK(scene_is_empty(f));
    }

    // FIFOs and devices, as a mesh, as a file a mesh refers to, and as the scene.
    const std::string fifo = g_tmp + "/pipe.ply";
    CHECK(::mkfifo(fifo.c_str(), 0600) == 0);
    EXPECT_ERROR(mesh_scene("pipe.ply"), pre + "\"pipe.ply\": not a regular file (a FIFO)");
    EXPECT_ERROR(mesh_scene("/dev/zero"), pre + "\"/dev/zero\": not a regular file (a character device)");
    const std::string mtl = g_tmp + "/pipe.mtl";
    CHECK(::mkfifo(mtl.c_str(), 0600) == 0);
    write_file(g_tmp + "/withmtl.obj", "mtllib pipe.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_ERROR(mesh_scene("withmtl.obj"), pre + "\"withmtl.obj\": \"" + mtl + "\": not a regular file (a FIFO)");
    LoadedScene e = junk_scene();
    CHECK_STR(load_scene(fifo, e), fifo + ": not a regular file (a FIFO)");
    CHECK(scene_is_empty(e));
    e = junk_scene();
    CHECK_STR(load_scene("/dev/zero", e), "/dev/zero: not a regular file (a character device)");
    CHECK(scene_is_empty(e));

    // Files over the limits (sparse, so nothing is written).
    const std::string big = g_tmp + "/big.json";
    write_file(big, "");
    CHECK(::truncate(big.c_str(), (off_t)(64ull << 20) + 1) == 0);
    e = junk_scene();
    CHECK_STR(load_scene(big, e), big + ": larger than the limit of 67108864 bytes (67108865 bytes)");
    CHECK(scene_is_empty(e));
    write_file(g_tmp + "/big.obj", "");
    CHECK(::truncate((g_tmp + "/big.obj").c_str(), (off_t)(1ull << 30) + 1) == 0);
    EXPECT_ERROR(mesh_scene("big.obj"), pre + "\"big.obj\": larger than the limit of 1073741824 bytes (1073741825 bytes)");
    ::unlink(big.c_str());
    ::unlink((g_tmp + "/big.obj").c_str());
}

// The words of a line, split at spaces.
static std::vector<std::string> split_words(const std::string &line)
{
    std::vector<std::string> t;
    size_t i = 0;
    while (i < line.size()) {
        const size_t j = line.find(' ', i);
        const size_t end = j == std::string::npos ? line.size() : j;
        if (end > i) t.push_back(line.substr(i, end - i));
        i = end + 1;
    }
    return t;
}

// The bunny as an ASCII PLY, from its binary file (whose layout the header
// gives: float x, y, z per vertex; uchar count, int indices per face).
static std::string ascii_bunny(const std::string &binary)
{
    const size_t body = binary.find("end_header\n") + 11;
    std::string head = binary.substr(0, body);
    head.replace(head.find("binary_little_endian"), 20, "ascii");
    std::string out = head;
    size_t p = body;
    char line[128];
    for (int v = 0; v < 1839; v++, p += 12) {
        float x[3];
        std::memcpy(x, binary.data() + p, 12);
        std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", x[0], x[1], x[2]);
        out += line;
    }
    for (int f = 0; f < 3674 && p < binary.size(); f++) {
        const unsigned n = (unsigned char)binary[p++];
        out += std::to_string(n);
        for (unsigned k = 0; k < n; k++, p += 4) {
            int32_t i;
            std::memcpy(&i, binary.data() + p, 4);
            out += " " + std::to_string(i);
        }
        out += "\n";
    }
    return out;
}

// The shipped bunny, as a binary and as an ASCII PLY: cut at 200 points
// (every cut is refused: each entry must be whole), and 400 times changed
// by a fixed pseudo-random sequence (a byte flipped, 1 to 8 bytes removed
// or inserted; half of the changes in the header): each changed file either
// loads or is refused with one line naming the scene, and none crashes or
// hangs the reader (a face of no vertices, made by a removal, once did).
static void test_mutated_ply(const std::string &root)
{
    std::string binary;
    {
        FILE *f = std::fopen((root + "scenes/meshes/bunny.ply").c_str(), "rb");
        CHECK(f != nullptr);
        if (!f) return;
        char buf[4096];
        for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) binary.append(buf, n);
        std::fclose(f);
    }
    const std::string scene = g_tmp + "/mut.json", mesh = g_tmp + "/mut.ply";
    write_file(scene, mesh_scene("mut.ply"));
    const std::string head = scene + ": /shapes/0/file: cannot read mesh \"mut.ply\": ";
    uint32_t r = 12345;
    auto next = [&r]() {
        r = r * 1664525u + 1013904223u;
        return r >> 8;
    };
    const std::string both[2] = {binary, ascii_bunny(binary)};
    for (const std::string &bunny : both) {
        LoadedScene s;
        write_file(mesh, bunny);
        CHECK_STR(load_scene(scene, s), "");
        CHECK_EQ(s.tri_count() + s.dropped_degenerate, 3674);
        unsigned cut_refused = 0, one_line = 0, loaded = 0;
        for (unsigned k = 0; k < 200; k++) {
            write_file(mesh, bunny.substr(0, (size_t)((uint64_t)bunny.size() * k / 200)));
            const std::string e = load_scene(scene, s);
            cut_refused += e.rfind(head, 0) == 0 && e.find('\n') == std::string::npos;
        }
        for (unsigned k = 0; k < 400; k++) {
            std::string m = bunny;
            const size_t at = k % 2 ? next() % 300 : next() % m.size();
            const unsigned n = 1 + next() % 8;
            switch (k % 3) {
            case 0: m[at] = (char)(m[at] ^ (1 + next() % 255)); break;
            case 1: m.erase(at, n); break;
            default:
                for (unsigned j = 0; j < n; j++) m.insert(m.begin() + (long)at, (char)next());
            }
            write_file(mesh, m);
            const std::string e = load_scene(scene, s);
            loaded += e.empty();
            one_line += e.empty() || (e.rfind(scene + ": ", 0) == 0 && e.find('\n') == std::string::npos);
        }
        std::printf("  mutated bunny (%s): %u of 200 cuts refused, %u of 400 changed files loaded, "
                    "%u one-line or loaded\n", &bunny == &both[0] ? "binary" : "ascii", cut_refused, loaded,
                    one_line);
        // The ASCII file's last cut may fall after the last index's digits:
        // whole, then, and rightly loaded.
        CHECK(cut_refused >= 199);
        CHECK_EQ(one_line, 400);
        CHECK(loaded > 0 && loaded < 400);
    }
}

// 600 PLY headers made by changing a good one (a word replaced by one of
// the format's words or a number, a line of such words inserted, a line
// removed or repeated; a fixed pseudo-random sequence), over a body of 4
// vertices and 2 faces in ASCII or binary: each loads or is refused with one
// line naming the scene, and none crashes the reader (a comment or an
// obj_info line among an element's properties once made assimp abort).
static void test_mutated_ply_headers()
{
    static const char *const words[] = {
        "element", "property", "list", "uchar", "int", "float", "double", "char", "ushort", "uint",
        "short", "vertex", "face", "tristrips", "edge", "material", "x", "y", "z", "nx",
        "vertex_indices", "vertex_index", "red", "0", "1", "3", "7", "255", "-1", "comment",
        "obj_info", "end_header", "format", "ascii", "binary_little_endian", "binary_big_endian", "1.0",
        "texcoord", "u", "v"};
    const size_t nwords = sizeof words / sizeof words[0];
    const std::string scene = g_tmp + "/hdr.json", mesh = g_tmp + "/hdr.ply";
    write_file(scene, mesh_scene("hdr.ply"));
    static const char *const formats[] = {"ascii", "binary_little_endian", "binary_big_endian"};
    uint32_t r = 2024;
    auto next = [&r]() {
        r = r * 1664525u + 1013904223u;
        return r >> 8;
    };
    unsigned loaded = 0, one_line = 0;
    const unsigned n = 600;
    for (unsigned k = 0; k < n; k++) {
        const unsigned f = k % 3;
        std::vector<std::string> lines = {"format " + std::string(formats[f]) + " 1.0", "element vertex 4",
                                          "property float x", "property float y", "property float z",
                                          "element face 2", "property list uchar int vertex_indices"};
        for (unsigned c = 0, changes = 1 + next() % 3; c < changes; c++) {
            const size_t i = next() % lines.size();
            switch (next() % 4) {
            case 0: {
                std::vector<std::string> t = split_words(lines[i]);
                if (!t.empty()) t[next() % t.size()] = words[next() % nwords];
                lines[i].clear();
                for (const std::string &w : t) lines[i] += (lines[i].empty() ? "" : " ") + w;
                break;
            }
            case 1: {
                std::string l;
                for (unsigned w = 0, nw = 1 + next() % 5; w < nw; w++) l += (w ? " " : "") + std::string(words[next() % nwords]);
                lines.insert(lines.begin() + (long)i, l);
                break;
            }
            case 2:
                if (lines.size() > 2) lines.erase(lines.begin() + (long)i);
                break;
            default: lines.insert(lines.begin() + (long)i, lines[next() % lines.size()]);
            }
        }
        std::string text = "ply\n";
        for (const std::string &l : lines) text += l + "\n";
        text += "end_header\n";
        if (f == 0) {
            text += "0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n";
        } else {
            const float v[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
            const int32_t idx[6] = {0, 1, 2, 1, 3, 2};
            auto put = [&](const void *p4) {
                char b[4];
                std::memcpy(b, p4, 4);
                if (f == 2) std::reverse(b, b + 4);
                text.append(b, 4);
            };
            for (float x : v) put(&x);
            for (int face = 0; face < 2; face++) {
                text += (char)3;
                for (int j = 0; j < 3; j++) put(&idx[3 * face + j]);
            }
        }
        write_file(mesh, text);
        LoadedScene s;
        const std::string e = load_scene(scene, s);
        loaded += e.empty();
        one_line += e.empty() || (e.rfind(scene + ": ", 0) == 0 && e.find('\n') == std::string::npos);
    }
    std::printf("  mutated PLY headers: %u of %u loaded, %u one-line or loaded\n", loaded, n, one_line);
    CHECK_EQ(one_line, n);
    CHECK(loaded > 0 && loaded < n);
}

// A grid of n x n quads as an OBJ file: (n + 1)^2 vertices, 2 n^2 triangles.
static std::string grid_obj(int n)
{
    std::string o;
    char line[96];
    for (int i = 0; i <= n; i++)
        for (int j = 0; j <= n; j++) {
            std::snprintf(line, sizeof line, "v %d %d %d\n", i, j, (i * j) % 5);
            o += line;
        }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            const int a = i * (n + 1) + j + 1;
            std::snprintf(line, sizeof line, "f %d %d %d\nf %d %d %d\n", a, a + 1, a + n + 2, a, a + n + 2, a + n + 1);
            o += line;
        }
    return o;
}

// The mesh reader runs in a child process under limits, so a file that
// makes it allocate without bound or run long ends in one line, whatever
// the format: an OFF file claiming 3e9 vertices in 30 bytes (36 GB to
// assimp) under the default limits; a real mesh under a memory limit it
// does not fit and a CPU limit it cannot meet.
// The loader's message for a mesh reader that ran out of its memory limit.
// Under AddressSanitizer (the sanitizers suite) a failed allocation is not a
// std::bad_alloc: ASan's operator new reports it and aborts, so the reader
// dies of SIGABRT instead.
static std::string out_of_memory(uint64_t limit)
{
#ifdef __SANITIZE_ADDRESS__
    (void)limit;
    return "the mesh reader crashed (signal 6, Aborted)";
#else
    return "the mesh reader ran out of its memory limit of " + std::to_string(limit) + " bytes";
#endif
}

static void test_mesh_reader_limits()
{
    const std::string pre = "/shapes/0/file: cannot read mesh ";
    write_file(g_tmp + "/liar.off", "OFF\n3000000000 1 0\n0 0 0\n");
    auto t0 = std::chrono::steady_clock::now();
    EXPECT_ERROR(mesh_scene("liar.off"), pre + "\"liar.off\": " + out_of_memory(8589934592ull));
    const double liar_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  OFF claiming 3e9 vertices: refused in %.3f s\n", liar_s);
    CHECK(liar_s < 10);

    write_file(g_tmp + "/grid.obj", grid_obj(300));
    LoadedScene s;
    CHECK_STR(load_text("grid.json", mesh_scene("grid.obj"), s), "");
    CHECK_EQ(s.tri_count(), 2 * 300 * 300);
    rtsim::MeshReaderLimits small;
    small.memory_bytes = 16u << 20;
    s = junk_scene();
    CHECK_STR(load_scene(g_tmp + "/grid.json", s, rtsim::kSceneMaxTris, small),
              g_tmp + "/grid.json: " + pre + "\"grid.obj\": " + out_of_memory(16u << 20));
    CHECK(scene_is_empty(s));

    // 2.9 M triangles take assimp about 4 s of CPU here; 1 s is allowed.
    write_file(g_tmp + "/grid.obj", grid_obj(1200));
    rtsim::MeshReaderLimits quick;
    quick.cpu_seconds = 1;
    t0 = std::chrono::steady_clock::now();
    s = junk_scene();
    CHECK_STR(load_scene(g_tmp + "/grid.json", s, rtsim::kSceneMaxTris, quick),
              g_tmp + "/grid.json: " + pre + "\"grid.obj\": the mesh reader used up its 1 s of CPU time");
    const double cpu_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  2.9 M triangles under a 1 s CPU limit: stopped after %.2f s\n", cpu_s);
    CHECK(cpu_s < 10);
    CHECK(scene_is_empty(s));
    ::unlink((g_tmp + "/grid.obj").c_str());
}

static void test_degenerate()
{
    // Repeated vertices, exactly collinear points with exact differences,
    // collinear points whose differences round (the float cross product is
    // not zero, the exact test catches them), and a triangle too small for
    // the accelerator's binary32 cross product (flushed to zero): all dropped
    // and counted. A thin but real triangle is kept.
    float a = 0, b = 0, c = 0;
    bool found = false;
    // Points (x, 3x, 0): exactly on a line; find x values whose differences
    // round in binary32 so that the rounded cross product is not zero.
    for (int i = 1; i < 1000 && !found; i++) {
        a = std::ldexp((float)(2 * i + 1), -30);    // 3a exact (few bits)
        b = 1.5f + std::ldexp((float)i, -18);       // 3b exact
        c = 7.25f;
        const float t[9] = {a, 3 * a, 0, b, 3 * b, 0, c, 3 * c, 0};
        found = !rtsim::scene_geom::zero_area_guard(t) && rtsim::scene_geom::zero_area_exact(t);
    }
    CHECK(found);
    auto tri = [](const std::string &v) {
        return "{\"type\": \"triangle\", \"material\": \"white\", \"vertices\": " + v + "}";
    };
    const std::string collinear_rounded = "[[" + f2s(a) + ", " + f2s(3 * a) + ", 0], [" + f2s(b) + ", " +
                                          f2s(3 * b) + ", 0], [" + f2s(c) + ", " + f2s(3 * c) + ", 0]]";
    const std::string shapes =
        tri("[[1,2,3],[1,2,3],[4,5,6]]") + ", " + tri("[[0,0,0],[1,1,1],[2,2,2]]") + ", " +
        tri(collinear_rounded) + ", " + tri("[[0,0,0],[1e-30,0,0],[0,1e-30,0]]") + ", " +
        tri("[[0,0,0],[1,0,0],[2,9.5367431640625e-07,0]]") + ", " +
        "{\"type\": \"quad\", \"material\": \"white\", \"vertices\": [[0,0,0],[1,0,0],[2,0,0],[0,1,0]]}";
    LoadedScene s;
    CHECK_STR(load_text("degen.json", scene_text(std::string(kWhite) + ", \"shapes\": [" + shapes + "]"), s), "");
    // Kept: the thin triangle and the second half of the quad (0, 2, 3).
    CHECK_EQ(s.tri_count(), 2);
    CHECK_EQ(s.dropped_degenerate, 5);
    if (s.tri_count() == 2) {
        CHECK_NEAR(s.tris[7], 9.5367431640625e-07, 0);
        CHECK(s.tris[9 + 3] == 2 && s.tris[9 + 7] == 1);
    }
    // The exact test itself.
    const float rep[9] = {1, 2, 3, 1, 2, 3, 4, 5, 6};
    const float ok[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const float tiny[9] = {0, 0, 0, 1e-30f, 0, 0, 0, 1e-30f, 0};
    CHECK(rtsim::scene_geom::zero_area_exact(rep));
    CHECK(!rtsim::scene_geom::zero_area_exact(ok));
    CHECK(!rtsim::scene_geom::zero_area_exact(tiny));  // real area, only too small for binary32
    CHECK(rtsim::scene_geom::zero_area_guard(tiny));
    CHECK(!rtsim::scene_geom::zero_area_guard(ok));
    // Huge coordinates: the exact products do not overflow.
    const float huge_line[9] = {-3e38f, -3e38f, 0, 0, 0, 0, 3e38f, 3e38f, 0};
    const float huge_tri[9] = {-3e38f, 0, 0, 3e38f, 0, 0, 0, 3e38f, 0};
    CHECK(rtsim::scene_geom::zero_area_exact(huge_line));
    CHECK(!rtsim::scene_geom::zero_area_exact(huge_tri));
}

static void test_boxes()
{
    // rotate_y 90 about the centre (1, 0.5, 2), then translate (10, 0, 0):
    // x in [-1, 3] + 10, z in [1, 3], all exact.
    LoadedScene s;
    CHECK_STR(load_text("box.json", scene_text(std::string(kWhite) +
              ", \"shapes\": [{\"type\": \"box\", \"material\": \"white\", \"min\": [0, 0, 0], \"max\": [2, 1, 4], "
              "\"rotate_y\": 90, \"translate\": [10, 0, 0]}]"), s), "");
    CHECK_EQ(s.tri_count(), 12);
    double lo[3], hi[3];
    bounds(s, 0, s.tri_count(), lo, hi);
    CHECK(lo[0] == 9 && hi[0] == 13 && lo[1] == 0 && hi[1] == 1 && lo[2] == 1 && hi[2] == 3);
    CHECK(closed_mesh(s, 0, 12));
    // Every face outward; the +z face's centre (1, 0.5, 4) turns to +x: (3, 0.5, 2) + (10, 0, 0).
    const Vec centre{11, 0.5, 2};
    bool outward = true, found_px = false;
    for (uint32_t t = 0; t < 12; t++) {
        Vec n = tri_normal(s, t);
        Vec m = {(vert(s, t, 0).x + vert(s, t, 1).x + vert(s, t, 2).x) / 3,
                 (vert(s, t, 0).y + vert(s, t, 1).y + vert(s, t, 2).y) / 3,
                 (vert(s, t, 0).z + vert(s, t, 1).z + vert(s, t, 2).z) / 3};
        if (vdot(n, vsub(m, centre)) <= 0) outward = false;
        if (n.x > 0.999) found_px = true;
    }
    CHECK(outward);
    CHECK(found_px);

    // 30 degrees: each corner where the rotation puts it; still closed.
    CHECK_STR(load_text("box30.json", scene_text(std::string(kWhite) +
              ", \"shapes\": [{\"type\": \"box\", \"material\": \"white\", \"min\": [-1, 0, -2], \"max\": [1, 3, 2], "
              "\"rotate_y\": 30}]"), s), "");
    CHECK_EQ(s.tri_count(), 12);
    CHECK(closed_mesh(s, 0, 12));
    const double sn = 0.5, cs = std::sqrt(3.0) / 2;
    std::set<std::pair<long, long>> want, got;
    for (int k = 0; k < 4; k++) {
        const double x = (k & 1) ? 1 : -1, z = (k & 2) ? 2 : -2;
        want.insert({std::lround(1e4 * (cs * x + sn * z)), std::lround(1e4 * (-sn * x + cs * z))});
    }
    for (uint32_t t = 0; t < 12; t++)
        for (int j = 0; j < 3; j++) got.insert({std::lround(1e4 * vert(s, t, j).x), std::lround(1e4 * vert(s, t, j).z)});
    CHECK(want == got);
    // The loader's own helper agrees: +z turns towards +x.
    double s90, c90;
    rtsim::scene_geom::sincos_deg(-270, s90, c90);
    CHECK(s90 == 1 && c90 == 0);
    rtsim::scene_geom::V3 r = rtsim::scene_geom::rotate_y({0, 0, 1}, s90, c90, {0, 0, 0});
    CHECK(r.x == 1 && r.y == 0 && r.z == 0);
}

static void test_spheres()
{
    LoadedScene s;
    CHECK_STR(load_text("sph.json", scene_text(std::string(kWhite) +
              ", \"shapes\": [{\"type\": \"triangle\", \"material\": \"white\", \"vertices\": [[0,0,0],[1,0,0],[0,1,0]]}]"
              ", \"lights\": [{\"type\": \"sphere\", \"center\": [1, 2, 3], \"radius\": 0.5, \"emission\": [4, 5, 6]},"
              " {\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 2, \"emission\": [1, 1, 1], \"subdivision\": 0}]"), s), "");
    CHECK_EQ(s.lights.size(), 2);
    CHECK_EQ(s.tri_count(), 1 + 1280 + 20);
    if (s.lights.size() != 2) return;
    const SceneLight &l = s.lights[0];
    CHECK(l.type == SceneLight::Type::Sphere);
    CHECK(l.center[0] == 1 && l.center[1] == 2 && l.center[2] == 3 && l.radius == 0.5f);
    CHECK(l.emission[0] == 4 && l.emission[1] == 5 && l.emission[2] == 6);
    CHECK_EQ(l.first_tri, 1);
    CHECK_EQ(l.tri_count, 1280);  // 20 * 4^3, subdivision 3 by default
    CHECK(closed_mesh(s, l.first_tri, l.first_tri + l.tri_count));
    double max_err = 0;
    bool outward = true;
    for (uint32_t t = l.first_tri; t < l.first_tri + l.tri_count; t++) {
        for (int j = 0; j < 3; j++) {
            Vec d = vsub(vert(s, t, j), Vec{1, 2, 3});
            max_err = std::fmax(max_err, std::fabs(std::sqrt(vdot(d, d)) - 0.5));
        }
        Vec d = vsub(vert(s, t, 0), Vec{1, 2, 3});
        if (vdot(tri_normal(s, t), d) <= 0) outward = false;
    }
    CHECK(max_err < 1e-6);
    CHECK(outward);
    CHECK_STR(s.materials[s.tri_material[l.first_tri]].name, "/lights/0");
    CHECK_NEAR(s.materials[s.tri_material[l.first_tri]].emission[1], 5, 0);
    const SceneLight &l2 = s.lights[1];
    CHECK_EQ(l2.first_tri, 1281);
    CHECK_EQ(l2.tri_count, 20);
    CHECK(closed_mesh(s, l2.first_tri, l2.first_tri + 20));
    CHECK_STR(s.materials[s.tri_material[1281]].name, "/lights/1");
    // Levels 0..5 are closed with 20 * 4^level triangles; a sphere shape too.
    for (unsigned level = 0; level <= 5; level++) {
        std::vector<rtsim::scene_geom::V3> v;
        std::vector<uint32_t> idx;
        rtsim::scene_geom::icosphere(level, v, idx);
        CHECK_EQ(idx.size(), 3u * 20u << (2 * level));
        CHECK_EQ(v.size(), 10u * (1u << (2 * level)) + 2);  // Euler: V = T/2 + 2
    }
    CHECK_STR(load_text("sphs.json", scene_text(std::string(kWhite) +
              ", \"shapes\": [{\"type\": \"sphere\", \"material\": \"white\", \"center\": [0, 0, 0], \"radius\": 100, \"subdivision\": 2}]"), s), "");
    CHECK_EQ(s.tri_count(), 320);
    CHECK(closed_mesh(s, 0, 320));
    CHECK(s.lights.empty());
}

static void test_quads_and_lights()
{
    // corner (1, 2, 3), u (2, 0, 0), v (0, 0, -1): u x v = (0, 2, 0), normal +y.
    LoadedScene s;
    CHECK_STR(load_text("quad.json", scene_text(std::string(kWhite) +
              ", \"shapes\": [{\"type\": \"quad\", \"material\": \"white\", \"corner\": [1, 2, 3], \"u\": [2, 0, 0], \"v\": [0, 0, -1]},"
              " {\"type\": \"quad\", \"material\": \"white\", \"vertices\": [[0,0,0],[0,1,0],[0,1,1],[0,0,1]]}]"
              ", \"lights\": [{\"type\": \"quad\", \"corner\": [0, 5, 0], \"u\": [0, 0, 1], \"v\": [1, 0, 0], \"emission\": [2, 2, 2]},"
              " {\"type\": \"triangle\", \"vertices\": [[0,0,9],[1,0,9],[0,1,9]], \"emission\": [3, 3, 3]},"
              " {\"type\": \"point\", \"position\": [1, 2, 3], \"intensity\": [10, 20, 30]}]"), s), "");
    CHECK_EQ(s.tri_count(), 2 + 2 + 2 + 1);
    if (s.tri_count() != 7) return;
    for (uint32_t t = 0; t < 2; t++) CHECK_NEAR(tri_normal(s, t).y, 1, 1e-12);
    // The two halves cover the parallelogram: corner, corner+u, corner+u+v, corner+v.
    std::set<std::tuple<float, float, float>> corners;
    for (uint32_t t = 0; t < 2; t++)
        for (int j = 0; j < 3; j++) corners.insert({(float)vert(s, t, j).x, (float)vert(s, t, j).y, (float)vert(s, t, j).z});
    std::set<std::tuple<float, float, float>> want = {{1, 2, 3}, {3, 2, 3}, {3, 2, 2}, {1, 2, 2}};
    CHECK(corners == want);
    // Split along corner .. corner+u+v, shared by both halves.
    CHECK(vert(s, 0, 0).x == 1 && vert(s, 0, 2).x == 3 && vert(s, 1, 0).x == 1 && vert(s, 1, 1).x == 3 &&
          vert(s, 0, 2).z == 2 && vert(s, 1, 1).z == 2);
    // By vertices: (p0, p1, p2), (p0, p2, p3); here (p1 - p0) x (p2 - p0) = (0, 1, 0) x (0, 1, 1) = +x.
    for (uint32_t t = 2; t < 4; t++) CHECK_NEAR(tri_normal(s, t).x, 1, 1e-12);
    CHECK(vert(s, 3, 2).z == 1 && vert(s, 3, 2).y == 0);

    CHECK_EQ(s.lights.size(), 3);
    if (s.lights.size() != 3) return;
    const SceneLight &q = s.lights[0], &tr = s.lights[1], &pt = s.lights[2];
    CHECK(q.type == SceneLight::Type::Quad && q.first_tri == 4 && q.tri_count == 2);
    CHECK(q.p[0][1] == 5 && q.p[1][2] == 1 && q.p[2][0] == 1);
    for (uint32_t t = 4; t < 6; t++) CHECK_NEAR(tri_normal(s, t).y, 1, 1e-12);  // u x v = (0, 0, 1) x (1, 0, 0) = +y
    CHECK(tr.type == SceneLight::Type::Triangle && tr.first_tri == 6 && tr.tri_count == 1);
    CHECK(tr.p[1][0] == 1 && tr.p[2][1] == 1 && tr.emission[0] == 3);
    CHECK_NEAR(tri_normal(s, 6).z, 1, 0);
    CHECK(pt.type == SceneLight::Type::Point && pt.tri_count == 0);
    CHECK(pt.position[2] == 3 && pt.intensity[0] == 10 && pt.intensity[2] == 30);
    CHECK_EQ(s.materials.size(), 3);  // white, /lights/0, /lights/1 (points have none)
    CHECK_STR(s.materials[s.tri_material[4]].name, "/lights/0");
    CHECK_STR(s.materials[s.tri_material[6]].name, "/lights/1");
    CHECK_STR(rtsim::scene_light_type_name(q.type), "quad");

    // Shapes of an emissive material are lights too: a quad by corner/u/v
    // gives one quad light, a box 12 triangle lights.
    CHECK_STR(load_text("emit.json", scene_text(
              "\"materials\": {\"lamp\": {\"type\": \"lambert\", \"albedo\": [0.1, 0.1, 0.1], \"emission\": [7, 8, 9]},"
              " \"white\": {\"type\": \"lambert\", \"albedo\": [0.5, 0.5, 0.5]}},"
              " \"shapes\": [{\"type\": \"box\", \"material\": \"white\", \"min\": [0,0,0], \"max\": [1,1,1]},"
              " {\"type\": \"quad\", \"material\": \"lamp\", \"corner\": [0, 3, 0], \"u\": [1, 0, 0], \"v\": [0, 0, 1]},"
              " {\"type\": \"box\", \"material\": \"lamp\", \"min\": [5,5,5], \"max\": [6,6,6]}],"
              " \"lights\": [{\"type\": \"point\", \"position\": [0, 0, 0], \"intensity\": [1, 1, 1]}]"), s), "");
    CHECK_EQ(s.tri_count(), 12 + 2 + 12);
    CHECK_EQ(s.lights.size(), 1 + 1 + 12);
    if (s.lights.size() == 14) {
        CHECK(s.lights[0].type == SceneLight::Type::Point);
        CHECK(s.lights[1].type == SceneLight::Type::Quad && s.lights[1].first_tri == 12 && s.lights[1].tri_count == 2);
        CHECK(s.lights[1].emission[2] == 9);
        bool tris_ok = true;
        for (uint32_t i = 0; i < 12; i++) {
            const SceneLight &l = s.lights[2 + i];
            if (l.type != SceneLight::Type::Triangle || l.first_tri != 14 + i || l.tri_count != 1 ||
                std::memcmp(l.p, &s.tris[9 * (size_t)(14 + i)], sizeof l.p) != 0 || l.emission[0] != 7)
                tris_ok = false;
        }
        CHECK(tris_ok);
    }
    CHECK_EQ(s.materials.size(), 2);
}

static void test_fields()
{
    // Every material type and its fields; camera and render options; defaults.
    LoadedScene s;
    CHECK_STR(load_text("fields.json",
              "{\"name\": \"test scene\", \"version\": 1, \"comment\": \"c\","
              " \"camera\": {\"eye\": [0, 1, 2], \"target\": [0, 1, 0], \"up\": [0, 2, 0], \"fov\": 55.5,"
              " \"aperture\": 0.25, \"focus_distance\": 3, \"comment\": \"thin lens\"},"
              " \"render\": {\"width\": 320, \"height\": 200, \"spp\": 8},"
              " \"materials\": {"
              " \"l\": {\"type\": \"lambert\", \"albedo\": [0.1, 0.2, 0.3], \"emission\": [0, 0, 0]},"
              " \"m\": {\"type\": \"mirror\"},"
              " \"m2\": {\"type\": \"mirror\", \"albedo\": [0.9, 0.8, 0.7]},"
              " \"d\": {\"type\": \"dielectric\", \"ior\": 1.5},"
              " \"g\": {\"type\": \"ggx\", \"albedo\": [1, 0.8, 0.5], \"roughness\": 0.3},"
              " \"p\": {\"type\": \"phong\", \"albedo\": [0.5, 0.5, 0.5], \"exponent\": 20},"
              " \"pn\": {\"type\": \"phong-normalized\", \"albedo\": [0.4, 0.4, 0.4], \"exponent\": 100, \"comment\": \"x\"}},"
              " \"shapes\": [{\"type\": \"triangle\", \"material\": \"pn\", \"vertices\": [[0,0,0],[1,0,0],[0,1,0]]}]}", s), "");
    CHECK_STR(s.name, "test scene");
    CHECK(s.camera.eye[2] == 2 && s.camera.target[2] == 0 && s.camera.up[1] == 2);
    CHECK_NEAR(s.camera.fov_y_deg, 55.5, 0);
    CHECK_NEAR(s.camera.aperture, 0.25, 0);
    CHECK_NEAR(s.camera.focus_distance, 3, 0);
    CHECK(s.width == 320 && s.height == 200 && s.spp == 8);
    CHECK_EQ(s.materials.size(), 7);
    if (s.materials.size() == 7) {
        const SceneMaterial *m = s.materials.data();
        CHECK(m[0].type == SceneMaterial::Type::Lambert && m[0].albedo[2] == 0.3f && m[0].ior == 1);
        CHECK(m[1].type == SceneMaterial::Type::Mirror && m[1].albedo[0] == 1 && m[1].albedo[2] == 1);
        CHECK(m[2].albedo[0] == 0.9f && m[2].albedo[2] == 0.7f);
        CHECK(m[3].type == SceneMaterial::Type::Dielectric && m[3].ior == 1.5f && m[3].albedo[1] == 1);
        CHECK(m[4].type == SceneMaterial::Type::GGX && m[4].roughness == 0.3f && m[4].albedo[2] == 0.5f);
        CHECK(m[5].type == SceneMaterial::Type::Phong && m[5].phong_exponent == 20);
        CHECK(m[6].type == SceneMaterial::Type::PhongNormalized && m[6].phong_exponent == 100);
        CHECK_STR(m[6].name, "pn");
        CHECK_STR(rtsim::scene_material_type_name(m[6].type), "phong-normalized");
        CHECK_EQ(s.tri_material[0], 6);
    }
    // Defaults: no render section, pinhole, focus at the target, name from the file.
    CHECK_STR(load_text("defaults.scene.json", scene_text(std::string(kWhite) +
              ", \"shapes\": [{\"type\": \"triangle\", \"material\": \"white\", \"vertices\": [[0,0,0],[1,0,0],[0,1,0]]}]"), s), "");
    CHECK_STR(s.name, "defaults.scene");
    CHECK(s.width == 0 && s.height == 0 && s.spp == 0);
    CHECK(s.camera.aperture == 0 && s.camera.focus_distance == 10);
}

static int remove_entry(const char *path, const struct stat *, int, struct FTW *)
{
    ::remove(path);
    return 0;
}

// The domain in which kept triangles are hit and shaded (rt_scene_loader.h:
// kSceneMaxEdge = 2^31 along an axis, kSceneMaxCoord = 2^53): the bounds
// themselves load, the next binary32 beyond each is refused with one line
// naming the shape, the triangle, the vertex or edge, the axis and the limit.
static void test_domain()
{
    const std::string shape = "{\"type\": \"triangle\", \"material\": \"white\", \"vertices\": ";
    const std::string edge_why = ", above the limit of 2^31 = 2147483648 (the path tracer's binary32 normal "
                                 "length must stay finite)";
    const std::string coord_why = " is beyond the limit of |x| <= 2^53 = 9007199254740992 (the triangle "
                                  "unit's binary32 t of a hit must stay finite)";
    LoadedScene s;
    // A quad of side 2^31 (its diagonal edge spans 2^31 along x and y) and a
    // triangle at x = 2^53 and z = -2^53 with an edge of 2^31 along z.
    CHECK_STR(load_text("dom.json", scene_text(std::string(kWhite) +
              ", \"shapes\": [{\"type\": \"quad\", \"material\": \"white\", \"corner\": [-1073741824, -1073741824, 0],"
              " \"u\": [2147483648, 0, 0], \"v\": [0, 2147483648, 0]}, " + shape +
              "[[9007199254740992, 0, -9007199254740992], [9007199254740992, 1, -9007199254740992],"
              " [9007199254740992, 0, -9007197107257344]]}]"), s), "");
    CHECK_EQ(s.tri_count(), 3);
    if (s.tri_count() == 3) {
        CHECK(vert(s, 0, 2).x == 1073741824 && vert(s, 0, 0).y == -1073741824);
        CHECK(vert(s, 2, 0).x == 9007199254740992.0 && vert(s, 2, 0).z == -9007199254740992.0 &&
              vert(s, 2, 2).z == -9007197107257344.0);
    }
    // One binary32 step beyond: 2^31 + 2^8 along an axis, 2^53 + 2^30 in magnitude.
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [" + shape +
                            "[[0, 0, 0], [1, 0, 0], [0, 2147483904, 0]]}]"),
                 "/shapes/0: triangle 0: the edge from vertex 0 to vertex 2 spans 2147483904 along y" + edge_why);
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [" + shape +
                            "[[0, 0, -1073741824], [1, 0, 1073741824], [0, 1, 1073742080]]}]"),
                 "/shapes/0: triangle 0: the edge from vertex 0 to vertex 2 spans 2147483904 along z" + edge_why);
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [" + shape +
                            "[[0, 0, 1], [1, -2000000000, 0], [0, 1000000000, 0]]}]"),
                 "/shapes/0: triangle 0: the edge from vertex 1 to vertex 2 spans 3e+09 along y" + edge_why);
    // A quad light of side 2^32: both its triangles shade black without the limit.
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"lights\": [{\"type\": \"quad\", \"corner\": [0, 0, 0],"
                            " \"u\": [4294967296, 0, 0], \"v\": [0, 0, 1], \"emission\": [1, 1, 1]}]"),
                 "/lights/0: triangle 0: the edge from vertex 0 to vertex 1 spans 4294967296 along x" + edge_why);
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [" + shape +
                            "[[0, 0, 0], [1, 0, 0], [0, 1, -9007200328482816]]}]"),
                 "/shapes/0: triangle 0, vertex 2: z = -9007200328482816" + coord_why);
    // A box far away: its triangles are numbered in the shape.
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"quad\", \"material\": \"white\","
                            " \"corner\": [0, 0, 0], \"u\": [1, 0, 0], \"v\": [0, 1, 0]},"
                            " {\"type\": \"box\", \"material\": \"white\", \"min\": [0, 0, 0], \"max\": [1, 1, 1],"
                            " \"translate\": [1e16, 0, 0]}]"),
                 "/shapes/1: triangle 0, vertex 0: x = 10000000272564224" + coord_why);
    // In a mesh, the triangle's number in the order the reader gives them.
    write_file(g_tmp + "/far.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1e17\nf 1 2 3\nf 1 2 4\n");
    EXPECT_ERROR(mesh_scene("far.obj"), "/shapes/0: triangle 1, vertex 2: z = 9.999999843067494e+16" + coord_why);
    // A zero-area triangle is dropped (never hit), not refused; the numbers count it.
    CHECK_STR(load_text("far0.json", scene_text(std::string(kWhite) + ", \"shapes\": [" + shape +
                        "[[1e20, 0, 0], [1e20, 0, 0], [0, 0, 1]]}, " + shape + "[[0, 0, 0], [1, 0, 0], [0, 1, 0]]}]"), s), "");
    CHECK(s.tri_count() == 1 && s.dropped_degenerate == 1);
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [{\"type\": \"quad\", \"material\": \"white\","
                            " \"vertices\": [[0, 0, 0], [1, 0, 0], [1, 0, 0], [0, 3e9, 1]]}]"),
                 "/shapes/0: triangle 1: the edge from vertex 0 to vertex 2 spans 3e+09 along y" + edge_why);
    // The eye (plus the lens radius) and point lights are ray origins and
    // ends: limited too; the target is only a direction.
    const std::string rest = std::string(", ") + kWhite + ", \"shapes\": [" + shape + "[[0, 0, 0], [1, 0, 0], [0, 1, 0]]}]";
    CHECK_STR(load_text("eye.json", "{\"camera\": {\"eye\": [0, 0, -9007199254740992], \"target\": [0, 0, 1e30],"
                                    " \"up\": [0, 1, 0], \"fov\": 40}" + rest + "}", s), "");
    EXPECT_ERROR("{\"camera\": {\"eye\": [0, -9007200328482816, 0], \"target\": [0, 0, 0], \"up\": [0, 0, 1],"
                 " \"fov\": 40}" + rest + "}",
                 "/camera/eye/1: -9007200328482816" + coord_why);
    EXPECT_ERROR("{\"camera\": {\"eye\": [0, 0, -9007199254740992], \"target\": [0, 0, 0], \"up\": [0, 1, 0],"
                 " \"fov\": 40, \"aperture\": 4}" + rest + "}",
                 "/camera/eye/2: -9007199254740992 plus the lens radius 2" + coord_why);
    EXPECT_ERROR(scene_text(std::string(kWhite) + ", \"shapes\": [" + shape + "[[0, 0, 0], [1, 0, 0], [0, 1, 0]]}],"
                            " \"lights\": [{\"type\": \"point\", \"position\": [0, 1e20, 0], \"intensity\": [1, 1, 1]}]"),
                 "/lights/0/position/1: 1.0000000200408773e+20" + coord_why);
}

int main(int argc, char **argv)
{
    // A read that blocks or a reader that loops ends the suite as a failure.
    ::alarm(600);   // ample under the sanitizers on a loaded 2-core host
    std::string root = argc > 1 ? std::string(argv[1]) + "/" : "";
    char tmpl[] = "/tmp/test_scene.XXXXXX";
    if (!::mkdtemp(tmpl)) {
        std::perror("mkdtemp");
        return 2;
    }
    g_tmp = tmpl;

    test_cornell(root);
    test_shipped(root);
    test_file_errors();
    test_schema_errors();
    test_meshes();
    test_bad_input();
    test_mutated_ply(root);
    test_mutated_ply_headers();
    test_mesh_reader_limits();
    test_degenerate();
    test_boxes();
    test_spheres();
    test_quads_and_lights();
    test_fields();
    test_domain();

    // Remove the temp dir and everything written into it.
    ::nftw(g_tmp.c_str(), remove_entry, 16, FTW_DEPTH | FTW_PHYS);

    return check_end("sim-scene");
}
