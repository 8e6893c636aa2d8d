// Lab 06 — the Prospero view: the quadtree of kit::quadtree2d level by level (kit::render2d
// decides the same tiles, two levels at a time), with the engine's rule and with yours, drawn as
// program lengths per tile.
#include "prospero.hpp"

#include "kit/background.hpp"

#include "kit/colormap.hpp"
#include "kit/slice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace lab06 {

ProsperoView::ProsperoView(const kit::Expression& e, std::string scene_name, int size)
    : ProsperoView(kit::ExprTape::of(e), std::move(scene_name), size) {}

ProsperoView::ProsperoView(const kit::ExprTape& t, std::string scene_name, int size)
    : n(size), name(std::move(scene_name)), tape(t) {
    const int levels = std::min(kLevels, int(std::log2(double(std::max(n, 1)))));
    kit::Render2DSettings s;
    s.size = n, s.prune = false, s.field = true;
    // The engine's work first, then yours, each timed for the "has not returned" banner.
    kit::engine_part([&] {
        engine = kit::quadtree2d(tape, n, levels);
        reference = kit::render2d(tape, s);
    });
    wrong = kit::Image(n, n, 1);
    if (!student.unfinished.empty()) return;
    s.prune = true, s.rules = &student.rules;
    const kit::Render2D mine = kit::student_part([&] {
        yours = kit::quadtree2d(tape, n, levels, &student.rules);
        return kit::render2d(tape, s);
    });
    for (size_t i = 0; i < mine.field.size(); ++i)
        if (std::memcmp(&mine.field[i], &reference.field[i], sizeof(float)) != 0) {
            ++yours_wrong;
            wrong.pixels[i] = 1.0f;
        }
}

namespace {
/// The tiles a level shows: its own, and those decided above it (never split further).
bool shown(const kit::Tile2D& t, int level) {
    return t.level == level || (t.level < level && t.state != kit::Tile2D::ambiguous);
}

struct LevelCount {
    long undecided = 0, inside = 0, outside = 0;
    double mean_length = 0;  ///< over the pixels of undecided tiles
    int max_length = 0;
};

/// Program length per tile on `scale`; tiles decided inside dark grey, outside light grey;
/// tile edges drawn; `wrong` pixels red.
kit::Image tiles_image(const std::vector<kit::Tile2D>& tiles, int level, int n,
                       const kit::ColorScale& scale, const kit::Image* wrong, LevelCount& count) {
    kit::Image length(n, n, 1, 1.0f);
    std::vector<char> state(size_t(n) * n, 0);
    double pixels = 0, sum = 0;
    for (const kit::Tile2D& t : tiles) {
        if (!shown(t, level)) continue;
        if (t.state == kit::Tile2D::ambiguous) {
            ++count.undecided;
            count.max_length = std::max(count.max_length, t.length);
            const double px = double(t.x1 - t.x0) * (t.y1 - t.y0);
            pixels += px, sum += px * t.length;
        } else {
            ++(t.state == kit::Tile2D::inside ? count.inside : count.outside);
        }
        for (int y = t.y0; y < t.y1; ++y)
            for (int x = t.x0; x < t.x1; ++x) {
                length.at(x, y) = float(std::max(t.length, 1));
                state[size_t(y) * n + x] = char(t.state);
            }
    }
    count.mean_length = pixels > 0 ? sum / pixels : 0.0;
    kit::Image img = kit::apply_colormap(length, scale);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const char s = state[size_t(y) * n + x];
            if (s == kit::Tile2D::inside) img.set_rgb(x, y, kit::vec3(0.22f));
            else if (s == kit::Tile2D::outside) img.set_rgb(x, y, kit::vec3(0.9f));
            if (wrong && wrong->at(x, y) != 0.0f) img.set_rgb(x, y, kit::vec3(1.0f, 0.0f, 0.0f));
        }
    for (const kit::Tile2D& t : tiles) {
        if (!shown(t, level) || t.x1 - t.x0 < 6) continue;
        for (int x = t.x0; x < t.x1; ++x) img.set_rgb(x, t.y0, img.rgb(x, t.y0) * 0.45f);
        for (int y = t.y0 + 1; y < t.y1; ++y) img.set_rgb(t.x0, y, img.rgb(t.x0, y) * 0.45f);
    }
    return img;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, v < 100 ? "%.1f" : "%.0f", v);
    return buf;
}
}  // namespace

