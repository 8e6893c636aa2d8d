// Lab 04 — 2D metaballs and marching squares: the program. Steps marching squares through the
// grid one cell at a time with your functions (lab04.cpp); drag the balls, switch the method.
#include "lab04.hpp"
#include "report.hpp"
#include "views.hpp"

#include "kit/cli.hpp"
#include "kit/window.hpp"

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
    {"Space, Backspace  next / previous cell", "Right, Left  next / previous crossed cell",
     "Tab  blocky / midpoint / interpolated", "+/-  grid resolution", "drag  move a ball",
     "Up  animate the balls"},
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

int program(const LabOptions& o) {
    if (o.mode == LabOptions::Mode::headless) return headless(o);
    if (o.mode == LabOptions::Mode::report) return run_report(o);
    StepView v{options_setup(o), Method::interpolated, 0};
    const std::vector<kit::Ball> start = v.setup.balls;
    const int sizes[] = {2, 4, 6, 8, 12, 16, 24, 32, 48, 64};
    std::optional<Canvas> frame;
    int held = -1;  // the ball being dragged
    bool animate = false;
    double time_s = 0;
    ivec2 size(1280, 720);
    auto crossed = [&](int step) {  // does cell `step - 1` hold a segment?
        int n = v.setup.cells;
        Parts e = engine_parts();
        return !run_cell(v.setup, v.setup.corners(e), (step - 1) % n, (step - 1) / n,
                         Method::interpolated, e)
                    .edges.empty();
    };
    Lab lab;
    lab.input = [&](const Input& in) {
        int total = v.setup.cells * v.setup.cells;
        if (in.kind == Input::Kind::key) {
            if (in.key == Key::step) v.step = std::min(v.step + 1, total);
            else if (in.key == Key::step_back) v.step = std::max(v.step - 1, 0);
            else if (in.key == Key::right) do
                    ++v.step;
                while (v.step < total && !crossed(v.step));
            else if (in.key == Key::left) do
                    --v.step;
                while (v.step > 0 && !crossed(v.step));
            else if (in.key == Key::reset) v.step = 0, v.setup.balls = start, animate = false;
            else if (in.key == Key::next_mode) v.method = Method((int(v.method) + 1) % 3);
            else if (in.key == Key::up) animate = !animate;
            else if (in.key == Key::plus || in.key == Key::minus) {
                int i = 0;
                while (i < 9 && sizes[i] < v.setup.cells) ++i;
                i = std::clamp(i + (in.key == Key::plus ? 1 : -1), 0, 9);
                v.setup.cells = sizes[i], v.step = std::min(v.step, sizes[i] * sizes[i]);
            } else return;
            v.step = std::clamp(v.step, 0, v.setup.cells * v.setup.cells);
        } else if (in.kind == Input::Kind::click) {
            PanelMap m = step_view_map(v.setup, size);
            for (size_t i = 0; i < v.setup.balls.size(); ++i)
                if (length(m.to_px(v.setup.balls[i].c) - in.mouse) < 16.0f) held = int(i);
            if (held < 0) return;
        } else if (in.kind == Input::Kind::drag && held >= 0) {
            dvec2 p = step_view_map(v.setup, size).to_domain(in.mouse);
            v.setup.balls[held].c = glm::clamp(p, v.setup.lo, v.setup.hi);
        } else if (in.kind == Input::Kind::release) {
            held = -1;
            return;
        } else if (in.kind == Input::Kind::tick && animate) {
            time_s += in.dt_s;
            for (size_t i = 0; i < start.size(); ++i)  // each ball on its own small circle
                v.setup.balls[i].c =
                    start[i].c + 0.06 * dvec2(std::cos(time_s * (0.7 + 0.3 * i) + i),
                                              std::sin(time_s * (0.5 + 0.2 * i) + 2 * i));
        } else return;
        frame.reset();
    };
    lab.draw = [&](Canvas& canvas, const Stage&) {
        size = ivec2(canvas.width(), canvas.height() - 40);
        if (!frame) frame = draw_step_view(v, size);
        canvas.image(frame->to_image(), {0, 0}, vec2(frame->width(), frame->height()));
        return std::string("method: ") + method_name(v.method) + "   step " +
               std::to_string(v.step) + " / " + std::to_string(v.setup.cells * v.setup.cells) +
               "   cells " + std::to_string(v.setup.cells) + "   " +
               (v.setup.balls.empty() ? "field " + v.setup.source : "drag a ball");
    };
    WindowOptions w = window_options(kInfo, o);
    lab.animating = [&] { return animate; };
    run_window(w, lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
