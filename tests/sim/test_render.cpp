// test_render.cpp - physically based tests of the firmware path tracer,
// through the rtsim command (golden engine): each test renders a small scene
// and asserts a number computed from the image against an analytic value or
// against another estimator of the same integral.
//
//   build/test_render [RTSIM] [WORKDIR]
//
// - White furnace: a closed box of albedo a emitting Le inwards gives
//   Le / (1 - a) everywhere, under every Russian-roulette policy, with NEE on
//   and off, MIS on and off, both hemisphere samplings and both light
//   selections.
// - A Lambertian floor under a square area light, a point light and a
//   sphere light (cap and area sampling): direct lighting (max_depth 1)
//   equals albedo / pi times the analytic irradiance (the polygon form
//   factor, I cos / d^2, pi L (r / d)^2 cos) at chosen pixels.
// - Convergence: in a box with two lights of different power, each
//   technique switched (NEE off, MIS off, uniform light selection, uniform
//   hemisphere, learned occlusion, Russian roulette off and each policy)
//   gives the same image mean and quadrant means as the default estimator.

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rt_image.h"
#include "sim_check.h"

namespace {

std::string g_rtsim = "build/rtsim";
std::string g_work = "build/render-physics";

struct Image {
    int w = 0, h = 0;
    std::vector<float> px;   // rgb
    bool ok = false;
    double lum(int x, int y) const
    {
        const float *p = &px[3 * ((size_t)y * w + x)];
        return (p[0] + p[1] + p[2]) / 3.0;
    }
    // mean of the channel average over [x0, x1) x [y0, y1)
    double mean(int x0, int y0, int x1, int y1) const
    {
        double s = 0;
        for (int y = y0; y < y1; y++)
            for (int x = x0; x < x1; x++)
                s += lum(x, y);
        return s / ((double)(x1 - x0) * (y1 - y0));
    }
    double mean() const { return mean(0, 0, w, h); }
};

// the EXR reader of sim/image (tested by sim-image)
Image read_exr(const std::string &path)
{
    Image im;
    im.ok = rtsim::read_exr(path, im.w, im.h, im.px).empty();
    return im;
}

void write_file(const std::string &path, const std::string &text)
{
    std::ofstream f(path);
    f << text;
}

// A render job: scene file, extra flags, its output directory.
struct Job {
    std::string name, scene, flags;
    Image img;
    int rc = -1;
};

// Runs the jobs two at a time (the machine's cores), then reads the images.
void run_jobs(std::vector<Job> &jobs)
{
    size_t next = 0;
    std::mutex mu;
    auto worker = [&] {
        for (;;) {
            size_t i;
            {
                std::lock_guard<std::mutex> lock(mu);
                if (next >= jobs.size())
                    return;
                i = next++;
            }
            Job &j = jobs[i];
            const std::string out = g_work + "/" + j.name;
            const std::string cmd = g_rtsim + " --engine golden --quiet --scene " + j.scene +
                                    " --out " + out + " " + j.flags + " > " + out + ".log 2>&1";
            std::system(("mkdir -p " + out).c_str());
            j.rc = std::system(cmd.c_str());
            if (j.rc == 0)
                j.img = read_exr(out + "/image.exr");
        }
    };
    std::thread a(worker), b(worker);
    a.join();
    b.join();
    for (const Job &j : jobs) {
        if (j.rc != 0 || !j.img.ok)
            std::printf("FAIL job %s: rtsim exit %d (see %s/%s.log)\n", j.name.c_str(), j.rc,
                        g_work.c_str(), j.name.c_str());
        check_true(j.rc == 0 && j.img.ok, ("render " + j.name).c_str(), __LINE__);
    }
}

void check_rel(double got, double want, double tol, const std::string &what)
{
    double rel = std::fabs(got - want) / std::fabs(want);
    std::printf("  %-44s %.5f vs %.5f  rel %.4f%%\n", what.c_str(), got, want, 100 * rel);
    check_true(rel <= tol, what.c_str(), __LINE__);
}

// ---- white furnace ----

const char *kFurnace = R"({
  "name": "test-furnace",
  "camera": {"eye": [0.3, 0.2, -0.5], "target": [0, 0, 1], "up": [0, 1, 0], "fov": 90},
  "materials": {"wall": {"type": "lambert", "albedo": [0.5, 0.5, 0.5], "emission": [1, 1, 1]}},
  "shapes": [
    {"type": "quad", "material": "wall", "corner": [-1, -1, -1], "u": [0, 0, 2], "v": [2, 0, 0]},
    {"type": "quad", "material": "wall", "corner": [-1, 1, -1], "u": [2, 0, 0], "v": [0, 0, 2]},
    {"type": "quad", "material": "wall", "corner": [-1, -1, -1], "u": [0, 2, 0], "v": [0, 0, 2]},
    {"type": "quad", "material": "wall", "corner": [1, -1, -1], "u": [0, 0, 2], "v": [0, 2, 0]},
    {"type": "quad", "material": "wall", "corner": [-1, -1, -1], "u": [2, 0, 0], "v": [0, 2, 0]},
    {"type": "quad", "material": "wall", "corner": [-1, -1, 1], "u": [0, 2, 0], "v": [2, 0, 0]}
  ]
})";

