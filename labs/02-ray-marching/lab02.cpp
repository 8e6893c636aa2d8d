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
    // TODO(lab02.t1): sample the ray at t = 0, dt, 2 dt, ... and return {t, steps, reason} as
    // lab02.hpp says: hit at the first sample with d <= 0; bad_value for a NaN d; miss once t
    // reaches t_max; budget after max_steps evaluations. The k-th sample lies at k * dt even
    // after thousands of steps. dt not a finite number > 0: std::invalid_argument naming dt.
    // Slide "1. Fixed steps (lab02.t1)".
    not_implemented("lab02.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. Sphere tracing (lab02.t2)
// ---------------------------------------------------------------------------------------------

RayResult sphere_trace(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    // TODO(lab02.t2): step by what the field promises is empty (d, over lipschitz) and return
    // {t, steps, reason}: hit when d < epsilon; bad_value for a NaN d (no comparison with NaN
    // is ever true); miss once t reaches t_max; budget after max_steps evaluations. lipschitz
    // not a finite number > 0: std::invalid_argument naming lipschitz.
    // Slide "2. Sphere tracing (lab02.t2)".
    not_implemented("lab02.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. Over-relaxation (lab02.x1)
// ---------------------------------------------------------------------------------------------

RayResult sphere_trace_relaxed(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    // TODO(lab02.x1): over-relaxed steps with the fall-back rule of lab02.hpp (Keinert et al.
    // 2014): never report a hit beyond the first surface. Same stop rules as sphere_trace;
    // omega outside [1, 2): std::invalid_argument naming omega. Slide "Optional: lab02.x1".
    not_implemented("lab02.x1");
}

// ---------------------------------------------------------------------------------------------
// 4. An epsilon that grows with distance (lab02.x2)
// ---------------------------------------------------------------------------------------------

RayResult sphere_trace_footprint(const Sdf& sdf, const Ray& ray, const MarchSettings& s) {
    // TODO(lab02.x2): sphere tracing whose hit tolerance is the larger of epsilon and the
    // pixel's footprint at t (lab02.hpp). Same stop rules and guards as sphere_trace.
    // Slide "Optional: lab02.x2".
    not_implemented("lab02.x2");
}

}  // namespace lab02
