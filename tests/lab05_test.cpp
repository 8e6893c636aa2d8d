// Lab 05 — marching cubes: the graded tests. Each test calls one task's functions only; what
// else a test needs (case indices, crossings, triangles, edge numbers) comes from the engine, so
// an unfinished task fails exactly its own tests.
#include "lab05.hpp"

#include "kit/marching_cubes.hpp"

#include "grading/catch.hpp"

#include "grading/check.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

using namespace lab05;

namespace lab05 {  // your triangle, printed by value in failures
inline std::string kit_show(const Triangle& t) {
    return "{a = " + kit_check::show(t.a) + ", b = " + kit_check::show(t.b) +
           ", c = " + kit_check::show(t.c) + ", edges " + kit_check::show(t.edges) + "}";
}
}  // namespace lab05

namespace {

// Your functions, their parameters named as in lab05.hpp.
const auto cube_case_ = KIT_FN(lab05::cube_case, "v", "iso");
const auto edge_crossing_ = KIT_FN(lab05::edge_crossing, "pa", "pb", "va", "vb", "iso");
const auto cube_triangles_ = KIT_FN(lab05::cube_triangles, "cube_case", "crossing");
const auto edge_key_ = KIT_FN(lab05::edge_key, "cell", "edge", "points");

/// What a mesh check found, as a value a failure can show.
kit_check::Called<std::string> mesh_facts(const std::string& what, const kit::MeshCheck& c) {
    return {"V " + std::to_string(c.vertices) + ", E " + std::to_string(c.edges) + ", F " +
                std::to_string(c.triangles) + ", boundary edges " +
                std::to_string(c.boundary_edges) + ", non-manifold " +
                std::to_string(c.nonmanifold_edges) + ", misoriented " +
                std::to_string(c.misoriented_edges) + ", degenerate triangles " +
                std::to_string(c.degenerate_triangles) + ", Euler " + std::to_string(c.euler),
            what};
}

// Corner values of case c: below corners iso - 0.3 - 0.1 i, above ones iso + 0.2 + 0.1 i, so no
// two crossings sit at the same t.
Corners corners_of_case(int c, float iso) {
    Corners v;
    for (int i = 0; i < 8; ++i) v[i] = (c >> i & 1) ? iso - 0.3f - 0.1f * i : iso + 0.2f + 0.1f * i;
    return v;
}

vec3 corner_position(int i) { return vec3(kit::mc::corner_offset[i]); }

// The engine's global number of a grid edge (what lab05.x1 asks for), for tests of t1..t3.
std::int64_t engine_edge_key(ivec3 cell, int e, ivec3 n) {
    ivec3 p = cell + kit::mc::corner_offset[kit::mc::edge_corners[e][0]];
    return 3 * ((std::int64_t(p.z) * n.y + p.y) * n.x + p.x) + kit::mc::edge_axis[e];
}

struct Steps {  // which per-cube functions to mesh a grid with
    std::function<int(const Corners&, float)> case_of = kit::cube_case;
    std::function<vec3(vec3, vec3, float, float, float)> crossing = kit::edge_crossing;
    std::function<std::vector<Triangle>(int, const std::array<vec3, 12>&)> triangles =
        [](int c, const std::array<vec3, 12>& at) {
            std::vector<Triangle> out;
            for (auto e : kit::cube_triangle_edges(c, kit::Outside::above))
                out.push_back({at[e[0]], at[e[1]], at[e[2]], e});
            return out;
        };
    std::function<std::int64_t(ivec3, int, ivec3)> key = engine_edge_key;
};

// A sphere of radius r at the centre of [-1, 1]^3 sampled on n^3 points, meshed cube by cube.
kit::Mesh sphere_mesh(int n, float r, const Steps& s, vec3 centre = vec3(0.0f)) {
    const float h = 2.0f / float(n - 1);
    auto f = [&](ivec3 q) { return length(vec3(-1.0f) + h * vec3(q) - centre) - r; };
    kit::Mesh m;
    std::map<std::int64_t, std::uint32_t> index;
    for (int z = 0; z + 1 < n; ++z)
        for (int y = 0; y + 1 < n; ++y)
            for (int x = 0; x + 1 < n; ++x) {
                Corners v;
                for (int i = 0; i < 8; ++i) v[i] = f(ivec3(x, y, z) + kit::mc::corner_offset[i]);
                int c = s.case_of(v, 0.0f);
                if (c == 0 || c == 255) continue;
                std::array<vec3, 12> at{};
                for (int e = 0; e < 12; ++e) {
                    if (!(kit::mc::edge_table[c] >> e & 1)) continue;
                    int a = kit::mc::edge_corners[e][0], b = kit::mc::edge_corners[e][1];
                    at[e] = s.crossing(
                        vec3(-1.0f) + h * vec3(ivec3(x, y, z) + kit::mc::corner_offset[a]),
                        vec3(-1.0f) + h * vec3(ivec3(x, y, z) + kit::mc::corner_offset[b]), v[a],
                        v[b], 0.0f);
                }
                for (const Triangle& t : s.triangles(c, at)) {
                    std::array<std::uint32_t, 3> tri;
                    const vec3 p[3] = {t.a, t.b, t.c};
                    for (int k = 0; k < 3; ++k) {
                        auto [it, added] =
                            index.emplace(s.key(ivec3(x, y, z), t.edges[k], ivec3(n)),
                                          std::uint32_t(m.positions.size()));
                        if (added) m.positions.push_back(p[k]);
                        tri[k] = it->second;
                    }
                    m.triangles.push_back(tri);
                }
            }
    return m;
}

double max_vertex_error(const kit::Mesh& m, float r, vec3 centre = vec3(0.0f)) {
    double e = 0;
    for (vec3 p : m.positions)
        e = std::max(e, std::abs(glm::length(dvec3(p) - dvec3(centre)) - double(r)));
    return e;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// lab05.t1 the cube case
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab05.t1 cube_case gives all 256 case indices", "[lab05][t1][points=4]") {
    for (float iso : {0.0f, 1.0f, -2.5f}) {
        for (int c = 0; c < 256; ++c) { REQUIRE_EQ(cube_case_(corners_of_case(c, iso), iso), c); }
    }
}

TEST_CASE("lab05.t1 cube_case: all above is 0, all below is 255", "[lab05][t1][points=2]") {
    Corners above{1, 2, 3, 4, 5, 6, 7, 8}, below{-1, -2, -3, -4, -5, -6, -7, -8};
    CHECK_EQ(cube_case_(above, 0.0f), 0);
    CHECK_EQ(cube_case_(below, 0.0f), 255);
    CHECK_EQ(cube_case_(above, 100.0f), 255);  // everything is below a high iso level
}

TEST_CASE("lab05.t1 cube_case: a value equal to iso, or NaN, is not below",
          "[lab05][t1][points=2]") {
    Corners v{0.0f, -1.0f, 0.0f, 1.0f, 0.0f, 0.0f, -0.0f, 0.0f};
    CHECK_EQ(cube_case_(v, 0.0f), 0b00000010);  // only corner 1 is strictly below; -0 == 0
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Corners w{nan, -1.0f, nan, -1.0f, nan, nan, nan, nan};
    CHECK_EQ(cube_case_(w, 0.0f), 0b00001010);
    Corners far{1e4f, 1e4f - 1e-3f, 1e4f, 1e4f, 1e4f, 1e4f, 1e4f, 1e4f};  // iso far from 0
    CHECK_EQ(cube_case_(far, 1e4f), 0b00000010);
}

// ---------------------------------------------------------------------------------------------
// lab05.t2 the crossing on an edge
// ---------------------------------------------------------------------------------------------

// Linear interpolation of O(1) values: a few float roundings, so 1e-6 is a few ulps of slack.
constexpr double kTol = 1e-6;

TEST_CASE("lab05.t2 edge_crossing interpolates linearly, in either direction",
          "[lab05][t2][points=3]") {
    vec3 a(0.0f), b(1.0f, 0.0f, 0.0f);
    auto p = edge_crossing_(a, b, -1.0f, 3.0f, 0.0f);
    CHECK_NEAR(PART(p, x), 0.25, kTol);
    p = edge_crossing_(a, b, 3.0f, -1.0f, 0.0f);
    CHECK_NEAR(PART(p, x), 0.75, kTol);
    p = edge_crossing_({1, 2, 3}, {1, 2, 5}, 0.5f, 2.0f, 1.0f);  // iso 1 on a z edge of length 2
    CHECK_NEAR(PART(p, z), 3.0 + 2.0 / 3.0, kTol);
    CHECK_EQ(PART(p, x), 1.0f);
    CHECK_EQ(PART(p, y), 2.0f);
    CHECK_EQ(edge_crossing_(a, b, 0.0f, 1.0f, 0.0f), a);  // iso exactly at a corner: that corner
    CHECK_EQ(edge_crossing_(a, b, -1.0f, 0.0f, 0.0f), b);
}

TEST_CASE("lab05.t2 edge_crossing is guarded: equal values, NaN, inf, iso off the edge",
          "[lab05][t2][points=3]") {
    vec3 a(0.0f), b(0.0f, 2.0f, 0.0f), mid(0.0f, 1.0f, 0.0f);
    const float nan = std::numeric_limits<float>::quiet_NaN(),
                inf = std::numeric_limits<float>::infinity();
    CHECK_EQ(edge_crossing_(a, b, 0.5f, 0.5f, 0.5f), mid);  // equal values: no single crossing
    CHECK_EQ(edge_crossing_(a, b, 0.2f, 0.2f, 0.5f), mid);
    CHECK_EQ(edge_crossing_(a, b, nan, 1.0f, 0.0f), mid);
    CHECK_EQ(edge_crossing_(a, b, -inf, inf, 0.0f), mid);  // inf - inf
    CHECK_EQ(edge_crossing_(a, b, -1.0f, inf, 0.0f), a);   // the far end is infinitely high
    CHECK_EQ(edge_crossing_(a, b, 1.0f, 2.0f, 0.0f), a);   // iso below both: clamped onto the edge
    CHECK_EQ(edge_crossing_(a, b, 1.0f, 2.0f, 5.0f), b);
}

TEST_CASE("lab05.t2 edge_crossing far from the origin stays on its edge", "[lab05][t2][points=1]") {
    // At 1e4 floats are 1e-3 apart: the crossing may round, but must stay between a and b.
    vec3 a(1e4f, 0.0f, 0.0f), b(1e4f + 0.01f, 0.0f, 0.0f);
    auto p = edge_crossing_(a, b, -0.3f, 0.7f, 0.0f);
    CHECK_IN(PART(p, x), a.x, b.x);
    CHECK_NEAR(PART(p, x), 1e4 + 0.003, 1e-3);
}

TEST_CASE("lab05.t2 the sphere's error shrinks like h^2 with the grid", "[lab05][t2][points=3]") {
    // Linear interpolation of a smooth field is second order: halving h divides the largest
    // vertex distance to the sphere by about 4. We ask for 3, and an absolute bound at n = 33.
    Steps s;
    s.crossing = lab05::edge_crossing;
    double e17 = max_vertex_error(sphere_mesh(17, 0.7f, s), 0.7f);
    double e33 = max_vertex_error(sphere_mesh(33, 0.7f, s), 0.7f);
    double e65 = max_vertex_error(sphere_mesh(65, 0.7f, s), 0.7f);
    auto err = [](int n, double e) {
        return kit_check::Called<double>{
            e, "the largest distance of a vertex to the sphere r = 0.7 meshed on " +
                   std::to_string(n) + "^3 points with your edge_crossing(pa, pb, va, vb, iso)"};
    };
    CHECK_LT(err(33, e33), e17 / 3);  // a third of n = 17's
    CHECK_LT(err(65, e65), e33 / 3);  // a third of n = 33's
    CHECK_LT(err(33, e33), 2e-3);     // h = 1/16: the error is about h^2 / (2 r) at worst
}

// ---------------------------------------------------------------------------------------------
// lab05.t3 the triangles of a cube
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab05.t3 cube_triangles: the table's triangles for all 256 cases",
          "[lab05][t3][points=4]") {
    std::array<vec3, 12> at;
    for (int e = 0; e < 12; ++e)
        at[e] = 0.5f * (corner_position(kit::mc::edge_corners[e][0]) +
                        corner_position(kit::mc::edge_corners[e][1]));
    for (int c = 0; c < 256; ++c) {
        auto tris = cube_triangles_(c, at);
        REQUIRE_EQ(PART(tris, size()), std::size_t(kit::mc::triangle_count(c)));
        std::multiset<int> used, expected;
        for (int i = 0; kit::mc::tri_table[c][i] >= 0; ++i)
            expected.insert(kit::mc::tri_table[c][i]);
        for (const Triangle& t : tris.value) {
            for (int k = 0; k < 3; ++k) {
                REQUIRE_SAYS(
                    t.edges[k] >= 0 && t.edges[k] < 12 &&
                        (kit::mc::edge_table[c] >> t.edges[k] & 1),
                    tris, "triangles on edges 0..11 that case " + std::to_string(c) + " crosses");
                used.insert(t.edges[k]);
            }
            CHECK_SAYS(t.a == at[t.edges[0]] && t.b == at[t.edges[1]] && t.c == at[t.edges[2]],
                       tris, "each corner at crossing[its edge]");
        }
        kit_check::Called<std::multiset<int>> edges{used,
                                                    tris.call + " (the edges its triangles use)"};
        CHECK_EQ(edges, expected);
    }
    CHECK_EQ(PART(cube_triangles_(0, at), size()), 0u);
    CHECK_EQ(PART(cube_triangles_(255, at), size()), 0u);
}

