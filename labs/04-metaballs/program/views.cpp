// Lab 04 — the program's pieces: the field, marching squares cell by cell with your functions
// (or the engine's), the step-by-step view, the methods figure and the case table.
#include "views.hpp"

#include "kit/measure.hpp"
#include "kit/figure.hpp"
#include "kit/colormap.hpp"
#include "kit/background.hpp"
#include "kit/task.hpp"

#include <cairo.h>

#include <algorithm>
#include <atomic>
#include <cmath>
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

// --- whose pieces: yours where done, the engine's where not -------------------------------

namespace {

// "" when run() finishes; else why the engine stands in: "lab04.t3 not done", or, when your
// function reached another unfinished task, "lab04.t5 needs lab04.t3".
std::string probe(const char* task, const std::function<void()>& run) {
    std::string t = kit::unfinished_task(run);
    if (t.empty()) return "";
    return t == task ? t + " not done" : std::string(task) + " needs " + t;
}

}  // namespace

const Parts& your_parts() {
    static const Parts p = [] {
        std::array<float, 4> f{0, 2, 2, 0};
        Parts q;
        q.field = probe("lab04.t1", [] { metaball({0, 0}, {{{1, 0}, 1}}); });
        q.blocky = probe("lab04.t2", [] {
            classify_cells([](vec2) { return 0.0f; }, {{0, 0}, 1, 1, 1}, 1);
        });
        q.case_index = probe("lab04.t3", [&] { case_index(f, 1); });
        q.midpoint = probe("lab04.t4", [] { edge_midpoint({0, 0}, {1, 0}); });
        q.crossing = probe("lab04.t4", [] { edge_crossing({0, 0}, {1, 0}, 0, 2, 1); });
        q.segments = probe("lab04.t5", [&] { cell_segments(f, 1); });
        q.polylines = probe("lab04.x1", [] { join_segments({}); });
        return q;
    }();
    return p;
}

Parts engine_parts() {
    return {"engine", "engine", "engine", "engine", "engine", "engine", "engine"};
}

namespace {

// The pieces that shape method m's contour, with their names on the figures. The case index
// shapes it only when the engine's table turns it into segments (your cell_segments finds
// its own case).
std::vector<std::pair<std::string, std::string>> pieces(Method m, const Parts& p,
                                                        bool with_case = false) {
    std::vector<std::pair<std::string, std::string>> v{{"field (t1)", p.field}};
    if (m == Method::blocky) return v.push_back({"cells (t2)", p.blocky}), v;
    if (with_case || !p.segments.empty()) v.push_back({"case index (t3)", p.case_index});
    v.push_back({m == Method::midpoint ? "midpoints (t4)" : "crossings (t4)",
                 m == Method::midpoint ? p.midpoint : p.crossing});
    v.push_back({"segments (t5)", p.segments});
    if (m == Method::interpolated && p.polylines.empty())
        v.push_back({"polylines (x1)", ""});  // optional: only when done
    return v;
}

}  // namespace

std::array<std::string, 2> parts_lines(Method m, const Parts& p, bool with_case) {
    std::string yours, engine;
    for (auto& [name, why] : pieces(m, p, with_case)) {
        if (why.empty()) yours += (yours.empty() ? "" : ", ") + name;
        else
            engine += (engine.empty() ? "" : ", ") + name +
                      (why.find("needs") != std::string::npos ? " (" + why + ")" : "");
    }
    bool reference = !pieces(m, p).empty() && pieces(m, p)[0].second == "engine";
    return {yours.empty() ? "" : "yours: " + yours,
            engine.empty() ? ""
                           : (reference ? "engine: " : "engine (yours not done yet): ") + engine};
}

bool none_yours(Method m, const Parts& p) {
    for (auto& piece : pieces(m, p))
        if (piece.second.empty()) return false;
    return true;
}

double Setup::field(dvec2 q, const Parts& p) const {
    if (!file.values.empty()) return kit::bilinear_at(file, lo, hi, q);  // no copy per point
    if (!p.field.empty()) return kit::metaball_field(balls, q);
    thread_local std::vector<Ball> yours;  // your lab04::Ball, in float
    yours.resize(balls.size());
    for (size_t i = 0; i < balls.size(); ++i) yours[i] = {vec2(balls[i].c), float(balls[i].r)};
    return metaball(vec2(q), yours);
}

kit::Grid2 Setup::corners(const Parts& p, int n) const {
    if (n <= 0) n = cells;
    if (!file.values.empty())
        return kit::sample_field([&](dvec2 q) { return kit::bilinear_at(file, lo, hi, q); }, n + 1,
                                 lo, hi);
    if (!p.field.empty()) return kit::sample_metaballs(balls, n + 1, lo, hi);
    return kit::sample_field([&](dvec2 q) { return field(q, p); }, n + 1, lo, hi);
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
        return kit::unfinished_task([] {
            classify_cells([](vec2) { return 0.0f; }, {{0, 0}, 1, 1, 1}, 1);
        });
    for (auto run :
         {std::function<void()>([&] { case_index(f, 1); }),
          std::function<void()>([&] { cell_segments(f, 1); }), std::function<void()>([&] {
              if (m == Method::midpoint) edge_midpoint({0, 0}, {1, 0});
              else edge_crossing({0, 0}, {1, 0}, 0, 2, 1);
          })}) {
        std::string t = kit::unfinished_task(run);
        if (!t.empty()) return t;
    }
    return "";
}

