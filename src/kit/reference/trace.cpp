// The tracer, its scalar part: stop-reason names, the shading model, and the scalar tracer of any
// callable (sphere_trace, fixed_step_trace, normal_central, render: Lab 02's reference), a tile
// at a time on the engine's threads (kit/parallel.hpp). The fast path for compiled scenes,
// render_packets, is trace_packets.cpp.
#include "kit/trace.hpp"

#include "kit/interval.hpp"
#include "kit/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace kit {
const char* stop_reason_name(StopReason r) {
    switch (r) {
    case StopReason::hit: return "hit";
    case StopReason::miss: return "miss";
    case StopReason::budget: return "budget spent";
    case StopReason::bad_value: return "bad value (NaN)";
    }
    return "?";
}

vec3 shade_phong(vec3 p, vec3 n, vec3 eye, vec3 light) {
    vec3 colour(0.15f);
    vec3 L = normalize(light - p), V = normalize(eye - p), R = reflect(-L, n);
    float ndl = dot(n, L), rdv = dot(R, V);
    if (ndl > 0) colour += vec3(0.75f, 0.55f, 0.35f) * ndl;
    const float r2 = rdv * rdv, r4 = r2 * r2, r8 = r4 * r4;  // rdv^16 (4 products, not powf)
    if (rdv > 0) colour += vec3(0.6f) * (r8 * r8);
    return min(colour, vec3(1.0f));
}

// ---- the scalar tracer: any callable, one ray at a time ----------------------------------------
namespace {

template <class Sdf>
RayResult sphere_trace_any(const Sdf& sdf, const Ray& ray, const TraceSettings& s) {
    RayResult r;
    float t = 0.0f;
    for (int i = 0; i < s.max_steps; ++i) {
        float d = sdf(ray.at(t));
        r.steps = i + 1;
        if (std::isnan(d)) return {t, r.steps, StopReason::bad_value};
        if (d < s.epsilon) return {t, r.steps, StopReason::hit};
        t += d;
        if (t >= s.t_max) return {t, r.steps, StopReason::miss};
    }
    return {t, r.steps, StopReason::budget};
}

/// Sphere tracing of a program that may overstate the distance (Program::steps_checked): a step
/// from t to t + d is taken only when the program's interval over the box of that segment is
/// above 0, so the surface cannot lie on it; else the step is halved. Where even a step under
/// epsilon cannot be proved clear, the surface may be within epsilon: a hit (or a bad value, when
/// only a NaN the field may take there stood in the way). No step crosses a zero of the field,
/// however much it overstates, and every interval evaluation counts as a step.
RayResult checked_trace(const Program& f, const Ray& ray, const TraceSettings& s) {
    enum class Clear { yes, no, nan };  // no: the surface may be on the segment; nan: only NaN
    thread_local std::vector<Interval> values;
    thread_local std::vector<IntervalBox> points;
    auto clear = [&](float t0, float t1) {
        const vec3 a = ray.at(t0), b = ray.at(t1);
        // the box of the segment, widened by the rounding of the points the march evaluates
        const vec3 pad = 1e-6f * max(abs(a), abs(b)) + vec3(1e-30f);
        eval_intervals(f.code(), IntervalBox::of(min(a, b) - pad, max(a, b) + pad), values, points);
        const Interval& v = values[size_t(f.result())];
        return v.lo > 0.0f ? (v.maybe_nan ? Clear::nan : Clear::yes) : Clear::no;
    };
    float t = 0.0f;
    int steps = 0;
    while (steps < s.max_steps) {
        const float d = f(ray.at(t));
        ++steps;
        if (std::isnan(d)) return {t, steps, StopReason::bad_value};
        if (d < s.epsilon) return {t, steps, StopReason::hit};
        float step = std::min(d, s.t_max - t);  // past t_max is a miss: no need to prove it
        for (;;) {
            if (steps >= s.max_steps) return {t, steps, StopReason::budget};
            ++steps;
            const Clear c = clear(t, t + step);
            if (c == Clear::yes) break;
            step *= 0.5f;
            if (step < s.epsilon)
                return {t, steps, c == Clear::nan ? StopReason::bad_value : StopReason::hit};
        }
        t += step;
        if (t >= s.t_max) return {t, steps, StopReason::miss};
    }
    return {t, steps, StopReason::budget};
}

template <class Sdf> vec3 normal_central_any(const Sdf& sdf, vec3 p, float h) {
    vec3 g(sdf(p + vec3(h, 0, 0)) - sdf(p - vec3(h, 0, 0)),
           sdf(p + vec3(0, h, 0)) - sdf(p - vec3(0, h, 0)),
           sdf(p + vec3(0, 0, h)) - sdf(p - vec3(0, 0, h)));
    float len = length(g);
    return (len > 0 && std::isfinite(len)) ? g / len : vec3(0.0f);
}

/// Renders with `trace(ray)` for each pixel and `sdf` for the normals.
template <class Sdf, class Trace> TraceImages
render_any(const Sdf& sdf, const Trace& trace, const Camera& camera, const TraceSettings& s) {
    const int W = camera.width, H = camera.height;
    TraceImages out;
    out.depth = Image(W, H, 1);
    if (s.diagnostics) out.steps = Image(W, H, 1), out.reason = Image(W, H, 1);
    if (s.shade) out.shaded = Image(W, H, 3);
    std::atomic<long> evaluations{0};
    parallel_tiles(W, H, 16, s.threads, [&](int x0, int y0, int x1, int y1) {
        long evals = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                Ray ray = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
                RayResult r = trace(ray);
                evals += r.steps;
                bool hit = r.reason == StopReason::hit;
                out.depth.at(x, y) = hit ? r.t : s.t_max;
                if (s.diagnostics) {
                    out.steps.at(x, y) = float(r.steps);
                    out.reason.at(x, y) = float(int(r.reason));
                }
                if (s.shade && hit) {
                    vec3 p = ray.at(r.t);
                    vec3 n = normal_central_any(sdf, p, s.epsilon);
                    evals += 6;
                    out.shaded.set_rgb(x, y, shade_phong(p, n, camera.eye, s.light));
                }
            }
        evaluations += evals;
    });
    out.evaluations = evaluations;
    return out;
}

}  // namespace

