// Tests of kit/mc_tables and kit/marching_cubes: the tables against their faces, all 256 cases
// closed in a grid, spheres and the peers' metaballs watertight with the right Euler
// characteristic, the policy for awkward values, threads giving the same mesh.
#include "kit/marching_cubes.hpp"

#include "grading/catch.hpp"

#include <bit>
#include <limits>
#include <map>
#include <set>

using namespace kit;

namespace {

// The number of 6-connected pieces of the corners below iso of case c.
int below_pieces(int c) {
    int pieces = 0, seen = 0;
    for (int s = 0; s < 8; ++s) {
        if (!(c >> s & 1) || (seen >> s & 1)) continue;
        ++pieces;
        int stack[8], top = 0;
        stack[top++] = s, seen |= 1 << s;
        while (top) {
            int a = stack[--top];
            for (int e = 0; e < 12; ++e) {
                int u = mc::edge_corners[e][0], v = mc::edge_corners[e][1],
                    b = u == a   ? v
                        : v == a ? u
                                 : -1;
                if (b >= 0 && (c >> b & 1) && !(seen >> b & 1)) seen |= 1 << b, stack[top++] = b;
            }
        }
    }
    return pieces;
}

Grid3 sphere_grid(int n, float r, vec3 centre, McSettings& s) {
    s.origin = vec3(-1.0f), s.spacing = grid_spacing(vec3(-1.0f), vec3(1.0f), ivec3(n));
    return sample_grid([=](vec3 p) { return length(p - centre) - r; }, vec3(-1.0f), vec3(1.0f),
                       ivec3(n));
}

}  // namespace

TEST_CASE("kit mc tables: the edge table is Bourke's, rows use exactly the crossing edges",
          "[kit][mc]") {
    const std::uint16_t bourke_start[16] = {0x0,   0x109, 0x203, 0x30a, 0x406, 0x50f, 0x605, 0x70c,
                                            0x80c, 0x905, 0xa0f, 0xb06, 0xc0a, 0xd03, 0xe09, 0xf00};
    for (int c = 0; c < 16; ++c) CHECK(mc::edge_table[c] == bourke_start[c]);
    CHECK(mc::edge_table[255] == 0);
    CHECK(mc::edge_table[254] == 0x109);
    // Bourke's first rows, up to where a triangle starts (the kit derives its rows).
    CHECK(std::set<int>{mc::tri_table[1][0], mc::tri_table[1][1], mc::tri_table[1][2]} ==
          std::set<int>{0, 8, 3});
    for (int c = 0; c < 256; ++c) {
        CAPTURE(c);
        std::set<int> used;
        for (int i = 0; mc::tri_table[c][i] >= 0; ++i) used.insert(mc::tri_table[c][i]);
        std::set<int> crossing;
        for (int e = 0; e < 12; ++e)
            if (mc::edge_table[c] >> e & 1) crossing.insert(e);
        CHECK(used == crossing);
        CHECK(mc::triangle_count(c) <= mc::max_triangles);
    }
    CHECK(mc::derive_tri_table() == mc::tri_table);
}

TEST_CASE(
    "kit mc tables: every case, alone in a grid, meshes to closed spheres (Euler 2 per piece)",
    "[kit][mc]") {
    // The cube's 8 corners in the middle of a 4^3 grid whose other points are above iso: the
    // true surface is closed, one sphere around each 6-connected piece of below corners.
    for (int c = 0; c < 256; ++c) {
        Grid3 g;
        g.nx = g.ny = g.nz = 4;
        g.values.assign(64, 1.0f);
        for (int i = 0; i < 8; ++i) {
            ivec3 q = ivec3(1) + mc::corner_offset[i];
            g.values[(q.z * 4 + q.y) * 4 + q.x] =
                (c >> i & 1) ? -0.5f - 0.05f * i : 0.3f + 0.07f * i;
        }
        McSettings s;
        Mesh m = marching_cubes(g, s);
        MeshCheck k = check_mesh(m);
        CAPTURE(c, k.boundary_edges, k.nonmanifold_edges, k.misoriented_edges, k.euler);
        REQUIRE(k.watertight());
        REQUIRE(k.euler == 2 * below_pieces(c));
        REQUIRE(k.degenerate_triangles == 0);
        REQUIRE(k.unreferenced_vertices == 0);
    }
}

