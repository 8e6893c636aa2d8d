// Lab 01 — SDF modeling: what each task's function must do. You fill them in, in lab01.cpp.
// Names follow Inigo Quilez's catalogue (sdBox, opUnion): first parameter p, shapes centred at
// the origin, y up. "exact" means the true signed distance; "bound" means never more than it.
#pragma once

#include "kit/math.hpp"

#include <functional>

namespace lab01 {

using namespace kit;  // vec3, length, max, ... spelled as in GLSL (kit/math.hpp)

/// A distance function of a point, for operators that take a shape.
using Sdf = std::function<float(vec3)>;

// --- lab01.t1 primitives ---------------------------------------------------------------------
float sdSphere(vec3 p, float r);             // exact: sphere of radius r
float sdBox(vec3 p, vec3 b);                 // exact: box of half-extents b
float sdTorus(vec3 p, vec2 t);               // exact: ring around y, t = (R, r)
float sdCylinder(vec3 p, float r, float h);  // exact: capped, axis y, radius r, half-height h

// --- lab01.t2 combining shapes (CSG) ------------------------------------------------------------
float opUnion(float a, float b);         // exact outside, bound inside
float opIntersection(float a, float b);  // bound
float opSubtraction(float a, float b);   // bound: a with b cut away

// --- lab01.t3 transforms -------------------------------------------------------------------
/// The object-space point of world point p, for a shape placed by world_from_object = (R, t):
/// world = R * object + t, R a rotation.
vec3 opRigid(vec3 p, mat3 R, vec3 t);  // exact (distances are kept)
/// The shape `sdf` scaled by s > 0 about the origin; throws std::invalid_argument for s <= 0.
float opScale(vec3 p, float s, const Sdf& sdf);  // exact
/// The point in the repetition cell of period c (> 0 per axis, else std::invalid_argument),
/// in [-c/2, c/2]: a shape evaluated there repeats every c.
vec3 opRepeat(vec3 p, vec3 c);  // exact while the shape fits in its cell

// --- lab01.t4 smooth blending ----------------------------------------------------------------
/// Polynomial smooth minimum of a and b with blend width k; k <= 0 means a plain min.
float opSmoothUnion(float a, float b, float k);  // bound

}  // namespace lab01
