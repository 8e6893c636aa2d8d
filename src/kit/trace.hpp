// The engine's sphere tracer: renders any SDF (a compiled scene or any callable, such as a
// student's function) into depth, step-count, stop-reason and shaded images, over tiles on all
// cores. It only computes what is asked for: no shading (and no normal evaluations) unless wanted.
#pragma once

#include "kit/camera.hpp"
#include "kit/image.hpp"
#include "kit/scene.hpp"

#include <atomic>
#include <cmath>
#include <functional>

namespace kit {

/// Why a ray stopped. Stored in the reason image as its numeric value.
enum class StopReason : int { hit = 0, miss = 1, budget = 2, bad_value = 3 };
const char* stop_reason_name(StopReason r);

struct TraceSettings {
    float epsilon = 1e-4f;  ///< hit when d < epsilon (scene units)
    float t_max = 100.0f;   ///< miss when t >= t_max
    int max_steps = 255;    ///< the step budget: SDF evaluations per ray
    bool shade = true;      ///< compute the shaded image (6 more evaluations per hit)
    /// write the steps and reason images (and render_packets' program_length): what heatmaps
    /// and stop-reason figures show. Off, they are left empty and a frame writes depth and
    /// shaded only: 16 bytes a pixel instead of 28, which is most of a pruned frame's memory
    /// traffic (the march itself stays in cache).
    bool diagnostics = true;
    vec3 light{4.0f, 8.0f, 6.0f};
    int threads = 0;        ///< 0: all cores
    /// render_packets only: leave out what the scene does not need. Tiles and depth ranges of
    /// their rays march a program pruned to what can win there (kit/prune.hpp), and cross ranges
    /// that a bound proves empty without a step. The same hits, depths to about epsilon (a ray
    /// resumes past an empty range where it would have stepped), fewer steps; so a ray that spent
    /// the budget unpruned (grazing a floor) may now end in a hit or a miss.
    bool prune = false;
};

struct RayResult {
    float t = 0;            ///< distance along the ray at the stop
    int steps = 0;          ///< SDF evaluations
    StopReason reason = StopReason::miss;
};

/// Sphere tracing of one ray, with the loop of the classic GLSL tracer: evaluate d at t; hit if
/// d < epsilon; else t += d; miss once t >= t_max; the budget is spent after max_steps.
template <class Sdf> RayResult sphere_trace(const Sdf& sdf, const Ray& ray, const TraceSettings& s) {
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

/// Fixed-step marching of one ray (the engine's reference for Lab 02's lab02.t1): samples
/// t = i * dt, a hit at the first sample where d <= 0; same stop reasons and budget as above.
template <class Sdf>
RayResult fixed_step_trace(const Sdf& sdf, const Ray& ray, float dt, const TraceSettings& s) {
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

/// Central-difference normal with step h (6 evaluations); (0, 0, 0) when there is no direction.
template <class Sdf> vec3 normal_central(const Sdf& sdf, vec3 p, float h) {
    vec3 g(sdf(p + vec3(h, 0, 0)) - sdf(p - vec3(h, 0, 0)),
           sdf(p + vec3(0, h, 0)) - sdf(p - vec3(0, h, 0)),
           sdf(p + vec3(0, 0, h)) - sdf(p - vec3(0, 0, h)));
    float len = length(g);
    return (len > 0 && std::isfinite(len)) ? g / len : vec3(0.0f);
}

/// Ambient + diffuse + specular, as in the classic shader (light, eye, normal n).
vec3 shade_phong(vec3 p, vec3 n, vec3 eye, vec3 light);

struct TraceImages {
    Image depth;    ///< t at the hit; t_max where the ray did not hit (a far plane, never NaN)
    Image steps;    ///< SDF evaluations per pixel (without the shading's); empty without diagnostics
    Image reason;   ///< StopReason as a number; empty without diagnostics
    Image shaded;   ///< RGB, black background (empty unless settings.shade)
    long evaluations = 0;  ///< all SDF evaluations, shading included
    /// render_packets only: instructions executed (program length per evaluation, summed), and
    /// per pixel the mean program length of its march's evaluations (the pruning heatmap; 0 for
    /// a ray that crossed only empty space; empty without diagnostics).
    long node_evaluations = 0;
    Image program_length;
};

/// Runs work(x0, y0, x1, y1) over square tiles of a w x h image on `threads` threads (0: all
/// cores). The first exception thrown by any tile stops the others and is rethrown here.
void parallel_tiles(int w, int h, int tile, int threads,
                    const std::function<void(int, int, int, int)>& work);

/// Renders `sdf` seen by `camera`.
template <class Sdf>
TraceImages render(const Sdf& sdf, const Camera& camera, const TraceSettings& s) {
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
                RayResult r = sphere_trace(sdf, ray, s);
                evals += r.steps;
                bool hit = r.reason == StopReason::hit;
                out.depth.at(x, y) = hit ? r.t : s.t_max;
                if (s.diagnostics) {
                    out.steps.at(x, y) = float(r.steps);
                    out.reason.at(x, y) = float(int(r.reason));
                }
                if (s.shade && hit) {
                    vec3 p = ray.at(r.t);
                    vec3 n = normal_central(sdf, p, s.epsilon);
                    evals += 6;
                    out.shaded.set_rgb(x, y, shade_phong(p, n, camera.eye, s.light));
                }
            }
        evaluations += evals;
    });
    out.evaluations = evaluations;
    return out;
}

/// The fast path for a compiled scene: the same images as render(program, camera, s), bit for
/// bit, but rays are marched 48 at a time in structure-of-arrays form (packets of neighbouring
/// pixels), the program is evaluated on arrays the compiler vectorises, and the shading's
/// normals and colours are computed in packets too. Tiles on all cores, as render().
TraceImages render_packets(const Program& program, const Camera& camera, const TraceSettings& s);
/// render_packets into `out`, reusing its images when they already have the right size: a frame
/// loop (the window, a benchmark) then allocates nothing per frame. Every pixel is written.
void render_packets_into(const Program& program, const Camera& camera, const TraceSettings& s,
                         TraceImages& out);

}  // namespace kit
