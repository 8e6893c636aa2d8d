// Colormap lookup (tables in colormap_data.inc), value scales, and colouring of data images.
// Tables are sRGB-encoded; interpolation happens between neighbouring sRGB entries.
#include "kit/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kit {
namespace {

#include "kit/colormap_data.inc"

const float (*table(Colormap map))[3] {
    switch (map) {
    case Colormap::viridis: return viridis_data;
    case Colormap::magma: return magma_data;
    case Colormap::turbo: return turbo_data;
    }
    return viridis_data;
}

}  // namespace

vec3 colormap(Colormap map, float t) {
    if (std::isnan(t)) return no_value_colour;
    const float(*rgb)[3] = table(map);
    const float x = clamp(t, 0.0f, 1.0f) * 255.0f;
    const int i = std::min(int(x), 254);
    const float f = x - float(i);
    const vec3 a{rgb[i][0], rgb[i][1], rgb[i][2]};
    const vec3 b{rgb[i + 1][0], rgb[i + 1][1], rgb[i + 1][2]};
    return mix(a, b, f);
}

Colormap colormap_from_name(const std::string& name) {
    for (Colormap m : {Colormap::viridis, Colormap::magma, Colormap::turbo})
        if (name == colormap_name(m)) return m;
    throw std::invalid_argument("unknown colormap '" + name + "' (choose viridis, magma or turbo)");
}

const char* colormap_name(Colormap map) {
    switch (map) {
    case Colormap::viridis: return "viridis";
    case Colormap::magma: return "magma";
    case Colormap::turbo: return "turbo";
    }
    return "viridis";
}

float ColorScale::to_unit(float v) const {
    if (std::isnan(v)) return NAN;
    double a = lo, b = hi, x = v;
    if (log) {
        if (v <= 0.0f || lo <= 0.0f || hi <= 0.0f) return NAN;
        a = std::log10(a), b = std::log10(b), x = std::log10(x);
    }
    if (b == a) return x < a ? 0.0f : x > b ? 1.0f : 0.5f;  // empty range: below, at, above
    return float(std::clamp((x - a) / (b - a), 0.0, 1.0));
}

Image apply_colormap(const Image& data, const ColorScale& scale, const Image* mask) {
    if (data.channels != 1 && !data.empty())
        throw std::invalid_argument("apply_colormap: needs a 1-channel data image, got " +
                                    std::to_string(data.channels) + " channels");
    if (mask && (mask->width != data.width || mask->height != data.height))
        throw std::invalid_argument("apply_colormap: mask size differs from the data size");
    Image out(data.width, data.height, 3);
    for (int y = 0; y < data.height; ++y)
        for (int x = 0; x < data.width; ++x) {
            const float v = data.at(x, y);
            const bool masked = mask && mask->at(x, y, 0) == 0.0f;
            out.set_rgb(x, y,
                        masked || !std::isfinite(v) ? no_value_colour
                                                    : colormap(scale.map, scale.to_unit(v)));
        }
    return out;
}

}  // namespace kit
