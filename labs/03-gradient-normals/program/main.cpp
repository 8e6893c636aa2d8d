// Lab 03 — gradient normals: the program. The engine traces the scene; your normals
// (lab03.cpp) are drawn as normal maps, shaded, and as their angular error against the exact
// normal, and one normal is built step by step, evaluation by evaluation.
#include "views.hpp"
#include "report.hpp"

#include "kit/background.hpp"
#include "kit/cli.hpp"
#include "kit/figure.hpp"
#include "kit/scenes.hpp"
#include "kit/window.hpp"

#include <cairo.h>

#include <array>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

using namespace kit;
using kit::FdMethod;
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
    {"Tab  normal map / shaded / error / steps", "+ / -  h x10 / h /10",
     "1 2 3  steps: central / forward / tetrahedron", "Left / Right  steps: the surface point",
     "Up / Down  next / previous scene", "Space / Backspace  images: the scene",
     "D  the angle between yours and the engine's", "a step (steps view)  one evaluation of f"}};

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

    const std::vector<std::string> scenes = window_scene_names();
    int scene_index = 0;
    // Your normals and the engine's per pixel, with the panels of the view they were asked
    // for; another image view's panels are coloured from them by a job of their own. Each
    // holds all three compare modes, so Y and D need no work.
    struct Coloured {
        std::shared_ptr<const lab03::NormalData> data;
        View view = View::normals;
        std::array<lab03::ImagePanels, 3> panels;
    };
    auto colour = [](std::shared_ptr<const lab03::NormalData> d, const kit::Scene& scene, View v,
                     int stride) {
        Coloured c{d, v, {}};
        for (Compare k : {Compare::yours, Compare::reference, Compare::difference})
            c.panels[size_t(k)] = lab03::make_panels(*d, scene, v, k, stride);
        return c;
    };
    Background<Coloured> normals, panels;
    struct {  // the panels drawn, copied into each frame
        const lab03::ImagePanels* of = nullptr;
        std::shared_ptr<const Coloured> keep;  // keeps `of` alive
        vec2 size{0.0f};
        bool high_contrast = false;
        std::optional<Canvas> canvas;
    } cache;
    Background<lab03::StepData> recorded;  // the step view's two runs and the field around p
    Stage last;  // the stage of the last frame, for the inspector and the work keys wants
    bool have_stage = false;
    View drawn = View::normals;  // the view of the last frame

    auto h_name = [&] { return "h = 1e" + std::to_string(s.h_exponent); };
    // The work the view shows, asked for on every frame (nothing happens while the key is the
    // same); the work lambdas capture copies.
    auto want = [&](const Stage& st) {
        const float h = s.h();
        const kit::Scene scene = s.scene;
        if (s.view == View::steps) {
            const Box b = lab03::step_slice_box(st);
            const ivec2 px = glm::max(ivec2(b.size / 2.0f), ivec2(8));  // half size, shown enlarged
            const int point = s.point_index;
            const FdMethod m = s.method;
            recorded.want(
                scene.name + " " + std::to_string(point) + " " + fd_method_name(m) + " " +
                    std::to_string(s.h_exponent) + " " + std::to_string(px.x) + "x" +
                    std::to_string(px.y),
                {"recording your normal", lab03::task_of(m)}, 1, [=](int) {
                    // Central and forward differences side by side on one timeline.
                    lab03::StepData d = lab03::compute_steps(scene, point, m, h, px);
                    if (m != FdMethod::tetrahedron)
                        d.beside = std::make_shared<const lab03::StepData>(lab03::compute_steps(
                            scene, point,
                            m == FdMethod::central ? FdMethod::forward : FdMethod::central, h,
                            ivec2(8)));
                    return d;
                });
            return;
        }
        const ivec2 px = lab03::image_layout(st).pixels;
        const int passes = progressive_passes(px.x, px.y);
        const View v = s.view;
        normals.want(
            scene.name + " " + std::to_string(s.h_exponent) + " " + std::to_string(px.x) + "x" +
                std::to_string(px.y),
            {"estimating every normal", "lab03.t1 lab03.t2 lab03.x1"}, passes, [=](int pass) {
                const int d = progressive_divisor(pass, passes);
                return colour(std::make_shared<const lab03::NormalData>(lab03::compute_normals(
                                  scene, h, std::max(1, px.x / d), std::max(1, px.y / d))),
                              scene, v, 1);
            });
        auto r = normals.latest();
        if (r && r->view != v)  // a quick picture from every 4th pixel, then all of them
            panels.want(std::to_string(r->data->serial) + " " + lab03::view_name(v),
                        {"colouring the panels", ""}, 2,
                        [=, d = r->data](int pass) { return colour(d, scene, v, pass ? 1 : 4); });
    };

    Lab lab;
    lab.input = [&](const Input& in) {
        if (in.kind != Input::Kind::key) return;
        const bool steps = s.view == View::steps;
        auto scene_by = [&](int by) {
            const int n = int(scenes.size());
            scene_index = (scene_index + by + n) % n;
            s.scene = builtin_scene(scenes[size_t(scene_index)]);
            s.step = 0;
            notify("scene " + s.scene.name);
        };
        if (in.key == Key::next_mode) {
            s.view = View((int(s.view) + 1) % lab03::kViewCount);
            notify(std::string("view: ") + lab03::view_name(s.view));
        } else if (in.key == Key::plus || in.key == Key::minus) {
            const int before = s.h_exponent;
            s.h_exponent = std::clamp(s.h_exponent + (in.key == Key::plus ? 1 : -1), -9, 0);
            notify(s.h_exponent == before
                       ? h_name() + (before == 0 ? " at its largest" : " at its smallest")
                       : h_name());
        } else if (in.key == Key::digit && in.digit >= 1 && in.digit <= 3) {
            s.method = lab03::kMethods[in.digit - 1], s.step = 0;
            notify(std::string("method: ") + fd_method_name(s.method) +
                   (steps ? "" : " (the step view's; Tab to it)"));
        } else if (in.key == Key::left || in.key == Key::right) {
            const int n = int(lab03::step_points(s.scene).size());
            s.point_index = (s.point_index + (in.key == Key::right ? 1 : n - 1)) % n;
            s.step = 0;
            notify("point " + std::to_string(s.point_index + 1) + " of " + std::to_string(n) +
                   (steps ? "" : " (the step view's; Tab to it)"));
        } else if (in.key == Key::up || in.key == Key::down) {
            scene_by(in.key == Key::up ? 1 : -1);
        } else if (!steps && (in.key == Key::step || in.key == Key::step_back)) {
            scene_by(in.key == Key::step ? 1 : -1);
        } else if (in.key == Key::reset) {
            s = FigureState{options_scene(o)}, scene_index = 0;
            notify("reset: " + s.scene.name + ", " + h_name());
        } else {
            return;
        }
        // Start the work now, so the next frame can show it; not when the view changed between
        // the step view and the image views, whose stages differ (the next draw asks then).
        if (have_stage && (s.view == View::steps) == (drawn == View::steps)) want(last);
    };
    lab.steps = [&]() -> Steps {
        if (s.view != View::steps) return {};
        auto d = recorded.latest();
        if (!d || !recorded.fresh()) {
            Steps pending{.pending = "recording the evaluations…"};
            lab03::method_steps_code(s.method, pending);  // the code stays beside the picture
            return pending;
        }
        Steps steps = lab03::step_state(*d, s.step, last.compare);
        if (!d->beside) return steps;
        Steps other = lab03::step_state(*d->beside, s.step, last.compare);
        for (Steps* m : {&steps, &other})
            m->step_label = "step " + std::to_string(m->at) + " / " + std::to_string(m->count);
        const int count = std::max(steps.count, other.count);
        steps.beside = {other};
        steps.count = count, steps.at = std::clamp(s.step, 0, count);
        return steps;
    };
    lab.seek = [&](int n) { s.step = n; };
    lab.draw = [&](Canvas& canvas, const Stage& st) {
        last = st, have_stage = true, drawn = s.view;
        want(st);
        std::string hud = std::string("view: ") + lab03::view_name(s.view) +
                          "   scene: " + s.scene.name + "   " + h_name();
        auto small = [&](const std::string& what) {
            canvas.text(st.at + st.size -
                            vec2(float(12 * st.theme.scale), float(st.theme.small() * 0.5)),
                        what, st.theme.small(), st.theme.muted(), Canvas::Align::right);
        };
        if (s.view == View::steps) {
            hud += std::string("   method: ") + fd_method_name(s.method);
            auto d = recorded.latest();
            if (!d) {
                draw_waiting(canvas, st.at, st.size, "recording the evaluations…", st.theme);
                return hud;
            }
            const int count =
                int(std::max(d->shown(st.compare).evals.size(),
                             d->beside ? d->beside->shown(st.compare).evals.size() : size_t(0)));
            s.step = std::clamp(s.step, 0, count);
            lab03::draw_steps(canvas, st, *d, s.step);
            if (!recorded.finished()) small("updating…");
            return hud;
        }
        // The panels of this view: with the newest normals, or coloured from them.
        auto r = normals.latest();
        std::shared_ptr<const Coloured> show;
        if (r && r->view == s.view) show = r;
        else if (auto p = panels.latest(); p && p->view == s.view) show = p;
        if (!show) {
            draw_waiting(canvas, st.at, st.size, "estimating every normal…", st.theme);
            return hud;
        }
        // The panels are drawn once into a canvas of the stage's size, then copied each frame.
        const lab03::ImagePanels& shown = show->panels[size_t(st.compare)];
        if (cache.of != &shown || cache.size != st.size ||
            cache.high_contrast != st.theme.high_contrast) {
            cache.canvas.emplace(int(st.size.x), int(st.size.y));
            cache.canvas->clear(st.theme.background());
            Stage local = st;
            local.at = vec2(0.0f);
            lab03::draw_images(*cache.canvas, local, shown);
            cache.of = &shown, cache.size = st.size, cache.high_contrast = st.theme.high_contrast;
            cache.keep = show;
        }
        cairo_set_source_surface(canvas.cr(), cache.canvas->surface(), st.at.x, st.at.y);
        cairo_paint(canvas.cr());
        if (!normals.finished() || show->data != r->data || (show != r && !panels.finished()))
            small("refining…");
        return hud;
    };
    lab.inspect = [&](vec2 q) -> std::optional<Inspection> {
        if (s.view == View::steps) {
            auto d = recorded.latest();
            return d ? lab03::inspect_steps(last, *d, s.step, q) : std::nullopt;
        }
        auto r = normals.latest();
        return r ? lab03::inspect_images(last, *r->data, s.view, q) : std::nullopt;
    };
    for (int v = 0; v < lab03::kViewCount; ++v) lab.views.push_back(lab03::view_name(View(v)));
    lab.set_view = [&](int v) { s.view = View(v), s.step = 0; };
    for (FdMethod m : lab03::kMethods) lab.methods.push_back(fd_method_name(m));
    lab.set_method = [&](int m) { s.method = lab03::kMethods[m], s.step = 0; };
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
