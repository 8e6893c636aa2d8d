// Lab 03 benchmark: the engine's normals on the hits of the classic scene (640x360, the frame the
// peers' GLSL tracer shades): central, forward and tetrahedron differences and the exact normal
// by dual numbers; time per frame of normals, SDF evaluations per second, median angular error.
//
//   lab03_bench [--size WxH] [--threads N]
//
// stdout: one JSON line per measurement in the peers' format (tool, task, size, seconds_median,
// seconds_min, repeats, normals, sdf_evals_per_s, err_median_deg); stderr: a readable table.
// Compare sdf_evals_per_s with glsl_trace's (llvmpipe), which also shades with central
// differences: run both in one go with shared/peers/run_all.sh and PEERS_EXTRA.
#include "kit/gradient.hpp"
#include "kit/measure.hpp"
#include "kit/scenes.hpp"
#include "kit/trace.hpp"
#include "kit/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

using namespace kit;

int main(int argc, char** argv) {
    int w = 640, h = 360, threads = 2;  // llvmpipe runs with LP_NUM_THREADS=2
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--size") && i + 1 < argc) {
            if (std::sscanf(argv[++i], "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0) {
                std::cerr << "lab03_bench: --size expects WxH, e.g. 640x360\n";
                return 2;
            }
        } else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
            threads = std::max(1, std::atoi(argv[++i]));
        } else {
            std::cerr << "usage: lab03_bench [--size WxH] [--threads N]\n";
            return 2;
        }
    }
    Scene scene = builtin_scene("classic");
    Program prog(scene.root);
    Camera cam = scene.camera;
    cam.width = w, cam.height = h;
    TraceSettings ts;
    ts.shade = false, ts.threads = threads;
    TraceImages t = render(prog, cam, ts);
    std::vector<vec3> hits;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (t.reason.at(x, y) == float(int(StopReason::hit)))
                hits.push_back(cam.ray(float(x) + 0.5f, float(y) + 0.5f).at(t.depth.at(x, y)));
    std::vector<dvec3> exact(hits.size());
    for (size_t i = 0; i < hits.size(); ++i)
        exact[i] = unit_or_none(gradient(prog, dvec3(hits[i])).d).value_or(dvec3(0));

    struct Method {
        std::string name;
        int evals;   // plain SDF evaluations per normal (a dual evaluation counts as 1)
        float step;  // the best float h of lab03's report
        std::function<std::optional<vec3>(vec3)> normal;
    };
    std::vector<Method> methods = {
        {"central", 6, 3.16e-3f,
         [&](vec3 p) { return fd_normal(FdMethod::central, prog, p, 3.16e-3f); }},
        {"forward", 4, 3.16e-4f,
         [&](vec3 p) { return fd_normal(FdMethod::forward, prog, p, 3.16e-4f); }},
        {"tetrahedron", 4, 3.16e-4f,
         [&](vec3 p) { return fd_normal(FdMethod::tetrahedron, prog, p, 3.16e-4f); }},
        {"dual numbers (exact)", 1, 0.0f, [&](vec3 p) { return exact_normal(prog, p); }},
    };
    char size[32];
    std::snprintf(size, sizeof size, "%dx%d", w, h);
    std::fprintf(stderr, "lab03_bench: %zu hit pixels of the classic scene at %s, %d threads\n",
                 hits.size(), size, threads);
    std::fprintf(stderr, "%-22s %12s %14s %16s %14s\n", "method", "ms / frame", "ns / normal",
                 "SDF evals / s", "median err deg");
    for (const Method& m : methods) {
        std::vector<float> err(hits.size());
        auto frame = [&] {
            parallel_tiles(int(hits.size()), 1, 4096, threads, [&](int x0, int, int x1, int) {
                for (int i = x0; i < x1; ++i) {
                    std::optional<vec3> n = m.normal(hits[size_t(i)]);
                    err[size_t(i)] = n ? float(angle_deg(dvec3(*n), exact[size_t(i)])) : 90.0f;
                }
            });
        };
        Timing tm = time_runs(frame, 5, 30, 1.0);
        std::vector<float> sorted = err;
        std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
        double med = sorted.empty() ? 0 : sorted[sorted.size() / 2];
        double evals_per_s = double(hits.size()) * m.evals / tm.median_s;
        std::printf(
            "{\"tool\": \"implicit-lab kit::%s\", \"task\": \"normals\", \"size\": \"%s\", "
            "\"seconds_median\": %.6g, \"seconds_min\": %.6g, \"repeats\": %d, \"normals\": %zu, "
            "\"evals_per_normal\": %d, \"h\": %.3g, \"sdf_evals_per_s\": %.6g, \"err_median_deg\": "
            "%.3g}\n",
            m.name.c_str(), size, tm.median_s, tm.min_s, tm.repeats, hits.size(), m.evals,
            double(m.step), evals_per_s, med);
        std::fprintf(stderr, "%-22s %12.3f %14.1f %16.3g %14.3g\n", m.name.c_str(),
                     tm.median_s * 1e3, tm.median_s * 1e9 / double(hits.size()), evals_per_s, med);
    }
    std::fflush(stdout);
    return 0;
}
