// The command line every lab program shares: window (default), --headless --out DIR,
// --report, --record DIR --script "...", --serve [ADDR:]PORT, --scene NAME|FILE, --size WxH,
// --export-glsl FILE, --help.
#pragma once

#include "kit/scene.hpp"
#include "kit/window.hpp"

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace kit {

/// An option of one lab's own (`--cells N`), parsed by the kit beside the shared ones.
struct LabOption {
    std::string name;   ///< "--cells"
    std::string value;  ///< what it takes, for --help and errors: "N"
    std::string help;   ///< "cells per side of the grid, 2..256 (default 16)"
};

/// What a lab program says about itself in --help.
struct LabInfo {
    std::string program;  ///< "lab01-sdf-modeling"
    std::string title;    ///< "Lab 01 — SDF modeling"
    std::string summary;  ///< one paragraph: what the program shows
    std::string default_scene = "classic";
    std::string default_out;         ///< "out/lab01"
    std::vector<std::string> keys;   ///< lab-specific key help lines ("Tab  next view")
    std::vector<LabOption> options;  ///< the lab's own options, listed in --help
};

struct LabOptions {
    enum class Mode { window, headless, report, record } mode = Mode::window;
    std::string out;  ///< output folder (headless, report)
    std::string record_dir, script;
    std::string start;  ///< --start "view 2 step 14 method sphere": the window's opening state
    std::string scene;  ///< name or file, as given
    int width = 0, height = 0;                ///< 0: the scene camera's own size
    int window_width = 0, window_height = 0;  ///< --window WxH (0: 1280x720)
    bool latency = false;                     ///< --latency (with --script)
    std::string serve;        ///< --serve [ADDR:]PORT: the window in a browser (kit/serve.hpp)
    bool quick = false;       ///< --quick: smaller sweeps (for CI and smoke tests)
    std::string export_glsl;  ///< --export-glsl FILE: write the scene as a shader and exit
    std::string replay;       ///< --replay EVENTS: the window's state after a restart (follow)
    std::map<std::string, std::string> lab_values;  ///< the lab's own options, as given

    /// The value given for a lab option (LabInfo::options), or `fallback`.
    std::string text(const std::string& name, const std::string& fallback = "") const;
    bool given(const std::string& name) const { return lab_values.count(name) > 0; }
    /// A lab option as a finite number in [lo, hi], or `fallback` when not given; anything else
    /// throws UsageError naming the option, the range and what was given.
    double number(const std::string& name, double fallback, double lo, double hi) const;
    int integer(const std::string& name, int fallback, int lo, int hi) const;
};

/// A bad command-line value found after parsing: run_lab_main prints it with a pointer to
/// --help and exits 2, as for the shared options.
struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

/// Parses argv. Prints --help and exits 0 when asked; on a bad argument prints what was
/// expected (naming the option) with a pointer to --help and exits 2.
LabOptions parse_lab_options(int argc, char** argv, const LabInfo& info);

/// The scene of the options (resolve_scene, then --size applied to its camera).
Scene options_scene(const LabOptions& options);

/// The window of a lab program: its title and key help, and --record / --script.
WindowOptions window_options(const LabInfo& info, const LabOptions& options);

/// Runs a lab program's body, turning exceptions into a one-line "program: error: ..." and
/// exit code 1 (so a bad scene file reads as a message, not a crash).
int run_lab_main(const LabInfo& info, int (*body)(const LabOptions&), int argc, char** argv);

/// A progress line on stderr for long work: "[3/12] rendering the reference".
void progress(int index, int total, const std::string& what);

}  // namespace kit
