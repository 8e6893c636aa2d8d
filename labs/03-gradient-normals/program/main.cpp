// Lab 03 — gradient normals: the program. The engine traces the scene; your normals
// (lab03.cpp) are drawn as normal maps, shaded, and as their angular error against the exact
// normal, and one normal is built step by step, evaluation by evaluation.
#include "views.hpp"
#include "report.hpp"

#include "kit/cli.hpp"
#include "kit/figure.hpp"
#include "kit/scenes.hpp"
#include "kit/window.hpp"

#include <filesystem>
#include <iostream>
#include <optional>

using namespace kit;
using lab03::FigureState;
using lab03::View;

namespace {

const LabInfo kInfo{
    "lab03-gradient-normals",
    "Lab 03 — gradient normals",
    "Normals by finite differences from your labs/03-gradient-normals/lab03.cpp (central,\n"
    "forward, tetrahedron) on a scene the engine traces: normal maps, shaded renders and the\n"
    "angular error against the exact normal (automatic differentiation), and a 2D step-by-step\n"
    "view of one normal: the samples p +- h e_i, their values, the gradient beside the exact one.",
    "classic",
    "out/lab03",
    {"Tab  normal map / shaded / angular error / step by step", "+/-  h x10 / h /10 (decades)",
     "Space, Backspace  step view: next / previous evaluation; else next / previous scene",
     "1 2 3  step view: central, forward, tetrahedron",
     "Left/Right  step view: another surface point"}};

int headless(const LabOptions& o, FigureState s) {
    std::filesystem::create_directories(o.out);
    struct Fig {
        const char* name;
        View view;
        int h_exponent, point;
        FdMethod method = FdMethod::central;
    };
    const Fig figs[] = {{"lab03_normals", View::normals, -3, 0},
                        {"lab03_shaded", View::shaded, -3, 0},
                        {"lab03_error", View::error, -3, 0},
                        {"lab03_error_h1e-1", View::error, -1, 0},
                        {"lab03_steps", View::steps, -1, 0},
                        {"lab03_steps_edge", View::steps, -1, 2},
                        {"lab03_steps_tiny", View::steps, -7, 0},
                        {"lab03_steps_forward", View::steps, -1, 0, FdMethod::forward},
                        {"lab03_steps_tetrahedron", View::steps, -1, 0, FdMethod::tetrahedron}};
    int n = int(std::size(figs)) + 1;
    for (int i = 0; i < n - 1; ++i) {
        progress(i + 1, n, std::string("drawing ") + figs[i].name);
        s.view = figs[i].view, s.h_exponent = figs[i].h_exponent, s.point_index = figs[i].point;
        s.method = figs[i].method;
        s.step = 100;  // every evaluation and the result
        lab03::draw_figure(s).write_png(o.out + "/" + figs[i].name + ".png");
    }
    progress(n, n, "writing EXR files of the normals and the error");
    s.h_exponent = -3;
    lab03::write_exr_files(s, o.out);
    std::cout << "lab03: figures written to " << o.out << "/\n";
    return 0;
}

int program(const LabOptions& o) {
    FigureState s{options_scene(o)};
    if (o.mode == LabOptions::Mode::headless) return headless(o, s);
    if (o.mode == LabOptions::Mode::report) return lab03::run_report(o);

    std::vector<std::string> scenes = window_scene_names();
    int scene_index = 0;
    std::optional<Canvas> frame;  // redrawn only when the state changes
    Lab lab;
    lab.input = [&](const Input& in) {
        if (in.kind != Input::Kind::key) return;
        bool steps = s.view == View::steps;
        if (in.key == Key::next_mode) s.view = View((int(s.view) + 1) % lab03::kViewCount);
        else if (in.key == Key::plus) s.h_exponent = std::min(s.h_exponent + 1, 0);
        else if (in.key == Key::minus) s.h_exponent = std::max(s.h_exponent - 1, -9);
        else if (steps && in.key == Key::step) s.step = std::min(s.step + 1, 9);
        else if (steps && in.key == Key::step_back) s.step = std::max(s.step - 1, 0);
        else if (steps && in.key == Key::digit && in.digit >= 1 && in.digit <= 3)
            s.method = lab03::kMethods[in.digit - 1], s.step = 0;
        else if (steps && (in.key == Key::left || in.key == Key::right))
            s.point_index = std::max(0, s.point_index + (in.key == Key::right ? 1 : -1)),
            s.step = 0;
        else if (!steps && (in.key == Key::step || in.key == Key::step_back)) {
            int n = int(scenes.size());
            scene_index = (scene_index + (in.key == Key::step ? 1 : n - 1)) % n;
            s.scene = builtin_scene(scenes[scene_index]);
        } else if (in.key == Key::reset) s = FigureState{options_scene(o)};
        else return;
        frame.reset();
    };
    lab.draw = [&](Canvas& canvas, const Stage&) {  // the figure, scaled to fit above the HUD line
        if (!frame) frame = lab03::draw_figure(s);
        draw_fitted(canvas, *frame);
        std::string hud = std::string("view: ") + lab03::view_name(s.view) +
                          "   scene: " + s.scene.name + "   h = 1e" + std::to_string(s.h_exponent);
        if (s.view == View::steps)
            hud += std::string("   method: ") + fd_method_name(s.method) + "   step " +
                   std::to_string(s.step);
        return hud;
    };
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
