// Which nodes of a scene are exact distances, which only bounds, and which a tracer cannot step
// by as they are (a repeat whose child is off-centre or wider than its cell), and the tree the
// tracers step by instead: each such repeat with a guard, the distance to its neighbours' boxes.
#pragma once

#include "kit/scene.hpp"

#include <string>
#include <vector>

namespace kit {

/// What a node's value promises about the distance to its surface.
enum class Bound {
    exact,    ///< the distance itself (outside at least)
    bound,    ///< at most the distance: sphere tracing steps by it safely
    guarded,  ///< can exceed the distance (a repeat's off-centre child): the tracers step by it
              ///< only limited by the guard, the distance to the neighbouring copies' boxes
    unsafe    ///< can exceed the distance and no guard is derived: a step by it may cross the
              ///< surface, so the tracers prove each step clear (Program::steps_checked)
};
const char* bound_name(Bound b);  ///< "exact", "bound", "guarded", "unsafe"

/// One node that is not an exact distance, or a repeat (each repeat is said, exact or not).
struct NodeBound {
    std::string path;  ///< "union > repeat 2 100 100": the node's ancestors and the node
    Bound bound = Bound::exact;
    std::string why;  ///< one line, in the course's words
};

struct SceneBounds {
    std::vector<NodeBound> nodes;  ///< in tree order
    Bound worst() const;           ///< the scene's own: exact when `nodes` is empty of the others
    /// One line for the window's caption and stdout when a tracer cannot step by the scene as
    /// it is (guarded or unsafe nodes), else "".
    std::string hint() const;
    /// A Markdown table of `nodes` (for a --report), or a line saying every node is exact.
    std::string markdown() const;
};

/// Decides each node from what it holds: the box its child's surface lies in (computed from
/// the primitives' sizes and the transforms over them), whether the child is mirror-symmetric
/// about the cell's centre planes, and half the period. A repeat is as exact as its child when,
/// on every axis, the child is symmetric and fits in half a period (then its own copy is the
/// nearest), or does not change along that axis; guarded when the child's box fits inside the
/// cell with room on each side; unsafe otherwise (copies that overlap, an unbounded child, an
/// expression: no distance the kit can prove).
SceneBounds scene_bounds(const Node& root);

/// The tree the tracers step by: `root` with each guarded repeat's children in a union with the
/// guard (an expression of the cell point: the distance to the boxes of the neighbouring copies,
/// never more than the true distance to them). Its surface is root's; off it, its values are at
/// most root's. `changed` (when given) says whether any repeat was guarded.
Node marching_tree(const Node& root, bool* changed = nullptr);

}  // namespace kit
