// A scene as data: a tree of primitives, transforms, CSG and blends (Node), a camera (Scene),
// and the flat program the engine compiles a tree into and evaluates without virtual calls.
#pragma once

#include "kit/camera.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace kit {

enum class NodeKind {
    // primitives (leaves)
    sphere,
    box,
    torus,
    cylinder,
    plane,
    // CSG and blends of the children
    union_,
    intersection,
    subtraction,
    smooth_union,
    // transforms of the point for the children (several children are united)
    translate,
    rotate,
    scale,
    repeat,
    // a plain arithmetic expression of the point (a .vm file's; see Expression)
    expression,
};

/// A function of the point written as arithmetic: one instruction per value, each reading
/// only earlier ones (static single assignment, as in the .vm files of the Prospero challenge,
/// kit/vm_file.hpp). The last instruction is the value of the whole.
struct Expression {
    enum class Op : unsigned char {
        var_x,
        var_y,
        var_z,
        constant,
        add,
        sub,
        mul,
        neg,
        square,
        sqrt,
        min,
        max
    };
    struct Instr {
        Op op;
        int a = 0, b = 0;  ///< the instructions (indices into code) read; `arity` of them
        float c = 0.0f;    ///< constant's value
    };
    std::vector<Instr> code;
    std::vector<std::string> names;     ///< per instruction, its name in the source (may be empty)
    static const char* keyword(Op op);  ///< the .vm opcode: "var-x", "square", ...
    static int arity(Op op);            ///< instructions read: 0, 1 or 2
    /// Throws std::invalid_argument when empty or when an instruction reads itself or a later one.
    void check() const;
    /// The value at p, instruction by instruction (the same floats as a compiled Program).
    float eval(vec3 p) const;
};

/// The scene-file keyword of a kind ("smooth_union"), and whether its distance is exact (by
/// kind: a repeat is exact only for some children, which kit/scene_bounds.hpp decides).
const char* node_keyword(NodeKind kind);
bool node_is_exact(NodeKind kind);

/// One node of a scene tree. Parameters by kind:
///   sphere r=s | box half-extents=v | torus R=v.x r=v.y | cylinder r=v.x half-height=v.y
///   plane normal=v offset=s | smooth_union k=s | translate offset=v
///   rotate world_from_object=rotation (axis=v, degrees=s) | scale factor=s | repeat period=v
///   expression expr (of the point its parent gives it; shared, never changed once built)
struct Node {
    NodeKind kind = NodeKind::union_;
    vec3 v{0.0f};
    float s = 0.0f;
    mat3 rotation{1.0f};
    std::vector<Node> children;
    std::shared_ptr<const Expression> expr;
};

// Builders; each checks its parameters and throws std::invalid_argument naming the bad one.
Node sphere(float r);
Node box(vec3 half_extents);
Node torus(float major_r, float minor_r);
Node cylinder(float r, float half_height);
Node plane(vec3 normal, float offset);
Node unite(std::vector<Node> children);
Node intersect(std::vector<Node> children);
Node subtract(Node from, Node what);
Node smooth_unite(float k, std::vector<Node> children);
Node translate(vec3 offset, Node child);
Node rotate(vec3 axis, float degrees, Node child);
Node scale(float factor, Node child);
Node repeat(vec3 period, Node child);
Node expression(Expression e);  ///< checks it (Expression::check)

struct Scene {
    std::string name;
    Node root;
    Camera camera;
    vec3 light{4.0f, 8.0f, 6.0f};
};

