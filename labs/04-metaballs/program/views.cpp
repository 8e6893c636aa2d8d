// Lab 04 — the program's pieces: the field, marching squares cell by cell with your functions
// (or the engine's), the step-by-step view, the methods figure and the case table.
#include "views.hpp"

#include "kit/measure.hpp"
#include "kit/figure.hpp"
#include "kit/colormap.hpp"
#include "kit/task.hpp"

#include <algorithm>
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
                 float step, float width) {
    for (int i = 0; i < 2; ++i) {
        std::string rest = lines[i], line;
        while (!rest.empty()) {
            size_t cut = rest.find(", ");
            std::string word = rest.substr(0, cut == std::string::npos ? rest.size() : cut + 1);
            rest = cut == std::string::npos ? "" : rest.substr(cut + 2);
            std::string longer = line.empty() ? word : line + " " + word;
            if (!line.empty() && cv.text_width(longer, size, i == 1) > width) {
                cv.text(at, line, size, i == 0 ? vec3(0.0f) : kEngine, kit::Canvas::Align::left,
                        i == 1);
                at.y += step, line = "   " + word;
            } else line = longer;
        }
        if (line.empty()) continue;
        cv.text(at, line, size, i == 0 ? vec3(0.0f) : kEngine, kit::Canvas::Align::left, i == 1);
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
                 std::to_string(run_contour(s, s.corners(e), v.method, e).size()) + " segments");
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

}  // namespace lab04
