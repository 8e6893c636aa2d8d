// Lab 04 — the program's pieces: the field, marching squares cell by cell with your functions
// (or the engine's), the step-by-step view, the methods figure and the case table.
#include "views.hpp"

#include "kit/measure.hpp"
#include "kit/figure.hpp"
#include "kit/task.hpp"

#include <cstdio>
#include <filesystem>

namespace lab04 {

namespace {

using kit::fmt;

const vec3 kInside(0.85f, 0.35f, 0.05f), kOutside(0.15f, 0.35f, 0.75f), kContour(0.6f, 0.0f, 0.1f);
const vec3 kTrue(0.35f), kCurrent(1.0f, 0.75f, 0.0f), kGridLine(0.8f);

/// " (1000 x 800, resampled)": says that a loaded grid is shown at the view's cells (--headless
/// writes its contour at full resolution).
std::string resampled(const Setup& s) {
    if (s.file.values.empty()) return "";
    return " (" + std::to_string(s.file.nx) + " x " + std::to_string(s.file.ny) + ", resampled)";
}

}  // namespace

double Setup::field(dvec2 p) const {
    if (!file.values.empty()) return kit::bilinear_at(file, lo, hi, p);  // no copy per point
    return kit::metaball_field(balls, p);
}

kit::Grid2 Setup::corners(int n) const {
    if (n <= 0) n = cells;
    if (!file.values.empty())
        return kit::sample_field([&](dvec2 p) { return kit::bilinear_at(file, lo, hi, p); }, n + 1, lo, hi);
    return kit::sample_metaballs(balls, n + 1, lo, hi);
}

Setup make_setup(const std::string& balls, const std::string& file, double iso, int cells) {
    Setup s;
    s.iso = iso, s.cells = cells;
    if (file.empty()) {
        s.balls = kit::builtin_ball_set(balls), s.source = balls;
        return s;
    }
    std::string ext = std::filesystem::path(file).extension().string();
    s.file = (ext == ".f32" || ext == ".f64") ? kit::read_grid2(file) : kit::grid_from_image(file);
    if (s.file.nx < 2 || s.file.ny < 2)
        throw std::invalid_argument("--field " + file + ": needs at least 2 x 2 values");
    s.source = std::filesystem::path(file).filename().string();
    // FIXME(kit): a non-square loaded field is shown stretched onto the unit square.
    return s;
}

std::string unfinished(Method m) {
    std::array<float, 4> f{0, 2, 2, 0};
    if (m == Method::blocky)
        return kit::unfinished_task([] { classify_cells([](vec2) { return 0.0f; }, {{0, 0}, 1, 1, 1}, 1); });
    for (auto run : {std::function<void()>([&] { case_index(f, 1); }),
                     std::function<void()>([&] { cell_segments(f, 1); }),
                     std::function<void()>([&] {
                         if (m == Method::midpoint) edge_midpoint({0, 0}, {1, 0});
                         else edge_crossing({0, 0}, {1, 0}, 0, 2, 1);
                     })}) {
        std::string t = kit::unfinished_task(run);
        if (!t.empty()) return t;
    }
    return "";
}

CellView run_cell(const Setup& s, const kit::Grid2& g, int ix, int iy, Method m, bool yours) {
    CellView c;
    c.ix = ix, c.iy = iy;
    c.f = {float(g.at(ix, iy)), float(g.at(ix + 1, iy)), float(g.at(ix + 1, iy + 1)), float(g.at(ix, iy + 1))};
    std::array<double, 4> fd{g.at(ix, iy), g.at(ix + 1, iy), g.at(ix + 1, iy + 1), g.at(ix, iy + 1)};
    float iso = float(s.iso);
    c.centre_inside = kit::ms_centre_inside(fd, s.iso);
    if (m == Method::blocky) {
        vec2 centre = s.corner(ix, iy) + 0.5f * float(s.h());
        auto f = [&](vec2 p) { return float(s.field(dvec2(p))); };
        c.inside_centre = yours ? classify_cells(f, {centre - 0.5f * float(s.h()), float(s.h()), 1, 1}, iso)[0] != 0
                                : s.field(dvec2(centre)) >= s.iso;
        return c;
    }
    c.case_index = yours ? case_index(c.f, iso) : kit::ms_case_index(fd, s.iso);
    if (yours) c.edges = cell_segments(c.f, iso);
    else
        for (auto e : kit::ms_case_edges(c.case_index, c.centre_inside)) c.edges.push_back({e.from, e.to});
    // Each edge in its canonical direction (low corner first), so neighbours get the same point.
    const int A[4] = {0, 1, 3, 0}, B[4] = {1, 2, 2, 3};
    const ivec2 off[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    auto point = [&](int e) {
        vec2 a = s.corner(ix + off[A[e]].x, iy + off[A[e]].y), b = s.corner(ix + off[B[e]].x, iy + off[B[e]].y);
        if (m == Method::midpoint) return yours ? edge_midpoint(a, b) : 0.5f * (a + b);
        if (yours) return edge_crossing(a, b, c.f[A[e]], c.f[B[e]], iso);
        return vec2(kit::ms_edge_crossing(dvec2(a), dvec2(b), fd[A[e]], fd[B[e]], s.iso));
    };
    for (EdgePair e : c.edges) {
        Segment seg{point(e.from), point(e.to)};
        if (seg.a != seg.b) c.segments.push_back(seg);  // a corner at iso: no zero-length piece
    }
    return c;
}

std::vector<Segment> run_contour(const Setup& s, const kit::Grid2& g, Method m, bool yours) {
    std::vector<Segment> out;
    if (m == Method::blocky) {
        std::vector<unsigned char> in;
        if (yours) in = classify_cells([&](vec2 p) { return float(s.field(dvec2(p))); },
                                       {vec2(s.lo), float(s.h()), s.cells, s.cells}, float(s.iso));
        else
            for (int j = 0; j < s.cells; ++j)
                for (int i = 0; i < s.cells; ++i)
                    in.push_back(s.field(s.lo + s.h() * dvec2(i + 0.5, j + 0.5)) >= s.iso);
        kit::Contour c = kit::contour_blocky(std::vector<std::uint8_t>(in.begin(), in.end()), s.cells, s.cells, s.lo, dvec2(s.h()));
        for (auto seg : c.segments) out.push_back({vec2(c.points[seg[0]]), vec2(c.points[seg[1]])});
        return out;
    }
    for (int iy = 0; iy < s.cells; ++iy)
        for (int ix = 0; ix < s.cells; ++ix) {
            CellView c = run_cell(s, g, ix, iy, m, yours);
            out.insert(out.end(), c.segments.begin(), c.segments.end());
        }
    return out;
}

// --- drawing ---------------------------------------------------------------------------------

PanelMap step_view_map(const Setup& s, ivec2 size) {
    float side = float(std::min(size.y - 90, size.x - 560));
    PanelMap m;
    m.scale = side / float(s.hi.x - s.lo.x);
    m.origin = vec2(30.0f, 40.0f + side);
    m.lo = s.lo;
    return m;
}

namespace {

// The field behind the grid: pale orange inside, pale blue outside, darker towards the iso-line.
kit::Image field_image(const Setup& s, int px) {
    kit::Image img(px, px, 3);
    for (int y = 0; y < px; ++y)
        for (int x = 0; x < px; ++x) {
            dvec2 p = s.lo + (s.hi - s.lo) * dvec2((x + 0.5) / px, 1.0 - (y + 0.5) / px);
            double f = s.field(p);
            float k = float(std::min(1.0, std::abs(std::log(std::max(f, 1e-9) / s.iso)) / 2.0));
            vec3 base = !std::isfinite(f) ? kit::no_value_colour
                        : f >= s.iso ? mix(vec3(0.98f, 0.8f, 0.6f), vec3(1.0f, 0.95f, 0.88f), k)
                                     : mix(vec3(0.72f, 0.82f, 0.95f), vec3(0.95f, 0.97f, 1.0f), k);
            img.set_rgb(x, y, base);
        }
    return img;
}

void draw_true_line(kit::Canvas& cv, const Setup& s, const PanelMap& m) {
    const int fine = 256;  // sampled, not a copy of the Setup: a loaded grid can be large
    kit::Contour c = kit::contour_grid(s.corners(fine), {s.iso, s.lo, dvec2((s.hi.x - s.lo.x) / fine), kit::ContourMethod::interpolated, 0});
    for (auto seg : c.segments) cv.line(m.to_px(c.points[seg[0]]), m.to_px(c.points[seg[1]]), kTrue, 1.2);
}

void draw_grid_panel(kit::Canvas& cv, const Setup& s, const PanelMap& m, const kit::Grid2& g,
                     const std::vector<Segment>& segs, bool corners, double width) {
    float side = m.scale * float(s.hi.x - s.lo.x);
    cv.image(field_image(s, 200), m.origin - vec2(0, side), vec2(side));
    for (int i = 0; i <= s.cells; ++i) {
        cv.line(m.to_px(dvec2(s.corner(i, 0))), m.to_px(dvec2(s.corner(i, s.cells))), kGridLine, 1);
        cv.line(m.to_px(dvec2(s.corner(0, i))), m.to_px(dvec2(s.corner(s.cells, i))), kGridLine, 1);
    }
    draw_true_line(cv, s, m);
    for (const Segment& sg : segs) cv.line(m.to_px(dvec2(sg.a)), m.to_px(dvec2(sg.b)), kContour, width);
    if (!corners) return;
    double r = std::clamp(0.12 * m.scale * s.h(), 1.5, 6.0);
    for (int iy = 0; iy <= s.cells; ++iy)
        for (int ix = 0; ix <= s.cells; ++ix) {
            vec2 p = m.to_px(dvec2(s.corner(ix, iy)));
            double f = g.at(ix, iy);
            if (!std::isfinite(f)) cv.disc(p, r, kit::no_value_colour);
            else if (f >= s.iso) cv.disc(p, r, kInside);
            else cv.circle(p, r, kOutside, 1.5);
        }
}

// A case glyph: the square, its corners coloured, the table's segments between edge midpoints.
void draw_glyph(kit::Canvas& cv, vec2 at, float side, int c, const std::vector<EdgePair>& edges) {
    const vec2 corner[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // pixel y down
    cv.rect(at, vec2(side), vec3(0.4f), 1.5);
    auto mid = [&](int e) { return at + side * 0.5f * (corner[e & 3] + corner[(e + 1) & 3]); };
    for (EdgePair e : edges) cv.arrow(mid(e.from), mid(e.to), kContour, 2.5);
    for (int k = 0; k < 4; ++k) {
        vec2 p = at + side * corner[k];
        if ((c >> k) & 1) cv.disc(p, 6, kInside);
        else cv.disc(p, 6, vec3(1.0f)), cv.circle(p, 6, kOutside, 2);
    }
}

}  // namespace

kit::Canvas draw_step_view(const StepView& v, ivec2 size) {
    const Setup& s = v.setup;
    kit::Canvas cv(size.x, size.y);
    PanelMap m = step_view_map(s, size);
    kit::Grid2 g = s.corners();
    std::string missing = unfinished(v.method);
    bool yours = missing.empty();
    int total = s.cells * s.cells, step = std::clamp(v.step, 0, total);
    std::vector<Segment> segs;
    std::vector<unsigned char> done_inside;
    for (int k = 0; k < step; ++k) {
        CellView c = run_cell(s, g, k % s.cells, k / s.cells, v.method, yours);
        if (v.method == Method::blocky) done_inside.push_back(c.inside_centre);
        segs.insert(segs.end(), c.segments.begin(), c.segments.end());
    }
    if (v.method == Method::blocky && step > 0) {  // the outline of the cells done so far
        std::vector<std::uint8_t> in(size_t(total), 0);
        for (int k = 0; k < step; ++k) in[k] = done_inside[k];
        kit::Contour c = kit::contour_blocky(in, s.cells, s.cells, s.lo, dvec2(s.h()));
        for (auto sg : c.segments) segs.push_back({vec2(c.points[sg[0]]), vec2(c.points[sg[1]])});
    }
    draw_grid_panel(cv, s, m, g, segs, true, 3.5);
    for (size_t i = 0; i < s.balls.size(); ++i) {  // drag handles
        vec2 c = m.to_px(s.balls[i].c);
        cv.line(c - vec2(7, 0), c + vec2(7, 0), vec3(0.1f), 2), cv.line(c - vec2(0, 7), c + vec2(0, 7), vec3(0.1f), 2);
    }
    float side = m.scale * float(s.hi.x - s.lo.x);
    cv.text({30, 30}, "grid " + std::to_string(s.cells) + " x " + std::to_string(s.cells) + ", " +
                          method_name(v.method) + ", field '" + s.source + "'" + resampled(s) + ", iso " + fmt(s.iso),
            kit::text_size::body, vec3(0.0f), kit::Canvas::Align::left, true);
    float x = 60 + side, y = 70;
    auto line = [&](const std::string& t, bool bold = false, vec3 col = vec3(0.0f)) {
        cv.text({x, y}, t, kit::text_size::body, col, kit::Canvas::Align::left, bold);
        y += 30;
    };
    if (!yours) line(missing + " not implemented: showing the engine's", true, vec3(0.75f, 0.0f, 0.0f));
    line(yours ? "your lab04.cpp, cell by cell" : "the engine, cell by cell", true);
    if (step == 0 || step >= total) {
        line(step == 0 ? "Space: the first cell, P: play" : "all " + std::to_string(total) + " cells done");
        line(std::to_string(segs.size()) + " segments so far");
        if (step >= total && yours) {
            std::vector<Segment> ref = run_contour(s, g, v.method, false);
            line("the engine's: " + std::to_string(ref.size()) + " segments");
            if (kit::unfinished_task([] { join_segments({}); }).empty() && v.method != Method::blocky) {
                auto lines = join_segments(segs);
                int closed = 0;
                for (auto& l : lines) closed += l.size() > 2 && l.front() == l.back();
                line("lab04.x1: " + std::to_string(lines.size()) + " polylines, " + std::to_string(closed) + " closed");
            }
        }
        line("");
        line("grey: the true iso-line f = iso", false, kTrue);
        line("filled corner: inside (f >= iso)", false, kInside);
        line("hollow corner: outside", false, kOutside);
        return cv;
    }
    CellView c = run_cell(s, g, (step - 1) % s.cells, (step - 1) / s.cells, v.method, yours);
    vec2 p0 = m.to_px(dvec2(s.corner(c.ix, c.iy + 1)));
    float cell_px = m.scale * float(s.h());
    cv.rect(p0, vec2(cell_px), kCurrent, 4);
    for (const Segment& sg : c.segments) {
        cv.line(m.to_px(dvec2(sg.a)), m.to_px(dvec2(sg.b)), vec3(0.0f, 0.6f, 0.2f), 5);
        cv.disc(m.to_px(dvec2(sg.a)), 5, vec3(0.0f, 0.45f, 0.15f)), cv.disc(m.to_px(dvec2(sg.b)), 5, vec3(0.0f, 0.45f, 0.15f));
    }
    line("step " + std::to_string(step) + " / " + std::to_string(total) + ": cell (" + std::to_string(c.ix) +
         ", " + std::to_string(c.iy) + ")");
    const char* corner_name[4] = {"0 bottom-left ", "1 bottom-right", "2 top-right   ", "3 top-left    "};
    if (v.method == Method::blocky) {
        dvec2 centre = dvec2(s.corner(c.ix, c.iy)) + 0.5 * s.h();
        cv.disc(m.to_px(centre), 6, c.inside_centre ? kInside : kOutside);
        line("f(centre) = " + fmt(s.field(centre), "%.4g") + (c.inside_centre ? "  >= iso: inside" : "  < iso: outside"));
        line("the whole cell gets that one answer:");
        line("the outline follows the cell sides");
        return cv;
    }
    for (int k = 3; k >= 0; --k)
        line(std::string("corner ") + corner_name[k] + "  f = " + fmt(c.f[k], "%.4f") +
                 (c.f[k] >= float(s.iso) ? "  in" : "  out"), false, c.f[k] >= float(s.iso) ? kInside : kOutside);
    std::string bits;
    for (int k = 3; k >= 0; --k) bits += ((c.case_index >> k) & 1) ? '1' : '0';
    line("case index = " + bits + " (bits 3..0) = " + std::to_string(c.case_index), true);
    std::string entry = "table entry:";
    for (EdgePair e : c.edges) entry += "  edge " + std::to_string(e.from) + " -> " + std::to_string(e.to);
    if (c.edges.empty()) entry += " none (uniform cell)";
    line(entry);
    if (c.case_index == 5 || c.case_index == 10)
        line(std::string("saddle: centre mean ") + fmt((c.f[0] + c.f[1] + c.f[2] + c.f[3]) / 4, "%.4f") +
             (c.centre_inside ? " >= iso: joined" : " < iso: separated"), true, kContour);
    for (const Segment& sg : c.segments)
        line("segment (" + fmt(sg.a.x, "%.3f") + ", " + fmt(sg.a.y, "%.3f") + ") - (" + fmt(sg.b.x, "%.3f") + ", " +
             fmt(sg.b.y, "%.3f") + ")", false, vec3(0.0f, 0.45f, 0.15f));
    draw_glyph(cv, {x + 20, y}, 110, c.case_index, c.edges);
    return cv;
}

kit::Canvas draw_methods(const Setup& s, ivec2 size) {
    kit::Canvas cv(size.x, size.y);
    kit::Grid2 g = s.corners();
    float panel = std::min(float(size.x) / 3.0f - 30.0f, float(size.y) - 110.0f);
    Method ms[3] = {Method::blocky, Method::midpoint, Method::interpolated};
    const char* titles[3] = {"blocky (lab04.t2)", "midpoint (t3, t4, t5)", "interpolated (t3, t4, t5)"};
    for (int i = 0; i < 3; ++i) {
        PanelMap m;
        m.scale = panel / float(s.hi.x - s.lo.x);
        m.origin = vec2(15.0f + i * (panel + 30.0f), 50.0f + panel);
        m.lo = s.lo;
        cv.text({m.origin.x, 38}, titles[i], kit::text_size::body, vec3(0.0f), kit::Canvas::Align::left, true);
        std::string missing = unfinished(ms[i]);
        if (!missing.empty()) {
            cv.not_implemented(m.origin - vec2(0, panel), vec2(panel), missing);
            continue;
        }
        draw_grid_panel(cv, s, m, g, run_contour(s, g, ms[i], true), s.cells <= 32, 3.0);
    }
    cv.text({15, float(size.y) - 25}, std::to_string(s.cells) + " x " + std::to_string(s.cells) +
                                          " cells" + resampled(s) + "; red: your contour, grey: the true iso-line f = " + fmt(s.iso));
    return cv;
}

kit::Canvas draw_cases(ivec2 size) {
    kit::Canvas cv(size.x, size.y);
    cv.text({20, 36}, "the 16 cases (lab04.t3, lab04.t5): filled corner inside, arrow = segment, inside on its left",
            kit::text_size::body, vec3(0.0f), kit::Canvas::Align::left, true);
    std::string missing = kit::unfinished_task([] { case_index({0, 0, 0, 0}, 1); cell_segments({0, 0, 0, 0}, 1); });
    if (!missing.empty()) {
        cv.not_implemented({20, 60}, vec2(size.x - 40, size.y - 80), missing);
        return cv;
    }
    float cellw = (size.x - 40) / 9.0f, side = std::min(cellw - 40, (size.y - 130) / 2.0f - 50);
    for (int k = 0; k < 18; ++k) {
        // Corner values giving case k (the saddles twice: separated, then joined).
        int c = k < 16 ? k : (k == 16 ? 5 : 10);
        std::array<float, 4> f{};
        for (int b = 0; b < 4; ++b) f[b] = ((c >> b) & 1) ? 1.5f : 0.2f;
        if (k >= 16) for (int b = 0; b < 4; ++b) f[b] = ((c >> b) & 1) ? 1.5f : 0.8f;  // mean >= 1
        int shown = case_index(f, 1.0f);
        vec2 at(30 + (k % 9) * cellw, 80 + (k / 9) * (side + 70));
        draw_glyph(cv, at + vec2(10, 10), side, shown, cell_segments(f, 1.0f));
        std::string label = "case " + std::to_string(shown);
        if (c == 5 || c == 10) label += k < 16 ? " apart" : " joined";
        cv.text(at + vec2(10, side + 45), label, kit::text_size::small);
    }
    return cv;
}

}  // namespace lab04