kit::Canvas ProsperoView::figure(int level, std::string* summary) const {
    const kit::ColorScale scale = length_scale(tape.size());
    LevelCount e, y;
    kit::Image text = reference.field_image();
    for (const kit::Tile2D& t : engine) {  // the engine's tiles of this level over the field
        if (!shown(t, level) || t.x1 - t.x0 < 6) continue;
        for (int x = t.x0; x < t.x1; ++x) text.set_rgb(x, t.y0, text.rgb(x, t.y0) * 0.6f);
        for (int yy = t.y0 + 1; yy < t.y1; ++yy) text.set_rgb(t.x0, yy, text.rgb(t.x0, yy) * 0.6f);
    }
    kit::Panel field{name + ": f < 0 blue", text};
    kit::Panel eng{"", tiles_image(engine, level, n, scale, nullptr, e), "", scale, "length"};
    eng.title = "engine: mean " + num(e.mean_length) + ", max " + std::to_string(e.max_length);
    kit::Panel mine{"yours" + student.note,
                    {},
                    student.unfinished.empty()
                        ? ""
                        : student.unfinished + ": this panel prunes with your rule"};
    std::string caption =
        "level " + std::to_string(level) + " (tiles of " + std::to_string(n >> level) +
        " px): " + std::to_string(e.undecided) + " undecided, " + std::to_string(e.inside) +
        " inside, " + std::to_string(e.outside) +
        " outside (grey: no program needed).  Whole program " + std::to_string(tape.size());
    if (student.unfinished.empty()) {
        mine.image = tiles_image(yours, level, n, scale, &wrong, y);
        mine.title = "yours: mean " + num(y.mean_length) + ", max " + std::to_string(y.max_length) +
                     student.note;
        caption += yours_wrong ? ".  WRONG PRUNES (red): " + std::to_string(yours_wrong) + " pixels"
                               : ".  Your rule: 0 wrong pixels";
    }
    if (summary)
        *summary = "undecided tiles " + std::to_string(e.undecided) + ", mean length " +
                   num(e.mean_length) + " of " + std::to_string(tape.size());
    return kit::draw_panels({field, mine, eng}, {440, 440}, caption);
}

const kit::Tile2D* ProsperoView::tile_at(const std::vector<kit::Tile2D>& tiles, int level, int x,
                                         int y) {
    for (const kit::Tile2D& t : tiles)
        if (shown(t, level) && x >= t.x0 && x < t.x1 && y >= t.y0 && y < t.y1) return &t;
    return nullptr;
}

ProsperoView::Level ProsperoView::level(int lv) const {
    Level out;
    const kit::ColorScale scale = length_scale(tape.size());
    LevelCount e, y;
    out.field = reference.field_image();
    for (const kit::Tile2D& t : engine) {
        if (!shown(t, lv) || t.x1 - t.x0 < 6) continue;
        for (int x = t.x0; x < t.x1; ++x) out.field.set_rgb(x, t.y0, out.field.rgb(x, t.y0) * 0.6f);
        for (int yy = t.y0 + 1; yy < t.y1; ++yy)
            out.field.set_rgb(t.x0, yy, out.field.rgb(t.x0, yy) * 0.6f);
    }
    out.engine = tiles_image(engine, lv, n, scale, nullptr, e);
    out.undecided = e.undecided, out.inside = e.inside, out.outside = e.outside;
    out.engine_mean = e.mean_length, out.engine_max = e.max_length;
    if (!student.unfinished.empty()) return out;
    out.yours = tiles_image(yours, lv, n, scale, &wrong, y);
    out.yours_mean = y.mean_length, out.yours_max = y.max_length;
    // Per pixel: the length (or state) of the tile each shows there.
    auto per_pixel = [&](const std::vector<kit::Tile2D>& tiles) {
        std::vector<int> v(size_t(n) * n, 0);
        for (const kit::Tile2D& t : tiles) {
            if (!shown(t, lv)) continue;
            const int code = t.state == kit::Tile2D::ambiguous ? t.length : -1 - int(t.state);
            for (int yy = t.y0; yy < t.y1; ++yy)
                for (int x = t.x0; x < t.x1; ++x) v[size_t(yy) * n + x] = code;
        }
        return v;
    };
    const std::vector<int> a = per_pixel(yours), b = per_pixel(engine);
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i] != b[i])
            out.most_disagree =
                std::max(out.most_disagree, std::abs(std::max(a[i], 0) - std::max(b[i], 0)));
    const kit::ColorScale d{0.0f, float(std::max(out.most_disagree, 1)), kit::Colormap::magma,
                            false};
    out.difference = kit::Image(n, n, 3);
    for (int yy = 0; yy < n; ++yy)
        for (int x = 0; x < n; ++x) {
            const size_t i = size_t(yy) * n + x;
            kit::vec3 c =
                a[i] == b[i]
                    ? kit::vec3(0.93f)
                    : kit::colormap(
                          d.map, d.to_unit(float(std::abs(std::max(a[i], 0) - std::max(b[i], 0)))));
            if (wrong.at(x, yy) != 0.0f) c = kit::vec3(1.0f, 0.0f, 0.0f);
            out.difference.set_rgb(x, yy, c);
        }
    for (const kit::Tile2D& t : yours)
        if (shown(t, lv) && t.x1 > t.x0 && t.y1 > t.y0)
            out.disagree += a[size_t(t.y0) * n + t.x0] != b[size_t(t.y0) * n + t.x0];
    return out;
}

}  // namespace lab06
