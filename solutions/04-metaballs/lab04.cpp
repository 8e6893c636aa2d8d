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
    float f = 0.0f;
    for (size_t i = 0; i < balls.size(); ++i) {
        const Ball& b = balls[i];
        if (b.r < 0.0f)
            throw std::invalid_argument("ball " + std::to_string(i) + ": radius " +
                                        std::to_string(b.r) + " is negative");
        vec2 d = p - b.c;
        f += b.r * b.r / max(dot(d, d), kMinD2);
    }
    return f;
}

// ---------------------------------------------------------------------------------------------
// 2. The blocky first attempt (lab04.t2)
// ---------------------------------------------------------------------------------------------

std::vector<unsigned char> classify_cells(const std::function<float(vec2)>& f, const CellGrid& g,
                                          float iso) {
    if (g.cells_x < 1 || g.cells_y < 1 || !(g.h > 0.0f))
        throw std::invalid_argument("classify_cells: empty grid (cells_x, cells_y >= 1, h > 0)");
    std::vector<unsigned char> inside(size_t(g.cells_x) * g.cells_y);
    for (int j = 0; j < g.cells_y; ++j)
        for (int i = 0; i < g.cells_x; ++i) {
            vec2 centre = g.lo + g.h * vec2(float(i) + 0.5f, float(j) + 0.5f);
            inside[size_t(j) * g.cells_x + i] = f(centre) >= iso ? 1 : 0;
        }
    return inside;
}

// ---------------------------------------------------------------------------------------------
// 3. The case index (lab04.t3)
// ---------------------------------------------------------------------------------------------

int case_index(const std::array<float, 4>& f, float iso) {
    int index = 0;
    for (int k = 0; k < 4; ++k)
        if (f[k] >= iso) index |= 1 << k;
    return index;
}

// ---------------------------------------------------------------------------------------------
// 4. The edge crossing (lab04.t4)
// ---------------------------------------------------------------------------------------------

vec2 edge_crossing(vec2 a, vec2 b, float fa, float fb, float iso) {
    if (fa == iso) return a;
    if (fb == iso) return b;
    float t = (iso - fa) / (fb - fa);
    return a + t * (b - a);
}

vec2 edge_midpoint(vec2 a, vec2 b) { return 0.5f * (a + b); }

// ---------------------------------------------------------------------------------------------
// 5. The segments of each case (lab04.t5)
// ---------------------------------------------------------------------------------------------

std::vector<EdgePair> cell_segments(const std::array<float, 4>& f, float iso) {
    int c = 0;
    for (int k = 0; k < 4; ++k)
        if (f[k] >= iso) c |= 1 << k;
    auto in = [&](int k) { return (c >> (k & 3)) & 1; };
    if (c == 0 || c == 15) return {};
    if (c == 5 || c == 10) {  // saddle: does the centre join the two inside corners?
        bool joined = (f[0] + f[1] + f[2] + f[3]) * 0.25f >= iso;
        int k = c == 5 ? 0 : 1;  // the first inside corner; k + 2 is the other
        if (joined)
            return {{k, (k + 1) & 3}, {(k + 2) & 3, (k + 3) & 3}};  // cut off the outside ones
        return {{k, (k + 3) & 3}, {(k + 2) & 3, (k + 1) & 3}};      // cut off the inside ones
    }
    // One run of inside corners, first .. last: cut it off between the edge leaving the last
    // inside corner and the edge arriving at the first.
    int first = 0;
    while (!(in(first) && !in(first + 3))) ++first;
    int last = first;
    while (in(last + 1)) ++last;
    return {{last & 3, (first + 3) & 3}};
}

// ---------------------------------------------------------------------------------------------
// 6. Polylines (lab04.x1, optional)
// ---------------------------------------------------------------------------------------------

std::vector<std::vector<vec2>> join_segments(const std::vector<Segment>& segments) {
    auto key = [](vec2 p) { return std::make_pair(p.x, p.y); };
    std::multimap<std::pair<float, float>, size_t> at;  // end point -> segments touching it
    for (size_t i = 0; i < segments.size(); ++i) {
        at.insert({key(segments[i].a), i});
        at.insert({key(segments[i].b), i});
    }
    std::vector<bool> used(segments.size(), false);
    auto next = [&](vec2 p) -> long {  // an unused segment touching p
        auto [lo, hi] = at.equal_range(key(p));
        for (auto it = lo; it != hi; ++it)
            if (!used[it->second]) return long(it->second);
        return -1;
    };
    auto extend = [&](std::vector<vec2>& line) {
        for (long s = next(line.back()); s >= 0; s = next(line.back())) {
            used[s] = true;
            line.push_back(segments[s].a == line.back() ? segments[s].b : segments[s].a);
        }
    };
    std::vector<std::vector<vec2>> lines;
    for (size_t i = 0; i < segments.size(); ++i) {
        if (used[i]) continue;
        used[i] = true;
        std::vector<vec2> line{segments[i].a, segments[i].b};
        extend(line);
        if (line.back() != line.front()) {  // open: grow the other end too
            std::reverse(line.begin(), line.end());
            extend(line);
        }
        lines.push_back(line);
    }
    return lines;
}

}  // namespace lab04
