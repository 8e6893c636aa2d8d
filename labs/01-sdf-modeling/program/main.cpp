// Lab 01 — SDF modeling: the program. Your functions (lab01.cpp) render a scene beside the
// engine's, with a slice of the field and where it is an exact distance or only a bound.
#include "lab01.hpp"
#include "report.hpp"

#include "kit/cli.hpp"
#include "kit/trace_health.hpp"
#include "kit/measure.hpp"
#include "kit/figure.hpp"
#include "kit/scene.hpp"
#include "kit/scenes.hpp"
#include "kit/slice.hpp"
#include "kit/task.hpp"
#include "kit/trace.hpp"
#include "kit/window.hpp"

#include <filesystem>
#include <iostream>
#include <optional>

using namespace kit;

namespace {

const LabInfo kInfo{
    "lab01-sdf-modeling", "Lab 01 — SDF modeling",
    "Renders a scene with your functions from labs/01-sdf-modeling/lab01.cpp beside the\n"
    "engine's reference, with their difference; a slice of the field with iso-lines; and\n"
    "| |grad f| - 1 |, which is 0 where the field is an exact distance.",
    "csg", "out/lab01",
    {"Tab  render / slice / |grad f| - 1", "+/-  move the slice plane (z)",
     "Space, Backspace  next / previous built-in scene", "drag  orbit the camera"}};

// The student's functions, in the form the engine's tree evaluator calls.
SdfOps student_ops() {
    return {lab01::sdSphere,       lab01::sdBox,         lab01::sdTorus,
            lab01::sdCylinder,     lab01::opUnion,       lab01::opIntersection,
            lab01::opSubtraction,  lab01::opSmoothUnion, lab01::opRigid,
            lab01::opScale,        lab01::opRepeat};
}

// The first unfinished task in task order, if the scene reaches any unfinished function.
std::string first_unfinished(const Node& root) {
    if (unfinished_task([&] { eval_tree(root, vec3(0.3f), student_ops()); }).empty()) return {};
    using namespace lab01;
    const std::function<void()> tasks[] = {
        [] { sdSphere(vec3(1), 1), sdBox(vec3(1), vec3(1)), sdTorus(vec3(1), vec2(1)), sdCylinder(vec3(1), 1, 1); },
        [] { opUnion(0, 1), opIntersection(0, 1), opSubtraction(0, 1); },
        [] { opRigid(vec3(1), mat3(1), vec3(0)), opRepeat(vec3(1), vec3(1)), opScale(vec3(1), 1, [](vec3) { return 0.0f; }); },
        [] { opSmoothUnion(0, 1, 1); }};
    for (const auto& probe : tasks)
        if (std::string task = unfinished_task(probe); !task.empty()) return task;
    return {};
}

enum class View { render, slice, gradient };
const char* kViewNames[] = {"render", "slice", "|grad f| - 1"};

struct State {
    Scene scene;
    View view = View::render;
    float slice_z = 0.0f;
};

// One figure of the state: what the window shows and what --headless writes.
Canvas figure(const State& s) {
    const Node& root = s.scene.root;
    auto student = [&](vec3 p) { return eval_tree(root, p, student_ops()); };
    Program reference(root);
    std::string unfinished = first_unfinished(root);
    const Camera& cam = s.scene.camera;
    ivec2 size(cam.width, cam.height);
    SlicePlane plane;
    plane.origin = vec3(0, 0, s.slice_z);
    float aspect = float(size.x) / float(size.y);
    plane.lo = vec2(-2.25f * aspect, -2.25f), plane.hi = vec2(2.25f * aspect, 2.25f);
    if (s.view == View::render) {
        TraceSettings ts;
        ts.light = s.scene.light, ts.epsilon = scene_epsilon(cam);  // relative to the scene's size
        TraceImages traced = render(reference, cam, ts);
        const TraceHealth health = trace_health(traced, ts, cam);
        Image ref = traced.shaded;
        Panel mine{"your lab01.cpp", {}, unfinished}, diff{"difference x4", {}, unfinished};
        if (unfinished.empty()) {
            mine.image = render(student, cam, ts).shaded;
            ColorScale scale;
            diff.image = difference_heatmap(mine.image, ref, 4.0f, &scale);
            diff.scale = scale, diff.scale_title = "x4";
        }
        return draw_panels({mine, {"reference (engine)", ref}, diff}, size,
                           "scene '" + s.scene.name + "': sphere traced, eps " + fmt(ts.epsilon, "%.2g") + ", 255 steps" +
                               (health.ok() ? "" : "; " + health.hint()));
    }
    if (s.view == View::slice) {
        float px = plane.pixel_size(size.x);
        Panel mine{"your field, z = " + std::to_string(s.slice_z).substr(0, 5), {}, unfinished};
        if (unfinished.empty()) mine.image = colour_slice(sample_slice(student, plane, size.x, size.y), 0.25f, px);
        Panel ref{"reference", colour_slice(sample_slice(reference, plane, size.x, size.y), 0.25f, px)};
        return draw_panels({mine, ref}, size, "iso-lines every 0.25; white: the surface f = 0");
    }
    ColorScale scale{1e-3f, 1.0f, Colormap::magma, true};
    Panel mine{"your | |grad f| - 1 |", {}, unfinished, scale, "error"};
    if (unfinished.empty())
        mine.image = apply_colormap(gradient_error_slice(student, plane, size.x, size.y, 1e-3f), scale);
    Panel ref{"reference", apply_colormap(gradient_error_slice(reference, plane, size.x, size.y, 1e-3f), scale),
              "", scale, "error"};
    return draw_panels({mine, ref}, size, "dark: an exact distance; bright: only a bound (or worse)");
}

int headless(const LabOptions& o, State s) {
    std::filesystem::create_directories(o.out);
    const char* names[] = {"lab01_render", "lab01_slice", "lab01_gradient"};
    for (int v = 0; v < 3; ++v) {
        progress(v + 1, 3, std::string("drawing ") + names[v]);
        s.view = View(v);
        figure(s).write_png(o.out + "/" + names[v] + ".png");
    }
    std::cout << "lab01: figures written to " << o.out << "/\n";
    TraceSettings ts;  // the render view's frame, counted (the figure's caption shows the hint)
    ts.epsilon = scene_epsilon(s.scene.camera), ts.shade = false;
    const TraceHealth health = trace_health(render(Program(s.scene.root), s.scene.camera, ts), ts, s.scene.camera);
    std::cout << "lab01: engine frame: " << health.summary() << "\n" << (health.ok() ? "" : "lab01: " + health.hint() + "\n");
    return 0;
}

int program(const LabOptions& o) {
    State s{options_scene(o)};
    if (o.mode == LabOptions::Mode::headless) return headless(o, s);
    if (o.mode == LabOptions::Mode::report) return lab01::run_report(o);

    std::vector<std::string> scenes = window_scene_names();
    int scene_index = 0;
    std::optional<Canvas> frame;  // redrawn only when the state changes
    vec2 drag_from(0.0f);
    auto change = [&] { frame.reset(); };
    Lab lab;
    lab.input = [&](const Input& in) {
        if (in.kind == Input::Kind::key) {
            if (in.key == Key::next_mode) s.view = View((int(s.view) + 1) % 3);
            else if (in.key == Key::plus) s.slice_z += 0.1f;
            else if (in.key == Key::minus) s.slice_z -= 0.1f;
            else if (in.key == Key::step || in.key == Key::step_back) {
                int n = int(scenes.size());
                scene_index = (scene_index + (in.key == Key::step ? 1 : n - 1)) % n;
                s.scene = builtin_scene(scenes[scene_index]);
            } else if (in.key == Key::reset) s = State{options_scene(o)};
            else return;
            change();
        } else if (in.kind == Input::Kind::click) {
            drag_from = in.mouse;
        } else if (in.kind == Input::Kind::drag && s.view == View::render) {
            Camera& c = s.scene.camera;  // orbit around the target
            float yaw = (in.mouse.x - drag_from.x) * -0.01f;
            drag_from = in.mouse;
            vec3 offset = c.eye - c.target;
            c.eye = c.target + vec3(std::cos(yaw) * offset.x + std::sin(yaw) * offset.z, offset.y,
                                    -std::sin(yaw) * offset.x + std::cos(yaw) * offset.z);
            change();
        }
    };
    lab.draw = [&](Canvas& canvas) {  // the figure, scaled to fit above the HUD line
        if (!frame) frame = figure(s);
        draw_fitted(canvas, *frame);
        return std::string("view: ") + kViewNames[int(s.view)] + "   scene: " + s.scene.name +
               "   slice z = " + std::to_string(s.slice_z).substr(0, 5);
    };
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