TEST_CASE("kit mc tables: the 1987 complement-symmetric table cracks on ambiguous faces",
          "[kit][mc]") {
    auto lc = mc::complement_symmetric_tri_table();
    // Same edges per case, but some face of some pair of cases is cut differently.
    int differs = 0;
    for (int c = 0; c < 256; ++c) differs += lc[c] != mc::tri_table[c];
    CHECK(differs > 0);
}

TEST_CASE("kit marching_cubes: a sphere is watertight, outward, Euler 2, error ~ h^2",
          "[kit][mc]") {
    double last = 0;
    for (int n : {16, 32, 64}) {
        McSettings s;
        const vec3 centre(0.02f, -0.03f, 0.01f);
        Grid3 g = sphere_grid(n, 0.7f, centre, s);
        Mesh m = marching_cubes(g, s);
        MeshCheck c = check_mesh(m);
        CAPTURE(n, c.boundary_edges, c.euler);
        CHECK(c.watertight());
        CHECK(c.euler == 2);
        CHECK(c.degenerate_triangles == 0);
        double err = 0;
        for (vec3 p : m.positions) err = std::max(err, std::abs(double(length(p - centre)) - 0.7));
        long inward = 0;
        for (size_t t = 0; t < m.triangles.size(); ++t)
            inward += glm::dot(triangle_area_vector(m, t),
                               dvec3(m.positions[m.triangles[t][0]] - centre)) <= 0;
        CHECK(inward == 0);
        if (last > 0) CHECK(err < last / 3);  // second order: x4 per halving, 3 asked
        last = err;
    }
}

TEST_CASE("kit marching_cubes: the peers' metaballs give four closed surfaces (Euler 8)",
          "[kit][mc]") {
    auto balls = peers_balls3d();
    REQUIRE(balls.size() == 8);
    Grid3 g = sample_metaballs3d(balls, 48);
    McSettings s;
    s.iso = 1.0f, s.outside = Outside::below, s.spacing = vec3(1.0f / 47);
    Mesh m = marching_cubes(g, s);
    MeshCheck c = check_mesh(m);
    CHECK(c.watertight());
    CHECK(c.euler == 8);
    CHECK_THAT(c.area, Catch::Matchers::WithinRel(0.8533, 0.01));  // the peers' README: area 0.8533
    // Outward for a field that is high inside: normals point to lower values.
    long against = 0;
    for (size_t t = 0; t < m.triangles.size(); t += 17) {
        dvec3 grad;
        metaball_field(balls, dvec3(m.positions[m.triangles[t][0]]), &grad);
        against += glm::dot(triangle_area_vector(m, t), grad) >= 0;
    }
    CHECK(against == 0);
}

TEST_CASE("kit marching_cubes: the same mesh for any number of threads", "[kit][mc]") {
    McSettings s;
    Grid3 g = sphere_grid(40, 0.8f, vec3(0.1f, 0, 0), s);
    s.threads = 1;
    Mesh one = marching_cubes(g, s);
    for (int t : {2, 3, 7}) {
        s.threads = t;
        Mesh m = marching_cubes(g, s);
        CHECK(m.positions == one.positions);
        CHECK(m.triangles == one.triangles);
    }
}

