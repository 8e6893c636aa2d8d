// Colouring a field slice with iso-lines.
#include "kit/slice.hpp"

#include "kit/colormap.hpp"

namespace kit {

Image colour_slice(const Image& values, float spacing, float pixel_size) {
    Image out(values.width, values.height, 3);
    const vec3 outside(0.93f, 0.62f, 0.33f), inside(0.36f, 0.62f, 0.87f);
    for (int y = 0; y < values.height; ++y)
        for (int x = 0; x < values.width; ++x) {
            float d = values.at(x, y);
            if (!std::isfinite(d)) {
                out.set_rgb(x, y, no_value_colour);
                continue;
            }
            vec3 c = d > 0 ? outside : inside;
            c *= 1.0f - 0.35f * std::exp(-2.5f * std::abs(d));  // darker near the surface
            float band = std::abs(d / spacing - std::round(d / spacing));  // 0 on an iso-line
            float line_px = band * spacing / pixel_size;                   // pixels from the line
            c = mix(c * 0.55f, c, clamp(line_px - 0.5f, 0.0f, 1.0f));
            float zero_px = std::abs(d) / pixel_size;
            c = mix(vec3(1.0f), c, clamp(zero_px - 1.0f, 0.0f, 1.0f));
            out.set_rgb(x, y, c);
        }
    return out;
}

}  // namespace kit
