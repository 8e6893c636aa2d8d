// Lab 05 benchmark: the engine's marching cubes on the peers' metaballs3d_N.f32 grids (the same
// bytes mc3d.py meshes), one JSON line per measurement in the peers' format, a table on stderr.
//
//   PEERS_OUT=/tmp/peers-out PEERS_EXTRA="build/bin/lab05_bench" bash ../shared/peers/run_all.sh
//   lab05_bench [--data DIR] [--sizes 64,128,256] [--results FILE] [--tasks mc3d,sample_scene]
// A second section (task sample_scene_<scene>) times sampling the "field" and "classic" scenes
// on Lab 05's grids with kit::sample_scene's pruning off and on (sizes up to 128 of --sizes).
// DIR defaults to $PEERS_DATA; FILE (the peers' results.jsonl, default $PEERS_OUT/results.jsonl)
// gives the ratios to vtkFlyingEdges3D measured in the same run.
#include "kit/marching_cubes.hpp"
#include "kit/measure.hpp"
#include "kit/scene_grid.hpp"
#include "kit/scenes.hpp"
#include "kit/parallel.hpp"

#include "read_pass.hpp"

#include <cstring>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace kit;

namespace {

// The peers' seconds_median of one tool at one size, from their JSON lines (tiny, flat parse).
std::map<std::pair<std::string, int>, double> peer_times(const std::string& path) {
    std::map<std::pair<std::string, int>, double> out;
    std::ifstream in(path);
    std::string line;
    auto field = [](const std::string& l, const std::string& key) -> std::string {
        size_t at = l.find("\"" + key + "\": ");
        if (at == std::string::npos) return {};
        at += key.size() + 4;
        size_t end = l.find_first_of(",}", at);
        std::string v = l.substr(at, end - at);
        if (!v.empty() && v.front() == '"') v = v.substr(1, v.size() - 2);
        return v;
    };
    while (std::getline(in, line)) {
        if (field(line, "task") != "mc3d") continue;
        std::string tool = field(line, "tool");
        if (field(line, "normals") == "true") tool += " (normals)";
        if (field(line, "method") == "lorensen") tool += " (lorensen)";
        out[{tool, std::atoi(field(line, "size").c_str())}] =
            std::atof(field(line, "seconds_median").c_str());
    }
    return out;
}

// --- sampling a scene with and without pruning (kit/scene_grid) -------------------------------

// The box Lab 05 meshes a scene in (labs/05-marching-cubes/program/views.cpp scene_bounds, copied:
// the benchmark links the engine only): the cells of a coarse grid the surface reaches, plus 0.1.
std::array<vec3, 2> lab05_scene_bounds(const Program& sdf) {
    const int n = 48;
    const float lo = -6.0f, h = 12.0f / float(n - 1);
    vec3 a(INFINITY), b(-INFINITY);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                vec3 p = vec3(lo) + h * vec3(x, y, z);
                if (std::abs(sdf(p)) <= h) a = min(a, p), b = max(b, p);
            }
    return {a - vec3(0.1f), b + vec3(0.1f)};
}

