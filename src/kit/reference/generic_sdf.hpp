// The engine's SDF formulas (kit/sdf.hpp) for any point type: vec3, dvec3, DualVec3 (kit/
// gradient.hpp), for the exact gradient and the double evaluation of a Program. Reference part:
// not shipped in source in the student kit.
#pragma once

#include "kit/gradient.hpp"

namespace kit {

namespace generic {
template <class P, class B> auto sdSphere(const P& p, B r) { return length(p) - r; }  // exact
template <class P, class B> auto sdBox(const P& p, glm::vec<3, B> b) {                // exact
    P q = abs(p) - b;
    return length(max(q, B(0))) + min(max_component(q), B(0));
}
template <class P, class B> auto sdTorus(const P& p, glm::vec<2, B> t) {  // exact
    auto q = make_vec2(length(xz(p)) - t.x, p.y);
    return length(q) - t.y;
}
template <class P, class B> auto sdCylinder(const P& p, B r, B h) {  // exact
    auto d = abs(make_vec2(length(xz(p)), p.y)) - glm::vec<2, B>(r, h);
    return min(max(d.x, d.y), B(0)) + length(max(d, B(0)));
}
template <class P, class B> auto sdPlane(const P& p, glm::vec<3, B> n, B h) {
    return dot(p, n) + h;
}
/// The polynomial smooth min, written so that its derivative is exact at a == b too: with
/// lo <= hi, h = max(k - (hi - lo), 0) / k has no kink inside the blend.
template <class T, class B> T opSmoothUnion(const T& a, const T& b, B k) {  // bound
    if (!(k > B(0))) return min(a, b);
    const T& lo = b < a ? b : a;
    const T& hi = b < a ? a : b;
    T h = max(T(k) - (hi - lo), T(B(0))) / T(k);
    return lo - h * h * T(k * B(0.25));
}
template <class P, class B> P opRepeat(const P& p, glm::vec<3, B> c) {
    return p - c * round(p / c);
}
}  // namespace generic

}  // namespace kit
