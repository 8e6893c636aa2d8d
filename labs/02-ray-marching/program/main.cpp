// Lab 02 — ray marching: the program. Your fixed steps and sphere tracing (lab02.cpp) as
// step-count heatmaps on one scale, why each ray stopped, and one ray stepped through a slice.
#include "lab02.hpp"
#include "report.hpp"
#include "views.hpp"

#include "kit/cli.hpp"
#include "kit/trace_health.hpp"
#include "kit/figure.hpp"
#include "kit/measure.hpp"
#include "kit/window.hpp"
#include "kit/background.hpp"
#include "kit/colormap.hpp"
#include "kit/plot.hpp"
#include "kit/slice.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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
     "+/-  dt (fixed) or epsilon (sphere), both views", "click (heatmaps)  that pixel's ray",
     "click / drag (slice)  move the eye / aim", "wheel (slice)  zoom about the cursor",
     "mouse  t, steps, why it stopped; d, t"}};

struct State {
    Field field;
    MarchSettings s;  // t_max 20: the classic scene lies within 16 of the eye
    RayView ray;
    bool heatmaps = false;
    float zoom = 1.0f;  ///< the ray view's slice: magnified this much (the wheel) ...
    vec2 focus{0.0f};   ///< ... about this point (t along the ray, offset), when zoom > 1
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
    if (!st.field.bounds.empty()) std::cout << "lab02: " << st.field.bounds << "\n";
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
    lipschitz_figure().write_png(p + "lipschitz.png");  // the factor at work (lab02.t2)
    progress(4, 4, "done");
    std::cout << "lab02: figures written to " << o.out << "/\n";
    return 0;
}

// ---- The window: every march runs in a kit::Background job; draw shows the latest result --

State initial(const LabOptions& o) {
    State st{make_field(o.scene.empty() ? kInfo.default_scene : o.scene, o.width, o.height)};
    st.s = lab_settings(st.field);
    const Camera& c = st.field.camera;  // a ray that grazes the box and reaches the torus
    st.ray = {c.ray(0.56f * c.width, 0.52f * c.height), true, 0, st.s};
    return st;
}

/// Text at `size`, smaller when it would be wider than `width`, but never below the theme's
/// smallest size.
void fit_text(Canvas& c, const Theme& t, vec2 at, const std::string& text, double size,
              double width, vec3 colour, bool bold) {
    const double w = c.text_width(text, size, bold);
    if (w > width) size = std::max(t.small(), size * width / w);
    c.text(at, text, size, colour, Canvas::Align::left, bold);
}

/// The fixed steps' dots on the ray view, apart from sphere tracing's.
const vec3 kFixedColour{0.95f, 0.55f, 0.1f};

/// A title above a picture, bold when it is the marcher that +/- tunes.
void title_above(Canvas& c, const Theme& t, const Box& b, const std::string& text, bool lit) {
    fit_text(c, t, b.at + vec2(0.0f, -0.35f * float(t.small())), text, t.small(), b.size.x,
             lit ? t.accent() : t.ink(), lit);
}

/// t for the panel: the march's first t is 0 (not -0 or -1e-9 from the projection).
std::string t_text(float t, const char* f = "%.5g");

/// The heatmaps of one party (yours or the engine's), traced on a camera sized to the panels.
struct Heat {
    Frame frame;
    Image steps_rgb, reason_rgb;
    std::string standing_in;  ///< the task the engine's marcher stood in for, or ""
    Camera camera;
    float max_steps = 255;
};

/// One marcher over every pixel: yours (the engine's when yours is not done yet) or the engine's.
Heat trace_heat(Field f, MarchSettings s, Camera cam, bool engine, bool sphere) {
    f.camera = cam;
    Heat h;
    h.camera = cam, h.max_steps = float(s.max_steps);
    if (!engine) {
        // The banner's measure of your marcher: the engine's on every 4th pixel each way.
        Field sample = f;
        sample.camera.width = std::max(1, cam.width / 4);
        sample.camera.height = std::max(1, cam.height / 4);
        kit::engine_part([&] { trace_frame(sample, engine_marcher(sphere, s)); },
                         double(cam.width) * cam.height /
                             (double(sample.camera.width) * sample.camera.height));
        h.frame = kit::student_part([&] {
            return trace_frame(f, [s, sphere](const Sdf& sdf, const Ray& r) {
                return sphere ? sphere_trace(sdf, r, s) : fixed_step_march(sdf, r, s);
            });
        });
        h.standing_in = h.frame.unfinished;
    }
    if (engine || !h.frame.unfinished.empty()) {
        h.frame = trace_frame(f, engine_marcher(sphere, s));
        h.frame.engine = true;
    }
    h.steps_rgb = steps_image(h.frame, h.max_steps);
    h.reason_rgb = reason_image(h.frame.reason);
    return h;
}

