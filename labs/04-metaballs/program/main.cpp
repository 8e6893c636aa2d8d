// Lab 04 — 2D metaballs and marching squares: the program. Steps marching squares through the
// grid one cell at a time with your functions (lab04.cpp); drag the balls, switch the method.
#include "lab04.hpp"
#include "report.hpp"
#include "views.hpp"

#include "kit/background.hpp"
#include "kit/cli.hpp"
#include "kit/figure.hpp"
#include "kit/measure.hpp"
#include "kit/window.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>

using namespace kit;
using namespace lab04;

namespace {

const LabInfo kInfo{
    "lab04-metaballs",
    "Lab 04 — 2D metaballs and marching squares",
    "Steps marching squares through a grid one cell at a time with your functions from\n"
    "labs/04-metaballs/lab04.cpp (the engine's where a task is unfinished): corners, case index,\n"
    "table entry, crossings, segments.",
    "classic",
    "out/lab04",
    {"Tab  blocky / midpoint / interpolated", "+ / -  grid: 2 .. 256 cells a side",
     "Shift + Right / Left  next / previous crossed cell", "wheel  zoom about the cursor",
     "arrows, drag off a ball  pan", "drag a ball (+)  move it", "1  animate the balls / stop",
     "R  balls, view and step 0", "D  both contours: red cells differ"},
    {{"--balls", "NAME", "ball set: trio (default), peers, pair, single, tiny"},
     {"--field", "FILE", "contour a raw .f32/.f64 grid or any image instead of metaballs"},
     {"--iso", "V", "the iso level (default 1 for metaballs and grids, 0.5 for images)"},
     {"--cells", "N", "cells per side of the grid, 2..256 (default 16)"}}};

// The grid of the options: --balls or --field, --iso and --cells.
Setup options_setup(const LabOptions& o) {
    std::string field = o.text("--field");
    std::string ext = std::filesystem::path(field).extension().string();
    bool image = !field.empty() && ext != ".f32" && ext != ".f64";
    double iso = o.number("--iso", image ? 0.5 : 1.0, -1e30, 1e30);
    return make_setup(o.text("--balls", "trio"), field, iso, o.integer("--cells", 16, 2, 256));
}

int headless(const LabOptions& o) {
    std::filesystem::create_directories(o.out);
    StepView v{options_setup(o), Method::interpolated, 0};
    const Setup& s = v.setup;  // one copy of a loaded grid, however large
    kit::Grid2 g = s.corners(engine_parts());
    int total = s.cells * s.cells;  // a step in the middle that shows a saddle or a crossing
    for (int k = total / 2; k < total && v.step == 0; ++k)
        if (!run_cell(s, g, k % s.cells, k / s.cells, Method::interpolated, engine_parts())
                 .edges.empty())
            v.step = k + 1;
    progress(1, 5, "drawing lab04_field");
    draw_field(s, {1280, 480}).write_png(o.out + "/lab04_field.png");
    progress(2, 5, "drawing lab04_step");
    draw_step_view(v, {1280, 720}).write_png(o.out + "/lab04_step.png");
    progress(3, 5, "drawing lab04_methods");
    draw_methods(s, {1280, 580}).write_png(o.out + "/lab04_methods.png");
    progress(4, 5, "drawing lab04_cases");
    draw_cases({1280, 500}).write_png(o.out + "/lab04_cases.png");
    progress(5, 5, "writing the contour (CSV, SVG)");
    // A loaded grid is contoured as given, at its own resolution, in its own index units
    // (corner (ix, iy) at x = ix, y = iy); the metaballs at 128 x 128 cells over the domain.
    const bool own = !s.file.values.empty();
    const Grid2 fine = own ? Grid2() : s.corners(engine_parts(), 128);
    const Grid2& all = own ? s.file : fine;
    const dvec2 lo = own ? dvec2(0.0) : s.lo, hi = own ? dvec2(all.nx - 1, all.ny - 1) : s.hi;
    Contour c = contour_grid(all, {s.iso, lo, (hi - lo) / dvec2(all.nx - 1, all.ny - 1),
                                   ContourMethod::interpolated, 0});
    std::vector<Polyline> lines = join_segments(c);
    write_segments_csv(o.out + "/lab04_segments.csv", c);
    write_polylines_csv(o.out + "/lab04_polylines.csv", lines);
    write_polylines_svg(o.out + "/lab04_contour.svg", lines, lo, hi);
    std::cout << "lab04: figures and contour (" << c.segments.size() << " segments, "
              << lines.size() << " polylines at " << all.nx - 1 << " x " << all.ny - 1 << " cells"
              << (own ? ", the grid as given, in its index units" : "") << ") written to " << o.out
              << "/\n";
    if (c.skipped_cells > 0)
        std::cout << "lab04: " << c.skipped_cells
                  << " cells with a NaN or Inf corner were left out (the contour is open there)\n";
    return 0;
}

// A Background job asked for often (every drag and tick): a new key waits while the job of
// the last one runs (up to 0.3 s), so the picture keeps up instead of being cancelled over and
// over; the window redraws when the job ends, and the next draw asks for the newest key.
template <class T> struct Throttled {
    Background<T> job;
    std::string key;
    std::chrono::steady_clock::time_point at;
    template <class W> void want(const std::string& k, const JobInfo& info, W work) {
        const auto now = std::chrono::steady_clock::now();
        if (k == key) return;
        if (!key.empty() && !job.finished() && now - at < std::chrono::milliseconds(300)) return;
        job.want(k, info, 1, std::move(work));
        key = k, at = now;
    }
};

int program(const LabOptions& o) {
    if (o.mode == LabOptions::Mode::headless) return headless(o);
    if (o.mode == LabOptions::Mode::report) return run_report(o);
    Setup setup = options_setup(o);
    const std::vector<kit::Ball> start = setup.balls;
    const GridView home{0.5 * (setup.lo + setup.hi), 1.0};
    Method method = Method::interpolated;
    GridView view = home;
    int step = 0;
    const int sizes[] = {2, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256};
    int held = -1;  // the ball being dragged
    bool panning = false, animate = false, have_stage = false;
    vec2 last_mouse(0.0f);
    double time_s = 0;
    Stage last;
    Throttled<Marched> marched;
    Throttled<FieldPictures> field;
    struct {  // the blocky outline of the cells done, for the step and result it was made for
        long serial = -1;
        int at = -1;
        Compare compare = Compare::yours;
        std::vector<Segment> segments;
    } outline;

    auto balls_key = [&] {
        std::string k;
        for (const kit::Ball& b : setup.balls)
            k += fmt(b.c.x, "%.9g") + "," + fmt(b.c.y, "%.9g") + "," + fmt(b.r, "%.9g") + ";";
        return k;
    };
    auto want = [&](const Stage& st) {
        const std::string balls = balls_key();
        const Setup copy = setup;  // the work's own copy
        const Method m = method;
        marched.want(balls + " " + std::to_string(setup.cells) + " " + method_name(m),
                     {"marching squares over every cell", "lab04.t1 lab04.t3 lab04.t4 lab04.t5"},
                     [copy, m](int) { return march(copy, m); });
        const GridLayout L = grid_layout(st, setup, view);
        const ivec2 px = glm::max(ivec2(L.box.size / 2.0f), ivec2(8));
        const dvec2 lo = L.lo, hi = L.hi;
        field.want(balls + " " + fmt(lo.x, "%.9g") + " " + fmt(lo.y, "%.9g") + " " +
                       fmt(hi.x, "%.9g") + " " + std::to_string(px.x),
                   {"sampling the field", "lab04.t1"},
                   [copy, lo, hi, px](int) { return field_pictures(copy, lo, hi, px); });
    };
    auto clamp_view = [&] {
        view.zoom = std::clamp(view.zoom, 1.0, 64.0);
        view.centre = glm::clamp(view.centre, setup.lo, setup.hi);
    };
    auto crossed_from = [&](int from, int by) {  // the next step whose cell the iso-line crosses
        auto m = marched.job.latest();
        if (!m || m->cells != setup.cells) return -1;
        const int total = int(m->crossed.size());
        for (int k = from + by; k >= 1 && k <= total; k += by)
            if (m->crossed[size_t(k - 1)]) return k;
        return -1;
    };

    Lab lab;
    lab.input = [&](const Input& in) {
        const int total = setup.cells * setup.cells;
        if (in.kind == Input::Kind::key) {
            if (in.key == Key::next_mode) {
                method = Method((int(method) + 1) % 3);
                notify(std::string("method: ") + method_name(method));
            } else if (in.key == Key::plus || in.key == Key::minus) {
                int i = 0;
                while (i < 13 && sizes[i] < setup.cells) ++i;
                const int to = std::clamp(i + (in.key == Key::plus ? 1 : -1), 0, 13);
                const bool at_end = step >= total;
                if (sizes[to] == setup.cells)
                    notify("grid at its " + std::string(to == 0 ? "coarsest" : "finest") + " (" +
                           std::to_string(setup.cells) + " x " + std::to_string(setup.cells) + ")");
                else
                    notify("grid " + std::to_string(sizes[to]) + " x " + std::to_string(sizes[to]));
                setup.cells = sizes[to];
                step =
                    at_end ? setup.cells * setup.cells : std::min(step, setup.cells * setup.cells);
            } else if (in.shift && (in.key == Key::left || in.key == Key::right)) {
                const int k = crossed_from(step, in.key == Key::right ? 1 : -1);
                if (k < 0)
                    notify(in.key == Key::right ? "no crossed cell after this one"
                                                : "no crossed cell before this one");
                else step = k;
            } else if (in.key == Key::left || in.key == Key::right || in.key == Key::up ||
                       in.key == Key::down) {
                const double d = 0.125 * (setup.hi.x - setup.lo.x) / view.zoom;
                view.centre += dvec2(in.key == Key::left    ? -d
                                     : in.key == Key::right ? d
                                                            : 0,
                                     in.key == Key::down ? -d
                                     : in.key == Key::up ? d
                                                         : 0);
                clamp_view();
                if (view.zoom == 1) notify("pan (R: the whole grid again; the wheel zooms)");
            } else if (in.key == Key::digit && in.digit == 1) {
                animate = !animate && !setup.balls.empty();
                notify(animate               ? "animating the balls (1: stop)"
                       : setup.balls.empty() ? "a loaded field has no balls to animate"
                                             : "the balls stop");
            } else if (in.key == Key::reset) {
                setup.balls = start, view = home, step = 0, animate = false;
                notify("reset: the balls, the view and the first step");
            } else return;
        } else if (in.kind == Input::Kind::click && have_stage) {
            const GridLayout L = grid_layout(last, setup, view);
            float best = float(16 * last.theme.scale);
            for (size_t i = 0; i < setup.balls.size(); ++i) {
                const float d = length(L.map.to_px(setup.balls[i].c) - in.mouse);
                if (d < best) best = d, held = int(i);
            }
            panning = held < 0 && L.box.contains(in.mouse);
            last_mouse = in.mouse;
            if (held < 0 && !panning) return;
        } else if (in.kind == Input::Kind::drag && have_stage && (held >= 0 || panning)) {
            const GridLayout L = grid_layout(last, setup, view);
            if (held >= 0) {
                setup.balls[size_t(held)].c =
                    glm::clamp(L.map.to_domain(in.mouse), setup.lo, setup.hi);
            } else {
                const vec2 d = in.mouse - last_mouse;
                view.centre -= dvec2(d.x, -d.y) / double(L.map.scale);
                clamp_view();
            }
            last_mouse = in.mouse;
        } else if (in.kind == Input::Kind::release) {
            held = -1, panning = false;
            return;
        } else if (in.kind == Input::Kind::wheel && have_stage) {
            const GridLayout L = grid_layout(last, setup, view);
            if (!L.box.contains(in.mouse)) return;
            const dvec2 under = L.map.to_domain(in.mouse);
            const double before = view.zoom;
            view.zoom = std::clamp(view.zoom * std::pow(1.25, in.wheel), 1.0, 64.0);
            view.centre = under - (under - view.centre) * (before / view.zoom);
            clamp_view();
            notify(view.zoom == before ? std::string(before == 1 ? "zoomed out fully (1x)"
                                                                 : "zoomed in fully (64x)")
                                       : "zoom " + fmt(view.zoom, "%.3g") + "x");
        } else if (in.kind == Input::Kind::tick && animate) {
            time_s += in.dt_s;
            for (size_t i = 0; i < start.size(); ++i)  // each ball on its own small circle
                setup.balls[i].c =
                    start[i].c + 0.06 * dvec2(std::cos(time_s * (0.7 + 0.3 * i) + i),
                                              std::sin(time_s * (0.5 + 0.2 * i) + 2 * i));
        } else return;
        if (have_stage) want(last);  // start the work now, so the next frame can show it
    };
    lab.steps = [&]() -> Steps {
        auto m = marched.job.latest();
        if (!m || m->cells != setup.cells || m->method != method) {
            Steps pending{.pending = "marching the cells…"};
            method_code(method, pending);  // the code stays beside the picture meanwhile
            return pending;
        }
        return grid_steps(*m, m->setup, step, last.compare);
    };
    lab.seek = [&](int n) { step = n; };
    lab.draw = [&](Canvas& canvas, const Stage& st) {
        last = st, have_stage = true;
        want(st);
        std::string hud = std::string("method: ") + method_name(method) + "   cells " +
                          std::to_string(setup.cells) + " x " + std::to_string(setup.cells) +
                          (view.zoom > 1 ? "   zoom " + fmt(view.zoom, "%.3g") + "x" : "") + "   " +
                          (setup.balls.empty() ? "field " + setup.source : "drag a ball");
        auto m = marched.job.latest();
        if (!m) {
            draw_waiting(canvas, st.at, st.size, "marching the cells…", st.theme);
            return hud;
        }
        if (m->cells == setup.cells) step = std::clamp(step, 0, int(m->yours.size()));
        const int at = std::min(step, int(m->yours.size()));
        if (m->method == Method::blocky &&
            (outline.serial != m->serial || outline.at != at || outline.compare != st.compare)) {
            outline.segments = blocky_outline(*m, m->setup, at, st.compare);
            outline.serial = m->serial, outline.at = at, outline.compare = st.compare;
        }
        auto f = field.job.latest();
        draw_grid_view(canvas, st, m->setup, view, *m, f.get(), at, outline.segments, setup.balls,
                       !marched.job.finished() || !field.job.finished() ||
                           m->cells != setup.cells || m->method != method);
        return hud;
    };
    lab.inspect = [&](vec2 q) -> std::optional<Inspection> {
        auto m = marched.job.latest();
        auto f = field.job.latest();
        return inspect_grid(last, m ? m->setup : setup, view, m.get(), f.get(), q);
    };
    lab.animating = [&] { return animate; };
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
