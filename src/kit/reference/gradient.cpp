// Gradients of compiled scenes: the Program's instructions interpreted once for any number type
// (float, double, dual numbers), so value, double value and exact gradient share one code path;
// finite-difference normals (Lab 03's reference).
#include "kit/gradient.hpp"

#include "kit/reference/generic_sdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace kit {

namespace {

bool is_point_op(Program::Op op) { return Program::is_point_op(op); }

// T: the number type of values (float, double, Dual<S>); P: of points; B: the plain number.
// The result register is the destination of the last value instruction: the compiler emits a
// node's own result after its children's (FIXME(kit): a Program::result() accessor would say
// so explicitly).
template <class T, class P, class B> T run(const Program& program, const P& p) {
    using V3 = glm::vec<3, B>;
    using V2 = glm::vec<2, B>;
    const auto& code = program.code();
    int values = 1, points = 1, result = 0;
    for (const Program::Instr& in : code) {
        if (is_point_op(in.op)) {
            points = std::max(points, in.dst + 1);
        } else {
            values = std::max(values, in.dst + 1);
            result = in.dst;
        }
    }
    constexpr int kStack = 48;
    T vs[kStack];
    P ps[kStack];
    std::vector<T> vh;
    std::vector<P> ph;
    T* val = vs;
    P* pt = ps;
    if (values > kStack) val = (vh.resize(size_t(values)), vh.data());
    if (points > kStack) pt = (ph.resize(size_t(points)), ph.data());
    pt[0] = p;
    using Op = Program::Op;
    for (const Program::Instr& in : code) {
        const V3 v(in.v);
        const B s = B(in.s);
        switch (in.op) {
        case Op::sphere: val[in.dst] = generic::sdSphere(pt[in.point], s); break;
        case Op::box: val[in.dst] = generic::sdBox(pt[in.point], v); break;
        case Op::torus: val[in.dst] = generic::sdTorus(pt[in.point], V2(v.x, v.y)); break;
        case Op::cylinder: val[in.dst] = generic::sdCylinder(pt[in.point], v.x, v.y); break;
        case Op::plane: val[in.dst] = generic::sdPlane(pt[in.point], v, s); break;
        case Op::min: val[in.dst] = min(val[in.a], val[in.b]); break;
        case Op::max: val[in.dst] = max(val[in.a], val[in.b]); break;
        case Op::subtract: val[in.dst] = max(val[in.a], -val[in.b]); break;
        case Op::smooth_min: val[in.dst] = generic::opSmoothUnion(val[in.a], val[in.b], s); break;
        case Op::translate: pt[in.dst] = pt[in.point] - v; break;
        case Op::rotate: pt[in.dst] = glm::transpose(glm::mat<3, 3, B>(in.m)) * pt[in.point]; break;
        case Op::scale_point: pt[in.dst] = pt[in.point] / s; break;
        case Op::scale_value: val[in.dst] = val[in.a] * s; break;
        case Op::repeat: pt[in.dst] = generic::opRepeat(pt[in.point], v); break;
        case Op::constant: val[in.dst] = T(s); break;
        case Op::var_x: val[in.dst] = pt[in.point].x; break;
        case Op::var_y: val[in.dst] = pt[in.point].y; break;
        case Op::var_z: val[in.dst] = pt[in.point].z; break;
        case Op::add: val[in.dst] = val[in.a] + val[in.b]; break;
        case Op::sub: val[in.dst] = val[in.a] - val[in.b]; break;
        case Op::mul: val[in.dst] = val[in.a] * val[in.b]; break;
        case Op::neg: val[in.dst] = -val[in.a]; break;
        case Op::square: val[in.dst] = val[in.a] * val[in.a]; break;
        case Op::sqrt: {
            using std::sqrt;
            val[in.dst] = sqrt(val[in.a]);
            break;
        }
        }
    }
    return val[result];
}

}  // namespace

Dual3 gradient(const Program& program, vec3 p) {
    return run<Dual3, DualVec3<float>, float>(program, DualVec3<float>::seed(p));
}

Dual3d gradient(const Program& program, dvec3 p) {
    return run<Dual3d, DualVec3<double>, double>(program, DualVec3<double>::seed(p));
}

double eval_double(const Program& program, dvec3 p) {
    return run<double, dvec3, double>(program, p);
}

std::optional<vec3> exact_normal(const Program& program, vec3 p) {
    return unit_or_none(gradient(program, p).d);
}

const char* fd_method_name(FdMethod m) {
    switch (m) {
    case FdMethod::central: return "central";
    case FdMethod::forward: return "forward";
    case FdMethod::tetrahedron: return "tetrahedron";
    }
    return "?";
}

int fd_evaluations(FdMethod m) { return m == FdMethod::central ? 6 : 4; }

namespace {
template <class Sdf, class V>
std::optional<V> fd_normal_any(FdMethod m, const Sdf& f, V p, base_number_t<V> h) {
    using S = base_number_t<V>;
    check_step(double(h), "fd_normal");
    V g(S(0));
    if (m == FdMethod::central) {  // x, y, z in turn (the order the step view shows)
        for (int i = 0; i < 3; ++i) {
            V e(S(0));
            e[i] = h;
            S ahead = f(p + e), behind = f(p - e);
            g[i] = ahead - behind;
        }
    } else if (m == FdMethod::forward) {
        S f0 = f(p);
        for (int i = 0; i < 3; ++i) {
            V e(S(0));
            e[i] = h;
            g[i] = f(p + e) - f0;
        }
    } else {  // the four corners of a tetrahedron, k = (1, -1): no axis is treated first
        const V corners[4] = {V(1, -1, -1), V(-1, -1, 1), V(-1, 1, -1), V(1, 1, 1)};
        for (const V& k : corners) g += k * S(f(p + k * h));
    }
    return unit_or_none(g);
}
}  // namespace

std::optional<vec3> fd_normal(FdMethod m, SdfRef f, vec3 p, float h) {
    return fd_normal_any(m, f, p, h);
}
std::optional<vec3> fd_normal(FdMethod m, const Program& f, vec3 p, float h) {
    return fd_normal_any(m, f, p, h);
}
std::optional<dvec3> fd_normal(FdMethod m, SdfRefD f, dvec3 p, double h) {
    return fd_normal_any(m, f, p, h);
}

void check_step(double h, const char* who) {
    if (!(h > 0) || !std::isfinite(h))
        throw std::invalid_argument(std::string(who) +
                                    ": the step h must be a finite number > 0 (got " +
                                    std::to_string(h) + ")");
}

float step_for_point(FdMethod m, vec3 p, float feature) {
    if (!(feature > 0) || !std::isfinite(feature))
        throw std::invalid_argument("step_for_point: the feature size must be a finite number > 0");
    const double eps = std::numeric_limits<float>::epsilon();
    double s = std::max(1.0, double(length(p))), r = feature;
    return float(m == FdMethod::central ? std::cbrt(eps * s * r * r) : std::sqrt(eps * s * r));
}

double angle_deg(dvec3 a, dvec3 b) {
    return glm::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

}  // namespace kit