/// The heatmaps' passes: 1/16 of the size first (a scene of many primitives costs seconds even
/// at 1/8), then 1/4, 1/2 and full.
constexpr int kHeatDivisors[] = {16, 4, 2, 1};

/// Where the heatmaps go: a 2 x 2 grid (columns fixed / sphere, rows steps / stop reasons) and
/// the colour key right of it; `render` is the size the frames are traced at.
struct HeatLayout {
    Box cell[2][2];  ///< [row][method]
    vec2 key_at{0.0f};
    ivec2 render{1};
};
HeatLayout heat_layout(const Stage& st) {
    const Theme& t = st.theme;
    const float title = float(t.small() * 1.5), gap = float(t.small() * 0.7),
                key = float(t.small() * 7.5);
    const float w = std::max(8.0f, (st.size.x - key - 3 * gap) / 2),
                h = std::max(8.0f, (st.size.y - 2 * title - 2 * gap) / 2);
    HeatLayout L;
    for (int row = 0; row < 2; ++row)
        for (int m = 0; m < 2; ++m)
            L.cell[row][m] = {st.at + vec2(gap + m * (w + gap), title + row * (h + title + gap)),
                              vec2(w, h)};
    L.key_at = st.at + vec2(2 * w + 3 * gap, title);
    const float k = std::min(1.0f, std::sqrt(640.0f * 360.0f / (w * h)));  // the old cost
    L.render = ivec2(std::max(1, int(w * k)), std::max(1, int(h * k)));
    return L;
}

/// One recorded ray of the ray view: both marchers on it, fixed steps [0] and sphere tracing
/// [1], yours (or the engine's standing in) and the engine's; and the slice of the field that
/// contains the ray, sampled for the picture.
struct RayRec {
    std::vector<Sample> yours[2], engine[2];
    RayResult yours_result[2], engine_result[2];
    bool engine_stood_in[2] = {false, false};
    kit::SlicePlane plane;
    Image values, colour;
    double t_true = NAN;
};

RayRec record_ray(const Field& f, const RayView& v, vec2 box, int divisor, float zoom, vec2 focus) {
    RayRec r;
    kit::engine_part([&] {  // first: the banner measures your marches against it
        for (int m = 0; m < 2; ++m) {
            auto rec = [&](vec3 p) {
                float d = f.sdf(p);
                r.engine[m].push_back({dot(p - v.ray.origin, v.ray.dir), d});
                return d;
            };
            r.engine_result[m] = engine_marcher(m == 1, v.settings)(rec, v.ray);
        }
        // The slice: the plane through the ray, spanned by its direction and the camera's up,
        // as long as the engine's sphere tracing needs (the same for every method and party).
        kit::SlicePlane& plane = r.plane;
        vec3 up = std::abs(dot(v.ray.dir, f.camera.up)) > 0.99f ? vec3(1, 0, 0) : f.camera.up;
        plane.origin = v.ray.origin, plane.axis_u = v.ray.dir;
        plane.axis_v = normalize(up - dot(up, v.ray.dir) * v.ray.dir);
        const RayResult& res = r.engine_result[1];
        float u_hi = res.reason == StopReason::hit ? std::clamp(res.t * 1.3f, 3.0f, 40.0f) : 16.0f;
        float half_v = 0.5f * (u_hi + 0.5f) * box.y / box.x;
        plane.lo = vec2(-0.5f, -half_v), plane.hi = vec2(u_hi, half_v);
        if (zoom > 1.0f) {  // the wheel's window: the same aspect, `zoom` times smaller
            const vec2 half = 0.5f * (plane.hi - plane.lo) / zoom;
            plane.lo = focus - half, plane.hi = focus + half;
        }
        const int w = std::max(1, int(box.x / 2) / divisor),
                  h = std::max(1, int(box.y / 2) / divisor);
        r.values = kit::sample_slice(f.sdf, plane, w, h);
        r.colour = kit::colour_slice(r.values, 0.5f, plane.pixel_size(w));
        r.t_true = t_true(f, v.ray);
    });
    kit::student_part([&] {
        for (int m = 0; m < 2; ++m) {
            RayView vm = v;
            vm.sphere = m == 1;
            r.yours[m] = record_march(f, vm, &r.yours_result[m], &r.engine_stood_in[m]);
        }
    });
    return r;
}

