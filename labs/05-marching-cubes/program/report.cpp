// Lab 05 — the --report: error against grid size and run time on the peers' metaballs (yours and
// the engine's), watertightness and Euler checks, and the stiff cases the policy is for.
#include "report.hpp"

#include "lab05.hpp"
#include "views.hpp"

#include "kit/exactness.hpp"
#include "kit/figure.hpp"
#include "kit/measure.hpp"
#include "kit/task.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

namespace lab05 {

namespace {

using kit::fmt;

struct Row {
    int n = 0;
    std::string method;
    kit::Mesh mesh;
    kit::MeshCheck check;
    kit::MeshError error;
    kit::Timing time;
    std::string unfinished;
};

// --- 1. error against grid size and run time -------------------------------------------------
std::string sweep_section(const kit::LabOptions& o) {
    std::vector<int> sizes = o.quick ? std::vector<int>{12, 16, 24, 32, 48, 64}
                                     : std::vector<int>{12, 16, 24, 32, 48, 64, 96, 128, 192, 256};
    std::vector<Row> rows;
    for (size_t i = 0; i < sizes.size(); ++i) {
        const int n = sizes[i];
        kit::progress(int(i + 1), int(sizes.size()),
                      "meshing the metaballs at " + std::to_string(n) + "^3");
        Field f = make_field("metaballs", n);
        Row e{n, "engine"};
        e.time = kit::time_runs([&] { e.mesh = kit::marching_cubes(f.grid, f.settings); }, 3, 25,
                                o.quick ? 0.1 : 0.4);
        rows.push_back(e);
        Row y{n, "yours (lab05.cpp)"};
        if (n <= 128) {
            y.unfinished = kit::unfinished_task([&] { y.mesh = march_mesh(f, your_steps()); });
            if (y.unfinished.empty())
                y.time = kit::time_runs([&] { y.mesh = march_mesh(f, your_steps()); }, 1, 5,
                                        o.quick ? 0.1 : 0.4);
            rows.push_back(y);
        }
        for (size_t r = rows.size() - (n <= 128 ? 2 : 1); r < rows.size(); ++r)
            if (rows[r].unfinished.empty())
                rows[r].check = kit::check_mesh(rows[r].mesh),
                rows[r].error = kit::mesh_error(rows[r].mesh, f.distance);
    }
    // The true area by Richardson extrapolation of the engine's two finest meshes (error ~ h^2).
    std::vector<const Row*> eng;
    for (const Row& r : rows)
        if (r.method == "engine") eng.push_back(&r);
    const Row& a = *eng[eng.size() - 2];
    const Row& b = *eng.back();
    const double ratio = double(b.n - 1) / double(a.n - 1);
    const double area_true = b.check.area + (b.check.area - a.check.area) / (ratio * ratio - 1);

    kit::Sweep sweep{"Lab 05: marching cubes on the peers' metaballs",
                     "max vertex distance",
                     "domain units ([0, 1]^3)",
                     "triangles",
                     {}};
    std::ofstream csv(o.out + "/lab05_grid.csv");
    csv << "method,n,h,vertices,triangles,vertex_max,vertex_mean,centroid_max,centroid_mean,area,"
           "area_error,median_s,min_s,repeats,"
           "euler,boundary_edges,nonmanifold_edges,misoriented_edges,degenerate_triangles\n";
    std::ostringstream md;
    md << "## Error against grid size and run time\n\n"
       << "The peers' 3D metaballs (8 balls, splitmix64 seed 6, iso 1; four closed surfaces), "
          "sampled on N^3 "
          "corners of [0, 1]^3 exactly as `mc3d.py` does. Distances to the true surface by Newton "
          "projection "
          "along grad f (the peers' measure), in domain units; h = 1/(N-1). Area against "
       << fmt(area_true, "%.6f") << ", extrapolated from the engine at N = " << a.n << " and "
       << b.n << ". Times: median of repeats (yours: N <= 128).\n\n"
       << "| method | N | vertices | triangles | max vertex dist | mean vertex dist | max centroid "
          "dist | mean centroid dist | area error | median time | Euler | open edges |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    kit::PlotSpec plot{"Distance to the true surface against grid spacing",
                       "h (domain units)",
                       "distance",
                       true,
                       true,
                       {}};
    std::map<std::string, kit::Series> series;
    for (const Row& r : rows) {
        if (!r.unfinished.empty()) {
            md << "| " << r.method << " | " << r.n << " | " << r.unfinished
               << " is not implemented yet | | | | | | | | | |\n";
            continue;
        }
        const double h = 1.0 / (r.n - 1), area_err = r.check.area - area_true;
        md << "| " << r.method << " | " << r.n << " | " << r.check.vertices << " | "
           << r.check.triangles << " | " << fmt(r.error.vertex_max) << " | "
           << fmt(r.error.vertex_mean) << " | " << fmt(r.error.centroid_max) << " | "
           << fmt(r.error.centroid_mean) << " | " << fmt(area_err) << " | "
           << fmt(r.time.median_s * 1e3) << " ms | " << r.check.euler << " | "
           << r.check.boundary_edges << " |\n";
        csv << '"' << r.method << "\"," << r.n << ',' << h << ',' << r.check.vertices << ','
            << r.check.triangles << ',' << r.error.vertex_max << ',' << r.error.vertex_mean << ','
            << r.error.centroid_max << ',' << r.error.centroid_mean << ',' << r.check.area << ','
            << area_err << ',' << r.time.median_s << ',' << r.time.min_s << ',' << r.time.repeats
            << ',' << r.check.euler << ',' << r.check.boundary_edges << ','
            << r.check.nonmanifold_edges << ',' << r.check.misoriented_edges << ','
            << r.check.degenerate_triangles << "\n";
        kit::SweepRow s;
        s.method = r.method, s.parameter = "N", s.value = r.n, s.error = r.error.vertex_max,
        s.error_mean = r.error.vertex_mean;
        s.time = r.time, s.work = double(r.check.triangles);
        s.note = "Euler " + std::to_string(r.check.euler) +
                 (r.check.watertight() ? ", watertight" : ", NOT watertight");
        sweep.rows.push_back(s);
        for (auto [what, v] : {std::pair<const char*, double>{"vertices", r.error.vertex_max},
                               {"centroids", r.error.centroid_max}}) {
            kit::Series& se = series[r.method + ", max at " + what];
            se.name = r.method + ", max at " + what;
            se.x.push_back(h), se.y.push_back(v);
        }
    }
    kit::Series h2{"c h^2 (slope 2)"};
    const double c =
        b.error.vertex_max * double(b.n - 1) * double(b.n - 1);  // through the finest engine point
    for (int n : sizes)
        h2.x.push_back(1.0 / (n - 1)), h2.y.push_back(c / double(n - 1) / double(n - 1));
    h2.markers = false;
    for (auto& [k, s] : series) plot.series.push_back(s);
    plot.series.push_back(h2);
    kit::write_plot(o.out + "/lab05_error_h", plot);
    kit::write_sweep(o.out + "/lab05_sweep", sweep);
    md << "\nYours and the engine's put vertices on the same linearly interpolated edge points, so "
          "their errors "
          "agree; both fall as h^2 (slope 2 below). Centroids sit on chords, inside the curved "
          "surface, so their "
          "distance is larger than the vertices'. Every engine mesh is watertight with Euler "
          "characteristic 8 "
          "(four spheres); a triangle soup (no lab05.x1) has three vertices per triangle and every "
          "edge open.\n\n"
       << "![distance against h](lab05_error_h.png)\n\n![distance against run "
          "time](lab05_sweep.png)\n\n"
       << "Data: [lab05_grid.csv](lab05_grid.csv), [lab05_sweep.csv](lab05_sweep.csv).\n\n";
    return md.str();
}

// --- 2. stiff cases ---------------------------------------------------------------------------
Field sphere_field(int n, float r, vec3 centre, float half) {
    Field f;
    vec3 lo = centre - vec3(half), hi = centre + vec3(half);
    f.grid = kit::sample_grid(
        [&](vec3 p) { return float(glm::length(dvec3(p) - dvec3(centre)) - double(r)); }, lo, hi,
        ivec3(n));
    f.settings.origin = lo, f.settings.spacing = kit::grid_spacing(lo, hi, ivec3(n));
    f.distance = [=](dvec3 p) { return std::abs(glm::length(p - dvec3(centre)) - double(r)); };
    return f;
}

// The columns of a stiff case: triangles, Euler, open edges, degenerate, max distance, notes.
std::string describe(const kit::Mesh& m, const std::function<double(dvec3)>& distance,
                     const kit::McStats* st = nullptr) {
    kit::MeshCheck c = kit::check_mesh(m);
    std::string notes;
    if (c.non_finite_vertices)
        notes += "**" + std::to_string(c.non_finite_vertices) + " NaN vertices** ";
    if (st && st->corner_vertices)
        notes += std::to_string(st->corner_vertices) + " crossings on corners welded ";
    if (st && st->nan_cubes) notes += std::to_string(st->nan_cubes) + " cubes skipped for NaN ";
    return std::to_string(c.triangles) + " | " + std::to_string(c.euler) + " | " +
           std::to_string(c.boundary_edges) + " | " + std::to_string(c.degenerate_triangles) +
           " | " + (distance && c.triangles ? fmt(kit::mesh_error(m, distance).vertex_max) : "–") +
           " | " + notes;
}

// A slow mesher over any triangle table (for the ambiguous-face comparison).
kit::Mesh mesh_with_table(const kit::Grid3& g, const std::array<kit::mc::TriRow, 256>& table) {
    kit::Mesh m;
    std::map<std::int64_t, std::uint32_t> index;
    for (int z = 0; z + 1 < g.nz; ++z)
        for (int y = 0; y + 1 < g.ny; ++y)
            for (int x = 0; x + 1 < g.nx; ++x) {
                std::array<float, 8> v;
                for (int i = 0; i < 8; ++i) {
                    ivec3 q = ivec3(x, y, z) + kit::mc::corner_offset[i];
                    v[i] = g.at(q.x, q.y, q.z);
                }
                const int c = kit::cube_case(v, 0.0f);
                std::array<std::uint32_t, 3> tri;
                for (int k = 0; table[c][k] >= 0; ++k) {
                    const int e = table[c][k], a = kit::mc::edge_corners[e][0],
                              b = kit::mc::edge_corners[e][1];
                    ivec3 p = ivec3(x, y, z) + kit::mc::corner_offset[a];
                    std::int64_t key =
                        3 * ((std::int64_t(p.z) * g.ny + p.y) * g.nx + p.x) + kit::mc::edge_axis[e];
                    auto [it, added] = index.emplace(key, std::uint32_t(m.positions.size()));
                    if (added)
                        m.positions.push_back(kit::edge_crossing(
                            vec3(p), vec3(ivec3(x, y, z) + kit::mc::corner_offset[b]), v[a], v[b],
                            0.0f));
                    tri[k % 3] = it->second;
                    if (k % 3 == 2) m.triangles.push_back({tri[0], tri[2], tri[1]});
                }
            }
    return m;
}

std::string stiff_section(const kit::LabOptions& o) {
    std::ostringstream md;
    md << "## Stiff and extreme cases\n\n"
          "The engine's policy (kit/marching_cubes.hpp): a corner is below iso when value < iso, "
          "so a value equal "
          "to iso is above and every corner has one side; a crossing that lands on a corner "
          "becomes that corner's "
          "one vertex and triangles that collapse are dropped; cubes with a NaN corner make no "
          "triangles.\n\n"
          "| case | triangles | Euler | open edges | degenerate | max dist | notes | yours "
          "(lab05.cpp): triangles, Euler, open, degenerate | as expected |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    auto row = [&](const std::string& name, const Field& f, const std::string& expected,
                   auto&& ok) {
        std::string engine, yours;
        bool good = false;
        try {
            kit::McStats st;
            kit::Mesh m = kit::marching_cubes(f.grid, f.settings, &st);
            engine = describe(m, f.distance, &st);
            good = ok(kit::check_mesh(m), st);
        } catch (const std::exception& e) {
            engine = std::string("– | – | – | – | – | error: ") + e.what();
            good = expected.rfind("error", 0) == 0;
        }
        try {
            std::string task = kit::unfinished_task([&] {
                kit::MeshCheck c = kit::check_mesh(march_mesh(f, your_steps()));
                yours = std::to_string(c.triangles) + ", " + std::to_string(c.euler) + ", " +
                        std::to_string(c.boundary_edges) + ", " +
                        std::to_string(c.degenerate_triangles);
            });
            if (!task.empty()) yours = task + " not implemented";
        } catch (const std::exception& e) { yours = std::string("error: ") + e.what(); }
        md << "| " << name << " | " << engine << " | " << yours << " | " << expected << ": "
           << (good ? "yes" : "**no**") << " |\n";
    };
    auto closed = [](int euler) {
        return [euler](const kit::MeshCheck& c, const kit::McStats&) {
            return c.watertight() && c.euler == euler && c.degenerate_triangles == 0 &&
                   c.non_finite_vertices == 0;
        };
    };
    auto none = [](const kit::MeshCheck& c, const kit::McStats&) { return c.triangles == 0; };
    // Corners exactly on the surface: x^2 + y^2 + z^2 - 25 on integers, zero at (5,0,0), (3,4,0),
    // ...
    Field exact;
    exact.grid =
        kit::sample_grid([](vec3 p) { return dot(p, p) - 25.0f; }, vec3(-7), vec3(7), ivec3(15));
    exact.settings.origin = vec3(-7), exact.settings.spacing = vec3(1);
    exact.distance = [](dvec3 p) { return std::abs(glm::length(p) - 5.0); };
    row("54 corners exactly at iso", exact, "closed, Euler 2, no degenerate", closed(2));
    Field inside = sphere_field(16, 5.0f, vec3(0), 1.0f),
          outside = sphere_field(16, 0.01f, vec3(3), 1.0f);
    row("all inside", inside, "no triangles", none);
    row("all outside", outside, "no triangles", none);
    Field empty;
    row("empty grid, 0³", empty, "error naming the size", none);
    Field flat;
    flat.grid.nx = 1, flat.grid.ny = 8, flat.grid.nz = 8, flat.grid.values.assign(64, 0.0f);
    row("grid 1 × 8 × 8", flat, "error naming the size", none);
    Field holes = sphere_field(24, 0.7f, vec3(0), 1.0f);
    for (size_t i = 0; i < holes.grid.values.size(); i += 997)
        if (std::abs(holes.grid.values[i]) < 0.2f)
            holes.grid.values[i] = std::numeric_limits<float>::quiet_NaN();
    row("NaN corners near the surface", holes, "open where data is missing, no NaN vertex",
        [](const kit::MeshCheck& c, const kit::McStats& st) {
            return c.non_finite_vertices == 0 && st.nan_cubes > 0 && c.boundary_edges > 0;
        });
    row("sphere, r = 0.7, h = 2/23", sphere_field(24, 0.7f, vec3(0), 1.0f), "closed, Euler 2",
        closed(2));
    row("the same at (1e4, 1e4, 1e4)", sphere_field(24, 0.7f, vec3(1e4f), 1.0f), "closed, Euler 2",
        closed(2));
    row("tiny sphere, r = 1e-4", sphere_field(24, 1e-4f, vec3(0), 1.4e-4f), "closed, Euler 2",
        closed(2));
    // Odd sizes: a box of 7 x 13 x 29 points (spacings 0.4, 0.2, 0.1); the smallest grid.
    Field odd;
    odd.grid =
        kit::sample_grid([](vec3 p) { return float(glm::length(dvec3(p)) - 0.7); },
                         vec3(-1.2f, -1.2f, -1.4f), vec3(1.2f, 1.2f, 1.4f), ivec3(7, 13, 29));
    odd.settings.origin = vec3(-1.2f, -1.2f, -1.4f);
    odd.settings.spacing =
        kit::grid_spacing(vec3(-1.2f, -1.2f, -1.4f), vec3(1.2f, 1.2f, 1.4f), ivec3(7, 13, 29));
    odd.distance = [](dvec3 p) { return std::abs(glm::length(p) - 0.7); };
    row("sphere on 7 × 13 × 29 points", odd, "closed, Euler 2", closed(2));
    Field cube;
    cube.grid.nx = cube.grid.ny = cube.grid.nz = 2, cube.grid.values = {-1, 1, 1, 1, 1, 1, 1, 1};
    row("one cube 2 × 2 × 2, one corner below", cube, "1 triangle, open (the grid's edge)",
        [](const kit::MeshCheck& c, const kit::McStats&) {
            return c.triangles == 1 && c.boundary_edges == 3;
        });
    // Plateaus exactly at iso: max(d, 0) has nothing below iso (its inside equals iso, which
    // counts as above), min(d, 0) is a plateau outside a closed inside.
    Field top = sphere_field(24, 0.7f, vec3(0), 1.0f), bottom = top;
    for (float& v : top.grid.values) v = std::max(v, 0.0f);
    for (float& v : bottom.grid.values) v = std::min(v, 0.0f);
    row("plateau at iso inside: max(d, 0)", top, "no triangles (nothing is below iso)", none);
    row("plateau at iso outside: min(d, 0)", bottom, "closed, Euler 2, no degenerate", closed(2));
    // Grazing: a plane that grazes the layer z = 3 of the grid, every crossing on or next to a
    // corner.
    Field graze;
    graze.grid = kit::sample_grid([](vec3 p) { return p.z - 3.0f - 1e-6f * p.x; }, vec3(0), vec3(8),
                                  ivec3(9));
    graze.distance = [](dvec3 p) { return std::abs(p.z - 3.0 - 1e-6 * p.x) / 1.0; };
    row("plane tilted 1e-6 from the layer z = 3", graze,
        "the plane, no degenerate, open only at the grid's side",
        [](const kit::MeshCheck& c, const kit::McStats&) {
            return c.triangles > 0 && c.degenerate_triangles == 0 && c.non_finite_vertices == 0 &&
                   c.euler == 1 && c.nonmanifold_edges == 0;
        });
    // Degenerate parameters.
    Field flat_spacing = sphere_field(16, 0.7f, vec3(0), 1.0f), nan_iso = flat_spacing;
    flat_spacing.settings.spacing.y = 0.0f;
    row("spacing 0 in y", flat_spacing, "error naming the spacing", none);
    nan_iso.settings.iso = std::numeric_limits<float>::quiet_NaN();
    row("iso = NaN", nan_iso, "error naming iso", none);
    md << "\nThe fields: corners at iso is \\|p\\|² - 25 on the integer grid [-7, 7]³ (zero at (5, "
          "0, 0), "
          "(3, 4, 0), ...); all inside / outside are spheres larger than, or away from, the grid; "
          "the NaN case "
          "sets every 997th value within 0.2 of the surface to NaN; the tiny sphere has h = "
          "1.2e-5. A plateau exactly at iso is above by the policy: max(d, 0) has no inside at "
          "all, and min(d, 0) puts every crossing on the plateau's first corner (t = 1), so its "
          "closed surface is up to one spacing h = 0.087 outside the sphere (the max dist). The "
          "tilted plane has its crossings within 8e-6 of the corners of the layer z = 3 (those at "
          "x = 0 are on them, and welded): thin triangles, none of zero area. Degenerate "
          "parameters are refused with the value that is wrong, never meshed.\n\n"
          "Corners at iso: the engine welds the 54 corner crossings and drops what collapses; a "
          "mesher "
          "without that step (yours, unless you add it) keeps zero-area triangles, which break "
          "normals and "
          "some mesh tools. Far from the origin floats are 1e-3 apart at 1e4: vertices round to "
          "that lattice "
          "(here about the size of the grid's own error), and crossings that round onto a corner "
          "are welded "
          "the same way. A tiny sphere keeps its relative error: only the ratio r / h matters.\n\n";

