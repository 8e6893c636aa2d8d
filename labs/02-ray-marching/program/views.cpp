// Lab 02 — the program's pictures: fields, per-pixel images of a marcher, heatmaps, stop
// reasons, and the 2D step-by-step view of one ray (which runs the real marcher, recorded).
#include "views.hpp"

#include "kit/background.hpp"
#include "kit/colormap.hpp"
#include "kit/intersect.hpp"
#include "kit/plot.hpp"
#include "kit/scene_bounds.hpp"
#include "kit/scenes.hpp"
#include "kit/slice.hpp"
#include "kit/task.hpp"
#include "kit/parallel.hpp"

#include <cairo.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>

namespace lab02 {

namespace {
std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

// Three metaballs: f = 1 - sum r^2 / |p - c|^2, negative inside. Not a distance: its gradient
// near the surface is about 2 / r, so plain sphere tracing overshoots.
float metaballs(vec3 p) {
    const vec4 balls[] = {
        {-0.9f, 0.0f, 0.0f, 0.8f}, {0.7f, 0.3f, 0.0f, 0.7f}, {0.1f, -0.4f, 0.8f, 0.6f}};
    float sum = 0.0f;
    for (vec4 b : balls) {
        vec3 q = p - vec3(b);
        sum += b.w * b.w / std::max(dot(q, q), 1e-12f);
    }
    return 1.0f - sum;
}
}  // namespace

std::vector<std::string> lab_field_names() { return {"stretched", "metaballs"}; }

Field make_field(const std::string& name, int w, int h) {
    Field f;
    if (name ==
        "stretched") {  // the classic scene squashed to 0.6 in y, naively: |grad f| <= 1/0.6
        kit::Scene s = kit::builtin_scene("classic");
        f.name = name, f.root = s.root, f.camera = s.camera, f.light = s.light;
        f.squash = vec3(1.0f, 0.6f, 1.0f), f.lipschitz = 1.0f / 0.6f;
        kit::Program prog(s.root);
        vec3 sq = f.squash;
        f.sdf = [prog, sq](vec3 p) { return prog(p / sq); };
    } else if (name == "metaballs") {
        f.name = name, f.sdf = metaballs, f.lipschitz = 4.0f;
        f.camera = kit::Camera{{0.0f, 1.5f, 6.0f}, {0.0f, 0.0f, 0.0f}, {0, 1, 0}, 40.0f, 640, 360};
    } else {
        kit::Scene s = kit::resolve_scene(name);
        f.name = s.name.empty() ? name : s.name, f.camera = s.camera, f.light = s.light;
        f.program.emplace(s.root);
        if (kit::intersect_supported(s.root)) f.root = s.root;
        f.bounds = kit::scene_bounds(s.root).hint();
        // the field a tracer steps by: an off-centre repeat guarded (kit/scene_bounds.hpp)
        kit::Program prog(s.root);
        f.sdf = [prog](vec3 p) { return prog.marching()(p); };
    }
    if (w > 0 && h > 0) f.camera.width = w, f.camera.height = h;
    return f;
}

double t_true(const Field& f, const Ray& ray) {
    if (!f.root) return NAN;
    kit::RayD r = kit::to_double(ray);
    r.origin /= dvec3(f.squash), r.dir /= dvec3(f.squash);  // same t in the squashed space
    return kit::intersect_node(*f.root, r);
}

Frame trace_frame(const Field& f, const Marcher& march, int threads) {
    const kit::Camera& cam = f.camera;
    Frame out;
    out.t = kit::Image(cam.width, cam.height, 1);
    out.steps = kit::Image(cam.width, cam.height, 1);
    out.reason = kit::Image(cam.width, cam.height, 1);
    std::atomic<long> evals{0};
    out.unfinished = kit::unfinished_task([&] {
        kit::parallel_tiles(
            cam.width, cam.height, 16, threads, [&](int x0, int y0, int x1, int y1) {
                long n = 0;
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x) {
                        kit::cancel_point();  // a pixel of a heavy scene can take milliseconds
                        RayResult r = march(f.sdf, cam.ray(float(x) + 0.5f, float(y) + 0.5f));
                        out.t.at(x, y) = r.t, out.steps.at(x, y) = float(r.steps);
                        out.reason.at(x, y) = float(int(r.reason));
                        n += r.steps;
                    }
                evals += n;
            });
    });
    out.evaluations = evals;
    return out;
}

