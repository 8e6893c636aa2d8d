// Lab 02 — ray marching: what each task's function must do. You fill them in, in lab02.cpp.
// Every marcher walks one ray through a distance field and says where it stopped, after how
// many SDF evaluations, and why (kit::RayResult, kit::StopReason, from kit/trace.hpp).
#pragma once

#include "kit/trace.hpp"

#include <functional>

namespace lab02 {

using namespace kit;  // vec3, length, Ray, RayResult, StopReason, ... (kit/math.hpp, kit/trace.hpp)

/// A distance field: a point in, a distance (or a bound on it) out.
using Sdf = std::function<float(vec3)>;

/// The knobs of every marcher. Each function reads the ones it needs.
struct MarchSettings {
    float t_max = 100.0f;    ///< miss once t >= t_max (scene units)
    int max_steps = 255;     ///< the step budget: at most this many SDF evaluations
    float dt = 0.05f;        ///< fixed steps: the step length (finite, > 0)
    float epsilon = 1e-4f;   ///< sphere tracing: a hit when d < epsilon (scene units)
    float lipschitz = 1.0f;  ///< sphere tracing: step d / lipschitz, for a field with |grad f| <= L
    float omega = 1.6f;      ///< over-relaxation (x1): step omega * d, 1 <= omega < 2
    float pixel_angle = 0.0f;  ///< footprint (x2): a pixel seen from t is t * pixel_angle wide
};

// Every marcher starts at t = 0, evaluates d = sdf(ray.at(t)) and counts each evaluation in
// `steps`. It returns {t, steps, reason}:
//   hit        the surface was found at t (t is where the last evaluation was)
//   miss       t reached t_max
//   budget     max_steps evaluations were spent (max_steps = 0: no evaluation at all, t = 0)
//   bad_value  d was NaN (t is where it happened)
// A d of +infinity is "nothing there": the step takes t past t_max, a miss.

// --- lab02.t1 fixed steps --------------------------------------------------------------------
/// Samples t = 0, dt, 2 dt, ...: a hit at the first sample where d <= 0, so for a ray that
/// crosses the surface once, t - dt < t_true <= t. Throws std::invalid_argument naming dt when
/// dt is not a finite number > 0.
RayResult fixed_step_march(const Sdf& sdf, const Ray& ray, const MarchSettings& s);

// --- lab02.t2 sphere tracing -----------------------------------------------------------------
/// Steps by the distance itself, t += d / lipschitz: a hit when d < epsilon. On an exact (or
/// bound) field the step never crosses the surface. Throws std::invalid_argument naming
/// lipschitz when it is not a finite number > 0.
RayResult sphere_trace(const Sdf& sdf, const Ray& ray, const MarchSettings& s);

// --- lab02.x1 over-relaxed sphere tracing (optional) ---------------------------------------
/// Steps omega * d (Keinert et al. 2014). When the sphere of the new point and that of the
/// previous point do not overlap (|d| + d_prev < the step just taken), the step may have jumped
/// over the surface: go back to the previous point, step d_prev from there, and continue with
/// omega = 1. Same stop rules as sphere_trace; throws std::invalid_argument naming omega when it
/// is outside [1, 2).
RayResult sphere_trace_relaxed(const Sdf& sdf, const Ray& ray, const MarchSettings& s);

// --- lab02.x2 an epsilon that grows with distance (optional) -------------------------------
/// Sphere tracing whose hit test is d < max(epsilon, pixel_angle * t): far away, a pixel covers
/// more than epsilon, and refining below its footprint only costs steps.
RayResult sphere_trace_footprint(const Sdf& sdf, const Ray& ray, const MarchSettings& s);

}  // namespace lab02
