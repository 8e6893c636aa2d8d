// GLSL-like maths for the kit and the labs: GLM types and functions under their shader names.
// Include this, never <glm/...> directly, so every file spells vectors the same way.
#pragma once

#ifndef GLM_FORCE_CTOR_INIT
#define GLM_FORCE_CTOR_INIT  // GLM 0.9.9 leaves `vec3 v;` uninitialised without it
#endif
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

#include <cmath>
#include <ostream>

namespace kit {

using glm::dvec2;
using glm::dvec3;
using glm::ivec2;
using glm::ivec3;
using glm::mat2;
using glm::mat3;
using glm::mat4;
using glm::vec2;
using glm::vec3;
using glm::vec4;

using glm::abs;
using glm::clamp;
using glm::cross;
using glm::dot;
using glm::fract;
using glm::length;
using glm::max;
using glm::min;
using glm::mix;
using glm::normalize;
using glm::radians;
using glm::reflect;
using glm::round;
using glm::sign;
using glm::smoothstep;
using glm::step;
using glm::transpose;

/// The two-component swizzles the SDF formulas use, without GLM_FORCE_SWIZZLE's traps.
inline vec2 xy(vec3 p) { return {p.x, p.y}; }
inline vec2 xz(vec3 p) { return {p.x, p.z}; }
inline vec2 yz(vec3 p) { return {p.y, p.z}; }

/// The largest component, as in `max(a.x, max(a.y, a.z))`.
inline float max_component(vec3 v) { return glm::max(v.x, glm::max(v.y, v.z)); }

/// True when every component is a finite number (no NaN, no Inf).
inline bool all_finite(vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace kit

namespace glm {
/// Vectors print as (x, y, z) in test failures and messages.
inline std::ostream& operator<<(std::ostream& os, vec2 v) {
    return os << '(' << v.x << ", " << v.y << ')';
}
inline std::ostream& operator<<(std::ostream& os, vec3 v) {
    return os << '(' << v.x << ", " << v.y << ", " << v.z << ')';
}
inline std::ostream& operator<<(std::ostream& os, dvec3 v) {
    return os << '(' << v.x << ", " << v.y << ", " << v.z << ')';
}
}  // namespace glm