TEST_CASE("lab05.t3 cube_triangles face the corners above iso", "[lab05][t3][points=3]") {
    std::array<vec3, 12> at;
    for (int e = 0; e < 12; ++e)
        at[e] = 0.5f * (corner_position(kit::mc::edge_corners[e][0]) +
                        corner_position(kit::mc::edge_corners[e][1]));
    for (int c = 1; c < 255; ++c) {
        auto tris = cube_triangles_(c, at);
        for (const Triangle& t : tris.value) {
            vec3 toward_above(0.0f);  // along each of its edges, from the below to the above corner
            for (int e : t.edges) {
                int a = kit::mc::edge_corners[e][0], b = kit::mc::edge_corners[e][1];
                toward_above += (c >> a & 1) ? corner_position(b) - corner_position(a)
                                             : corner_position(a) - corner_position(b);
            }
            vec3 n = cross(t.b - t.a, t.c - t.a);
            REQUIRE_SAYS(dot(n, toward_above) > 0, tris,
                         "every triangle facing the corners above iso: the triangle " +
                             kit_check::show(t) +
                             " has cross(b - a, c - a) = " + kit_check::show(n) +
                             ", the corners above lie towards " + kit_check::show(toward_above));
        }
    }
}

TEST_CASE("lab05.t3 cube_triangles rejects a case outside 0..255", "[lab05][t3][points=1]") {
    std::array<vec3, 12> at{};
    CHECK_REFUSES(cube_triangles_(256, at), std::out_of_range);
    CHECK_REFUSES(cube_triangles_(-1, at), std::out_of_range);
}

