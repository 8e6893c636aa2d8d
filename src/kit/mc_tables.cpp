// The marching-cubes tables, derived once from the cube's faces rather than typed in: the edge
// table is what any case implies; the triangle rows come from chaining the faces' cuts.
//
// Layout and numbering are Paul Bourke's ("Polygonising a scalar field", 1994), so code written
// against his widely reproduced edgeTable/triTable reads the same. The edge table is identical
// to his (it is fixed by the case); the triangle rows give the same surfaces with the face rule
// stated in mc_tables.hpp, but may choose other diagonals inside a cube (kit tests check that
// every row is closed, consistently wound and agrees with its faces' cuts).
#include "kit/mc_tables.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <vector>

namespace kit::mc {

namespace {

// The six faces, each as its four corners in order round the face.
constexpr int kFaces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                              {3, 2, 6, 7}, {0, 3, 7, 4}, {1, 2, 6, 5}};

int edge_of(int a, int b) {
    for (int e = 0; e < 12; ++e)
        if ((edge_corners[e][0] == a && edge_corners[e][1] == b) ||
            (edge_corners[e][0] == b && edge_corners[e][1] == a))
            return e;
    throw std::logic_error("mc_tables: corners are not joined by an edge");
}

vec3 edge_midpoint(int e) {
    return 0.5f *
           (vec3(corner_offset[edge_corners[e][0]]) + vec3(corner_offset[edge_corners[e][1]]));
}

bool on_face(int e, int f) {
    for (int i = 0; i < 4; ++i)
        if (edge_of(kFaces[f][i], kFaces[f][(i + 1) % 4]) == e) return true;
    return false;
}

bool share_a_face(int a, int b, int c) {
    for (int f = 0; f < 6; ++f)
        if (on_face(a, f) && on_face(b, f) && on_face(c, f)) return true;
    return false;
}

float min_angle(vec3 a, vec3 b, vec3 c) {
    auto angle = [](vec3 p, vec3 q, vec3 r) {
        return std::acos(clamp(dot(normalize(q - p), normalize(r - p)), -1.0f, 1.0f));
    };
    return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

TriRow derive_row(int c, bool separate_below) {
    auto below = [c](int corner) { return (c >> corner & 1) != 0; };
    // The cut segments of every face: pairs of crossing edges.
    std::vector<int> next_a(12, -1), next_b(12, -1);
    auto link = [&](int e, int g) {
        (next_a[e] < 0 ? next_a[e] : next_b[e]) = g;
        (next_a[g] < 0 ? next_a[g] : next_b[g]) = e;
    };
    for (const auto& face : kFaces) {
        int crossing[4], n = 0;
        for (int i = 0; i < 4; ++i)
            if (below(face[i]) != below(face[(i + 1) % 4])) crossing[n++] = i;
        if (n == 2) {
            link(edge_of(face[crossing[0]], face[(crossing[0] + 1) % 4]),
                 edge_of(face[crossing[1]], face[(crossing[1] + 1) % 4]));
        } else if (n == 4) {  // ambiguous: cut off each corner on the side the rule separates
            for (int i = 0; i < 4; ++i)
                if (below(face[i]) == separate_below)
                    link(edge_of(face[(i + 3) % 4], face[i]), edge_of(face[i], face[(i + 1) % 4]));
        }
    }
    // Chain the segments into loops, orient each toward the corners below, fan it.
    TriRow row;
    row.fill(-1);
    int out = 0;
    std::vector<bool> seen(12, false);
    for (int start = 0; start < 12; ++start) {
        if (next_a[start] < 0 || seen[start]) continue;
        std::vector<int> loop{start};
        seen[start] = true;
        for (int prev = start, e = next_a[start]; e != start;) {
            loop.push_back(e);
            seen[e] = true;
            int n = next_a[e] == prev ? next_b[e] : next_a[e];
            prev = e, e = n;
        }
        vec3 normal(0.0f), toward_below(0.0f);
        for (size_t i = 0; i < loop.size(); ++i) {
            vec3 p = edge_midpoint(loop[i]), q = edge_midpoint(loop[(i + 1) % loop.size()]);
            normal += cross(p, q);  // Newell's area vector
            int a = edge_corners[loop[i]][0], b = edge_corners[loop[i]][1];
            toward_below +=
                (vec3(corner_offset[a]) - vec3(corner_offset[b])) * (below(a) ? 1.0f : -1.0f);
        }
        if (dot(normal, toward_below) < 0) std::reverse(loop.begin(), loop.end());
        const int m = int(loop.size());
        int best = -1;
        float best_angle = -1;
        for (int s = 0; s < m; ++s) {  // the fan start with no triangle flat on a face
            float worst = 10;
            for (int i = 1; i + 1 < m; ++i) {
                int a = loop[s], b = loop[(s + i) % m], d = loop[(s + i + 1) % m];
                worst = share_a_face(a, b, d)
                            ? -1.0f
                            : std::min(worst, min_angle(edge_midpoint(a), edge_midpoint(b),
                                                        edge_midpoint(d)));
            }
            if (worst > best_angle) best_angle = worst, best = s;
        }
        for (int i = 1; i + 1 < m; ++i) {
            if (out + 3 > 3 * max_triangles)
                throw std::logic_error("mc_tables: too many triangles");
            row[out++] = std::int8_t(loop[best]);
            row[out++] = std::int8_t(loop[(best + i) % m]);
            row[out++] = std::int8_t(loop[(best + i + 1) % m]);
        }
    }
    return row;
}

std::array<std::uint16_t, 256> make_edge_table() {
    std::array<std::uint16_t, 256> t{};
    for (int c = 0; c < 256; ++c)
        for (int e = 0; e < 12; ++e)
            if ((c >> edge_corners[e][0] & 1) != (c >> edge_corners[e][1] & 1))
                t[c] |= std::uint16_t(1u << e);
    return t;
}

}  // namespace

std::array<TriRow, 256> derive_tri_table(bool separate_below) {
    std::array<TriRow, 256> t;
    for (int c = 0; c < 256; ++c) t[c] = derive_row(c, separate_below);
    return t;
}

std::array<TriRow, 256> complement_symmetric_tri_table() {
    std::array<TriRow, 256> t = derive_tri_table(true);
    for (int c = 0; c < 256; ++c) {
        if (std::popcount(unsigned(c)) <= 4) continue;
        TriRow row = t[255 - c];  // the complement's triangles, wound the other way
        for (int i = 0; row[i] >= 0; i += 3) std::swap(row[i + 1], row[i + 2]);
        t[c] = row;
    }
    return t;
}

const std::array<std::uint16_t, 256> edge_table = make_edge_table();
const std::array<TriRow, 256> tri_table = derive_tri_table(true);

int triangle_count(int c) {
    int n = 0;
    while (n < max_triangles && tri_table.at(size_t(c))[3 * n] >= 0) ++n;
    return n;
}

}  // namespace kit::mc
