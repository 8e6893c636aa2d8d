// Lab 01 — SDF modeling: the program. Your functions (lab01.cpp) render a scene beside the
// engine's, with a slice of the field and where it is an exact distance or only a bound.
#include "lab01.hpp"
#include "report.hpp"
#include "views.hpp"

#include "kit/cli.hpp"
#include "kit/scene_bounds.hpp"
#include "kit/trace_health.hpp"
#include "kit/measure.hpp"
#include "kit/figure.hpp"
#include "kit/scene.hpp"
#include "kit/scenes.hpp"
#include "kit/trace.hpp"
#include "kit/window.hpp"
#include "kit/background.hpp"
#include "kit/colormap.hpp"
#include "kit/slice.hpp"
#include "kit/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
    "per task: t1-primitives, t2-csg, t3-transforms, t4-smooth (--scene, or the timeline).",
    "csg",
    "out/lab01",
    {"Tab, 1 2 3  render / slice / |grad f| - 1", "+/-  move the slice plane (z)",
     "drag, arrows  orbit (render) / pan (slices)", "wheel  zoom the slices",
     "mouse  t and steps (render); f and |grad f| (slices)"}};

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
    const std::string bounds = scene_bounds(s.scene.root).hint();
    if (!bounds.empty()) std::cout << "lab01: " << bounds << "\n";
    return 0;
}

// ---- The window: renders and slices run in kit::Background jobs; draw shows the latest ------

/// The render view's result: your functions' picture and the engine's, traced on a camera sized
/// to the stage, and their difference.
struct Shot {
    TraceImages yours, engine;
    Image diff;
    long pixels_differ = 0;  ///< pixels whose colours are not the same, for the title
    ColorScale diff_scale{0, 1, Colormap::magma, false};
    std::string owner, hint;
    float epsilon = 0;
};

Shot render_shot(const Scene& scene, Camera cam) {
    const Mix& mix = student_mix();
    Shot s;
    s.owner = panel_owner(scene.root, mix);
    TraceSettings ts;
    ts.light = scene.light, ts.epsilon = scene_epsilon(cam);
    s.epsilon = ts.epsilon;
    Program reference(scene.root);
    s.engine = render(reference, cam, ts);
    const TraceHealth health = trace_health(s.engine, ts, cam);
    if (!health.ok()) s.hint = health.hint();
    std::string bounds = scene_bounds(scene.root).hint();  // "guarded: repeat ...: why"
    bounds = bounds.substr(0, bounds.find(':', bounds.find(':') + 1));  // why: the scene panel
    if (!bounds.empty()) s.hint = bounds + (s.hint.empty() ? "" : "; " + s.hint);
    const Node& root = scene.root;
    // The "has not returned" banner measures your functions against the engine's through the
    // same path (eval_tree), on every 4th pixel each way, first.
    Camera sample = cam;
    sample.width = std::max(1, cam.width / 4), sample.height = std::max(1, cam.height / 4);
    engine_part(
        [&] { render([&](vec3 p) { return eval_tree(root, p, engine_ops()); }, sample, ts); },
        double(cam.width) * cam.height / (double(sample.width) * sample.height));
    s.yours = student_part([&] {
        return render(
            [&](vec3 p) {
                cancel_point();  // your functions are slow: a tile may take long; Esc must not wait
                return eval_tree(root, p, mix.ops);
            },
            cam, ts);
    });
    s.diff = difference_heatmap(s.yours.shaded, s.engine.shaded, 4.0f, &s.diff_scale);
    for (size_t i = 0; i < s.yours.shaded.pixels.size(); i += 3)
        s.pixels_differ += s.yours.shaded.pixels[i] != s.engine.shaded.pixels[i] ||
                           s.yours.shaded.pixels[i + 1] != s.engine.shaded.pixels[i + 1] ||
                           s.yours.shaded.pixels[i + 2] != s.engine.shaded.pixels[i + 2];
    return s;
}