void test_furnace()
{
    std::printf("white furnace: albedo 0.5, Le 1, expected 2\n");
    const std::string scene = g_work + "/furnace.json";
    write_file(scene, kFurnace);
    // the same furnace seen through a thin lens (aperture 0.3, focus at 0.8)
    std::string lens = kFurnace;
    const std::string fov = "\"fov\": 90}";
    lens.replace(lens.find(fov), fov.size(), "\"fov\": 90, \"aperture\": 0.3, \"focus_distance\": 0.8}");
    write_file(g_work + "/furnace-lens.json", lens);
    const std::string base = "--res 32x32 --spp 64 ";
    std::vector<Job> jobs = {
        {"furnace-default", scene, base, {}, -1},
        {"furnace-rr-half", scene, base + "--set render.rr=half", {}, -1},
        {"furnace-rr-avg", scene, base + "--set render.rr=avg", {}, -1},
        {"furnace-rr-max-throughput", scene, base + "--set render.rr_of=throughput", {}, -1},
        {"furnace-rr-off", scene, base + "--set render.rr=off --set render.max_depth=40", {}, -1},
        {"furnace-nee-off", scene, base + "--set render.nee=false", {}, -1},
        {"furnace-mis-off", scene, base + "--set render.mis=false", {}, -1},
        {"furnace-uniform", scene,
         base + "--set render.hemisphere=uniform --set render.light_select=uniform", {}, -1},
        {"furnace-thin-lens", g_work + "/furnace-lens.json", base, {}, -1},
        {"furnace-stencil-learned", scene,
         base + "--set render.wavefront=stencil --set render.learned_occlusion=true", {}, -1},
    };
    run_jobs(jobs);
    for (const Job &j : jobs)
        if (j.img.ok)
            check_rel(j.img.mean(), 2.0, 0.01, j.name + " image mean");
}

// ---- direct lighting against analytic irradiance ----

const double kPi = 3.14159265358979323846;

struct V3 {
    double x, y, z;
};
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 unit(V3 a)
{
    double l = std::sqrt(dot(a, a));
    return {a.x / l, a.y / l, a.z / l};
}

// Irradiance at p (normal n) from a polygon of uniform radiance L facing p
// (Lambert's formula).
double polygon_irradiance(V3 p, V3 n, const std::vector<V3> &poly, double L)
{
    double s = 0;
    for (size_t i = 0; i < poly.size(); i++) {
        V3 a = unit(sub(poly[i], p)), b = unit(sub(poly[(i + 1) % poly.size()], p));
        double gamma = std::acos(std::fmax(-1.0, std::fmin(1.0, dot(a, b))));
        s += gamma * dot(n, unit(cross(a, b)));
    }
    return 0.5 * L * std::fabs(s);
}

// The floor point the camera of kFloorCamera sees at the centre of pixel
// (px, py) of a W x W image: eye (0, 4, 0) looking down, up +z, fov 60, so
// the image's right is -x and its up is +z.
V3 floor_point(double px, double py, int W)
{
    double th = std::tan(30.0 * kPi / 180.0);
    double a = -th + 2 * th * (px + 0.5) / W, b = th - 2 * th * (py + 0.5) / W;
    return {-4 * a, 0, 4 * b};
}

