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
    // TODO(lab05.t1): start from 0 and set bit i (1 << i) for every corner i whose value is
    // below iso. Use <, not <=: a value equal to iso is not below, and neither is NaN.
    not_implemented("lab05.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. The crossing on an edge (lab05.t2): linear interpolation, guarded
// ---------------------------------------------------------------------------------------------

vec3 edge_crossing(vec3 pa, vec3 pb, float va, float vb, float iso) {
    // TODO(lab05.t2): t = (iso - va) / (vb - va), the point pa + t * (pb - pa). Guards first:
    // va == vb has no single crossing (return the midpoint), a NaN t too; clamp t to [0, 1].
    not_implemented("lab05.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. The triangles of a cube (lab05.t3): read the table
// ---------------------------------------------------------------------------------------------

std::vector<Triangle> cube_triangles(int cube_case, const std::array<vec3, 12>& crossing) {
    // TODO(lab05.t3): throw std::out_of_range for a case outside 0..255. Then walk
    // kit::mc::tri_table[cube_case] three edges at a time until -1; each triple is a triangle
    // at crossing[e]. The table's normals point below iso: swap two corners to point above.
    not_implemented("lab05.t3");
}

// ---------------------------------------------------------------------------------------------
// 4. Shared vertices (lab05.x1, optional): one number per grid edge
// ---------------------------------------------------------------------------------------------

std::int64_t edge_key(ivec3 cell, int edge, ivec3 points) {
    // TODO(lab05.x1): the grid point of the edge's lower corner is
    // cell + kit::mc::corner_offset[kit::mc::edge_corners[edge][0]]; number it
    // (z * ny + y) * nx + x with points = (nx, ny, nz); the key is 3 * that + the edge's axis.
    not_implemented("lab05.x1");
}

}  // namespace lab05
