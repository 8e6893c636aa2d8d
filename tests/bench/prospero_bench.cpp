// The Prospero challenge: the kit's 2D renderer (kit/render2d) on the .vm expression of 7,866
// instructions, pruned and unpruned, on one thread and on all, beside the peers run in the same
// invocation (../shared/peers/prospero.py: numpy, and one GLSL shader on Mesa llvmpipe).
//
//   prospero_bench [--sizes 512,1024,2048,4096] [--threads N] [--vm FILE] [--peers DIR]
//                  [--no-peer] [--numpy-sizes 512,1024] [--out DIR]
//
// stdout: one JSON line per measurement (the peers' fields: tool, task "prospero", size,
// seconds_median, seconds_min, repeats, inside; the peers' own lines are passed through);
// stderr: a table (QUICK=1: 512 only). The pixels are the peers' (x = linspace(-1, 1, N), y up,
// inside where f < 0), and each image is compared with the peers' PNGs pixel by pixel.
#include "kit/gradient.hpp"
#include "kit/image.hpp"
#include "kit/measure.hpp"
#include "kit/render2d.hpp"
#include "kit/vm_file.hpp"
#include "kit/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace kit;

namespace {

std::vector<int> parse_sizes(const std::string& text, const char* option) {
    std::vector<int> sizes;
    std::stringstream in(text);
    for (std::string tok; std::getline(in, tok, ',');) {
        char* end = nullptr;
        const long n = std::strtol(tok.c_str(), &end, 10);
        if (tok.empty() || *end || n < 1 || n > 16384)
            throw std::invalid_argument(std::string(option) +
                                        ": expected sizes 1 to 16384 separated by commas, found '" +
                                        tok + "'");
        sizes.push_back(int(n));
    }
    return sizes;
}

/// The number in `"key": value` of a JSON line (NaN when absent).
double json_number(const std::string& line, const std::string& key) {
    const size_t at = line.find("\"" + key + "\":");
    if (at == std::string::npos) return NAN;
    return std::strtod(line.c_str() + at + key.size() + 3, nullptr);
}
std::string json_text(const std::string& line, const std::string& key) {
    const size_t at = line.find("\"" + key + "\": \"");
    if (at == std::string::npos) return {};
    const size_t from = at + key.size() + 5, to = line.find('"', from);
    return line.substr(from, to - from);
}

struct PeerRun {
    double seconds = NAN;
    long inside = -1;
    std::string png;
};

/// Runs prospero.py with `tools` at `sizes`, passes its JSON lines through to stdout and keeps
/// the time and count per (tool, size).
void run_peer(const std::string& dir, const std::string& vm, const std::string& tools,
              const std::vector<int>& sizes, const std::string& out,
              std::map<std::pair<std::string, int>, PeerRun>& runs) {
    if (sizes.empty()) return;
    std::string list;
    for (int n : sizes) list += (list.empty() ? "" : ",") + std::to_string(n);
    const std::string cmd = "/usr/bin/python3 '" + dir + "/prospero.py' --vm '" + vm +
                            "' --sizes " + list + " --tools " + tools + " --out '" + out + "'";
    std::cerr << "prospero_bench: running the peer: " << cmd << "\n";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) throw std::runtime_error("cannot run the peer: " + cmd);
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) {
        std::string line(buf);
        if (line.find("\"task\": \"prospero\"") == std::string::npos) continue;
        std::fputs(buf, stdout);
        std::fflush(stdout);
        const std::string tool = json_text(line, "tool");
        const int n = int(json_number(line, "size"));
        PeerRun r{json_number(line, "seconds_median"), long(json_number(line, "inside")),
                  out + "/prospero_" + tool + "_" + std::to_string(n) + ".png"};
        runs[{tool, n}] = r;
    }
    const int status = pclose(p);
    if (status != 0)
        std::cerr << "prospero_bench: the peer (" << tools << ") exited with status " << status
                  << " (see its messages above; python3-numpy, python3-moderngl, libegl-mesa0 "
                     "installed?)\n";
}

/// Pixels whose inside/outside differs from a peer's PNG (-1 when it cannot be read), and the
/// largest |f| (in double, at the kit's float pixel coordinates) among them.
long differing(const Render2D& r, const std::string& png, const Program& program, double& f_max) {
    f_max = 0;
    if (png.empty() || !std::filesystem::exists(png)) return -1;
    const Image img = read_image(png);
    if (img.width != r.size || img.height != r.size) return -1;
    const std::vector<float> axis = pixel_axis(r.size);
    long d = 0;
    for (int y = 0; y < r.size; ++y)
        for (int x = 0; x < r.size; ++x) {
            const bool peer = img.at(x, y, 0) > 0.5f;
            if (peer != bool(r.inside[size_t(y) * size_t(r.size) + size_t(x)])) {
                ++d;
                f_max = std::max(
                    f_max,
                    std::abs(eval_double(program, dvec3(axis[size_t(x)], -axis[size_t(y)], 0.0))));
            }
        }
    return d;
}

}  // namespace