/// The compiled form of a tree: a flat list of instructions over value and point registers.
class Program {
public:
    explicit Program(const Node& root);
    /// The distance (or bound) at p. An empty scene is +infinity everywhere.
    float eval(vec3 p) const;
    float operator()(vec3 p) const { return eval(p); }
    int size() const { return int(code_.size()); }  ///< instructions, the cost of one evaluation
    int result() const { return result_; }          ///< the value register of the distance
    int values() const { return values_; }          ///< value registers
    /// The program the tracers step by: this one, or for a scene with an off-centre repeat the
    /// program of marching_tree(root) (kit/scene_bounds.hpp): the same surface, and values that
    /// never exceed the distance to a neighbouring copy, so a step cannot cross one.
    const Program& marching() const { return march_ ? *march_ : *this; }
    /// True when a node of the tree is unsafe to step by (kit/scene_bounds.hpp: an expression,
    /// a repeat whose copies overlap): its value can exceed the distance and no guard is known,
    /// so the tracers check every step against the program's interval over the step's segment.
    bool steps_checked() const { return checked_; }

    enum class Op : unsigned char {
        sphere,
        box,
        torus,
        cylinder,
        plane,
        min,
        max,
        subtract,
        smooth_min,
        translate,
        rotate,
        scale_point,
        scale_value,
        repeat,
        constant,
        // arithmetic (expression nodes): var_* read point register `point`; add, sub, mul read
        // a and b; neg, square (a * a), sqrt read a
        var_x,
        var_y,
        var_z,
        add,
        sub,
        mul,
        neg,
        square,
        sqrt
    };
    /// Point ops write a point register; every other op writes value register dst.
    static bool is_point_op(Op op) {
        return op == Op::translate || op == Op::rotate || op == Op::scale_point || op == Op::repeat;
    }
    /// The value registers an op reads: 2 (a, b), 1 (a) or 0 (it reads the point or nothing).
    static int value_inputs(Op op) {
        switch (op) {
        case Op::min:
        case Op::max:
        case Op::subtract:
        case Op::smooth_min:
        case Op::add:
        case Op::sub:
        case Op::mul: return 2;
        case Op::scale_value:
        case Op::neg:
        case Op::square:
        case Op::sqrt: return 1;
        default: return 0;
        }
    }
    struct Instr {
        Op op;
        int dst, a, b;  ///< value registers (dst, inputs) or point registers for point ops
        int point;      ///< point register a primitive or point op reads
        vec3 v;
        float s;
        mat3 m;
    };
    const std::vector<Instr>& code() const { return code_; }
    /// Runs an instruction list (this program's, or a shortened one) at p, with `values` and
    /// `points` registers, and returns value register `result`.
    static float run(const std::vector<Instr>& code, int result, int values, int points, vec3 p);

private:
    struct Plain {};  ///< compiles the tree as it is, with no marching program
    Program(const Node& root, Plain);
    int compile(const Node& node, int point);
    std::vector<Instr> code_;
    int values_ = 0, points_ = 1, result_ = 0;
    bool checked_ = false;
    std::shared_ptr<const Program> march_;
};

/// A distance function of a point, for the operators that take one (uniform scale).
using SdfFn = std::function<float(vec3)>;

/// Evaluates a tree node by node with the functions of `Ops` (a lab fills them with the
/// student's functions, so the student's code renders any scene). Plain and slow.
struct SdfOps {
    std::function<float(vec3 p, float r)> sphere;
    std::function<float(vec3 p, vec3 b)> box;
    std::function<float(vec3 p, vec2 t)> torus;
    std::function<float(vec3 p, float r, float h)> cylinder;
    std::function<float(float a, float b)> op_union, op_intersection, op_subtraction;
    std::function<float(float a, float b, float k)> op_smooth_union;
    /// The object-space point of a world point, for a rigid world_from_object (R, t).
    std::function<vec3(vec3 p, mat3 rotation, vec3 translation)> op_rigid;
    std::function<float(vec3 p, float s, const SdfFn& sdf)> op_scale;
    std::function<vec3(vec3 p, vec3 period)> op_repeat;
};
float eval_tree(const Node& node, vec3 p, const SdfOps& ops);
/// The engine's own functions in SdfOps form (for tests and as the reference).
const SdfOps& engine_ops();

}  // namespace kit