TEST_CASE("lab05.t3 a sphere from your triangles is watertight, with outward normals",
          "[lab05][t3][points=4]") {
    Steps s;
    s.triangles = lab05::cube_triangles;
    const vec3 centre(0.03f, -0.02f, 0.01f);  // off the grid's symmetry
    kit::Mesh m = sphere_mesh(24, 0.75f, s, centre);
    kit::MeshCheck check = kit::check_mesh(m);
    auto facts = mesh_facts("the sphere r = 0.75 at " + kit_check::show(centre) +
                                " meshed on 24^3 points with your cube_triangles(cube_case, "
                                "crossing)",
                            check);
    CHECK_SAYS(check.triangles > 0 && check.watertight() && check.euler == 2 &&
                   check.degenerate_triangles == 0,
               facts, "a closed surface: no boundary, manifold, Euler 2, no degenerate triangles");
    long inward = 0;
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        dvec3 c = (dvec3(m.positions[m.triangles[t][0]]) + dvec3(m.positions[m.triangles[t][1]]) +
                   dvec3(m.positions[m.triangles[t][2]])) /
                  3.0;
        if (glm::dot(kit::triangle_area_vector(m, t), c - dvec3(centre)) <= 0) ++inward;
    }
    kit_check::Called<long> facing_in{inward, facts.call + ": triangles facing inward (of " +
                                                  std::to_string(m.triangles.size()) + ")"};
    CHECK_EQ(facing_in, 0L);
    // Area of the polyhedron: below the sphere's (chords cut inside), within 2 % at h = 2/23.
    const double area = 4 * glm::pi<double>() * 0.75 * 0.75;
    kit_check::Called<double> got_area{check.area, facts.call + ": its area"};
    CHECK_IN(got_area, 0.98 * area, area);
}

