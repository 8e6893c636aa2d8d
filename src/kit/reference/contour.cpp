// Marching squares: the case table, the fast whole-grid pass (rows classified as bit masks,
// only crossed cells visited, shared crossings, all cores), blocky outlines, joining, files.
//
// Contents
//   1. One cell            case index, saddle rule, table, edge crossing
//   2. The fast pass       bit rows, the cell kernel with the corner-at-iso policy, threads
//   3. Blocky outlines
//   4. Polylines and files
#include "kit/contour.hpp"

#include "kit/canvas.hpp"
#include "kit/parallel.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <unordered_map>

namespace kit {

// --- 1. One cell ---------------------------------------------------------------------------

int ms_case_index(const std::array<double, 4>& f, double iso) {
    int c = 0;
    for (int k = 0; k < 4; ++k)
        if (f[k] >= iso) c |= 1 << k;
    return c;
}

bool ms_centre_inside(const std::array<double, 4>& f, double iso) {
    return (f[0] + f[1] + f[2] + f[3]) * 0.25 >= iso;
}

std::vector<EdgePair> ms_case_edges(int c, bool centre_inside) {
    if (c < 0 || c > 15)
        throw std::invalid_argument("case index " + std::to_string(c) + ": expected 0..15");
    if (c == 0 || c == 15) return {};
    // Saddles: either the inside corners are joined through the centre (cut off the outside
    // corners k: from edge k-1 to edge k) or not (cut off each inside corner k: k to k-1).
    if (c == 5)
        return centre_inside ? std::vector<EdgePair>{{0, 1}, {2, 3}}
                             : std::vector<EdgePair>{{0, 3}, {2, 1}};
    if (c == 10)
        return centre_inside ? std::vector<EdgePair>{{3, 0}, {1, 2}}
                             : std::vector<EdgePair>{{1, 0}, {3, 2}};
    // One run of consecutive inside corners first..last: the segment runs from the edge leaving
    // the last inside corner to the edge arriving at the first, so the inside is on its left.
    auto in = [&](int k) { return (c >> (k & 3)) & 1; };
    int first = 0;
    while (!(in(first) && !in(first + 3))) ++first;
    int last = first;
    while (in(last + 1)) ++last;
    return {{last & 3, (first + 3) & 3}};
}

std::array<int, 2> ms_edge_corners(int edge) { return {edge & 3, (edge + 1) & 3}; }

dvec2 ms_edge_crossing(dvec2 a, dvec2 b, double fa, double fb, double iso) {
    if (fa == iso) return a;
    if (fb == iso) return b;
    double t = (iso - fa) / (fb - fa);
    return a + t * (b - a);
}

const char* contour_method_name(ContourMethod m) {
    switch (m) {
    case ContourMethod::blocky: return "blocky";
    case ContourMethod::midpoint: return "midpoint";
    case ContourMethod::interpolated: return "interpolated";
    }
    return "?";
}

// --- 2. The fast pass ----------------------------------------------------------------------

namespace {

using Key = std::int64_t;
inline Key corner_key(long c) { return -(Key(c) + 1); }

// The oriented segments of every case, both saddle resolutions: [case][centre_inside].
struct Table {
    EdgePair e[16][2][2];
    int n[16][2];
    Table() {
        for (int c = 0; c < 16; ++c)
            for (int s = 0; s < 2; ++s) {
                auto v = ms_case_edges(c, s != 0);
                n[c][s] = int(v.size());
                for (size_t i = 0; i < v.size(); ++i) e[c][s][i] = v[i];
            }
    }
};
const Table& table() {
    static const Table t;
    return t;
}

// Everything one thread writes: its points (with keys) and segments, in row order.
struct Part {
    std::vector<dvec2> points;
    std::vector<Key> keys;
    std::vector<std::array<int, 2>> segments;
    std::unordered_map<Key, int> index;  // key -> local point, so a crossing is computed once
    long crossed = 0, skipped = 0, dropped = 0;
};

struct Pass {
    const double* v;
    int nx, ny;
    double iso;
    dvec2 origin, spacing;
    bool midpoint;

