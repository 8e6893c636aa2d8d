// Lab 01 — SDF modeling: the program. Your functions (lab01.cpp) render a scene beside the
// engine's, with a slice of the field and where it is an exact distance or only a bound.
#include "lab01.hpp"
#include "report.hpp"
#include "views.hpp"

#include "kit/cli.hpp"
#include "kit/trace_health.hpp"
#include "kit/measure.hpp"
#include "kit/figure.hpp"
#include "kit/scene.hpp"
#include "kit/scenes.hpp"
#include "kit/trace.hpp"
#include "kit/window.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>

using namespace kit;
using namespace lab01;

namespace {

const LabInfo kInfo{
    "lab01-sdf-modeling",
    "Lab 01 — SDF modeling",
    "Renders a scene with your functions from labs/01-sdf-modeling/lab01.cpp beside the\n"
    "engine's reference, with their difference; a slice of the field with iso-lines; and\n"
    "| |grad f| - 1 |, which is 0 where the field is an exact distance. A function you have\n"
    "not done yet is filled in from the engine, and the figure says so. The lab's scenes, one\n"
    "per task: t1-primitives, t2-csg, t3-transforms, t4-smooth (--scene, or Space).",
    "csg",
    "out/lab01",
    {"Tab  render / slice / |grad f| - 1", "+/-  move the slice plane (z)",
     "Space, Backspace  next / previous built-in scene", "drag  orbit the camera"}};

const char* kViewNames[] = {"render", "slice", "|grad f| - 1"};

struct State {
    Scene scene;
    View view = View::render;
    float slice_z = 0.0f;
};

Canvas figure(const State& s) { return lab01::figure(s.scene, s.view, s.slice_z); }

// --size applies to every scene; --scene is a task scene of this lab, a kit scene or a file.
Scene sized(Scene s, const LabOptions& o) {
    if (o.width > 0) s.camera.width = o.width, s.camera.height = o.height;
    return s;
}
Scene initial_scene(const LabOptions& o) { return sized(lab_scene(o.scene), o); }

int headless(const LabOptions& o, State s) {
    std::filesystem::create_directories(o.out);
    const char* names[] = {"lab01_render", "lab01_slice", "lab01_gradient"};
    std::vector<std::string> tasks = task_scene_names();
    const int n = 3 + int(tasks.size());
    for (int v = 0; v < 3; ++v) {
        progress(v + 1, n, std::string("drawing ") + names[v]);
        s.view = View(v);
        figure(s).write_png(o.out + "/" + names[v] + ".png");
    }
    for (size_t i = 0; i < tasks.size(); ++i) {  // one render per task: lab01_t1_primitives.png ...
        std::string file = "lab01_" + tasks[i];
        std::replace(file.begin(), file.end(), '-', '_');
        progress(4 + int(i), n, "drawing " + file);
        task_figure(sized(lab_scene(tasks[i]), o)).write_png(o.out + "/" + file + ".png");
    }
    std::cout << "lab01: figures written to " << o.out << "/\n";
    TraceSettings ts;  // the render view's frame, counted (the figure's caption shows the hint)
    ts.epsilon = scene_epsilon(s.scene.camera), ts.shade = false;
    const TraceHealth health =
        trace_health(render(Program(s.scene.root), s.scene.camera, ts), ts, s.scene.camera);
    std::cout << "lab01: engine frame: " << health.summary() << "\n"
              << (health.ok() ? "" : "lab01: " + health.hint() + "\n");
    return 0;
}

int program(const LabOptions& o) {
    State s{initial_scene(o)};
    if (o.mode == LabOptions::Mode::headless) return headless(o, s);
    if (o.mode == LabOptions::Mode::report) return lab01::run_report(o);

    std::vector<std::string> scenes = task_scene_names();  // the lab's, then the kit's
    for (const std::string& name : window_scene_names()) scenes.push_back(name);
    auto found = std::find(scenes.begin(), scenes.end(), s.scene.name);
    int scene_index = found == scenes.end() ? -1 : int(found - scenes.begin());  // -1: from --scene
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
                scene_index = (scene_index + (in.key == Key::step ? 1 : n - 1) + n) % n;
                s.scene = lab_scene(scenes[scene_index]);
            } else if (in.key == Key::reset) s = State{initial_scene(o)};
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
    lab.draw = [&](Canvas& canvas, const Stage&) {  // the figure, scaled to fit above the HUD line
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
