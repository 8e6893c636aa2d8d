// Lab 04 — 2D metaballs and marching squares: what each task's function must do. You fill them
// in, in lab04.cpp. Conventions (the slides', the engine's kit/contour.hpp):
//   corners of a cell, counter-clockwise from bottom-left: 0 (x0, y0), 1 (x1, y0), 2 (x1, y1),
//   3 (x0, y1); edge k joins corner k and corner k+1 (mod 4): 0 bottom, 1 right, 2 top, 3 left.
//   A corner is inside when f >= iso (the field is large inside a metaball), so a corner exactly
//   at iso is inside.
#pragma once

#include "kit/math.hpp"

#include <array>
#include <functional>
#include <vector>

namespace lab04 {

using namespace kit;  // vec2, length, dot, ... spelled as in GLSL (kit/math.hpp)

/// One metaball: centre c, radius r.
struct Ball {
    vec2 c{0.0f};
    float r = 0.0f;
};

/// The smallest squared distance the field divides by, so f stays finite at a centre.
inline constexpr float kMinD2 = 1e-12f;

// --- lab04.t1 the metaball field ---------------------------------------------------------
/// f(p) = sum over the balls of r^2 / max(|p - c|^2, kMinD2); 0 for no balls.
/// Throws std::invalid_argument (naming the ball) for a negative radius.
float metaball(vec2 p, const std::vector<Ball>& balls);

// --- lab04.t2 the blocky first attempt: one value per cell --------------------------------
/// A grid of square cells: cell (i, j) spans lo + h * (i, j) .. lo + h * (i + 1, j + 1).
struct CellGrid {
    vec2 lo{0.0f};
    float h = 1.0f;
    int cells_x = 0, cells_y = 0;
};
/// One flag per cell, row by row from the bottom (index j * cells_x + i): 1 when f at the
/// cell's centre is >= iso, else 0. Throws std::invalid_argument for cells_x or cells_y < 1
/// or h <= 0 (an empty grid).
std::vector<unsigned char> classify_cells(const std::function<float(vec2)>& f, const CellGrid& g,
                                          float iso);

// --- lab04.t3 the case index -------------------------------------------------------------
/// 0..15: bit k set when corner k is inside (f[k] >= iso).
int case_index(const std::array<float, 4>& f, float iso);

// --- lab04.t4 where the contour crosses an edge ------------------------------------------
/// The point on segment a..b where the linear interpolation of the values fa (at a) and fb
/// (at b) equals iso. Exactly a when fa == iso, exactly b when fb == iso. Called only when
/// the edge is crossed (one end inside, one outside).
vec2 edge_crossing(vec2 a, vec2 b, float fa, float fb, float iso);
/// The crude variant: the middle of the edge, whatever the values.
vec2 edge_midpoint(vec2 a, vec2 b);

// --- lab04.t5 the segments of a cell ------------------------------------------------------
/// A segment of a cell, from the crossing on edge `from` to the crossing on edge `to`.
struct EdgePair {
    int from = 0, to = 0;
};
/// The segments of the cell with corner values f: none (cases 0 and 15), one, or two (the
/// saddles 5 and 10). Saddles: the value at the cell centre, taken as the mean of the four
/// corners, decides: mean >= iso joins the two inside corners through the centre. The
/// direction of a segment is free (the engine puts the inside on the left).
std::vector<EdgePair> cell_segments(const std::array<float, 4>& f, float iso);

// --- lab04.x1 (optional) joining segments into polylines ------------------------------------
struct Segment {
    vec2 a{0.0f}, b{0.0f};
};
/// Joins segments that share an end point (exactly equal coordinates: neighbouring cells
/// compute the same crossing) into polylines. A closed polyline repeats its first point at the
/// end. Every segment is used once, in either direction.
std::vector<std::vector<vec2>> join_segments(const std::vector<Segment>& segments);

}  // namespace lab04
