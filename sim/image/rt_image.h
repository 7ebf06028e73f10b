// rt_image.h - image output of the rtsim renderer through OpenImageIO.
//
// write_images() turns a linear-radiance RGB framebuffer into
//   DIR/BASE.exr  32-bit FLOAT, linear, 3 channels (R,G,B), zip compression,
//                 pixel values written exactly as given (NaN/inf included);
//   DIR/BASE.png  8-bit sRGB: v = linear * 2^exposure, clamped to [0,1]
//                 (NaN -> 0, +inf -> 1, -inf -> 0), then the IEC 61966-2-1
//                 piecewise sRGB transfer function, implemented here (not
//                 ImageBufAlgo::colorconvert, so the result does not depend
//                 on the OpenColorIO configuration of the machine):
//                   s = 12.92 v                       for v <= 0.0031308
//                   s = 1.055 v^(1/2.4) - 0.055       otherwise
//                 computed in double and quantised as floor(s * 255 + 0.5).
// Each file is encoded in memory by OpenImageIO, then written by
// write_file_atomic (sim/io/rt_atomic_file.h): into BASE.exr.tmp.XXXXXX in
// the same directory, every byte, the file size, fsync and close checked,
// then rename()d over the final name. A failed write (a full disk, a file
// size limit) leaves the previous BASE.exr / BASE.png as it was and no
// temporary file, and is reported. The directory must already exist.
//
// The header does not include OpenImageIO; only rt_image.cpp does. Link with
// $(pkg-config --libs OpenImageIO).
#ifndef RTSIM_RT_IMAGE_H
#define RTSIM_RT_IMAGE_H

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rtsim {

struct ImageOptions {
    float exposure = 0.0f;   // stops: PNG value = clamp(linear * 2^exposure) before the sRGB curve
    bool exr = true;         // write BASE.exr
    bool png = true;         // write BASE.png
    // Extra string metadata written into both files (EXR header attributes,
    // PNG tEXt chunks), e.g. {"rtsim:spp", "64"}, {"rtsim:scene", "cornell"}.
    // "Software" = "rtsim" is always added unless given here, and an empty
    // "DateTime" (no creation time in the files, so the same image gives the
    // same bytes).
    std::map<std::string, std::string> attributes;
};

// Counts gathered by write_images() over the input framebuffer (whether or
// not a PNG is written). "values" are single channel values.
struct ImageStats {
    uint64_t nan_values = 0;        // NaN (EXR: kept; PNG: 0)
    uint64_t posinf_values = 0;     // +inf (EXR: kept; PNG: 255)
    uint64_t neginf_values = 0;     // -inf (EXR: kept; PNG: 0)
    uint64_t nonfinite_pixels = 0;  // pixels with at least one NaN/inf channel
    uint64_t clipped_values = 0;    // finite, but > 1 after exposure (PNG: 255)
    uint64_t negative_values = 0;   // finite and < 0 (PNG: 0)
};

// Writes DIR/BASE.exr and/or DIR/BASE.png (see above). rgb holds
// width*height*3 floats, row 0 = top, pixels left to right, channels R,G,B.
// Returns "" on success, otherwise a one-line error naming the file and the
// cause (OpenImageIO's or the system's message). Both files are attempted
// even if the first fails; errors are then joined with "; ". stats, when
// non-null, is filled even on error (after argument checks pass).
std::string write_images(const std::string &dir, const std::string &base, int width, int height,
                         const std::vector<float> &rgb, const ImageOptions &opt = {},
                         ImageStats *stats = nullptr);

// Reads an image (meant for EXR files written by write_images, but any format
// OpenImageIO reads works) as float RGB: the first 3 channels, or a single
// channel replicated to R,G,B. Returns "" or a one-line error.
std::string read_exr(const std::string &path, int &w, int &h, std::vector<float> &rgb);

struct ImageDiff {
    double mean_abs = 0.0;      // mean |a-b| over all channel values
    double rms = 0.0;           // sqrt(mean (a-b)^2)
    double max_abs = 0.0;       // max |a-b|
    int differing_pixels = 0;   // pixels whose channel bit patterns differ
};

// Compares two RGB framebuffers channel by channel. A channel counts as equal
// only when its float bit patterns are equal, so differing_pixels == 0 means
// bit-identical floats (NaN == NaN with the same payload; -0 != +0). A
// differing channel where either value is NaN/inf has difference +inf.
// If the sizes differ, or are not a multiple of 3, differing_pixels is -1 and
// the three metrics are +inf.
ImageDiff compare_images(const std::vector<float> &a, const std::vector<float> &b);

// Mean over all pixels and channels, accumulated in double (0 for an empty
// image; NaN/inf propagate).
double image_mean(const std::vector<float> &rgb);

// ---- heatmaps ------------------------------------------------------------------
//
// The perceptual colour map of the heatmaps: 256 entries, entry 0 for the
// lowest value, 255 for the highest. It is computed (once) in Oklab, whose
// lightness L tracks perceived lightness: L rises linearly from 0.27 to 0.91
// while the hue turns from violet (295 degrees) through blue and green to
// yellow (110 degrees), at the largest chroma up to 0.12 + 0.08 t^2 (t = 0 at
// the low end, 1 at the high end) that stays inside the sRGB gamut, so the
// colours read in order and stay in order in grey (a viridis-like map).
// Entries are 8-bit sRGB, R, G, B.
const unsigned char *heatmap_colormap();

// One per-pixel quantity of a heatmap: its name (the EXR channel, the PNG
// file heat_<name>.png) and width*height values, row 0 at the top.
struct HeatmapChannel {
    std::string name;
    std::vector<float> values;
    float lo = 0.0f, hi = 0.0f;   // filled by write_heatmaps: the values' min and max
};

// Writes DIR/BASE.exr with every channel as a FLOAT channel of that name
// (the values exactly as given) and, per channel, DIR/heat_<name>.png: the
// values through the colour map (min -> entry 0, max -> entry 255; all
// equal -> entry 0), each pixel scale x scale (scale = the smallest integer
// that makes the image at least 256 pixels wide), with a legend strip below
// it: the colour bar from min to max and, when a font is found (DejaVu Sans
// through OpenImageIO's render_text), the two values as labels, each
// divided by label_divisor (the labels are per sample when the values are
// sums over samples). Returns "" or the one-line errors joined with "; ".
std::string write_heatmaps(const std::string &dir, const std::string &base, int width, int height,
                           std::vector<HeatmapChannel> &channels, double label_divisor = 1.0,
                           const ImageOptions &opt = {});

}  // namespace rtsim

#endif  // RTSIM_RT_IMAGE_H
