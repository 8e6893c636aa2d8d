// Lab 04 — 2D metaballs and marching squares: the graded tests. Each test calls only its own
// task's functions: corner values are given directly, fields come from the engine
// (kit/metaballs.hpp, kit/contour.hpp), so an unfinished task fails exactly its own tests.
#include "lab04.hpp"

#include "kit/contour.hpp"
#include "kit/metaballs.hpp"

#include "grading/catch.hpp"

#include "grading/check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

// kit has its own Ball, EdgePair and join_segments (the engine's, in double): these are yours.
using kit::length;
using kit::vec2;
using lab04::Ball;
using lab04::case_index;
using lab04::cell_segments;
using lab04::CellGrid;
using lab04::classify_cells;
using lab04::edge_crossing;
using lab04::edge_midpoint;
using lab04::EdgePair;
using lab04::join_segments;
using lab04::metaball;
using lab04::Segment;

namespace lab04 {  // your types, printed by value in failures
inline std::string kit_show(const Ball& b) {
    return "{c = " + kit_check::show(b.c) + ", r = " + kit_check::text(b.r) + "}";
}
inline std::string kit_show(const CellGrid& g) {
    return "{lo = " + kit_check::show(g.lo) + ", h = " + kit_check::text(g.h) + ", " +
           std::to_string(g.cells_x) + " x " + std::to_string(g.cells_y) + " cells}";
}
inline std::string kit_show(const EdgePair& e) {
    return "{" + std::to_string(e.from) + ", " + std::to_string(e.to) + "}";
}
inline std::string kit_show(const Segment& s) {
    return "{" + kit_check::show(s.a) + ", " + kit_check::show(s.b) + "}";
}
}  // namespace lab04

