// Lab 05 — the program's meshing: inputs as sampled fields, and your marching cubes.
#include "views.hpp"

#include "lab05.hpp"

#include "kit/measure.hpp"
#include "kit/scene_grid.hpp"
#include "kit/scenes.hpp"
#include "kit/background.hpp"
#include "kit/task.hpp"

#include <filesystem>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace lab05 {

namespace {

bool ends_with(const std::string& s, const std::string& end) {
    return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// Bounds of an SDF scene: the cells of a coarse grid the surface can reach, plus a margin.
std::array<vec3, 2> scene_bounds(const kit::Program& sdf) {
    const int n = 48;
    const float lo = -6.0f, h = 12.0f / float(n - 1);
    vec3 a(std::numeric_limits<float>::infinity()), b(-a);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                vec3 p = vec3(lo) + h * vec3(x, y, z);
                if (std::abs(sdf(p)) <= h) a = min(a, p), b = max(b, p);
            }
    if (a.x > b.x)
        throw std::invalid_argument("--scene: the scene has no surface inside [-6, 6]^3");
    return {a - vec3(0.1f), b + vec3(0.1f)};
}

}  // namespace

namespace {
Field input_field(const std::string& input, int n);  // the input at its own iso (below)
}

Field make_field(const std::string& input, int n, std::optional<float> iso) {
    Field f = input_field(input, n);
    if (iso && *iso != f.settings.iso) {  // another level set: no known distance to it
        f.settings.iso = *iso;
        f.distance = nullptr;
    }
    if (iso) f.name += ", iso " + kit::fmt(*iso);
    return f;
}

std::string no_surface(const Field& f) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (float v : f.grid.values)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    const std::string iso = kit::fmt(f.settings.iso);
    if (lo > hi) return "no surface: the grid holds no finite value";
    if (lo < f.settings.iso && hi >= f.settings.iso) return "";
    return "no surface: the values lie in [" + kit::fmt(lo) + ", " + kit::fmt(hi) + "], iso " +
           iso + (f.settings.iso < lo || f.settings.iso > hi ? " is outside them" : "") +
           " (--iso V meshes another level)";
}

namespace {
Field input_field(const std::string& input, int n) {
    if (n < 2 || n > 512)
        throw std::invalid_argument("grid size " + std::to_string(n) + " is not in 2..512");
    Field f;
    if (input == "metaballs") {
        auto balls = kit::peers_balls3d();
        f.name = "metaballs (peers' 8 balls, seed 6)";
        f.grid = kit::sample_metaballs3d(balls, n);
        f.settings.iso = 1.0f, f.settings.outside = kit::Outside::below;
        f.settings.spacing = vec3(1.0f / float(n - 1));
        f.distance = [balls](dvec3 p) { return kit::metaball_distance(balls, p); };
        return f;
    }
    if (ends_with(input, ".f32") || ends_with(input, ".f64")) {
        f.grid = kit::read_grid3(input);
        f.name = std::filesystem::path(input).filename().string();
        const ivec3 g(f.grid.nx, f.grid.ny, f.grid.nz);
        f.settings.spacing = vec3(1.0f) / vec3(max(g - 1, ivec3(1)));
        // The peers' metaballs (iso 1 on [0, 1]^3) only when the values are theirs, whatever
        // the file is called: checked at 1000 corners spread over the grid.
        auto balls = kit::peers_balls3d();
        const kit::Grid3& q = f.grid;
        bool theirs = q.nx >= 2 && q.ny >= 2 && q.nz >= 2;
        for (int k = 0; k < 1000 && theirs; ++k) {
            const size_t i = size_t(k) * 7919 * 104729 % q.values.size();
            const int ix = int(i % size_t(q.nx)), iy = int(i / size_t(q.nx) % size_t(q.ny)),
                      iz = int(i / (size_t(q.nx) * q.ny));
            const double want = kit::metaball_field(balls, dvec3(ix, iy, iz) / dvec3(g - 1)),
                         got = q.values[i];
            theirs = std::abs(got - want) <= 1e-5 * std::max(1.0, std::abs(want));
        }
        if (theirs) {
            f.settings.iso = 1.0f, f.settings.outside = kit::Outside::below;
            f.distance = [balls](dvec3 p) { return kit::metaball_distance(balls, p); };
        }  // any other grid: iso 0, inside below (an SDF), no truth known
        if (theirs) f.name += " (holds the peers' balls)";
        return f;
    }
    kit::Scene scene;
    try {
        scene = kit::resolve_scene(input);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(e.what()) +
                                    "; lab05 also takes 'metaballs' or a raw .f32/.f64 grid");
    }
    kit::Program sdf(scene.root);
    auto [lo, hi] = scene_bounds(sdf);
    f.name = "scene '" + scene.name + "'";
    f.grid = kit::sample_scene(
        sdf, lo, hi, ivec3(n));  // pruned: blocks far from the surface hold a bound, same mesh
    f.settings.origin = lo, f.settings.spacing = kit::grid_spacing(lo, hi, ivec3(n));
    f.distance = [sdf](dvec3 p) { return double(std::abs(sdf(vec3(p)))); };
    return f;
}
}  // namespace

