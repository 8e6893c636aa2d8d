// Exact, bound, guarded or unsafe, node by node: boxes of the surfaces from the primitives up,
// mirror symmetry, and the guard that makes an off-centre repeat safe to step by.
// Sections: boxes and symmetry of a subtree, the decision for a repeat, the report, the guard.
#include "kit/scene_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace kit {

const char* bound_name(Bound b) {
    switch (b) {
    case Bound::exact: return "exact";
    case Bound::bound: return "bound";
    case Bound::guarded: return "guarded";
    case Bound::unsafe: return "unsafe";
    }
    return "?";
}

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// --- boxes and symmetry of a subtree ---------------------------------------------------------
/// What a subtree holds: a box its surface and inside lie in (at `level`: the set f <= level),
/// whether it is mirror-symmetric about the plane x_i = 0 of its point, or does not change along
/// axis i at all, and what its value promises.
struct Info {
    vec3 lo{kInf}, hi{-kInf};  ///< empty until something is in it
    bool sym[3] = {true, true, true};
    bool inv[3] = {true, true, true};
    Bound value = Bound::exact;
    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
};

Info everywhere() {
    Info i;
    i.lo = vec3(-kInf), i.hi = vec3(kInf);
    return i;
}
Info centred(vec3 half, float level) {  // a primitive at the origin, symmetric on every axis
    Info i;
    i.lo = -(half + level), i.hi = half + level;
    for (int k = 0; k < 3; ++k) i.sym[k] = true, i.inv[k] = false;
    return i;
}

std::string num(float x) {
    std::ostringstream o;
    o << std::setprecision(4) << x;
    return o.str();
}
std::string label(const Node& n) {
    std::string s = node_keyword(n.kind);
    switch (n.kind) {
    case NodeKind::translate:
    case NodeKind::repeat: s += " " + num(n.v.x) + " " + num(n.v.y) + " " + num(n.v.z); break;
    case NodeKind::scale: s += " " + num(n.s); break;
    default: break;
    }
    return s;
}
const char* axis_name(int k) { return k == 0 ? "x" : k == 1 ? "y" : "z"; }

struct Analysis {
    std::vector<NodeBound> nodes;
    std::vector<const Node*> stack;  ///< the ancestors of the node being looked at
    bool guard = false;              ///< build the guarded tree (marching_tree)
    bool changed = false;

    std::string path() const {  // the last four nodes: deep chains would make long lines
        std::string p = stack.size() > 4 ? "... > " : "";
        for (size_t k = stack.size() > 4 ? stack.size() - 4 : 0; k < stack.size(); ++k)
            p += label(*stack[k]) + (k + 1 < stack.size() ? " > " : "");
        return p;
    }
    void say(Bound b, const std::string& why) { nodes.push_back({path(), b, why}); }

    /// The subtree at `n` at `level`; with `guard`, `n` may be rewritten (a guarded repeat).
    Info visit(Node& n, float level) {
        stack.push_back(&n);
        Info i = visit_node(n, level);
        stack.pop_back();
        return i;
    }

    /// The children folded: their boxes' hull (a min), their common part (a max), or the
    /// first one's (a subtraction: what is cut away only shrinks it).
    enum class Fold { hull, common, first };
    Info fold(Node& n, float level, Fold how = Fold::hull) {
        Info acc;  // empty: no children is +infinity, no surface
        for (size_t j = 0; j < n.children.size(); ++j) {
            Info ci = visit(n.children[j], level);
            for (int k = 0; k < 3; ++k) acc.sym[k] &= ci.sym[k], acc.inv[k] &= ci.inv[k];
            acc.value = std::max(acc.value, ci.value);
            if (j == 0 || how == Fold::hull) {
                acc.lo = min(acc.lo, ci.lo), acc.hi = max(acc.hi, ci.hi);
            } else if (how == Fold::common) {
                acc.lo = max(acc.lo, ci.lo), acc.hi = min(acc.hi, ci.hi);
            }
        }
        return acc;
    }

