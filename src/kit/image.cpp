// Float images in memory, and the comparisons the tests use: per-channel error with a
// tolerance, a visible difference image, NaN counting. (Their files: image_file.cpp.)
#include "kit/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace kit {

namespace {
std::string size_text(const Image& img) {
    return std::to_string(img.width) + "x" + std::to_string(img.height) + "x" +
           std::to_string(img.channels);
}
}  // namespace

Image::Image(int w, int h, int c, float fill) : width(w), height(h), channels(c) {
    if (w < 0 || h < 0 || c < 0)
        throw std::invalid_argument("Image: negative size " + size_text(*this));
    pixels.assign(size_t(w) * h * c, fill);
}

vec3 Image::rgb(int x, int y) const {
    if (channels >= 3) return {at(x, y, 0), at(x, y, 1), at(x, y, 2)};
    return vec3(at(x, y, 0));
}

void Image::set_rgb(int x, int y, vec3 colour) {
    if (channels < 3)
        throw std::logic_error("Image::set_rgb needs 3 or more channels, the image has " +
                               std::to_string(channels));
    at(x, y, 0) = colour.r;
    at(x, y, 1) = colour.g;
    at(x, y, 2) = colour.b;
}

ImageDiff compare_images(const Image& a, const Image& b, float tolerance) {
    ImageDiff d;
    d.same_size = a.width == b.width && a.height == b.height && a.channels == b.channels;
    if (!d.same_size) {  // make every figure say "different" so no check passes by accident
        d.max_error = std::numeric_limits<double>::infinity();
        d.failing_pixels = std::max(long(a.width) * a.height, long(b.width) * b.height);
        return d;
    }
    double sum = 0;
    long counted = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            bool fails = false, one_nan = false;
            for (int c = 0; c < a.channels; ++c) {
                const float va = a.at(x, y, c), vb = b.at(x, y, c);
                if (std::isnan(va) || std::isnan(vb)) {
                    one_nan = one_nan || std::isnan(va) != std::isnan(vb);
                    continue;  // two NaNs agree; NaN against a number is counted below
                }
                const double e = va == vb ? 0.0 : std::abs(double(va) - double(vb));
                sum += e;
                ++counted;
                if (e > tolerance) fails = true;
                if (e > d.max_error) {
                    d.max_error = e;
                    d.max_x = x;
                    d.max_y = y;
                }
            }
            d.nan_pixels += one_nan;
            d.failing_pixels += fails || one_nan;
        }
    d.mean_error = counted ? sum / double(counted) : 0.0;
    return d;
}

Image difference_image(const Image& a, const Image& b, float scale) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels)
        throw std::invalid_argument("difference_image: sizes differ (" + size_text(a) + " vs " +
                                    size_text(b) + ")");
    Image d(a.width, a.height, 3);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            vec3 diff(0.0f);
            float other = 0;  // grey channels, alpha and beyond: shown in all three colours
            bool one_nan = false;
            for (int c = 0; c < a.channels; ++c) {
                const float va = a.at(x, y, c), vb = b.at(x, y, c);
                one_nan = one_nan || std::isnan(va) != std::isnan(vb);
                const float e = (std::isnan(va) || va == vb) ? 0.0f : std::abs(va - vb) * scale;
                if (a.channels >= 3 && c < 3) diff[c] = e;
                else other = std::max(other, e);
            }
            d.set_rgb(x, y, one_nan ? vec3(1.0f, 0.0f, 1.0f) : max(diff, vec3(other)));
        }
    return d;
}

long count_non_finite(const Image& img) {
    long n = 0;
    for (size_t i = 0; i + img.channels <= img.pixels.size() && img.channels > 0; i += img.channels)
        n += std::any_of(img.pixels.begin() + i, img.pixels.begin() + i + img.channels,
                         [](float v) { return !std::isfinite(v); });
    return n;
}

Image hstack(const std::vector<Image>& images, int gap, vec3 gap_colour) {
    if (images.empty()) return {};
    int width = gap * int(images.size() - 1), height = 0;
    for (const Image& img : images) {
        width += img.width;
        height = std::max(height, img.height);
    }
    Image out(width, height, 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) out.set_rgb(x, y, gap_colour);
    int left = 0;
    for (const Image& img : images) {
        if (img.channels > 0)
            for (int y = 0; y < img.height; ++y)
                for (int x = 0; x < img.width; ++x) out.set_rgb(left + x, y, img.rgb(x, y));
        left += img.width + gap;
    }
    return out;
}

}  // namespace kit
