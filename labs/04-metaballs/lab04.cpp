// Lab 04 — 2D metaballs and marching squares. Your file: fill in the tasks below, in order.
//
// Goals: write the metaball field, see why classifying whole cells looks blocky, then build
// marching squares piece by piece: the case index of a cell, where the contour crosses an
// edge, and the segments of each case, saddles included.
// Tasks: lab04.t1 field, lab04.t2 blocky cells, lab04.t3 case index, lab04.t4 edge crossing,
//        lab04.t5 segments per case, lab04.x1 (optional) polylines.
// Run:  ./labkit build && build/student/bin/lab04-metaballs      (window; H for help)
// Test: ./labkit grade lab04
#include "lab04.hpp"

#include "kit/task.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace lab04 {

// ---------------------------------------------------------------------------------------------
// 1. The metaball field (lab04.t1)
// ---------------------------------------------------------------------------------------------

float metaball(vec2 p, const std::vector<Ball>& balls) {
    // TODO(lab04.t1): sum r^2 / max(dot(d, d), kMinD2) over the balls, d = p - c;
    // throw std::invalid_argument naming the ball when a radius is negative.
    not_implemented("lab04.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. The blocky first attempt (lab04.t2)
// ---------------------------------------------------------------------------------------------

std::vector<unsigned char> classify_cells(const std::function<float(vec2)>& f, const CellGrid& g,
                                          float iso) {
    // TODO(lab04.t2): reject an empty grid (std::invalid_argument); then one flag per cell,
    // row by row from the bottom: f at the centre lo + h * (i + 0.5, j + 0.5) >= iso.
    not_implemented("lab04.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. The case index (lab04.t3)
// ---------------------------------------------------------------------------------------------

int case_index(const std::array<float, 4>& f, float iso) {
    // TODO(lab04.t3): set bit k when corner k is inside (f[k] >= iso).
    not_implemented("lab04.t3");
}

// ---------------------------------------------------------------------------------------------
// 4. The edge crossing (lab04.t4)
// ---------------------------------------------------------------------------------------------

vec2 edge_crossing(vec2 a, vec2 b, float fa, float fb, float iso) {
    // TODO(lab04.t4): t = (iso - fa) / (fb - fa), then a + t * (b - a); return a or b
    // themselves when fa or fb equals iso (so a corner at iso is exactly that corner).
    not_implemented("lab04.t4");
}

vec2 edge_midpoint(vec2 a, vec2 b) {
    // TODO(lab04.t4): the middle of a..b.
    not_implemented("lab04.t4");
}

// ---------------------------------------------------------------------------------------------
// 5. The segments of each case (lab04.t5)
// ---------------------------------------------------------------------------------------------

std::vector<EdgePair> cell_segments(const std::array<float, 4>& f, float iso) {
    // TODO(lab04.t5): compute the case index; cases 0 and 15 have no segment; a run of
    // inside corners first..last is cut off from edge `last` to edge `first - 1` (mod 4); the
    // saddles 5 and 10 give two segments, and the mean of the corners decides which two.
    not_implemented("lab04.t5");
}

// ---------------------------------------------------------------------------------------------
// 6. Polylines (lab04.x1, optional)
// ---------------------------------------------------------------------------------------------

std::vector<std::vector<vec2>> join_segments(const std::vector<Segment>& segments) {
    // TODO(lab04.x1): start from an unused segment, keep appending an unused segment that
    // touches the last point (in either direction), then grow the other end if it is open.
    not_implemented("lab04.x1");
}

}  // namespace lab04
