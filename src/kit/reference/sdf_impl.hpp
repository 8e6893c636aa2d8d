// The engine's own signed distance functions and operators (Inigo Quilez's names and formulas,
// centred at the origin, y up), inline for the evaluators of the reference part (kit/scene.hpp's
// Program, the packet tracer). The public kit/sdf.hpp declares the same functions; the
// reference part defines them from these (reference/sdf.cpp). Lab 01's answers: not shipped
// in source in the student kit.
#pragma once

#include "kit/math.hpp"

namespace kit::sdf_impl {

// --- primitives ------------------------------------------------------------------------------
inline float sdSphere(vec3 p, float r) { return length(p) - r; }  // exact

inline float sdBox(vec3 p, vec3 b) {  // exact
    vec3 q = abs(p) - b;
    return length(max(q, 0.0f)) + min(max_component(q), 0.0f);
}

inline float sdTorus(vec3 p, vec2 t) {  // exact; t = (major radius R, tube radius r), axis y
    vec2 q(length(xz(p)) - t.x, p.y);
    return length(q) - t.y;
}

inline float sdCylinder(vec3 p, float r, float h) {  // exact; capped, axis y, half-height h
    vec2 d = abs(vec2(length(xz(p)), p.y)) - vec2(r, h);
    return min(max(d.x, d.y), 0.0f) + length(max(d, 0.0f));
}

inline float sdPlane(vec3 p, vec3 n, float h) { return dot(p, n) + h; }  // exact for unit n

// --- CSG ---------------------------------------------------------------------------------------
inline float opUnion(float a, float b) { return min(a, b); }         // exact outside, bound inside
inline float opIntersection(float a, float b) { return max(a, b); }  // bound
inline float opSubtraction(float a, float b) { return max(a, -b); }  // bound; a minus b

/// Polynomial smooth minimum (IQ's quadratic form), blend width k in distance units.
/// k <= 0 (or NaN) means no blend: plain min, never a division by zero.
inline float opSmoothUnion(float a, float b, float k) {  // bound
    if (!(k > 0.0f)) return min(a, b);
    float h = max(k - std::abs(a - b), 0.0f) / k;
    return min(a, b) - h * h * k * 0.25f;
}

// --- transforms of the point (the distance is evaluated at the transformed point) --------------
/// Repetition: the cell of p for a period c (per axis) in [-c/2, c/2]; c = 0 is an error.
inline vec3 opRepeat(vec3 p, vec3 c) { return p - c * glm::round(p / c); }

}  // namespace kit::sdf_impl