void bench_sample_scene(const std::vector<int>& sizes) {
    std::fprintf(stderr, "\n%-8s %-5s %7s %10s %10s %8s %12s %12s %8s %9s %6s\n", "scene", "size",
                 "threads", "off s", "on s", "x time", "off nodes", "on nodes", "x nodes",
                 "skipped", "mesh");
    const int threads = kit::default_threads();
    for (const char* name : {"field", "classic"}) {
        const Program sdf(builtin_scene(name).root);
        const std::array<vec3, 2> bounds = lab05_scene_bounds(sdf);
        const vec3 lo = bounds[0],
                   hi = bounds[1];  // not a structured binding: clang 14 cannot capture one
        for (int n : sizes) {
            if (n > 128) continue;  // unpruned "field" at 256^3: minutes
            SceneGridStats st[2];
            Grid3 g[2];
            Timing t[2];
            for (int on : {0, 1}) {
                SceneGridSettings s;
                s.prune = on == 1;
                t[on] = time_runs([&] { g[on] = sample_scene(sdf, lo, hi, ivec3(n), &st[on], s); },
                                  1, 5, 2.0);
            }
            McSettings ms;
            ms.origin = lo, ms.spacing = grid_spacing(lo, hi, ivec3(n));
            const Mesh a = marching_cubes(g[0], ms), b = marching_cubes(g[1], ms);
            const bool same = a.positions.size() == b.positions.size() &&
                              a.triangles == b.triangles &&
                              std::memcmp(a.positions.data(), b.positions.data(),
                                          a.positions.size() * sizeof(vec3)) == 0;
            for (int on : {0, 1})
                std::printf("{\"tool\": \"implicit-lab.kit::sample_scene\", \"task\": "
                            "\"sample_scene_%s\", \"size\": %d, "
                            "\"method\": \"%s\", \"prune\": %s, \"seconds_median\": %.9g, "
                            "\"seconds_min\": %.9g, \"repeats\": %d, \"threads\": %d, "
                            "\"program_size\": %d, \"node_evaluations\": %ld, "
                            "\"full_node_evaluations\": %ld, "
                            "\"interval_evaluations\": %ld, \"corners\": %ld, \"corners_skipped\": "
                            "%ld, \"blocks\": %ld, "
                            "\"blocks_skipped\": %ld, \"triangles\": %zu, \"mesh_identical\": %s, "
                            "\"time_ratio_off_over_on\": %.4g, "
                            "\"node_ratio_off_over_on\": %.4g}\n",
                            name, n, on ? "pruned" : "unpruned", on ? "true" : "false",
                            t[on].median_s, t[on].min_s, t[on].repeats, threads, sdf.size(),
                            st[on].node_evaluations, st[on].full_node_evaluations,
                            st[on].interval_evaluations, st[on].corners, st[on].corners_skipped,
                            st[on].blocks, st[on].blocks_skipped, (on ? b : a).triangles.size(),
                            same ? "true" : "false", t[0].median_s / t[1].median_s,
                            double(st[0].node_evaluations) /
                                double(std::max(1L, st[1].node_evaluations)));
            std::fflush(stdout);
            std::fprintf(
                stderr, "%-8s %-5d %7d %10.4f %10.4f %8.2f %12ld %12ld %8.2f %8.1f%% %6s\n", name,
                n, threads, t[0].median_s, t[1].median_s, t[0].median_s / t[1].median_s,
                st[0].node_evaluations, st[1].node_evaluations,
                double(st[0].node_evaluations) / double(std::max(1L, st[1].node_evaluations)),
                100.0 * double(st[1].corners_skipped) / double(st[1].corners),
                same ? "same" : "DIFF");
        }
    }
    std::fprintf(
        stderr,
        "(Lab 05's box around each scene; on nodes: instructions run at the corners evaluated, "
        "not counting the interval passes; mesh: the two grids' meshes compared bit for bit)\n");
}

}  // namespace

