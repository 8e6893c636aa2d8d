// A float image (any number of channels, row-major, top row first) and its files:
// PNG for looking, EXR for numbers, both through OpenImageIO; comparison with tolerances for tests.
#pragma once

#include "kit/math.hpp"

#include <string>
#include <vector>

namespace kit {

/// Pixels as floats, channel-interleaved, row 0 at the top. Colour images hold sRGB-encoded
/// values in [0, 1] (what a PNG stores); data images (depth, steps, error) hold raw numbers.
struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> pixels;

    Image() = default;
    Image(int w, int h, int c, float fill = 0.0f);

    float& at(int x, int y, int c = 0) { return pixels[(size_t(y) * width + x) * channels + c]; }
    float at(int x, int y, int c = 0) const {
        return pixels[(size_t(y) * width + x) * channels + c];
    }
    vec3 rgb(int x, int y) const;             ///< channels 0..2 (a 1-channel image gives grey)
    void set_rgb(int x, int y, vec3 colour);  ///< needs channels >= 3
    bool empty() const { return pixels.empty(); }
};

/// Writes PNG (8-bit, 1 to 4 channels, values clamped to [0, 1], NaN written as 0; alpha is
/// straight) or EXR (32-bit float, zip, any channels, values as they are), by the extension.
/// Throws std::runtime_error naming the file on failure (parent folders are not created).
void write_image(const std::string& path, const Image& img);
/// Reads any image OpenImageIO can read, as floats (8-bit values become [0, 1]).
/// Throws std::runtime_error naming the file and OIIO's reason.
Image read_image(const std::string& path);

/// Result of comparing two images of the same size, channel by channel.
struct ImageDiff {
    bool same_size = false;
    double max_error = 0, mean_error = 0;
    int max_x = 0, max_y = 0;
    long failing_pixels = 0;  ///< pixels with any channel off by more than the tolerance
    long nan_pixels = 0;      ///< pixels where exactly one of the two is NaN
};
/// Two NaNs agree; NaN against a number is a failing `nan_pixels` pixel. Different sizes give
/// same_size = false, max_error = inf and every pixel failing.
ImageDiff compare_images(const Image& a, const Image& b, float tolerance);
/// |a - b| per pixel, scaled, as an RGB image (for failing tests to write beside the inputs);
/// NaN against a number shows magenta. Throws std::invalid_argument if the sizes differ.
Image difference_image(const Image& a, const Image& b, float scale = 1.0f);
/// Number of pixels with a NaN or Inf in any channel.
long count_non_finite(const Image& img);

/// Places images side by side with a gap (all converted to 3 channels, top-aligned).
Image hstack(const std::vector<Image>& images, int gap = 8, vec3 gap_colour = vec3(1.0f));

}  // namespace kit