/// The slice views' result: f and |grad f| of your field and of the engine's on the plane.
struct FieldSlice {
    SlicePlane plane;
    Image f[2], grad[2];  ///< [0] yours, [1] the engine's
    Image field_rgb[2], error_rgb[2], diff_f, diff_grad;
    std::string owner;
};
const ColorScale kErrorScale{1e-3f, 1.0f, Colormap::magma, true};
const ColorScale kDiffScale{1e-4f, 1.0f, Colormap::magma, true};

template <class F>
void sample_with_gradient(const F& f, const SlicePlane& plane, Image& v, Image& g) {
    const float h = 1e-3f;
    parallel_tiles(v.width, v.height, 16, 0, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                vec3 p = plane.pixel_point(x, y, v.width, v.height);
                v.at(x, y) = f(p);
                vec3 d(f(p + vec3(h, 0, 0)) - f(p - vec3(h, 0, 0)),
                       f(p + vec3(0, h, 0)) - f(p - vec3(0, h, 0)),
                       f(p + vec3(0, 0, h)) - f(p - vec3(0, 0, h)));
                g.at(x, y) = length(d) / (2 * h);
            }
    });
}

FieldSlice slice_field(const Scene& scene, SlicePlane plane, ivec2 size) {
    const Mix& mix = student_mix();
    FieldSlice s;
    s.plane = plane, s.owner = panel_owner(scene.root, mix);
    const Node& root = scene.root;
    Program reference(root);
    for (int k = 0; k < 2; ++k) s.f[k] = Image(size.x, size.y, 1), s.grad[k] = s.f[k];
    sample_with_gradient(reference, plane, s.f[1], s.grad[1]);
    {  // the banner's measure, as in render_shot: the engine's functions on every 4th pixel
        Image f(std::max(1, size.x / 4), std::max(1, size.y / 4), 1), g = f;
        engine_part(
            [&] {
                sample_with_gradient([&](vec3 p) { return eval_tree(root, p, engine_ops()); },
                                     plane, f, g);
            },
            double(size.x) * size.y / (double(f.width) * f.height));
    }
    student_part([&] {
        sample_with_gradient(
            [&](vec3 p) {
                cancel_point();
                return eval_tree(root, p, mix.ops);
            },
            plane, s.f[0], s.grad[0]);
    });
    const float px = plane.pixel_size(size.x);
    Image df(size.x, size.y, 1), dg = df;
    for (int k = 0; k < 2; ++k) {
        s.field_rgb[k] = colour_slice(s.f[k], 0.25f, px);
        Image e = s.grad[k];
        for (float& x : e.pixels) x = std::abs(x - 1.0f);
        s.error_rgb[k] = apply_colormap(e, kErrorScale);
    }
    for (size_t i = 0; i < df.pixels.size(); ++i) {
        df.pixels[i] = std::max(std::abs(s.f[0].pixels[i] - s.f[1].pixels[i]), 1e-6f);
        dg.pixels[i] = std::max(std::abs(s.grad[0].pixels[i] - s.grad[1].pixels[i]), 1e-6f);
    }
    s.diff_f = apply_colormap(df, kDiffScale), s.diff_grad = apply_colormap(dg, kDiffScale);
    return s;
}

#if __has_include("lecture_formulas.inc")
#include "lecture_formulas.inc"  // the instructor's kit: the formulas (the answers)
std::vector<std::string> formula(const std::string& name) { return lecture_formula(name); }
#else
/// The student kit: what each function computes (its contract), not how.
std::vector<std::string> formula(const std::string& name) {
    if (name == "sdSphere") return {"sdSphere(p, r): sphere, radius r"};
    if (name == "sdBox") return {"sdBox(p, b): box, half-sizes b"};
    if (name == "sdTorus") return {"sdTorus(p, (R, r)): ring in xz"};
    if (name == "sdCylinder") return {"sdCylinder(p, r, h): capped, y axis"};
    if (name == "opUnion") return {"opUnion(a, b): inside either"};
    if (name == "opIntersection") return {"opIntersection(a, b): inside both"};
    if (name == "opSubtraction") return {"opSubtraction(a, b): a without b"};
    if (name == "opSmoothUnion") return {"opSmoothUnion(a, b, k): blended", "  within k"};
    if (name == "opRigid") return {"opRigid(p, R, t): p in the shape's", "  own frame"};
    if (name == "opScale") return {"opScale(p, s, f): f scaled by s,", "  still a distance"};
    if (name == "opRepeat") return {"opRepeat(p, c): one cell of a", "  grid of copies"};
    return {name};
}
#endif

