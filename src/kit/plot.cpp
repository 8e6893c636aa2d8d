// Line plots for the labs' "error against run time" figures: axes, ticks, grid, legend, labels.
// Everything is drawn through Canvas, so the PNG and the SVG of a plot come from the same code.
#include "kit/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace kit {
namespace {

/// Okabe & Ito's colour-blind-safe qualitative palette, ordered for a white background
/// (yellow last: it is faint on white).
const vec3 palette[] = {{0.000f, 0.447f, 0.698f}, {0.835f, 0.369f, 0.000f},
                        {0.000f, 0.620f, 0.451f}, {0.902f, 0.624f, 0.000f},
                        {0.800f, 0.475f, 0.655f}, {0.337f, 0.706f, 0.914f},
                        {0.000f, 0.000f, 0.000f}, {0.941f, 0.894f, 0.259f}};
constexpr int marker_shapes = 7;  // circle, square, triangle, diamond, down-triangle, plus, cross
const vec3 ink{0.15f, 0.15f, 0.15f};

vec3 series_colour(size_t i) { return palette[i % std::size(palette)]; }

void marker(Canvas& c, vec2 p, int shape, vec3 colour, double r) {
    cairo_t* cr = c.cr();
    cairo_new_path(cr);
    const auto poly = [&](std::initializer_list<vec2> pts) {
        for (vec2 q : pts) cairo_line_to(cr, p.x + q.x * r, p.y + q.y * r);
        cairo_close_path(cr);
    };
    switch (shape % marker_shapes) {
    case 0: cairo_arc(cr, p.x, p.y, r, 0, 2 * M_PI); break;
    case 1: poly({{-0.85f, -0.85f}, {0.85f, -0.85f}, {0.85f, 0.85f}, {-0.85f, 0.85f}}); break;
    case 2: poly({{0, -1.2f}, {1.1f, 0.75f}, {-1.1f, 0.75f}}); break;
    case 3: poly({{0, -1.25f}, {1.0f, 0}, {0, 1.25f}, {-1.0f, 0}}); break;
    case 4: poly({{0, 1.2f}, {1.1f, -0.75f}, {-1.1f, -0.75f}}); break;
    case 5:
        c.line(p - vec2(r * 1.2, 0), p + vec2(r * 1.2, 0), colour, 0.5 * r);
        c.line(p - vec2(0, r * 1.2), p + vec2(0, r * 1.2), colour, 0.5 * r);
        return;
    default:
        c.line(p - vec2(r), p + vec2(r), colour, 0.5 * r);
        c.line(p + vec2(-r, r), p + vec2(r, -r), colour, 0.5 * r);
        return;
    }
    cairo_set_source_rgb(cr, colour.x, colour.y, colour.z);
    cairo_fill(cr);
}

/// One axis: data value -> "axis space" (log10 on log axes), the visible range there, ticks.
struct Axis {
    bool log = false;
    double lo = 0, hi = 1;  // in axis space
    bool valid(double v) const { return std::isfinite(v) && (!log || v > 0); }
    double to_axis(double v) const { return log ? std::log10(v) : v; }
    double unit(double v) const { return (to_axis(v) - lo) / (hi - lo); }  // 0..1 across the axes
    Ticks ticks(int count) const {
        return log ? log_ticks(std::pow(10.0, lo), std::pow(10.0, hi), count)
                   : linear_ticks(lo, hi, count);
    }
};

/// The visible range around [a, b] (axis space): padded by 5%, widened when empty.
void set_range(Axis& ax, double a, double b) {
    if (!(b - a > 1e-12 * std::max(std::abs(a), std::abs(b)))) {
        const double half = ax.log ? 0.5 : (a != 0 ? 0.1 * std::abs(a) : 1.0);
        a -= half, b += half;
    }
    const double pad = 0.05 * (b - a);
    ax.lo = std::isfinite(a - pad) ? a - pad : a;
    ax.hi = std::isfinite(b + pad) ? b + pad : b;
}

/// A series' valid points in data space, split into runs where invalid points break the line.
std::vector<std::vector<dvec2>> runs(const Series& s, const Axis& x, const Axis& y) {
    std::vector<std::vector<dvec2>> out(1);
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
        if (x.valid(s.x[i]) && y.valid(s.y[i])) out.back().push_back({s.x[i], s.y[i]});
        else if (!out.back().empty()) out.emplace_back();
    }
    if (out.back().empty()) out.pop_back();
    return out;
}

struct Box {
    vec2 corner, size;
    bool contains(vec2 p) const {
        return p.x >= corner.x && p.x <= corner.x + size.x && p.y >= corner.y &&
               p.y <= corner.y + size.y;
    }
};

