// test_image.cpp - unit test of the image output (sim/image/rt_image.h):
// EXR round trip bit for bit, PNG values against an sRGB curve computed here,
// exposure, clamping, NaN/inf handling and counts, metadata, temporary files,
// error messages, compare_images and image_mean. Plain C++, no framework.
//
//   g++ -std=c++17 -O2 -Wall -Wextra -Werror -Isim/image -Isim/io -Itests/sim sim/image/rt_image.cpp
//       sim/io/*.cpp tests/sim/test_image.cpp $(pkg-config --cflags --libs OpenImageIO)
//       -o /tmp/test_image && /tmp/test_image
#include "rt_image.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <csignal>

#include <dirent.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

using rtsim::ImageDiff;
using rtsim::ImageOptions;
using rtsim::ImageStats;

#include "sim_check.h"

static bool contains(const std::string &s, const std::string &part)
{
    return s.find(part) != std::string::npos;
}

// ---- independent reference of the 8-bit sRGB encoding ----------------------
// IEC 61966-2-1: linear v in [0,1] -> 12.92 v below 0.0031308, else
// 1.055 v^(1/2.4) - 0.055; rounded to nearest of 0..255. Exposure and
// clamping as documented: NaN -> 0, +inf -> 1, v = clamp(x * 2^stops).
static int ref_srgb8(float x, double stops)
{
    double v;
    if (x != x)
        v = 0.0;
    else if (x == std::numeric_limits<float>::infinity())
        v = 1.0;
    else if (x == -std::numeric_limits<float>::infinity())
        v = 0.0;
    else
        v = (double)x * std::pow(2.0, stops);
    if (v < 0.0)
        v = 0.0;
    if (v > 1.0)
        v = 1.0;
    double s = (v <= 0.0031308) ? v * 12.92 : 1.055 * std::exp(std::log(v) / 2.4) - 0.055;
    return (int)std::lround(s * 255.0);
}

// ---- file helpers ------------------------------------------------------------
static std::set<std::string> list_dir(const std::string &dir)
{
    std::set<std::string> names;
    if (DIR *d = opendir(dir.c_str())) {
        while (dirent *e = readdir(d)) {
            std::string n = e->d_name;
            if (n != "." && n != "..")
                names.insert(n);
        }
        closedir(d);
    }
    return names;
}

static void remove_tree(const std::string &path)
{
    struct stat st;
    if (lstat(path.c_str(), &st) != 0)
        return;
    if (S_ISDIR(st.st_mode)) {
        for (const std::string &n : list_dir(path))
            remove_tree(path + "/" + n);
        rmdir(path.c_str());
    } else {
        unlink(path.c_str());
    }
}

static std::string slurp(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

static bool is_file(const std::string &path)
{
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Reads an 8-bit RGB PNG through OIIO directly. Returns false on error.
static bool read_png(const std::string &path, int &w, int &h, std::vector<unsigned char> &px,
                     std::string *colorspace = nullptr, std::string *spp = nullptr)
{
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::printf("  cannot open %s: %s\n", path.c_str(), OIIO::geterror().c_str());
        return false;
    }
    const OIIO::ImageSpec &spec = in->spec();
    w = spec.width;
    h = spec.height;
    if (spec.nchannels != 3 || spec.format != OIIO::TypeDesc::UINT8) {
        std::printf("  %s: %d channels, format %s\n", path.c_str(), spec.nchannels,
                    spec.format.c_str());
        return false;
    }
    if (colorspace)
        *colorspace = spec.get_string_attribute("oiio:ColorSpace");
    if (spp)
        *spp = spec.get_string_attribute("rtsim:spp");
    px.resize((size_t)w * h * 3);
    bool ok = in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data());
    in->close();
    return ok;
}

