// The engine's own signed distance functions and operators (Inigo Quilez's names, centred at the
// origin, y up). Each says whether it is an exact distance or only a bound. The labs' reference:
// lab programs run these beside the student's versions. Defined in the reference part of the
// engine (src/kit/reference/), which the student kit ships compiled.
#pragma once

#include "kit/math.hpp"

namespace kit::sdf {

// --- primitives ------------------------------------------------------------------------------
float sdSphere(vec3 p, float r);             ///< exact
float sdBox(vec3 p, vec3 b);                 ///< exact; b = half-extents
float sdTorus(vec3 p, vec2 t);               ///< exact; t = (major radius R, tube radius r), axis y
float sdCylinder(vec3 p, float r, float h);  ///< exact; capped, axis y, half-height h
float sdPlane(vec3 p, vec3 n, float h);      ///< exact for unit n

// --- CSG ---------------------------------------------------------------------------------------
float opUnion(float a, float b);         ///< exact outside, bound inside
float opIntersection(float a, float b);  ///< bound
float opSubtraction(float a, float b);   ///< bound; a minus b

/// Polynomial smooth minimum (IQ's quadratic form), blend width k in distance units; a bound.
/// k <= 0 (or NaN) means no blend: plain min, never a division by zero.
float opSmoothUnion(float a, float b, float k);

// --- transforms of the point (the distance is evaluated at the transformed point) --------------
/// Repetition: the cell of p for a period c (per axis) in [-c/2, c/2]; c = 0 is an error.
vec3 opRepeat(vec3 p, vec3 c);

}  // namespace kit::sdf
