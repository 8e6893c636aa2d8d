// kit/sdf.hpp's functions, out of line, from the inline formulas of the reference part.
#include "kit/sdf.hpp"

#include "kit/reference/sdf_impl.hpp"

namespace kit::sdf {

float sdSphere(vec3 p, float r) { return sdf_impl::sdSphere(p, r); }
float sdBox(vec3 p, vec3 b) { return sdf_impl::sdBox(p, b); }
float sdTorus(vec3 p, vec2 t) { return sdf_impl::sdTorus(p, t); }
float sdCylinder(vec3 p, float r, float h) { return sdf_impl::sdCylinder(p, r, h); }
float sdPlane(vec3 p, vec3 n, float h) { return sdf_impl::sdPlane(p, n, h); }
float opUnion(float a, float b) { return sdf_impl::opUnion(a, b); }
float opIntersection(float a, float b) { return sdf_impl::opIntersection(a, b); }
float opSubtraction(float a, float b) { return sdf_impl::opSubtraction(a, b); }
float opSmoothUnion(float a, float b, float k) { return sdf_impl::opSmoothUnion(a, b, k); }
vec3 opRepeat(vec3 p, vec3 c) { return sdf_impl::opRepeat(p, c); }

}  // namespace kit::sdf