Marcher engine_marcher(bool sphere, const MarchSettings& s) {
    kit::TraceSettings ts;
    ts.epsilon = s.epsilon, ts.t_max = s.t_max, ts.max_steps = s.max_steps;
    if (sphere) return [ts](const Sdf& sdf, const Ray& r) { return kit::sphere_trace(sdf, r, ts); };
    return [ts, dt = s.dt](const Sdf& sdf, const Ray& r) {
        return kit::fixed_step_trace(sdf, r, dt, ts);
    };
}

void trace_both(const Field& f, const MarchSettings& s, Frame* fixed, Frame* sphere) {
    *fixed =
        trace_frame(f, [s](const Sdf& sdf, const Ray& r) { return fixed_step_march(sdf, r, s); });
    *sphere = trace_frame(f, [s](const Sdf& sdf, const Ray& r) { return sphere_trace(sdf, r, s); });
    if (!fixed->unfinished.empty() && sphere->unfinished.empty())
        *fixed = trace_frame(f, engine_marcher(false, s)), fixed->engine = true;
    if (!sphere->unfinished.empty() && fixed->unfinished.empty())
        *sphere = trace_frame(f, engine_marcher(true, s)), sphere->engine = true;
}

std::string who(const Frame& f) { return f.engine ? "engine: " : "yours: "; }

vec3 reason_colour(StopReason r) {
    switch (r) {
    case StopReason::hit: return {0.96f, 0.72f, 0.33f};
    case StopReason::miss: return {0.13f, 0.16f, 0.30f};
    case StopReason::budget: return kit::no_value_colour;
    case StopReason::bad_value: return {0.90f, 0.10f, 0.80f};
    }
    return vec3(0.0f);
}

kit::Image reason_image(const kit::Image& reason) {
    kit::Image img(reason.width, reason.height, 3);
    for (int y = 0; y < reason.height; ++y)
        for (int x = 0; x < reason.width; ++x)
            img.set_rgb(x, y, reason_colour(StopReason(int(reason.at(x, y)))));
    return img;
}

kit::Image steps_image(const Frame& f, float max_steps) {
    kit::Image mask(f.reason.width, f.reason.height, 1);
    for (size_t i = 0; i < mask.pixels.size(); ++i)
        mask.pixels[i] = f.reason.pixels[i] == float(int(StopReason::budget)) ? 0.0f : 1.0f;
    return kit::apply_colormap(f.steps, {1.0f, max_steps, kit::Colormap::magma, true}, &mask);
}

std::vector<Sample> record_march(const Field& f, const RayView& v, RayResult* result,
                                 bool* engine_used) {
    std::vector<Sample> samples;
    auto rec = [&](vec3 p) {
        float d = f.sdf(p);
        samples.push_back({dot(p - v.ray.origin, v.ray.dir), d});
        return d;
    };
    RayResult r;
    std::string missing = kit::unfinished_task([&] {
        r = v.sphere ? sphere_trace(rec, v.ray, v.settings)
                     : fixed_step_march(rec, v.ray, v.settings);
    });
    *engine_used = !missing.empty();
    if (*engine_used) {  // the engine's marcher, so the view still runs
        samples.clear();
        r = engine_marcher(v.sphere, v.settings)(rec, v.ray);
    }
    *result = r;
    return samples;
}

void draw_samples(kit::Canvas& c, const std::vector<Sample>& samples, int shown, bool sphere,
                  const std::function<vec2(float)>& to_px, float px, double line, double scale,
                  vec3 dot_colour) {
    for (int i = 0; i < shown; ++i) {
        const vec2 p = to_px(samples[i].t);
        const bool current = i == shown - 1;
        if (sphere && std::isfinite(samples[i].d))
            c.circle(p, std::abs(samples[i].d) / px,
                     current ? vec3(0.0f, 0.45f, 0.95f) : vec3(0.2f, 0.3f, 0.5f),
                     current ? 1.5 * line : 0.6 * line);
        c.disc(p, (current ? 6.0 : 4.0) * scale, current ? vec3(0.9f, 0.1f, 0.1f) : dot_colour);
    }
}

