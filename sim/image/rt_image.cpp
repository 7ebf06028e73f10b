// rt_image.cpp - EXR / PNG output of rtsim framebuffers through OpenImageIO.
// See rt_image.h for the conventions (sRGB curve, exposure, NaN handling,
// checked temporary-file-then-rename writing).
#include "rt_image.h"

#include "rt_atomic_file.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include <unistd.h>

namespace rtsim {

namespace {

// Makes a message one line: newlines become "; ", trailing separators go.
std::string one_line(const std::string &s)
{
    std::string out;
    out.reserve(s.size());
    bool pending_sep = false;
    for (char c : s) {
        if (c == '\n' || c == '\r') {
            pending_sep = !out.empty();
            continue;
        }
        if (pending_sep)
            out += "; ";
        pending_sep = false;
        out += c;
    }
    return out;
}

std::string join_path(const std::string &dir, const std::string &name)
{
    if (dir.empty())
        return name;
    if (dir.back() == '/')
        return dir + name;
    return dir + "/" + name;
}

// IEC 61966-2-1 sRGB encoding of a linear value already clamped to [0,1].
double srgb_encode(double v)
{
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

// Encodes one image (any OIIO format with I/O proxy support, chosen by the
// file name's extension) into memory, then writes the bytes with
// write_file_atomic, which checks every step before the rename. Returns ""
// or a one-line error.
std::string write_one(const std::string &dir, const std::string &file_name,
                      const OIIO::ImageSpec &spec, OIIO::TypeDesc data_type, const void *data)
{
    const std::string final_path = join_path(dir, file_name);
    const std::string prefix = "rt_image: cannot write " + final_path + ": ";

    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(final_path);
    if (!out) {
        std::string msg = OIIO::geterror();
        return one_line(prefix + (msg.empty() ? "no OpenImageIO writer for this format" : msg));
    }
    if (!out->supports("ioproxy"))
        return one_line(prefix + "the OpenImageIO writer cannot write to memory");
    // The writer's own file I/O reports some failures (a full disk under
    // libpng, a sync) as success; in memory there is nothing to fail but
    // the encoding, and the file write below is checked byte for byte.
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput proxy(bytes);
    bool ok = out->set_ioproxy(&proxy) && out->open(final_path, spec) &&
              out->write_image(data_type, data);
    // close() even after a failed write, so the writer's state is released.
    bool closed = out->close();
    if (!ok || !closed) {
        std::string msg = out->geterror();
        if (msg.empty())
            msg = OIIO::geterror();
        if (msg.empty())
            msg = "OpenImageIO reported a failure without a message";
        return one_line(prefix + msg);
    }
    if (bytes.empty())
        return one_line(prefix + "OpenImageIO encoded no bytes");
    const std::string err = write_file_atomic(final_path, bytes.data(), bytes.size());
    return err.empty() ? err : one_line("rt_image: " + err);
}

void add_attributes(OIIO::ImageSpec &spec, const ImageOptions &opt)
{
    if (opt.attributes.find("Software") == opt.attributes.end())
        spec.attribute("Software", "rtsim");
    // OpenImageIO stamps an EXR with the current time (capDate) unless
    // DateTime is set: an empty one keeps the file's bytes a function of the
    // image and its metadata alone.
    if (opt.attributes.find("DateTime") == opt.attributes.end())
        spec.attribute("DateTime", "");
    for (const auto &kv : opt.attributes)
        spec.attribute(kv.first, kv.second);
}

}  // namespace

std::string write_images(const std::string &dir, const std::string &base, int width, int height,
                         const std::vector<float> &rgb, const ImageOptions &opt, ImageStats *stats)
{
    // ---- argument checks ---------------------------------------------------
    if (base.empty() || base.find('/') != std::string::npos)
        return "rt_image: invalid image base name \"" + base + "\" (must be non-empty, no '/')";
    const std::string what = join_path(dir, base);
    if (width <= 0 || height <= 0)
        return "rt_image: cannot write " + what + ": invalid size " + std::to_string(width) + "x" +
               std::to_string(height);
    const size_t npix = (size_t)width * (size_t)height;
    if (rgb.size() / 3 != npix || rgb.size() % 3 != 0)
        return "rt_image: cannot write " + what + ": framebuffer has " + std::to_string(rgb.size()) +
               " floats, expected " + std::to_string(npix) + "*3 for " + std::to_string(width) + "x" +
               std::to_string(height);
    if (!std::isfinite(opt.exposure))
        return "rt_image: cannot write " + what + ": exposure is not finite";

    // ---- statistics and the 8-bit sRGB version --------------------------------
    ImageStats st;
    const double scale = std::exp2((double)opt.exposure);
    std::vector<unsigned char> png;
    if (opt.png)
        png.resize(rgb.size());
    for (size_t p = 0; p < npix; ++p) {
        bool nonfinite = false;
        for (size_t c = 0; c < 3; ++c) {
            const size_t i = p * 3 + c;
            const float x = rgb[i];
            double v;
            if (std::isnan(x)) {
                ++st.nan_values;
                nonfinite = true;
                v = 0.0;
            } else if (std::isinf(x)) {
                nonfinite = true;
                if (x > 0) {
                    ++st.posinf_values;
                    v = 1.0;
                } else {
                    ++st.neginf_values;
                    v = 0.0;
                }
            } else {
                v = (double)x * scale;
                if (v < 0.0) {  // scale > 0, so only for x < 0
                    ++st.negative_values;
                    v = 0.0;
                } else if (v > 1.0) {
                    ++st.clipped_values;
                    v = 1.0;
                }
            }
            if (opt.png)
                png[i] = (unsigned char)std::floor(srgb_encode(v) * 255.0 + 0.5);
        }
        if (nonfinite)
            ++st.nonfinite_pixels;
    }
    if (stats)
        *stats = st;

    // ---- files ------------------------------------------------------------------
    std::string errors;
    auto note = [&errors](const std::string &e) {
        if (e.empty())
            return;
        if (!errors.empty())
            errors += "; ";
        errors += e;
    };

    if (opt.exr) {
        OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
        spec.channelnames = {"R", "G", "B"};
        spec.attribute("compression", "zip");
        spec.attribute("oiio:ColorSpace", "Linear");
        add_attributes(spec, opt);
        note(write_one(dir, base + ".exr", spec, OIIO::TypeDesc::FLOAT, rgb.data()));
    }
    if (opt.png) {
        OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
        spec.channelnames = {"R", "G", "B"};
        spec.attribute("oiio:ColorSpace", "sRGB");
        add_attributes(spec, opt);
        note(write_one(dir, base + ".png", spec, OIIO::TypeDesc::UINT8, png.data()));
    }
    return errors;
}

std::string read_exr(const std::string &path, int &w, int &h, std::vector<float> &rgb)
{
    const std::string prefix = "rt_image: cannot read " + path + ": ";
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
    if (!in) {
        std::string msg = OIIO::geterror();
        return one_line(prefix + (msg.empty() ? "cannot open" : msg));
    }
    const OIIO::ImageSpec &spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1) {
        in->close();
        return one_line(prefix + "unsupported image size " + std::to_string(spec.width) + "x" +
                        std::to_string(spec.height) + "x" + std::to_string(spec.depth));
    }
    const int nch = spec.nchannels;
    if (nch != 1 && nch < 3) {
        in->close();
        return one_line(prefix + "has " + std::to_string(nch) + " channels, need 1 or >= 3");
    }
    const size_t npix = (size_t)spec.width * (size_t)spec.height;
    std::vector<float> data(npix * (nch == 1 ? 1 : 3));
    bool ok = in->read_image(0, 0, 0, nch == 1 ? 1 : 3, OIIO::TypeDesc::FLOAT, data.data());
    std::string msg = ok ? std::string() : in->geterror();
    in->close();
    if (!ok)
        return one_line(prefix + (msg.empty() ? "read failed" : msg));