    double at(int ix, int iy) const { return v[size_t(iy) * nx + ix]; }
    bool outside(int ix, int iy) const {
        double f = at(ix, iy);
        return std::isfinite(f) && f < iso;
    }
    dvec2 corner(int ix, int iy) const { return origin + spacing * dvec2(ix, iy); }

    // The point of edge k of cell (ix, iy), computed in the edge's canonical direction (low
    // corner to high corner), so both cells sharing the edge get the same bits.
    int crossing(Part& part, int ix, int iy, int k, const double f[4]) const {
        static constexpr int A[4] = {0, 1, 3, 0}, B[4] = {1, 2, 2, 3};
        int ax = ix + (k == 1), ay = iy + (k == 2);  // low corner
        bool horizontal = (k == 0 || k == 2);
        double fa = f[A[k]], fb = f[B[k]];
        long ca = long(ay) * nx + ax, cb = ca + (horizontal ? 1 : nx);
        Key key;
        double t = 0.5;
        if (midpoint) key = 2 * Key(ca) + (horizontal ? 0 : 1);
        else if (fa == iso) key = corner_key(ca), t = 0;
        else if (fb == iso) key = corner_key(cb), t = 1;
        else key = 2 * Key(ca) + (horizontal ? 0 : 1), t = (iso - fa) / (fb - fa);
        auto [it, fresh] = part.index.try_emplace(key, int(part.points.size()));
        if (fresh) {
            dvec2 p;
            if (t == 0) p = corner(ax, ay);
            else if (t == 1) p = corner(horizontal ? ax + 1 : ax, horizontal ? ay : ay + 1);
            else if (horizontal) p = {origin.x + spacing.x * (ax + t), origin.y + spacing.y * ay};
            else p = {origin.x + spacing.x * ax, origin.y + spacing.y * (ay + t)};
            part.points.push_back(p);
            part.keys.push_back(key);
        }
        return it->second;
    }

    // A segment along cell edge `e` (both its corners exactly at iso) is a zero-width ridge
    // when the neighbour across e exists and has both far corners outside: it emits the same
    // segment reversed, and both are dropped.
    bool ridge(int ix, int iy, int e) const {
        switch (e) {
        case 0: return iy > 0 && outside(ix, iy - 1) && outside(ix + 1, iy - 1);
        case 1: return ix + 2 < nx && outside(ix + 2, iy) && outside(ix + 2, iy + 1);
        case 2: return iy + 2 < ny && outside(ix, iy + 2) && outside(ix + 1, iy + 2);
        default: return ix > 0 && outside(ix - 1, iy) && outside(ix - 1, iy + 1);
        }
    }

    void cell(Part& part, int ix, int iy) const {
        double f[4] = {at(ix, iy), at(ix + 1, iy), at(ix + 1, iy + 1), at(ix, iy + 1)};
        ++part.crossed;
        if (!(std::isfinite(f[0]) && std::isfinite(f[1]) && std::isfinite(f[2]) &&
              std::isfinite(f[3]))) {
            ++part.skipped;
            return;
        }
        int c = (f[0] >= iso) | (f[1] >= iso) << 1 | (f[2] >= iso) << 2 | (f[3] >= iso) << 3;
        int s = (c == 5 || c == 10) ? ((f[0] + f[1] + f[2] + f[3]) * 0.25 >= iso) : 0;
        const Table& tb = table();
        for (int i = 0; i < tb.n[c][s]; ++i) {
            EdgePair ep = tb.e[c][s][i];
            int a = crossing(part, ix, iy, ep.from, f), b = crossing(part, ix, iy, ep.to, f);
            Key ka = part.keys[a], kb = part.keys[b];
            if (ka == kb) {
                ++part.dropped;
                continue;
            }
            if (!midpoint && ka < 0 && kb < 0) {
                // Both ends on corners: along which cell edge, if any?
                long c0 = long(iy) * nx + ix;
                long corners[4] = {c0, c0 + 1, c0 + 1 + nx, c0 + nx};
                int ia = -1, ib = -1;
                for (int k = 0; k < 4; ++k) {
                    if (corner_key(corners[k]) == ka) ia = k;
                    if (corner_key(corners[k]) == kb) ib = k;
                }
                int e = ((ia + 1) & 3) == ib ? ia : ((ib + 1) & 3) == ia ? ib : -1;
                if (e >= 0 && ridge(ix, iy, e)) {
                    ++part.dropped;
                    continue;
                }
            }
            part.segments.push_back({a, b});
        }
    }

