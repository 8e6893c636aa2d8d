// Scene trees: builders with checked parameters, the compiler to a flat program, and the
// node-by-node evaluator that lets a lab render any scene with the student's functions.
#include "kit/scene.hpp"

#include "kit/reference/sdf_impl.hpp"
#include "kit/scene_bounds.hpp"
#include "kit/sdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kit {

const char* node_keyword(NodeKind kind) {
    switch (kind) {
    case NodeKind::sphere: return "sphere";
    case NodeKind::box: return "box";
    case NodeKind::torus: return "torus";
    case NodeKind::cylinder: return "cylinder";
    case NodeKind::plane: return "plane";
    case NodeKind::union_: return "union";
    case NodeKind::intersection: return "intersection";
    case NodeKind::subtraction: return "subtraction";
    case NodeKind::smooth_union: return "smooth_union";
    case NodeKind::translate: return "translate";
    case NodeKind::rotate: return "rotate";
    case NodeKind::scale: return "scale";
    case NodeKind::repeat: return "repeat";
    case NodeKind::expression: return "expression";
    }
    return "?";
}

bool node_is_exact(NodeKind kind) {
    switch (kind) {
    case NodeKind::intersection:
    case NodeKind::subtraction:
    case NodeKind::smooth_union:
    case NodeKind::union_:      // exact outside only
    case NodeKind::expression:  // any function: a distance only if its author made it one
        return false;
    default: return true;
    }
}

// --- builders ----------------------------------------------------------------------------------
namespace {
void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
}
bool finite(float x) { return std::isfinite(x); }
bool finite(vec3 v) { return all_finite(v); }
Node leaf(NodeKind kind, vec3 v, float s) { return Node{kind, v, s, mat3(1.0f), {}, nullptr}; }
Node parent(NodeKind kind, std::vector<Node> children) {
    Node n;
    n.kind = kind;
    n.children = std::move(children);
    return n;
}
// v / |v|, but a v already of unit length to float rounding is kept as it is: normalizing it
// again can move it an ulp, and a scene written out and read back must give the same floats.
// A v whose squared length overflows or underflows a float (1e38, 1e-30) is scaled first, and
// components below float's normal range become 0 (the scene text refuses them).
vec3 unit_length(vec3 v) {
    float d = dot(v, v);
    if (std::abs(d - 1.0f) <= 4.0f * std::numeric_limits<float>::epsilon()) return v;
    if (!std::isfinite(d) || d < 1e-30f)
        v /= std::max(std::abs(v.x), std::max(std::abs(v.y), std::abs(v.z)));
    v = normalize(v);
    for (int k = 0; k < 3; ++k)  // a component below float's normal range is written as 0
        if (std::abs(v[k]) < std::numeric_limits<float>::min()) v[k] = 0.0f;
    return v;
}
}  // namespace

Node sphere(float r) {
    require(finite(r) && r >= 0, "sphere: the radius must be a finite number >= 0");
    return leaf(NodeKind::sphere, vec3(0.0f), r);
}
Node box(vec3 b) {
    require(finite(b) && min(b.x, min(b.y, b.z)) >= 0,
            "box: the half-extents must be finite numbers >= 0");
    return leaf(NodeKind::box, b, 0);
}
Node torus(float R, float r) {
    require(finite(R) && finite(r) && R >= 0 && r >= 0,
            "torus: the radii must be finite numbers >= 0");
    return leaf(NodeKind::torus, vec3(R, r, 0), 0);
}
Node cylinder(float r, float h) {
    require(finite(r) && finite(h) && r >= 0 && h >= 0,
            "cylinder: the radius and half-height must be finite numbers >= 0");
    return leaf(NodeKind::cylinder, vec3(r, h, 0), 0);
}
Node plane(vec3 n, float offset) {
    require(finite(n) && length(n) > 0, "plane: the normal must be a finite, non-zero vector");
    require(finite(offset), "plane: the offset must be a finite number");
    return leaf(NodeKind::plane, unit_length(n), offset);
}
Node unite(std::vector<Node> c) { return parent(NodeKind::union_, std::move(c)); }
Node intersect(std::vector<Node> c) { return parent(NodeKind::intersection, std::move(c)); }
Node subtract(Node from, Node what) {
    std::vector<Node> c;
    c.push_back(std::move(from));
    c.push_back(std::move(what));
    return parent(NodeKind::subtraction, std::move(c));
}
Node smooth_unite(float k, std::vector<Node> c) {
    require(finite(k), "smooth_union: the blend width k must be a finite number");
    Node n = parent(NodeKind::smooth_union, std::move(c));
    n.s = k;  // k <= 0 is allowed: it means a plain union
    return n;
}
Node translate(vec3 offset, Node child) {
    require(finite(offset), "translate: the offset must be finite");
    Node n = parent(NodeKind::translate, {std::move(child)});
    n.v = offset;
    return n;
}
Node rotate(vec3 axis, float degrees, Node child) {
    require(finite(axis) && finite(degrees) && length(axis) > 0,
            "rotate: the axis must be a finite, non-zero vector and the angle finite");
    Node n = parent(NodeKind::rotate, {std::move(child)});
    vec3 a = unit_length(axis);
    float c = std::cos(radians(degrees)), s = std::sin(radians(degrees));
    // Rodrigues: R = c I + s [a]x + (1 - c) a a^T, columns written out.
    mat3 K(0, a.z, -a.y, -a.z, 0, a.x, a.y, -a.x, 0);
    n.rotation = c * mat3(1.0f) + s * K + (1 - c) * glm::outerProduct(a, a);
    n.v = a, n.s = degrees;  // kept as given, for the scene file
    return n;
}
Node scale(float factor, Node child) {
    require(finite(factor) && factor > 0,
            "scale: the factor must be a finite number > 0 (a scale of 0 has no inverse)");
    Node n = parent(NodeKind::scale, {std::move(child)});
    n.s = factor;
    return n;
}
Node repeat(vec3 period, Node child) {
    require(finite(period) && period.x > 0 && period.y > 0 && period.z > 0,
            "repeat: every component of the period must be a finite number > 0 "
            "(a period of 0 divides by zero)");
    Node n = parent(NodeKind::repeat, {std::move(child)});
    n.v = period;
    return n;
}

