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
    // TODO(lab01.t1): the exact signed distance from p to the sphere of radius r centred at the
    // origin: negative inside, 0 on the surface. r = 0 is a point. Slide "1. Primitives".
    not_implemented("lab01.t1");
}

float sdBox(vec3 p, vec3 b) {
    // TODO(lab01.t1): the exact signed distance to the box with half-extents b (b >= 0; b = 0 is
    // a point): outside, to the nearest point of the box, corners and edges included; inside,
    // minus the distance to the nearest face. Slide "1. Primitives".
    not_implemented("lab01.t1");
}

float sdTorus(vec3 p, vec2 t) {
    // TODO(lab01.t1): the exact signed distance to the ring around the y axis with major radius
    // t.x and tube radius t.y (t.y = 0: a circle). Slide "1. Primitives: reduce to 2D".
    not_implemented("lab01.t1");
}

float sdCylinder(vec3 p, float r, float h) {
    // TODO(lab01.t1): the exact signed distance to the capped cylinder around the y axis with
    // radius r, from y = -h to y = h, near its rims too. Slide "1. Primitives: reduce to 2D".
    not_implemented("lab01.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. CSG (lab01.t2)
// ---------------------------------------------------------------------------------------------

float opUnion(float a, float b) {
    // TODO(lab01.t2): from the distances a and b of two shapes, the union: inside where either
    // is inside; exact outside, a bound inside. Slide "2. CSG".
    not_implemented("lab01.t2");
}

float opIntersection(float a, float b) {
    // TODO(lab01.t2): the intersection: inside where both are inside; a bound.
    // Slide "2. CSG".
    not_implemented("lab01.t2");
}

float opSubtraction(float a, float b) {
    // TODO(lab01.t2): a with b cut away: inside where a is inside and b is not; a bound.
    // Slide "2. CSG" (subtraction is an intersection with something).
    not_implemented("lab01.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. Transforms (lab01.t3): move the point, not the shape
// ---------------------------------------------------------------------------------------------

vec3 opRigid(vec3 p, mat3 R, vec3 t) {
    // TODO(lab01.t3): the object-space point of the world point p, for a shape placed by
    // world = R * object + t (R a rotation). Slide "3. Transforms: move the point, not the shape".
    not_implemented("lab01.t3");
}

float opScale(vec3 p, float s, const Sdf& sdf) {
    // TODO(lab01.t3): the exact distance, in world units, to the shape `sdf` scaled by s about
    // the origin. s <= 0 (or NaN) has no inverse: throw std::invalid_argument naming s.
    // Slide "3. Transforms: scale".
    not_implemented("lab01.t3");
}

vec3 opRepeat(vec3 p, vec3 c) {
    // TODO(lab01.t3): p moved into its repetition cell, each component in [-c/2, c/2], so a
    // shape evaluated there repeats every c. A component of c that is not > 0 (NaN too):
    // throw std::invalid_argument naming c. Slide "3. Transforms: repetition".
    not_implemented("lab01.t3");
}

// ---------------------------------------------------------------------------------------------
// 4. Smooth union (lab01.t4)
// ---------------------------------------------------------------------------------------------

float opSmoothUnion(float a, float b, float k) {
    // TODO(lab01.t4): the union of a and b with a blend of width k (distance units): min(a, b)
    // where |a - b| >= k, below it where they are closer, continuous and smooth across; a bound.
    // k <= 0 (or NaN): the plain min, never a division by zero. Slide "4. Smooth union".
    not_implemented("lab01.t4");
}

}  // namespace lab01