    Info visit_node(Node& n, float level) {
        switch (n.kind) {
        case NodeKind::sphere: return centred(vec3(n.s), level);
        case NodeKind::box: return centred(n.v, level);
        case NodeKind::torus: return centred(vec3(n.v.x + n.v.y, n.v.y, n.v.x + n.v.y), level);
        case NodeKind::cylinder: return centred(vec3(n.v.x, n.v.y, n.v.x), level);
        case NodeKind::plane: {
            Info i = everywhere();
            for (int k = 0; k < 3; ++k) {
                i.sym[k] = i.inv[k] = n.v[k] == 0.0f;
                // an axis-aligned normal bounds its own axis: +-x + h <= level
                if (std::abs(n.v[k]) == 1.0f) {
                    if (n.v[k] > 0) i.hi[k] = level - n.s;
                    else i.lo[k] = n.s - level;
                }
            }
            return i;
        }
        case NodeKind::union_: {
            Info i = fold(n, level);
            if (n.children.size() > 1) {
                i.value = std::max(i.value, Bound::bound);
                say(Bound::bound, "min of its children: the distance outside, a bound inside");
            }
            return i;
        }
        case NodeKind::intersection:
        case NodeKind::subtraction: {
            // f <= level needs every child (a subtraction: its first) <= level
            Info i = fold(n, level, n.kind == NodeKind::intersection ? Fold::common : Fold::first);
            if (n.children.size() > 1) {
                i.value = std::max(i.value, Bound::bound);
                say(Bound::bound, std::string("max of its children: a bound, below the distance "
                                              "near the ") +
                                      (n.kind == NodeKind::intersection ? "edges" : "cut"));
            }
            return i;
        }
        case NodeKind::smooth_union: {
            // the blend is at most k / 4 below the plain min: its surface lies where a child's
            // value is at most level + k / 4
            const float k4 = n.s > 0.0f ? 0.25f * n.s : 0.0f;
            Info i = fold(n, level + k4);
            if (n.children.size() > 1) {
                i.value = std::max(i.value, Bound::bound);
                say(Bound::bound, "the blend lowers the min by up to k / 4: a bound");
            }
            return i;
        }
        case NodeKind::translate: {
            Info i = fold(n, level);
            if (!i.empty()) i.lo += n.v, i.hi += n.v;
            for (int k = 0; k < 3; ++k) i.sym[k] = i.inv[k] || (i.sym[k] && n.v[k] == 0.0f);
            return i;
        }
        case NodeKind::rotate: return rotated(n.rotation, fold(n, level));
        case NodeKind::scale: {
            Info i = fold(n, level / n.s);
            if (!i.empty()) i.lo *= n.s, i.hi *= n.s;
            return i;
        }
        case NodeKind::repeat: return repeat(n, level);
        case NodeKind::expression: {
            Info i = everywhere();
            for (int k = 0; k < 3; ++k) i.sym[k] = i.inv[k] = false;
            i.value = Bound::unsafe;
            say(Bound::unsafe, "an expression is a distance only if its author made it one: the "
                               "kit cannot prove its value is at most the distance");
            return i;
        }
        }
        return everywhere();
    }

    static Info rotated(const mat3& r, Info i) {  // r: world_from_object
        if (i.empty()) return i;
        Info o = i;
        // A signed permutation (rotations by quarter turns about the axes, to rounding) keeps
        // the symmetries, each on the axis it lands on; any other rotation keeps none.
        int perm[3] = {-1, -1, -1};
        bool permutes = true;
        for (int c = 0; c < 3 && permutes; ++c) {
            int big = -1;
            for (int w = 0; w < 3; ++w) {
                const float a = std::abs(r[c][w]);
                if (a > 1.0f - 1e-6f) big = w;
                else if (a > 1e-6f) permutes = false;
            }
            if (big < 0) permutes = false;
            perm[c] = big;
        }
        for (int k = 0; k < 3; ++k) o.sym[k] = o.inv[k] = false;
        if (permutes)
            for (int c = 0; c < 3; ++c) o.sym[perm[c]] = i.sym[c], o.inv[perm[c]] = i.inv[c];
        // the box of the rotated box: centre r * c, half-extent |r| * e
        const vec3 c = 0.5f * (i.lo + i.hi), e = 0.5f * (i.hi - i.lo);
        if (!all_finite(c) || !all_finite(e)) {
            o.lo = vec3(-kInf), o.hi = vec3(kInf);
            return o;
        }
        const vec3 rc = r * c;
        for (int w = 0; w < 3; ++w) {
            float ext = 0.0f;
            for (int k = 0; k < 3; ++k) ext += std::abs(r[k][w]) * e[k];
            ext = ext * (1.0f + 1e-6f) + 1e-6f * std::abs(rc[w]);  // the rounding of r * p
            o.lo[w] = rc[w] - ext, o.hi[w] = rc[w] + ext;
        }
        return o;
    }

