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
    // TODO(lab03.t1): h must be finite and > 0, else throw std::invalid_argument naming h.
    // g = (f(p + h ex) - f(p - h ex), ... for y and z): 6 evaluations. No need to divide by 2h:
    // only the direction is wanted. A zero or non-finite |g| has no direction: std::nullopt.
    not_implemented("lab03.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. Forward differences (lab03.t2): error O(h), 4 evaluations
// ---------------------------------------------------------------------------------------------

Normal normal_forward(const Sdf& f, vec3 p, float h) {
    // TODO(lab03.t2): as t1, but g_i = f(p + h e_i) - f(p), with f(p) evaluated once:
    // 4 evaluations. Guard h, and return std::nullopt for a zero or non-finite gradient.
    not_implemented("lab03.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. The tetrahedron technique (lab03.x1, optional): error O(h), no axis favoured, 4 evaluations
// ---------------------------------------------------------------------------------------------

Normal normal_tetrahedron(const Sdf& f, vec3 p, float h) {
    // TODO(lab03.x1): k = vec2(1, -1); sum k.xyy f(p + k.xyy h) + k.yyx f(p + k.yyx h)
    // + k.yxy f(...) + k.xxx f(...): 4 evaluations, every axis treated alike. Guard as before.
    not_implemented("lab03.x1");
}

}  // namespace lab03
