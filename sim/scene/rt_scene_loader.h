// rt_scene_loader.h - the scene loader of the rtsim command: reads a JSON
// scene file (format: docs/scenes.md) and its mesh files (OBJ, PLY, glTF 2.0
// through assimp) into flat arrays the BVH builder and the firmware take.
//
//   rtsim::LoadedScene s;
//   std::string err = rtsim::load_scene("scenes/cornell.json", s);
//   if (!err.empty()) { std::fprintf(stderr, "%s\n", err.c_str()); return 1; }
//
// Everything the accelerator intersects is a triangle: boxes, quads, spheres
// and meshes are tessellated here, and area and sphere lights are added to the
// triangle list too (so rays see them), with a material made for each light.
//
// Units: lengths in scene units (the Cornell box uses millimetres), angles in
// degrees in the file (fov_y_deg keeps degrees), radiance in W/(sr m^2) per
// RGB channel, radiant intensity in W/sr per channel (scene units for the
// m^2: only ratios matter to the image).
//
// Coordinates are right-handed. The camera looks from eye to target; the
// image's up is up projected onto the image plane and the image's right is
// normalize(cross(target - eye, up)) (so the Cornell camera at z = -800
// looking along +z with up +y has the image's right along -x).
//
// Errors: ONE line, no trailing newline, starting with the path as given:
//   scenes/cornell.json: cannot open: No such file or directory
//   /dev/zero: not a regular file (a character device)
//   big.json: larger than the limit of 67108864 bytes (70000000 bytes)
//   scenes/cornell.json: line 12, column 5: JSON syntax error near "]"
//   scenes/cornell.json: /shapes/3/materail: unknown key (did you mean material?)
//   scenes/cornell.json: /camera/fov: required key missing
//   scenes/cornell.json: /camera/fov: expected a number, got a string
//   scenes/cornell.json: /camera/eye/2: not a finite number
//   scenes/cornell.json: /shapes/3/material: unknown material "whte" (did you mean white?)
//   scenes/cornell.json: /shapes/5/file: cannot read mesh "bunny.ply": <assimp's message>
//   scenes/cornell.json: /shapes/5/file: cannot read mesh "bunny.ply": PLY header: no end_header ...
//   scenes/cornell.json: no triangles in the scene
//   scenes/cornell.json: /shapes/5: more than 16777216 triangles (the limit)
// docs/scenes.md lists them all. On an error `out` is reset to LoadedScene{}.
#ifndef RT_SCENE_LOADER_H
#define RT_SCENE_LOADER_H

#include <cstdint>
#include <string>
#include <vector>

namespace rtsim {

// The pinhole or thin-lens camera.
struct SceneCamera {
    float eye[3];          // centre of projection (of the lens)
    float target[3];       // a point the camera looks at; != eye
    float up[3];           // up direction, not parallel to target - eye, not normalized
    float fov_y_deg;       // full vertical field of view in degrees, 0 < fov < 180
    float aperture;        // lens diameter in scene units; 0 = pinhole (default)
    float focus_distance;  // eye to the plane in focus, along the view axis;
                           // default |target - eye|; > 0
};

// A surface's scattering and emission. Which fields a type uses is in
// docs/scenes.md; fields a type does not use hold the defaults below.
struct SceneMaterial {
    enum class Type { Lambert, Mirror, Dielectric, GGX, Phong, PhongNormalized };
    std::string name;      // key in "materials"; the loader's own light
                           // materials are named "/lights/N" (N = light index)
    Type type;
    float albedo[3];       // reflectance in [0, 1] per channel (lambert: diffuse
                           // albedo; mirror, dielectric: tint, default 1 1 1;
                           // ggx: Schlick F0; phong*: specular coefficient)
    float emission[3];     // emitted radiance, >= 0; default 0 0 0
    float ior;             // dielectric: index of refraction inside (> 0); else 1
    float roughness;       // ggx: alpha of the GGX distribution, 0 < a <= 1; else 0
    float phong_exponent;  // phong*: cosine exponent >= 0; else 0
};

// A light the firmware samples. Area and sphere lights also have triangles
// (first_tri, tri_count) with an emissive material, so rays hit them.
struct SceneLight {
    enum class Type { Point, Quad, Triangle, Sphere };
    Type type;
    float position[3];     // point: position; else 0
    float intensity[3];    // point: radiant intensity in W/sr per channel
                           // (irradiance I cos(theta) / d^2); else 0
    float p[3][3];         // quad: corner, edge u, edge v (a parallelogram;
                           // emits on the side of u x v);
                           // triangle: v0, v1, v2 (emits on the side of
                           // (v1 - v0) x (v2 - v0)); else 0
    float center[3];       // sphere: centre; else 0
    float radius;          // sphere: radius > 0; else 0
    float emission[3];     // quad, triangle, sphere: emitted radiance (uniform,
                           // all outgoing directions of the emitting side); else 0
    uint32_t first_tri;    // its triangles: [first_tri, first_tri + tri_count)
    uint32_t tri_count;    // in LoadedScene::tris; point lights: 0, 0
};

// The whole scene. Triangle i is tris[9i .. 9i+8] = v0 xyz, v1 xyz, v2 xyz.
struct LoadedScene {
    std::string name;                    // "name" in the file, else the file's stem
    SceneCamera camera{};
    uint32_t width = 0, height = 0;      // "render" defaults; 0 = not in the file
    uint32_t spp = 0;                    // samples per pixel; 0 = not in the file
    std::vector<SceneMaterial> materials;   // file order, then one per area/sphere light
    std::vector<float> tris;             // 9 floats per triangle, all finite, none of zero area
    std::vector<uint32_t> tri_material;  // per triangle: index into materials
    std::vector<SceneLight> lights;      // "lights" in file order, then the lights made
                                         // from shapes of an emissive material
    uint32_t dropped_degenerate = 0;     // zero-area triangles dropped (not an error)

