// Exact gradients of any field by forward-mode automatic differentiation (dual numbers: a value
// and its 3 partials), through a compiled Program or any templated callable; finite differences.
//
// Sections: 1. Dual (a number and its gradient)  2. DualVec2 / DualVec3 (points of duals)
//           3. (the SDF formulas for any number type: the reference part's)  4. gradients of
//           callables
//           5. gradients and double evaluation of a Program  6. finite-difference normals, angles
//
// Why dual numbers: every SDF here is a composition of +, *, /, sqrt, min and max, so carrying
// (f, df/dx, df/dy, df/dz) through the same formulas gives the exact gradient (to rounding) in
// one evaluation. At a min/max kink the winning branch's gradient is taken (a one-sided
// derivative, what the surface's normal is on that side); the smooth union is differentiated
// exactly (it is C1, so at a == b its gradient is the average of the two). A zero-length vector
// has gradient 0 under length(): the centre of a sphere has no direction, never a NaN.
#pragma once

#include "kit/function_ref.hpp"
#include "kit/math.hpp"
#include "kit/scene.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <type_traits>

namespace kit {

// ---------------------------------------------------------------------------------------------
// 1. Dual: a number and its gradient with respect to the point (x, y, z)
// ---------------------------------------------------------------------------------------------

template <class S> struct Dual {
    using V = glm::vec<3, S>;
    S v = S(0);  ///< value
    V d{S(0)};   ///< gradient: (dv/dx, dv/dy, dv/dz)

    Dual() = default;
    Dual(S value) : v(value) {}  // NOLINT: a constant converts implicitly (zero gradient)
    Dual(S value, V grad) : v(value), d(grad) {}

    friend Dual operator+(const Dual& a, const Dual& b) { return {a.v + b.v, a.d + b.d}; }
    friend Dual operator-(const Dual& a, const Dual& b) { return {a.v - b.v, a.d - b.d}; }
    friend Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
    friend Dual operator*(const Dual& a, const Dual& b) {
        return {a.v * b.v, a.d * b.v + b.d * a.v};
    }
    friend Dual operator/(const Dual& a, const Dual& b) {
        return {a.v / b.v, (a.d * b.v - b.d * a.v) / (b.v * b.v)};
    }
    Dual& operator+=(const Dual& b) { return *this = *this + b; }
    Dual& operator-=(const Dual& b) { return *this = *this - b; }
    Dual& operator*=(const Dual& b) { return *this = *this * b; }
    Dual& operator/=(const Dual& b) { return *this = *this / b; }
    // Comparisons look at the value only (branches follow the value, as in the float code).
    friend bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
    friend bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
    friend bool operator<=(const Dual& a, const Dual& b) { return a.v <= b.v; }
    friend bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }

    /// sqrt; at 0 its slope is infinite: the gradient is taken as 0 there (no direction).
    friend Dual sqrt(const Dual& a) {
        S r = std::sqrt(a.v);
        return {r, r > S(0) ? a.d / (S(2) * r) : V(S(0))};
    }
    /// |a|, with the sign's gradient; at 0 the gradient is 0.
    friend Dual abs(const Dual& a) { return a.v > S(0) ? a : a.v < S(0) ? -a : Dual(S(0)); }
    /// The winning branch (ties: the first, as glm::min and glm::max do).
    friend Dual min(const Dual& a, const Dual& b) { return b.v < a.v ? b : a; }
    friend Dual max(const Dual& a, const Dual& b) { return a.v < b.v ? b : a; }
    friend Dual clamp(const Dual& a, const Dual& lo, const Dual& hi) { return min(max(a, lo), hi); }
    friend Dual exp(const Dual& a) {
        S e = std::exp(a.v);
        return {e, a.d * e};
    }
    friend Dual log(const Dual& a) { return {std::log(a.v), a.d / a.v}; }
    friend Dual sin(const Dual& a) { return {std::sin(a.v), a.d * std::cos(a.v)}; }
    friend Dual cos(const Dual& a) { return {std::cos(a.v), a.d * -std::sin(a.v)}; }
    friend Dual pow(const Dual& a, S e) {
        S pv = std::pow(a.v, e);
        return {pv, a.v != S(0) ? a.d * (e * pv / a.v) : V(S(0))};
    }
};
using Dual3 = Dual<float>;    ///< float value and gradient
using Dual3d = Dual<double>;  ///< double value and gradient

// ---------------------------------------------------------------------------------------------
// 2. Points of duals: what an SDF receives when its gradient is wanted
// ---------------------------------------------------------------------------------------------