static bool bits_equal(const std::vector<float> &a, const std::vector<float> &b)
{
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

static float bits_to_float(uint32_t u)
{
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
}

// ---- the test image ------------------------------------------------------------
// Rows 0..H-2: a horizontal gradient from -0.1 to 1.2 with a different ramp
// per channel. Last row: hand-picked values at known positions (see below).
static const int W = 64, H = 6;
static const float kInf = std::numeric_limits<float>::infinity();

static std::vector<float> make_image()
{
    std::vector<float> img((size_t)W * H * 3);
    for (int y = 0; y < H - 1; ++y)
        for (int x = 0; x < W; ++x) {
            float t = (float)x / (float)(W - 1);
            float *p = &img[((size_t)y * W + x) * 3];
            p[0] = -0.1f + 1.3f * t;                  // red: -0.1 .. 1.2
            p[1] = t * t * (1.0f + 0.05f * (float)y);  // green: quadratic, differs by row
            p[2] = 0.01f * t;                         // blue: near the linear segment
        }
    float *s = &img[(size_t)(H - 1) * W * 3];
    auto set = [s](int x, float r, float g, float b) {
        s[x * 3] = r;
        s[x * 3 + 1] = g;
        s[x * 3 + 2] = b;
    };
    for (int x = 0; x < W; ++x)
        set(x, 0.0f, 0.0f, 0.0f);
    set(0, 0.5f, 1.0f, 0.0f);
    set(1, 0.0031308f, 0.0031307f, 0.0031309f);
    set(2, 0.18f, 0.25f, 0.125f);
    set(3, 2.0f, -0.5f, 1.0000001f);                         // clamping
    set(4, std::nanf(""), kInf, -kInf);                       // non-finite
    set(5, bits_to_float(0x7fc01234u), 0.5f, -0.0f);          // NaN with payload, -0
    set(6, 1e30f, -1e30f, 1e-30f);
    set(7, 0.5f, 0.5f, 0.5f);
    return img;
}

// A write that fails part way (a file size limit: RLIMIT_FSIZE with SIGXFSZ
// ignored, so write() returns EFBIG as on a full disk) must leave
// the previous images byte for byte, no temporary file, and a one-line
// error naming the file. Then the same write without the limit succeeds.
static void test_write_failure(const std::string &parent)
{
    const std::string dir = parent + "/fsize";
    mkdir(dir.c_str(), 0755);
    const std::vector<float> old_img((size_t)8 * 8 * 3, 0.25f);
    CHECK_STR(rtsim::write_images(dir, "image", 8, 8, old_img), "");
    const std::string old_exr = slurp(dir + "/image.exr"), old_png = slurp(dir + "/image.png");
    CHECK(!old_exr.empty() && !old_png.empty());

    // The new image is noise, so that neither file compresses below the limit.
    const int nw = 128, nh = 128;
    std::vector<float> noise((size_t)nw * nh * 3);
    uint32_t r = 1;
    for (float &v : noise) {
        r = r * 1664525u + 1013904223u;
        v = (float)(r >> 8) / 16777216.0f;
    }
    // In this process, not in a child: OpenImageIO's threads make fork()
    // unsafe. The soft limit goes back up to the hard one afterwards.
    const rlim_t limit = 4096;
    struct rlimit saved;
    CHECK(getrlimit(RLIMIT_FSIZE, &saved) == 0);
    void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
    struct rlimit rl = {limit, saved.rlim_max};
    CHECK(setrlimit(RLIMIT_FSIZE, &rl) == 0);
    const std::string msg = rtsim::write_images(dir, "image", nw, nh, noise);
    CHECK(setrlimit(RLIMIT_FSIZE, &saved) == 0);
    signal(SIGXFSZ, old_handler);
    std::printf("  write error under a %u-byte file limit: %s\n", (unsigned)limit, msg.c_str());
    CHECK_STR(msg, "rt_image: cannot write " + dir + "/image.exr: File too large; rt_image: cannot write " +
                       dir + "/image.png: File too large");
    CHECK(slurp(dir + "/image.exr") == old_exr);
    CHECK(slurp(dir + "/image.png") == old_png);
    CHECK(list_dir(dir) == std::set<std::string>({"image.exr", "image.png"}));
    // Without the limit the same write goes through.
    CHECK_STR(rtsim::write_images(dir, "image", nw, nh, noise), "");
    CHECK(slurp(dir + "/image.exr").size() > limit && slurp(dir + "/image.png").size() > limit);
    int w = 0, h = 0;
    std::vector<float> back;
    CHECK_STR(rtsim::read_exr(dir + "/image.exr", w, h, back), "");
    CHECK(w == nw && h == nh && bits_equal(back, noise));
    CHECK(list_dir(dir) == std::set<std::string>({"image.exr", "image.png"}));
}

// Heatmaps: the colour map's lightness rises from end to end, the EXR holds
// the raw values in named channels, the PNG maps min and max to the ends of
// the colour map at an integer scale, with the legend's colour bar below.
static void test_heatmaps(const std::string &dir)
{
    CHECK(mkdir(dir.c_str(), 0700) == 0);
    const unsigned char *map = rtsim::heatmap_colormap();
    auto lin = [](unsigned char c) {
        const double s = c / 255.0;
        return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
    };
    // Relative luminance (Rec. 709 weights) never falls from dark to light
    // (8-bit rounding may repeat a value, rarely).
    double prev = -1.0, first = 0.0, last = 0.0;
    int rising = 0, falling = 0;
    for (int i = 0; i < 256; i++) {
        const double y = 0.2126 * lin(map[3 * i]) + 0.7152 * lin(map[3 * i + 1]) + 0.0722 * lin(map[3 * i + 2]);
        rising += y > prev;
        falling += y < prev;
        prev = y;
        (i == 0 ? first : last) = y;
    }
    CHECK_EQ(falling, 0);
    CHECK(rising > 250);
    CHECK(first < 0.06 && last > 0.7);
    // Violet at the low end (blue above green), yellow at the high end.
    CHECK(map[2] > map[1] && map[3 * 255] > 200 && map[3 * 255 + 1] > 200 && map[3 * 255 + 2] < 120);

    const int w = 20, h = 5;
    std::vector<rtsim::HeatmapChannel> ch(2);
    ch[0].name = "nodes";
    ch[1].name = "tri_tests";
    for (int p = 0; p < w * h; p++) {
        ch[0].values.push_back((float)(3 + p % w));   // 3 (left column) .. 22 (right column)
        ch[1].values.push_back(7.0f);                  // all equal
    }
    CHECK_STR(rtsim::write_heatmaps(dir, "heat", w, h, ch, 2.0), "");
    CHECK(ch[0].lo == 3.0f && ch[0].hi == 22.0f && ch[1].lo == 7.0f && ch[1].hi == 7.0f);
    auto in = OIIO::ImageInput::open(dir + "/heat.exr");
    CHECK(in != nullptr);
    if (in) {
        const OIIO::ImageSpec &spec = in->spec();
        CHECK(spec.width == w && spec.height == h && spec.nchannels == 2 &&
              spec.channelnames == std::vector<std::string>({"nodes", "tri_tests"}));
        std::vector<float> raw((size_t)w * h * 2);
        CHECK(in->read_image(0, 0, 0, 2, OIIO::TypeDesc::FLOAT, raw.data()));
        int same = 0;
        for (int p = 0; p < w * h; p++)
            same += raw[2 * p] == ch[0].values[p] && raw[2 * p + 1] == ch[1].values[p];
        CHECK_EQ(same, w * h);
        in->close();
    }
    int pw = 0, ph = 0;
    std::vector<unsigned char> px;
    CHECK(read_png(dir + "/heat_nodes.png", pw, ph, px));
    const int scale = 13;   // the smallest that makes 20 pixels at least 256 wide
    CHECK(pw == w * scale && ph == h * scale + 40);
    if (pw == w * scale && ph == h * scale + 40) {
        auto at = [&](int x, int y, int k) { return (int)px[((size_t)y * pw + x) * 3 + k]; };
        int ends = 0;
        for (int k = 0; k < 3; k++)
            ends += at(0, 0, k) == map[k] && at(scale - 1, h * scale - 1, k) == map[k] &&
                    at(pw - 1, 0, k) == map[3 * 255 + k] && at(pw - scale, 0, k) == map[3 * 255 + k] &&
                    at(8, h * scale + 8, k) == map[k] && at(pw - 9, h * scale + 8, k) == map[3 * 255 + k];
        CHECK_EQ(ends, 3);
        // The column of value 12 (x = 9): entry round(255 * 9 / 19) = 121.
        CHECK(at(9 * scale + 3, 2, 1) == map[3 * 121 + 1]);
        // The labels: dark text under the bar (a font is installed with the dependencies).
        int dark = 0;
        for (int y = h * scale + 18; y < ph; y++)
            for (int x = 0; x < pw; x++)
                dark += at(x, y, 0) < 128;
        CHECK(dark > 20);
    }
    CHECK(read_png(dir + "/heat_tri_tests.png", pw, ph, px));
    CHECK(px.size() > 3 && px[0] == map[0] && px[1] == map[1] && px[2] == map[2]);
    CHECK(rtsim::write_heatmaps(dir, "heat", w, h + 1, ch).find("values for") != std::string::npos);
}

int main()
{
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    char tmpl[] = "/tmp/rtsim_test_image_XXXXXX";
    if (!mkdtemp(tmpl)) {
        std::printf("mkdtemp failed: %s\n", std::strerror(errno));
        return 1;
    }
    const std::string dir = tmpl;
    const std::vector<float> img = make_image();

    // ---- reference curve sanity (the test's own numbers) --------------------------
    CHECK_EQ(ref_srgb8(0.5f, 0), 188);
    CHECK_EQ(ref_srgb8(1.0f, 0), 255);
    CHECK_EQ(ref_srgb8(0.0f, 0), 0);
    CHECK_EQ(ref_srgb8(0.18f, 0), 118);  // 18% grey
    CHECK_EQ(ref_srgb8(0.0031308f, 0), 10);
    CHECK_EQ(ref_srgb8(0.25f, 1), 188);
    {
        // The two pieces of the curve meet at the boundary.
        double v = 0.0031308;
        double lin = 12.92 * v, pw = 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
        CHECK_NEAR(lin, pw, 1e-6);
    }

    // ---- write, exposure 0 ------------------------------------------------------------
    ImageOptions opt;
    opt.attributes["rtsim:spp"] = "64";
    opt.attributes["rtsim:scene"] = "gradient";
    ImageStats st;
    std::string err = rtsim::write_images(dir, "image", W, H, img, opt, &st);
    CHECK_STR(err, "");
    CHECK(is_file(dir + "/image.exr"));
    CHECK(is_file(dir + "/image.png"));
    {
        std::set<std::string> names = list_dir(dir);
        CHECK_EQ(names.size(), 2);
        CHECK(names.count("image.exr") == 1 && names.count("image.png") == 1);
    }

    // Counts: NaN at (4).R and (5).R, +inf at (4).G, -inf at (4).B.
    CHECK_EQ(st.nan_values, 2);
    CHECK_EQ(st.posinf_values, 1);
    CHECK_EQ(st.neginf_values, 1);
    CHECK_EQ(st.nonfinite_pixels, 2);
    {
        // Independent count of finite values > 1 and < 0.
        uint64_t clipped = 0, negative = 0;
        for (float v : img)
            if (std::isfinite(v)) {
                clipped += v > 1.0f;
                negative += v < 0.0f;
            }
        CHECK_EQ(st.clipped_values, clipped);
        CHECK_EQ(st.negative_values, negative);
        CHECK(clipped >= 3 && negative >= 3);
    }

    // ---- EXR read back bit for bit ---------------------------------------------------------
    {
        int w = 0, h = 0;
        std::vector<float> back;
        CHECK_STR(rtsim::read_exr(dir + "/image.exr", w, h, back), "");
        CHECK_EQ(w, W);
        CHECK_EQ(h, H);
        CHECK(bits_equal(back, img));
        ImageDiff d = rtsim::compare_images(img, back);
        CHECK_EQ(d.differing_pixels, 0);
        CHECK(d.max_abs == 0.0 && d.mean_abs == 0.0 && d.rms == 0.0);
        // The NaN payload and -0 survive.
        CHECK(back.size() == img.size());
        if (back.size() == img.size()) {
            uint32_t u;
            std::memcpy(&u, &back[((size_t)(H - 1) * W + 5) * 3], 4);
            CHECK_EQ(u, 0x7fc01234u);
            CHECK(std::signbit(back[((size_t)(H - 1) * W + 5) * 3 + 2]));
        }

        // Header: FLOAT, 3 channels R,G,B, metadata.
        auto in = OIIO::ImageInput::open(dir + "/image.exr");
        CHECK(in != nullptr);
        if (in) {
            const OIIO::ImageSpec &spec = in->spec();
            CHECK(spec.format == OIIO::TypeDesc::FLOAT);
            CHECK_EQ(spec.nchannels, 3);
            CHECK(spec.channelnames.size() == 3 && spec.channelnames[0] == "R" &&
                  spec.channelnames[1] == "G" && spec.channelnames[2] == "B");
            CHECK_STR(spec.get_string_attribute("rtsim:spp"), "64");
            CHECK_STR(spec.get_string_attribute("rtsim:scene"), "gradient");
            CHECK_STR(spec.get_string_attribute("Software"), "rtsim");
            CHECK_STR(spec.get_string_attribute("compression"), "zip");
            // no creation time (OpenImageIO's default would be the clock's)
            CHECK_STR(spec.get_string_attribute("DateTime"), "");
            in->close();
        }
    }

    // ---- PNG values against the reference curve --------------------------------------------
    std::vector<unsigned char> png0;
    {
        int w = 0, h = 0;
        std::string cs, spp;
        CHECK(read_png(dir + "/image.png", w, h, png0, &cs, &spp));
        CHECK_EQ(w, W);
        CHECK_EQ(h, H);
        CHECK_STR(cs, "sRGB");
        CHECK_STR(spp, "64");
        if (png0.size() == img.size()) {
            int mismatches = 0, maxdev = 0;
            for (size_t i = 0; i < img.size(); ++i) {
                int dev = std::abs((int)png0[i] - ref_srgb8(img[i], 0));
                mismatches += dev != 0;
                if (dev > maxdev)
                    maxdev = dev;
            }
            CHECK_EQ(mismatches, 0);
            CHECK_EQ(maxdev, 0);
            // Gradient is monotonic in red along each row (clamped ends flat).
            bool mono = true;
            for (int x = 1; x < W; ++x)
                mono &= png0[(size_t)x * 3] >= png0[(size_t)(x - 1) * 3];
            CHECK(mono);
            CHECK_EQ(png0[0], 0);                   // red -0.1 clamps to 0
            CHECK_EQ(png0[(size_t)(W - 1) * 3], 255);  // red 1.2 clamps to 255

            const unsigned char *s = &png0[(size_t)(H - 1) * W * 3];
            CHECK_EQ(s[0], 188);  // 0.5
            CHECK_EQ(s[1], 255);  // 1.0
            CHECK_EQ(s[2], 0);    // 0.0
            CHECK_EQ(s[3], 10);   // 0.0031308 (top of the linear segment)
            CHECK_EQ(s[4], 10);   // 0.0031307
            CHECK_EQ(s[5], 10);   // 0.0031309 (power segment, continuous)
            CHECK_EQ(s[6], 118);  // 0.18
            CHECK_EQ(s[7], 137);  // 0.25
            CHECK_EQ(s[8], 99);   // 0.125
            CHECK_EQ(s[9], 255);  // 2.0 clamped
            CHECK_EQ(s[10], 0);   // -0.5 clamped
            CHECK_EQ(s[11], 255); // just above 1
            CHECK_EQ(s[12], 0);   // NaN -> 0
            CHECK_EQ(s[13], 255); // +inf -> 255
            CHECK_EQ(s[14], 0);   // -inf -> 0
            CHECK_EQ(s[15], 0);   // NaN with payload
            CHECK_EQ(s[16], 188); // 0.5
            CHECK_EQ(s[17], 0);   // -0
            CHECK_EQ(s[18], 255); // 1e30
            CHECK_EQ(s[19], 0);   // -1e30
            CHECK_EQ(s[20], 0);   // 1e-30
        }
    }

    // ---- exposure +1 doubles, -1 halves; EXR unaffected --------------------------------------
    {
        ImageOptions o1;
        o1.exposure = 1.0f;
        ImageStats st1;
        CHECK_STR(rtsim::write_images(dir, "exp_plus1", W, H, img, o1, &st1), "");
        int w = 0, h = 0;
        std::vector<unsigned char> png1;
        CHECK(read_png(dir + "/exp_plus1.png", w, h, png1));
        if (png1.size() == img.size()) {
            int mismatches = 0;
            for (size_t i = 0; i < img.size(); ++i)
                mismatches += (int)png1[i] != ref_srgb8(img[i], 1.0);
            CHECK_EQ(mismatches, 0);
            const unsigned char *s = &png1[(size_t)(H - 1) * W * 3];
            CHECK_EQ(s[7], 188);  // 0.25 * 2 = 0.5
            CHECK_EQ(s[8], 137);  // 0.125 * 2 = 0.25
            CHECK_EQ(s[0], 255);  // 0.5 * 2 = 1
            CHECK_EQ(s[6], ref_srgb8(0.36f, 0));
        }
        std::vector<float> back;
        CHECK_STR(rtsim::read_exr(dir + "/exp_plus1.exr", w, h, back), "");
        CHECK(bits_equal(back, img));
        // More values clip at +1 stop; the non-finite counts are unchanged.
        CHECK(st1.clipped_values > st.clipped_values);
        CHECK_EQ(st1.nan_values, 2);
        CHECK_EQ(st1.posinf_values, 1);

        ImageOptions om;
        om.exposure = -1.0f;
        om.exr = false;  // PNG only
        CHECK_STR(rtsim::write_images(dir, "exp_minus1", W, H, img, om), "");
        CHECK(!is_file(dir + "/exp_minus1.exr"));
        std::vector<unsigned char> pngm;
        CHECK(read_png(dir + "/exp_minus1.png", w, h, pngm));
        if (pngm.size() == img.size()) {
            const unsigned char *s = &pngm[(size_t)(H - 1) * W * 3];
            CHECK_EQ(s[0], 137);  // 0.5 / 2 = 0.25
            CHECK_EQ(s[1], 188);  // 1.0 / 2 = 0.5
            CHECK_EQ(s[9], 255);  // 2.0 / 2 = 1.0
            CHECK_EQ(s[22], 137);  // pixel 7 G: 0.5 / 2 = 0.25
            int mismatches = 0;
            for (size_t i = 0; i < img.size(); ++i)
                mismatches += (int)pngm[i] != ref_srgb8(img[i], -1.0);
            CHECK_EQ(mismatches, 0);
        }
    }

    // ---- EXR only; overwrite in place; determinism of the bytes ------------------------------
    {
        ImageOptions oe;
        oe.png = false;
        CHECK_STR(rtsim::write_images(dir, "exr_only", W, H, img, oe), "");
        CHECK(is_file(dir + "/exr_only.exr"));
        CHECK(!is_file(dir + "/exr_only.png"));

        // Writing the same image again over an existing file works and gives
        // the same bytes (no timestamps in the files: checked above).
        std::string a_exr = slurp(dir + "/image.exr"), a_png = slurp(dir + "/image.png");
        CHECK_STR(rtsim::write_images(dir + "/", "image", W, H, img, opt), "");
        CHECK(!a_exr.empty() && slurp(dir + "/image.exr") == a_exr);
        CHECK(!a_png.empty() && slurp(dir + "/image.png") == a_png);

        // Overwrite with a different image: the file changes.
        std::vector<float> img2 = img;
        img2[0] += 0.25f;
        CHECK_STR(rtsim::write_images(dir, "image", W, H, img2, opt), "");
        int w = 0, h = 0;
        std::vector<float> back;
        CHECK_STR(rtsim::read_exr(dir + "/image.exr", w, h, back), "");
        CHECK(bits_equal(back, img2));
        CHECK_STR(rtsim::write_images(dir, "image", W, H, img, opt), "");
    }

    // ---- errors --------------------------------------------------------------------------
    {
        // A "directory" under a regular file.
        const std::string file = dir + "/regular_file";
        { std::ofstream(file) << "not a directory\n"; }
        std::string e = rtsim::write_images(file + "/x", "image", W, H, img);
        std::printf("  unwritable dir error: %s\n", e.c_str());
        CHECK(!e.empty());
        CHECK(contains(e, file + "/x/image.exr"));
        CHECK(contains(e, file + "/x/image.png"));
        CHECK(contains(e, "Not a directory"));
        CHECK(!contains(e, "\n"));

        // Missing directory.
        e = rtsim::write_images(dir + "/no/such/dir", "image", W, H, img);
        CHECK(contains(e, dir + "/no/such/dir/image.exr"));
        CHECK(contains(e, "No such file or directory"));

        // The final name is a directory: rename fails, the temporary goes.
        const std::string blocker = dir + "/blocked.exr";
        CHECK_EQ(mkdir(blocker.c_str(), 0755), 0);
        ImageOptions oe;
        oe.png = false;
        e = rtsim::write_images(dir, "blocked", W, H, img, oe);
        std::printf("  rename error: %s\n", e.c_str());
        CHECK(contains(e, blocker));
        CHECK(contains(e, "rename"));
        rmdir(blocker.c_str());

        // Bad arguments.
        e = rtsim::write_images(dir, "image", W, H, std::vector<float>(10));
        CHECK(contains(e, "framebuffer has 10 floats"));
        e = rtsim::write_images(dir, "image", 0, H, std::vector<float>());
        CHECK(contains(e, "invalid size"));
        e = rtsim::write_images(dir, "a/b", W, H, img);
        CHECK(contains(e, "invalid image base name"));
        e = rtsim::write_images(dir, "", W, H, img);
        CHECK(contains(e, "invalid image base name"));
        ImageOptions onan;
        onan.exposure = std::nanf("");
        e = rtsim::write_images(dir, "image", W, H, img, onan);
        CHECK(contains(e, "exposure"));

        // Reading: missing file, not an image.
        int w = 7, h = 7;
        std::vector<float> back;
        e = rtsim::read_exr(dir + "/missing.exr", w, h, back);
        std::printf("  read error: %s\n", e.c_str());
        CHECK(contains(e, dir + "/missing.exr"));
        CHECK(!contains(e, "\n"));
        CHECK_EQ(w, 7);
        e = rtsim::read_exr(file, w, h, back);
        CHECK(contains(e, file));
        CHECK(!contains(e, "\n"));

        // read_exr of the PNG gives normalised floats.
        e = rtsim::read_exr(dir + "/image.png", w, h, back);
        CHECK_STR(e, "");
        if (back.size() == img.size())
            CHECK_NEAR(back[((size_t)(H - 1) * W) * 3], 188.0 / 255.0, 1e-6);
        unlink(file.c_str());
    }

    // ---- no temporary files left anywhere ------------------------------------------------
    {
        int tmps = 0;
        for (const std::string &n : list_dir(dir))
            tmps += contains(n, ".tmp");
        CHECK_EQ(tmps, 0);
        std::set<std::string> want = {"image.exr", "image.png", "exp_plus1.exr", "exp_plus1.png",
                                      "exp_minus1.png", "exr_only.exr"};
        CHECK(list_dir(dir) == want);
    }

    // ---- compare_images -------------------------------------------------------------------
    {
        ImageDiff d = rtsim::compare_images(img, img);
        CHECK_EQ(d.differing_pixels, 0);
        CHECK(d.mean_abs == 0.0 && d.rms == 0.0 && d.max_abs == 0.0);

        std::vector<float> a(12, 0.5f), b = a;  // 4 pixels
        b[4] = 0.75f;                            // pixel 1, G
        d = rtsim::compare_images(a, b);
        CHECK_EQ(d.differing_pixels, 1);
        CHECK_NEAR(d.max_abs, 0.25, 0.0);
        CHECK_NEAR(d.mean_abs, 0.25 / 12.0, 1e-15);
        CHECK_NEAR(d.rms, std::sqrt(0.0625 / 12.0), 1e-15);

        b[5] = 0.25f;  // same pixel, B
        b[9] = 0.5f + 1e-7f;  // pixel 3, tiny change
        d = rtsim::compare_images(a, b);
        CHECK_EQ(d.differing_pixels, 2);
        CHECK_NEAR(d.max_abs, 0.25, 0.0);

        // -0 vs +0 differ in bits, difference 0.
        std::vector<float> z1(3, 0.0f), z2(3, 0.0f);
        z2[1] = -0.0f;
        d = rtsim::compare_images(z1, z2);
        CHECK_EQ(d.differing_pixels, 1);
        CHECK(d.max_abs == 0.0);

        // Identical NaNs are equal; NaN vs number is an infinite difference.
        std::vector<float> n1(3, std::nanf("")), n2 = n1;
        CHECK_EQ(rtsim::compare_images(n1, n2).differing_pixels, 0);
        n2[0] = 1.0f;
        d = rtsim::compare_images(n1, n2);
        CHECK_EQ(d.differing_pixels, 1);
        CHECK(std::isinf(d.max_abs));

        // Size mismatch.
        d = rtsim::compare_images(a, std::vector<float>(9));
        CHECK_EQ(d.differing_pixels, -1);
        CHECK(std::isinf(d.max_abs));
        CHECK_EQ(rtsim::compare_images({}, {}).differing_pixels, 0);
    }

    // ---- image_mean ---------------------------------------------------------------------------
    {
        CHECK_NEAR(rtsim::image_mean({}), 0.0, 0.0);
        CHECK_NEAR(rtsim::image_mean({0.0f, 0.5f, 1.0f, 1.0f, 0.5f, 0.0f}), 0.5, 0.0);
        CHECK_NEAR(rtsim::image_mean(std::vector<float>(300, 0.1f)), (double)0.1f, 1e-12);
        CHECK(std::isnan(rtsim::image_mean({1.0f, std::nanf(""), 0.0f})));
    }

    // ---- a larger image: speed and round trip ---------------------------------------------------
    {
        const int bw = 640, bh = 480;
        std::vector<float> big((size_t)bw * bh * 3);
        uint32_t s = 12345;
        for (float &v : big) {
            s = s * 1664525u + 1013904223u;
            v = (float)(s >> 8) / 16777216.0f * 1.5f;
        }
        CHECK_STR(rtsim::write_images(dir, "big", bw, bh, big), "");
        int w = 0, h = 0;
        std::vector<float> back;
        CHECK_STR(rtsim::read_exr(dir + "/big.exr", w, h, back), "");
        CHECK(w == bw && h == bh && bits_equal(back, big));
        CHECK_NEAR(rtsim::image_mean(back), rtsim::image_mean(big), 0.0);
        CHECK_NEAR(rtsim::image_mean(big), 0.75, 0.01);
    }

    {
        int tmps = 0;
        for (const std::string &n : list_dir(dir))
            tmps += contains(n, ".tmp");
        CHECK_EQ(tmps, 0);
    }

    test_write_failure(dir);
    test_heatmaps(dir + "/heat");

    remove_tree(dir);
    CHECK(access(dir.c_str(), F_OK) != 0);

    return check_end("sim-image");
}