// --- expressions -----------------------------------------------------------------------------
const char* Expression::keyword(Op op) {
    switch (op) {
    case Op::var_x: return "var-x";
    case Op::var_y: return "var-y";
    case Op::var_z: return "var-z";
    case Op::constant: return "const";
    case Op::add: return "add";
    case Op::sub: return "sub";
    case Op::mul: return "mul";
    case Op::neg: return "neg";
    case Op::square: return "square";
    case Op::sqrt: return "sqrt";
    case Op::min: return "min";
    case Op::max: return "max";
    }
    return "?";
}

int Expression::arity(Op op) {
    switch (op) {
    case Op::var_x:
    case Op::var_y:
    case Op::var_z:
    case Op::constant: return 0;
    case Op::neg:
    case Op::square:
    case Op::sqrt: return 1;
    default: return 2;
    }
}

void Expression::check() const {
    require(!code.empty(), "expression: it has no instructions (expected at least one)");
    for (size_t k = 0; k < code.size(); ++k) {
        const int n = arity(code[k].op);
        const int args[2] = {code[k].a, code[k].b};
        for (int i = 0; i < n; ++i)
            require(args[i] >= 0 && size_t(args[i]) < k,
                    "expression: instruction " + std::to_string(k) + " (" + keyword(code[k].op) +
                        ") reads instruction " + std::to_string(args[i]) +
                        ", which is not an earlier one");
    }
}

float Expression::eval(vec3 p) const {
    thread_local std::vector<float> v;
    v.resize(code.size());
    for (size_t k = 0; k < code.size(); ++k) {
        const Instr& e = code[k];
        switch (e.op) {  // the same float operations as Program::run
        case Op::var_x: v[k] = p.x; break;
        case Op::var_y: v[k] = p.y; break;
        case Op::var_z: v[k] = p.z; break;
        case Op::constant: v[k] = e.c; break;
        case Op::add: v[k] = v[e.a] + v[e.b]; break;
        case Op::sub: v[k] = v[e.a] - v[e.b]; break;
        case Op::mul: v[k] = v[e.a] * v[e.b]; break;
        case Op::neg: v[k] = -v[e.a]; break;
        case Op::square: v[k] = v[e.a] * v[e.a]; break;
        case Op::sqrt: v[k] = std::sqrt(v[e.a]); break;
        case Op::min: v[k] = sdf::opUnion(v[e.a], v[e.b]); break;
        case Op::max: v[k] = sdf::opIntersection(v[e.a], v[e.b]); break;
        }
    }
    return code.empty() ? std::numeric_limits<float>::infinity() : v.back();
}

Node expression(Expression e) {
    e.check();
    Node n;
    n.kind = NodeKind::expression;
    n.expr = std::make_shared<const Expression>(std::move(e));
    return n;
}

// --- compiler ------------------------------------------------------------------------------
Program::Program(const Node& root, Plain) { result_ = compile(root, 0); }

namespace {
bool has_repeat(const Node& n) {
    if (n.kind == NodeKind::repeat) return true;
    for (const Node& c : n.children)
        if (has_repeat(c)) return true;
    return false;
}
}  // namespace