int main(int argc, char** argv) try {
    // The lab's copy of the challenge's file; the peers beside the project (../shared, or
    // ../../shared from a worktree in a folder of its own).
    const std::string source = LABKIT_SOURCE_DIR;
    std::string vm = source + "/labs/06-pruning/prospero.vm", peers = source + "/../shared/peers";
    if (!std::filesystem::exists(peers) && std::filesystem::exists(source + "/../../shared/peers"))
        peers = source + "/../../shared/peers";
    std::string out = std::getenv("PEERS_OUT") ? std::getenv("PEERS_OUT") : "/tmp/peers-out";
    std::vector<int> sizes{512, 1024, 2048, 4096}, numpy_sizes{512, 1024};
    int threads = kit::default_threads();
    bool peer = true;
    if (std::getenv("QUICK") && std::string(std::getenv("QUICK")) == "1")
        sizes = numpy_sizes = {512};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value (see --help)");
            return argv[++i];
        };
        if (a == "--sizes") sizes = parse_sizes(value(), "--sizes");
        else if (a == "--numpy-sizes") numpy_sizes = parse_sizes(value(), "--numpy-sizes");
        else if (a == "--threads") {
            const std::string v = value();
            char* end = nullptr;
            threads = int(std::strtol(v.c_str(), &end, 10));
            if (v.empty() || *end || threads < 1 || threads > 256)
                throw std::invalid_argument("--threads: expected a whole number 1 to 256, found '" +
                                            v + "'");
        } else if (a == "--vm") vm = value();
        else if (a == "--peers") peers = value();
        else if (a == "--out") out = value();
        else if (a == "--no-peer") peer = false;
        else if (a == "--help" || a == "-h") {
            std::cerr
                << "usage: prospero_bench [--sizes 512,1024,2048,4096] [--threads N] [--vm FILE]\n"
                   "                      [--peers DIR] [--no-peer] [--numpy-sizes 512,1024] "
                   "[--out DIR]\n"
                   "  the kit's 2D renderer on a .vm expression, pruned and unpruned, 1 thread and "
                   "N\n"
                   "  (default: all cores), beside ../shared/peers/prospero.py (numpy at "
                   "--numpy-sizes,\n"
                   "  GLSL on llvmpipe at every size) run in the same invocation; PNGs in --out\n"
                   "  (default $PEERS_OUT, else /tmp/peers-out)\n";
            return 0;
        } else throw std::invalid_argument("unknown argument '" + a + "' (see --help)");
    }
    std::filesystem::create_directories(out);
    const Expression expr = load_vm(vm);
    const Program program(expression(expr));
    const ExprTape tape = ExprTape::of(program);
    std::cerr << "prospero_bench: " << tape.size() << " instructions from " << vm << ", " << threads
              << " threads\n";

    std::map<std::pair<std::string, int>, PeerRun> runs;
    if (peer) {
        std::vector<int> np;
        for (int n : numpy_sizes)
            if (std::find(sizes.begin(), sizes.end(), n) != sizes.end()) np.push_back(n);
        run_peer(peers, vm, "numpy", np, out, runs);
        run_peer(peers, vm, "glsl", sizes, out, runs);
    }

    struct Row {
        int n;
        double t[4];  // pruned all threads, pruned 1, unpruned all, unpruned 1
        double per_px_pruned, per_px_full, interval_per_px;
        long inside, peak;
        long diff_numpy, diff_gl;
        double f_numpy, f_gl;
    };
    std::vector<Row> rows;
    for (int n : sizes) {
        Row row{};
        row.n = n;
        Render2D keep;
        const struct {
            bool prune;
            int threads;
        } modes[4] = {{true, threads}, {true, 1}, {false, threads}, {false, 1}};
        for (int m = 0; m < 4; ++m) {
            if (modes[m].threads == 1 && threads == 1 && m % 2 == 1) {  // the same as the first
                row.t[m] = row.t[m - 1];
                continue;
            }
            Render2DSettings s;
            s.size = n, s.threads = modes[m].threads, s.prune = modes[m].prune;
            Render2D r;
            // Unpruned 4096^2 on one thread takes tens of seconds: fewer repeats there.
            const double budget = modes[m].prune ? 2.0 : 1.0;
            const Timing t = time_runs([&] { r = render2d(tape, s); }, modes[m].prune ? 5 : 1,
                                       modes[m].prune ? 25 : 3, budget);
            row.t[m] = t.median_s;
            const double px = double(n) * n;
            std::printf(
                "{\"tool\": \"implicit-lab.kit.render2d%s\", \"task\": \"prospero\", \"size\": %d, "
                "\"seconds_median\": %.6g, \"seconds_min\": %.6g, \"repeats\": %d, \"inside\": "
                "%ld, "
                "\"threads\": %d, \"program_length\": %d, \"instructions_per_pixel\": %.6g, "
                "\"interval_instructions_per_pixel\": %.6g, \"tiles\": %ld, \"leaves\": %ld, "
                "\"filled_pixels\": %ld, \"peak_tape_instructions\": %ld}\n",
                modes[m].prune ? "+prune" : "", n, t.median_s, t.min_s, t.repeats, r.inside_count,
                modes[m].threads, tape.size(), double(r.pixel_instructions) / px,
                double(r.interval_instructions) / px, r.tiles, r.leaves, r.filled_pixels,
                r.peak_tape_instructions);
            std::fflush(stdout);
            if (m == 0) {
                row.per_px_pruned = double(r.pixel_instructions) / px;
                row.interval_per_px = double(r.interval_instructions) / px;
                row.inside = r.inside_count, row.peak = r.peak_tape_instructions;
                keep = std::move(r);
            } else if (m == 2) {
                row.per_px_full = double(r.pixel_instructions) / px;
                if (r.inside != keep.inside)
                    throw std::runtime_error("the pruned and unpruned images differ at " +
                                             std::to_string(n) +
                                             ": pruning changed a pixel (a bug)");
            }
        }
        if (n == 1024 || n == sizes.front())
            write_image(out + "/prospero_kit_" + std::to_string(n) + ".png", keep.inside_image());
        auto peer_png = [&](const std::string& tool) {
            auto it = runs.find({tool, n});
            return it == runs.end() ? std::string() : it->second.png;
        };
        row.diff_numpy = differing(keep, peer_png("numpy"), program, row.f_numpy);
        row.diff_gl = differing(keep, peer_png("glsl_llvmpipe"), program, row.f_gl);
        rows.push_back(row);
    }

    auto peer_s = [&](const std::string& tool, int n) {
        auto it = runs.find({tool, n});
        return it == runs.end() ? NAN : it->second.seconds;
    };
    auto peer_in = [&](const std::string& tool, int n) {
        auto it = runs.find({tool, n});
        return it == runs.end() ? -1L : it->second.inside;
    };
    auto ms = [](double s) { return std::isnan(s) ? std::string("-") : fmt(s * 1e3, "%.2f"); };
    std::fprintf(
        stderr,
        "\nprospero_bench: %d instructions; times in ms (medians); kit = kit::render2d, %d threads "
        "and 1; x llvmpipe = llvmpipe time / kit pruned time\n",
        tape.size(), threads);
    std::fprintf(stderr,
                 "%6s %9s %9s | %9s %9s %9s %9s | %7s %7s %6s | %9s %9s | %8s %8s %8s | %s\n", "N",
                 "numpy", "llvmpipe", "prune N", "prune 1", "full N", "full 1", "instr/px",
                 "ival/px", "peak", "x llvmpipe", "4096/1024", "inside", "numpy", "llvmpipe",
                 "pixels differ (numpy, llvmpipe)");
    double t1024 = NAN;
    for (const Row& r : rows)
        if (r.n == 1024) t1024 = r.t[0];
    for (const Row& r : rows) {
        const double gl = peer_s("glsl_llvmpipe", r.n);
        const std::string ratio = std::isnan(gl) ? "-" : "x" + fmt(gl / r.t[0], "%.1f");
        const std::string growth =
            r.n == 4096 && !std::isnan(t1024) ? "x" + fmt(r.t[0] / t1024, "%.2f") : "";
        auto diff = [](long d, double f) {
            return d < 0 ? std::string("-")
                         : std::to_string(d) + (d ? " (|f| <= " + fmt(f, "%.2g") + ")" : "");
        };
        std::fprintf(stderr,
                     "%6d %9s %9s | %9s %9s %9s %9s | %7.1f %7.1f %6ld | %9s %9s | %8ld %8ld %8ld "
                     "| %s, %s\n",
                     r.n, ms(peer_s("numpy", r.n)).c_str(), ms(gl).c_str(), ms(r.t[0]).c_str(),
                     ms(r.t[1]).c_str(), ms(r.t[2]).c_str(), ms(r.t[3]).c_str(), r.per_px_pruned,
                     r.interval_per_px, r.peak, ratio.c_str(), growth.c_str(), r.inside,
                     peer_in("numpy", r.n), peer_in("glsl_llvmpipe", r.n),
                     diff(r.diff_numpy, r.f_numpy).c_str(), diff(r.diff_gl, r.f_gl).c_str());
    }
    std::fprintf(stderr,
                 "instr/px: instructions evaluated per pixel (pruned; unpruned: %d); ival/px: "
                 "instructions of "
                 "the interval passes per pixel; peak: the most instructions of shortened programs "
                 "held at once\n",
                 tape.size());
    return 0;
} catch (const std::exception& e) {
    std::cerr << "prospero_bench: error: " << e.what() << "\n";
    return 1;
}