// ---------------------------------------------------------------------------------------------
// lab05.x1 shared vertices
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab05.x1 edge_key: the cubes around a grid edge agree, different edges differ",
          "[lab05][x1][points=3]") {
    const ivec3 n(5, 4, 6);  // points per axis: 4 x 3 x 5 cubes
    std::map<std::int64_t, std::set<std::pair<std::array<int, 3>, int>>> by_key;
    std::map<std::int64_t, std::int64_t> engine_for;
    for (int z = 0; z + 1 < n.z; ++z)
        for (int y = 0; y + 1 < n.y; ++y)
            for (int x = 0; x + 1 < n.x; ++x)
                for (int e = 0; e < 12; ++e) {
                    auto k = edge_key_(ivec3(x, y, z), e, n);
                    const std::int64_t want = engine_edge_key(ivec3(x, y, z), e, n);
                    REQUIRE_IN(k, std::int64_t(0), 3 * std::int64_t(n.x) * n.y * n.z - 1);
                    auto [it, added] = engine_for.emplace(k.value, want);
                    // One key, one grid edge: the key is another cube's key for another edge.
                    REQUIRE_SAYS(it->second == want, k,
                                 "a key of its own: it is also the key of the grid edge the "
                                 "engine numbers " +
                                     std::to_string(it->second) + " (this edge is " +
                                     std::to_string(want) + ")");
                }
    // Grid edges touched by some cube: x edges (nx-1) ny nz, likewise y and z.
    const long edges =
        long(n.x - 1) * n.y * n.z + long(n.x) * (n.y - 1) * n.z + long(n.x) * n.y * (n.z - 1);
    std::set<std::int64_t> distinct_engine;
    for (auto& [k, w] : engine_for) distinct_engine.insert(w);
    kit_check::Called<long> keys{long(engine_for.size()),
                                 "the distinct edge_key(cell, edge, points = " +
                                     kit_check::show(n) + ") over all cubes and edges"};
    CHECK_EQ(keys, edges);  // one per grid edge
    CHECK_EQ(keys, long(distinct_engine.size()));
}

TEST_CASE("lab05.x1 a sphere indexed by your edge keys has no duplicate vertices",
          "[lab05][x1][points=2]") {
    Steps s;
    s.key = lab05::edge_key;
    kit::Mesh m = sphere_mesh(20, 0.7f, s);
    kit::Mesh welded = kit::weld_vertices(m);  // merges equal positions: it must find none
    kit::MeshCheck check = kit::check_mesh(m);
    const std::string what = "the sphere r = 0.7 on 20^3 points, its vertices shared by your "
                             "edge_key(cell, edge, points)";
    kit_check::Called<std::size_t> vertices{m.positions.size(), what + ": its vertices"};
    CHECK_EQ(vertices, welded.positions.size());  // after merging equal positions
    CHECK_SAYS(check.watertight() && check.euler == 2, mesh_facts(what, check),
               "a closed surface: no boundary, manifold, Euler 2");
}
