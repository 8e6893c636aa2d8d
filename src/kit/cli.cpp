// The shared command line of the lab programs.
#include "kit/cli.hpp"

#include "kit/figure.hpp"
#include "kit/follow.hpp"
#include "kit/glsl.hpp"
#include "kit/measure.hpp"
#include "kit/scenes.hpp"
#include "kit/serve.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace kit {

namespace {

void print_help(const LabInfo& info) {
    std::cout << info.title << "\n\n"
              << info.summary << "\n\n"
              << "Usage: " << info.program << " [options]\n\n"
              << "Modes (default: the window, when a display exists)\n"
              << "  --headless           write the lab's figures and data into --out, no display\n"
              << "  --report             measure error against run time and the stiff cases;\n"
              << "                       writes CSV, Markdown and plots into --out\n"
              << "  --record DIR         run the window on a --script, one PNG per frame in DIR;\n"
              << "  --record FILE.png    or one animated PNG of all of them (for slides)\n"
              << "  --script \"...\"       scripted keys: space backspace home end g 0..9 enter p\n"
              << "                       [ ] r tab + - y d c h s esc left right up down, tick\n"
              << "                       wait:N click:X,Y drag:X,Y release:X,Y move:X,Y\n"
              << "                       wheel:X,Y,N (each frame waits for its final picture)\n"
              << "  --start \"...\"        open at a prepared state, in the script's words:\n"
              << "                       \"view 2 step 14 method sphere\" (and any keys)\n"
              << "  --latency            with --script: print each key's time to its first and\n"
              << "                       final picture, and their medians\n"
              << "  --window WxH         window size (default 1280x720)\n"
              << "  --replay \"...\"       events (as --script's) applied before the first frame:\n"
              << "                       the window runs itself again with them when its\n"
              << "                       --scene file changes, or the program is rebuilt under\n"
              << "                       ./labkit watch LAB --window, so the view and step stay\n"
              << "  --serve [ADDR:]PORT  the window in a browser tab, for machines without a\n"
              << "                       display: prints http://127.0.0.1:PORT/?token=...\n"
              << "                       (ADDR 0.0.0.0 listens on every interface; PORT 0 any)\n\n"
              << "Options\n"
              << "  --out DIR            output folder (default " << info.default_out << ")\n"
              << "  --scene NAME|FILE    a built-in scene or a scene file (default "
              << info.default_scene << ")\n"
              << "  --size WxH           image size, e.g. 640x360 (default: the scene's)\n"
              << "  --quick              smaller sweeps in --report (for smoke tests)\n"
              << "  --slides             with --headless: figures for slides, without the caption\n"
              << "                       line under the panels (the slide has its own)\n"
              << "  --export-glsl FILE   write --scene as a GLSL fragment shader and exit:\n"
              << "                       FILE.frag desktop GLSL 3.30, any other name (scene.glsl)\n"
              << "                       Shadertoy's mainImage, to paste into shadertoy.com\n"
              << "  -h, --help           this text\n\n";
    if (!info.options.empty()) {
        std::cout << "Options of this lab\n";
        for (const LabOption& l : info.options) {
            std::string head = l.name + " " + l.value;
            std::cout << "  " << head << std::string(head.size() < 20 ? 21 - head.size() : 1, ' ')
                      << l.help << "\n";
        }
        std::cout << "\n";
    }
    std::cout << "Built-in scenes\n";
    for (const auto& name : builtin_scene_names())
        std::cout << "  " << name << std::string(name.size() < 20 ? 21 - name.size() : 1, ' ')
                  << builtin_scene_description(name) << "\n";
    std::cout << "\nKeys in the window\n"
              << "  Space step  Backspace step back  P play/pause  R reset  Tab next mode\n"
              << "  +/- main parameter  H help  S screenshot  F fullscreen  Esc quit\n";
    for (const auto& k : info.keys) std::cout << "  " << k << "\n";
}

[[noreturn]] void usage_error(const LabInfo& info, const std::string& message) {
    std::cerr << info.program << ": " << message << "\n(see " << info.program << " --help)\n";
    std::exit(2);
}

}  // namespace