template <class S> struct DualVec2 {
    using D = Dual<S>;
    using G = glm::vec<2, S>;
    D x, y;

    friend DualVec2 operator+(const DualVec2& a, const DualVec2& b) {
        return {a.x + b.x, a.y + b.y};
    }
    friend DualVec2 operator-(const DualVec2& a, const DualVec2& b) {
        return {a.x - b.x, a.y - b.y};
    }
    friend DualVec2 operator+(const DualVec2& a, G b) { return {a.x + b.x, a.y + b.y}; }
    friend DualVec2 operator-(const DualVec2& a, G b) { return {a.x - b.x, a.y - b.y}; }
    friend DualVec2 operator*(const DualVec2& a, S s) { return {a.x * s, a.y * s}; }
    friend DualVec2 operator/(const DualVec2& a, S s) { return {a.x / s, a.y / s}; }
    friend D dot(const DualVec2& a, const DualVec2& b) { return a.x * b.x + a.y * b.y; }
    friend D length(const DualVec2& a) { return sqrt(dot(a, a)); }
    friend DualVec2 abs(const DualVec2& a) { return {abs(a.x), abs(a.y)}; }
    friend DualVec2 max(const DualVec2& a, S s) { return {max(a.x, D(s)), max(a.y, D(s))}; }
    friend DualVec2 min(const DualVec2& a, S s) { return {min(a.x, D(s)), min(a.y, D(s))}; }
};