bool intersects(const Box& a, const Box& b) {
    return a.corner.x < b.corner.x + b.size.x && b.corner.x < a.corner.x + a.size.x &&
           a.corner.y < b.corner.y + b.size.y && b.corner.y < a.corner.y + a.size.y;
}

/// The series' point labels, each in the first free spot around its marker: right, left, above,
/// below, then the diagonals. First a spot clear of lines too, then one that only covers a line
/// (drawn on a light backing); never over another label, a marker or the legend.
template <class ToScreen> void draw_point_labels(Canvas& canvas, const PlotSpec& spec,
                                                 const Box& axes, const std::optional<Box>& legend,
                                                 const ToScreen& to_screen, const Axis& xa,
                                                 const Axis& ya, double s) {
    const double fs = std::max(text_size::small, text_size::small * s), r = 4.8 * s, gap = 5 * s;
    const float height = float(fs), pad = float(2 * s);  // ascenders to descenders
    std::vector<Box> markers, taken;
    std::vector<std::pair<vec2, vec2>> segments;
    for (const Series& sr : spec.series)
        for (const auto& run : runs(sr, xa, ya))
            for (size_t i = 0; i < run.size(); ++i) {
                const vec2 p = to_screen(run[i]);
                markers.push_back({p - vec2(r), vec2(2 * r)});
                if (i > 0) segments.push_back({to_screen(run[i - 1]), p});
            }
    if (legend) taken.push_back(*legend);
    const auto on_line = [&](const Box& b) {
        for (const auto& [q, p] : segments)
            for (int k = 0; k <= 24; ++k)
                if (b.contains(mix(q, p, k / 24.0f))) return true;
        return false;
    };
    const auto free_of = [&](const Box& b, const std::vector<Box>& boxes) {
        return std::none_of(boxes.begin(), boxes.end(),
                            [&](const Box& o) { return intersects(b, o); });
    };
    const Box inside{axes.corner + vec2(pad), axes.size - vec2(2 * pad)};
    for (size_t i = 0; i < spec.series.size(); ++i) {
        const Series& sr = spec.series[i];
        const vec3 colour = mix(series_colour(i), ink, 0.35f);
        for (size_t j = 0; j < std::min({sr.x.size(), sr.y.size(), sr.labels.size()}); ++j) {
            if (sr.labels[j].empty() || !xa.valid(sr.x[j]) || !ya.valid(sr.y[j])) continue;
            const vec2 p = to_screen({sr.x[j], sr.y[j]});
            const float w = float(canvas.text_width(sr.labels[j], fs)), d = float(r + gap);
            const vec2 size(w + 2 * pad, height + 2 * pad);
            std::vector<Box> spots;  // the label's box (with its padding), in order of preference
            for (vec2 c :
                 {vec2(p.x + d, p.y - size.y / 2), vec2(p.x - d - size.x, p.y - size.y / 2),
                  vec2(p.x - size.x / 2, p.y - d - size.y), vec2(p.x - size.x / 2, p.y + d),
                  vec2(p.x + d, p.y - d - size.y), vec2(p.x + d, p.y + d),
                  vec2(p.x - d - size.x, p.y - d - size.y), vec2(p.x - d - size.x, p.y + d)})
                spots.push_back({c, size});
            const auto fits = [&](const Box& b) {
                return inside.contains(b.corner) && inside.contains(b.corner + b.size) &&
                       free_of(b, taken) && free_of(b, markers);
            };
            std::optional<Box> spot;
            for (const Box& b : spots)
                if (!spot && fits(b) && !on_line(b)) spot = b;
            for (const Box& b : spots)
                if (!spot && fits(b)) spot = b;
            if (!spot) continue;
            taken.push_back(*spot);
            canvas.fill_rect(spot->corner, spot->size, vec3(1.0f), 0.8);
            canvas.text(spot->corner + vec2(pad, pad + 0.76f * float(fs)), sr.labels[j], fs,
                        colour);
        }
    }
}

}  // namespace

