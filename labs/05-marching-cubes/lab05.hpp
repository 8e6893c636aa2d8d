// Lab 05 — marching cubes: what each task's function must do. You fill them in, in lab05.cpp.
// Corners and edges are numbered as in kit/mc_tables.hpp (Paul Bourke's numbering): corner i sits
// at kit::mc::corner_offset[i] of the cube, edge e joins the corners kit::mc::edge_corners[e].
#pragma once

#include "kit/math.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace lab05 {

using namespace kit;  // vec3, ivec3, mix, ... spelled as in GLSL (kit/math.hpp)

/// The field's values at the eight corners of one cube.
using Corners = std::array<float, 8>;

// --- lab05.t1 the cube case -------------------------------------------------------------------
/// The case index 0..255: bit i is set when corner i is below the iso level (v[i] < iso).
/// A value equal to iso is not below (so neighbouring cubes agree); NaN is not below.
int cube_case(const Corners& v, float iso);

// --- lab05.t2 the crossing on an edge ---------------------------------------------------------
/// Where the field crosses iso on the edge from pa (value va) to pb (value vb), by linear
/// interpolation: pa + t (pb - pa) with t = (iso - va) / (vb - va), clamped to [0, 1] so the
/// point never leaves its edge. Guards: va == vb gives the midpoint; so does a t that is NaN
/// (a NaN value, or inf - inf). Never returns a NaN for finite pa, pb.
vec3 edge_crossing(vec3 pa, vec3 pb, float va, float vb, float iso);

// --- lab05.t3 the triangles of a cube ---------------------------------------------------------
/// One triangle of a cube: its corners, and the cube edges they lie on.
struct Triangle {
    vec3 a, b, c;
    std::array<int, 3> edges;
};
/// The triangles of case `cube_case` from the table kit::mc::tri_table, each at the crossing
/// points of its edges (crossing[e] for edge e; the other entries are not used). Wound so the
/// normal cross(b - a, c - a) points to the corners ABOVE iso (out of an SDF's inside); the
/// table's rows are wound the other way. A case outside 0..255 throws std::out_of_range.
std::vector<Triangle> cube_triangles(int cube_case, const std::array<vec3, 12>& crossing);

// --- lab05.x1 (optional) shared vertices ------------------------------------------------------
/// A number for the grid edge under edge `edge` of the cube whose lowest corner is grid point
/// `cell`, in a grid of `points` points per axis: the same for all (up to four) cubes around that
/// grid edge, different for different grid edges. Use 3 * (the linear index
/// (z * ny + y) * nx + x of the edge's lower corner) + its axis (kit::mc::edge_axis).
std::int64_t edge_key(ivec3 cell, int edge, ivec3 points);

}  // namespace lab05