TEST_CASE("kit marching_cubes: corners exactly at iso give no holes and no degenerate triangles",
          "[kit][mc]") {
    Grid3 g = sample_grid([](vec3 p) { return dot(p, p) - 25.0f; }, vec3(-7), vec3(7), ivec3(15));
    int zeros = 0;
    for (float v : g.values) zeros += v == 0.0f;
    REQUIRE(zeros > 0);
    McSettings s;
    s.origin = vec3(-7);
    McStats st;
    Mesh m = marching_cubes(g, s, &st);
    MeshCheck c = check_mesh(m);
    INFO("zero corners " << zeros << ", welded crossings " << st.corner_vertices << ", dropped "
                         << st.dropped_triangles);
    CHECK(c.watertight());
    CHECK(c.euler == 2);
    CHECK(c.degenerate_triangles == 0);
    CHECK(st.corner_vertices > 0);
    // A plane through a layer of grid points.
    Grid3 p = sample_grid([](vec3 q) { return q.z - 2.0f; }, vec3(0), vec3(4), ivec3(5));
    Mesh pm = marching_cubes(p, McSettings{});
    MeshCheck pc = check_mesh(pm);
    CHECK(pc.degenerate_triangles == 0);
    CHECK(pc.triangles == 32);  // 4 x 4 quads on the plane z = 2
    for (vec3 q : pm.positions) CHECK(q.z == 2.0f);
}

TEST_CASE("kit marching_cubes: empty, uniform, NaN and far-away grids", "[kit][mc]") {
    Grid3 none;
    CHECK_THROWS_AS(marching_cubes(none, McSettings{}), std::invalid_argument);
    Grid3 thin;
    thin.nx = 1, thin.ny = 4, thin.nz = 4, thin.values.assign(16, 0.0f);
    CHECK_THROWS_AS(marching_cubes(thin, McSettings{}), std::invalid_argument);
    McSettings bad;
    bad.spacing = vec3(1, 0, 1);
    Grid3 ok;
    ok.nx = ok.ny = ok.nz = 2, ok.values.assign(8, 1.0f);
    CHECK_THROWS_AS(marching_cubes(ok, bad), std::invalid_argument);
    Grid3 inside = ok, outside = ok;
    inside.values.assign(8, -1.0f);
    CHECK(marching_cubes(inside, McSettings{}).triangles.empty());
    CHECK(marching_cubes(outside, McSettings{}).triangles.empty());
    // NaN: cubes with a NaN corner are skipped, never a NaN vertex.
    McSettings s;
    Grid3 g = sphere_grid(24, 0.7f, vec3(0), s);
    int nans = 0;
    for (size_t i = 0; i < g.values.size(); i += 501)
        if (std::abs(g.values[i]) < 0.15f)
            g.values[i] = std::numeric_limits<float>::quiet_NaN(), ++nans;
    REQUIRE(nans > 0);
    McStats st;
    Mesh m = marching_cubes(g, s, &st);
    MeshCheck c = check_mesh(m);
    CHECK(c.non_finite_vertices == 0);
    CHECK(st.nan_cubes > 0);
    CHECK(st.nan_cubes <= 8 * nans);
    CHECK(c.boundary_edges > 0);  // open where the data is missing
    // Inf values: finite vertices.
    Grid3 inf = sphere_grid(12, 0.6f, vec3(0), s);
    inf.values[size_t(6 * 12 * 12 + 6 * 12 + 6)] = -std::numeric_limits<float>::infinity();
    CHECK(check_mesh(marching_cubes(inf, s)).non_finite_vertices == 0);
    // Far from the origin: still closed.
    McSettings far;
    far.origin = vec3(1e4f - 1.0f), far.spacing = vec3(2.0f / 23);
    Grid3 fg = sample_grid([](vec3 p) { return float(glm::length(dvec3(p) - dvec3(1e4)) - 0.7); },
                           vec3(1e4f - 1.0f), vec3(1e4f + 1.0f), ivec3(24));
    MeshCheck fc = check_mesh(marching_cubes(fg, far));
    CHECK(fc.watertight());
    CHECK(fc.euler == 2);
    CHECK(fc.degenerate_triangles == 0);
}