    uint32_t tri_count() const { return (uint32_t)(tris.size() / 9); }
};

// The numeric domain in which every triangle the loader keeps is found by
// the accelerator and shaded by the path tracer (docs/scenes.md, "Limits of
// size"; docs/datapath.md, "The scene's domain"):
// - kSceneMaxEdge: no edge of a triangle spans more than 2^31 scene units
//   along an axis. The path tracer's binary32 length of the geometric normal
//   |(v1 - v0) x (v2 - v0)| squares components of up to 2 x 2^62 = 2^63, so
//   its sum of squares stays below 3 x 2^126 < FLT_MAX; an edge of 2^32 along
//   two axes overflows it to infinity, the normal becomes 0 and the hit
//   shades black (a quad of side 2S is lost from S = 2^31).
// - kSceneMaxCoord: no vertex coordinate, camera eye (plus the lens radius)
//   or point-light position beyond 2^53 in magnitude. Then every offset from
//   a ray origin is below 2^54, and for a hit (the origin inside the sheared
//   triangle) the triangle unit's sheared offsets px, py are below
//   D = 2 x 2^31 + 2^-20.4 x 2^54 < 2^34.1 (the sheared edges plus their
//   rounding), its edge functions U, V, W below 2 D^2 and
//   T = U pz0 + V pz1 + W pz2 below 3 x 2 D^2 x 3.5 x 2^54 < 2^126.6: a
//   hit's t is finite; 2^53 is the largest power of two for which this
//   bound holds. (Beyond it the bound fails; an infinite t, which the path
//   tracer cannot shade, is seen from about 2^58: tests/cmodel/test_isect.c.)
constexpr double kSceneMaxEdge = 2147483648.0;          // 2^31
constexpr double kSceneMaxCoord = 9007199254740992.0;   // 2^53
// Default for load_scene's max_tris.
constexpr uint32_t kSceneMaxTris = 1u << 24;
// The largest scene JSON file the loader reads (64 MiB).
constexpr uint64_t kSceneMaxBytes = 64ull << 20;
// The most bytes the loader reads for one mesh shape: the mesh file and
// the files it refers to (an OBJ's .mtl, a glTF's buffers), 1 GiB.
constexpr uint64_t kMeshMaxBytes = 1ull << 30;
// Each mesh is read by assimp in a child process, so that whatever the
// reader does with a hostile file (crash, abort, loop, allocate without
// bound) becomes a one-line error naming the file. Its limits: CPU time
// (120 s by default) and address space beyond the loader's own (8 GiB by
// default; a mesh of 2^24 triangles takes about 2 GiB).
struct MeshReaderLimits {
    unsigned cpu_seconds = 120;
    uint64_t memory_bytes = 8ull << 30;
};

// Loads the scene file at `path` (mesh files relative to its directory).
// Returns "" on success; else one line naming the file and the problem, and
// `out` is reset. More than max_tris triangles is an error; `limits` bound
// each mesh's reader process.
std::string load_scene(const std::string &path, LoadedScene &out,
                       uint32_t max_tris = kSceneMaxTris, const MeshReaderLimits &limits = {});

// "lambert", "mirror", ... as spelled in the file.
const char *scene_material_type_name(SceneMaterial::Type t);
// "point", "quad", "triangle", "sphere".
const char *scene_light_type_name(SceneLight::Type t);

}  // namespace rtsim

#endif  // RT_SCENE_LOADER_H