CellView run_cell(const Setup& s, const kit::Grid2& g, int ix, int iy, Method m, const Parts& p) {
    CellView c;
    c.ix = ix, c.iy = iy;
    c.f = {float(g.at(ix, iy)), float(g.at(ix + 1, iy)), float(g.at(ix + 1, iy + 1)),
           float(g.at(ix, iy + 1))};
    std::array<double, 4> fd{g.at(ix, iy), g.at(ix + 1, iy), g.at(ix + 1, iy + 1),
                             g.at(ix, iy + 1)};
    float iso = float(s.iso);
    c.centre_inside = kit::ms_centre_inside(fd, s.iso);
    if (m == Method::blocky) {
        vec2 lo = s.corner(ix, iy);
        auto f = [&](vec2 q) { return float(s.field(dvec2(q), p)); };
        c.centre_f = s.field(dvec2(lo + 0.5f * float(s.h())), p);
        if (!p.blocky.empty()) {
            c.inside_centre = s.field(dvec2(lo + 0.5f * float(s.h())), p) >= s.iso;
            return c;
        }
        std::vector<unsigned char> in = classify_cells(f, {lo, float(s.h()), 1, 1}, iso);
        c.inside_centre = !in.empty() && in[0] != 0;
        c.dropped = in.size() != 1;
        return c;
    }
    c.case_index = p.case_index.empty() ? case_index(c.f, iso) : kit::ms_case_index(fd, s.iso);
    if (p.segments.empty()) c.edges = cell_segments(c.f, iso);
    else if (c.case_index >= 0 &&
             c.case_index <= 15)  // the engine's table, from the case index shown
        for (auto e : kit::ms_case_edges(c.case_index, c.centre_inside))
            c.edges.push_back({e.from, e.to});
    else c.dropped = 1;
    auto bad = [](EdgePair e) { return e.from < 0 || e.from > 3 || e.to < 0 || e.to > 3; };
    c.dropped += int(std::count_if(c.edges.begin(), c.edges.end(), bad));
    c.edges.erase(std::remove_if(c.edges.begin(), c.edges.end(), bad), c.edges.end());
    // Each edge in its canonical direction (low corner first), so neighbours get the same point.
    const int A[4] = {0, 1, 3, 0}, B[4] = {1, 2, 2, 3};
    const ivec2 off[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    auto point = [&](int e) {
        vec2 a = s.corner(ix + off[A[e]].x, iy + off[A[e]].y),
             b = s.corner(ix + off[B[e]].x, iy + off[B[e]].y);
        if (m == Method::midpoint) return p.midpoint.empty() ? edge_midpoint(a, b) : 0.5f * (a + b);
        if (p.crossing.empty()) return edge_crossing(a, b, c.f[A[e]], c.f[B[e]], iso);
        return vec2(kit::ms_edge_crossing(dvec2(a), dvec2(b), fd[A[e]], fd[B[e]], s.iso));
    };
    for (EdgePair e : c.edges) {
        Segment seg{point(e.from), point(e.to)};
        if (seg.a != seg.b) c.segments.push_back(seg);  // a corner at iso: no zero-length piece
    }
    return c;
}

std::vector<Segment> run_contour(const Setup& s, const kit::Grid2& g, Method m, const Parts& p,
                                 int* dropped) {
    std::vector<Segment> out;
    if (dropped) *dropped = 0;
    if (m == Method::blocky) {
        std::vector<unsigned char> in;
        if (p.blocky.empty())
            in = classify_cells([&](vec2 q) { return float(s.field(dvec2(q), p)); },
                                {vec2(s.lo), float(s.h()), s.cells, s.cells}, float(s.iso));
        else
            for (int j = 0; j < s.cells; ++j)
                for (int i = 0; i < s.cells; ++i)
                    in.push_back(s.field(s.lo + s.h() * dvec2(i + 0.5, j + 0.5), p) >= s.iso);
        size_t n =
            size_t(s.cells) * size_t(s.cells);  // a wrong-sized answer: counted, not read past
        if (dropped) *dropped = int(in.size() > n ? in.size() - n : n - in.size());
        in.resize(n);
        kit::Contour c = kit::contour_blocky(std::vector<std::uint8_t>(in.begin(), in.end()),
                                             s.cells, s.cells, s.lo, dvec2(s.h()));
        for (auto seg : c.segments) out.push_back({vec2(c.points[seg[0]]), vec2(c.points[seg[1]])});
        return out;
    }
    for (int iy = 0; iy < s.cells; ++iy)
        for (int ix = 0; ix < s.cells; ++ix) {
            CellView c = run_cell(s, g, ix, iy, m, p);
            out.insert(out.end(), c.segments.begin(), c.segments.end());
            if (dropped) *dropped += c.dropped;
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

const vec3 kEngine(0.75f, 0.0f, 0.0f);  // the engine standing in for a task: said in red

// The field behind the grid: pale orange inside, pale blue outside, darker towards the iso-line.
kit::Image field_image(const Setup& s, const Parts& p, int px) {
    kit::Image img(px, px, 3);
    for (int y = 0; y < px; ++y)
        for (int x = 0; x < px; ++x) {
            dvec2 q = s.lo + (s.hi - s.lo) * dvec2((x + 0.5) / px, 1.0 - (y + 0.5) / px);
            double f = s.field(q, p);
            float k = float(std::min(1.0, std::abs(std::log(std::max(f, 1e-9) / s.iso)) / 2.0));
            vec3 base = !std::isfinite(f) ? kit::no_value_colour
                        : f >= s.iso ? mix(vec3(0.98f, 0.8f, 0.6f), vec3(1.0f, 0.95f, 0.88f), k)
                                     : mix(vec3(0.72f, 0.82f, 0.95f), vec3(0.95f, 0.97f, 1.0f), k);
            img.set_rgb(x, y, base);
        }
    return img;
}

// The iso-line of a field (yours or the engine's), by the engine on a fine grid.
void draw_iso_line(kit::Canvas& cv, const Setup& s, const Parts& p, const PanelMap& m, vec3 colour,
                   double width) {
    const int fine = 256;  // sampled, not a copy of the Setup: a loaded grid can be large
    kit::Contour c =
        kit::contour_grid(s.corners(p, fine), {s.iso, s.lo, dvec2((s.hi.x - s.lo.x) / fine),
                                               kit::ContourMethod::interpolated, 0});
    for (auto seg : c.segments)
        cv.line(m.to_px(c.points[seg[0]]), m.to_px(c.points[seg[1]]), colour, width);
}

void draw_grid_panel(kit::Canvas& cv, const Setup& s, const Parts& p, const PanelMap& m,
                     const kit::Grid2& g, const std::vector<Segment>& segs, bool corners,
                     double width) {
    float side = m.scale * float(s.hi.x - s.lo.x);
    cv.image(field_image(s, p, 200), m.origin - vec2(0, side), vec2(side));
    for (int i = 0; i <= s.cells; ++i) {
        cv.line(m.to_px(dvec2(s.corner(i, 0))), m.to_px(dvec2(s.corner(i, s.cells))), kGridLine, 1);
        cv.line(m.to_px(dvec2(s.corner(0, i))), m.to_px(dvec2(s.corner(s.cells, i))), kGridLine, 1);
    }
    draw_iso_line(cv, s, engine_parts(), m, kTrue, 1.2);  // the true line is always the engine's
    for (const Segment& sg : segs)
        cv.line(m.to_px(dvec2(sg.a)), m.to_px(dvec2(sg.b)), kContour, width);
    if (!corners) return;
    double r = std::clamp(0.12 * m.scale * s.h(), 1.5, 6.0);
    for (int iy = 0; iy <= s.cells; ++iy)
        for (int ix = 0; ix <= s.cells; ++ix) {
            vec2 q = m.to_px(dvec2(s.corner(ix, iy)));
            double f = g.at(ix, iy);
            if (!std::isfinite(f)) cv.disc(q, r, kit::no_value_colour);
            else if (f >= s.iso) cv.disc(q, r, kInside);
            else cv.circle(q, r, kOutside, 1.5);
        }
}

// A case glyph: the square, its corners coloured, the table's segments between edge midpoints.
void draw_glyph(kit::Canvas& cv, vec2 at, float side, int c, const std::vector<EdgePair>& edges) {
    const vec2 corner[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // pixel y down
    cv.rect(at, vec2(side), vec3(0.4f), 1.5);
    auto mid = [&](int e) { return at + side * 0.5f * (corner[e & 3] + corner[(e + 1) & 3]); };
    for (EdgePair e : edges) cv.arrow(mid(e.from), mid(e.to), kContour, 2.5);
    for (int k = 0; k < 4; ++k) {
        vec2 q = at + side * corner[k];
        if ((c >> k) & 1) cv.disc(q, 6, kInside);
        else cv.disc(q, 6, vec3(1.0f)), cv.circle(q, 6, kOutside, 2);
    }
}

// The "yours: ..." and "engine: ..." lines at `at`, going down, wrapped after a comma to fit
// `width`; returns the next y.
float draw_parts(kit::Canvas& cv, vec2 at, const std::array<std::string, 2>& lines, double size,
                 float step, float width, vec3 ink = vec3(0.0f), vec3 engine = kEngine) {
    for (int i = 0; i < 2; ++i) {
        std::string rest = lines[i], line;
        while (!rest.empty()) {
            size_t cut = rest.find(", ");
            std::string word = rest.substr(0, cut == std::string::npos ? rest.size() : cut + 1);
            rest = cut == std::string::npos ? "" : rest.substr(cut + 2);
            std::string longer = line.empty() ? word : line + " " + word;
            if (!line.empty() && cv.text_width(longer, size, i == 1) > width) {
                cv.text(at, line, size, i == 0 ? ink : engine, kit::Canvas::Align::left, i == 1);
                at.y += step, line = "   " + word;
            } else line = longer;
        }
        if (line.empty()) continue;
        cv.text(at, line, size, i == 0 ? ink : engine, kit::Canvas::Align::left, i == 1);
        at.y += step;
    }
    return at.y;
}

// An edge pair without its direction, for comparing tables.
std::vector<std::pair<int, int>> undirected(const std::vector<EdgePair>& edges) {
    std::vector<std::pair<int, int>> v;
    for (EdgePair e : edges) v.push_back({std::min(e.from, e.to), std::max(e.from, e.to)});
    std::sort(v.begin(), v.end());
    return v;
}

}  // namespace

kit::Canvas draw_step_view(const StepView& v, ivec2 size) {
    const Setup& s = v.setup;
    const Parts& p = your_parts();
    kit::Canvas cv(size.x, size.y);
    PanelMap m = step_view_map(s, size);
    kit::Grid2 g = s.corners(p);
    int total = s.cells * s.cells, step = std::clamp(v.step, 0, total);
    std::vector<Segment> segs;
    std::vector<unsigned char> done_inside;
    int dropped = 0;
    for (int k = 0; k < step; ++k) {
        CellView c = run_cell(s, g, k % s.cells, k / s.cells, v.method, p);
        if (v.method == Method::blocky) done_inside.push_back(c.inside_centre);
        segs.insert(segs.end(), c.segments.begin(), c.segments.end());
        dropped += c.dropped;
    }
    if (v.method == Method::blocky && step > 0) {  // the outline of the cells done so far
        std::vector<std::uint8_t> in(size_t(total), 0);
        for (int k = 0; k < step; ++k) in[k] = done_inside[k];
        kit::Contour c = kit::contour_blocky(in, s.cells, s.cells, s.lo, dvec2(s.h()));
        for (auto sg : c.segments) segs.push_back({vec2(c.points[sg[0]]), vec2(c.points[sg[1]])});
    }
    draw_grid_panel(cv, s, p, m, g, segs, true, 3.5);
    for (size_t i = 0; i < s.balls.size(); ++i) {  // drag handles
        vec2 c = m.to_px(s.balls[i].c);
        cv.line(c - vec2(7, 0), c + vec2(7, 0), vec3(0.1f), 2),
            cv.line(c - vec2(0, 7), c + vec2(0, 7), vec3(0.1f), 2);
    }
    float side = m.scale * float(s.hi.x - s.lo.x);
    cv.text({30, 30},
            "grid " + std::to_string(s.cells) + " x " + std::to_string(s.cells) + ", " +
                method_name(v.method) + ", field '" + s.source + "'" + resampled(s) + ", iso " +
                fmt(s.iso),
            kit::text_size::body, vec3(0.0f), kit::Canvas::Align::left, true);
    float x = 60 + side, y = 40;
    auto line = [&](const std::string& t, bool bold = false, vec3 col = vec3(0.0f)) {
        cv.text({x, y}, t, kit::text_size::body, col, kit::Canvas::Align::left, bold);
        y += 30;
    };
    y = draw_parts(cv, {x, y}, parts_lines(v.method, p, true), kit::text_size::small, 22,
                   float(size.x) - x - 10) +
        12;
    if (dropped > 0)
        line(std::to_string(dropped) + " answers not drawable (edge outside 0..3?)", true, kEngine);
    if (step == 0 || step >= total) {
        line(step == 0 ? "Space: the first cell, P: play"
                       : "all " + std::to_string(total) + " cells done");
        line(std::to_string(segs.size()) + " segments so far");
        if (step >= total) {
            Parts e = engine_parts();
            line("the engine's: " +
                 kit::count_of(long(run_contour(s, s.corners(e), v.method, e).size()), "segment"));
            if (p.polylines.empty() && v.method != Method::blocky) {
                auto lines = join_segments(segs);
                int closed = 0;
                for (auto& l : lines) closed += l.size() > 2 && l.front() == l.back();
                line("lab04.x1: " + std::to_string(lines.size()) + " polylines, " +
                     std::to_string(closed) + " closed");
            }
        }
        line("");
        line("grey: the true iso-line f = iso", false, kTrue);
        line("filled corner: inside (f >= iso)", false, kInside);
        line("hollow corner: outside", false, kOutside);
        return cv;
    }
    CellView c = run_cell(s, g, (step - 1) % s.cells, (step - 1) / s.cells, v.method, p);
    vec2 p0 = m.to_px(dvec2(s.corner(c.ix, c.iy + 1)));
    float cell_px = m.scale * float(s.h());
    cv.rect(p0, vec2(cell_px), kCurrent, 4);
    for (const Segment& sg : c.segments) {
        cv.line(m.to_px(dvec2(sg.a)), m.to_px(dvec2(sg.b)), vec3(0.0f, 0.6f, 0.2f), 5);
        cv.disc(m.to_px(dvec2(sg.a)), 5, vec3(0.0f, 0.45f, 0.15f)),
            cv.disc(m.to_px(dvec2(sg.b)), 5, vec3(0.0f, 0.45f, 0.15f));
    }
    line("step " + std::to_string(step) + " / " + std::to_string(total) + ": cell (" +
         std::to_string(c.ix) + ", " + std::to_string(c.iy) + ")");
    const char* corner_name[4] = {"0 bottom-left ", "1 bottom-right", "2 top-right   ",
                                  "3 top-left    "};
    if (v.method == Method::blocky) {
        dvec2 centre = dvec2(s.corner(c.ix, c.iy)) + 0.5 * s.h();
        cv.disc(m.to_px(centre), 6, c.inside_centre ? kInside : kOutside);
        line("f(centre) = " + fmt(s.field(centre, p), "%.4g") +
             (c.inside_centre ? "  >= iso: inside" : "  < iso: outside"));
        line("the whole cell gets that one answer:");
        line("the outline follows the cell sides");
        return cv;
    }
    for (int k = 3; k >= 0; --k)
        line(std::string("corner ") + corner_name[k] + "  f = " + fmt(c.f[k], "%.4f") +
                 (c.f[k] >= float(s.iso) ? "  in" : "  out"),
             false, c.f[k] >= float(s.iso) ? kInside : kOutside);
    std::string bits;
    for (int k = 3; k >= 0; --k) bits += ((c.case_index >> k) & 1) ? '1' : '0';
    std::string whose = p.case_index.empty() ? " (yours)" : " (engine)";
    line("case index = " + bits + " (bits 3..0) = " + std::to_string(c.case_index) + whose, true);
    std::string entry = p.segments.empty() ? "your segments:" : "table entry:";
    for (EdgePair e : c.edges)
        entry += "  edge " + std::to_string(e.from) + " -> " + std::to_string(e.to);
    if (c.edges.empty()) entry += " none (uniform cell)";
    line(entry);
    if (c.case_index == 5 || c.case_index == 10)
        line(std::string("saddle: centre mean ") +
                 fmt((c.f[0] + c.f[1] + c.f[2] + c.f[3]) / 4, "%.4f") +
                 (c.centre_inside ? " >= iso: joined" : " < iso: separated"),
             true, kContour);
    for (const Segment& sg : c.segments)
        line("segment (" + fmt(sg.a.x, "%.3f") + ", " + fmt(sg.a.y, "%.3f") + ") - (" +
                 fmt(sg.b.x, "%.3f") + ", " + fmt(sg.b.y, "%.3f") + ")",
             false, vec3(0.0f, 0.45f, 0.15f));
    draw_glyph(cv, {x + 20, y}, 110, c.case_index, c.edges);
    return cv;
}

kit::Canvas draw_methods(const Setup& s, ivec2 size) {
    kit::Canvas cv(size.x, size.y);
    const Parts& p = your_parts();
    Parts e = engine_parts();
    kit::Grid2 g = s.corners(p), ge = s.corners(e);
    float panel = std::min(float(size.x) / 3.0f - 30.0f, float(size.y) - 160.0f);
    Method ms[3] = {Method::blocky, Method::midpoint, Method::interpolated};
    const char* titles[3] = {"blocky (lab04.t2)", "midpoint (t3, t4, t5)",
                             "interpolated (t3, t4, t5)"};
    for (int i = 0; i < 3; ++i) {
        PanelMap m;
        m.scale = panel / float(s.hi.x - s.lo.x);
        m.origin = vec2(15.0f + i * (panel + 30.0f), 50.0f + panel);
        m.lo = s.lo;
        cv.text({m.origin.x, 38}, titles[i], kit::text_size::body, vec3(0.0f),
                kit::Canvas::Align::left, true);
        float y = m.origin.y + 24;
        if (none_yours(ms[i], p)) {  // nothing of yours in it yet
            cv.not_implemented(m.origin - vec2(0, panel), vec2(panel),
                               ms[i] == Method::blocky ? "lab04.t2" : "lab04.t3");
            cv.text({m.origin.x, y},
                    "needs one of " + std::string(i == 0 ? "lab04.t1, t2" : "lab04.t1, t3, t4, t5"),
                    kit::text_size::small, kEngine);
            continue;
        }
        int dropped = 0;
        std::vector<Segment> segs = run_contour(s, g, ms[i], p, &dropped);
        draw_grid_panel(cv, s, p, m, g, segs, s.cells <= 32, 3.0);
        y = draw_parts(cv, {m.origin.x, y}, parts_lines(ms[i], p), kit::text_size::small, 20,
                       panel);
        std::string count = std::to_string(segs.size()) + " segments (engine's: " +
                            std::to_string(run_contour(s, ge, ms[i], e).size()) + ")";
        if (dropped > 0) count += ", " + std::to_string(dropped) + " answers not drawable";
        cv.text({m.origin.x, y}, count, kit::text_size::small, vec3(0.0f));
        if (ms[i] == Method::interpolated && p.polylines.empty()) {
            auto lines = join_segments(segs);
            int closed = 0;
            for (auto& l : lines) closed += l.size() > 2 && l.front() == l.back();
            cv.text({m.origin.x, y + 20},
                    "lab04.x1: " + std::to_string(lines.size()) + " polylines, " +
                        std::to_string(closed) + " closed",
                    kit::text_size::small, vec3(0.0f));
        }
    }
    cv.text({15, float(size.y) - 16},
            std::to_string(s.cells) + " x " + std::to_string(s.cells) + " cells" + resampled(s) +
                "; red: the contour, grey: the engine's true iso-line f = " + fmt(s.iso),
            kit::text_size::small, vec3(0.25f));
    return cv;
}

kit::Canvas draw_cases(ivec2 size) {
    kit::Canvas cv(size.x, size.y);
    const Parts& p = your_parts();
    cv.text({20, 36},
            "the 16 cases (lab04.t3, lab04.t5): filled corner inside, arrow = segment, inside on "
            "its left",
            kit::text_size::body, vec3(0.0f), kit::Canvas::Align::left, true);
    std::string yours, engine;
    auto add = [](std::string& l, const std::string& t) { l += (l.empty() ? "" : ", ") + t; };
    if (p.case_index.empty()) add(yours, "corners and case (t3)");
    else add(engine, "corners and case (t3)");
    if (p.segments.empty()) add(yours, "arrows (t5)");
    else
        add(engine,
            "arrows (t5)" +
                (p.segments.find("needs") != std::string::npos ? " (" + p.segments + ")" : ""));
    std::array<std::string, 2> whose{yours.empty() ? "" : "yours: " + yours,
                                     engine.empty() ? ""
                                                    : "engine (yours not done yet): " + engine};
    if (!p.case_index.empty() && !p.segments.empty()) {  // nothing of yours in it yet
        cv.not_implemented({20, 60}, vec2(size.x - 40, size.y - 80), "lab04.t3, lab04.t5");
        return cv;
    }
    draw_parts(cv, {20, 62}, whose, kit::text_size::small, 20, float(size.x) - 40);
    float cellw = (size.x - 40) / 9.0f, side = std::min(cellw - 40, (size.y - 190) / 2.0f - 50);
    int wrong = 0;
    for (int k = 0; k < 18; ++k) {
        // Corner values giving case k (the saddles twice: separated, then joined).
        int c = k < 16 ? k : (k == 16 ? 5 : 10);
        std::array<float, 4> f{};
        for (int b = 0; b < 4; ++b) f[b] = ((c >> b) & 1) ? 1.5f : 0.2f;
        if (k >= 16)
            for (int b = 0; b < 4; ++b) f[b] = ((c >> b) & 1) ? 1.5f : 0.8f;  // mean >= 1
        bool centre = (f[0] + f[1] + f[2] + f[3]) / 4 >= 1.0f;
        std::vector<EdgePair> truth;
        for (auto e : kit::ms_case_edges(c, centre)) truth.push_back({e.from, e.to});
        int shown = p.case_index.empty() ? case_index(f, 1.0f) : c;
        std::vector<EdgePair> edges = p.segments.empty()          ? cell_segments(f, 1.0f)
                                      : shown >= 0 && shown <= 15 ? truth
                                                                  : std::vector<EdgePair>{};
        edges.erase(std::remove_if(edges.begin(), edges.end(),
                                   [](EdgePair e) {
                                       return e.from < 0 || e.from > 3 || e.to < 0 || e.to > 3;
                                   }),
                    edges.end());
        vec2 at(30 + (k % 9) * cellw, 110 + (k / 9) * (side + 90));
        draw_glyph(cv, at + vec2(10, 10), side, shown, edges);
        std::string label = "case " + std::to_string(shown);
        if (c == 5 || c == 10) label += k < 16 ? " apart" : " joined";
        bool ok = shown == c && undirected(edges) == undirected(truth);
        cv.text(at + vec2(10, side + 45), label, kit::text_size::small, ok ? vec3(0.0f) : kEngine);
        if (!ok) {  // where yours and the engine's disagree: a red frame and what the engine says
            ++wrong;
            cv.rect(at + vec2(2, 2), vec2(side + 16), kEngine, 3);
            cv.text(at + vec2(10, side + 66),
                    shown != c ? "engine: case " + std::to_string(c) : "engine: other segments",
                    kit::text_size::small, kEngine);
        }
    }
    if (wrong > 0)
        cv.text({float(size.x) - 20, 62},
                std::to_string(wrong) + " of 18 differ from the engine's (red frames)",
                kit::text_size::small, kEngine, kit::Canvas::Align::right, true);
    return cv;
}

kit::Canvas draw_field(const Setup& s, ivec2 size) {
    const Parts& p = your_parts();
    Parts e = engine_parts();
    int px = std::max(size.y - 120, 64);  // the figure grows to the right: one to three panels
    ivec2 panel(px);
    const kit::ColorScale scale{float(s.iso) / 30.0f, float(s.iso) * 30.0f, kit::Colormap::viridis,
                                true};
    const kit::ColorScale diff{1e-8f, 1.0f, kit::Colormap::magma, true};
    auto sample = [&](const Parts& q) {
        kit::Image img(px, px, 1);
        for (int y = 0; y < px; ++y)
            for (int x = 0; x < px; ++x)
                img.at(x, y) = float(
                    s.field(s.lo + (s.hi - s.lo) * dvec2((x + 0.5) / px, 1.0 - (y + 0.5) / px), q));
        return img;
    };
    kit::Image ref = sample(e);
    std::vector<kit::Panel> panels;
    std::string caption = "field '" + s.source + "'; white: its iso-line f = " + fmt(s.iso) +
                          " (the engine's marching squares at 256 cells)";
    if (!s.file.values.empty()) {             // lab04.t1 computes metaballs only
        float lo = INFINITY, hi = -INFINITY;  // any values, so a linear scale over their range
        for (float v : ref.pixels)
            if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
        kit::ColorScale linear{std::isfinite(lo) ? lo : 0.0f, hi > lo ? hi : lo + 1.0f,
                               kit::Colormap::viridis, false};
        panels.push_back(
            {"the loaded field (bilinear)", kit::apply_colormap(ref, linear), "", linear, "f"});
        caption = "white: f = " + fmt(s.iso) + "; a loaded field does not use lab04.t1";
    } else if (p.field.empty()) {
        kit::Image yours = sample(p), d(px, px, 1);
        float largest = 0;
        for (int y = 0; y < px; ++y)
            for (int x = 0; x < px;
                 ++x) {  // relative difference; no value where either is not finite
                d.at(x, y) = std::max(std::abs(yours.at(x, y) - ref.at(x, y)) /
                                          std::max(std::abs(ref.at(x, y)), 1e-30f),
                                      1e-9f);
                largest = std::isfinite(d.at(x, y)) ? std::max(largest, d.at(x, y)) : INFINITY;
            }
        caption += "; the largest relative difference: " + fmt(largest, "%.2g");
        panels.push_back({"yours (lab04.t1)", kit::apply_colormap(yours, scale), "", scale,
                          "f (log)", "NaN / Inf"});
        panels.push_back({"the engine's", kit::apply_colormap(ref, scale), "", scale, "f (log)"});
        panels.push_back({"|yours - engine's| / engine's", kit::apply_colormap(d, diff), "", diff,
                          "relative", "NaN / Inf"});
    } else {
        panels.push_back({"yours (lab04.t1)", {}, "lab04.t1"});
        panels.push_back({"the engine's", kit::apply_colormap(ref, scale), "", scale, "f (log)"});
    }
    kit::Canvas cv = kit::draw_panels(panels, panel, caption);
    std::vector<vec2> at = kit::panel_origins(panels, panel);
    for (size_t i = 0; i < std::min<size_t>(2, panels.size()); ++i) {
        if (!panels[i].unfinished.empty()) continue;
        PanelMap m;
        m.scale = float(px) / float(s.hi.x - s.lo.x);
        m.origin = at[i] + vec2(0.0f, float(px));
        m.lo = s.lo;
        draw_iso_line(cv, s, panels.size() == 3 && i == 0 ? p : e, m, vec3(1.0f), 1.5);
    }
    return cv;
}

// --- the window --------------------------------------------------------------------------------

namespace {

const vec3 kEngineLine(0.1f, 0.3f, 0.9f);

// Do two cells' answers agree (the case, the segments' edges and end points)?
bool same_cell(const CellView& a, const CellView& b, Method m, double h) {
    if (m == Method::blocky) return a.inside_centre == b.inside_centre;
    if (a.case_index != b.case_index || undirected(a.edges) != undirected(b.edges) ||
        a.segments.size() != b.segments.size())
        return false;
    auto close = [&](vec2 p, vec2 q) { return double(glm::length(p - q)) <= 1e-4 * h; };
    for (const Segment& sa : a.segments) {
        bool found = false;
        for (const Segment& sb : b.segments)
            found = found || (close(sa.a, sb.a) && close(sa.b, sb.b)) ||
                    (close(sa.a, sb.b) && close(sa.b, sb.a));
        if (!found) return false;
    }
    return true;
}

std::string bits_of(int c) {
    std::string b;
    for (int k = 3; k >= 0; --k) b += ((c >> k) & 1) ? '1' : '0';
    return b;
}
std::string point_text(vec2 p) { return "(" + fmt(p.x, "%.3f") + "," + fmt(p.y, "%.3f") + ")"; }

// Text in lines no wider than `width` (broken at spaces), the first at baseline y; returns the
// baseline after the last line.
float wrapped(kit::Canvas& cv, float x, float y, const std::string& text, double size, float width,
              float row, vec3 colour, bool bold = false) {
    std::string line, word;
    auto flush = [&](bool last) {
        const std::string longer = line.empty() ? word : line + " " + word;
        if (!line.empty() && cv.text_width(longer, size, bold) > width) {
            cv.text({x, y}, line, size, colour, kit::Canvas::Align::left, bold);
            y += row, line = "  " + word;
        } else {
            line = longer;
        }
        word.clear();
        if (last && !line.empty())
            cv.text({x, y}, line, size, colour, kit::Canvas::Align::left, bold), y += row;
    };
    for (char ch : text) {
        if (ch == ' ') flush(false);
        else word += ch;
    }
    flush(true);
    return y;
}

// A title shrunk to fit `width`, never below `least`.
void fitted_title(kit::Canvas& cv, vec2 at, const std::string& text, double size, double least,
                  float width, vec3 colour) {
    const double w = cv.text_width(text, size, true);
    cv.text(at, text, w > width ? std::max(least, size * width / w) : size, colour,
            kit::Canvas::Align::left, true);
}

// The field coloured: pale orange inside, pale blue outside, darker towards the iso-line.
vec3 field_colour(double f, double iso) {
    float k = float(std::min(1.0, std::abs(std::log(std::max(f, 1e-9) / iso)) / 2.0));
    return !std::isfinite(f) ? kit::no_value_colour
           : f >= iso        ? mix(vec3(0.98f, 0.8f, 0.6f), vec3(1.0f, 0.95f, 0.88f), k)
                             : mix(vec3(0.72f, 0.82f, 0.95f), vec3(0.95f, 0.97f, 1.0f), k);
}

}  // namespace

Marched march(const Setup& s, Method m) {
    static std::atomic<long> serials{0};
    Marched r;
    r.serial = ++serials, r.setup = s, r.method = m, r.cells = s.cells;
    r.parts = your_parts();
    r.any_yours = !none_yours(m, r.parts);
    r.missing = unfinished(m);
    const Parts e = engine_parts();
    // The engine's work first, then yours, each timed for the "has not returned" banner.
    r.ge = kit::engine_part([&] { return s.corners(e); });
    r.g = kit::student_part([&] { return s.corners(r.parts); });
    const size_t n = size_t(s.cells) * size_t(s.cells);
    r.yours.reserve(n), r.engine.reserve(n), r.crossed.reserve(n), r.differ.reserve(n);
    for (int iy = 0; iy < s.cells; ++iy) {
        kit::cancel_point();  // your per-cell functions run here: a row at a time
        for (int ix = 0; ix < s.cells; ++ix) {
            r.engine.push_back(kit::engine_part([&] { return run_cell(s, r.ge, ix, iy, m, e); }));
            r.yours.push_back(
                kit::student_part([&] { return run_cell(s, r.g, ix, iy, m, r.parts); }));
            r.dropped += r.yours.back().dropped;
            std::array<double, 4> fd{r.ge.at(ix, iy), r.ge.at(ix + 1, iy), r.ge.at(ix + 1, iy + 1),
                                     r.ge.at(ix, iy + 1)};
            const int c = kit::ms_case_index(fd, s.iso);
            r.crossed.push_back(c != 0 && c != 15);
            r.differ.push_back(!same_cell(r.yours.back(), r.engine.back(), m, s.h()));
            r.differing += r.differ.back();
        }
    }
    const int fine = 256;
    kit::Contour c =
        kit::contour_grid(s.corners(e, fine), {s.iso, s.lo, dvec2((s.hi.x - s.lo.x) / fine),
                                               kit::ContourMethod::interpolated, 0});
    for (auto seg : c.segments)
        r.iso.push_back({vec2(c.points[size_t(seg[0])]), vec2(c.points[size_t(seg[1])])});
    return r;
}

FieldPictures field_pictures(const Setup& s, dvec2 lo, dvec2 hi, ivec2 px) {
    FieldPictures f;
    f.lo = lo, f.hi = hi;
    const Parts& yours = your_parts();
    f.yours_done = yours.field.empty();
    auto picture = [&](const Parts& p, std::shared_ptr<kit::Canvas>& out, kit::Image& values) {
        kit::Image rgb(px.x, px.y, 3);
        values = kit::Image(px.x, px.y, 1);
        for (int y = 0; y < px.y; ++y) {
            kit::cancel_point();
            for (int x = 0; x < px.x; ++x) {
                dvec2 q = lo + (hi - lo) * dvec2((x + 0.5) / px.x, 1.0 - (y + 0.5) / px.y);
                double v = s.field(q, p);
                values.at(x, y) = float(v);
                rgb.set_rgb(x, y, field_colour(v, s.iso));
            }
        }
        out = std::make_shared<kit::Canvas>(px.x, px.y);  // uploaded here, copied when drawn
        out->image(rgb, vec2(0.0f), vec2(px));
    };
    kit::engine_part([&] { picture(engine_parts(), f.engine, f.engine_f); });
    if (f.yours_done) kit::student_part([&] { picture(yours, f.yours, f.yours_f); });
    return f;
}

GridLayout grid_layout(const kit::Stage& st, const Setup& s, const GridView& view) {
    GridLayout L;
    const float pad = float(12 * st.theme.scale), title = float(st.theme.body() * 1.8);
    const float side = std::max(16.0f, std::min(st.size.y - title - pad, st.size.x * 0.64f));
    L.box = {st.at + vec2(pad, title), vec2(side)};
    const double width = (s.hi.x - s.lo.x) / view.zoom;
    L.map.scale = float(side / width);
    L.map.lo = s.lo;
    const vec2 mid = L.box.at + 0.5f * L.box.size;
    L.map.origin = mid + vec2(-float(view.centre.x - s.lo.x) * L.map.scale,
                              float(view.centre.y - s.lo.y) * L.map.scale);
    L.lo = view.centre - 0.5 * width, L.hi = view.centre + 0.5 * width;
    L.text_x = L.box.at.x + side + 2 * pad, L.text_y = L.box.at.y + float(st.theme.small());
    return L;
}

std::vector<Segment> blocky_outline(const Marched& m, const Setup& s, int at, kit::Compare c) {
    const std::vector<CellView>& cells = m.shown(c);
    std::vector<std::uint8_t> in(cells.size(), 0);
    for (int k = 0; k < std::min(at, int(cells.size())); ++k)
        in[size_t(k)] = cells[size_t(k)].inside_centre;
    kit::Contour ct = kit::contour_blocky(in, m.cells, m.cells, s.lo, dvec2(s.h()));
    std::vector<Segment> out;
    for (auto sg : ct.segments)
        out.push_back({vec2(ct.points[size_t(sg[0])]), vec2(ct.points[size_t(sg[1])])});
    return out;
}

void method_code(Method m, kit::Steps& st) {
    if (m == Method::blocky) {
        st.code_title = "blocky cells (lab04.t2)";
        st.code = {"for each cell (i, j), row by row:", "  c = the centre of the cell",
                   "  inside = f(c) >= iso", "outline the cells inside"};
    } else {
        st.code_title = std::string(method_name(m)) + " marching squares";
        st.code = {"for each cell (i, j), row by row:",
                   "  f0..f3 = f at its 4 corners",
                   "  case = sum of 2^k for f_k >= iso",
                   "  edges = table[case]",
                   "  if case is 5 or 10 (a saddle):",
                   "    mean(f0..f3) >= iso: joined",
                   "  for each edge pair (a, b):",
                   m == Method::midpoint ? "    p, q = the middles of a, b"
                                         : "    p, q = where f = iso on a, b",
                   "    segment p -> q"};
    }
}

kit::Steps grid_steps(const Marched& m, const Setup& s, int at, kit::Compare c) {
    kit::Steps st;
    const std::vector<CellView>& cells = m.shown(c);
    st.count = int(cells.size());
    st.at = std::clamp(at, 0, st.count);
    st.unit = "one cell (" + std::to_string(m.cells) + " x " + std::to_string(m.cells) + " = " +
              std::to_string(st.count) + " cells)";
    method_code(m.method, st);
    st.values.push_back({"iso", fmt(s.iso, "%.4g")});
    if (st.at == 0) {
        st.line = 0;
        st.description = "Before the first cell: " + std::to_string(st.count) +
                         " cells to visit, row by row from the bottom left.";
        return st;
    }
    const CellView& cv = cells[size_t(st.at - 1)];
    st.values.push_back({"cell", "(" + std::to_string(cv.ix) + ", " + std::to_string(cv.iy) + ")"});
    if (m.method == Method::blocky) {
        st.line = st.at == st.count ? 3 : 2;
        st.values.push_back({"f(c)", fmt(cv.centre_f, "%.4g")});
        st.values.push_back({"inside", cv.inside_centre ? "yes" : "no"});
        st.description = "Cell (" + std::to_string(cv.ix) + ", " + std::to_string(cv.iy) +
                         "): f at its centre is " + fmt(cv.centre_f, "%.4g") +
                         (cv.inside_centre ? " >= iso, so the whole cell is inside."
                                           : " < iso, so the whole cell is outside.");
        return st;
    }
    st.values.push_back({"f0, f1", fmt(cv.f[0], "%.4f") + ", " + fmt(cv.f[1], "%.4f")});
    st.values.push_back({"f3, f2", fmt(cv.f[3], "%.4f") + ", " + fmt(cv.f[2], "%.4f")});
    st.values.push_back({"case", bits_of(cv.case_index) + " = " + std::to_string(cv.case_index)});
    std::string edges;
    for (EdgePair e : cv.edges)
        edges += (edges.empty() ? "" : ", ") + std::to_string(e.from) + "->" + std::to_string(e.to);
    st.values.push_back({"edges", edges.empty() ? "none" : edges});
    for (const Segment& sg : cv.segments)
        st.values.push_back({"segment", point_text(sg.a) + "-" + point_text(sg.b)});
    const bool saddle = cv.case_index == 5 || cv.case_index == 10;
    std::string where = "Cell (" + std::to_string(cv.ix) + ", " + std::to_string(cv.iy) +
                        "): case " + std::to_string(cv.case_index);
    if (cv.edges.empty()) {
        st.line = 2;
        st.description =
            where +
            (cv.case_index == 15 ? ", all four corners inside" : ", all four corners outside") +
            ": the contour does not cross it, no segment.";
    } else if (saddle) {
        st.line = 5;
        st.values.push_back({"mean", fmt((cv.f[0] + cv.f[1] + cv.f[2] + cv.f[3]) / 4, "%.4f")});
        st.description = where + ", a saddle: the mean of the corners " +
                         (cv.centre_inside ? ">= iso joins the two inside corners"
                                           : "< iso keeps the two inside corners apart") +
                         "; two segments.";
    } else {
        st.line = 8;
        st.description = where + ": the table gives " + std::to_string(cv.edges.size()) +
                         " segment" + (cv.edges.size() == 1 ? "" : "s") + ", edge " + edges + ".";
    }
    return st;
}

void draw_grid_view(kit::Canvas& cv, const kit::Stage& st, const Setup& s, const GridView& view,
                    const Marched& m, const FieldPictures* f, int at,
                    const std::vector<Segment>& outline, const std::vector<kit::Ball>& handles,
                    bool updating) {
    const kit::Theme& t = st.theme;
    const kit::Compare c = st.compare;
    const GridLayout L = grid_layout(st, s, view);
    const PanelMap& map = L.map;
    const double lw = t.line();
    const bool engine_shown = c == kit::Compare::reference || !m.any_yours;
    const std::vector<CellView>& cells = m.shown(c);
    at = std::clamp(at, 0, int(cells.size()));
    // Title: whose contour this is.
    std::string whose = c == kit::Compare::reference ? "the engine's"
                        : !m.any_yours ? "engine — " + m.missing + " is not done yet"
                        : c == kit::Compare::difference ? "yours (red) over the engine's (blue)"
                                                        : "yours";
    fitted_title(cv, st.at + vec2(float(12 * t.scale), float(t.body() * 1.3)),
                 whose + ": " + method_name(m.method) + ", " + std::to_string(m.cells) + " x " +
                     std::to_string(m.cells) + " cells, '" + s.source + "'" + resampled(s),
                 t.body(), t.small(), st.size.x - float(24 * t.scale),
                 !m.any_yours && c != kit::Compare::reference ? t.accent() : t.ink());

    cairo_save(cv.cr());
    cairo_rectangle(cv.cr(), L.box.at.x, L.box.at.y, L.box.size.x, L.box.size.y);
    cairo_clip(cv.cr());
    cv.fill_rect(L.box.at, L.box.size, vec3(0.9f));
    if (f) {  // the field (maybe of an older window while the new one computes)
        const std::shared_ptr<kit::Canvas>& img =
            !engine_shown && f->yours_done ? f->yours : f->engine;
        vec2 a = map.to_px(dvec2(f->lo.x, f->hi.y)), b = map.to_px(dvec2(f->hi.x, f->lo.y));
        if (img) {
            cairo_save(cv.cr());
            cairo_translate(cv.cr(), a.x, a.y);
            cairo_scale(cv.cr(), (b.x - a.x) / img->width(), (b.y - a.y) / img->height());
            cairo_set_source_surface(cv.cr(), img->surface(), 0, 0);
            cairo_pattern_set_filter(cairo_get_source(cv.cr()), CAIRO_FILTER_GOOD);
            cairo_rectangle(cv.cr(), 0, 0, img->width(), img->height());
            cairo_fill(cv.cr());
            cairo_restore(cv.cr());
        }
    }
    // The grid lines inside the visible window.
    const double h = s.h();
    const int i0 = std::max(0, int(std::floor((L.lo.x - s.lo.x) / h))),
              i1 = std::min(s.cells, int(std::ceil((L.hi.x - s.lo.x) / h)));
    const int j0 = std::max(0, int(std::floor((L.lo.y - s.lo.y) / h))),
              j1 = std::min(s.cells, int(std::ceil((L.hi.y - s.lo.y) / h)));
    const float cell_px = float(h) * map.scale;
    const vec3 grid_colour = cell_px > 6 ? kGridLine : vec3(0.88f);
    for (int i = i0; i <= i1; ++i)
        cv.line(map.to_px(dvec2(s.corner(i, 0))), map.to_px(dvec2(s.corner(i, s.cells))),
                grid_colour, 1);
    for (int j = j0; j <= j1; ++j)
        cv.line(map.to_px(dvec2(s.corner(0, j))), map.to_px(dvec2(s.corner(s.cells, j))),
                grid_colour, 1);
    for (const Segment& sg : m.iso)
        cv.line(map.to_px(dvec2(sg.a)), map.to_px(dvec2(sg.b)), kTrue, lw * 0.6);
    // Cells where yours and the engine's disagree (difference view), up to the current step.
    if (c == kit::Compare::difference && m.any_yours)
        for (int k = 0; k < at; ++k)
            if (m.differ[size_t(k)]) {
                const CellView& d = m.yours[size_t(k)];
                cv.fill_rect(map.to_px(dvec2(s.corner(d.ix, d.iy + 1))), vec2(cell_px),
                             vec3(0.9f, 0.1f, 0.1f), 0.3);
            }
    auto contour = [&](const std::vector<CellView>& cs, const std::vector<Segment>& blocky,
                       vec3 colour, double width) {
        if (m.method == Method::blocky) {
            for (const Segment& sg : blocky)
                cv.line(map.to_px(dvec2(sg.a)), map.to_px(dvec2(sg.b)), colour, width);
            return;
        }
        for (int k = 0; k < at; ++k)
            for (const Segment& sg : cs[size_t(k)].segments)
                cv.line(map.to_px(dvec2(sg.a)), map.to_px(dvec2(sg.b)), colour, width);
    };
    contour(cells, outline, kContour, lw * 1.8);
    if (c == kit::Compare::difference && m.any_yours)
        contour(m.engine, blocky_outline(m, s, at, kit::Compare::reference), kEngineLine, lw * 0.8);
    // The corners, when the cells are large enough to tell them apart.
    const kit::Grid2& g = engine_shown ? m.ge : m.g;
    // (All the discs of a kind as one path: thousands of corners cost one fill, not thousands.)
    if (cell_px >= 14 && (i1 - i0 + 1) * (j1 - j0 + 1) <= 2500) {  // beyond that, only noise
        const double r = std::clamp(0.12 * cell_px, 2.0, 7.0 * t.scale);
        cairo_t* cr = cv.cr();
        for (int kind = 0; kind < 3; ++kind) {  // inside, outside, no value
            cairo_new_path(cr);
            for (int iy = j0; iy <= j1; ++iy)
                for (int ix = i0; ix <= i1; ++ix) {
                    const double v = g.at(ix, iy);
                    const int k = !std::isfinite(v) ? 2 : v >= s.iso ? 0 : 1;
                    if (k != kind) continue;
                    const vec2 q = map.to_px(dvec2(s.corner(ix, iy)));
                    cairo_new_sub_path(cr);
                    cairo_arc(cr, q.x, q.y, r, 0, 2 * M_PI);
                }
            const vec3 colour = kind == 0 ? kInside : kind == 1 ? kOutside : kit::no_value_colour;
            cairo_set_source_rgb(cr, colour.x, colour.y, colour.z);
            if (kind == 1) {
                cairo_set_line_width(cr, 1.5);
                cairo_stroke(cr);
            } else {
                cairo_fill(cr);
            }
        }
    }
    // The current cell and the segments it made.
    if (at > 0) {
        const CellView& cur = cells[size_t(at - 1)];
        cv.rect(map.to_px(dvec2(s.corner(cur.ix, cur.iy + 1))), vec2(cell_px), kCurrent,
                std::max(2.0, 2 * lw));
        for (const Segment& sg : cur.segments) {
            cv.line(map.to_px(dvec2(sg.a)), map.to_px(dvec2(sg.b)), vec3(0.0f, 0.6f, 0.2f),
                    2.5 * lw);
            cv.disc(map.to_px(dvec2(sg.a)), 2.5 * lw, vec3(0.0f, 0.45f, 0.15f));
            cv.disc(map.to_px(dvec2(sg.b)), 2.5 * lw, vec3(0.0f, 0.45f, 0.15f));
        }
        if (m.method == Method::blocky) {
            dvec2 centre = dvec2(s.corner(cur.ix, cur.iy)) + 0.5 * h;
            cv.disc(map.to_px(centre), std::clamp(0.15 * cell_px, 3.0, 8.0 * t.scale),
                    cur.inside_centre ? kInside : kOutside);
        }
    }
    for (const kit::Ball& b : handles) {  // the handles to drag
        vec2 q = map.to_px(b.c);
        const float r = float(9 * t.scale);
        cv.line(q - vec2(r, 0), q + vec2(r, 0), vec3(0.1f), lw);
        cv.line(q - vec2(0, r), q + vec2(0, r), vec3(0.1f), lw);
        cv.circle(q, r * 0.7, vec3(0.1f), lw * 0.6);
    }
    cairo_restore(cv.cr());
    cv.rect(L.box.at, L.box.size, t.muted(), 1);
    if (updating)
        cv.text(L.box.at +
                    vec2(L.box.size.x - float(6 * t.scale), L.box.size.y - float(8 * t.scale)),
                "updating…", t.small(), vec3(0.2f), kit::Canvas::Align::right);

    // The column beside the grid: whose pieces, the current cell's case, counts, the legend.
    const double fs = t.small();
    const float row = float(fs * 1.4), width = st.at.x + st.size.x - L.text_x - float(8 * t.scale);
    float y = L.text_y;
    const Parts shown_parts = c == kit::Compare::reference ? engine_parts() : m.parts;
    const std::array<std::string, 2> whose_lines = parts_lines(m.method, shown_parts, true);
    y = wrapped(cv, L.text_x, y, whose_lines[0], fs, width, row, t.ink());
    y = wrapped(cv, L.text_x, y, whose_lines[1], fs, width, row,
                t.high_contrast ? t.accent() : kEngine, true);
    y += row * 0.4f;
    auto line = [&](const std::string& text, vec3 colour, bool bold = false) {
        // The legend's last lines give way when the column is full (high contrast's larger
        // text), rather than run past the stage.
        if (y + row * 0.3f > st.at.y + st.size.y) return;
        y = wrapped(cv, L.text_x, y, text, fs, width, row, colour, bold);
    };
    size_t segs = 0;
    if (m.method == Method::blocky) segs = outline.size();
    else
        for (int k = 0; k < at; ++k) segs += cells[size_t(k)].segments.size();
    line(kit::count_of(long(segs), "segment") + " after " + kit::count_of(at, "cell"), t.ink());
    if (c == kit::Compare::difference && m.any_yours) {
        int n = 0;
        for (int k = 0; k < at; ++k) n += m.differ[size_t(k)];
        line(std::to_string(n) + " of these cells differ from the engine's (" +
                 std::to_string(m.differing) + " in all)",
             n ? kContour : t.ink(), true);
    }
    if (m.dropped > 0 && !engine_shown)
        line(std::to_string(m.dropped) + " answers not drawable (edge outside 0..3?)", kContour,
             true);
    if (at > 0 && m.method != Method::blocky) {
        const CellView& cur = cells[size_t(at - 1)];
        const float side = std::min(float(110 * t.scale), width * 0.5f);
        y += row * 0.3f;
        draw_glyph(cv, {L.text_x + float(10 * t.scale), y}, side, cur.case_index, cur.edges);
        cv.text({L.text_x + side + float(30 * t.scale), y + side * 0.5f},
                "case " + std::to_string(cur.case_index), t.body(), t.ink(),
                kit::Canvas::Align::left, true);
        y += side + row * 1.2f;
    }
    line("grey: the true iso-line", kTrue);
    line("filled: inside (f >= iso)", kInside);
    line("hollow: outside", kOutside);
    if (c == kit::Compare::difference && m.any_yours)
        line("blue: the engine's contour", kEngineLine);
    if (!s.balls.empty()) line("drag a ball (+), or pan", t.muted());
}

std::optional<kit::Inspection> inspect_grid(const kit::Stage& st, const Setup& s,
                                            const GridView& view, const Marched* m,
                                            const FieldPictures* f, vec2 q) {
    const GridLayout L = grid_layout(st, s, view);
    if (!L.box.contains(q)) return std::nullopt;
    const dvec2 d = L.map.to_domain(q);
    kit::Inspection in;
    in.marker = q;
    in.lines.push_back("x, y = " + fmt(d.x, "%.4f") + ", " + fmt(d.y, "%.4f"));
    const bool engine = st.compare == kit::Compare::reference || (m && !m->any_yours);
    if (f && d.x >= f->lo.x && d.y >= f->lo.y && d.x < f->hi.x && d.y < f->hi.y) {
        const bool yours = !engine && f->yours_done;
        const kit::Image& v = yours ? f->yours_f : f->engine_f;
        if (v.width > 0) {
            int x =
                std::clamp(int((d.x - f->lo.x) / (f->hi.x - f->lo.x) * v.width), 0, v.width - 1);
            int y =
                std::clamp(int((f->hi.y - d.y) / (f->hi.y - f->lo.y) * v.height), 0, v.height - 1);
            in.lines.push_back("f = " + fmt(v.at(x, y), "%.5g") +
                               (!s.file.values.empty() ? " (the loaded grid)"
                                : yours                ? " (yours)"
                                                       : " (engine)"));
        }
    }
    const int ix = int(std::floor((d.x - s.lo.x) / s.h())),
              iy = int(std::floor((d.y - s.lo.y) / s.h()));
    if (!m || ix < 0 || iy < 0 || ix >= m->cells || iy >= m->cells) return in;
    const CellView& c = m->shown(st.compare)[size_t(iy) * size_t(m->cells) + size_t(ix)];
    in.lines.push_back("cell (" + std::to_string(ix) + ", " + std::to_string(iy) + ")");
    if (m->method == Method::blocky) {
        in.lines.push_back("f(centre) = " + fmt(c.centre_f, "%.5g") +
                           (c.inside_centre ? ": inside" : ": outside"));
    } else {
        in.lines.push_back("case " + std::to_string(c.case_index) + " (" + bits_of(c.case_index) +
                           ")");
        in.lines.push_back("f3 " + fmt(c.f[3], "%.4f") + "  f2 " + fmt(c.f[2], "%.4f"));
        in.lines.push_back("f0 " + fmt(c.f[0], "%.4f") + "  f1 " + fmt(c.f[1], "%.4f"));
    }
    if (st.compare == kit::Compare::difference && m->any_yours)
        in.lines.push_back(m->differ[size_t(iy) * size_t(m->cells) + size_t(ix)]
                               ? "differs from the engine's"
                               : "the same as the engine's");
    return in;
}

}  // namespace lab04