namespace {

// The engine's triangles of a case, in the form of lab05.t3.
std::vector<Triangle> engine_triangles(int c, const std::array<vec3, 12>& at) {
    std::vector<Triangle> out;
    for (auto e : kit::cube_triangle_edges(c, kit::Outside::above))
        out.push_back({at[e[0]], at[e[1]], at[e[2]], e});
    return out;
}

// Whether a task's function is done: it runs without kit::NotImplemented (any other error is
// the function's own, and shows where it is used).
template <class F> bool done(F&& f) {
    try {
        return kit::unfinished_task(f).empty();
    } catch (const std::exception&) { return true; }
}

}  // namespace

// The loop every marching cubes has, with the per-cube steps given as functions; `cube` sees
// every cube (cell, corners, case, crossings, triangles; case -1 where a corner is NaN). Each
// edge's crossing is computed from its lower grid corner to its upper one (kit::mc::edge_corners
// lists that one first), so the cubes around a grid edge compute the very same point: welding
// by position then closes the mesh.
template <class Visit> void march(const Field& f, const Steps& steps, Visit&& cube) {
    const kit::Grid3& g = f.grid;
    const vec3 o = f.settings.origin, h = f.settings.spacing;
    for (int z = 0; z + 1 < g.nz; ++z)
        for (int y = 0; y + 1 < g.ny; ++y)
            for (int x = 0; x + 1 < g.nx; ++x) {
                Corners v;
                bool nan = false;
                for (int i = 0; i < 8; ++i) {
                    ivec3 q = ivec3(x, y, z) + kit::mc::corner_offset[i];
                    v[i] = g.at(q.x, q.y, q.z);
                    nan = nan || std::isnan(v[i]);
                }
                std::array<vec3, 12> at{};
                if (nan) {  // the engine's policy: no triangles where data is missing
                    cube(ivec3(x, y, z), v, -1, at, std::vector<Triangle>{});
                    continue;
                }
                const int c = steps.cube_case(v, f.settings.iso);
                if (c < 0 || c > 255)
                    throw std::runtime_error("lab05.t1: cube_case gave " + std::to_string(c) +
                                             " for the cube at (" + std::to_string(x) + ", " +
                                             std::to_string(y) + ", " + std::to_string(z) +
                                             "); a case is in 0..255");
                if (c == 0 || c == 255) {
                    cube(ivec3(x, y, z), v, c, at, std::vector<Triangle>{});
                    continue;
                }
                for (int e = 0; e < 12; ++e) {
                    if (!(kit::mc::edge_table[c] >> e & 1)) continue;
                    int a = kit::mc::edge_corners[e][0], b = kit::mc::edge_corners[e][1];
                    vec3 pa = o + h * vec3(ivec3(x, y, z) + kit::mc::corner_offset[a]);
                    vec3 pb = o + h * vec3(ivec3(x, y, z) + kit::mc::corner_offset[b]);
                    at[e] = steps.edge_crossing(pa, pb, v[a], v[b], f.settings.iso);
                }
                cube(ivec3(x, y, z), v, c, at, steps.cube_triangles(c, at));
            }
}

namespace {

void add_soup(kit::Mesh& m, const Triangle& t, bool flip) {
    auto i = std::uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {t.a, t.b, t.c});
    m.triangles.push_back(flip ? std::array<std::uint32_t, 3>{i, i + 2, i + 1}
                               : std::array<std::uint32_t, 3>{i, i + 1, i + 2});
}

}  // namespace

Steps your_steps() {
    const bool keys = done([] { edge_key(ivec3(0), 0, ivec3(2)); });
    return {cube_case, edge_crossing, cube_triangles, keys ? edge_key : nullptr, false, true, "",
            ""};
}

Steps mixed_steps() {
    Steps s = your_steps();
    const bool yours[4] = {done([] { cube_case(Corners{}, 0.0f); }),
                           done([] { edge_crossing(vec3(0), vec3(1), -1.0f, 1.0f, 0.0f); }),
                           done([] { cube_triangles(1, {}); }), s.edge_key != nullptr};
    s.any_yours = yours[0] || yours[1] || yours[2] || yours[3];
    if (!s.any_yours) return s;
    if (!yours[0]) s.cube_case = kit::cube_case;
    if (!yours[1]) s.edge_crossing = kit::edge_crossing;
    if (!yours[2]) s.cube_triangles = engine_triangles;
    s.weld = !yours[3];
    const char* names[4] = {"t1 case index", "t2 crossings", "t3 triangles", "x1 shared vertices"};
    std::string mine, engine;
    for (int k = 0; k < 4; ++k) {
        s.label += std::string(k ? "   " : "") + names[k] + (yours[k] ? ": yours" : ": engine");
        (yours[k] ? mine : engine) += std::string(" ") + names[k][0] + names[k][1];
    }
    if (!engine.empty()) s.brief = "yours:" + mine + ", engine:" + engine;
    return s;
}

