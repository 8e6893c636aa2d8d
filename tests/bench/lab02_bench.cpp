// Lab 02 benchmark: the engine's packet sphere tracer on the classic scene against the same GLSL
// tracer on Mesa's llvmpipe (shared/peers/glsl_trace.py, run from here in the same invocation).
//
//   lab02_bench [--sizes 640x360,1280x720] [--threads 2] [--peers DIR] [--no-peer] [--out DIR]
//
// stdout: one JSON line per measurement (the peers' fields: tool, task, size, seconds_median,
// seconds_min, repeats, sdf_evals_per_s, ...); stderr: a table with the ratios. Also checks the
// image: the largest depth difference to the scalar tracer and to the exact intersections, and
// pixels whose step count differs from llvmpipe's (its steps_exact_sphere_WxH.png).
#include "kit/image.hpp"
#include "kit/intersect.hpp"
#include "kit/measure.hpp"
#include "kit/scenes.hpp"
#include "kit/trace.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace kit;

namespace {

struct Options {
    std::vector<ivec2> sizes{{640, 360}, {1280, 720}};
    int threads = 2;  // llvmpipe runs with LP_NUM_THREADS=2
    std::string peers = "/work/shared/peers", out = "/tmp/lab02-bench";
    bool peer = true;
};

std::vector<ivec2> parse_sizes(const std::string& s) {
    std::vector<ivec2> out;
    std::stringstream in(s);
    for (std::string tok; std::getline(in, tok, ',');) {
        int w = 0, h = 0;
        if (std::sscanf(tok.c_str(), "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0)
            throw std::invalid_argument("--sizes: expected WxH[,WxH...], got '" + tok + "'");
        out.push_back({w, h});
    }
    return out;
}

/// A number field of one JSON line (the peers write flat objects), NaN when absent.
double json_number(const std::string& line, const std::string& key) {
    size_t at = line.find("\"" + key + "\":");
    if (at == std::string::npos) return NAN;
    return std::strtod(line.c_str() + at + key.size() + 3, nullptr);
}
std::string json_string(const std::string& line, const std::string& key) {
    size_t at = line.find("\"" + key + "\": \"");
    if (at == std::string::npos) return {};
    at += key.size() + 5;
    return line.substr(at, line.find('"', at) - at);
}

std::string size_name(ivec2 s) { return std::to_string(s.x) + "x" + std::to_string(s.y); }

struct Peer {
    double median = NAN, min = NAN, evals_per_s = NAN;
};

/// Runs glsl_trace.py (sphere tracing only) and returns its measurements by size.
std::map<std::string, Peer> run_peer(const Options& o) {
    std::string sizes;
    for (ivec2 s : o.sizes) sizes += (sizes.empty() ? "" : ",") + size_name(s);
    std::string cmd = "/usr/bin/python3 " + o.peers + "/glsl_trace.py --fixed '' --sizes " + sizes +
                      " --out " + o.out;
    std::cerr << "lab02_bench: running " << cmd << "\n";
    std::map<std::string, Peer> peers;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return peers;
    char buf[8192];
    while (std::fgets(buf, sizeof buf, pipe)) {
        std::string line(buf);
        if (json_string(line, "task") != "trace_sphere") continue;
        std::cout << line << std::flush;  // the peer's own line, into the same results
        peers[json_string(line, "size")] = {json_number(line, "seconds_median"),
                                            json_number(line, "seconds_min"),
                                            json_number(line, "sdf_evals_per_s")};
    }
    if (pclose(pipe) != 0) std::cerr << "lab02_bench: glsl_trace.py failed (see above)\n";
    return peers;
}

double fmt_or_nan(double v) { return std::isfinite(v) ? v : -1; }

}  // namespace

int main(int argc, char** argv) try {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
            return argv[++i];
        };
        if (a == "--sizes") o.sizes = parse_sizes(value());
        else if (a == "--threads") o.threads = std::stoi(value());
        else if (a == "--peers") o.peers = value();
        else if (a == "--out") o.out = value();
        else if (a == "--no-peer") o.peer = false;
        else if (a == "--help" || a == "-h") {
            std::cerr
                << "usage: lab02_bench [--sizes 640x360,1280x720] [--threads 2] [--peers DIR] "
                   "[--no-peer] [--out DIR]\n";
            return 0;
        } else throw std::invalid_argument("unknown argument '" + a + "' (see --help)");
    }
    if (std::getenv("QUICK") && std::string(std::getenv("QUICK")) == "1") o.sizes = {{640, 360}};
    std::filesystem::create_directories(o.out);
    std::map<std::string, Peer> peers;
    if (o.peer) peers = run_peer(o);