static int run(int argc, char** argv) {
    std::string data = std::getenv("PEERS_DATA") ? std::getenv("PEERS_DATA") : "";
    std::string results =
        std::getenv("PEERS_OUT") ? std::string(std::getenv("PEERS_OUT")) + "/results.jsonl" : "";
    std::string sizes = "64,128,256", tasks = "mc3d,sample_scene";
    if (const char* q = std::getenv("QUICK"); q && std::string(q) == "1")
        sizes = "64,128";  // run_all.sh QUICK=1 writes these
    for (int i = 1; i + 1 < argc; i += 2) {
        std::string a = argv[i];
        if (a == "--data") data = argv[i + 1];
        else if (a == "--sizes") sizes = argv[i + 1];
        else if (a == "--results") results = argv[i + 1];
        else if (a == "--tasks") tasks = argv[i + 1];
        else return std::cerr << "lab05_bench: unknown option " << a << "\n", 2;
    }
    const bool mc3d = tasks.find("mc3d") != std::string::npos;
    std::vector<int> size_list;
    {
        std::stringstream ss(sizes);
        for (std::string tok; std::getline(ss, tok, ',');)
            size_list.push_back(std::atoi(tok.c_str()));
    }
    if (mc3d && data.empty())
        return std::cerr << "lab05_bench: no data folder: set PEERS_DATA or pass --data DIR\n", 2;
    auto peers = peer_times(results);
    const auto balls = peers_balls3d();
    const int cores = kit::default_threads();
    if (mc3d)
        std::fprintf(stderr, "%-6s %-8s %10s %10s %9s %9s %9s %8s %6s %10s %10s\n", "size",
                     "threads", "median s", "read s", "x read", "vtkFE3D s", "x FE3D", "tris",
                     "euler", "err_max", "err_cen");
    for (int n : mc3d ? size_list : std::vector<int>{}) {
        const std::string path = data + "/metaballs3d_" + std::to_string(n) + ".f32";
        Grid3 g = read_grid3(path);
        // Reading the file against one pass over its values in memory (read_pass.hpp).
        const Timing read =
            read_against_pass("size " + std::to_string(n) + ": read_grid3", g.values,
                              [&](std::vector<float>& v) { v = read_grid3(path).values; })
                .read;
        // The floor of the mc3d columns: the file's bytes into memory once (what any tool must
        // at least do).
        std::vector<char> bytes;
        Timing raw = time_runs(
            [&] {
                std::ifstream in(path, std::ios::binary | std::ios::ate);
                bytes.resize(size_t(in.tellg()));
                in.seekg(0);
                in.read(bytes.data(), std::streamsize(bytes.size()));
            },
            3, 5, 1.0);
        McSettings s;
        s.iso = 1.0f, s.outside = Outside::below;  // index coordinates, as the peers' tools get
        for (int threads : {0, 1}) {
            s.threads = threads;
            Mesh m;
            McStats st;
            Timing t = time_runs([&] { m = marching_cubes(g, s, &st); }, 3, 25, 1.0);
            MeshCheck c = check_mesh(m);
            const double h = 1.0 / (n - 1);
            MeshError e = mesh_error(m, [&](dvec3 p) { return metaball_distance(balls, p * h); });
            double rms = 0;
            for (vec3 p : m.positions) rms += std::pow(metaball_distance(balls, dvec3(p) * h), 2);
            rms = std::sqrt(rms / std::max<size_t>(1, m.positions.size()));
            const int used = threads != 0              ? threads
                             : double(n) * n * n < 5e5 ? 1
                                                       : cores;  // as marching_cubes picks
            auto it = peers.find({"vtk.vtkFlyingEdges3D", n});
            const double fe = it == peers.end() ? NAN : it->second;
            // JSON has no NaN: without FE3D's time in this run, the ratio is null.
            char fe_ratio[32] = "null";
            if (std::isfinite(fe))
                std::snprintf(fe_ratio, sizeof fe_ratio, "%.4g", t.median_s / fe);
            std::printf("{\"tool\": \"implicit-lab.kit::marching_cubes\", \"task\": \"mc3d\", "
                        "\"size\": %d, \"seconds_median\": %.9g, "
                        "\"seconds_min\": %.9g, \"repeats\": %d, \"dtype\": \"float32\", "
                        "\"threads\": %d, \"vertices\": %zu, "
                        "\"triangles\": %zu, \"point_dtype\": \"float32\", \"err_max\": %.9g, "
                        "\"err_max_over_h\": %.9g, \"err_rms\": %.9g, "
                        "\"err_centroid_max\": %.9g, \"area\": %.9g, \"degenerate_triangles\": "
                        "%ld, \"unreferenced_vertices\": %ld, "
                        "\"euler\": %ld, \"boundary_or_nonmanifold_edges\": %ld, "
                        "\"corner_vertices_welded\": %ld, "
                        "\"read_seconds_median\": %.9g, \"read_grid3_seconds_median\": %.9g, "
                        "\"ratio_to_read\": %.4g, \"ratio_to_vtkFlyingEdges3D\": %s}\n",
                        n, t.median_s, t.min_s, t.repeats, used, m.positions.size(),
                        m.triangles.size(), e.vertex_max, e.vertex_max / h, rms, e.centroid_max,
                        c.area * h * h, c.degenerate_triangles, c.unreferenced_vertices, c.euler,
                        c.boundary_edges + c.nonmanifold_edges, st.corner_vertices, raw.median_s,
                        read.median_s, t.median_s / raw.median_s, fe_ratio);
            std::fflush(stdout);
            std::fprintf(
                stderr, "%-6d %-8d %10.5f %10.5f %9.3f %9.5f %9.3f %8zu %6ld %10.3g %10.3g\n", n,
                used, t.median_s, raw.median_s, t.median_s / raw.median_s, fe, t.median_s / fe,
                m.triangles.size(), c.euler, e.vertex_max, e.centroid_max);
        }
    }
    if (mc3d) std::fprintf(stderr, "%s", read_pass_note());
    if (mc3d)
        std::fprintf(stderr,
                     "(read s: the file's bytes into memory once; x read: meshing time over that; "
                     "x FE3D: over "
                     "vtkFlyingEdges3D without normals in the same run; errors in domain units)\n");
    if (tasks.find("sample_scene") != std::string::npos) bench_sample_scene(size_list);
    return 0;
}

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {  // a missing data file, say: a message, not an abort
        std::cerr << "lab05_bench: error: " << e.what() << "\n";
        return 1;
    }
}