const char *kFloorHead = R"({
  "camera": {"eye": [0, 4, 0], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 60},
  "materials": {"floor": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "quad", "material": "floor", "corner": [-3, 0, -3], "u": [0, 0, 6], "v": [6, 0, 0]}],
)";

void test_direct()
{
    const int W = 64;
    std::printf("direct lighting of a Lambertian floor (albedo 0.5) against analytic irradiance\n");
    write_file(g_work + "/floor-quad.json",
               std::string(kFloorHead) +
                   R"("lights": [{"type": "quad", "corner": [1.9, 1, -0.25], "u": [0.5, 0, 0], "v": [0, 0, 0.5], "emission": [10, 10, 10]}]})");
    write_file(g_work + "/floor-point.json",
               std::string(kFloorHead) +
                   R"("lights": [{"type": "point", "position": [0.3, 1.2, -0.2], "intensity": [2, 2, 2]}]})");
    write_file(g_work + "/floor-sphere.json",
               std::string(kFloorHead) +
                   R"("lights": [{"type": "sphere", "center": [2.6, 1, 0.3], "radius": 0.25, "emission": [10, 10, 10]}]})");
    const std::string flags = "--res 64x64 --set render.max_depth=1 ";
    std::vector<Job> jobs = {
        {"floor-quad", g_work + "/floor-quad.json", flags + "--spp 256", {}, -1},
        {"floor-point", g_work + "/floor-point.json", flags + "--spp 16", {}, -1},
        {"floor-sphere-cap", g_work + "/floor-sphere.json",
         flags + "--spp 256 --set render.sphere_sampling=cap", {}, -1},
        {"floor-sphere-area", g_work + "/floor-sphere.json",
         flags + "--spp 512 --set render.sphere_sampling=area", {}, -1},
    };
    run_jobs(jobs);
    // The lights lie outside the view. albedo / pi * E at every pixel centre.
    const V3 up = {0, 1, 0};
    auto want_at = [&](const std::string &name, int x, int y) {
        V3 p = floor_point(x, y, W);
        double E;
        if (name == "floor-quad") {
            E = polygon_irradiance(p, up, {{1.9, 1, -0.25}, {2.4, 1, -0.25}, {2.4, 1, 0.25}, {1.9, 1, 0.25}}, 10);
        } else if (name == "floor-point") {
            V3 d = sub({0.3, 1.2, -0.2}, p);
            double d2 = dot(d, d);
            E = 2 * (d.y / std::sqrt(d2)) / d2;
        } else {
            V3 d = sub({2.6, 1, 0.3}, p);
            double d2 = dot(d, d);
            E = kPi * 10 * (0.0625 / d2) * (d.y / std::sqrt(d2));
        }
        return 0.5 / kPi * E;
    };
    // 8 x 8 blocks (the area-sampled sphere, the noisiest, by quadrants only)
    const int blocks[][2] = {{0, 0}, {0, 56}, {56, 0}, {56, 56}, {28, 28}, {12, 40}};
    for (const Job &j : jobs) {
        if (!j.img.ok)
            continue;
        std::vector<std::array<int, 3>> regions;   // x0, y0, size
        if (j.name != "floor-sphere-area")
            for (const auto &bk : blocks)
                regions.push_back({bk[0], bk[1], 8});
        for (int q = 0; q < 4; q++)
            regions.push_back({(q & 1) * 32, (q >> 1) * 32, 32});
        for (const auto &r : regions) {
            double want = 0;
            for (int y = r[1]; y < r[1] + r[2]; y++)
                for (int x = r[0]; x < r[0] + r[2]; x++)
                    want += want_at(j.name, x, y);
            want /= (double)r[2] * r[2];
            char what[96];
            std::snprintf(what, sizeof what, "%s %dx%d at (%d, %d)", j.name.c_str(), r[2], r[2],
                          r[0], r[1]);
            check_rel(j.img.mean(r[0], r[1], r[0] + r[2], r[1] + r[2]), want, 0.01, what);
        }
    }
    // sphere-cap against whole-sphere (area) sampling, directly
    const Image &cap = jobs[2].img, &area = jobs[3].img;
    if (cap.ok && area.ok) {
        check_rel(area.mean(), cap.mean(), 0.01, "sphere area vs cap: image mean");
        for (int q = 0; q < 4; q++) {
            int x0 = (q & 1) * 32, y0 = (q >> 1) * 32;
            check_rel(area.mean(x0, y0, x0 + 32, y0 + 32), cap.mean(x0, y0, x0 + 32, y0 + 32), 0.01,
                      "sphere area vs cap: quadrant " + std::to_string(q));
        }
    }
}

