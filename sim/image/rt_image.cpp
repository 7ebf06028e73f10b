// rt_image.cpp - EXR / PNG output of rtsim framebuffers through OpenImageIO.
// See rt_image.h for the conventions (sRGB curve, exposure, NaN handling,
// checked temporary-file-then-rename writing).
#include "rt_image.h"

#include "rt_atomic_file.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cerrno>
#include <cmath>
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

}  // namespace rtsim