Program::Program(const Node& root) : Program(root, Plain{}) {
    checked_ = scene_bounds(root).worst() == Bound::unsafe;
    if (!has_repeat(root)) return;  // only a repeat is ever guarded
    bool guarded = false;
    const Node m = marching_tree(root, &guarded);
    if (!guarded) return;
    auto* march = new Program(m, Plain{});
    march->checked_ = checked_;  // a guard makes its own repeat safe, not another node
    march_ = std::shared_ptr<const Program>(march);
}

int Program::compile(const Node& node, int point) {
    auto emit = [&](Op op, int a, int b, int pt) {
        Instr in{op, values_++, a, b, pt, node.v, node.s, node.rotation};
        code_.push_back(in);
        return in.dst;
    };
    auto point_op = [&](Op op) {
        Instr in{op, points_++, 0, 0, point, node.v, node.s, node.rotation};
        code_.push_back(in);
        return in.dst;
    };
    // Folds the children's values with a binary op; no children means "no surface".
    auto fold = [&](Op op, int pt) {
        if (node.children.empty()) {
            Instr in{Op::constant,
                     values_++,
                     0,
                     0,
                     0,
                     vec3(0.0f),
                     std::numeric_limits<float>::infinity(),
                     mat3(1.0f)};
            code_.push_back(in);
            return in.dst;
        }
        int acc = compile(node.children[0], pt);
        for (size_t i = 1; i < node.children.size(); ++i)
            acc = emit(op, acc, compile(node.children[i], pt), pt);
        return acc;
    };
    switch (node.kind) {
    case NodeKind::sphere: return emit(Op::sphere, 0, 0, point);
    case NodeKind::box: return emit(Op::box, 0, 0, point);
    case NodeKind::torus: return emit(Op::torus, 0, 0, point);
    case NodeKind::cylinder: return emit(Op::cylinder, 0, 0, point);
    case NodeKind::plane: return emit(Op::plane, 0, 0, point);
    case NodeKind::union_: return fold(Op::min, point);
    case NodeKind::intersection: return fold(Op::max, point);
    case NodeKind::subtraction: return fold(Op::subtract, point);
    case NodeKind::smooth_union: return fold(Op::smooth_min, point);
    case NodeKind::translate: return fold(Op::min, point_op(Op::translate));
    case NodeKind::rotate: return fold(Op::min, point_op(Op::rotate));
    case NodeKind::repeat: return fold(Op::min, point_op(Op::repeat));
    case NodeKind::scale: {
        int inside = fold(Op::min, point_op(Op::scale_point));
        return emit(Op::scale_value, inside, 0, point);
    }
    case NodeKind::expression: {
        // One value register per instruction, in order: the last is the expression's value.
        using E = Expression::Op;
        const int base = values_;
        for (const Expression::Instr& e : node.expr->code) {
            Instr in{Op::constant, values_++,  base + e.a, base + e.b,
                     point,        vec3(0.0f), e.c,        mat3(1.0f)};
            switch (e.op) {
            case E::var_x: in.op = Op::var_x; break;
            case E::var_y: in.op = Op::var_y; break;
            case E::var_z: in.op = Op::var_z; break;
            case E::constant: in.op = Op::constant; break;
            case E::add: in.op = Op::add; break;
            case E::sub: in.op = Op::sub; break;
            case E::mul: in.op = Op::mul; break;
            case E::neg: in.op = Op::neg; break;
            case E::square: in.op = Op::square; break;
            case E::sqrt: in.op = Op::sqrt; break;
            case E::min: in.op = Op::min; break;
            case E::max: in.op = Op::max; break;
            }
            if (Expression::arity(e.op) < 2) in.b = 0;
            if (Expression::arity(e.op) < 1) in.a = 0;
            code_.push_back(in);
        }
        return values_ - 1;
    }
    }
    throw std::logic_error("Program: unknown node kind");
}

float Program::eval(vec3 p) const { return run(code_, result_, values_, points_, p); }

