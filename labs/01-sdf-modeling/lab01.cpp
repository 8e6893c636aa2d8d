// Lab 01 — SDF modeling. Your file: fill in the tasks below, in order.
//
// Goals: write the distance functions of four primitives, combine them with CSG, place them
// with transforms, and blend them smoothly, knowing which results are exact distances and
// which are only bounds.
// Tasks: lab01.t1 primitives, lab01.t2 CSG, lab01.t3 transforms, lab01.t4 smooth union.
// Run:  ./labkit build && build/student/bin/lab01-sdf-modeling      (window; H for help)
// Test: ./labkit grade lab01
#include "lab01.hpp"

#include "kit/task.hpp"

#include <stdexcept>

namespace lab01 {

// ---------------------------------------------------------------------------------------------
// 1. Primitives (lab01.t1)
// ---------------------------------------------------------------------------------------------

float sdSphere(vec3 p, float r) {
    // TODO(lab01.t1): the distance from p to the sphere: how far p is from the centre, minus r.
    not_implemented("lab01.t1");
}

float sdBox(vec3 p, vec3 b) {
    // TODO(lab01.t1): fold p into the positive octant (abs), measure q = |p| - b per axis;
    // outside: the length of the positive part of q; inside: the largest (least negative) q.
    not_implemented("lab01.t1");
}

float sdTorus(vec3 p, vec2 t) {
    // TODO(lab01.t1): in the plane through the y axis and p, the tube is a circle of radius
    // t.y centred t.x from the axis: q = (length(xz(p)) - t.x, p.y), then a 2D circle.
    not_implemented("lab01.t1");
}

float sdCylinder(vec3 p, float r, float h) {
    // TODO(lab01.t1): like sdBox, but in 2D (distance from the axis, height):
    // d = abs(vec2(length(xz(p)), p.y)) - vec2(r, h).
    not_implemented("lab01.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. CSG (lab01.t2)
// ---------------------------------------------------------------------------------------------

float opUnion(float a, float b) {
    // TODO(lab01.t2): inside either shape.
    not_implemented("lab01.t2");
}

float opIntersection(float a, float b) {
    // TODO(lab01.t2): inside both shapes.
    not_implemented("lab01.t2");
}

float opSubtraction(float a, float b) {
    // TODO(lab01.t2): inside a and outside b (what is outside b has -b inside).
    not_implemented("lab01.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. Transforms (lab01.t3): move the point, not the shape
// ---------------------------------------------------------------------------------------------

vec3 opRigid(vec3 p, mat3 R, vec3 t) {
    // TODO(lab01.t3): undo world = R * object + t. The inverse of a rotation is its transpose.
    not_implemented("lab01.t3");
}

float opScale(vec3 p, float s, const Sdf& sdf) {
    // TODO(lab01.t3): evaluate the shape at p / s and scale the distance back by s.
    // s <= 0 has no inverse: throw std::invalid_argument saying so.
    not_implemented("lab01.t3");
}

vec3 opRepeat(vec3 p, vec3 c) {
    // TODO(lab01.t3): p minus the centre of its cell, c * round(p / c).
    // A period of 0 divides by zero: throw std::invalid_argument for any component <= 0.
    not_implemented("lab01.t3");
}

// ---------------------------------------------------------------------------------------------
// 4. Smooth union (lab01.t4)
// ---------------------------------------------------------------------------------------------

float opSmoothUnion(float a, float b, float k) {
    // TODO(lab01.t4): h = max(k - |a - b|, 0) / k; the result is min(a, b) - h * h * k / 4.
    // k <= 0 means no blend at all: return the plain min (and never divide by zero).
    not_implemented("lab01.t4");
}

}  // namespace lab01