namespace {
// The field sums a few float terms of size O(1): 1e-6 relative is a few ulps.
constexpr double kRel = 1e-6;

// Your functions, their parameters named as in lab04.hpp.
const auto metaball_ = KIT_FN(metaball, "p", "balls");
const auto classify_cells_ = KIT_FN(classify_cells, "f", "g", "iso");
const auto case_index_ = KIT_FN(case_index, "f", "iso");
const auto edge_crossing_ = KIT_FN(edge_crossing, "a", "b", "fa", "fb", "iso");
const auto edge_midpoint_ = KIT_FN(edge_midpoint, "a", "b");
const auto cell_segments_ = KIT_FN(cell_segments, "f", "iso");
const auto join_segments_ = KIT_FN(join_segments, "segments");
using Pairs = std::set<std::pair<int, int>>;

// A segment as an unordered pair of edges, to compare tables whatever the direction.
Pairs unordered(const std::vector<EdgePair>& v) {
    Pairs s;
    for (auto e : v) s.insert({std::min(e.from, e.to), std::max(e.from, e.to)});
    return s;
}
/// Your segments of a cell as unordered edge pairs, named after the call.
kit_check::Called<Pairs> segments_of(const std::array<float, 4>& f, float iso) {
    auto got = cell_segments_(f, iso);
    return {unordered(got.value), got.call + " (as unordered edge pairs)"};
}
/// The case index the engine finds for these corners (corners at or above iso are inside).
int engine_case(const std::array<float, 4>& f, float iso) {
    int c = 0;
    for (int k = 0; k < 4; ++k) c |= (f[k] >= iso) << k;
    return c;
}
/// cell_segments may use your case_index (the hint invites it): when it fails, was that it?
std::string blame_case_index(const std::array<float, 4>& f, float iso) {
    return kit_check::uses_task(
        "lab04.t3", [&] { return case_index_(f, iso); }, engine_case(f, iso));
}
std::array<float, 4> corners_of_case(int c, float in = 1.5f, float out = 0.2f) {
    std::array<float, 4> f{};
    for (int k = 0; k < 4; ++k) f[k] = ((c >> k) & 1) ? in : out;
    return f;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// lab04.t1 the field
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab04.t1 metaball sums r^2 / d^2 over the balls", "[lab04][t1][points=3]") {
    std::vector<Ball> one{{{0.5f, 0.5f}, 0.25f}};
    CHECK_NEAR_REL(metaball_({0.75f, 0.5f}, one), 1.0, kRel);  // on the circle r
    CHECK_NEAR_REL(metaball_({0.5f, 1.0f}, one), 0.25, kRel);  // twice as far: 1/4
    std::vector<Ball> two{{{0, 0}, 1.0f}, {{3, 0}, 2.0f}};
    CHECK_NEAR_REL(metaball_({1, 0}, two), 1.0 + 1.0, kRel);  // 1/1 + 4/4
    CHECK_EQ(metaball_({0.3f, 0.7f}, {}), 0.0f);              // no balls
    for (const kit::Ball& b : kit::peers_balls()) {           // the engine's double field
        vec2 p = vec2(b.c) + vec2(0.03f, -0.02f);
        CHECK_NEAR_REL(metaball_(p, {{vec2(b.c), float(b.r)}}),
                       kit::metaball_field({b}, kit::dvec2(p)), 1e-4);
    }
}

TEST_CASE("lab04.t1 metaball is finite at a centre and on coincident centres",
          "[lab04][t1][points=2]") {
    auto at_centre = metaball_({0.5f, 0.5f}, {{{0.5f, 0.5f}, 0.1f}});
    CHECK_SAYS(std::isfinite(at_centre.value), at_centre, "a finite number");
    CHECK_NEAR_REL(at_centre, 0.01 / 1e-12, 1e-4);  // r^2 / kMinD2
    auto twice = metaball_({0.7f, 0.5f}, {{{0.5f, 0.5f}, 0.1f}, {{0.5f, 0.5f}, 0.1f}});
    CHECK_NEAR_REL(twice, 2 * 0.25, kRel);
    auto huge = metaball_({0, 0}, {{{0, 0}, 1e3f}});  // huge radius: large, finite
    CHECK_SAYS(std::isfinite(huge.value), huge, "a finite number");
}

TEST_CASE("lab04.t1 metaball rejects a negative radius", "[lab04][t1][points=1]") {
    CHECK_EQ(metaball_({0, 0}, {{{1, 0}, 0.0f}}), 0.0f);  // radius 0 is allowed: no contribution
    CHECK_REFUSES(metaball_({0, 0}, {{{1, 0}, -0.5f}}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// lab04.t2 blocky cells
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab04.t2 classify_cells marks the cells whose centre is inside",
          "[lab04][t2][points=3]") {
    // A disc of radius 0.3 around (0.5, 0.5) as the engine's field; 4 x 4 cells of 0.25.
    auto f = kit_check::labelled<float(vec2)>(
        "the engine's metaball field of one ball {c = (0.5, 0.5), r = 0.3}", [](vec2 p) {
            return float(kit::metaball_field({{{0.5, 0.5}, 0.3}}, kit::dvec2(p)));
        });
    auto in = classify_cells_(f, {{0, 0}, 0.25f, 4, 4}, 1.0f);
    REQUIRE_EQ(PART(in, size()), 16u);
    // Centres at 0.125, 0.375, ...: only the middle four are within 0.3 of (0.5, 0.5).
    std::vector<unsigned char> want(16, 0);
    for (int j = 1; j <= 2; ++j)
        for (int i = 1; i <= 2; ++i) want[j * 4 + i] = 1;
    CHECK_EQ(in, want);
    // Row order: a field inside only for y > 0.5 marks the top rows (index j * cells_x + i).
    auto upper = kit_check::labelled<float(vec2)>("f(p) = p.y > 0.5 ? 2 : 0",
                                                  [](vec2 p) { return p.y > 0.5f ? 2.0f : 0.0f; });
    auto up = classify_cells_(upper, {{0, 0}, 0.25f, 3, 4}, 1.0f);
    // Rows 0 and 1 (centres y 0.125, 0.375) outside, rows 2 and 3 inside.
    CHECK_EQ(up, std::vector<unsigned char>{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1});
}

TEST_CASE("lab04.t2 classify_cells: a centre exactly at iso is inside, an empty grid is an error",
          "[lab04][t2][points=2]") {
    auto at_iso = kit_check::labelled<float(vec2)>("f(p) = 1", [](vec2) { return 1.0f; });
    CHECK_EQ(classify_cells_(at_iso, {{0, 0}, 1.0f, 2, 2}, 1.0f),
             std::vector<unsigned char>{1, 1, 1, 1});
    CHECK_REFUSES(classify_cells_(at_iso, {{0, 0}, 1.0f, 0, 3}, 1.0f), std::invalid_argument);
    CHECK_REFUSES(classify_cells_(at_iso, {{0, 0}, 0.0f, 3, 3}, 1.0f), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// lab04.t3 case index
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab04.t3 case_index gives all 16 cases from their corners", "[lab04][t3][points=3]") {
    for (int c = 0; c < 16; ++c) {
        CHECK_EQ(case_index_(corners_of_case(c), 1.0f), c);
        CHECK_EQ(case_index_(corners_of_case(c, 3.0f, -1.0f), 1.0f), c);
    }
}

TEST_CASE("lab04.t3 case_index: a corner exactly at iso counts as inside",
          "[lab04][t3][points=1]") {
    CHECK_EQ(case_index_({1.0f, 0.0f, 0.0f, 0.0f}, 1.0f), 1);
    CHECK_EQ(case_index_({1.0f, 1.0f, 1.0f, 1.0f}, 1.0f), 15);
    CHECK_EQ(case_index_({0.5f, 0.5f, 0.5f, 0.5f}, 0.5f), 15);
    CHECK_EQ(case_index_({std::nextafter(1.0f, 0.0f), 0, 0, 1.0f}, 1.0f), 8);
}

// ---------------------------------------------------------------------------------------------
// lab04.t4 edge crossing
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab04.t4 edge_crossing interpolates linearly", "[lab04][t4][points=3]") {
    // f goes 0 -> 2 along the edge, iso 1: the middle; 0 -> 4: a quarter of the way.
    auto p = edge_crossing_({0, 0}, {1, 0}, 0.0f, 2.0f, 1.0f);
    CHECK_NEAR(PART(p, x), 0.5, 1e-7);
    CHECK_EQ(PART(p, y), 0.0f);
    p = edge_crossing_({2, 1}, {2, 3}, 0.0f, 4.0f, 1.0f);
    CHECK_NEAR(PART(p, y), 1.5, 1e-6);
    CHECK_EQ(PART(p, x), 2.0f);
    p = edge_crossing_({0, 0}, {1, 1}, 3.0f, 0.5f, 1.0f);  // falling values, a diagonal
    CHECK_NEAR(PART(p, x), 0.8, 1e-6);
    CHECK_NEAR(PART(p, y), 0.8, 1e-6);
}

TEST_CASE("lab04.t4 edge_crossing is exactly the corner when a corner is at iso",
          "[lab04][t4][points=2]") {
    vec2 a(0.1f, 0.3f), b(0.2f, 0.3f);
    CHECK_EQ(edge_crossing_(a, b, 1.0f, 0.3f, 1.0f), a);
    CHECK_EQ(edge_crossing_(a, b, 0.3f, 1.0f, 1.0f), b);  // a + 1 * (b - a) may round: not allowed
    vec2 c(0.7f, 0.1f), d(0.7f, 0.3f);
    CHECK_EQ(edge_crossing_(c, d, 0.2f, 1.0f, 1.0f), d);
}

TEST_CASE("lab04.t4 edge_midpoint is the middle whatever the values", "[lab04][t4][points=1]") {
    auto m = edge_midpoint_({0.25f, 0.5f}, {0.5f, 0.5f});
    CHECK_NEAR(PART(m, x), 0.375, 1e-7);
    CHECK_NEAR(PART(m, y), 0.5, 1e-7);
}

// ---------------------------------------------------------------------------------------------
// lab04.t5 segments per case
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab04.t5 cell_segments matches the table for all 16 cases", "[lab04][t5][points=4]") {
    for (int c = 0; c < 16; ++c) {
        std::array<float, 4> f = corners_of_case(c);  // saddles here: mean 0.85 < 1, separated
        bool centre = (f[0] + f[1] + f[2] + f[3]) / 4 >= 1.0f;
        std::vector<EdgePair> table;
        for (auto e : kit::ms_case_edges(c, centre)) table.push_back({e.from, e.to});
        auto yours = segments_of(f, 1.0f);
        CHECK_EQ_BLAME(yours, blame_case_index(f, 1.0f), unordered(table));
    }
}

TEST_CASE("lab04.t5 cell_segments resolves both saddles by the centre value",
          "[lab04][t5][points=3]") {
    const std::array<float, 4> cut5{1.5f, 0.2f, 1.5f, 0.2f}, joined5{1.5f, 0.8f, 1.5f, 0.8f},
        cut10{0.2f, 1.5f, 0.2f, 1.5f}, joined10{0.8f, 1.5f, 0.8f, 1.5f},
        tie5{1.5f, 0.5f, 1.5f, 0.5f};
    // Case 5 (corners 0 and 2 inside). Mean below iso: the inside corners are cut off.
    CHECK_EQ_BLAME(segments_of(cut5, 1.0f), blame_case_index(cut5, 1.0f), Pairs{{0, 3}, {1, 2}});
    // Mean above iso: the inside corners join through the centre; the outside ones are cut off.
    CHECK_EQ_BLAME(segments_of(joined5, 1.0f), blame_case_index(joined5, 1.0f),
                   Pairs{{0, 1}, {2, 3}});
    // Case 10 (corners 1 and 3 inside), both ways.
    CHECK_EQ_BLAME(segments_of(cut10, 1.0f), blame_case_index(cut10, 1.0f), Pairs{{0, 1}, {2, 3}});
    CHECK_EQ_BLAME(segments_of(joined10, 1.0f), blame_case_index(joined10, 1.0f),
                   Pairs{{0, 3}, {1, 2}});
    // Mean exactly at iso counts as inside (joined), like a corner at iso.
    CHECK_EQ_BLAME(segments_of(tie5, 1.0f), blame_case_index(tie5, 1.0f), Pairs{{0, 1}, {2, 3}});
}

TEST_CASE("lab04.t5 cell_segments: uniform cells and corners at iso", "[lab04][t5][points=2]") {
    const float nan = std::numeric_limits<float>::quiet_NaN();  // NaN compares false: outside
    const std::array<float, 4> above{2, 3, 4, 5}, below{0, 0.1f, 0.2f, 0.3f}, at{1, 1, 1, 1},
        one{1.0f, 0.0f, 0.0f, 0.0f}, nans{nan, nan, nan, nan};
    CHECK_EQ_BLAME(segments_of(above, 1.0f), blame_case_index(above, 1.0f), Pairs{});
    CHECK_EQ_BLAME(segments_of(below, 1.0f), blame_case_index(below, 1.0f), Pairs{});
    // All exactly at iso: all inside.
    CHECK_EQ_BLAME(segments_of(at, 1.0f), blame_case_index(at, 1.0f), Pairs{});
    CHECK_EQ_BLAME(segments_of(one, 1.0f), blame_case_index(one, 1.0f), Pairs{{0, 3}});
    CHECK_EQ_BLAME(segments_of(nans, 1.0f), blame_case_index(nans, 1.0f), Pairs{});
}

// ---------------------------------------------------------------------------------------------
// lab04.x1 polylines (optional)
// ---------------------------------------------------------------------------------------------

namespace {
std::vector<Segment> engine_segments(const std::vector<kit::Ball>& balls, int n) {
    kit::Contour c = kit::contour_grid(
        kit::sample_metaballs(balls, n),
        {1.0, kit::dvec2(0.0), kit::dvec2(1.0 / (n - 1)), kit::ContourMethod::interpolated, 0});
    std::vector<Segment> s;
    for (auto seg : c.segments) s.push_back({vec2(c.points[seg[0]]), vec2(c.points[seg[1]])});
    return s;
}
/// What a call of join_segments gave, line by line: how many points, closed or open.
kit_check::Called<std::string>
shape_of(const kit_check::Called<std::vector<std::vector<vec2>>>& l) {
    std::string s = std::to_string(l.value.size()) + " lines";
    for (auto& line : l.value)
        s += ", " + std::to_string(line.size()) + " points " +
             (!line.empty() && line.front() == line.back() ? "closed" : "open");
    return {s, l.call};
}
}  // namespace

TEST_CASE("lab04.x1 join_segments closes the loop around one ball", "[lab04][x1][points=2]") {
    std::vector<Segment> segs = engine_segments({{{0.5, 0.5}, 0.3}}, 33);
    auto lines = join_segments_(segs);
    CHECK_EQ(shape_of(lines), "1 lines, " + std::to_string(segs.size() + 1) + " points closed");
}

TEST_CASE("lab04.x1 join_segments: two loops, and an open piece cut by the border",
          "[lab04][x1][points=2]") {
    auto two = join_segments_(engine_segments(kit::peers_balls(), 65));
    REQUIRE_EQ(PART(two, size()), 2u);
    CHECK_SAYS(two->at(0).front() == two->at(0).back() && two->at(1).front() == two->at(1).back(),
               shape_of(two), "2 closed lines");
    auto cut = join_segments_(engine_segments({{{0.0, 0.5}, 0.3}}, 33));
    REQUIRE_EQ(PART(cut, size()), 1u);
    CHECK_SAYS(cut->at(0).front() != cut->at(0).back(), shape_of(cut), "1 open line");
    CHECK_EQ(join_segments_({}), std::vector<std::vector<vec2>>{});
}

TEST_CASE("lab04.t4 edge_crossing error shrinks as h^2 on a circle", "[lab04][t4][points=2]") {
    // f = 0.3^2 / |p - c|^2, iso 1: the circle |p - c| = 0.3. On every crossed grid edge (found
    // by the engine's values), your crossing's distance to the circle. Linear interpolation of
    // a smooth field is O(h^2): halving h divides the error by about 4 (3 allows float noise).
    std::vector<kit::Ball> ball{{{0.5, 0.5}, 0.3}};
    double prev = 0;
    for (int n : {9, 17, 33, 65}) {
        kit::Grid2 g = kit::sample_metaballs(ball, n);
        float h = 1.0f / float(n - 1);
        double worst = 0;
        std::string worst_call;
        for (int iy = 0; iy < n; ++iy)
            for (int ix = 0; ix + 1 < n; ++ix) {
                float fa = float(g.at(ix, iy)), fb = float(g.at(ix + 1, iy));
                if ((fa >= 1.0f) == (fb >= 1.0f)) continue;
                auto p =
                    edge_crossing_(vec2(ix * h, iy * h), vec2((ix + 1) * h, iy * h), fa, fb, 1.0f);
                double e = std::abs(double(length(p.value - vec2(0.5f))) - 0.3);
                if (e >= worst) worst = e, worst_call = p.call + " = " + kit_check::show(p.value);
            }
        kit_check::Called<double> err{
            worst, "the largest distance to the circle |p - (0.5, 0.5)| = 0.3 of your crossings "
                   "on a grid of " +
                       std::to_string(n) + " x " + std::to_string(n) + " points (at " + worst_call +
                       ")"};
        REQUIRE_GT(err, 0.0);
        if (prev > 0) CHECK_LT(err, prev / 3.0);  // the error of the grid twice as coarse, / 3
        prev = worst;
    }
}