TEST_CASE("kit marching_cubes: odd sizes, plateaus at iso, a grazing plane, bad parameters",
          "[kit][mc][stiff]") {
    // Odd, unequal sizes and spacings: still one closed sphere.
    const vec3 lo(-1.2f, -1.2f, -1.4f), hi(1.2f, 1.2f, 1.4f);
    McSettings odd;
    odd.origin = lo, odd.spacing = grid_spacing(lo, hi, ivec3(7, 13, 29));
    const Grid3 g = sample_grid([](vec3 p) { return length(p) - 0.7f; }, lo, hi, ivec3(7, 13, 29));
    MeshCheck c = check_mesh(marching_cubes(g, odd));
    CHECK(c.watertight());
    CHECK(c.euler == 2);

    // A tiny sphere, r = 1e-4 on h = 1.2e-5: only r / h matters.
    McSettings tiny;
    tiny.origin = vec3(-1.4e-4f),
    tiny.spacing = grid_spacing(vec3(-1.4e-4f), vec3(1.4e-4f), ivec3(24));
    c = check_mesh(marching_cubes(sample_grid([](vec3 p) { return length(p) - 1e-4f; },
                                              vec3(-1.4e-4f), vec3(1.4e-4f), ivec3(24)),
                                  tiny));
    CHECK(c.watertight());
    CHECK(c.euler == 2);
    CHECK(c.degenerate_triangles == 0);
    // The smallest grid: one cube, one corner below, one triangle.
    Grid3 one{2, 2, 2, {-1, 1, 1, 1, 1, 1, 1, 1}};
    c = check_mesh(marching_cubes(one, McSettings{}));
    CHECK(c.triangles == 1);
    CHECK(c.boundary_edges == 3);
    // A plateau exactly at iso counts as above: max(d, 0) has no inside, min(d, 0) is closed.
    McSettings s;
    Grid3 top = sphere_grid(24, 0.7f, vec3(0), s), bottom = top;
    for (float& v : top.values) v = std::max(v, 0.0f);
    for (float& v : bottom.values) v = std::min(v, 0.0f);
    CHECK(marching_cubes(top, s).triangles.empty());
    c = check_mesh(marching_cubes(bottom, s));
    CHECK(c.watertight());
    CHECK(c.euler == 2);
    CHECK(c.degenerate_triangles == 0);
    // A plane grazing a layer of corners: crossings welded, nothing collapses, one open sheet.
    const Grid3 plane =
        sample_grid([](vec3 p) { return p.z - 3.0f - 1e-6f * p.x; }, vec3(0), vec3(8), ivec3(9));
    McStats st;
    c = check_mesh(marching_cubes(plane, McSettings{}, &st));
    CHECK(st.corner_vertices > 0);
    CHECK(c.triangles > 0);
    CHECK(c.degenerate_triangles == 0);
    CHECK(c.non_finite_vertices == 0);
    CHECK(c.nonmanifold_edges == 0);
    CHECK(c.euler == 1);
    // Degenerate parameters are errors that say which.
    McSettings flat = s, nan_iso = s;
    flat.spacing.y = 0.0f;
    CHECK_THROWS_WITH(marching_cubes(top, flat),
                      Catch::Matchers::ContainsSubstring("spacing (") &&
                          Catch::Matchers::ContainsSubstring("must be positive"));
    nan_iso.iso = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_WITH(marching_cubes(top, nan_iso),
                      Catch::Matchers::ContainsSubstring("iso is nan"));
}

TEST_CASE("kit marching_cubes: per-cube steps follow the policy", "[kit][mc]") {
    CHECK(cube_case({0, -1, 0, 0, 0, 0, 0, 0}, 0.0f) == 2);
    CHECK(crossing_t(-1.0f, 3.0f, 0.0f) == 0.25f);
    CHECK(crossing_t(-std::numeric_limits<float>::infinity(),
                     std::numeric_limits<float>::infinity(), 0.0f) == 0.5f);
    CHECK(edge_crossing(vec3(0), vec3(2), 1.0f, 1.0f, 1.0f) == vec3(1));
    CHECK_THROWS_AS(cube_triangle_edges(256), std::out_of_range);
    CHECK(cube_triangle_edges(1, Outside::below)[0] == std::array<int, 3>{8, 3, 0});
    CHECK(cube_triangle_edges(1, Outside::above)[0] == std::array<int, 3>{8, 0, 3});
}

