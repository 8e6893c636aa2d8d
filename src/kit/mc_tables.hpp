// The marching-cubes tables: corner and edge numbering, the edge table and the triangle table,
// in the layout of Paul Bourke, "Polygonising a scalar field" (1994), widely reproduced.
#pragma once

#include "kit/math.hpp"

#include <array>
#include <cstdint>

namespace kit::mc {

// Numbering (Bourke's): corners 0..3 go round the bottom face (z = 0), 4..7 the top face;
// bit i of a case index is set when corner i is below the iso level (value < iso).
//
//        7 -------- 6          edges  0: 0-1   1: 1-2   2: 2-3   3: 3-0   (bottom)
//       /|         /|                 4: 4-5   5: 5-6   6: 6-7   7: 7-4   (top)
//      4 -------- 5 |                 8: 0-4   9: 1-5  10: 2-6  11: 3-7   (vertical)
//      | 3 -------|-2
//      |/         |/        y
//      0 -------- 1         |/ x     z up out of the bottom face
//
/// The offset of corner i from the cube's lowest corner (0 or 1 per axis).
inline constexpr std::array<ivec3, 8> corner_offset{
    {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
/// The two corners of edge e, the lower-coordinate corner first.
inline constexpr std::array<std::array<int, 2>, 12> edge_corners{{{0, 1},
                                                                  {1, 2},
                                                                  {3, 2},
                                                                  {0, 3},
                                                                  {4, 5},
                                                                  {5, 6},
                                                                  {7, 6},
                                                                  {4, 7},
                                                                  {0, 4},
                                                                  {1, 5},
                                                                  {2, 6},
                                                                  {3, 7}}};
/// The axis edge e runs along: 0 x, 1 y, 2 z.
inline constexpr std::array<int, 12> edge_axis{0, 1, 0, 1, 0, 1, 0, 1, 2, 2, 2, 2};

/// The most triangles one cube makes (rows of tri_table hold 3 * max_triangles edges).
inline constexpr int max_triangles = 5;
using TriRow = std::array<std::int8_t, 3 * max_triangles + 1>;  ///< edge triples, then -1

/// Bit e set when edge e of case c crosses the iso level (its corners are on both sides).
/// Identical to Bourke's edgeTable (it follows from the case alone).
extern const std::array<std::uint16_t, 256> edge_table;
/// The triangles of case c as edge triples, -1 after the last. Wound as Bourke's rows are:
/// the normal cross(b - a, c - a) points toward the corners BELOW the iso level.
extern const std::array<TriRow, 256> tri_table;
/// Number of triangles of case c (0..5).
int triangle_count(int c);

/// How the rows were made (see mc_tables.cpp): every face is cut by the marching-squares rule
/// "separate the corners below iso" (also on the 4-crossing, ambiguous faces), the cut loops
/// are chained round the cube and fanned. A face's cut depends on its 4 corners only, so two
/// cubes sharing a face always agree: no cracks. Exposed so tests can re-derive and compare.
std::array<TriRow, 256> derive_tri_table(bool separate_below_on_ambiguous_faces = true);
/// The 1987 table of Lorensen and Cline: cases with more than 4 corners below use the
/// triangles of their complement, reversed. Ambiguous faces then disagree between
/// neighbouring cubes: cracks. Kept for the report's ambiguous-face demonstration.
std::array<TriRow, 256> complement_symmetric_tri_table();

}  // namespace kit::mc
