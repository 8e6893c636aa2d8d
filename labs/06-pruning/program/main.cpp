// Lab 06 — leaving out what a scene does not need: the program. A slice of the scene refined as
// a quadtree of tiles, each running a program pruned with your rules (lab06.cpp) beside the
// engine's, checked bit for bit; and the engine's pruned tracer with its program-length heatmap.
#include "lab06.hpp"
#include "prospero.hpp"
#include "report.hpp"
#include "views.hpp"

#include "kit/cli.hpp"
#include "kit/figure.hpp"
#include "kit/scenes.hpp"
#include "kit/vm_file.hpp"
#include "kit/window.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

using namespace kit;

namespace {

const LabInfo kInfo{
    "lab06-pruning",
    "Lab 06 — leaving out what a scene does not need",
    "Slices the scene (default: the 289-primitive field, from above, just over the floor) and\n"
    "refines it as a quadtree of tiles: each tile runs the program pruned over its box with your\n"
    "rules (labs/06-pruning/lab06.cpp) beside the engine's, coloured by program length; every\n"
    "sample is compared bit for bit with the whole program, and a wrong prune shows red. Tab: the\n"
    "engine's pruned tracer, its program-length heatmap beside its step counts. With a .vm\n"
    "expression (--scene labs/06-pruning/prospero.vm, the Prospero challenge), the 2D renderer's\n"
    "quadtree over the text instead of the slice, one level per Space.",
    "field",
    "out/lab06",
    {"Space, Backspace  refine one level / go back", "Tab  slice tiles / 3D tracer",
     "+/-  move the slice plane up / down (0.05)", "R  reset"}};

constexpr int kSamples = 512;  // the slice is kSamples x kSamples
constexpr int kMaxDepth = 7;   // 128 x 128 tiles of 4 x 4 samples

// Everything the slice view needs for one scene and plane; rebuilt when either changes.
struct Slice {
    Program program;
    lab06::StudentRules student = lab06::student_rules();
    Image reference;
    lab06::Quadtree engine, yours;
    Slice(const Scene& scene, const SlicePlane& plane)
        : program(scene.root), reference(lab06::reference_slice(program, plane, kSamples)),
          engine(program, plane, kSamples, nullptr),
          yours(program, plane, kSamples, &student.rules) {}
    void reach(int depth) {  // builds the levels up to depth
        while (int(engine.levels.size()) <= depth) engine.refine();
        if (!student.unfinished.empty()) return;
        while (int(yours.levels.size()) <= depth) yours.refine();
    }
    std::string summary;  // the HUD's account of the last figure
    Canvas figure(int depth, const std::string& name) {
        reach(depth);
        return lab06::level_figure(program, engine, student.unfinished.empty() ? &yours : nullptr,
                                   student, depth, reference, name, &summary);
    }
};

struct State {
    Scene scene;
    bool trace = false;
    int depth = 0;
    SlicePlane plane;       // +/- moves it up and down
    bool prospero = false;  // a .vm expression: the Prospero view instead of the slice
};

State initial(const LabOptions& o) {
    State s{options_scene(o)};
    s.prospero = is_vm_path(o.scene);
    if (!s.prospero) s.plane = lab06::default_slice(s.scene);
    return s;
}

int headless_prospero(const LabOptions& o, const State& s) {
    lab06::ProsperoView view(load_vm(o.scene), s.scene.name);
    for (int d = 0; d <= view.kLevels; ++d) {
        progress(d + 1, view.kLevels + 2, "drawing lab06_prospero_level_" + std::to_string(d));
        view.figure(d).write_png(o.out + "/lab06_prospero_level_" + std::to_string(d) + ".png");
    }
    write_image(o.out + "/lab06_prospero_text.png", view.reference.inside_image());
    write_image(o.out + "/lab06_prospero_field.png", view.reference.field_image());
    progress(view.kLevels + 2, view.kLevels + 2,
             "drawing lab06_trace (the engine's pruned tracer)");
    lab06::trace_figure(s.scene).write_png(o.out + "/lab06_trace.png");
    std::cout << "lab06: figures written to " << o.out << "/\n";
    return 0;
}

int headless(const LabOptions& o, const State& s) {
    std::filesystem::create_directories(o.out);
    if (s.prospero) return headless_prospero(o, s);
    Slice slice(s.scene, s.plane);
    for (int d = 0; d <= kMaxDepth; ++d) {
        progress(d + 1, kMaxDepth + 2, "drawing lab06_level_" + std::to_string(d));
        slice.figure(d, s.scene.name)
            .write_png(o.out + "/lab06_level_" + std::to_string(d) + ".png");
    }
    progress(kMaxDepth + 2, kMaxDepth + 2, "drawing lab06_trace (the engine's pruned tracer)");
    lab06::trace_figure(s.scene).write_png(o.out + "/lab06_trace.png");
    std::cout << "lab06: figures written to " << o.out << "/\n";
    return 0;
}

int program(const LabOptions& o) {
    State s = initial(o);
    if (o.mode == LabOptions::Mode::headless) return headless(o, s);
    if (o.mode == LabOptions::Mode::report) return lab06::run_report(o);

    std::unique_ptr<Slice> slice;               // rebuilt when the plane moves
    std::unique_ptr<lab06::ProsperoView> view;  // a .vm scene's, built once
    const int deepest = s.prospero ? lab06::ProsperoView::kLevels : kMaxDepth;
    std::optional<Canvas> frame;  // redrawn only when the state changes
    std::string view_summary;
    Lab lab;
    lab.input = [&](const Input& in) {
        if (in.kind != Input::Kind::key) return;
        if (in.key == Key::step) s.depth = std::min(s.depth + 1, deepest);
        else if (in.key == Key::step_back) s.depth = std::max(s.depth - 1, 0);
        else if (in.key == Key::next_mode) s.trace = !s.trace;
        else if (in.key == Key::plus || in.key == Key::minus) {
            s.plane.origin.y += in.key == Key::plus ? 0.05f : -0.05f;
            slice.reset();
        } else if (in.key == Key::reset) s = initial(o), slice.reset();
        else return;
        frame.reset();
    };
    lab.draw = [&](Canvas& canvas, const Stage&) {  // the figure, scaled to fit above the HUD line
        if (s.prospero && !s.trace) {
            if (!view) view = std::make_unique<lab06::ProsperoView>(load_vm(o.scene), s.scene.name);
            if (!frame) frame = view->figure(s.depth, &view_summary);
            draw_fitted(canvas, *frame);
            return "Prospero: level " + std::to_string(s.depth) + "/" + std::to_string(deepest) +
                   "   " + view_summary;
        }
        if (!slice && !s.trace) slice = std::make_unique<Slice>(s.scene, s.plane);
        if (!frame)
            frame = s.trace ? lab06::trace_figure(s.scene) : slice->figure(s.depth, s.scene.name);
        draw_fitted(canvas, *frame);
        if (s.trace) return "3D: the engine's tracer with pruning   scene: " + s.scene.name;
        const int tiles = 1 << (2 * s.depth);
        return "level " + std::to_string(s.depth) + "/" + std::to_string(kMaxDepth) + "   tiles " +
               std::to_string(tiles) + "   engine " + slice->summary +
               "   y = " + std::to_string(s.plane.origin.y).substr(0, 4);
    };
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