    md << "The stiff-case matrix: which rows above are each kind of stiff input, and the kit "
          "test (tests/kit/marching_cubes_test.cpp) that checks the engine on them.\n\n"
          "| category | rows | checked by |\n|---|---|---|\n"
          "| far from the origin | the same at (1e4, 1e4, 1e4) | \"empty, uniform, NaN and "
          "far-away grids\" |\n"
          "| tiny | tiny sphere | \"odd sizes, plateaus at iso, a grazing plane, bad "
          "parameters\" |\n"
          "| grazing | plane tilted 1e-6 | the same |\n"
          "| NaN in the field | NaN corners | \"empty, uniform, NaN and far-away grids\" |\n"
          "| plateaus, values exactly at iso | corners exactly at iso, both plateaus | \"corners "
          "exactly at iso give no holes\"; \"odd sizes, plateaus at iso, ...\" |\n"
          "| odd grid sizes | 7 × 13 × 29, 2 × 2 × 2, 1 × 8 × 8, 0³ | the same two |\n"
          "| degenerate parameters | spacing 0, iso NaN | \"odd sizes, plateaus at iso, ...\" "
          "|\n\n";

    // Ambiguous faces: the kit's table against the 1987 table with complement symmetry.
    kit::Random rng(5);
    kit::Grid3 g;
    g.nx = g.ny = g.nz = o.quick ? 10 : 16;
    g.values.resize(size_t(g.nx) * g.ny * g.nz);
    for (int z = 0; z < g.nz; ++z)
        for (int y = 0; y < g.ny; ++y)
            for (int x = 0; x < g.nx; ++x) {
                bool border =
                    x == 0 || y == 0 || z == 0 || x == g.nx - 1 || y == g.ny - 1 || z == g.nz - 1;
                g.values[(size_t(z) * g.ny + y) * g.nx + x] =
                    border ? 1.0f : float(rng.next() * 2.0 - 1.0);
            }
    kit::MeshCheck kit_table = kit::check_mesh(mesh_with_table(g, kit::mc::tri_table));
    kit::MeshCheck lc1987 =
        kit::check_mesh(mesh_with_table(g, kit::mc::complement_symmetric_tri_table()));
    md << "### Ambiguous faces\n\n"
          "A face whose diagonal corners are on the same side has two ways to cut it. The kit's "
          "table cuts every such "
          "face the same way (it separates the corners below iso), so the two cubes sharing a face "
          "agree. The table "
          "of Lorensen and Cline (1987) with complement symmetry gives a case with more than four "
          "corners below the "
          "triangles of its complement: the same face is then cut one way by one cube and the "
          "other way by its "
          "neighbour, and the mesh cracks. Random values in (-1, 1) on a "
       << g.nx
       << "^3 grid with a border above iso "
          "(so the true surface is closed):\n\n"
          "| table | triangles | open edges (cracks) | Euler |\n|---|---|---|---|\n"
       << "| kit (`kit::mc::tri_table`) | " << kit_table.triangles << " | "
       << kit_table.boundary_edges << " | " << kit_table.euler << " |\n"
       << "| 1987, complement symmetry | " << lc1987.triangles << " | " << lc1987.boundary_edges
       << " | " << lc1987.euler << " |\n\n";
    // Two cubes sharing the face x = 1 with corners (1,0,0) and (1,1,1) below: the left cube has
    // 2 corners below, the right one 6 -- the 1987 table cuts their shared face differently.
    kit::Grid3 two;
    two.nx = 3, two.ny = 2, two.nz = 2;
    two.values = {1, 1, -1, 1, 1, -1, 1, 1, -1, 1, 1, -1};
    two.values[(0 * 2 + 0) * 3 + 1] = -1, two.values[(1 * 2 + 1) * 3 + 1] = -1;  // (1,0,0), (1,1,1)
    two.values[(0 * 2 + 1) * 3 + 1] = 1, two.values[(1 * 2 + 0) * 3 + 1] = 1;
    kit::Camera cam =
        kit::camera_for_bounds({vec3(0.3f, 0, 0), vec3(1.7f, 1, 1)}, -60.0f, 20.0f, 480, 360);
    kit::MeshRender wire;
    wire.wireframe = true;
    kit::Mesh good = mesh_with_table(two, kit::mc::tri_table),
              bad = mesh_with_table(two, kit::mc::complement_symmetric_tri_table());
    kit::draw_panels({{"kit table: the face agrees", kit::render_mesh(good, cam, wire)},
                      {"1987 table: a crack on the shared face", kit::render_mesh(bad, cam, wire)}},
                     {480, 360},
                     "two cubes sharing the face x = 1 (2 corners below on the left, 6 on the "
                     "right); white inside the outline: the hole")
        .write_png(o.out + "/lab05_ambiguous.png");
    md << "![the shared face cut two ways](lab05_ambiguous.png)\n\n"
          "Cubes can also be ambiguous inside (two corners below on a body diagonal: one tunnel or "
          "two pieces); "
          "no table can tell from the corners alone, and the kit's picks two pieces, "
          "consistently.\n\n";
    return md.str();
}

}  // namespace

int run_report(const kit::LabOptions& o) {
    std::filesystem::create_directories(o.out);
    std::string md = "# Lab 05 — marching cubes: report\n\n" + sweep_section(o) + stiff_section(o);
    std::ofstream(o.out + "/lab05_report.md") << md;
    std::cout << "lab05: report written to " << o.out << "/lab05_report.md\n";
    return 0;
}

}  // namespace lab05