template <class S> struct DualVec3 {
    using D = Dual<S>;
    using G = glm::vec<3, S>;
    D x, y, z;

    /// The point p as duals whose gradients are the axes: f(seed(p)).d is grad f at p.
    static DualVec3 seed(G p) {
        return {D(p.x, G(1, 0, 0)), D(p.y, G(0, 1, 0)), D(p.z, G(0, 0, 1))};
    }
    G value() const { return {x.v, y.v, z.v}; }

    friend DualVec3 operator+(const DualVec3& a, const DualVec3& b) {
        return {a.x + b.x, a.y + b.y, a.z + b.z};
    }
    friend DualVec3 operator-(const DualVec3& a, const DualVec3& b) {
        return {a.x - b.x, a.y - b.y, a.z - b.z};
    }
    friend DualVec3 operator-(const DualVec3& a) { return {-a.x, -a.y, -a.z}; }
    friend DualVec3 operator+(const DualVec3& a, G b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    friend DualVec3 operator-(const DualVec3& a, G b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    friend DualVec3 operator*(const DualVec3& a, G b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
    friend DualVec3 operator/(const DualVec3& a, G b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
    friend DualVec3 operator*(const DualVec3& a, const D& s) { return {a.x * s, a.y * s, a.z * s}; }
    friend DualVec3 operator*(const D& s, const DualVec3& a) { return a * s; }
    friend DualVec3 operator/(const DualVec3& a, const D& s) { return {a.x / s, a.y / s, a.z / s}; }
    friend DualVec3 operator*(const DualVec3& a, S s) { return {a.x * s, a.y * s, a.z * s}; }
    friend DualVec3 operator*(S s, const DualVec3& a) { return a * s; }
    friend DualVec3 operator/(const DualVec3& a, S s) { return {a.x / s, a.y / s, a.z / s}; }
    /// A constant matrix times a point of duals (rotations).
    friend DualVec3 operator*(const glm::mat<3, 3, S>& m, const DualVec3& a) {
        auto row = [&](int i) { return a.x * m[0][i] + a.y * m[1][i] + a.z * m[2][i]; };
        return {row(0), row(1), row(2)};
    }
    friend D dot(const DualVec3& a, const DualVec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
    friend D dot(const DualVec3& a, G b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
    friend D length(const DualVec3& a) { return sqrt(dot(a, a)); }
    friend DualVec3 abs(const DualVec3& a) { return {abs(a.x), abs(a.y), abs(a.z)}; }
    friend DualVec3 max(const DualVec3& a, S s) {
        return {max(a.x, D(s)), max(a.y, D(s)), max(a.z, D(s))};
    }
    friend DualVec3 min(const DualVec3& a, S s) {
        return {min(a.x, D(s)), min(a.y, D(s)), min(a.z, D(s))};
    }
    friend D max_component(const DualVec3& a) { return max(a.x, max(a.y, a.z)); }
    /// Rounding is piecewise constant: its gradient is 0, so only the value is kept.
    friend G round(const DualVec3& a) { return glm::round(a.value()); }
    friend DualVec2<S> xy(const DualVec3& a) { return {a.x, a.y}; }
    friend DualVec2<S> xz(const DualVec3& a) { return {a.x, a.z}; }
    friend DualVec2<S> yz(const DualVec3& a) { return {a.y, a.z}; }
};

/// A 2-vector of any number type, for generic SDF code: make_vec2(length(xz(p)) - R, p.y).
inline vec2 make_vec2(float a, float b) { return {a, b}; }
inline dvec2 make_vec2(double a, double b) { return {a, b}; }
template <class S> DualVec2<S> make_vec2(const Dual<S>& a, const Dual<S>& b) { return {a, b}; }

// The swizzles and max_component of kit/math.hpp, for double points.
inline dvec2 xy(dvec3 p) { return {p.x, p.y}; }
inline dvec2 xz(dvec3 p) { return {p.x, p.z}; }
inline dvec2 yz(dvec3 p) { return {p.y, p.z}; }
inline double max_component(dvec3 v) { return glm::max(v.x, glm::max(v.y, v.z)); }

/// The plain number type under a number or point type: float for vec3 and DualVec3<float>.
template <class T> struct base_number { using type = T; };
template <class S> struct base_number<Dual<S>> { using type = S; };
template <int L, class S, glm::qualifier Q> struct base_number<glm::vec<L, S, Q>> {
    using type = S;
};
template <class S> struct base_number<DualVec2<S>> { using type = S; };
template <class S> struct base_number<DualVec3<S>> { using type = S; };
template <class T> using base_number_t = typename base_number<std::decay_t<T>>::type;

// ---------------------------------------------------------------------------------------------
// 3. The engine's SDF formulas for any number type (vec3, dvec3, DualVec3) are the reference
//    part's (kit/reference/generic_sdf.hpp): a compiled Program's gradient() uses them.
// ---------------------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------------------
// 4. Gradients of callables: f must accept a DualVec3 (a generic lambda `[](auto p) {...}`)
// ---------------------------------------------------------------------------------------------

/// The value and exact gradient of f at p (f called once, with a point of duals).
template <class F> Dual3 gradient(const F& f, vec3 p) { return Dual3(f(DualVec3<float>::seed(p))); }
template <class F> Dual3d gradient(const F& f, dvec3 p) {
    return Dual3d(f(DualVec3<double>::seed(p)));
}

/// g / |g| when g is finite and not zero; otherwise there is no direction.
template <class S> std::optional<glm::vec<3, S>> unit_or_none(glm::vec<3, S> g) {
    S len = glm::length(g);
    if (!(len > S(0)) || !std::isfinite(len)) return std::nullopt;
    glm::vec<3, S> n = g / len;
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) return std::nullopt;
    return n;
}

// ---------------------------------------------------------------------------------------------
// 5. A compiled scene: its gradient (exact, one dual evaluation) and its value in double
// ---------------------------------------------------------------------------------------------

/// Value and exact gradient of a compiled scene at p, in float or in double.
Dual3 gradient(const Program& program, vec3 p);
Dual3d gradient(const Program& program, dvec3 p);
/// The scene's value with every instruction in double (for double finite differences).
double eval_double(const Program& program, dvec3 p);
/// The exact unit normal grad f / |grad f|, or no direction (zero or non-finite gradient).
std::optional<vec3> exact_normal(const Program& program, vec3 p);

/// A compiled scene evaluated in double, as a callable (dvec3 -> double).
struct DoubleProgram {
    const Program* program;
    double operator()(dvec3 p) const { return eval_double(*program, p); }
};

// ---------------------------------------------------------------------------------------------
// 6. Finite-difference normals (the engine's reference for lab03), angles between directions
// ---------------------------------------------------------------------------------------------

enum class FdMethod { central, forward, tetrahedron };
const char* fd_method_name(FdMethod m);  ///< "central", "forward", "tetrahedron"
int fd_evaluations(FdMethod m);          ///< 6, 4, 4

/// Throws std::invalid_argument naming h unless h is a finite number > 0.
void check_step(double h, const char* who);

/// The normal of f at p by finite differences with step h, or no direction: in float (f of a
/// vec3) or in double (f of a dvec3). Never NaN; h <= 0 or non-finite throws
/// std::invalid_argument. (Lab 03's reference; a compiled scene takes the direct overload.)
std::optional<vec3> fd_normal(FdMethod m, SdfRef f, vec3 p, float h);
std::optional<vec3> fd_normal(FdMethod m, const Program& f, vec3 p, float h);
std::optional<dvec3> fd_normal(FdMethod m, SdfRefD f, dvec3 p, double h);

/// The float step that balances rounding and truncation at p for features of size `feature`
/// (a radius of curvature): rounding error ~ eps s / h with s = max(1, |p|), truncation ~
/// h^2 / feature^2 (central) or h / feature (forward, tetrahedron), so
/// h = (eps s feature^2)^(1/3) (central) or (eps s feature)^(1/2). Grows with |p|, slowly.
float step_for_point(FdMethod m, vec3 p, float feature = 1.0f);

/// The angle between two directions in degrees, accurate near 0 (atan2 of |a x b| and a . b).
double angle_deg(dvec3 a, dvec3 b);

}  // namespace kit
