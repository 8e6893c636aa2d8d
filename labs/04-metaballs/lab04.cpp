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
    // TODO(lab04.t1): the field at p, one bump per ball, as lab04.hpp defines it: finite even
    // at a centre (the kMinD2 clamp), 0 for no balls. A negative radius: std::invalid_argument
    // naming the ball (its index). Slides: "1. The field (lab04.t1)".
    not_implemented("lab04.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. The blocky first attempt (lab04.t2)
// ---------------------------------------------------------------------------------------------

std::vector<unsigned char> classify_cells(const std::function<float(vec2)>& f, const CellGrid& g,
                                          float iso) {
    // TODO(lab04.t2): one flag per cell (cells_x * cells_y of them, row by row from the
    // bottom), 1 when f at the cell's centre is >= iso. An empty grid (cells_x or cells_y < 1,
    // h <= 0): std::invalid_argument. Slides: "2. Blocky (lab04.t2)".
    not_implemented("lab04.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. The case index (lab04.t3)
// ---------------------------------------------------------------------------------------------

int case_index(const std::array<float, 4>& f, float iso) {
    // TODO(lab04.t3): the case 0..15 of a cell from its four corner values: bit k says
    // whether corner k is inside; a corner exactly at iso is inside. Slides: "3. The case
    // index (lab04.t3)" and "The 16 cases".
    not_implemented("lab04.t3");
}

// ---------------------------------------------------------------------------------------------
// 4. The edge crossing (lab04.t4)
// ---------------------------------------------------------------------------------------------

vec2 edge_crossing(vec2 a, vec2 b, float fa, float fb, float iso) {
    // TODO(lab04.t4): where the straight line through (a, fa) and (b, fb) reaches iso. A
    // corner exactly at iso is its own crossing: return a or b itself, bit for bit (the
    // neighbouring cell must find the same point). Slides: "4. The edge crossing (lab04.t4)".
    not_implemented("lab04.t4");
}

vec2 edge_midpoint(vec2 a, vec2 b) {
    // TODO(lab04.t4): the crude variant: the middle of the edge, whatever the values.
    not_implemented("lab04.t4");
}

// ---------------------------------------------------------------------------------------------
// 5. The segments of each case (lab04.t5)
// ---------------------------------------------------------------------------------------------

std::vector<EdgePair> cell_segments(const std::array<float, 4>& f, float iso) {
    // TODO(lab04.t5): the edge pairs of the cell's case: none for 0 and 15, one segment that
    // cuts the inside corners off from the outside ones, two for the saddles 5 and 10, where
    // the mean of the corners (>= iso: the inside corners join through the centre) decides.
    // Edges are numbered 0..3 (lab04.hpp). Slides: "5. Segments and saddles (lab04.t5)".
    not_implemented("lab04.t5");
}

// ---------------------------------------------------------------------------------------------
// 6. Polylines (lab04.x1, optional)
// ---------------------------------------------------------------------------------------------

std::vector<std::vector<vec2>> join_segments(const std::vector<Segment>& segments) {
    // TODO(lab04.x1): every segment used once, in either direction; segments that share an
    // end point (exactly equal) joined; a closed loop repeats its first point at the end.
    // No slide of its own: see "## lab04.x1" in this lab's README.
    not_implemented("lab04.x1");
}

}  // namespace lab04
