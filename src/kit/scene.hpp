// A scene as data: a tree of primitives, transforms, CSG and blends (Node), a camera (Scene),
// and the flat program the engine compiles a tree into and evaluates without virtual calls.
#pragma once

#include "kit/camera.hpp"

#include <functional>
#include <string>
#include <vector>

namespace kit {

enum class NodeKind {
    // primitives (leaves)
    sphere, box, torus, cylinder, plane,
    // CSG and blends of the children
    union_, intersection, subtraction, smooth_union,
    // transforms of the point for the children (several children are united)
    translate, rotate, scale, repeat,
};

/// The scene-file keyword of a kind ("smooth_union"), and whether its distance is exact.
const char* node_keyword(NodeKind kind);
bool node_is_exact(NodeKind kind);

/// One node of a scene tree. Parameters by kind:
///   sphere r=s | box half-extents=v | torus R=v.x r=v.y | cylinder r=v.x half-height=v.y
///   plane normal=v offset=s | smooth_union k=s | translate offset=v
///   rotate world_from_object=rotation (axis=v, degrees=s) | scale factor=s | repeat period=v
struct Node {
    NodeKind kind = NodeKind::union_;
    vec3 v{0.0f};
    float s = 0.0f;
    mat3 rotation{1.0f};
    std::vector<Node> children;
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

    enum class Op : unsigned char {
        sphere, box, torus, cylinder, plane, min, max, subtract, smooth_min,
        translate, rotate, scale_point, scale_value, repeat, constant
    };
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
    int compile(const Node& node, int point);
    std::vector<Instr> code_;
    int values_ = 0, points_ = 1, result_ = 0;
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
