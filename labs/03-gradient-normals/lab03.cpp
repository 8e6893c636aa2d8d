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
    // TODO(lab03.t1): the unit normal at p from central differences, one pair of samples a
    // step h either side of p along each axis: exactly 6 evaluations of f. A step h that is not
    // a finite number > 0: std::invalid_argument naming h. No direction (a zero, NaN or Inf
    // gradient): std::nullopt, never a NaN. Slides: "1. Central differences (lab03.t1)".
    not_implemented("lab03.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. Forward differences (lab03.t2): error O(h), 4 evaluations
// ---------------------------------------------------------------------------------------------

Normal normal_forward(const Sdf& f, vec3 p, float h) {
    // TODO(lab03.t2): as t1, but each axis compares a step forward with p itself: exactly 4
    // evaluations of f (f(p) only once). The same guards: h, and no direction -> std::nullopt.
    // Slides: "2. Forward differences (lab03.t2)".
    not_implemented("lab03.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. The tetrahedron technique (lab03.x1, optional): error O(h), no axis favoured, 4 evaluations
// ---------------------------------------------------------------------------------------------

Normal normal_tetrahedron(const Sdf& f, vec3 p, float h) {
    // TODO(lab03.x1): the normal from the four corners of a tetrahedron (lab03.hpp lists
    // them), each sampled once at p + h k: exactly 4 evaluations, no axis treated first. The
    // same guards as t1. Slides: "3. The tetrahedron (lab03.x1, optional)".
    not_implemented("lab03.x1");
}

}  // namespace lab03
