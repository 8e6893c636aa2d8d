// Lab 01 — SDF modeling. Reference solution.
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

float sdSphere(vec3 p, float r) { return length(p) - r; }

float sdBox(vec3 p, vec3 b) {
    vec3 q = abs(p) - b;  // per axis: how far outside each slab (negative inside)
    return length(max(q, 0.0f)) + min(max(q.x, max(q.y, q.z)), 0.0f);
}

float sdTorus(vec3 p, vec2 t) {
    vec2 q(length(xz(p)) - t.x, p.y);  // into the plane of the tube's cross-section
    return length(q) - t.y;
}

float sdCylinder(vec3 p, float r, float h) {
    vec2 d = abs(vec2(length(xz(p)), p.y)) - vec2(r, h);  // a 2D box in (radius, height)
    return min(max(d.x, d.y), 0.0f) + length(max(d, 0.0f));
}

// ---------------------------------------------------------------------------------------------
// 2. CSG (lab01.t2)
// ---------------------------------------------------------------------------------------------

float opUnion(float a, float b) { return min(a, b); }

float opIntersection(float a, float b) { return max(a, b); }

float opSubtraction(float a, float b) { return max(a, -b); }

// ---------------------------------------------------------------------------------------------
// 3. Transforms (lab01.t3): move the point, not the shape
// ---------------------------------------------------------------------------------------------

vec3 opRigid(vec3 p, mat3 R, vec3 t) {
    return transpose(R) * (p - t);  // the inverse of a rotation is its transpose
}

float opScale(vec3 p, float s, const Sdf& sdf) {
    if (!(s > 0.0f)) throw std::invalid_argument("opScale: the scale s must be > 0");
    return sdf(p / s) * s;  // distances in object space are s times too short
}

vec3 opRepeat(vec3 p, vec3 c) {
    if (!(c.x > 0.0f && c.y > 0.0f && c.z > 0.0f))
        throw std::invalid_argument("opRepeat: every component of the period c must be > 0");
    return p - c * round(p / c);
}

// ---------------------------------------------------------------------------------------------
// 4. Smooth union (lab01.t4)
// ---------------------------------------------------------------------------------------------

float opSmoothUnion(float a, float b, float k) {
    if (!(k > 0.0f)) return min(a, b);  // no blend (and no division by zero)
    float h = max(k - abs(a - b), 0.0f) / k;
    return min(a, b) - h * h * k * 0.25f;
}

}  // namespace lab01