void draw_plot(Canvas& canvas, vec2 corner, vec2 size, const PlotSpec& spec) {
    // Sizes scale with the plot (1 at the default 960x640) but text stays readable when small.
    const double s = std::clamp(std::min(size.x / 960.0, size.y / 640.0), 0.8, 2.0);
    const double tick_fs = std::max(text_size::small, 1.1 * text_size::small * s);
    const double label_fs = std::max(text_size::small, text_size::body * s);
    const double title_fs = std::max(text_size::body, text_size::title * s), legend_fs = tick_fs;
    canvas.fill_rect(corner, size, vec3(1.0f));

    // ---- data and ranges ----
    Axis xa{spec.log_x}, ya{spec.log_y};
    std::vector<std::vector<std::vector<dvec2>>> data;
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    bool any_finite = false;
    for (const Series& sr : spec.series) {
        data.push_back(runs(sr, xa, ya));
        for (size_t i = 0; i < std::min(sr.x.size(), sr.y.size()); ++i)
            any_finite |= std::isfinite(sr.x[i]) && std::isfinite(sr.y[i]);
        for (const auto& run : data.back())
            for (dvec2 p : run) {
                x0 = std::min(x0, xa.to_axis(p.x)), x1 = std::max(x1, xa.to_axis(p.x));
                y0 = std::min(y0, ya.to_axis(p.y)), y1 = std::max(y1, ya.to_axis(p.y));
            }
    }
    const bool has_data = x0 <= x1;
    if (has_data) set_range(xa, x0, x1), set_range(ya, y0, y1);

    // ---- layout: margins from the tick labels, the legend inside or outside ----
    const Ticks xt = has_data ? xa.ticks(std::max(2, int(size.x / 140))) : Ticks{};
    const Ticks yt = has_data ? ya.ticks(std::max(2, int(size.y / 110))) : Ticks{};
    double ylab_w = 0;
    for (const auto& l : yt.labels) ylab_w = std::max(ylab_w, canvas.text_width(l, tick_fs));
    const double tick_len = 7 * s, gap = 6 * s;
    const double left =
        16 * s + (spec.y_label.empty() ? 0 : 1.4 * label_fs) + ylab_w + tick_len + gap;
    const double bottom =
        tick_len + gap + 1.3 * tick_fs + (spec.x_label.empty() ? 0 : 1.6 * label_fs) + 12 * s;
    const double top = spec.title.empty() ? 20 * s : 2.0 * title_fs;
    double right = 28 * s;

    std::vector<size_t> entries;  // series shown in the legend
    double name_w = 0;
    for (size_t i = 0; i < spec.series.size(); ++i)
        if (!spec.series[i].name.empty()) {
            entries.push_back(i);
            name_w = std::max(name_w, canvas.text_width(spec.series[i].name, legend_fs));
        }
    const double row = 1.5 * legend_fs, sample = 40 * s, lpad = 10 * s;
    const vec2 lsize(2 * lpad + sample + 8 * s + name_w,
                     2 * lpad + row * (double(entries.size()) - 1) + legend_fs);

    Box axes;
    const auto place_axes = [&] {
        axes.corner = corner + vec2(left, top);
        axes.size = max(size - vec2(left + right, top + bottom), vec2(20.0f));
    };
    place_axes();
    const auto to_screen = [&](dvec2 p) {
        return axes.corner + vec2(xa.unit(p.x) * axes.size.x, (1 - ya.unit(p.y)) * axes.size.y);
    };
    const auto overlaps = [&](const Box& b) {
        const Box grown{b.corner - vec2(4 * s), b.size + vec2(8 * s)};
        for (const auto& series : data)
            for (const auto& run : series)
                for (size_t i = 0; i < run.size(); ++i) {
                    const vec2 p = to_screen(run[i]);
                    if (grown.contains(p)) return true;
                    if (i == 0) continue;
                    const vec2 q = to_screen(run[i - 1]);
                    for (int k = 1; k < 16; ++k)
                        if (grown.contains(mix(q, p, k / 16.0f))) return true;
                }
        return false;
    };
    std::optional<Box> legend;
    if (!entries.empty() && has_data) {
        const float m = float(10 * s);
        const vec2 a = axes.corner, z = axes.corner + axes.size;
        for (vec2 c :
             {vec2(z.x - m - lsize.x, a.y + m), vec2(a.x + m, a.y + m),
              vec2(z.x - m - lsize.x, z.y - m - lsize.y), vec2(a.x + m, z.y - m - lsize.y)})
            if (!legend && !overlaps({c, lsize})) legend = Box{c, lsize};
        if (!legend && size.x - left - right - lsize.x - 16 * s > 0.45 * size.x) {
            right += lsize.x + 16 * s;  // outside, to the right of the axes
            place_axes();
            legend = Box{vec2(axes.corner.x + axes.size.x + 16 * s, axes.corner.y), lsize};
        }
        if (!legend)
            legend = Box{axes.corner + vec2(axes.size.x - 10 * s - lsize.x, 10 * s), lsize};
    }

    // ---- grid, series, frame, ticks ----
    const vec2 a = axes.corner, z = axes.corner + axes.size;
    const auto xpos = [&](double v) { return float(a.x + xa.unit(v) * axes.size.x); };
    const auto ypos = [&](double v) { return float(z.y - ya.unit(v) * axes.size.y); };
    for (double v : xt.minor) canvas.line({xpos(v), a.y}, {xpos(v), z.y}, vec3(0.95f), 1);
    for (double v : yt.minor) canvas.line({a.x, ypos(v)}, {z.x, ypos(v)}, vec3(0.95f), 1);
    for (double v : xt.major) canvas.line({xpos(v), a.y}, {xpos(v), z.y}, vec3(0.86f), 1);
    for (double v : yt.major) canvas.line({a.x, ypos(v)}, {z.x, ypos(v)}, vec3(0.86f), 1);

    cairo_t* cr = canvas.cr();
    cairo_save(cr);
    cairo_rectangle(cr, a.x, a.y, axes.size.x, axes.size.y);
    cairo_clip(cr);
    for (size_t i = 0; i < data.size(); ++i)
        for (const auto& run : data[i]) {
            std::vector<vec2> pts;
            for (dvec2 p : run) pts.push_back(to_screen(p));
            if (spec.series[i].line && pts.size() > 1)
                canvas.polyline(pts, series_colour(i), 2.4 * s);
            if (spec.series[i].markers || pts.size() == 1)  // a lone point is always visible
                for (vec2 p : pts) marker(canvas, p, int(i), series_colour(i), 4.8 * s);
        }
    cairo_restore(cr);
    canvas.rect(a, axes.size, ink, 1.5 * s);
    if (has_data) draw_point_labels(canvas, spec, axes, legend, to_screen, xa, ya, s);

    for (double v : xt.minor)
        canvas.line({xpos(v), z.y}, {xpos(v), z.y + tick_len * 0.55f}, ink, 1 * s);
    for (double v : yt.minor)
        canvas.line({a.x, ypos(v)}, {a.x - tick_len * 0.55f, ypos(v)}, ink, 1 * s);
    for (size_t i = 0; i < xt.major.size(); ++i) {
        const float x = xpos(xt.major[i]);
        canvas.line({x, z.y}, {x, z.y + tick_len}, ink, 1.5 * s);
        canvas.text({x, float(z.y + tick_len + gap + tick_fs)}, xt.labels[i], tick_fs, ink,
                    Canvas::Align::centre);
    }
    for (size_t i = 0; i < yt.major.size(); ++i) {
        const float y = ypos(yt.major[i]);
        canvas.line({a.x, y}, {a.x - tick_len, y}, ink, 1.5 * s);
        canvas.text({float(a.x - tick_len - gap), float(y + 0.36 * tick_fs)}, yt.labels[i], tick_fs,
                    ink, Canvas::Align::right);
    }
    if (!has_data) {
        const char* note = any_finite ? "no data (log axes skip values <= 0)" : "no data";
        canvas.text((a + z) * 0.5f, note, label_fs, vec3(0.45f), Canvas::Align::centre);
    }

    // ---- labels, title, legend ----
    const float cx = (a.x + z.x) / 2;
    if (!spec.x_label.empty())
        canvas.text({cx, float(corner.y + size.y - 14 * s)}, spec.x_label, label_fs, ink,
                    Canvas::Align::centre);
    if (!spec.y_label.empty()) {
        cairo_save(cr);
        cairo_translate(cr, corner.x + 16 * s + label_fs, (a.y + z.y) / 2);
        cairo_rotate(cr, -M_PI / 2);
        canvas.text({0, 0}, spec.y_label, label_fs, ink, Canvas::Align::centre);
        cairo_restore(cr);
    }
    if (!spec.title.empty())
        canvas.text({cx, float(corner.y + 1.3 * title_fs)}, spec.title, title_fs, ink,
                    Canvas::Align::centre, true);
    if (legend) {
        canvas.fill_rect(legend->corner, legend->size, vec3(1.0f), 0.92);
        canvas.rect(legend->corner, legend->size, vec3(0.7f), 1);
        for (size_t k = 0; k < entries.size(); ++k) {
            const Series& sr = spec.series[entries[k]];
            const vec3 col = series_colour(entries[k]);
            const vec2 l = legend->corner + vec2(lpad, lpad + row * k + 0.5 * legend_fs);
            if (sr.line) canvas.line(l, l + vec2(sample, 0), col, 2.4 * s);
            if (sr.markers || !sr.line)
                marker(canvas, l + vec2(sample / 2, 0), int(entries[k]), col, 4.8 * s);
            canvas.text(l + vec2(sample + 8 * s, 0.36 * legend_fs), sr.name, legend_fs, ink);
        }
    }
}

void write_plot(const std::string& stem, const PlotSpec& spec, int width, int height) {
    Canvas png(width, height);
    draw_plot(png, {0, 0}, {width, height}, spec);
    png.write_png(stem + ".png");
    Canvas svg = Canvas::svg(stem + ".svg", width, height);
    draw_plot(svg, {0, 0}, {width, height}, spec);
    svg.finish();
}

}  // namespace kit