/// Where the ray view goes: the slice across the top, the plot of |d| per step below it.
struct RayLayout {
    Box slice, plot;
    vec2 caption{0.0f};
};
RayLayout ray_layout(const Stage& st) {
    const Theme& t = st.theme;
    const float pad = float(t.small() * 0.7), title = float(t.body() * 1.6),
                caption = float(t.small() * 1.6);
    RayLayout L;
    const float w = st.size.x - 2 * pad, avail = st.size.y - title - caption - 2 * pad;
    L.slice = {st.at + vec2(pad, title), vec2(w, std::max(8.0f, avail * 0.56f))};
    L.plot = {vec2(st.at.x + pad, L.slice.at.y + L.slice.size.y + pad),
              vec2(w, std::max(8.0f, avail * 0.44f))};
    L.caption = vec2(st.at.x + pad, st.at.y + st.size.y - caption * 0.4f);
    return L;
}

std::string settings_key(const Field& f, const MarchSettings& s) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s dt %.9g eps %.9g steps %d tmax %.9g", f.name.c_str(),
                  double(s.dt), double(s.epsilon), s.max_steps, double(s.t_max));
    return buf;
}

std::string t_text(float t, const char* f) { return fmt(std::abs(t) < 1e-6f ? 0.0 : t, f); }

std::vector<std::string> march_code(bool sphere) {
    return {"t = 0",
            "for i = 1 .. max_steps:",
            "  d = f(origin + t * dir)",
            "  if d is NaN: return bad_value",
            sphere ? "  if d < epsilon: return hit, t" : "  if d <= 0: return hit, t",
            sphere ? "  t = t + d / L" : "  t = t + dt",
            "  if t >= t_max: return miss",
            "return budget (max_steps spent)"};
}