// ---- convergence of the estimators to the same image ----

const char *kBox = R"({
  "name": "test-box",
  "camera": {"eye": [0, 1, -2.4], "target": [0, 1, 0], "up": [0, 1, 0], "fov": 50},
  "materials": {
    "white": {"type": "lambert", "albedo": [0.7, 0.7, 0.7]},
    "red": {"type": "lambert", "albedo": [0.6, 0.1, 0.1]},
    "green": {"type": "lambert", "albedo": [0.1, 0.6, 0.1]}
  },
  "shapes": [
    {"type": "quad", "material": "white", "corner": [-1, 0, -1], "u": [0, 0, 2], "v": [2, 0, 0]},
    {"type": "quad", "material": "white", "corner": [-1, 2, -1], "u": [2, 0, 0], "v": [0, 0, 2]},
    {"type": "quad", "material": "white", "corner": [-1, 0, 1], "u": [2, 0, 0], "v": [0, 2, 0]},
    {"type": "quad", "material": "red", "corner": [-1, 0, -1], "u": [0, 2, 0], "v": [0, 0, 2]},
    {"type": "quad", "material": "green", "corner": [1, 0, -1], "u": [0, 0, 2], "v": [0, 2, 0]},
    {"type": "box", "material": "white", "min": [-0.5, 0, -0.2], "max": [0.1, 1.1, 0.4], "rotate_y": 20}
  ],
  "lights": [
    {"type": "quad", "corner": [-1, 1.999, -1], "u": [2, 0, 0], "v": [0, 0, 2], "emission": [1, 1, 1]},
    {"type": "quad", "corner": [0.4, 0.3, 0.999], "u": [0, 0.4, 0], "v": [0.4, 0, 0], "emission": [12, 9, 6]}
  ]
})";

void test_convergence()
{
    std::printf("convergence: each technique against the default estimator (box, two lights)\n");
    const std::string scene = g_work + "/box.json";
    write_file(scene, kBox);
    const std::string base = "--res 32x32 --spp 512 ";
    std::vector<Job> jobs = {
        {"box-default", scene, base, {}, -1},
        {"box-nee-off", scene, base + "--set render.nee=false", {}, -1},
        {"box-mis-off", scene, base + "--set render.mis=false", {}, -1},
        {"box-uniform-select", scene, base + "--set render.light_select=uniform", {}, -1},
        {"box-uniform-hemisphere", scene, base + "--set render.hemisphere=uniform", {}, -1},
        {"box-learned", scene, base + "--set render.learned_occlusion=true --set render.occlusion_tile=8", {}, -1},
        {"box-rr-off", scene, base + "--set render.rr=off --set render.max_depth=48", {}, -1},
        {"box-rr-half", scene, base + "--set render.rr=half", {}, -1},
        {"box-rr-avg", scene, base + "--set render.rr=avg", {}, -1},
        {"box-rr-throughput", scene, base + "--set render.rr_of=throughput", {}, -1},
    };
    run_jobs(jobs);
    const Image &ref = jobs[0].img;
    if (!ref.ok)
        return;
    for (size_t i = 1; i < jobs.size(); i++) {
        const Image &im = jobs[i].img;
        if (!im.ok)
            continue;
        check_rel(im.mean(), ref.mean(), 0.01, jobs[i].name + " image mean");
        for (int q = 0; q < 4; q++) {
            int x0 = (q & 1) * 16, y0 = (q >> 1) * 16;
            check_rel(im.mean(x0, y0, x0 + 16, y0 + 16), ref.mean(x0, y0, x0 + 16, y0 + 16), 0.01,
                      jobs[i].name + " quadrant " + std::to_string(q));
        }
    }
}

}  // namespace

int main(int argc, char **argv)
{
    if (argc > 1)
        g_rtsim = argv[1];
    if (argc > 2)
        g_work = argv[2];
    std::system(("mkdir -p " + g_work).c_str());
    test_furnace();
    test_direct();
    test_convergence();
    return check_end("render-physics");
}
