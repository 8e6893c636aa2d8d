// Lab 03 — gradient normals: what each task's function must do. You fill them in, in lab03.cpp.
// The normal of an implicit surface f = 0 is grad f / |grad f|; here it is estimated from a few
// evaluations of f with a step h. Each function returns a unit vector, or "no direction".
#pragma once

#include "kit/math.hpp"

#include <functional>
#include <optional>

namespace lab03 {

using namespace kit;  // vec3, length, normalize, ... spelled as in GLSL (kit/math.hpp)

/// A field of a point: a distance, a bound, or any smooth function whose zero set is a surface.
using Sdf = std::function<float(vec3)>;

/// A unit normal, or std::nullopt when there is no direction: the estimated gradient is zero
/// or not finite (NaN, Inf). Never a vector with a NaN in it.
using Normal = std::optional<vec3>;

// Every function takes the step h (scene units): a finite number > 0, else it throws
// std::invalid_argument naming h. Each evaluates f exactly as often as said (tests count).

// --- lab03.t1 central differences --------------------------------------------------------------
/// Samples f at p + h e_i and p - h e_i for i = x, y, z (6 evaluations); returns the unit
/// vector along the central-difference gradient.
Normal normal_central(const Sdf& f, vec3 p, float h);

// --- lab03.t2 forward differences --------------------------------------------------------------
/// Samples f at p and at p + h e_i for i = x, y, z (4 evaluations: f(p) once); returns the
/// unit vector along the forward-difference gradient.
Normal normal_forward(const Sdf& f, vec3 p, float h);

// --- lab03.x1 (optional) the tetrahedron technique ---------------------------------------------
/// g = sum over the corners k of a tetrahedron, k in {(1,-1,-1), (-1,-1,1), (-1,1,-1), (1,1,1)},
/// of k f(p + h k) (4 evaluations, no axis treated first); returns the unit vector along g.
Normal normal_tetrahedron(const Sdf& f, vec3 p, float h);

}  // namespace lab03
