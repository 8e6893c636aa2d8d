// A 2D slice through a 3D field: sample it on a plane, colour it with iso-lines (outside warm,
// inside cool, the surface bold), and measure | |grad f| - 1 |, which is 0 where f is a distance.
#pragma once

#include "kit/image.hpp"
#include "kit/trace.hpp"
#include "kit/parallel.hpp"

namespace kit {

/// A rectangle of a plane: point(u, v) = origin + u * axis_u + v * axis_v, u, v in [lo, hi].
struct SlicePlane {
    vec3 origin{0.0f};
    vec3 axis_u{1, 0, 0}, axis_v{0, 1, 0};
    vec2 lo{-4.0f, -2.25f}, hi{4.0f, 2.25f};
    vec3 point(vec2 uv) const { return origin + uv.x * axis_u + uv.y * axis_v; }
    /// The world point at the centre of pixel (x, y) of a w x h image (row 0 at v = hi).
    vec3 pixel_point(int x, int y, int w, int h) const {
        return point({lo.x + (hi.x - lo.x) * (float(x) + 0.5f) / float(w),
                      hi.y - (hi.y - lo.y) * (float(y) + 0.5f) / float(h)});
    }
    float pixel_size(int w) const { return (hi.x - lo.x) / float(w); }
};

/// The field's values on the slice (1 channel), evaluated on all cores.
template <class Sdf> Image sample_slice(const Sdf& f, const SlicePlane& plane, int w, int h) {
    Image img(w, h, 1);
    parallel_tiles(w, h, 32, 0, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) img.at(x, y) = f(plane.pixel_point(x, y, w, h));
    });
    return img;
}

/// | |grad f| - 1 | on the slice, by central differences with step `h_step` in 3D: 0 where f
/// is an exact distance, larger where it is only a bound (or not even that).
template <class Sdf>
Image gradient_error_slice(const Sdf& f, const SlicePlane& plane, int w, int h, float h_step) {
    Image img(w, h, 1);
    parallel_tiles(w, h, 32, 0, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                vec3 p = plane.pixel_point(x, y, w, h);
                vec3 g(f(p + vec3(h_step, 0, 0)) - f(p - vec3(h_step, 0, 0)),
                       f(p + vec3(0, h_step, 0)) - f(p - vec3(0, h_step, 0)),
                       f(p + vec3(0, 0, h_step)) - f(p - vec3(0, 0, h_step)));
                img.at(x, y) = std::abs(length(g) / (2.0f * h_step) - 1.0f);
            }
    });
    return img;
}

/// Colours slice values: orange outside, blue inside, darker bands every `spacing`, thin
/// iso-lines at multiples of `spacing` and a bold white zero line (the surface).
/// Non-finite values get no_value_colour. `pixel_size` is the slice's world size of a pixel.
Image colour_slice(const Image& values, float spacing, float pixel_size);

}  // namespace kit