LabOptions parse_lab_options(int argc, char** argv, const LabInfo& info) {
    LabOptions o;
    o.out = info.default_out;
    o.scene = info.default_scene;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&](const char* what) -> std::string {
            if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0)
                usage_error(info, a + " expects " + what);
            return argv[++i];
        };
        if (a == "-h" || a == "--help") print_help(info), std::exit(0);
        else if (a == "--headless") o.mode = LabOptions::Mode::headless;
        else if (a == "--report") o.mode = LabOptions::Mode::report;
        else if (a == "--record")
            o.mode = LabOptions::Mode::record,
            o.record_dir = value("a folder, or FILE.png for an animation");
        else if (a == "--script")
            o.script = value("a quoted list of keys, e.g. \"space space tab\"");
        else if (a == "--start") {
            o.start = value("a quoted prepared state, e.g. \"view 2 step 14 method sphere\"");
            try {
                parse_script(o.start, "--start");
            } catch (const std::invalid_argument& e) { usage_error(info, e.what()); }
        } else if (a == "--out") o.out = value("a folder");
        else if (a == "--scene") o.scene = value("a built-in scene name or a scene file");
        else if (a == "--quick") o.quick = true;
        else if (a == "--slides") set_slide_figures(true);
        else if (a == "--export-glsl") o.export_glsl = value("a file to write the shader to");
        else if (a == "--latency") o.latency = true;
        else if (a == "--replay") o.replay = value("the events to replay, in the script's words");
        else if (a == "--serve") {
            o.serve = value("[ADDR:]PORT, e.g. 8765 or 0.0.0.0:8765");
            try {
                parse_serve_address(o.serve);
            } catch (const std::invalid_argument& e) { usage_error(info, e.what()); }
        } else if (a == "--window") {
            std::string v = value("a window size WxH, e.g. 1920x1080");
            int w = 0, h = 0;
            char x = 0, extra = 0;
            if (std::sscanf(v.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' ||
                w < 320 || h < 180 || w > 7680 || h > 4320)
                usage_error(info, "--window expects WxH from 320x180 to 7680x4320, e.g. "
                                  "1920x1080; got '" +
                                      v + "'");
            o.window_width = w, o.window_height = h;
        } else if (a == "--size") {
            std::string v = value("a size WxH, e.g. 640x360");
            int w = 0, h = 0;
            char x = 0, extra = 0;
            if (std::sscanf(v.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 1 ||
                h < 1 || w > 8192 || h > 8192)
                usage_error(info, "--size expects WxH with each side 1..8192, e.g. 640x360; got '" +
                                      v + "'");
            o.width = w, o.height = h;
        } else if (auto lab = std::find_if(info.options.begin(), info.options.end(),
                                           [&](const LabOption& l) { return l.name == a; });
                   lab != info.options.end()) {
            o.lab_values[a] = value(lab->value.c_str());
        } else usage_error(info, "unknown option '" + a + "'");
    }
    if (o.mode == LabOptions::Mode::record && o.script.empty())
        usage_error(info, "--record needs --script \"...\" (the keys to press, one per frame)");
    if (!o.serve.empty() && (o.mode != LabOptions::Mode::window || !o.script.empty()))
        usage_error(info, "--serve is the window in a browser: not with --headless, --report, "
                          "--record or --script");
    if (!o.script.empty() && o.mode == LabOptions::Mode::window) o.mode = LabOptions::Mode::record;
    return o;
}

std::string LabOptions::text(const std::string& name, const std::string& fallback) const {
    auto it = lab_values.find(name);
    return it == lab_values.end() ? fallback : it->second;
}

double LabOptions::number(const std::string& name, double fallback, double lo, double hi) const {
    auto it = lab_values.find(name);
    if (it == lab_values.end()) return fallback;
    char* end = nullptr;
    double v = std::strtod(it->second.c_str(), &end);
    if (it->second.empty() || *end || !std::isfinite(v) || v < lo || v > hi)
        throw UsageError(name + " expects a number in [" + fmt(lo) + ", " + fmt(hi) + "], got '" +
                         it->second + "'");
    return v;
}

int LabOptions::integer(const std::string& name, int fallback, int lo, int hi) const {
    if (!given(name)) return fallback;
    char* end = nullptr;
    const std::string& t = lab_values.at(name);
    long v = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || *end || v < lo || v > hi)
        throw UsageError(name + " expects a whole number in " + std::to_string(lo) + ".." +
                         std::to_string(hi) + ", got '" + t + "'");
    return int(v);
}

Scene options_scene(const LabOptions& o) {
    Scene s = resolve_scene(o.scene);
    if (o.width > 0) s.camera.width = o.width, s.camera.height = o.height;
    return s;
}

WindowOptions window_options(const LabInfo& info, const LabOptions& o) {
    WindowOptions w;
    w.title = info.title;
    w.help = info.keys;
    w.record_dir = o.record_dir, w.script = o.script, w.latency = o.latency;
    w.serve = o.serve, w.start = o.start;
    if (o.window_width > 0) w.width = o.window_width, w.height = o.window_height;
    w.screenshot_dir = o.out;  // S writes out/labNN/screenshot_NN.png, beside the figures
    w.replay = o.replay;
    if (o.mode != LabOptions::Mode::window || !o.serve.empty()) return w;
    // What the window follows (kit/follow.hpp): the --scene file, when it is one that loads,
    // and the status ./labkit watch --window writes after each rebuild of this program.
    bool scene_file = false;
    std::error_code ec;
    if (std::filesystem::is_regular_file(o.scene, ec)) try {
            options_scene(o);
            scene_file = true;
        } catch (const std::exception&) {}  // (a lab's own input, e.g. Lab 05's raw grids)
    const char* built = std::getenv("LABKIT_FOLLOW_BUILD");
    if (scene_file) w.follow.push_back(o.scene);
    if (built && *built) w.follow.push_back(built);
    const std::string build_status = built ? built : "";
    w.check_follow = [o, scene_file, build_status]() -> std::string {
        if (!build_status.empty()) {  // "ok", or "failed" and the compiler's first error
            std::ifstream in(build_status);
            std::string first, why, line;
            std::getline(in, first);
            while (why.size() < 400 && std::getline(in, line))
                why += (why.empty() ? "" : " ") + line;
            if (first == "failed")
                return "your file did not compile, so the last build still runs: " + why;
        }
        if (scene_file) try {
                options_scene(o);
            } catch (const std::exception& e) {
                return std::string(e.what()) + " (the last scene that loaded stays)";
            }
        return "";
    };
    return w;
}

int run_lab_main(const LabInfo& info, int (*body)(const LabOptions&), int argc, char** argv) {
    set_program_arguments(argc, argv);  // (a window that follows its files runs it again)
    LabOptions o = parse_lab_options(argc, argv, info);
    try {
        if (!o.export_glsl.empty()) {  // the scene as a shader instead of the program's work
            write_glsl(options_scene(o), o.export_glsl);
            std::cout << o.export_glsl << "\n";
            return 0;
        }
        return body(o);
    } catch (const UsageError& e) {
        std::cerr << info.program << ": " << e.what() << "\n(see " << info.program << " --help)\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << info.program << ": error: " << e.what() << "\n";
        return 1;
    }
}

void progress(int index, int total, const std::string& what) {
    std::cerr << "[" << index << "/" << total << "] " << what << std::endl;
}

}  // namespace kit
