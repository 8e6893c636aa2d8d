// Lab 06 benchmark: the packet tracer with per-tile pruning off and on, on the classic scene and
// the many-primitive scene ("field"): frame time, SDF node evaluations per pixel, their ratios,
// and how the images differ (pixels whose stop reason differs, the largest depth difference of the
// hits, the largest shaded difference): pruning keeps the hits, and their depths to about epsilon.
//
//   lab06_bench [--scenes classic,field,FILE] [--threads 2] [--size 640x360]
//
// stdout: one JSON line per scene and mode (the peers' fields: tool, task, size, seconds_median,
// seconds_min, repeats, ...); stderr: a table with the ratios. QUICK=1: 320x180.
#include "kit/measure.hpp"
#include "kit/scenes.hpp"
#include "kit/trace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace kit;

namespace {

/// The largest absolute difference of two images of the same size (0 when both are empty).
double max_difference(const Image& a, const Image& b) {
    if (a.pixels.size() != b.pixels.size()) return INFINITY;
    double d = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        d = std::max(d, double(std::abs(a.pixels[i] - b.pixels[i])));
    return d;
}

/// How two renders of one scene differ: pixels whose stop reason differs, the largest depth
/// difference where both hit, and the largest shaded difference (0..1).
struct Difference {
    long reasons = 0;
    double depth = 0, shaded = 0;
};
Difference compare(const TraceImages& a, const TraceImages& b) {
    Difference d;
    for (size_t i = 0; i < a.reason.pixels.size(); ++i) {
        if (a.reason.pixels[i] != b.reason.pixels[i]) ++d.reasons;
        else if (a.reason.pixels[i] == float(int(StopReason::hit)))
            d.depth = std::max(d.depth, double(std::abs(a.depth.pixels[i] - b.depth.pixels[i])));
    }
    d.shaded = max_difference(a.shaded, b.shaded);
    return d;
}

}  // namespace

int main(int argc, char** argv) try {
    // A scene name or file: the classic scene, and the many-primitive scenes (built in and a file).
    std::vector<std::string> scenes{
        "classic", "field", std::string(LABKIT_SOURCE_DIR) + "/labs/06-pruning/forest.scene"};
    int threads = 2, W = 640, H = 360;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
            return argv[++i];
        };
        if (a == "--scenes") {
            scenes.clear();
            std::stringstream in(value());
            for (std::string tok; std::getline(in, tok, ',');) scenes.push_back(tok);
        } else if (a == "--threads") threads = std::stoi(value());
        else if (a == "--size") {
            if (std::sscanf(value().c_str(), "%dx%d", &W, &H) != 2 || W <= 0 || H <= 0)
                throw std::invalid_argument("--size: expected WxH, e.g. 640x360");
        } else if (a == "--help" || a == "-h") {
            std::cerr
                << "usage: lab06_bench [--scenes classic,field] [--threads 2] [--size 640x360]\n";
            return 0;
        } else throw std::invalid_argument("unknown argument '" + a + "' (see --help)");
    }
    if (std::getenv("QUICK") && std::string(std::getenv("QUICK")) == "1") W = 320, H = 180;
    const std::string size = std::to_string(W) + "x" + std::to_string(H);
    std::vector<std::string> table;
    for (const std::string& name : scenes) {
        const Scene scene = resolve_scene(name);
        const Program program(scene.root);
        Camera cam = scene.camera;
        cam.width = W, cam.height = H;
        TraceSettings ts;
        ts.light = scene.light;
        ts.threads = threads;
        TraceImages img[2];
        Timing t[2];
        for (int prune = 0; prune < 2; ++prune) {
            ts.prune = prune == 1;
            TraceImages& out = img[prune];
            t[prune] = time_runs([&] { render_packets_into(program, cam, ts, out); }, 3, 15, 3.0);
            const double nodes_px = double(out.node_evaluations) / (double(W) * H);
            std::printf(
                "{\"tool\": \"implicit-lab.kit.render_packets%s\", \"task\": \"trace_sphere_%s\", "
                "\"size\": \"%s\", \"seconds_median\": %.6g, \"seconds_min\": %.6g, \"repeats\": "
                "%d, "
                "\"threads\": %d, \"program_length\": %d, \"sdf_evaluations\": %ld, "
                "\"node_evaluations_per_pixel\": %.6g}\n",
                prune ? "+prune" : "", scene.name.c_str(), size.c_str(), t[prune].median_s,
                t[prune].min_s, t[prune].repeats, threads, program.size(), out.evaluations,
                nodes_px);
            std::fflush(stdout);
        }
        const Difference diff = compare(img[0], img[1]);
        const double n0 = double(img[0].node_evaluations) / (double(W) * H);
        const double n1 = double(img[1].node_evaluations) / (double(W) * H);
        char row[512];
        std::snprintf(
            row, sizeof row,
            "%-13s %4d instr  off %8.2f ms %8.1f nodes/px  on %8.2f ms %7.1f nodes/px  "
            "nodes x%.1f fewer, time x%.2f  | reasons differ %ld px, depth %.2g, shaded %.2g",
            scene.name.c_str(), program.size(), t[0].median_s * 1e3, n0, t[1].median_s * 1e3, n1,
            n0 / n1, t[0].median_s / t[1].median_s, diff.reasons, diff.depth, diff.shaded);
        table.push_back(row);
    }
    std::cerr << "\nlab06_bench: render_packets at " << size << ", " << threads
              << " threads, pruning off and on (medians; time x: how many times faster with it)\n";
    for (const std::string& r : table) std::cerr << r << "\n";
    return 0;
} catch (const std::exception& e) {
    std::cerr << "lab06_bench: error: " << e.what() << "\n";
    return 1;
}
