// Lab 03 — gradient normals. Your file: fill in the tasks below, in order.
//
// Goals: estimate the normal grad f / |grad f| of an implicit surface from a few evaluations of
// f; see how the step h trades truncation error (h too large) against rounding error (h too
// small); never return a NaN: say "no direction" (std::nullopt) instead.
// Tasks: lab03.t1 central differences, lab03.t2 forward differences, lab03.x1 (optional)
// the tetrahedron technique.
// Run:  ./labkit build && build/student/bin/lab03-gradient-normals      (window; H for help)
// Test: ./labkit grade lab03
#include "lab03.hpp"

#include "kit/task.hpp"

#include <cmath>
#include <stdexcept>

namespace lab03 {

// ---------------------------------------------------------------------------------------------
// 1. Central differences (lab03.t1): error O(h^2), 6 evaluations
// ---------------------------------------------------------------------------------------------

Normal normal_central(const Sdf& f, vec3 p, float h) {
    if (!(h > 0.0f) || !std::isfinite(h))
        throw std::invalid_argument("normal_central: the step h must be a finite number > 0");
    vec3 g(0.0f);
    for (int i = 0; i < 3; ++i) {  // x, y, z in turn
        vec3 e(0.0f);
        e[i] = h;
        float ahead = f(p + e), behind = f(p - e);
        g[i] = ahead - behind;
    }
    float len = length(g);
    if (!(len > 0.0f) || !std::isfinite(len)) return std::nullopt;  // no direction
    return g / len;
}

// ---------------------------------------------------------------------------------------------
// 2. Forward differences (lab03.t2): error O(h), 4 evaluations
// ---------------------------------------------------------------------------------------------

Normal normal_forward(const Sdf& f, vec3 p, float h) {
    if (!(h > 0.0f) || !std::isfinite(h))
        throw std::invalid_argument("normal_forward: the step h must be a finite number > 0");
    float f0 = f(p);
    vec3 g(0.0f);
    for (int i = 0; i < 3; ++i) {
        vec3 e(0.0f);
        e[i] = h;
        g[i] = f(p + e) - f0;
    }
    float len = length(g);
    if (!(len > 0.0f) || !std::isfinite(len)) return std::nullopt;
    return g / len;
}

// ---------------------------------------------------------------------------------------------
// 3. The tetrahedron technique (lab03.x1, optional): error O(h), no axis favoured, 4 evaluations
// ---------------------------------------------------------------------------------------------

Normal normal_tetrahedron(const Sdf& f, vec3 p, float h) {
    if (!(h > 0.0f) || !std::isfinite(h))
        throw std::invalid_argument("normal_tetrahedron: the step h must be a finite number > 0");
    const vec2 k(1.0f, -1.0f);
    vec3 a(k.x, k.y, k.y), b(k.y, k.y, k.x), c(k.y, k.x, k.y), d(k.x, k.x, k.x);
    vec3 g(0.0f);
    for (vec3 corner : {a, b, c, d}) g += corner * f(p + corner * h);
    float len = length(g);
    if (!(len > 0.0f) || !std::isfinite(len)) return std::nullopt;
    return g / len;
}

}  // namespace lab03