    w = spec.width;
    h = spec.height;
    if (nch == 1) {
        rgb.resize(npix * 3);
        for (size_t p = 0; p < npix; ++p)
            rgb[p * 3] = rgb[p * 3 + 1] = rgb[p * 3 + 2] = data[p];
    } else {
        rgb.swap(data);
    }
    return "";
}

ImageDiff compare_images(const std::vector<float> &a, const std::vector<float> &b)
{
    ImageDiff d;
    if (a.size() != b.size() || a.size() % 3 != 0) {
        const double inf = std::numeric_limits<double>::infinity();
        d.mean_abs = d.rms = d.max_abs = inf;
        d.differing_pixels = -1;
        return d;
    }
    if (a.empty())
        return d;
    double sum_abs = 0.0, sum_sq = 0.0, max_abs = 0.0;
    int differing = 0;
    const size_t npix = a.size() / 3;
    for (size_t p = 0; p < npix; ++p) {
        bool pixel_differs = false;
        for (size_t c = 0; c < 3; ++c) {
            const size_t i = p * 3 + c;
            uint32_t ba, bb;
            std::memcpy(&ba, &a[i], sizeof ba);
            std::memcpy(&bb, &b[i], sizeof bb);
            if (ba == bb)
                continue;
            pixel_differs = true;
            double diff = std::fabs((double)a[i] - (double)b[i]);
            if (!std::isfinite(diff))
                diff = std::numeric_limits<double>::infinity();
            sum_abs += diff;
            sum_sq += diff * diff;
            if (diff > max_abs)
                max_abs = diff;
        }
        if (pixel_differs)
            ++differing;
    }
    const double n = (double)a.size();
    d.mean_abs = sum_abs / n;
    d.rms = std::sqrt(sum_sq / n);
    d.max_abs = max_abs;
    d.differing_pixels = differing;
    return d;
}

double image_mean(const std::vector<float> &rgb)
{
    if (rgb.empty())
        return 0.0;
    double sum = 0.0;
    for (float x : rgb)
        sum += (double)x;
    return sum / (double)rgb.size();
}

namespace {

// Oklab (L, a, b) to linear sRGB, through LMS (Ottosson's matrices).
void oklab_to_linear_srgb(double L, double a, double b, double rgb[3])
{
    const double l = std::pow(L + 0.3963377774 * a + 0.2158037573 * b, 3.0);
    const double m = std::pow(L - 0.1055613458 * a - 0.0638541728 * b, 3.0);
    const double s = std::pow(L - 0.0894841775 * a - 1.2914855480 * b, 3.0);
    rgb[0] = 4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s;
    rgb[1] = -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s;
    rgb[2] = -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s;
}

struct Colormap {
    unsigned char rgb[256 * 3];
    Colormap()
    {
        const double pi = 3.14159265358979323846;
        for (int i = 0; i < 256; i++) {
            const double t = i / 255.0;
            const double L = 0.27 + 0.64 * t;
            const double hue = (295.0 - 185.0 * t) * pi / 180.0;
            // The largest chroma up to 0.12 + 0.08 t^2 (the yellow end may be
            // vivid) whose colour is in gamut, by bisection.
            double in = 0.0, out = 0.12 + 0.08 * t * t, c[3];
            oklab_to_linear_srgb(L, out * std::cos(hue), out * std::sin(hue), c);
            if (std::min({c[0], c[1], c[2]}) >= 0.0 && std::max({c[0], c[1], c[2]}) <= 1.0)
                in = out;
            for (int k = 0; k < 40 && in != out; k++) {
                const double mid = 0.5 * (in + out);
                oklab_to_linear_srgb(L, mid * std::cos(hue), mid * std::sin(hue), c);
                const bool ok = std::min({c[0], c[1], c[2]}) >= 0.0 && std::max({c[0], c[1], c[2]}) <= 1.0;
                (ok ? in : out) = mid;
            }
            oklab_to_linear_srgb(L, in * std::cos(hue), in * std::sin(hue), c);
            for (int k = 0; k < 3; k++) {
                const double v = std::min(1.0, std::max(0.0, c[k]));
                rgb[3 * i + k] = (unsigned char)std::floor(srgb_encode(v) * 255.0 + 0.5);
            }
        }
    }
};

// A label value: integers as such, others with 3 significant digits.
std::string label_text(double v)
{
    char b[32];
    if (v == std::floor(v) && std::fabs(v) < 1e9)
        std::snprintf(b, sizeof b, "%.0f", v);
    else
        std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

}  // namespace

const unsigned char *heatmap_colormap()
{
    static const Colormap map;
    return map.rgb;
}

std::string write_heatmaps(const std::string &dir, const std::string &base, int width, int height,
                           std::vector<HeatmapChannel> &channels, double label_divisor,
                           const ImageOptions &opt)
{
    const std::string what = join_path(dir, base);
    if (width <= 0 || height <= 0 || channels.empty())
        return "rt_image: cannot write " + what + ".exr: invalid size or no channels";
    const size_t npix = (size_t)width * (size_t)height, nch = channels.size();
    for (const HeatmapChannel &c : channels)
        if (c.values.size() != npix || c.name.empty() || c.name.find('/') != std::string::npos)
            return "rt_image: cannot write " + what + ".exr: channel \"" + c.name + "\" has " +
                   std::to_string(c.values.size()) + " values for " + std::to_string(npix) + " pixels";
    std::string errors;
    auto note = [&errors](const std::string &e) {
        if (!e.empty())
            errors += (errors.empty() ? "" : "; ") + e;
    };

    std::vector<float> raw(npix * nch);
    OIIO::ImageSpec spec(width, height, (int)nch, OIIO::TypeDesc::FLOAT);
    spec.channelnames.clear();
    for (size_t k = 0; k < nch; k++) {
        spec.channelnames.push_back(channels[k].name);
        for (size_t p = 0; p < npix; p++)
            raw[p * nch + k] = channels[k].values[p];
    }
    spec.attribute("compression", "zip");
    add_attributes(spec, opt);
    note(write_one(dir, base + ".exr", spec, OIIO::TypeDesc::FLOAT, raw.data()));

    const unsigned char *map = heatmap_colormap();
    const int scale = std::max(1, (256 + width - 1) / width);
    const int W = width * scale, H = height * scale, legend = 40, margin = 8;
    for (HeatmapChannel &c : channels) {
        const auto mm = std::minmax_element(c.values.begin(), c.values.end());
        c.lo = *mm.first;
        c.hi = *mm.second;
        const double range = (double)c.hi - (double)c.lo;
        std::vector<unsigned char> px((size_t)W * (H + legend) * 3, 255);
        auto put = [&](int x, int y, int entry) {
            for (int k = 0; k < 3; k++)
                px[((size_t)y * W + x) * 3 + k] = map[3 * entry + k];
        };
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                const double v = c.values[(size_t)(y / scale) * width + x / scale];
                put(x, y, range > 0 ? (int)std::lround(255.0 * (v - c.lo) / range) : 0);
            }
        // The legend: the colour bar from min (left) to max (right), then the labels.
        const int bar_w = W - 2 * margin;
        for (int y = H + 4; y < H + 16; y++)
            for (int x = margin; x < margin + bar_w && bar_w > 1; x++)
                put(x, y, (int)std::lround(255.0 * (x - margin) / (bar_w - 1)));
        OIIO::ImageSpec ps(W, H + legend, 3, OIIO::TypeDesc::UINT8);
        ps.channelnames = {"R", "G", "B"};
        ps.attribute("oiio:ColorSpace", "sRGB");
        add_attributes(ps, opt);
        OIIO::ImageBuf buf(ps, px.data());
        const float black[3] = {0.0f, 0.0f, 0.0f};
        const double div = label_divisor > 0 ? label_divisor : 1.0;
        // Without a font the labels are left out (report.html gives the values).
        if (OIIO::ImageBufAlgo::render_text(buf, margin, H + 34, label_text(c.lo / div), 13, "DejaVuSans",
                                            black, OIIO::ImageBufAlgo::TextAlignX::Left))
            OIIO::ImageBufAlgo::render_text(buf, W - margin, H + 34, label_text(c.hi / div), 13,
                                            "DejaVuSans", black, OIIO::ImageBufAlgo::TextAlignX::Right);
        (void)buf.geterror();
        note(write_one(dir, "heat_" + c.name + ".png", ps, OIIO::TypeDesc::UINT8, px.data()));
    }
    return errors;
}

}  // namespace rtsim