namespace {
/// Every edge of exactly two triangles, no degenerate triangle: what the plateau rule promises.
void check_closed(const Mesh& m, const McStats& st, const char* what) {
    const MeshCheck c = check_mesh(m);
    CAPTURE(what, c.triangles, c.boundary_edges, c.nonmanifold_edges, c.misoriented_edges,
            c.degenerate_triangles, st.corner_vertices, st.plateau_triangles);
    CHECK(c.boundary_edges == 0);
    CHECK(c.nonmanifold_edges == 0);
    CHECK(c.misoriented_edges == 0);
    CHECK(c.degenerate_triangles == 0);
}
}  // namespace

TEST_CASE("kit marching_cubes: two boxes touching on a grid plane are one closed surface",
          "[kit][mc][stiff]") {
    // The interface x = 0 is a layer of grid points exactly at iso (the min of the two box
    // distances is 0 there), between two inside layers: without the plateau rule, 16 triangles
    // on it in coincident opposite pairs and 12 edges of four triangles.
    const auto box = [](vec3 p, vec3 c, vec3 b) {
        const vec3 q = abs(p - c) - b;
        return length(max(q, vec3(0.0f))) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0f);
    };
    const Grid3 g = sample_grid(
        [&](vec3 p) {
            return std::min(box(p, vec3(-0.5f, 0, 0), vec3(0.5f, 0.375f, 0.375f)),
                            box(p, vec3(0.5f, 0, 0), vec3(0.5f, 0.375f, 0.375f)));
        },
        vec3(-1.5f), vec3(1.5f), ivec3(13));  // h = 0.25, exact in float: x = 0 is a grid plane
    McSettings s;
    s.origin = vec3(-1.5f), s.spacing = grid_spacing(vec3(-1.5f), vec3(1.5f), ivec3(13));
    McStats st;
    const Mesh m = marching_cubes(g, s, &st);
    check_closed(m, st, "two boxes");
    CHECK(check_mesh(m).euler == 2);    // one surface around both
    CHECK(st.plateau_triangles == 16);  // 2 x 2 quads on the interface, from each side
    for (vec3 p : m.positions)
        CHECK(!(p.x == 0.0f && std::abs(p.y) < 0.2f && std::abs(p.z) < 0.2f));
}

TEST_CASE("kit marching_cubes: integer grids and random grids with many corners at iso are "
          "manifold and watertight",
          "[kit][mc][stiff]") {
    // Values in {-1, 0, 1} (a third of the corners exactly at iso) and small integers, on grids
    // whose border is outside (so every surface is closed): each mesh has no boundary edge, no
    // edge of more than two triangles, and no degenerate triangle.
    std::uint64_t state = 2305;
    auto next = [&]() {
        state += 0x9e3779b97f4a7c15ull;
        std::uint64_t z = state;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    };
    // Kinds: -1..1, -2..2, -3..3, and {-1, 0} (inside or exactly at iso: plateaus everywhere).
    long plateau = 0;
    for (int trial = 0; trial < 800; ++trial) {
        const int n = 4 + int(next() % 5), kind = trial % 4, range = kind == 3 ? 1 : 1 + kind;
        Grid3 g{n, n, n, std::vector<float>(size_t(n) * n * n, 1.0f)};
        for (int z = 1; z + 1 < n; ++z)
            for (int y = 1; y + 1 < n; ++y)
                for (int x = 1; x + 1 < n; ++x)
                    g.values[(size_t(z) * n + y) * n + x] =
                        kind == 3 ? -float(next() % 2)
                                  : float(int(next() % std::uint64_t(2 * range + 1)) - range);
        for (Outside side : {Outside::above, Outside::below}) {
            McSettings s;
            s.outside = side;
            McStats st;
            const Mesh m = marching_cubes(g, s, &st);
            CAPTURE(trial, n, kind, int(side));
            check_closed(m, st, "random integers");
            plateau += st.plateau_triangles;
        }
    }
    CHECK(plateau > 0);  // the rule had work to do
}