float Program::run(const std::vector<Instr>& code, int result, int values, int points, vec3 p) {
    // Registers live on the stack for ordinary scenes, on the heap for very large ones.
    constexpr int kStack = 64;
    float vs[kStack];
    vec3 ps[kStack];
    thread_local std::vector<float> vh;
    thread_local std::vector<vec3> ph;
    float* val = vs;
    vec3* pt = ps;
    if (values > kStack) val = (vh.resize(values), vh.data());
    if (points > kStack) pt = (ph.resize(points), ph.data());
    pt[0] = p;
    using namespace sdf_impl;  // inline: the interpreter's hot loop
    for (const Instr& in : code) {
        switch (in.op) {
        case Op::sphere: val[in.dst] = sdSphere(pt[in.point], in.s); break;
        case Op::box: val[in.dst] = sdBox(pt[in.point], in.v); break;
        case Op::torus: val[in.dst] = sdTorus(pt[in.point], vec2(in.v.x, in.v.y)); break;
        case Op::cylinder: val[in.dst] = sdCylinder(pt[in.point], in.v.x, in.v.y); break;
        case Op::plane: val[in.dst] = sdPlane(pt[in.point], in.v, in.s); break;
        case Op::min: val[in.dst] = opUnion(val[in.a], val[in.b]); break;
        case Op::max: val[in.dst] = opIntersection(val[in.a], val[in.b]); break;
        case Op::subtract: val[in.dst] = opSubtraction(val[in.a], val[in.b]); break;
        case Op::smooth_min: val[in.dst] = opSmoothUnion(val[in.a], val[in.b], in.s); break;
        case Op::translate: pt[in.dst] = pt[in.point] - in.v; break;
        case Op::rotate: pt[in.dst] = glm::transpose(in.m) * pt[in.point]; break;
        case Op::scale_point: pt[in.dst] = pt[in.point] / in.s; break;
        case Op::scale_value: val[in.dst] = val[in.a] * in.s; break;
        case Op::repeat: pt[in.dst] = opRepeat(pt[in.point], in.v); break;
        case Op::constant: val[in.dst] = in.s; break;
        case Op::var_x: val[in.dst] = pt[in.point].x; break;
        case Op::var_y: val[in.dst] = pt[in.point].y; break;
        case Op::var_z: val[in.dst] = pt[in.point].z; break;
        case Op::add: val[in.dst] = val[in.a] + val[in.b]; break;
        case Op::sub: val[in.dst] = val[in.a] - val[in.b]; break;
        case Op::mul: val[in.dst] = val[in.a] * val[in.b]; break;
        case Op::neg: val[in.dst] = -val[in.a]; break;
        case Op::square: val[in.dst] = val[in.a] * val[in.a]; break;
        case Op::sqrt: val[in.dst] = std::sqrt(val[in.a]); break;
        }
    }
    return val[result];
}

// --- the plain evaluator ---------------------------------------------------------------------
float eval_tree(const Node& n, vec3 p, const SdfOps& ops) {
    auto fold = [&](const std::function<float(float, float)>& op, vec3 q) {
        if (n.children.empty()) return std::numeric_limits<float>::infinity();
        float acc = eval_tree(n.children[0], q, ops);
        for (size_t i = 1; i < n.children.size(); ++i)
            acc = op(acc, eval_tree(n.children[i], q, ops));
        return acc;
    };
    switch (n.kind) {
    case NodeKind::sphere: return ops.sphere(p, n.s);
    case NodeKind::box: return ops.box(p, n.v);
    case NodeKind::torus: return ops.torus(p, vec2(n.v.x, n.v.y));
    case NodeKind::cylinder: return ops.cylinder(p, n.v.x, n.v.y);
    case NodeKind::plane: return sdf_impl::sdPlane(p, n.v, n.s);
    case NodeKind::union_: return fold(ops.op_union, p);
    case NodeKind::intersection: return fold(ops.op_intersection, p);
    case NodeKind::subtraction: return fold(ops.op_subtraction, p);
    case NodeKind::smooth_union:
        return fold([&](float a, float b) { return ops.op_smooth_union(a, b, n.s); }, p);
    case NodeKind::translate: return fold(ops.op_union, ops.op_rigid(p, mat3(1.0f), n.v));
    case NodeKind::rotate: return fold(ops.op_union, ops.op_rigid(p, n.rotation, vec3(0.0f)));
    case NodeKind::repeat: return fold(ops.op_union, ops.op_repeat(p, n.v));
    case NodeKind::scale:
        return ops.op_scale(p, n.s, [&](vec3 q) { return fold(ops.op_union, q); });
    case NodeKind::expression: return n.expr->eval(p);  // arithmetic is no lab's task
    }
    throw std::logic_error("eval_tree: unknown node kind");
}

const SdfOps& engine_ops() {
    using namespace sdf;
    static const SdfOps ops{sdSphere,
                            sdBox,
                            sdTorus,
                            sdCylinder,
                            opUnion,
                            opIntersection,
                            opSubtraction,
                            opSmoothUnion,
                            [](vec3 p, mat3 R, vec3 t) { return glm::transpose(R) * (p - t); },
                            [](vec3 p, float s, const SdfFn& f) { return f(p / s) * s; },
                            opRepeat};
    return ops;
}

}  // namespace kit