    // --- the decision for a repeat -----------------------------------------------------------
    /// `level` > 0: the repeat is blended by a smooth union above it (its children's level).
    Info repeat(Node& n, float level) {
        Info child = fold(n, 0.0f);
        Info out = everywhere();
        for (int k = 0; k < 3; ++k) out.sym[k] = child.sym[k], out.inv[k] = child.inv[k];
        out.value = child.value;
        if (child.empty()) {
            out.lo = vec3(kInf), out.hi = vec3(-kInf);
            say(Bound::exact, "no surface in the cell");
            return out;
        }
        const vec3 half = 0.5f * n.v;
        bool guarded[3] = {false, false, false};
        std::string why_sym, why_guard, why_unsafe;
        auto box_text = [&](int k) {
            return "the child's box on " + std::string(axis_name(k)) + " [" + num(child.lo[k]) +
                   ", " + num(child.hi[k]) + "] against half the period " + num(half[k]);
        };
        for (int k = 0; k < 3; ++k) {
            const bool fits = child.lo[k] >= -half[k] && child.hi[k] <= half[k];
            const bool room = child.lo[k] > -half[k] && child.hi[k] < half[k];
            if (child.inv[k] || (child.sym[k] && fits)) continue;
            if (room && child.value <= Bound::bound && level == 0.0f) {
                guarded[k] = true;
                if (why_guard.empty()) why_guard = box_text(k);
            } else if (why_unsafe.empty()) {
                why_unsafe = child.value > Bound::bound ? "its child is not a distance bound"
                             : room  // blended: a guard could move the surface
                                 ? box_text(k) + ": off-centre, inside a smooth union (a guard "
                                                 "would change the blend)"
                                 : box_text(k) + ": " +
                                       (std::isinf(child.lo[k]) || std::isinf(child.hi[k])
                                            ? "the child is unbounded along it, so the copies "
                                              "overlap"
                                            : "the copies overlap, and the field cuts them at "
                                              "the cell's walls");
            }
        }
        if (!why_unsafe.empty()) {
            out.value = Bound::unsafe;
            say(Bound::unsafe, "a step may cross a neighbouring copy: " + why_unsafe);
        } else if (!why_guard.empty()) {
            out.value = std::max(out.value, Bound::guarded);
            say(Bound::guarded,
                "off-centre, so a neighbouring copy can be nearer than the child says (" +
                    why_guard + "): the step is limited to the distance to the neighbours' boxes");
            if (guard) add_guard(n, child, guarded);
        } else {
            say(child.value,
                std::string(child.value == Bound::exact ? "as exact as its child"
                                                        : "a bound, as "
                                                          "its child") +
                    ": the child is mirror-symmetric in the cell and fits in half the period, so "
                    "its own copy is the nearest");
        }
        return out;
    }

    // --- the guard -----------------------------------------------------------------------------
    /// Adds to the repeat's children the distance from the cell point q to the boxes of the
    /// neighbouring copies on the guarded axes: min(c + lo - q, q - (hi - c)) per axis. Other
    /// copies are farther: any copy shifted on a guarded axis is beyond one of those faces, and
    /// one shifted only on symmetric axes is the mirror image of the own copy (never nearer).
    void add_guard(Node& n, const Info& child, const bool guarded[3]) {
        using E = Expression::Op;
        Expression e;
        auto push = [&](E op, int a, int b, float c) {
            e.code.push_back({op, a, b, c});
            return int(e.code.size()) - 1;
        };
        auto below = [](double x) {  // a float at most x, with room for the float subtraction
            const float f = float(x - 1e-6 * std::abs(x));
            return std::nextafter(f, -kInf);
        };
        int acc = -1;
        for (int k = 0; k < 3; ++k) {
            if (!guarded[k]) continue;
            const double c = n.v[k], room = 1e-6 * (c + std::abs(child.lo[k]) + child.hi[k]);
            const int q = push(E(int(E::var_x) + k), 0, 0, 0.0f);
            const int a = push(E::constant, 0, 0, below(c + child.lo[k] - room));
            const int b = push(E::constant, 0, 0, below(c - child.hi[k] - room));
            const int g = push(E::min, push(E::sub, a, q, 0), push(E::add, q, b, 0), 0);
            acc = acc < 0 ? g : push(E::min, acc, g, 0);
        }
        e.names.assign(e.code.size(), "");
        n.children.push_back(expression(std::move(e)));
        changed = true;
    }
};
}  // namespace

// --- the report --------------------------------------------------------------------------------
Bound SceneBounds::worst() const {
    Bound w = Bound::exact;
    for (const NodeBound& n : nodes) w = std::max(w, n.bound);
    return w;
}

std::string SceneBounds::hint() const {
    for (const NodeBound& n : nodes)
        if (n.bound == Bound::unsafe)
            return "unsafe to step by (the tracers check each step): " + n.path + ": " + n.why;
    for (const NodeBound& n : nodes)
        if (n.bound == Bound::guarded) return "guarded: " + n.path + ": " + n.why;
    return "";
}

std::string SceneBounds::markdown() const {
    if (nodes.empty()) return "Every node of the scene is an exact distance.\n";
    std::string md = "| node | its value | why |\n|---|---|---|\n";
    for (const NodeBound& n : nodes)
        md += "| `" + n.path + "` | " + bound_name(n.bound) + " | " + n.why + " |\n";
    return md;
}

SceneBounds scene_bounds(const Node& root) {
    Analysis a;
    Node copy = root;  // visit takes a node it may rewrite; here it never does
    a.visit(copy, 0.0f);
    return {std::move(a.nodes)};
}

Node marching_tree(const Node& root, bool* changed) {
    Analysis a;
    a.guard = true;
    Node m = root;
    a.visit(m, 0.0f);
    if (changed) *changed = a.changed;
    return m;
}

}  // namespace kit