const char* scene_story(const std::string& name) {
    if (name == "t1-primitives")
        return "lab01.t1: the four primitives alone, in a row: a sphere, a box, a torus and a "
               "capped cylinder.";
    if (name == "t2-csg")
        return "lab01.t2: one shape per operator: a box united with a cylinder, a box "
               "intersected with a sphere, a box with a sphere cut away.";
    if (name == "t3-transforms")
        return "lab01.t3: a rotated box, a torus scaled by 1.6 and spheres repeated every 0.45 "
               "(cut by a box).";
    if (name == "t4-smooth")
        return "lab01.t4: two spheres, and a box and a sphere, each pair smoothly united.";
    return "The opening scene, from the engine's catalogue; Space goes on to the tasks' scenes.";
}

/// A step of the timeline: a scene of the timeline and the function of its task the code panel
/// lights (an index into function_names(); -1 for the opening scene, which lists them all).
struct Stop {
    int scene = 0, function = -1;
};

struct WindowState {
    std::vector<std::string> scenes;  ///< the opening scene, then t1 ... t4
    std::vector<Stop> stops;          ///< the timeline: the opening, then each task's functions
    int at = 0;                       ///< the step: an index into stops
    Scene scene;
    View view = View::render;
    float slice_z = 0.0f;
    vec2 centre{0.0f};     ///< the slice window's centre (x, y) ...
    float half_h = 2.25f;  ///< ... and half its height (zoom)
};

/// Where the picture goes: the title above, the colour key right of it, a caption below.
struct PictureLayout {
    Box box;
    vec2 title{0.0f}, key{0.0f}, caption{0.0f};
};
PictureLayout picture_layout(const Stage& st) {
    const Theme& t = st.theme;
    const float pad = float(t.small() * 0.7), title = float(t.body() * 1.6),
                caption = float(t.small() * 1.8), key = float(t.small() * 5.5);
    PictureLayout L;
    L.box = {st.at + vec2(pad, title), vec2(std::max(8.0f, st.size.x - 2 * pad - key),
                                            std::max(8.0f, st.size.y - title - caption))};
    L.title = st.at + vec2(pad, float(t.body() * 1.15));
    L.key = vec2(L.box.at.x + L.box.size.x + pad, L.box.at.y + float(t.small() * 1.6));
    L.caption = vec2(st.at.x + pad, st.at.y + st.size.y - caption * 0.35f);
    return L;
}

/// The pixels a picture of the box is computed at: the box's, at most about 640 x 360.
ivec2 render_size(const Box& b) {
    const float k = std::min(1.0f, std::sqrt(640.0f * 360.0f / (b.size.x * b.size.y)));
    return ivec2(std::max(1, int(b.size.x * k)), std::max(1, int(b.size.y * k)));
}

std::string key_of(const Scene& s) {
    const Camera& c = s.camera;
    return s.name + fmt(c.eye.x, " eye %.7g") + fmt(c.eye.y, " %.7g") + fmt(c.eye.z, " %.7g");
}

