// Lab 02 — ray marching. Your file: fill in the tasks below, in order.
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
    // TODO(lab02.t1): throw std::invalid_argument unless dt is finite and > 0. Then for
    // i = 0 .. max_steps-1: d = sdf(ray.at(t)); NaN -> bad_value; d <= 0 -> hit; else
    // t = (i + 1) * dt (multiply, do not add: no rounding piles up); t >= t_max -> miss.
    // After the loop: budget. steps = the number of evaluations.
    not_implemented("lab02.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. Sphere tracing (lab02.t2)
// ---------------------------------------------------------------------------------------------

RayResult sphere_trace(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    // TODO(lab02.t2): like fixed steps, but the hit test is d < epsilon and the step is the
    // distance itself, t += d / lipschitz (throw std::invalid_argument unless lipschitz is
    // finite and > 0). Check NaN first: every comparison with NaN is false.
    not_implemented("lab02.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. Over-relaxation (lab02.x1)
// ---------------------------------------------------------------------------------------------

RayResult sphere_trace_relaxed(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    // TODO(lab02.x1): step omega * d (omega in [1, 2), else std::invalid_argument). Keep the
    // previous point (prev_t, prev_d). If omega > 1 and |d| + prev_d < t - prev_t the two
    // spheres leave a gap: set t = prev_t + prev_d, omega = 1, and evaluate again.
    not_implemented("lab02.x1");
}

// ---------------------------------------------------------------------------------------------
// 4. An epsilon that grows with distance (lab02.x2)
// ---------------------------------------------------------------------------------------------

RayResult sphere_trace_footprint(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    // TODO(lab02.x2): sphere tracing with the hit test d < max(epsilon, pixel_angle * t).
    not_implemented("lab02.x2");
}

}  // namespace lab02