kit::Mesh march_mesh(const Field& f, const Steps& steps, bool* soup) {
    const bool flip = f.settings.outside == kit::Outside::below;  // yours point above iso
    const ivec3 points(f.grid.nx, f.grid.ny, f.grid.nz);
    kit::Mesh m;
    std::unordered_map<std::int64_t, std::uint32_t> index;
    march(f, steps,
          [&](ivec3 cell, const Corners&, int, const std::array<vec3, 12>&,
              const std::vector<Triangle>& triangles) {
              for (const Triangle& t : triangles) {
                  if (!steps.edge_key) {
                      add_soup(m, t, flip);
                      continue;
                  }
                  std::array<std::uint32_t, 3> tri;
                  const vec3 p[3] = {t.a, t.b, t.c};
                  for (int k = 0; k < 3; ++k) {
                      auto [it, added] = index.emplace(steps.edge_key(cell, t.edges[k], points),
                                                       std::uint32_t(m.positions.size()));
                      if (added) m.positions.push_back(p[k]);
                      tri[k] = it->second;
                  }
                  if (flip) std::swap(tri[1], tri[2]);
                  m.triangles.push_back(tri);
              }
          });
    if (steps.edge_key == nullptr && steps.weld) m = kit::weld_vertices(m);
    if (soup) *soup = steps.edge_key == nullptr && !steps.weld;
    return m;
}

kit::Mesh engine_soup(const Field& f) {
    kit::Mesh m;
    const bool flip = f.settings.outside == kit::Outside::below;
    march(f, engine_steps(),
          [&](ivec3, const Corners&, int, const std::array<vec3, 12>&,
              const std::vector<Triangle>& triangles) {
              for (const Triangle& t : triangles) add_soup(m, t, flip);
          });
    return m;
}

Steps engine_steps() {
    return {kit::cube_case, kit::edge_crossing, engine_triangles, nullptr, true, false, "", ""};
}

std::vector<CubeStep> record_march(const Field& f, const Steps& steps) {
    std::vector<CubeStep> out;
    const kit::Grid3& g = f.grid;
    out.reserve(size_t(std::max(g.nx - 1, 0)) * std::max(g.ny - 1, 0) * std::max(g.nz - 1, 0));
    march(f, steps,
          [&](ivec3 cell, const Corners& v, int c, const std::array<vec3, 12>& at,
              const std::vector<Triangle>& triangles) {
              if (cell.x == 0) kit::cancel_point();  // once a row: the window may have moved on
              out.push_back({cell, v, c, at, triangles});
          });
    return out;
}

kit::CubeView cube_view(int case_index, int step, float yaw_deg, float pitch_deg,
                        const Steps& steps) {
    namespace mc = kit::mc;
    kit::CubeView v;
    for (int i = 0; i < 8; ++i)
        v.values[i] = (case_index >> i & 1) ? -0.25f - 0.09f * i : 0.15f + 0.08f * ((i * 5) % 8);
    v.step = step, v.yaw_deg = yaw_deg, v.pitch_deg = pitch_deg;
    v.unfinished = kit::unfinished_task([&] {
        const int c = steps.cube_case(v.values, 0.0f);
        if (c < 0 || c > 255) {  // no row of the tables: nothing more to show
            v.unfinished = "lab05.t1 gave " + std::to_string(c) + ", not a case in 0..255";
            return;
        }
        v.case_index = c;
        std::array<vec3, 12> at{};
        for (int e = 0; e < 12; ++e)
            if (mc::edge_table[c] >> e & 1) {
                int a = mc::edge_corners[e][0], b = mc::edge_corners[e][1];
                at[e] = v.crossing[e] =
                    steps.edge_crossing(vec3(mc::corner_offset[a]), vec3(mc::corner_offset[b]),
                                        v.values[a], v.values[b], 0.0f);
            }
        for (const Triangle& t : steps.cube_triangles(c, at))
            v.triangles.push_back({t.a, t.b, t.c});
    });
    if (!v.unfinished.empty() && v.unfinished.find(' ') == std::string::npos)
        v.unfinished += " not implemented";
    return v;
}

Meshes make_meshes(const std::string& input, int n, std::optional<float> iso) {
    Meshes m{make_field(input, n, iso)};
    m.engine = kit::marching_cubes(m.field.grid, m.field.settings);
    if (m.engine.triangles.empty()) m.empty = no_surface(m.field);
    m.steps = mixed_steps();
    m.unfinished = kit::unfinished_task([&] { m.yours = march_mesh(m.field, m.steps, &m.soup); });
    return m;
}

std::string checks(const char* who, const kit::Mesh& m, bool soup) {
    kit::MeshCheck c = kit::check_mesh(m);
    return std::string(who) + ": V " + std::to_string(c.vertices) + "  F " +
           std::to_string(c.triangles) + "  Euler " + std::to_string(c.euler) + "  open edges " +
           std::to_string(c.boundary_edges) + (soup ? " (a soup: lab05.x1 indexes it)" : "");
}

}  // namespace lab05