    Scene scene = builtin_scene("classic");
    Program program(scene.root);
    std::vector<std::string> table;
    for (ivec2 size : o.sizes) {
        Camera cam =
            camera_classic_convention({8, 5, 7}, {0, 0, 0}, {0, 1, 0}, 45.0f, size.x, size.y);
        TraceSettings ts;  // the shader's: epsilon 1e-4, t_max 100, 255 steps, shaded
        ts.light = scene.light;
        ts.threads = o.threads;
        const std::string name = size_name(size);
        std::cerr << "lab02_bench: " << name << ": scalar reference\n";
        TraceImages scalar = render(program, cam, ts);
        // Frames render into images allocated once, as llvmpipe renders into one framebuffer: on
        // this VM fresh pages cost more than the frame itself (23 ms against 9 ms at 640x360).
        TraceImages fast, depth_frame;
        Timing t_fast = time_runs([&] { render_packets_into(program, cam, ts, fast); }, 5, 40, 2.0);
        Timing t_scalar = time_runs([&] { render(program, cam, ts); }, 3, 10, 2.0);
        TraceSettings depth_only = ts;
        depth_only.shade = false;
        Timing t_depth = time_runs(
            [&] { render_packets_into(program, cam, depth_only, depth_frame); }, 5, 40, 2.0);
        // Leaving out what the image does not need (TraceSettings::prune): per tile only the shapes
        // that can win, and no steps through space a bound proves empty.
        TraceSettings pruned_settings = ts;
        pruned_settings.prune = true;
        TraceImages pruned;
        Timing t_pruned = time_runs(
            [&] { render_packets_into(program, cam, pruned_settings, pruned); }, 5, 40, 2.0);
        // The image alone, as llvmpipe's timed frame writes its colour only: depth and shaded,
        // without the steps, reason and program-length images (TraceSettings::diagnostics).
        TraceSettings image_only = ts, pruned_image_only = pruned_settings;
        image_only.diagnostics = pruned_image_only.diagnostics = false;
        TraceImages fast_image, pruned_image;
        Timing t_image = time_runs(
            [&] { render_packets_into(program, cam, image_only, fast_image); }, 5, 40, 2.0);
        Timing t_pruned_image =
            time_runs([&] { render_packets_into(program, cam, pruned_image_only, pruned_image); },
                      5, 40, 2.0);
        const bool image_only_same = fast_image.depth.pixels == fast.depth.pixels &&
                                     fast_image.shaded.pixels == fast.shaded.pixels &&
                                     pruned_image.depth.pixels == pruned.depth.pixels &&
                                     pruned_image.shaded.pixels == pruned.shaded.pixels;

        // The image: against the scalar tracer, the exact intersections and llvmpipe's steps.
        double depth_vs_scalar = 0, depth_vs_exact = 0, shade_vs_scalar = 0;
        long hits = 0, steps_sum = 0, hit_mismatch_exact = 0, pruned_mismatch_exact = 0;
        double pruned_depth_vs_exact = 0;
        for (int y = 0; y < size.y; ++y)
            for (int x = 0; x < size.x; ++x) {
                depth_vs_scalar = std::max(
                    depth_vs_scalar, double(std::abs(fast.depth.at(x, y) - scalar.depth.at(x, y))));
                shade_vs_scalar = std::max(
                    shade_vs_scalar,
                    double(max_component(abs(fast.shaded.rgb(x, y) - scalar.shaded.rgb(x, y)))));
                steps_sum += long(fast.steps.at(x, y));
                bool hit = fast.reason.at(x, y) == float(int(StopReason::hit));
                hits += hit;
                double t_true = intersect_node(scene.root, to_double(cam.ray(x + 0.5f, y + 0.5f)));
                bool true_hit = t_true < ts.t_max;
                if (hit != true_hit) ++hit_mismatch_exact;
                else if (hit)
                    depth_vs_exact =
                        std::max(depth_vs_exact, std::abs(double(fast.depth.at(x, y)) - t_true));
                bool pruned_hit = pruned.reason.at(x, y) == float(int(StopReason::hit));
                if (pruned_hit != true_hit) ++pruned_mismatch_exact;
                else if (pruned_hit)
                    pruned_depth_vs_exact = std::max(
                        pruned_depth_vs_exact, std::abs(double(pruned.depth.at(x, y)) - t_true));
            }
        long steps_mismatch_glsl = -1, shade_levels_glsl = -1, pruned_levels_glsl = -1;
        long pruned_pixels_off_glsl = -1;  // pixels more than 1 level (of 255) from llvmpipe's
        std::string steps_png = o.out + "/steps_exact_sphere_" + name + ".png";
        std::string shaded_png = o.out + "/trace_sphere_" + name + ".png";
        if (o.peer && std::filesystem::exists(steps_png)) {
            Image glsl_steps = read_image(steps_png), glsl_shaded = read_image(shaded_png);
            steps_mismatch_glsl = 0, shade_levels_glsl = 0, pruned_levels_glsl = 0,
            pruned_pixels_off_glsl = 0;
            auto levels_off = [&](const Image& img, int x,
                                  int y) {  // of 255, as an 8-bit PNG stores it
                vec3 a = glsl_shaded.rgb(x, y), b = img.rgb(x, y);
                return std::lround(255.0 * max_component(abs(a - glm::round(b * 255.0f) / 255.0f)));
            };
            for (int y = 0; y < size.y; ++y)
                for (int x = 0; x < size.x; ++x) {
                    long theirs = std::lround(glsl_steps.at(x, y) * 255.0f);
                    if (theirs != long(fast.steps.at(x, y))) ++steps_mismatch_glsl;
                    shade_levels_glsl = std::max(shade_levels_glsl, levels_off(fast.shaded, x, y));
                    const long p = levels_off(pruned.shaded, x, y);
                    pruned_levels_glsl = std::max(pruned_levels_glsl, p);
                    pruned_pixels_off_glsl += p > 1;
                }
        }
        Peer peer = peers.count(name) ? peers[name] : Peer{};
        double evals_per_s = double(fast.evaluations) / t_fast.median_s;
        double ratio = peer.median / t_fast.median_s, ratio_min = peer.min / t_fast.min_s;
        double ratio_depth = peer.median / t_depth.median_s;
        double ratio_pruned = peer.median / t_pruned.median_s;
        double ratio_image = peer.median / t_image.median_s;
        double ratio_pruned_image = peer.median / t_pruned_image.median_s;
        char line[3072];
        std::snprintf(
            line, sizeof line,
            "{\"tool\": \"implicit-lab.kit.render_packets\", \"task\": \"trace_sphere\", "
            "\"size\": \"%s\", \"seconds_median\": %.6g, \"seconds_min\": %.6g, \"repeats\": %d, "
            "\"threads\": %d, \"sdf_evals_per_s\": %.6g, \"evaluations\": %ld, "
            "\"steps_mean\": %.6g, \"hit_fraction\": %.6g, "
            "\"seconds_median_no_shading\": %.6g, \"seconds_median_scalar_engine\": %.6g, "
            "\"ratio_vs_llvmpipe\": %.4g, \"ratio_vs_llvmpipe_min\": %.4g, "
            "\"ratio_vs_llvmpipe_no_shading\": %.4g, "
            "\"depth_max_diff_vs_scalar\": %.6g, \"shaded_max_diff_vs_scalar\": %.6g, "
            "\"depth_err_max_vs_exact\": %.6g, \"hit_mismatch_vs_exact\": %ld, "
            "\"steps_mismatch_pixels_vs_llvmpipe\": %ld, \"shaded_max_levels_vs_llvmpipe\": %ld, "
            "\"seconds_median_pruned\": %.6g, \"ratio_vs_llvmpipe_pruned\": %.4g, "
            "\"evaluations_pruned\": %ld, \"depth_err_max_vs_exact_pruned\": %.6g, "
            "\"hit_mismatch_vs_exact_pruned\": %ld, "
            "\"seconds_median_image_only\": %.6g, \"ratio_vs_llvmpipe_image_only\": %.4g, "
            "\"seconds_median_pruned_image_only\": %.6g, "
            "\"ratio_vs_llvmpipe_pruned_image_only\": %.4g, \"image_only_same_floats\": %s, "
            "\"shaded_max_levels_vs_llvmpipe_pruned\": %ld, "
            "\"shaded_pixels_over_1_level_vs_llvmpipe_pruned\": %ld}\n",
            name.c_str(), t_fast.median_s, t_fast.min_s, t_fast.repeats, o.threads, evals_per_s,
            fast.evaluations, double(steps_sum) / (size.x * size.y),
            double(hits) / (size.x * size.y), t_depth.median_s, t_scalar.median_s,
            fmt_or_nan(ratio), fmt_or_nan(ratio_min), fmt_or_nan(ratio_depth), depth_vs_scalar,
            shade_vs_scalar, depth_vs_exact, hit_mismatch_exact, steps_mismatch_glsl,
            shade_levels_glsl, t_pruned.median_s, fmt_or_nan(ratio_pruned), pruned.evaluations,
            pruned_depth_vs_exact, pruned_mismatch_exact, t_image.median_s, fmt_or_nan(ratio_image),
            t_pruned_image.median_s, fmt_or_nan(ratio_pruned_image),
            image_only_same ? "true" : "false", pruned_levels_glsl, pruned_pixels_off_glsl);
        std::cout << line << std::flush;
        // The table: each time with its ratio to llvmpipe's, when llvmpipe ran.
        const bool have_peer = std::isfinite(peer.median);
        auto timed = [&](double seconds) {
            char t[64];
            if (have_peer)
                std::snprintf(t, sizeof t, "%7.2f ms (x%.2f)", seconds * 1e3,
                              peer.median / seconds);
            else std::snprintf(t, sizeof t, "%7.2f ms", seconds * 1e3);
            return std::string(t);
        };
        char head[128], packets[512], pruned_row[512];
        if (have_peer)
            std::snprintf(head, sizeof head,
                          "%-9s  llvmpipe %7.2f ms  (its timed frame writes the colour image only)",
                          name.c_str(), peer.median * 1e3);
        else std::snprintf(head, sizeof head, "%-9s  llvmpipe not run", name.c_str());
        std::snprintf(
            packets, sizeof packets,
            "           packets: no shading %s, scalar %.2f ms, %.0f M evals/s, depth diff vs "
            "scalar %g, vs exact %.3g",
            timed(t_depth.median_s).c_str(), t_scalar.median_s * 1e3, evals_per_s / 1e6,
            depth_vs_scalar, depth_vs_exact);
        std::snprintf(
            pruned_row, sizeof pruned_row,
            "           pruned: %.2f evaluations/px (unpruned %.2f), vs exact: depth %.3g, hits "
            "differ %ld px (unpruned %ld)",
            double(pruned.evaluations) / (size.x * size.y),
            double(fast.evaluations) / (size.x * size.y), pruned_depth_vs_exact,
            pruned_mismatch_exact, hit_mismatch_exact);
        std::string row = std::string(head) + "\n           kit, all images     packets " +
                          timed(t_fast.median_s) + "   pruned " + timed(t_pruned.median_s) +
                          "\n           kit, depth + shaded packets " + timed(t_image.median_s) +
                          "   pruned " + timed(t_pruned_image.median_s) +
                          "   (the same floats: " + (image_only_same ? "yes" : "NO") + ")\n" +
                          packets;
        if (steps_mismatch_glsl >= 0)
            row += ", steps differing from llvmpipe " + std::to_string(steps_mismatch_glsl) +
                   " px, shaded within " + std::to_string(shade_levels_glsl) +
                   " level of llvmpipe's";
        row += std::string("\n") + pruned_row;
        if (pruned_levels_glsl >= 0)
            row += "; shaded against llvmpipe's: at most " + std::to_string(pruned_levels_glsl) +
                   " levels off, " + std::to_string(pruned_pixels_off_glsl) + " px more than 1";
        table.push_back(row);
    }
    std::cerr << "\nlab02_bench: classic scene, " << o.threads
              << " threads, frame times are medians\n";
    for (const std::string& r : table) std::cerr << r << "\n";
    return 0;
} catch (const std::exception& e) {
    std::cerr << "lab02_bench: error: " << e.what() << "\n";
    return 1;
}