int program(const LabOptions& o) {
    State st = initial(o);
    if (o.mode == LabOptions::Mode::headless) return headless(o, st);
    if (o.mode == LabOptions::Mode::report) return run_report(o);
    kit::Background<Heat> heat[2][2];  // [yours, engine's][fixed steps, sphere tracing]
    kit::Background<RayRec> ray_job;
    HeatLayout heat_at;
    RayLayout ray_at;
    Stage last_stage;
    // The difference images, computed once per pair of results.
    struct HeatDiff {
        const Heat *a = nullptr, *b = nullptr;
        Image steps, reason;
        long steps_differ = 0, reasons_differ = 0, pixels = 0;  ///< counted, for the titles
    } diff[2];

    RayView& v = st.ray;  // its settings are st.s: one set for both views
    auto set_param = [&](bool up) {
        const float k = up ? 2.0f : 0.5f;
        if (v.sphere) {
            const float e = std::clamp(st.s.epsilon * k, 1e-7f, 0.5f);
            notify(e == st.s.epsilon
                       ? std::string("epsilon at its ") + (up ? "largest" : "smallest") + " (" +
                             fmt(e, "%.0e") + ")"
                       : "epsilon " + fmt(e, "%.0e"));
            st.s.epsilon = e;
        } else {
            const float dt = std::clamp(st.s.dt * k, 1e-3f, 2.0f);
            notify(dt == st.s.dt ? std::string("dt at its ") + (up ? "largest" : "smallest") +
                                       " (" + fmt(dt, "%.3g") + ")"
                                 : "dt " + fmt(dt, "%.3g"));
            st.s.dt = dt;
            st.s.max_steps = std::max(255, int(std::ceil(st.s.t_max / st.s.dt)));
        }
    };
    // The march of method m (0 fixed steps, 1 sphere tracing) shown by the ray view: the
    // engine's for the reference, else yours.
    auto shown_samples = [&](const RayRec& r, int m) -> const std::vector<Sample>& {
        return last_stage.compare == Compare::reference ? r.engine[m] : r.yours[m];
    };
    auto shown_result = [&](const RayRec& r, int m) {
        return last_stage.compare == Compare::reference ? r.engine_result[m] : r.yours_result[m];
    };

    Lab lab;
    lab.input = [&](const Input& in) {
        if (in.kind == Input::Kind::key) {
            if (in.key == Key::digit && (in.digit == 1 || in.digit == 2)) {
                st.heatmaps = in.digit == 1;
                notify(st.heatmaps ? "heatmaps of both marchers (2: one ray)"
                                   : "one ray through a slice (1: heatmaps)");
            } else if (in.key == Key::next_mode) {
                v.sphere = !v.sphere;  // both are on the timeline: its step stays
                notify(v.sphere ? "sphere tracing (+/- epsilon)" : "fixed steps (+/- dt)");
            } else if (in.key == Key::plus || in.key == Key::minus) {
                set_param(in.key == Key::plus);
            } else if (in.key == Key::reset) {
                st = initial(o);
                notify("reset: the first ray, dt 0.05, epsilon 1e-4");
            } else if (in.key == Key::step || in.key == Key::step_back) {
                notify("the heatmaps have no steps: 2 shows one ray, step by step");
            }
        } else if (in.kind == Input::Kind::click && st.heatmaps) {  // a pixel of any panel
            for (auto& row : heat_at.cell)
                for (int m = 0; m < 2; ++m)
                    if (const Box& b = row[m]; b.contains(in.mouse)) {
                        auto h = heat[0][m].latest() ? heat[0][m].latest() : heat[1][m].latest();
                        if (!h) return;
                        vec2 q = (in.mouse - b.at) / b.size;
                        v.ray = h->camera.ray(q.x * h->camera.width, q.y * h->camera.height);
                        v.step = 1, st.heatmaps = false, st.zoom = 1;
                        notify("the ray of that pixel (1: back to the heatmaps)");
                    }
        } else if ((in.kind == Input::Kind::click || in.kind == Input::Kind::drag) &&
                   !st.heatmaps && ray_at.slice.contains(in.mouse)) {
            auto r = ray_job.latest();
            if (!r) return;
            const kit::SlicePlane& plane = r->plane;
            vec2 uv = (in.mouse - ray_at.slice.at) * plane.pixel_size(int(ray_at.slice.size.x));
            vec3 p = plane.point({plane.lo.x + uv.x, plane.hi.y - uv.y});
            if (in.kind == Input::Kind::click) v.ray.origin = p;
            else if (length(p - v.ray.origin) > 1e-3f) v.ray.dir = normalize(p - v.ray.origin);
            v.step = 1, st.zoom = 1;
        } else if (in.kind == Input::Kind::wheel && !st.heatmaps &&
                   ray_at.slice.contains(in.mouse)) {  // zoom about the point under the cursor
            auto r = ray_job.latest();
            if (!r) return;
            const kit::SlicePlane& plane = r->plane;
            const float px = plane.pixel_size(int(ray_at.slice.size.x));
            const vec2 d = in.mouse - ray_at.slice.at;
            const vec2 under(plane.lo.x + d.x * px, plane.hi.y - d.y * px);
            const vec2 centre = 0.5f * (plane.lo + plane.hi);
            const float zoom = std::clamp(st.zoom * (in.wheel > 0 ? 1.25f : 0.8f), 1.0f, 1e4f);
            st.focus = under + (centre - under) * (st.zoom / zoom), st.zoom = zoom;
            notify(zoom == 1.0f ? "the whole ray (zoom 1)" : "zoom x" + fmt(zoom, "%.3g"));
        }
    };

    auto draw_heatmaps = [&](Canvas& c, const Stage& stage) {
        const Theme& t = stage.theme;
        heat_at = heat_layout(stage);
        const Camera cam = fill_camera(st.field.camera, heat_at.render);
        const Field f = st.field;
        const MarchSettings s = st.s;
        const bool want_yours = stage.compare != Compare::reference,
                   want_engine = stage.compare != Compare::yours;
        const bool difference = stage.compare == Compare::difference;
        const char* method[2] = {"fixed steps", "sphere tracing"};
        const char* task[2] = {"lab02.t1", "lab02.t2"};
        std::shared_ptr<const Heat> shown[2];
        for (int m = 0; m < 2; ++m) {
            const bool sphere = m == 1;
            // Each marcher's key holds only what it reads: fixed steps dt, sphere tracing epsilon.
            const std::string key = st.field.name +
                                    (sphere ? fmt(s.epsilon, " eps %.9g") : fmt(s.dt, " dt %.9g")) +
                                    fmt(s.max_steps, " steps %.0f") + fmt(s.t_max, " tmax %.9g") +
                                    fmt(cam.width, " %.0f") + fmt(cam.height, "x%.0f");
            auto job = [f, s, cam, sphere](bool engine) {
                return [f, s, cam, sphere, engine](int pass) {
                    Camera c = cam;
                    const int div = kHeatDivisors[pass];
                    c.width = std::max(1, cam.width / div),
                    c.height = std::max(1, cam.height / div);
                    return trace_heat(f, s, c, engine, sphere);
                };
            };
            if (want_yours)
                heat[0][m].want(key,
                                {std::string("marching every pixel, your ") + method[m], task[m]},
                                4, job(false));
            if (want_engine)
                heat[1][m].want(
                    key, {std::string("marching every pixel, the engine's ") + method[m], ""}, 4,
                    job(true));
            auto a = heat[0][m].latest(), b = heat[1][m].latest();
            shown[m] = stage.compare == Compare::reference ? b : a;
            const Box &top = heat_at.cell[0][m], &bottom = heat_at.cell[1][m];
            const bool ready = difference ? a && b && a->camera.width == b->camera.width &&
                                                a->camera.height == b->camera.height
                                          : bool(shown[m]);
            if (!ready) {
                draw_waiting(c, top.at, bottom.at + bottom.size - top.at,
                             std::string("marching every pixel: ") + method[m] + "…", t);
                continue;
            }
            const bool done =
                (!want_yours || heat[0][m].finished()) && (!want_engine || heat[1][m].finished());
            if (difference && (diff[m].a != a.get() || diff[m].b != b.get())) {
                diff[m].a = a.get(), diff[m].b = b.get();
                const Frame &fa = a->frame, &fb = b->frame;
                Image d(fa.steps.width, fa.steps.height, 1);
                diff[m].reason = Image(d.width, d.height, 3);
                diff[m].steps_differ = diff[m].reasons_differ = 0;
                diff[m].pixels = long(d.width) * d.height;
                for (int y = 0; y < d.height; ++y)
                    for (int x = 0; x < d.width; ++x) {
                        d.at(x, y) =
                            std::max(1.0f, std::abs(fa.steps.at(x, y) - fb.steps.at(x, y)));
                        const bool same = fa.reason.at(x, y) == fb.reason.at(x, y);
                        diff[m].steps_differ += fa.steps.at(x, y) != fb.steps.at(x, y);
                        diff[m].reasons_differ += !same;
                        diff[m].reason.set_rgb(
                            x, y,
                            same ? vec3(0.0f) : reason_colour(StopReason(int(fa.reason.at(x, y)))));
                    }
                diff[m].steps = apply_colormap(d, {1.0f, a->max_steps, Colormap::magma, true});
            }
            const Frame& fr = shown[m]->frame;
            const bool lit = sphere == v.sphere;
            const std::string param = sphere ? " (eps " + fmt(s.epsilon, "%.0e") + ")"
                                             : " (dt " + fmt(s.dt, "%.3g") + ")";
            auto differ = [&](long n) {  // a black panel says in words that nothing differs
                return n == 0 ? std::string(": identical")
                              : ": " + std::to_string(n) + " of " + std::to_string(diff[m].pixels) +
                                    " pixels differ";
            };
            const std::string whose = difference ? "|yours - engine|" + differ(diff[m].steps_differ)
                                      : !fr.engine ? "yours"
                                      : shown[m] == a && !a->standing_in.empty()
                                          ? "engine — " + a->standing_in + " is not done yet"
                                          : "engine";
            title_above(c, t, top, std::string(method[m]) + param + ": " + whose, lit);
            c.image(difference ? diff[m].steps : shown[m]->steps_rgb, top.at, top.size);
            title_above(c, t, bottom,
                        difference
                            ? "where the stop reasons differ" + differ(diff[m].reasons_differ)
                            : "why each ray stopped, " + fmt(fr.evaluations / 1000.0, "%.0f") +
                                  "k evaluations",
                        false);
            c.image(difference ? diff[m].reason : shown[m]->reason_rgb, bottom.at, bottom.size);
            c.rect(top.at, top.size, t.muted(), 1), c.rect(bottom.at, bottom.size, t.muted(), 1);
            if (!done) c.label(top.at + vec2(8.0f, float(t.small() * 1.4)), "refining…", t.small());
        }
        // The colour key: the steps' colorbar, then the stop reasons' swatches.
        const Box& top = heat_at.cell[0][1];
        const float bw = float(t.small()), bh = top.size.y - float(t.small() * 2.5);
        if (t.high_contrast)  // the colorbar's labels are dark: give them a light ground
            c.fill_rect(heat_at.key_at - vec2(float(t.small() * 0.3), 0.0f),
                        vec2(float(t.small() * 7.2), top.size.y + float(t.small() * 1.2)),
                        vec3(1.0f));
        c.colorbar(heat_at.key_at + vec2(0.0f, float(t.small() * 1.6)), vec2(bw, bh),
                   {1.0f, float(s.max_steps), Colormap::magma, true},
                   difference ? "|d steps|" : "steps", 5, difference ? "" : "budget");
        float y = heat_at.cell[1][1].at.y + float(t.small());
        for (int r = 0; r < 4; ++r) {
            if (difference && r == 0)
                c.text({heat_at.key_at.x, y}, "black: same", t.small(), t.ink()),
                    y += float(t.small() * 1.6);
            c.fill_rect({heat_at.key_at.x, y - float(t.small())}, vec2(float(t.small())),
                        reason_colour(StopReason(r)));
            c.text({heat_at.key_at.x + float(t.small() * 1.4), y},
                   r == 3   ? "NaN"
                   : r == 2 ? "budget"
                            : kit::stop_reason_name(StopReason(r)),
                   t.small(), t.ink());
            y += float(t.small() * 1.6);
        }
    };

    auto ray_key = [&](const Stage& stage) {
        const Box& b = ray_layout(stage).slice;
        return settings_key(st.field, st.s) + fmt(v.ray.origin.x, " o %.9g") +
               fmt(v.ray.origin.y, " %.9g") + fmt(v.ray.origin.z, " %.9g") +
               fmt(v.ray.dir.x, " d %.9g") + fmt(v.ray.dir.y, " %.9g") + fmt(v.ray.dir.z, " %.9g") +
               " " + std::to_string(int(b.size.x)) + "x" + std::to_string(int(b.size.y)) +
               fmt(st.zoom, " zoom %.6g") + fmt(st.focus.x, " at %.9g") + fmt(st.focus.y, " %.9g");
    };
    auto want_ray = [&](const Stage& stage) {
        v.settings = st.s;
        const Box b = ray_layout(stage).slice;
        const Field f = st.field;
        const RayView rv = v;
        const float zoom = st.zoom;
        const vec2 focus = st.focus;
        const int passes = progressive_passes(int(b.size.x / 2), int(b.size.y / 2));
        ray_job.want(ray_key(stage), {"recording both marches", "lab02.t1 lab02.t2"}, passes,
                     [f, rv, b, passes, zoom, focus](int pass) {
                         return record_ray(f, rv, b.size, progressive_divisor(pass, passes), zoom,
                                           focus);
                     });
    };

    auto draw_ray = [&](Canvas& c, const Stage& stage) {
        const Theme& t = stage.theme;
        ray_at = ray_layout(stage);
        want_ray(stage);
        auto r = ray_job.latest();
        const Box& box = ray_at.slice;
        if (!r) {
            draw_waiting(c, box.at, box.size, "recording the march…", t);
            return;
        }
        const bool reference = stage.compare == Compare::reference,
                   difference = stage.compare == Compare::difference;
        const bool stood_in = r->engine_stood_in[0] || r->engine_stood_in[1];
        std::string whose =
            reference  ? "the engine's"
            : stood_in ? std::string("engine — ") +
                             (r->engine_stood_in[0] && r->engine_stood_in[1] ? "lab02.t1 and t2 are"
                              : r->engine_stood_in[0]                        ? "lab02.t1 is"
                                                                             : "lab02.t2 is") +
                             " not done yet"
            : difference ? "yours (dots), engine (rings)"
                         : "yours";
        fit_text(c, t, stage.at + vec2(float(t.small() * 0.7), float(t.body() * 1.15)),
                 "one ray, both marchers: " + whose + (ray_job.finished() ? "" : "   refining…"),
                 t.body(), box.size.x, t.ink(), true);
        c.image(r->colour, box.at, box.size);
        const kit::SlicePlane& plane = r->plane;
        const float px = plane.pixel_size(int(box.size.x));
        auto to_px = [&](float tt, float off) {
            return box.at + vec2((tt - plane.lo.x) / px, (plane.hi.y - off) / px);
        };
        cairo_save(c.cr());  // the circles stay inside the slice
        cairo_rectangle(c.cr(), box.at.x, box.at.y, box.size.x, box.size.y);
        cairo_clip(c.cr());
        const double lw = t.line();
        c.arrow(to_px(0, 0), to_px(plane.hi.x * 0.98f, 0), vec3(0.1f), lw);
        for (int m = 0; m < 2; ++m) {  // fixed steps first: sphere tracing's circles on top
            const auto& samples = shown_samples(*r, m);
            const int shown = std::min<int>(v.step, int(samples.size()));
            if (difference)
                for (int i = 0; i < std::min<int>(shown, int(r->engine[m].size())); ++i)
                    c.circle(to_px(r->engine[m][i].t, 0), 7.0 * t.scale, vec3(0.0f, 0.45f, 0.95f),
                             lw);
            draw_samples(
                c, samples, shown, m == 1, [&](float tt) { return to_px(tt, 0); }, px, lw, t.scale,
                m == 1 ? vec3(0.1f) : kFixedColour);
        }
        cairo_restore(c.cr());
        // |d| against the evaluation number, both marchers.
        kit::PlotSpec plot;
        plot.title = "|d| at each evaluation", plot.x_label = "evaluation", plot.y_label = "|d|";
        plot.log_x = false;
        for (int m = 0; m < 2; ++m) {
            const auto& samples = shown_samples(*r, m);
            const int shown = std::min<int>(v.step, int(samples.size()));
            kit::Series all{m ? "sphere tracing" : "fixed steps"},
                now{m ? "sphere, so far" : "fixed, so far"};
            for (size_t i = 0; i < samples.size(); ++i) {
                all.x.push_back(double(i + 1)), all.y.push_back(std::abs(samples[i].d));
                if (int(i) < shown)
                    now.x.push_back(double(i + 1)), now.y.push_back(std::abs(samples[i].d));
            }
            all.markers = false, now.line = false;
            plot.series.push_back(all), plot.series.push_back(now);
        }
        kit::draw_plot(c, ray_at.plot.at, ray_at.plot.size, plot);
        const std::string caption =
            "circles: nothing is closer than d; orange: fixed steps, dt apart; wheel: zoom";
        fit_text(c, t, ray_at.caption, caption, t.small(), box.size.x, t.muted(), false);
    };

    lab.draw = [&](Canvas& canvas, const Stage& stage) {
        last_stage = stage;
        canvas.fill_rect(stage.at, stage.size, stage.theme.background());
        const std::string params =
            "   dt " + fmt(st.s.dt, "%.3g") + (v.sphere ? "" : " (+/-)") + "   epsilon " +
            fmt(st.s.epsilon, "%.0e") + (v.sphere ? " (+/-)" : "") +
            // "guarded" or "unsafe to step by": the details on stdout
            (st.field.bounds.empty()
                 ? ""
                 : "   " + st.field.bounds.substr(0, st.field.bounds.find(':')));
        if (st.heatmaps) {
            draw_heatmaps(canvas, stage);
            return "heatmaps   scene: " + st.field.name + params;
        }
        draw_ray(canvas, stage);
        return std::string(v.sphere ? "sphere tracing" : "fixed steps") +
               "   scene: " + st.field.name + params;
    };

    // One method's block of the code panel at timeline step `at` (m: 0 fixed, 1 sphere).
    auto method_steps = [&](const RayRec& r, int m, int at) {
        const bool sphere = m == 1;
        Steps s;
        s.code_title = sphere ? "sphere tracing (lab02.t2)" : "fixed steps (lab02.t1)";
        s.code = march_code(sphere);
        const auto& samples = shown_samples(r, m);
        const RayResult res = shown_result(r, m);
        s.count = int(samples.size());
        s.at = std::clamp(at, 0, s.count);
        s.step_label = "step " + std::to_string(s.at) + " / " + std::to_string(s.count);
        const std::string var = sphere ? "epsilon" : "dt";
        const std::string val = sphere ? fmt(st.s.epsilon, "%.0e") : fmt(st.s.dt, "%.3g");
        if (s.at == 0) {
            s.line = 0;
            s.values = {{"t", "0"}, {var, val}};
            s.description = "Before the first evaluation: the march starts at the eye, t = 0.";
            return s;
        }
        const Sample& now = samples[size_t(s.at - 1)];
        s.values = {{"i", std::to_string(s.at)},
                    {"t", t_text(now.t)},
                    {"d", fmt(now.d, "%.4g")},
                    {var, val}};
        if (s.at < s.count) {
            const float next = samples[size_t(s.at)].t;
            s.line = 5;
            s.values.push_back({"next t", t_text(next)});
            s.description = "Evaluation " + std::to_string(s.at) + " at t = " + t_text(now.t) +
                            ": d = " + fmt(now.d, "%.3g") +
                            (sphere ? " is not below epsilon, so step by d: t = "
                                    : " is positive (outside), so step by dt: t = ") +
                            t_text(next) + ".";
            return s;
        }
        if (std::isfinite(r.t_true)) s.values.push_back({"t_true", fmt(r.t_true, "%.6g")});
        switch (res.reason) {
        case StopReason::bad_value: s.line = 3; break;
        case StopReason::hit: s.line = 4; break;
        case StopReason::miss: s.line = 6; break;
        case StopReason::budget: s.line = 7; break;
        }
        s.description =
            (s.at < at ? "Stopped at evaluation " : "Evaluation ") + std::to_string(s.count) +
            ", the last: the march stops, " + kit::stop_reason_name(res.reason) +
            " at t = " + fmt(res.t, "%.5g") +
            (res.reason == StopReason::miss ? " (t_max " + fmt(st.s.t_max, "%.3g") + ")" : "") +
            ".";
        return s;
    };

    // The ray view's timeline drives both marchers: the one Tab picked (lit by +/-) first.
    lab.steps = [&]() {
        Steps s;
        if (st.heatmaps) return s;
        const int first = v.sphere ? 1 : 0;
        auto r = ray_job.latest();
        if (!r || !ray_job.fresh()) {
            s.code_title = first ? "sphere tracing (lab02.t2)" : "fixed steps (lab02.t1)";
            s.code = march_code(first == 1);
            s.pending = "recording the march…";
            return s;
        }
        const int count = int(std::max(shown_samples(*r, 0).size(), shown_samples(*r, 1).size()));
        const int at = std::clamp(v.step, 0, count);
        s = method_steps(*r, first, at);
        s.beside = {method_steps(*r, 1 - first, at)};
        s.count = count, s.at = at;
        s.unit = "one SDF evaluation of each march";
        return s;
    };
    lab.seek = [&](int n) { v.step = n; };

    lab.inspect = [&](vec2 p) -> std::optional<Inspection> {
        auto pixel_of = [](const Box& b, vec2 q, int w, int h) {
            vec2 f = (q - b.at) / b.size;
            return ivec2(std::clamp(int(f.x * w), 0, w - 1), std::clamp(int(f.y * h), 0, h - 1));
        };
        if (st.heatmaps) {
            for (int row = 0; row < 2; ++row)
                for (int m = 0; m < 2; ++m) {
                    const Box& box = heat_at.cell[row][m];
                    if (!box.contains(p)) continue;
                    Inspection in;
                    in.marker = p;
                    in.lines.push_back(m == 0 ? "fixed steps" : "sphere tracing");
                    auto a = heat[0][m].latest(), b = heat[1][m].latest();
                    for (auto h : {a, b}) {
                        if (!h) continue;
                        const Frame& fr = h->frame;
                        ivec2 q = pixel_of(box, p, fr.t.width, fr.t.height);
                        in.lines.push_back(
                            std::string(h == a && !fr.engine ? "yours " : "engine") + ": t " +
                            fmt(fr.t.at(q.x, q.y), "%.4g") + ", " +
                            fmt(fr.steps.at(q.x, q.y), "%.0f") + " steps, " +
                            kit::stop_reason_name(StopReason(int(fr.reason.at(q.x, q.y)))));
                    }
                    return in;
                }
            return std::nullopt;
        }
        auto r = ray_job.latest();
        if (!r || !ray_at.slice.contains(p)) return std::nullopt;
        const kit::SlicePlane& plane = r->plane;
        const Box& box = ray_at.slice;
        const float px = plane.pixel_size(int(box.size.x));
        const vec2 uv(plane.lo.x + (p.x - box.at.x) * px, plane.hi.y - (p.y - box.at.y) * px);
        ivec2 q = pixel_of(box, p, r->values.width, r->values.height);
        Inspection in;
        in.marker = p;
        for (int m = 1; m >= 0; --m) {
            const auto& samples = shown_samples(*r, m);
            const int shown = std::min<int>(v.step, int(samples.size()));
            for (int i = 0; i < shown; ++i) {
                vec2 at = box.at + vec2((samples[i].t - plane.lo.x) / px, (plane.hi.y) / px);
                if (length(at - p) < 10 * last_stage.theme.scale) {
                    in.marker = at;
                    in.lines = {std::string(m ? "sphere tracing" : "fixed steps") +
                                    ", evaluation " + std::to_string(i + 1),
                                "t = " + t_text(samples[i].t, "%.6g"),
                                "d = " + fmt(samples[i].d, "%.5g")};
                    return in;
                }
            }
        }
        in.lines = {"t = " + fmt(uv.x, "%.4g") + " along the ray",
                    "off the ray: " + fmt(uv.y, "%.3g"),
                    "d = " + fmt(r->values.at(q.x, q.y), "%.4g") + " (engine's field)"};
        return in;
    };
    lab.views = {"heatmaps", "ray"};
    lab.methods = {"fixed", "sphere"};
    lab.set_method = [&](int m) { v.sphere = m == 1; };
    run_window(window_options(kInfo, o), lab);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_lab_main(kInfo, program, argc, argv); }
