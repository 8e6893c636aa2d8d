// Colormaps for data images: viridis and magma (perceptually uniform, CC0, the default) and
// turbo (Apache-2.0, an option). Licence notices: src/kit/colormap_data.inc and README.
#pragma once

#include "kit/image.hpp"

#include <string>

namespace kit {

enum class Colormap { viridis, magma, turbo };

/// The colour reserved for "no value" (NaN, a miss, a spent step budget, not implemented):
/// a grey that none of the maps produce.
inline constexpr vec3 no_value_colour{0.55f, 0.55f, 0.55f};

/// The map's colour at t in [0, 1] (clamped), sRGB-encoded, linearly interpolated in the table.
/// A NaN t gives no_value_colour.
vec3 colormap(Colormap map, float t);
/// Parses "viridis", "magma" or "turbo"; throws std::invalid_argument naming the choices.
Colormap colormap_from_name(const std::string& name);
const char* colormap_name(Colormap map);

/// A value range mapped onto the colormap; `log` maps log10(v) linearly (needs lo > 0).
struct ColorScale {
    float lo = 0.0f, hi = 1.0f;
    Colormap map = Colormap::viridis;
    bool log = false;
    float
    to_unit(float v) const;  ///< where v falls in [0, 1], NaN for a NaN or non-positive log value
};

/// Colours a 1-channel data image with a scale. Non-finite pixels (and any pixel where
/// `mask` is given and zero) get no_value_colour. The result has 3 channels.
Image apply_colormap(const Image& data, const ColorScale& scale, const Image* mask = nullptr);

}  // namespace kit
