// Lab 05 benchmark: the engine's marching cubes on the peers' metaballs3d_N.f32 grids (the same
// bytes mc3d.py meshes), one JSON line per measurement in the peers' format, a table on stderr.
//
//   PEERS_OUT=/tmp/peers-out PEERS_EXTRA="build/bin/lab05_bench" bash ../shared/peers/run_all.sh
//   lab05_bench [--data DIR] [--sizes 64,128,256] [--results FILE]
// DIR defaults to $PEERS_DATA; FILE (the peers' results.jsonl, default $PEERS_OUT/results.jsonl)
// gives the ratios to vtkFlyingEdges3D measured in the same run.
#include "kit/marching_cubes.hpp"
#include "kit/measure.hpp"

#include <chrono>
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
        out[{tool, std::atoi(field(line, "size").c_str())}] = std::atof(field(line, "seconds_median").c_str());
    }
    return out;
}

}  // namespace

static int run(int argc, char** argv) {
    std::string data = std::getenv("PEERS_DATA") ? std::getenv("PEERS_DATA") : "";
    std::string results = std::getenv("PEERS_OUT") ? std::string(std::getenv("PEERS_OUT")) + "/results.jsonl" : "";
    std::string sizes = "64,128,256";
    if (const char* q = std::getenv("QUICK"); q && std::string(q) == "1") sizes = "64,128";  // run_all.sh QUICK=1 writes these
    for (int i = 1; i + 1 < argc; i += 2) {
        std::string a = argv[i];
        if (a == "--data") data = argv[i + 1];
        else if (a == "--sizes") sizes = argv[i + 1];
        else if (a == "--results") results = argv[i + 1];
        else return std::cerr << "lab05_bench: unknown option " << a << "\n", 2;
    }
    if (data.empty()) return std::cerr << "lab05_bench: no data folder: set PEERS_DATA or pass --data DIR\n", 2;
    auto peers = peer_times(results);
    const auto balls = peers_balls3d();
    const int cores = int(std::thread::hardware_concurrency());
    std::fprintf(stderr, "%-6s %-8s %10s %10s %9s %9s %9s %8s %6s %10s %10s\n", "size", "threads", "median s", "read s",
                 "x read", "vtkFE3D s", "x FE3D", "tris", "euler", "err_max", "err_cen");
    std::stringstream ss(sizes);
    for (std::string tok; std::getline(ss, tok, ',');) {
        const int n = std::atoi(tok.c_str());
        const std::string path = data + "/metaballs3d_" + std::to_string(n) + ".f32";
        Grid3 g;
        Timing read = time_runs([&] { g = read_grid3(path); }, 3, 5, 1.0);
        // The floor: the file's bytes into memory once (what any tool must at least do).
        std::vector<char> bytes;
        Timing raw = time_runs([&] {
            std::ifstream in(path, std::ios::binary | std::ios::ate);
            bytes.resize(size_t(in.tellg()));
            in.seekg(0);
            in.read(bytes.data(), std::streamsize(bytes.size()));
        }, 3, 5, 1.0);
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
            const int used = threads != 0 ? threads : double(n) * n * n < 5e5 ? 1 : cores;  // as marching_cubes picks
            auto it = peers.find({"vtk.vtkFlyingEdges3D", n});
            const double fe = it == peers.end() ? NAN : it->second;
            std::printf("{\"tool\": \"implicit-lab.kit::marching_cubes\", \"task\": \"mc3d\", \"size\": %d, \"seconds_median\": %.9g, "
                        "\"seconds_min\": %.9g, \"repeats\": %d, \"dtype\": \"float32\", \"threads\": %d, \"vertices\": %zu, "
                        "\"triangles\": %zu, \"point_dtype\": \"float32\", \"err_max\": %.9g, \"err_max_over_h\": %.9g, \"err_rms\": %.9g, "
                        "\"err_centroid_max\": %.9g, \"area\": %.9g, \"degenerate_triangles\": %ld, \"unreferenced_vertices\": %ld, "
                        "\"euler\": %ld, \"boundary_or_nonmanifold_edges\": %ld, \"corner_vertices_welded\": %ld, "
                        "\"read_seconds_median\": %.9g, \"read_grid3_seconds_median\": %.9g, \"ratio_to_read\": %.4g, \"ratio_to_vtkFlyingEdges3D\": %.4g}\n",
                        n, t.median_s, t.min_s, t.repeats, used, m.positions.size(), m.triangles.size(), e.vertex_max, e.vertex_max / h,
                        rms, e.centroid_max, c.area * h * h, c.degenerate_triangles, c.unreferenced_vertices, c.euler,
                        c.boundary_edges + c.nonmanifold_edges, st.corner_vertices, raw.median_s, read.median_s, t.median_s / raw.median_s,
                        t.median_s / fe);
            std::fflush(stdout);
            std::fprintf(stderr, "%-6d %-8d %10.5f %10.5f %9.3f %9.5f %9.3f %8zu %6ld %10.3g %10.3g\n", n, used, t.median_s,
                         raw.median_s, t.median_s / raw.median_s, fe, t.median_s / fe, m.triangles.size(), c.euler,
                         e.vertex_max, e.centroid_max);
        }
    }
    std::fprintf(stderr, "(read s: the file's bytes into memory once; x read: meshing time over that; x FE3D: over "
                         "vtkFlyingEdges3D without normals in the same run; errors in domain units)\n");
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
