// Lab 02 — ray marching: the program. Your fixed steps and sphere tracing (lab02.cpp) as
// step-count heatmaps on one scale, why each ray stopped, and one ray stepped through a slice.
#include "lab02.hpp"
#include "report.hpp"
#include "views.hpp"

#include "kit/cli.hpp"
#include "kit/trace_health.hpp"
#include "kit/figure.hpp"
#include "kit/window.hpp"

#include <filesystem>
#include <iostream>
#include <optional>

using namespace kit;
using namespace lab02;

namespace {

const LabInfo kInfo{
    "lab02-ray-marching",
    "Lab 02 — ray marching",
    "Your fixed-step marching and sphere tracing (labs/02-ray-marching/lab02.cpp) as step-count\n"
    "heatmaps on one colour scale, why each ray stopped, depth and shading beside the engine's\n"
    "packet tracer, and one ray stepped through a slice of the field. Also the lab's fields\n"
    "that are not distances: --scene stretched, --scene metaballs.",
    "classic",
    "out/lab02",
    {"1 / 2  heatmaps / one ray in a slice", "Tab  fixed steps <-> sphere tracing",
     "Space, Backspace  next / previous step", "+/-  dt (fixed) or epsilon (sphere)",
     "click (heatmaps)  that pixel's ray", "click / drag (slice)  move the eye / aim"}};

struct State {
    Field field;
    MarchSettings s;  // t_max 20: the classic scene lies within 16 of the eye
    RayView ray;
    bool heatmaps = false;
};

MarchSettings lab_settings(const Field& f) {
    MarchSettings s;
    s.t_max = 20.0f, s.dt = 0.05f, s.epsilon = 1e-4f, s.lipschitz = 1.0f;
    s.max_steps = int(std::ceil(s.t_max / s.dt));  // enough for fixed steps to reach t_max
    (void)f;
    return s;
}

Canvas heatmap_figure(const State& st, Frame* fixed_out = nullptr, Frame* sphere_out = nullptr) {
    const Field& f = st.field;
    ivec2 size(f.camera.width, f.camera.height);
    MarchSettings s = st.s;
    Frame fixed, sphere;
    trace_both(f, s, &fixed, &sphere);
    ColorScale scale{1.0f, float(s.max_steps), Colormap::magma, true};
    Panel a{who(fixed) + "fixed steps, dt " + std::to_string(s.dt).substr(0, 5) + ": " +
                std::to_string(fixed.evaluations / 1000) + "k evals",
            fixed.unfinished.empty() ? steps_image(fixed, float(s.max_steps)) : Image(),
            fixed.unfinished};
    Panel b{who(sphere) + "sphere tracing: " + std::to_string(sphere.evaluations / 1000) +
                "k evals",
            sphere.unfinished.empty() ? steps_image(sphere, float(s.max_steps)) : Image(),
            sphere.unfinished,
            scale,
            "steps",
            "budget"};
    if (fixed_out) *fixed_out = fixed;
    if (sphere_out) *sphere_out = sphere;
    return draw_panels({a, b}, size,
                       "SDF evaluations per pixel, one log scale; grey: the step budget ran out");
}

int headless(const LabOptions& o, State st) {
    std::filesystem::create_directories(o.out);
    const std::string p = o.out + "/lab02_";
    progress(1, 4, "step-count heatmaps (your fixed steps and sphere tracing)");
    Frame fixed, sphere;
    heatmap_figure(st, &fixed, &sphere).write_png(p + "heatmaps.png");
    progress(2, 4, "stop reasons, depth, shading");
    ivec2 size(st.field.camera.width, st.field.camera.height);
    std::string legend = "hit: orange   miss: navy   budget spent: grey   bad value (NaN): magenta";
    draw_panels(
        {{who(fixed) + "fixed steps, why each ray stopped",
          fixed.unfinished.empty() ? reason_image(fixed.reason) : Image(), fixed.unfinished},
         {who(sphere) + "sphere tracing",
          sphere.unfinished.empty() ? reason_image(sphere.reason) : Image(), sphere.unfinished}},
        size, legend)
        .write_png(p + "reasons.png");
    TraceSettings ts;
    ts.epsilon = st.s.epsilon, ts.t_max = st.s.t_max, ts.max_steps = st.s.max_steps,
    ts.light = st.field.light;
    TraceImages ref = st.field.program ? render_packets(*st.field.program, st.field.camera, ts)
                                       : render(st.field.sdf, st.field.camera, ts);
    const TraceHealth health =
        trace_health(ref, ts, st.field.camera);  // say it when the picture is wrong
    std::cout << "lab02: engine frame: " << health.summary() << "\n"
              << (health.ok() ? "" : "lab02: " + health.hint() + "\n");
    write_image(p + "depth.exr", ref.depth);
    write_image(p + "steps.exr", ref.steps);
    ColorScale depth_scale{0.0f, st.s.t_max, Colormap::viridis, false};
    Image hit_mask(size.x, size.y, 1);
    for (size_t i = 0; i < hit_mask.pixels.size(); ++i)
        hit_mask.pixels[i] = ref.reason.pixels[i] == 0.0f;
    Panel depth{"depth t (engine)",
                apply_colormap(ref.depth, depth_scale, &hit_mask),
                "",
                depth_scale,
                "t",
                "no hit"};
    const std::string t2 =
        sphere.engine ? "lab02.t2" : sphere.unfinished;  // this figure is t2's alone
    Panel mine{"your sphere tracing, shaded", {}, t2}, diff{"|your t - engine t|", {}, t2};
    if (t2.empty()) {
        write_image(p + "depth_yours.exr", sphere.t);
        mine.image = Image(size.x, size.y, 3);
        Image d(size.x, size.y, 1);
        for (int y = 0; y < size.y; ++y)
            for (int x = 0; x < size.x; ++x) {
                bool hit = sphere.reason.at(x, y) == 0.0f;
                Ray r = st.field.camera.ray(x + 0.5f, y + 0.5f);
                vec3 q = r.at(sphere.t.at(x, y));
                if (hit)
                    mine.image.set_rgb(x, y,
                                       shade_phong(q, normal_central(st.field.sdf, q, ts.epsilon),
                                                   r.origin, ts.light));
                d.at(x, y) =
                    hit == (ref.reason.at(x, y) == 0.0f)
                        ? std::max(hit ? std::abs(sphere.t.at(x, y) - ref.depth.at(x, y)) : 0.0f,
                                   1e-7f)
                        : NAN;
            }
        ColorScale ds{1e-7f, 1e-2f, Colormap::magma, true};
        diff.image = apply_colormap(d, ds), diff.scale = ds, diff.scale_title = "|dt|",
        diff.no_value_label = "hit/miss differ";
    }
    draw_panels({depth, {"engine (packet tracer), shaded", ref.shaded}}, size,
                "the engine's reference, eps 1e-4")
        .write_png(p + "depth.png");
    draw_panels({mine, diff}, size,
                "your sphere tracing against the engine's (differences below 1e-7 show as 1e-7)")
        .write_png(p + "shaded.png");
    progress(3, 4, "one ray, step by step");
    for (bool sph : {true, false}) {
        State s = st;
        s.ray.sphere = sph, s.ray.step = 1000;
        Canvas c(1280, 720);
        draw_ray_view(c, s.field, s.ray);
        c.write_png(p + (sph ? "ray_sphere.png" : "ray_fixed.png"));
    }
    progress(4, 4, "done");
    std::cout << "lab02: figures written to " << o.out << "/\n";
    return 0;
}

State initial(const LabOptions& o) {
    State st{make_field(o.scene.empty() ? kInfo.default_scene : o.scene, o.width, o.height)};
    st.s = lab_settings(st.field);
    const Camera& c = st.field.camera;  // a ray that grazes the box and reaches the torus
    st.ray = {c.ray(0.56f * c.width, 0.52f * c.height), true, 4, st.s};
    return st;
}

int program(const LabOptions& o) {
    State st = initial(o);
    if (o.mode == LabOptions::Mode::headless) return headless(o, st);
    if (o.mode == LabOptions::Mode::report) return run_report(o);
    std::optional<Canvas> heat;  // redrawn only when the scene changes
    SlicePlane plane;
    FigureFit fit;
    Lab lab;
    lab.input = [&](const Input& in) {
        RayView& v = st.ray;
        if (in.kind == Input::Kind::key) {
            if (in.key == Key::digit) st.heatmaps = in.digit == 1;
            else if (in.key == Key::next_mode) v.sphere = !v.sphere, v.step = 1;
            else if (in.key == Key::step) ++v.step;
            else if (in.key == Key::step_back) v.step = std::max(1, v.step - 1);
            else if (in.key == Key::plus || in.key == Key::minus) {
                float k = in.key == Key::plus ? 2.0f : 0.5f;
                if (v.sphere) v.settings.epsilon = std::clamp(v.settings.epsilon * k, 1e-7f, 0.5f);
                else v.settings.dt = std::clamp(v.settings.dt * k, 1e-3f, 2.0f);
                v.settings.max_steps =
                    std::max(255, int(std::ceil(v.settings.t_max / v.settings.dt)));
            } else if (in.key == Key::reset) st = initial(o), heat.reset();
        } else if (in.kind == Input::Kind::click && st.heatmaps) {  // a pixel of either panel
            vec2 q = fit.to_figure(in.mouse) - vec2(24, 44);
            int w = st.field.camera.width, x = int(q.x) % (w + 24), y = int(q.y);
            if (q.x >= 0 && x < w && y >= 0 && y < st.field.camera.height)
                v.ray = st.field.camera.ray(x + 0.5f, y + 0.5f), v.step = 1, st.heatmaps = false;
        } else if ((in.kind == Input::Kind::click || in.kind == Input::Kind::drag) &&
                   !st.heatmaps) {
            vec2 uv = (in.mouse - kSliceAt) * plane.pixel_size(int(kSliceSize.x));
            vec3 p = plane.point({plane.lo.x + uv.x, plane.hi.y - uv.y});
            if (in.kind == Input::Kind::click) v.ray.origin = p;
            else if (length(p - v.ray.origin) > 1e-3f) v.ray.dir = normalize(p - v.ray.origin);
            v.step = 1;
        }
    };
    lab.draw = [&](Canvas& canvas, const Stage&) {
        canvas.clear(vec3(1.0f));
        if (st.heatmaps) {
            if (!heat) heat = heatmap_figure(st);
            fit = draw_fitted(canvas, *heat);
            return "heatmaps   scene: " + st.field.name + "   click a pixel to follow its ray";
        }
        plane = draw_ray_view(canvas, st.field, st.ray);
        return std::string(st.ray.sphere ? "sphere tracing" : "fixed steps") +
               "   scene: " + st.field.name;
    };
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
