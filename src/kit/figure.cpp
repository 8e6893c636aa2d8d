// Lab figures: panels with titles and colorbars.
#include "kit/figure.hpp"

#include <algorithm>
#include <cmath>

namespace kit {

namespace {
constexpr int kGap = 24, kTitle = 44, kCaption = 40, kBar = 110;
}

/// The width a panel's colorbar takes: the bar and its ticks, or its no-value label if wider.
int bar_width(const Canvas& measure, const Panel& p) {
    if (!p.scale) return 0;
    const double label = p.no_value_label.empty() ? 0.0 : 16 + 22 + 10 + measure.text_width(p.no_value_label, text_size::small) + 8;
    return std::max(kBar, int(std::ceil(label)));
}

Canvas draw_panels(const std::vector<Panel>& panels, ivec2 size, const std::string& caption) {
    int width = kGap, height = size.y + kTitle + kGap + (caption.empty() ? 0 : kCaption);
    const Canvas measure(1, 1);
    for (const Panel& p : panels) width += size.x + bar_width(measure, p) + kGap;
    Canvas c(width, height);
    c.clear(vec3(1.0f));
    float x = kGap;
    for (const Panel& p : panels) {
        vec2 at(x, kTitle);
        c.text({x, kTitle - 12.0f}, p.title, text_size::body, vec3(0.1f), Canvas::Align::left, true);
        if (!p.unfinished.empty() || p.image.empty())
            c.not_implemented(at, vec2(size), p.unfinished.empty() ? "no image" : p.unfinished);
        else
            c.image(p.image, at, vec2(size));
        x += float(size.x);
        if (p.scale) {
            c.colorbar({x + 16.0f, kTitle + 30.0f}, {22.0f, float(size.y) - 90.0f}, *p.scale,
                       p.scale_title, 5, p.no_value_label);
            x += float(bar_width(measure, p));
        }
        x += kGap;
    }
    if (!caption.empty())
        c.text({float(kGap), float(height) - 16.0f}, caption, text_size::small, vec3(0.25f));
    return c;
}

Image difference_heatmap(const Image& a, const Image& b, float gain, ColorScale* scale_out) {
    Image d(a.width, a.height, 1);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            vec3 da = abs(a.rgb(x, y) - b.rgb(x, y));
            d.at(x, y) = max_component(da) * gain;
        }
    ColorScale scale{0.0f, 1.0f, Colormap::magma, false};
    if (scale_out) *scale_out = scale;
    return apply_colormap(d, scale);
}

}  // namespace kit
