// Lab 02 — ray marching. Reference solution.
//
// Goals: march a ray through a distance field with fixed steps and with sphere tracing, count
// what each costs (SDF evaluations), and stop every ray for a reason you can name.
// Tasks: lab02.t1 fixed steps, lab02.t2 sphere tracing; optional lab02.x1 over-relaxation,
// lab02.x2 an epsilon that grows with distance.
// Run:  ./labkit build && build/student/bin/lab02-ray-marching      (window; H for help)
// Test: ./labkit grade lab02
#include "lab02.hpp"

#include "kit/task.hpp"

#include <cmath>
#include <stdexcept>

namespace lab02 {

// ---------------------------------------------------------------------------------------------
// 1. Fixed steps (lab02.t1)
// ---------------------------------------------------------------------------------------------

RayResult fixed_step_march(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    if (!(s.dt > 0.0f) || !std::isfinite(s.dt))
        throw std::invalid_argument("fixed_step_march: dt must be a finite number > 0");
    float t = 0.0f;
    for (int i = 0; i < s.max_steps; ++i) {
        float d = sdf(ray.at(t));
        if (std::isnan(d)) return {t, i + 1, StopReason::bad_value};
        if (d <= 0.0f) return {t, i + 1, StopReason::hit};
        t = float(i + 1) * s.dt;  // i * dt, not t += dt: no rounding error piles up
        if (t >= s.t_max) return {t, i + 1, StopReason::miss};
    }
    return {t, s.max_steps, StopReason::budget};
}

// ---------------------------------------------------------------------------------------------
// 2. Sphere tracing (lab02.t2)
// ---------------------------------------------------------------------------------------------

RayResult sphere_trace(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    if (!(s.lipschitz > 0.0f) || !std::isfinite(s.lipschitz))
        throw std::invalid_argument("sphere_trace: lipschitz must be a finite number > 0");
    float t = 0.0f;
    for (int i = 0; i < s.max_steps; ++i) {
        float d = sdf(ray.at(t));
        if (std::isnan(d)) return {t, i + 1, StopReason::bad_value};
        if (d < s.epsilon) return {t, i + 1, StopReason::hit};
        t += d / s.lipschitz;  // nothing is closer than d: the step is safe
        if (t >= s.t_max) return {t, i + 1, StopReason::miss};
    }
    return {t, s.max_steps, StopReason::budget};
}

// ---------------------------------------------------------------------------------------------
// 3. Over-relaxation (lab02.x1)
// ---------------------------------------------------------------------------------------------

RayResult sphere_trace_relaxed(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    if (!(s.omega >= 1.0f && s.omega < 2.0f))
        throw std::invalid_argument("sphere_trace_relaxed: omega must be in [1, 2)");
    if (!(s.lipschitz > 0.0f) || !std::isfinite(s.lipschitz))
        throw std::invalid_argument("sphere_trace_relaxed: lipschitz must be a finite number > 0");
    float omega = s.omega, t = 0.0f, prev_t = 0.0f, prev_d = 0.0f;
    for (int i = 0; i < s.max_steps; ++i) {
        float d = sdf(ray.at(t)) / s.lipschitz;
        if (std::isnan(d)) return {t, i + 1, StopReason::bad_value};
        if (omega > 1.0f && std::abs(d) + prev_d < t - prev_t) {
            t = prev_t + prev_d;  // the spheres do not overlap: back to the last safe step
            omega = 1.0f;         // and plain sphere tracing from here on
            continue;
        }
        if (d < s.epsilon) return {t, i + 1, StopReason::hit};
        prev_t = t, prev_d = d;
        t += omega * d;
        if (t >= s.t_max) return {t, i + 1, StopReason::miss};
    }
    return {t, s.max_steps, StopReason::budget};
}

// ---------------------------------------------------------------------------------------------
// 4. An epsilon that grows with distance (lab02.x2)
// ---------------------------------------------------------------------------------------------

RayResult sphere_trace_footprint(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    if (!(s.lipschitz > 0.0f) || !std::isfinite(s.lipschitz))
        throw std::invalid_argument(
            "sphere_trace_footprint: lipschitz must be a finite number > 0");
    float t = 0.0f;
    for (int i = 0; i < s.max_steps; ++i) {
        float d = sdf(ray.at(t));
        if (std::isnan(d)) return {t, i + 1, StopReason::bad_value};
        if (d < std::max(s.epsilon, s.pixel_angle * t)) return {t, i + 1, StopReason::hit};
        t += d / s.lipschitz;
        if (t >= s.t_max) return {t, i + 1, StopReason::miss};
    }
    return {t, s.max_steps, StopReason::budget};
}

}  // namespace lab02
