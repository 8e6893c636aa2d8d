// Lab figures: panels with titles and colorbars.
#include "kit/figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>

namespace kit {

namespace {
constexpr int kGap = 24, kTitle = 44, kCaption = 40, kBar = 110;
}

/// The width a panel's colorbar takes: the bar and its ticks, or its no-value label if wider.
int bar_width(const Canvas& measure, const Panel& p) {
    if (!p.scale) return 0;
    const double label =
        p.no_value_label.empty()
            ? 0.0
            : 16 + 22 + 10 + measure.text_width(p.no_value_label, text_size::small) + 8;
    return std::max(kBar, int(std::ceil(label)));
}

std::vector<vec2> panel_origins(const std::vector<Panel>& panels, ivec2 size) {
    const Canvas measure(1, 1);
    std::vector<vec2> at;
    float x = kGap;
    for (const Panel& p : panels) {
        at.push_back({x, float(kTitle)});
        x += float(size.x + bar_width(measure, p) + kGap);
    }
    return at;
}

std::optional<PanelPixel> panel_pixel(const std::vector<Panel>& panels, ivec2 size, vec2 q) {
    std::vector<vec2> at = panel_origins(panels, size);
    for (size_t i = 0; i < at.size(); ++i) {
        vec2 local = q - at[i];
        if (local.x >= 0 && local.y >= 0 && local.x < float(size.x) && local.y < float(size.y))
            return PanelPixel{int(i), ivec2(local)};
    }
    return std::nullopt;
}

FigureFit draw_fitted(Canvas& window, const Canvas& figure) {
    constexpr int kHudBar = 48;  // the window's HUD bar (window.cpp)
    float k = std::min(float(window.width()) / float(figure.width()),
                       float(window.height() - kHudBar) / float(figure.height()));
    window.image(figure.to_image(), {0, 0}, k * vec2(figure.width(), figure.height()));
    return {vec2(0.0f), k};
}

FigureFit draw_fitted(Canvas& window, const Canvas& figure, const Stage& stage) {
    const vec2 size(float(figure.width()), float(figure.height()));
    const Box b = fit_box(size, stage.at, stage.size);
    window.image(figure.to_image(), b.at, b.size);
    return {b.at, b.size.x / size.x};
}

Box fit_box(vec2 content, vec2 at, vec2 size) {
    if (!(content.x > 0 && content.y > 0)) return {at, vec2(0.0f)};
    const float k = std::min(size.x / content.x, size.y / content.y);
    const vec2 s = content * k;
    return {at + 0.5f * (size - s), s};
}

void caption_lines(Canvas& c, const Stage& st, float pad, const std::vector<std::string>& parts) {
    const Theme& t = st.theme;
    std::vector<std::string> lines{""};
    for (const std::string& p : parts) {
        const std::string joined = lines.back().empty() ? p : lines.back() + "   " + p;
        if (!lines.back().empty() && c.text_width(joined, t.small()) > st.size.x - 2 * pad)
            lines.push_back(p);
        else lines.back() = joined;
    }
    float y = st.at.y + st.size.y - float(t.small() * 0.6);
    for (size_t i = lines.size(); i-- > 0; y -= float(t.small() * 1.35))
        c.text(vec2(st.at.x + pad, y), lines[i], t.small(), t.muted());
}

void panel_title(Canvas& c, const Box& b, const std::string& title, const Theme& t) {
    const double size = c.fit_size(title, t.body(), t.small(), b.size.x, true);
    // Too long even at the smallest size: shortened at a word, with an ellipsis, never cut.
    std::string shown = title;
    while (c.text_width(shown, size, true) > b.size.x && shown.find(' ') != std::string::npos) {
        shown = shown.substr(0, shown.find_last_of(' ', shown.size() - (shown.size() > 1 ? 2 : 1)));
        while (!shown.empty() && (shown.back() == ':' || shown.back() == ',')) shown.pop_back();
        shown += "…";
    }
    TextBox box(c, b.at - vec2(0.0f, float(t.body() * 1.7)), vec2(b.size.x, float(t.body() * 1.7)));
    c.text(b.at + vec2(0.0f, float(-t.body() * 0.45)), shown, size, t.ink(), Canvas::Align::left,
           true);
}

void themed_colorbar(Canvas& c, vec2 at, vec2 size, const ColorScale& scale,
                     const std::string& title, int ticks, const Theme& t) {
    const float k = float(t.small() / 18);
    if (t.high_contrast)
        c.fill_rect(at - vec2(6 * k, 44 * k), size + vec2(96 * k, 54 * k), vec3(1.0f), 1.0);
    c.colorbar(at, size, scale, title, ticks);
}

void draw_waiting(Canvas& canvas, vec2 at, vec2 size, const std::string& what, const Theme& theme) {
    canvas.fill_rect(at, size, theme.high_contrast ? vec3(0.15f) : vec3(0.86f), 1.0);
    canvas.rect(at, size, theme.muted(), 1.5);
    canvas.text(at + 0.5f * size + vec2(0.0f, float(theme.body() * 0.35)), what, theme.body(),
                theme.high_contrast ? vec3(1.0f) : vec3(0.25f), Canvas::Align::centre);
}

namespace {
bool slide_figures = false;
}

void set_slide_figures(bool on) { slide_figures = on; }

Canvas draw_panels(const std::vector<Panel>& panels, ivec2 size, const std::string& caption_) {
    const std::string& caption = slide_figures ? std::string() : caption_;
    int width = kGap, height = size.y + kTitle + kGap + (caption.empty() ? 0 : kCaption);
    const Canvas measure(1, 1);
    for (const Panel& p : panels) width += size.x + bar_width(measure, p) + kGap;
    Canvas c(width, height);
    c.clear(vec3(1.0f));
    std::vector<vec2> origins = panel_origins(panels, size);
    for (size_t i = 0; i < panels.size(); ++i) {
        const Panel& p = panels[i];
        vec2 at = origins[i];
        float x = at.x;
        c.text({x, kTitle - 12.0f}, p.title, text_size::body, vec3(0.1f), Canvas::Align::left,
               true);
        if (!p.unfinished.empty() || p.image.empty())
            c.not_implemented(at, vec2(size), p.unfinished.empty() ? "no image" : p.unfinished);
        else c.image(p.image, at, vec2(size));
        if (p.scale)
            c.colorbar({x + float(size.x) + 16.0f, kTitle + 30.0f}, {22.0f, float(size.y) - 90.0f},
                       *p.scale, p.scale_title, 5, p.no_value_label);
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