int program(const LabOptions& o) {
    State s0{initial_scene(o)};
    if (o.mode == LabOptions::Mode::headless) return headless(o, s0);
    if (o.mode == LabOptions::Mode::report) return lab01::run_report(o);

    WindowState w;
    std::vector<std::string> tasks = task_scene_names();
    const bool opens_on_task = std::find(tasks.begin(), tasks.end(), s0.scene.name) != tasks.end();
    w.scenes = {opens_on_task ? std::string(kInfo.default_scene) : s0.scene.name};
    for (const std::string& t : tasks) w.scenes.push_back(t);
    auto found = std::find(w.scenes.begin(), w.scenes.end(), s0.scene.name);
    const int first_scene = found == w.scenes.end() ? 0 : int(found - w.scenes.begin());
    w.stops = {{0, -1}};
    for (int k = 1; k < int(w.scenes.size()); ++k)
        for (size_t i = 0; i < function_names().size(); ++i)
            if (function_task(i) == "lab01.t" + std::to_string(k)) w.stops.push_back({k, int(i)});
    int first = 0;
    while (first + 1 < int(w.stops.size()) && w.stops[size_t(first)].scene < first_scene) ++first;
    // A step to another function of the same scene keeps the scene, its camera and the slice.
    auto go_to = [&](int n) {
        const int from = w.stops[size_t(w.at)].scene, to = w.stops[size_t(n)].scene;
        const bool again = to == from && !w.scene.name.empty();
        w.at = n;
        if (again) return;
        w.scene = to == first_scene ? s0.scene : sized(lab_scene(w.scenes[size_t(to)]), o);
        w.centre = vec2(0.0f), w.half_h = 2.25f;
    };
    go_to(first);

    Background<int> probe;  // tries each of your functions once (it may not return)
    probe.want("probe",
               {"trying each of your functions once", "lab01.t1 lab01.t2 lab01.t3 lab01.t4"}, 1,
               [](int) { return student_part([] { return int(student_mix().yours.size()); }); });
    Background<Shot> shot;
    Background<FieldSlice> field;
    PictureLayout pic;
    Stage last;
    vec2 drag_from(0.0f);
    bool panning = false;

    auto orbit = [&](float yaw) {
        Camera& c = w.scene.camera;  // about the target, around y
        vec3 off = c.eye - c.target;
        c.eye = c.target + vec3(std::cos(yaw) * off.x + std::sin(yaw) * off.z, off.y,
                                -std::sin(yaw) * off.x + std::cos(yaw) * off.z);
    };
    // Half the slice's height: w.half_h, taller in a narrow box, so it shows at least as much
    // across as a 16:9 one (the task scenes are rows of shapes).
    auto half_height = [&](const Box& b) {
        return w.half_h * std::max(1.0f, (16.0f / 9.0f) * b.size.y / b.size.x);
    };
    auto plane_of = [&](const Box& b) {
        SlicePlane p;
        p.origin = vec3(0, 0, w.slice_z);
        const float aspect = b.size.x / b.size.y, h = half_height(b);
        p.lo = w.centre - vec2(h * aspect, h);
        p.hi = w.centre + vec2(h * aspect, h);
        return p;
    };
    auto pan = [&](vec2 pixels) {
        const float px = 2 * half_height(pic.box) / pic.box.size.y;
        w.centre += vec2(-pixels.x, pixels.y) * px;
    };

    Lab lab;
    lab.input = [&](const Input& in) {
        const bool slice = w.view != View::render;
        if (in.kind == Input::Kind::key) {
            if (in.key == Key::next_mode || in.key == Key::digit) {
                w.view = in.key == Key::digit ? View(std::clamp(in.digit, 1, 3) - 1)
                                              : View((int(w.view) + 1) % 3);
                notify(std::string("view: ") + kViewNames[int(w.view)]);
            } else if (in.key == Key::plus || in.key == Key::minus) {
                w.slice_z += in.key == Key::plus ? 0.1f : -0.1f;
                if (std::abs(w.slice_z) < 1e-4f) w.slice_z = 0;
                notify("slice z = " + fmt(w.slice_z, "%.2f") +
                       (slice ? "" : " (the slice views show it: Tab)"));
            } else if (in.key == Key::reset) {
                w.scene.name.clear();  // the scene as it opened, camera and all
                go_to(first), w.view = View::render, w.slice_z = 0;
                notify("reset: the opening scene, its camera, z = 0");
            } else if (in.key == Key::left || in.key == Key::right) {
                if (slice) pan(vec2(in.key == Key::left ? -40.0f : 40.0f, 0.0f));
                else orbit(in.key == Key::left ? 0.26f : -0.26f);
            } else if (in.key == Key::up || in.key == Key::down) {
                if (slice) pan(vec2(0.0f, in.key == Key::up ? -40.0f : 40.0f));
                else notify("up / down pan the slices (Tab); left / right orbit here");
            }
        } else if (in.kind == Input::Kind::click) {
            drag_from = in.mouse, panning = pic.box.contains(in.mouse);
        } else if (in.kind == Input::Kind::drag && panning) {
            if (slice) pan(in.mouse - drag_from);
            else orbit((in.mouse.x - drag_from.x) * -0.01f);
            drag_from = in.mouse;
        } else if (in.kind == Input::Kind::release) {
            panning = false;
        } else if (in.kind == Input::Kind::wheel && slice && pic.box.contains(in.mouse)) {
            const SlicePlane p = plane_of(pic.box);
            const vec2 f = (in.mouse - pic.box.at) / pic.box.size;
            const vec2 under(p.lo.x + f.x * (p.hi.x - p.lo.x), p.hi.y - f.y * (p.hi.y - p.lo.y));
            const float k = in.wheel > 0 ? 0.8f : 1.25f;
            const float h = std::clamp(w.half_h * k, 0.05f, 50.0f);
            w.centre = under + (w.centre - under) * (h / w.half_h), w.half_h = h;
            notify("zoom: the slice is " + fmt(2 * half_height(pic.box), "%.3g") + " units high");
        }
    };

    lab.draw = [&](Canvas& canvas, const Stage& stage) {
        last = stage;
        const Theme& t = stage.theme;
        canvas.fill_rect(stage.at, stage.size, t.background());
        pic = picture_layout(stage);
        const ivec2 size = render_size(pic.box);
        const std::string hud = std::string("view: ") + kViewNames[int(w.view)] +
                                "   scene: " + w.scene.name +
                                "   slice z = " + fmt(w.slice_z, "%.2f");
        const std::string whose_tasks = "lab01.t1 lab01.t2 lab01.t3 lab01.t4";
        const int passes = progressive_passes(size.x, size.y);
        std::string title, caption;
        bool finished = false;
        // The results drawn from, held to the end of the frame: `img` points into one, and the
        // worker may publish a newer pass at any moment, which frees the older result once
        // nobody holds it (a frame drawing from a freed picture crashed CI once).
        std::shared_ptr<const Shot> shown_shot;
        std::shared_ptr<const FieldSlice> shown_field;
        const Image* img = nullptr;
        std::optional<ColorScale> scale;
        std::string scale_title;
        if (w.view == View::render) {
            const Camera cam = fill_camera(w.scene.camera, size);
            const Scene scene = w.scene;
            shot.want(key_of(w.scene) + fmt(size.x, " %.0f") + fmt(size.y, "x%.0f"),
                      {"rendering your scene and the engine's", whose_tasks}, passes,
                      [scene, cam, passes](int pass) {
                          Camera c = cam;
                          const int d = progressive_divisor(pass, passes);
                          c.width = std::max(1, cam.width / d),
                          c.height = std::max(1, cam.height / d);
                          return render_shot(scene, c);
                      });
            finished = shot.finished();
            if (auto r = shown_shot = shot.latest()) {
                if (stage.compare == Compare::yours) img = &r->yours.shaded, title = r->owner;
                else if (stage.compare == Compare::reference)
                    img = &r->engine.shaded, title = "reference (engine)";
                else
                    img = &r->diff,
                    title = "|yours - engine| x4: " +
                            (r->pixels_differ == 0
                                 ? std::string("identical")
                                 : std::to_string(r->pixels_differ) + " pixels differ") +
                            " (" + r->owner + ")",
                    scale = r->diff_scale, scale_title = "x4";
                caption = "scene '" + w.scene.name + "': sphere traced, eps " +
                          fmt(r->epsilon, "%.2g") + ", 255 steps" +
                          (r->hint.empty() ? "" : "; " + r->hint) + "; drag: orbit";
                title = "render — " + title;
            }
        } else {
            const SlicePlane plane = plane_of(pic.box);
            const Scene scene = w.scene;
            field.want(key_of(w.scene) + fmt(w.slice_z, " z %.4f") + fmt(w.centre.x, " c %.6g") +
                           fmt(w.centre.y, " %.6g") + fmt(w.half_h, " h %.6g") +
                           fmt(size.x, " %.0f") + fmt(size.y, "x%.0f"),
                       {"sampling f and its gradient on the slice", whose_tasks}, passes,
                       [scene, plane, size, passes](int pass) {
                           const int d = progressive_divisor(pass, passes);
                           return slice_field(
                               scene, plane,
                               ivec2(std::max(1, size.x / d), std::max(1, size.y / d)));
                       });
            finished = field.finished();
            if (auto r = shown_field = field.latest()) {
                const bool grad = w.view == View::gradient;
                const int k = stage.compare == Compare::reference ? 1 : 0;
                const std::string who = k ? "reference (engine)" : r->owner;
                if (stage.compare == Compare::difference) {
                    img = grad ? &r->diff_grad : &r->diff_f;
                    title = grad ? "| |grad f| yours - engine's |" : "|your f - engine f|";
                    title += " (" + r->owner + ")";
                    scale = kDiffScale, scale_title = grad ? "d|grad|" : "|df|";
                } else if (grad) {
                    img = &r->error_rgb[k], title = "| |grad f| - 1 | — " + who;
                    scale = kErrorScale, scale_title = "error";
                } else {
                    img = &r->field_rgb[k], title = "f on the slice — " + who;
                }
                title += ", z = " + fmt(w.slice_z, "%.2f");
                caption = grad ? "dark: an exact distance; bright: only a bound (or worse)"
                               : "iso-lines every 0.25; white: the surface f = 0";
                caption += "; wheel: zoom, drag: pan";
            }
        }
        if (!img) {
            draw_waiting(canvas, pic.box.at, pic.box.size,
                         w.view == View::render ? "rendering…" : "sampling the slice…", t);
            return hud;
        }
        {  // the title, smaller when long, never below the smallest size
            const std::string text = title + (finished ? "" : "   refining…");
            const double width = canvas.text_width(text, t.body(), true),
                         size = std::max(
                             t.small(), t.body() * std::min(1.0, (stage.size.x -
                                                                  2 * (pic.box.at.x - stage.at.x)) /
                                                                     width));
            canvas.text(pic.title, text, size, t.ink(), Canvas::Align::left, true);
        }
        canvas.image(*img, pic.box.at, pic.box.size);
        canvas.rect(pic.box.at, pic.box.size, t.muted(), 1);  // a black picture still shows
        if (scale && t.high_contrast)  // the colorbar's labels are dark: give them a light ground
            canvas.fill_rect(pic.key - vec2(float(t.small() * 0.3), float(t.small() * 1.6)),
                             vec2(float(t.small() * 5.2), pic.box.size.y), vec3(1.0f));
        if (scale)
            canvas.colorbar(pic.key,
                            vec2(float(t.small()), pic.box.size.y - float(t.small() * 2.5)), *scale,
                            scale_title);
        canvas.text(pic.caption, caption, t.small(), t.muted());
        return hud;
    };

    lab.steps = [&]() {
        Steps s;
        s.count = int(w.stops.size()) - 1;
        s.at = w.at;
        s.unit = "a task's function, in its scene";
        const Stop stop = w.stops[size_t(w.at)];
        const std::string& name = w.scenes[size_t(stop.scene)];
        s.description = scene_story(name);
        if (stop.function >= 0)
            s.description +=
                std::string(" The lit line: ") + function_names()[size_t(stop.function)] + ".";
        // a node a tracer cannot step by as it is: which, and why (kit/scene_bounds.hpp)
        const std::string bounds = scene_bounds(w.scene.root).hint();
        if (!bounds.empty()) s.description += "\n\nThe scene's distance: " + bounds + ".";
        const std::vector<bool> used = used_functions(w.scene.root);
        const bool probed = probe.finished();
        const std::string task = stop.scene == 0 ? "" : "lab01.t" + std::to_string(stop.scene);
        s.code_title = task.empty() ? "scene '" + name + "' calls" : task + ": " + name;
        for (size_t i = 0; i < used.size(); ++i) {
            const bool mine = task.empty() ? used[i] : function_task(i) == task;
            if (!mine) continue;
            const std::string& fn = function_names()[i];
            const std::string whose = !probed                  ? "…"
                                      : student_mix().yours[i] ? "yours"
                                                               : "engine (not done yet)";
            if (!task.empty()) {
                if (int(i) == stop.function) s.line = int(s.code.size());  // its first line
                for (const std::string& line : formula(fn)) s.code.push_back(line);
                s.values.push_back({fn, whose});
            } else {
                s.code.push_back(fn + " (" + function_task(i).substr(6) + "): " + whose);
            }
        }
        return s;  // the opening scene lists the functions it calls, none lit
    };
    lab.seek = [&](int n) {
        const std::string before = w.scene.name;
        go_to(n);
        const int fn = w.stops[size_t(w.at)].function;
        notify(w.scene.name != before || fn < 0
                   ? "scene " + w.scene.name
                   : std::string("function ") + function_names()[size_t(fn)]);
    };

    lab.inspect = [&](vec2 p) -> std::optional<Inspection> {
        if (!pic.box.contains(p)) return std::nullopt;
        const vec2 f = (p - pic.box.at) / pic.box.size;
        auto pixel = [&](const Image& im) {
            return ivec2(std::clamp(int(f.x * im.width), 0, im.width - 1),
                         std::clamp(int(f.y * im.height), 0, im.height - 1));
        };
        Inspection in;
        in.marker = p;
        if (w.view == View::render) {
            auto r = shot.latest();
            if (!r) return std::nullopt;
            for (int k = 0; k < 2; ++k) {
                const TraceImages& ti = k ? r->engine : r->yours;
                const ivec2 q = pixel(ti.depth);
                const auto why = StopReason(int(ti.reason.at(q.x, q.y)));
                in.lines.push_back(std::string(k                                 ? "engine: "
                                               : r->owner.rfind("yours", 0) == 0 ? "yours:  "
                                                                                 : "shown:  ") +
                                   (why == StopReason::hit
                                        ? "t = " + fmt(ti.depth.at(q.x, q.y), "%.4g")
                                        : std::string(stop_reason_name(why))) +
                                   ", " + fmt(ti.steps.at(q.x, q.y), "%.0f") + " steps");
            }
            return in;
        }
        auto r = field.latest();
        if (!r) return std::nullopt;
        const ivec2 q = pixel(r->f[0]);
        const vec3 at = r->plane.pixel_point(q.x, q.y, r->f[0].width, r->f[0].height);
        in.lines = {"p = (" + fmt(at.x, "%.3f") + ", " + fmt(at.y, "%.3f") + ", " +
                        fmt(at.z, "%.2f") + ")",
                    "f       = " + fmt(r->f[0].at(q.x, q.y), "%.4f") + "  engine " +
                        fmt(r->f[1].at(q.x, q.y), "%.4f"),
                    "|grad f| = " + fmt(r->grad[0].at(q.x, q.y), "%.3f") + "  engine " +
                        fmt(r->grad[1].at(q.x, q.y), "%.3f")};
        return in;
    };
    lab.views = {"render", "slice", "|grad f| - 1"};
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