    // Corner row iy as bit masks: in (f >= iso) and bad (NaN or Inf), 64 corners a word.
    void classify(int iy, std::vector<std::uint64_t>& in, std::vector<std::uint64_t>& bad) const {
        const double* row = v + size_t(iy) * nx;
        int words = int(in.size());
        for (int w = 0; w < words; ++w) {
            int n = std::min(64, nx - 64 * w);
            const double* r = row + 64 * w;
            std::uint64_t m = 0, b = 0;
            for (int k = 0; k < n; ++k) {
                m |= std::uint64_t(r[k] >= iso) << k;
                b |= std::uint64_t(!(std::abs(r[k]) <= 1.7976931348623157e308)) << k;
            }
            in[w] = m, bad[w] = b;
        }
    }

    // Cell rows [r0, r1): classify each corner row once, find the non-uniform cells of a row
    // pair with word operations, visit only those.
    void rows(Part& part, int r0, int r1) const {
        int words = (nx + 63) / 64;
        std::vector<std::uint64_t> in0(words), bad0(words), in1(words), bad1(words);
        classify(r0, in0, bad0);
        auto shifted = [&](const std::vector<std::uint64_t>& m, int w) {  // bit i = corner i + 1
            return (m[w] >> 1) | (w + 1 < words ? m[w + 1] << 63 : 0);
        };
        for (int iy = r0; iy < r1; ++iy) {
            classify(iy + 1, in1, bad1);
            for (int w = 0; w < words; ++w) {
                std::uint64_t a = in0[w], b = in1[w];
                std::uint64_t d = (a ^ b) | (a ^ shifted(in0, w)) | (b ^ shifted(in1, w)) |
                                  bad0[w] | bad1[w] | shifted(bad0, w) | shifted(bad1, w);
                int valid = std::min(64, nx - 1 - 64 * w);  // cells ix <= nx - 2
                if (valid <= 0) break;
                if (valid < 64) d &= (std::uint64_t(1) << valid) - 1;
                while (d) {
                    int k = std::countr_zero(d);
                    d &= d - 1;
                    cell(part, 64 * w + k, iy);
                }
            }
            std::swap(in0, in1), std::swap(bad0, bad1);
        }
    }
};

}  // namespace

Contour contour_grid(const Grid2& g, const ContourOptions& o) {
    if (g.nx < 2 || g.ny < 2)
        throw std::invalid_argument("contour_grid: the grid is " + std::to_string(g.nx) + " x " +
                                    std::to_string(g.ny) +
                                    " corners; marching squares needs at least 2 x 2");
    if (g.values.size() != size_t(g.nx) * size_t(g.ny))
        throw std::invalid_argument(
            "contour_grid: the grid has " + std::to_string(g.values.size()) +
            " values, expected nx * ny = " + std::to_string(size_t(g.nx) * g.ny));
    if (!std::isfinite(o.iso))
        throw std::invalid_argument("contour_grid: the iso level must be finite");
    if (!(o.spacing.x > 0 && o.spacing.y > 0) || !std::isfinite(o.spacing.x) ||
        !std::isfinite(o.spacing.y))
        throw std::invalid_argument("contour_grid: the spacing must be finite and > 0");
    if (o.method == ContourMethod::blocky)
        throw std::invalid_argument(
            "contour_grid: the blocky method needs cell-centre values (contour_blocky)");
    Pass pass{g.values.data(),
              g.nx,
              g.ny,
              o.iso,
              o.origin,
              o.spacing,
              o.method == ContourMethod::midpoint};
    int cell_rows = g.ny - 1;
    // Contiguous blocks of rows, one a thread: the merge below keeps their order.
    const int threads = std::max(1, std::min(thread_count(o.threads), cell_rows / 8));
    std::vector<Part> parts(threads);
    parallel_for(threads, threads, [&](int t, int) {
        // A copy of its own: the compiler then knows the crossings written cannot change it.
        Pass own = pass;
        own.rows(parts[t], int(long(cell_rows) * t / threads),
                 int(long(cell_rows) * (t + 1) / threads));
    });
    // Merge in row order; a crossing on the row two threads share keeps one index.
    Contour c;
    c.cells = long(g.nx - 1) * long(g.ny - 1);
    std::unordered_map<Key, int> index;
    for (Part& p : parts) {
        std::vector<int> remap(p.points.size());
        for (size_t i = 0; i < p.points.size(); ++i) {
            auto [it, fresh] = index.try_emplace(p.keys[i], int(c.points.size()));
            if (fresh) c.points.push_back(p.points[i]), c.keys.push_back(p.keys[i]);
            remap[i] = it->second;
        }
        for (auto s : p.segments) c.segments.push_back({remap[s[0]], remap[s[1]]});
        c.crossed_cells += p.crossed, c.skipped_cells += p.skipped, c.dropped_segments += p.dropped;
    }
    return c;
}

// --- 3. Blocky outlines ----------------------------------------------------------------------

Contour contour_blocky(const std::vector<std::uint8_t>& inside, int cx, int cy, dvec2 origin,
                       dvec2 spacing) {
    if (cx < 1 || cy < 1 || inside.size() != size_t(cx) * size_t(cy))
        throw std::invalid_argument(
            "contour_blocky: expected cells_x * cells_y = " + std::to_string(long(cx) * cy) +
            " >= 1 flags, got " + std::to_string(inside.size()));
    Contour c;
    c.cells = long(cx) * cy;
    std::unordered_map<Key, int> index;
    auto point = [&](int ix, int iy) {
        Key k = corner_key(long(iy) * (cx + 1) + ix);
        auto [it, fresh] = index.try_emplace(k, int(c.points.size()));
        if (fresh) c.points.push_back(origin + spacing * dvec2(ix, iy)), c.keys.push_back(k);
        return it->second;
    };
    auto in = [&](int i, int j) { return inside[size_t(j) * cx + i] != 0; };
    for (int j = 0; j < cy; ++j)
        for (int i = 0; i < cx; ++i) {
            bool here = in(i, j), crossed = false;
            if (i + 1 < cx && here != in(i + 1, j)) {  // side x = i+1, inside on the left
                crossed = true;
                if (here) c.segments.push_back({point(i + 1, j), point(i + 1, j + 1)});
                else c.segments.push_back({point(i + 1, j + 1), point(i + 1, j)});
            }
            if (j + 1 < cy && here != in(i, j + 1)) {  // side y = j+1
                crossed = true;
                if (here) c.segments.push_back({point(i + 1, j + 1), point(i, j + 1)});
                else c.segments.push_back({point(i, j + 1), point(i + 1, j + 1)});
            }
            c.crossed_cells += crossed;
        }
    return c;
}

// --- 4. Polylines and files ------------------------------------------------------------------

std::vector<Polyline> join_segments(const Contour& c) {
    std::unordered_map<Key, std::vector<int>> outs;  // segments leaving a point, in order
    std::unordered_map<Key, int> balance;            // leaving - arriving
    for (size_t i = 0; i < c.segments.size(); ++i) {
        Key a = c.keys[c.segments[i][0]], b = c.keys[c.segments[i][1]];
        outs[a].push_back(int(i));
        ++balance[a], --balance[b];
    }
    std::unordered_map<Key, size_t> next;  // first possibly unused entry of outs[key]
    std::vector<char> used(c.segments.size(), 0);
    auto take = [&](Key k) -> int {
        auto it = outs.find(k);
        if (it == outs.end()) return -1;
        size_t& n = next[k];
        while (n < it->second.size() && used[it->second[n]]) ++n;
        return n < it->second.size() ? it->second[n] : -1;
    };
    std::vector<Polyline> lines;
    auto walk = [&](int s) {
        Polyline l;
        Key start = c.keys[c.segments[s][0]], at = start;
        l.points.push_back(c.points[c.segments[s][0]]);
        while (s >= 0) {
            used[s] = 1;
            l.points.push_back(c.points[c.segments[s][1]]);
            at = c.keys[c.segments[s][1]];
            if (at == start) break;
            s = take(at);
        }
        l.closed = at == start && l.points.size() > 2;
        lines.push_back(std::move(l));
    };
    // Open polylines first, from the points where more segments leave than arrive; then loops.
    for (size_t i = 0; i < c.segments.size(); ++i) {
        Key a = c.keys[c.segments[i][0]];
        while (balance[a] > 0) {
            int s = take(a);
            if (s < 0) break;
            --balance[a];
            walk(s);
        }
    }
    for (size_t i = 0; i < c.segments.size(); ++i)
        if (!used[i]) walk(int(i));
    return lines;
}

double contour_length(const Contour& c) {
    double sum = 0;
    for (auto s : c.segments) sum += glm::length(c.points[s[1]] - c.points[s[0]]);
    return sum;
}

std::vector<dvec2> segment_midpoints(const Contour& c) {
    std::vector<dvec2> m;
    m.reserve(c.segments.size());
    for (auto s : c.segments) m.push_back(0.5 * (c.points[s[0]] + c.points[s[1]]));
    return m;
}

namespace {
std::ofstream open_out(const std::string& path) {
    std::ofstream f(path);
    if (!f) throw std::runtime_error("cannot write '" + path + "' (does its folder exist?)");
    f.precision(17);
    return f;
}
}  // namespace

void write_segments_csv(const std::string& path, const Contour& c) {
    std::ofstream f = open_out(path);
    f << "segment,x0,y0,x1,y1\n";
    for (size_t i = 0; i < c.segments.size(); ++i) {
        dvec2 a = c.points[c.segments[i][0]], b = c.points[c.segments[i][1]];
        f << i << ',' << a.x << ',' << a.y << ',' << b.x << ',' << b.y << '\n';
    }
}

void write_polylines_csv(const std::string& path, const std::vector<Polyline>& lines) {
    std::ofstream f = open_out(path);
    f << "polyline,closed,point,x,y\n";
    for (size_t i = 0; i < lines.size(); ++i)
        for (size_t k = 0; k < lines[i].points.size(); ++k)
            f << i << ',' << (lines[i].closed ? 1 : 0) << ',' << k << ',' << lines[i].points[k].x
              << ',' << lines[i].points[k].y << '\n';
}

void write_polylines_svg(const std::string& path, const std::vector<Polyline>& lines, dvec2 lo,
                         dvec2 hi, int size) {
    dvec2 ext = hi - lo;
    double k = size / std::max(ext.x, ext.y);
    int w = std::max(1, int(ext.x * k)), h = std::max(1, int(ext.y * k));
    Canvas svg = Canvas::svg(path, w + 20, h + 20);
    svg.rect({10, 10}, {w, h}, vec3(0.7f), 1);
    for (const Polyline& l : lines) {
        std::vector<vec2> px;
        for (dvec2 p : l.points) px.push_back(vec2(10 + (p.x - lo.x) * k, 10 + (hi.y - p.y) * k));
        svg.polyline(px, l.closed ? vec3(0.1f, 0.3f, 0.8f) : vec3(0.85f, 0.3f, 0.1f), 1.5, false);
    }
    svg.finish();
}

}  // namespace kit
