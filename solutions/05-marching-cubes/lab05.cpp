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
    int index = 0;
    for (int i = 0; i < 8; ++i)
        if (v[i] < iso) index |= 1 << i;  // NaN < iso is false: not below
    return index;
}

// ---------------------------------------------------------------------------------------------
// 2. The crossing on an edge (lab05.t2): linear interpolation, guarded
// ---------------------------------------------------------------------------------------------

vec3 edge_crossing(vec3 pa, vec3 pb, float va, float vb, float iso) {
    if (va == vb) return 0.5f * (pa + pb);
    float t = (iso - va) / (vb - va);
    if (std::isnan(t)) return 0.5f * (pa + pb);
    t = clamp(t, 0.0f, 1.0f);
    return pa + t * (pb - pa);
}

// ---------------------------------------------------------------------------------------------
// 3. The triangles of a cube (lab05.t3): read the table
// ---------------------------------------------------------------------------------------------

std::vector<Triangle> cube_triangles(int cube_case, const std::array<vec3, 12>& crossing) {
    if (cube_case < 0 || cube_case > 255)
        throw std::out_of_range("cube_triangles: case " + std::to_string(cube_case) +
                                " is not in 0..255");
    const kit::mc::TriRow& row = kit::mc::tri_table[cube_case];
    std::vector<Triangle> out;
    for (int i = 0; row[i] >= 0; i += 3) {
        int e0 = row[i], e1 = row[i + 2], e2 = row[i + 1];  // reversed: normals toward above
        out.push_back({crossing[e0], crossing[e1], crossing[e2], {e0, e1, e2}});
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// 4. Shared vertices (lab05.x1, optional): one number per grid edge
// ---------------------------------------------------------------------------------------------

std::int64_t edge_key(ivec3 cell, int edge, ivec3 points) {
    ivec3 p = cell + kit::mc::corner_offset[kit::mc::edge_corners[edge][0]];
    std::int64_t index = (std::int64_t(p.z) * points.y + p.y) * points.x + p.x;
    return 3 * index + kit::mc::edge_axis[edge];
}

}  // namespace lab05