kit::SlicePlane draw_ray_view(kit::Canvas& c, const Field& f, const RayView& v) {
    RayResult result;
    bool engine = false;
    std::vector<Sample> samples = record_march(f, v, &result, &engine);
    // The slice: the plane through the ray, spanned by its direction and the camera's up.
    kit::SlicePlane plane;
    vec3 up = std::abs(dot(v.ray.dir, f.camera.up)) > 0.99f ? vec3(1, 0, 0) : f.camera.up;
    plane.origin = v.ray.origin, plane.axis_u = v.ray.dir;
    plane.axis_v = normalize(up - dot(up, v.ray.dir) * v.ray.dir);
    const ivec2 size(kSliceSize);
    const vec2 at = kSliceAt;
    float u_hi =
        result.reason == StopReason::hit ? std::clamp(result.t * 1.3f, 3.0f, 40.0f) : 16.0f;
    float half_v = 0.5f * (u_hi + 0.5f) * float(size.y) / float(size.x);
    plane.lo = vec2(-0.5f, -half_v), plane.hi = vec2(u_hi, half_v);
    float px = plane.pixel_size(size.x);
    c.clear(vec3(1.0f));
    c.image(
        kit::colour_slice(kit::sample_slice(f.sdf, plane, size.x / 2, size.y / 2), 0.5f, 2 * px),
        at, vec2(size));
    auto to_px = [&](float t, float off) {
        return at + vec2((t - plane.lo.x) / px, (plane.hi.y - off) / px);
    };
    cairo_save(c.cr());  // the circles stay inside the slice
    cairo_rectangle(c.cr(), at.x, at.y, size.x, size.y);
    cairo_clip(c.cr());
    c.arrow(to_px(0, 0), to_px(u_hi * 0.98f, 0), vec3(0.1f), 2.0);
    const int shown = std::min<int>(v.step, int(samples.size()));
    draw_samples(
        c, samples, shown, v.sphere, [&](float t) { return to_px(t, 0); }, px, 2.0, 1.0);
    cairo_restore(c.cr());
    const std::string method = v.sphere ? "sphere tracing (lab02.t2)" : "fixed steps (lab02.t1)";
    c.text({20, 40}, method + (engine ? ": engine (yours is not implemented yet)" : ": yours"),
           kit::text_size::title * 0.8, vec3(0.1f), kit::Canvas::Align::left, true);
    // The HUD: step, t, d, the parameter; the stop once the last step is shown.
    std::string hud = "step " + std::to_string(shown) + " / " + std::to_string(samples.size());
    if (shown > 0)
        hud += "   t = " + fmt("%.5g", samples[shown - 1].t + 0.0f) +
               "   d = " + fmt("%.3g", samples[shown - 1].d);
    hud += v.sphere ? "   epsilon = " + fmt("%.0e", v.settings.epsilon)
                    : "   dt = " + fmt("%.3g", v.settings.dt);
    if (shown == int(samples.size()))
        hud += std::string("   stop: ") + kit::stop_reason_name(result.reason);
    c.label({30, float(at.y + size.y - 16)}, hud, kit::text_size::body);
    double tt = t_true(f, v.ray);
    if (std::isfinite(tt))
        c.text({860, 420}, "t_true = " + fmt("%.6g", tt) + " (exact, double)",
               kit::text_size::small);
    c.text({860, 448}, "white: the surface f = 0; lines every 0.5", kit::text_size::small);
    c.text({860, 472},
           v.sphere ? "circles: nothing is closer than d" : "dots: the samples, dt apart",
           kit::text_size::small);
    kit::draw_plot(c, {850, 40}, {410, 360}, d_plot(samples, shown, "step"));
    return plane;
}

kit::PlotSpec d_plot(const std::vector<Sample>& samples, int shown, const std::string& unit) {
    kit::PlotSpec plot;
    plot.title = "|d| at each " + unit, plot.x_label = unit, plot.y_label = "|d|",
    plot.log_x = false;
    kit::Series all{"all " + unit + "s"}, now{"shown"};
    for (size_t i = 0; i < samples.size(); ++i) {
        all.x.push_back(double(i + 1)), all.y.push_back(std::abs(samples[i].d));
        if (int(i) < shown) now.x.push_back(double(i + 1)), now.y.push_back(std::abs(samples[i].d));
    }
    all.markers = false, now.line = false;
    plot.series = {all, now};
    return plot;
}

}  // namespace lab02
