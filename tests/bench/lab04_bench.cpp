// Lab 04 benchmark: the engine's marching squares (kit/contour.hpp) on the peers' 2D metaball
// grids, with scikit-image, contourpy and VTK (shared/peers/contour2d.py) run on the same bytes
// from here, in the same invocation.
//
//   lab04_bench [--sizes 4096,8192] [--data DIR] [--threads 2] [--peers DIR] [--no-peer]
//
// stdout: one JSON line per measurement (the peers' fields: tool, task, size, seconds_median,
// seconds_min, repeats, segments, points, polylines, err_max, err_mid_max, length, ...);
// stderr: a table with the ratios to vtkFlyingEdges2D and to reading the grid once, and the
// read's time over one pass in memory (read_pass.hpp says what that pass is).
#include "kit/contour.hpp"
#include "kit/grid.hpp"
#include "kit/measure.hpp"
#include "kit/metaballs.hpp"

#include "read_pass.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

using namespace kit;

static int run(int argc, char** argv) {
    std::vector<int> sizes{4096, 8192};
    if (const char* q = std::getenv("QUICK"); q && std::string(q) == "1")
        sizes = {256, 1024};  // run_all.sh QUICK=1 writes these
    const char* env = std::getenv("PEERS_DATA");
    std::string data = env ? env : "/tmp/peers-out/data", peers = "/work/shared/peers";
    int threads = 2;
    bool peer = true;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&] {
            if (i + 1 >= argc)
                std::cerr << "lab04_bench: " << a << " expects a value\n", std::exit(2);
            return std::string(argv[++i]);
        };
        if (a == "--sizes") {
            sizes.clear();
            std::stringstream in(value());
            for (std::string t; std::getline(in, t, ',');) sizes.push_back(std::stoi(t));
        } else if (a == "--data") data = value();
        else if (a == "--threads") threads = std::stoi(value());
        else if (a == "--peers") peers = value();
        else if (a == "--no-peer") peer = false;
        else
            std::cerr << "lab04_bench: unknown option '" << a
                      << "' (see the header of tests/bench/lab04_bench.cpp)\n",
                std::exit(2);
    }
    std::map<int, double> vtk, read_s, engine_s, pass_s;
    std::map<int, std::string> rows;
    for (int n : sizes) {
        std::string path = data + "/metaballs2d_" + std::to_string(n) + ".f64";
        std::cerr << "== engine on " << path << "\n";
        Grid2 g = read_grid2(path);
        // Reading the file against one pass over its values in memory (read_pass.hpp).
        const ReadAgainstPass rp = read_against_pass(
            "read_grid2", g.values, [&](std::vector<double>& v) { v = read_grid2(path).values; });
        const Timing &read = rp.read, &pass = rp.pass;
        read_s[n] = read.median_s;
        pass_s[n] = pass.median_s;
        double h = 1.0 / (n - 1);
        ContourOptions o{1.0, dvec2(0.0), dvec2(h), ContourMethod::interpolated, threads};
        Contour c;
        Timing t = time_runs([&] { c = contour_grid(g, o); }, 3, 25, 0.8);
        std::vector<Polyline> lines = join_segments(c);
        int closed = 0;
        for (auto& l : lines) closed += l.closed;
        IsoError e = iso_distance(peers_balls(), c.points, 1.0, h);
        IsoError em = iso_distance(peers_balls(), segment_midpoints(c), 1.0, h);
        char buf[1024];
        std::snprintf(
            buf, sizeof buf,
            "{\"tool\": \"labkit.contour_grid\", \"task\": \"contour2d\", \"size\": %d, "
            "\"seconds_median\": %.6g, \"seconds_min\": %.6g, \"repeats\": %d, \"threads\": %d, "
            "\"segments\": %zu, \"points\": %zu, \"polylines\": %zu, \"closed_polylines\": %d, "
            "\"err_max\": %.6g, \"err_mid_max\": %.6g, \"err_max_over_h\": %.6g, \"length\": %.8g, "
            "\"crossed_cells\": %ld, \"read_seconds_median\": %.6g, \"read_seconds_min\": %.6g, "
            "\"pass_seconds_median\": %.6g, \"pass_seconds_min\": %.6g, "
            "\"pass_written_buffer_seconds_median\": %.6g}",
            n, t.median_s, t.min_s, t.repeats, threads, c.segments.size(), c.points.size(),
            lines.size(), closed, e.max, em.max, e.max / h, contour_length(c), c.crossed_cells,
            read.median_s, read.min_s, pass.median_s, pass.min_s, rp.warm.median_s);
        std::cout << buf << std::endl;
        std::snprintf(buf, sizeof buf, "%-28s %6d %10.4f %9zu %11.3g %11.3g %10.6f",
                      "labkit.contour_grid", n, t.median_s, c.segments.size(), e.max, em.max,
                      contour_length(c));
        rows[n] = buf;
        engine_s[n] = t.median_s;
        std::fprintf(stderr, "   contour %.4f s\n", t.median_s);
    }
    std::vector<std::string> peer_rows;
    if (peer) {
        std::string list;
        for (int n : sizes) list += (list.empty() ? "" : ",") + std::to_string(n);
        std::string cmd =
            "/usr/bin/python3 " + peers + "/contour2d.py --sizes " + list + " --data " + data;
        std::cerr << "== peers: " << cmd << "\n";
        std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
        char line[1 << 14];
        std::regex tool("\"tool\": \"([^\"]+)\""), size("\"size\": (\\d+)"),
            sec("\"seconds_median\": ([0-9.eE+-]+)"), seg("\"segments\": (\\d+)"),
            err("\"err_max\": ([0-9.eE+-]+)"), mid("\"err_mid_max\": ([0-9.eE+-]+)"),
            len("\"length\": ([0-9.eE+-]+)");
        while (p && std::fgets(line, sizeof line, p.get())) {
            std::string s = line;
            std::cout << s << std::flush;  // the peers' lines go into the same results
            std::smatch m1, m2, m3, m4, m5, m6, m7;
            if (!std::regex_search(s, m1, tool) || !std::regex_search(s, m2, size) ||
                !std::regex_search(s, m3, sec))
                continue;
            int n = std::stoi(m2[1]);
            double secs = std::stod(m3[1]);
            if (m1[1].str().find("vtkFlyingEdges2D") != std::string::npos) vtk[n] = secs;
            char buf[512];
            std::snprintf(buf, sizeof buf, "%-28s %6d %10.4f %9s %11s %11s %10s",
                          m1[1].str().c_str(), n, secs,
                          std::regex_search(s, m4, seg) ? m4[1].str().c_str() : "-",
                          std::regex_search(s, m5, err) ? m5[1].str().c_str() : "-",
                          std::regex_search(s, m6, mid) ? m6[1].str().c_str() : "-",
                          std::regex_search(s, m7, len) ? m7[1].str().substr(0, 10).c_str() : "-");
            peer_rows.push_back(buf);
        }
    }
    std::fprintf(stderr, "\n%-28s %6s %10s %9s %11s %11s %10s\n", "tool", "size", "median s",
                 "segments", "err_max", "err_mid_max", "length");
    for (auto& [n, r] : rows) std::fprintf(stderr, "%s\n", r.c_str());
    for (auto& r : peer_rows) std::fprintf(stderr, "%s\n", r.c_str());
    for (auto& [n, r] : rows) {
        double t = engine_s[n];
        (void)r;
        std::fprintf(stderr,
                     "size %d: engine %.4f s; vtkFlyingEdges2D / engine = %s; engine / read_grid2 "
                     "= %.3f; engine / one pass in memory = %.2f\n",
                     n, t, vtk.count(n) ? std::to_string(vtk[n] / t).substr(0, 5).c_str() : "-",
                     t / read_s[n], t / pass_s[n]);
    }
    std::fprintf(stderr, "%s", read_pass_note());
    return 0;
}

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {  // a missing data file, say: a message, not an abort
        std::cerr << "lab04_bench: error: " << e.what() << "\n";
        return 1;
    }
}