RayResult sphere_trace(SdfRef sdf, const Ray& ray, const TraceSettings& s) {
    return sphere_trace_any(sdf, ray, s);
}
// A compiled scene is stepped by its marching program (Program::marching): the same surface,
// with the steps of an off-centre repeat limited so that none crosses a neighbouring copy.
// A scene with a node unsafe to step by has each step checked (checked_trace).
RayResult sphere_trace(const Program& sdf, const Ray& ray, const TraceSettings& s) {
    const Program& m = sdf.marching();
    return m.steps_checked() && s.check_steps ? checked_trace(m, ray, s)
                                              : sphere_trace_any(m, ray, s);
}

RayResult fixed_step_trace(SdfRef sdf, const Ray& ray, float dt, const TraceSettings& s) {
    float t = 0.0f;
    for (int i = 0; i < s.max_steps; ++i) {
        float d = sdf(ray.at(t));
        if (std::isnan(d)) return {t, i + 1, StopReason::bad_value};
        if (d <= 0.0f) return {t, i + 1, StopReason::hit};
        t = float(i + 1) * dt;
        if (t >= s.t_max) return {t, i + 1, StopReason::miss};
    }
    return {t, s.max_steps, StopReason::budget};
}

vec3 normal_central(SdfRef sdf, vec3 p, float h) { return normal_central_any(sdf, p, h); }
vec3 normal_central(const Program& sdf, vec3 p, float h) { return normal_central_any(sdf, p, h); }

TraceImages render(SdfRef sdf, const Camera& camera, const TraceSettings& s) {
    return render_any(
        sdf, [&](const Ray& r) { return sphere_trace_any(sdf, r, s); }, camera, s);
}
TraceImages render(const Program& sdf, const Camera& camera, const TraceSettings& s) {
    const Program& m = sdf.marching();
    return render_any(
        m, [&](const Ray& r) { return sphere_trace(m, r, s); }, camera, s);
}

}  // namespace kit
