// Lab 05 — marching cubes. Your file: fill in the tasks below, in order.
//
// Goals: turn the eight corner values of one cube into a case index, place the surface's
// crossing on each edge that changes sign, and read the cube's triangles from the table; then
// (optional) share each crossing between the cubes around its edge, for a watertight mesh.
// Tasks: lab05.t1 cube case, lab05.t2 edge crossing, lab05.t3 cube triangles,
//        lab05.x1 (optional) shared vertices.
// Run:  ./labkit build && build/student/bin/lab05-marching-cubes      (window; H for help)
// Test: ./labkit grade lab05
#include "lab05.hpp"

#include "kit/mc_tables.hpp"
#include "kit/task.hpp"

#include <stdexcept>
#include <string>

namespace lab05 {

// ---------------------------------------------------------------------------------------------
// 1. The cube case (lab05.t1): which corners are below the iso level
// ---------------------------------------------------------------------------------------------

int cube_case(const Corners& v, float iso) {
    // TODO(lab05.t1): return the case index 0..255 of the eight corner values: bit i says
    // whether corner i (numbered as in kit::mc::corner_offset) is below iso. "Below" is strict:
    // a value equal to iso is not below (so two cubes sharing a corner agree), and neither is
    // NaN. Slides: 05-marching-cubes, "1. The cube case".
    not_implemented("lab05.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. The crossing on an edge (lab05.t2): linear interpolation, guarded
// ---------------------------------------------------------------------------------------------

vec3 edge_crossing(vec3 pa, vec3 pb, float va, float vb, float iso) {
    // TODO(lab05.t2): return the point of the edge pa..pb where the straight line through
    // (pa, va) and (pb, vb) reaches iso. Stay on the edge (never outside pa..pb); where there is
    // no single answer (equal values, or a NaN on the way) return the edge's midpoint; never a
    // NaN for finite pa, pb. Slides: "2. The crossing on an edge".
    not_implemented("lab05.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. The triangles of a cube (lab05.t3): read the table
// ---------------------------------------------------------------------------------------------

std::vector<Triangle> cube_triangles(int cube_case, const std::array<vec3, 12>& crossing) {
    // TODO(lab05.t3): return the triangles of case `cube_case` as kit::mc::tri_table lists
    // them (edge numbers, ended by -1), each corner at crossing[edge], with the edges it lies
    // on. Wind each so cross(b - a, c - a) points to the corners above iso: the table's rows
    // point the other way. A case outside 0..255 throws std::out_of_range. Slides: "3. The
    // triangles of a cube".
    not_implemented("lab05.t3");
}

// ---------------------------------------------------------------------------------------------
// 4. Shared vertices (lab05.x1, optional): one number per grid edge
// ---------------------------------------------------------------------------------------------

std::int64_t edge_key(ivec3 cell, int edge, ivec3 points) {
    // TODO(lab05.x1): return one number per grid edge: the cubes around a grid edge (up to
    // four, each seeing it as a different cube edge) must get the same number, different grid
    // edges different numbers, for any grid of `points` points per axis (lab05.hpp says how
    // to count). kit::mc has the corners of each edge and its axis. Slides: "lab05.x1: share
    // the crossings".
    not_implemented("lab05.x1");
}

}  // namespace lab05
