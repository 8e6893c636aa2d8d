// Lab 05 — marching cubes: the program. One cube stepped corner by corner with your lab05.cpp,
// then the whole field meshed with your functions beside the engine's, shaded, error-coloured,
// checked for watertightness and written as PLY and OBJ.
#include "lab05.hpp"
#include "views.hpp"
#include "report.hpp"

#include "kit/figure.hpp"
#include "kit/task.hpp"
#include "kit/window.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

using namespace kit;

namespace {

const LabInfo kInfo{
    "lab05-marching-cubes",
    "Lab 05 — marching cubes",
    "Steps one cube through your labs/05-marching-cubes/lab05.cpp (its corners, case index,\n"
    "crossings and triangles), then meshes a field with your functions beside the engine's:\n"
    "shaded, coloured by distance to the true surface, checked (watertight, Euler), as PLY/OBJ.\n"
    "--scene: metaballs (the peers' 8 balls), a built-in or file SDF scene, or a raw .f32/.f64\n"
    "grid (metaballs3d_N.* files: iso 1 on [0,1]^3; other grids: iso 0, below = inside).",
    "metaballs",
    "out/lab05",
    {"Tab  one cube / mesh / distance error", "+/-  the case (cube view) or the grid size",
     "Space, Backspace  step through corners, crossings, triangles", "drag  rotate"}};

enum class View { cube, mesh, error };
const char* kViewNames[] = {"one cube", "mesh", "distance error"};
const int kSizes[] = {8, 12, 16, 24, 32, 48, 64, 96, 128};

struct State {
    View view = View::cube;
    int case_index = 0b10100011, step = 99, size = 5;  // corners 0, 1, 5 and 7 below: two pieces
    float yaw = 35.0f, pitch = 25.0f;
};

Canvas figure(const State& s, const lab05::Meshes& m) {
    if (s.view == View::cube) {
        Canvas c(1280, 720);
        c.clear(vec3(1.0f));
        const lab05::Steps steps = lab05::mixed_steps();
        CubeView v = lab05::cube_view(s.case_index, s.step, s.yaw, s.pitch, steps);
        draw_cube_view(c, {0, 0}, {1280, 720}, v);
        if (steps.any_yours) c.text({24, 64}, steps.label, text_size::small, vec3(0.3f));
        char edges[16];
        std::snprintf(edges, sizeof edges, "0x%03x", unsigned(mc::edge_table[s.case_index]));
        c.text({24, 36},
               "case " + std::to_string(s.case_index) + ":  edge_table = " + edges + ",  " +
                   std::to_string(mc::triangle_count(s.case_index)) +
                   " triangles in tri_table   (+/- another case)",
               text_size::body, vec3(0.1f), Canvas::Align::left, true);
        return c;
    }
    const bool error = s.view == View::error;
    const ivec2 size(600, 480);
    Camera cam = camera_for_bounds(mesh_bounds(m.engine), s.yaw, s.pitch, size.x, size.y);
    ColorScale scale{1e-5f, 1e-2f, Colormap::magma, true};
    if (error && m.field.distance &&
        !m.engine.triangles.empty()) {  // two decades below the largest error
        float top = float(mesh_error(m.engine, m.field.distance).centroid_max);
        scale.hi = std::max(top, 1e-7f), scale.lo = scale.hi * 0.01f;
    }
    auto shade = [&](Mesh mesh) {
        if (error && m.field.distance) {
            MeshError e = mesh_error(mesh, m.field.distance);
            mesh.triangle_colours.resize(mesh.triangles.size());
            for (size_t t = 0; t < e.triangle.size(); ++t)
                mesh.triangle_colours[t] =
                    colormap(scale.map, scale.to_unit(std::max(e.triangle[t], 1e-9f)));
        }
        return render_mesh(mesh, cam);
    };
    Panel mine{m.steps.brief.empty() ? "your lab05.cpp" : "your lab05.cpp (" + m.steps.brief + ")",
               {},
               m.unfinished};
    Panel ref{"reference (engine)", shade(m.engine)};
    if (m.unfinished.empty()) mine.image = shade(m.yours);
    if (error && m.field.distance) ref.scale = scale, ref.scale_title = "distance";
    std::string caption =
        lab05::checks("engine", m.engine, false) +
        (m.unfinished.empty() ? "   |   " + lab05::checks("yours", m.yours, m.soup) : "");
    if (error && !m.field.distance) caption = "a raw grid: no true surface to measure against";
    return draw_panels({mine, ref}, size,
                       m.field.name + ", " + std::to_string(m.field.grid.nx) + "^3 points.  " +
                           caption);
}

int headless(const LabOptions& o, State s) {
    std::filesystem::create_directories(o.out);
    lab05::Meshes m = lab05::make_meshes(o.scene, kSizes[s.size]);
    const std::pair<View, const char*> figures[] = {
        {View::cube, "lab05_cube"}, {View::mesh, "lab05_mesh"}, {View::error, "lab05_error"}};
    for (int i = 0; i < 3; ++i) {
        progress(i + 1, 4, std::string("drawing ") + figures[i].second);
        s.view = figures[i].first;
        figure(s, m).write_png(o.out + "/" + figures[i].second + ".png");
    }
    s.view = View::cube;  // the steps of one cube, for the slides
    const int crossings = std::popcount(unsigned(mc::edge_table[s.case_index]));
    for (auto [k, name] :
         {std::pair<int, const char*>{8, "corners"}, {8 + crossings, "crossings"}}) {
        s.step = k;
        figure(s, m).write_png(o.out + "/lab05_cube_" + name + ".png");
    }
    progress(4, 4, "writing lab05_mesh.ply / .obj");
    write_ply(o.out + "/lab05_mesh.ply", m.engine);
    write_obj(o.out + "/lab05_mesh.obj", m.engine);
    if (m.unfinished.empty()) write_ply(o.out + "/lab05_yours.ply", m.yours);
    std::cout << "lab05: figures and meshes written to " << o.out << "/\n";
    return 0;
}

int program(const LabOptions& o) {
    State s;
    if (o.mode == LabOptions::Mode::headless) return headless(o, s);
    if (o.mode == LabOptions::Mode::report) return lab05::run_report(o);
    std::optional<lab05::Meshes> meshes;
    std::optional<Canvas> frame;  // redrawn only when the state changes
    vec2 drag_from(0.0f);
    Lab lab;
    lab.input = [&](const Input& in) {
        const int steps = cube_view_steps(
            lab05::cube_view(s.case_index, s.step, s.yaw, s.pitch, lab05::mixed_steps()));
        if (in.kind == Input::Kind::key) {
            if (in.key == Key::next_mode) s.view = View((int(s.view) + 1) % 3);
            else if (in.key == Key::plus || in.key == Key::minus) {
                int d = in.key == Key::plus ? 1 : -1;
                if (s.view == View::cube) s.case_index = (s.case_index + d + 256) % 256, s.step = 0;
                else s.size = std::clamp(s.size + d, 0, int(std::size(kSizes)) - 1), meshes.reset();
            } else if (in.key == Key::step)
                s.step = std::min(s.step, steps) + 1 > steps ? 0 : std::min(s.step, steps) + 1;
            else if (in.key == Key::step_back) s.step = std::max(std::min(s.step, steps) - 1, 0);
            else if (in.key == Key::reset) s = State{}, meshes.reset();
            else return;
        } else if (in.kind == Input::Kind::click) {
            drag_from = in.mouse;
            return;
        } else if (in.kind == Input::Kind::drag) {
            s.yaw -= (in.mouse.x - drag_from.x) * 0.4f,
                s.pitch = std::clamp(s.pitch + (in.mouse.y - drag_from.y) * 0.4f, -85.0f, 85.0f);
            drag_from = in.mouse;
        } else return;
        frame.reset();
    };
    lab.draw = [&](Canvas& canvas, const Stage&) {  // the figure, scaled to fit above the HUD line
        if (!meshes && s.view != View::cube) meshes = lab05::make_meshes(o.scene, kSizes[s.size]);
        if (!frame) frame = s.view == View::cube ? figure(s, lab05::Meshes{}) : figure(s, *meshes);
        draw_fitted(canvas, *frame);
        return std::string("view: ") + kViewNames[int(s.view)] + "   case " +
               std::to_string(s.case_index) + "   step " + std::to_string(s.step) + "   grid " +
               std::to_string(kSizes[s.size]) + "^3";
    };
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
