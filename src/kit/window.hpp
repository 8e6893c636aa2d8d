// The window: SDL2 shows a Canvas and reads keys and the mouse; everything is drawn by Cairo, so
// every frame can be written as PNG without a display. Also the scripted, recorded runs
// (--record DIR --script "...") that tests and slides use, and the shared keys of every lab.
#pragma once

#include "kit/canvas.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace kit {

/// The keys a lab receives (DESIGN.md). The window keeps the timeline's keys (Space,
/// Backspace, Home, End, G, P, [ and ]) for views that have steps, and sends Space and
/// Backspace on as Key::step / Key::step_back only in views without. H, S, F, C, Y, D and Esc
/// are the window's own and never reach the lab.
enum class Key {
    none,
    step,       ///< Space, in a view without steps
    step_back,  ///< Backspace, in a view without steps
    reset,      ///< R
    next_mode,  ///< Tab
    plus,       ///< + or =
    minus,      ///< -
    left,
    right,
    up,
    down,
    digit,  ///< 1..9, value in Input::digit
    other
};

/// One input event, in canvas pixels.
struct Input {
    enum class Kind { key, click, drag, release, wheel, tick } kind = Kind::tick;
    Key key = Key::none;
    int digit = 0;
    bool shift = false;
    vec2 mouse{0.0f};  ///< position of click / drag / release / wheel
    int wheel = 0;     ///< for wheel: +1 a notch up (zoom in), -1 down
    double dt_s = 0;   ///< for tick: seconds since the last frame (see Lab::animating)
};

/// Which result the main panel shows: the student's, the engine's, or their difference.
/// Y flips yours / reference, D toggles the difference; the window keeps it, the lab draws it.
enum class Compare { yours, reference, difference };
const char* compare_name(Compare c);  ///< "yours", "reference", "difference"

/// Sizes and colours for the window's text and chrome. Text sizes grow with the window (scale
/// 1 at 1280x720) and never fall below 18 px at that size; the high-contrast theme (C) makes
/// them larger still and the chrome black and white.
struct Theme {
    double scale = 1;  ///< 1 at 1280x720
    bool high_contrast = false;
    double small() const { return 18 * scale * (high_contrast ? 1.15 : 1.0); }
    double body() const { return 22 * scale * (high_contrast ? 1.15 : 1.0); }
    double title() const { return 28 * scale * (high_contrast ? 1.15 : 1.0); }
    double line() const { return 2 * scale * (high_contrast ? 1.5 : 1.0); }  ///< stroke width
    vec3 background() const { return high_contrast ? vec3(0.0f) : vec3(1.0f); }
    vec3 ink() const { return high_contrast ? vec3(1.0f) : vec3(0.08f); }
    vec3 muted() const { return high_contrast ? vec3(0.85f) : vec3(0.35f); }
    vec3 accent() const { return high_contrast ? vec3(1.0f, 0.9f, 0.1f) : vec3(0.85f, 0.2f, 0.1f); }
};

/// Where a lab draws this frame: the window's canvas minus the timeline, the code panel and
/// the HUD, which the window draws around it. Layouts fill `size` (recomputed on resize).
struct Stage {
    vec2 at{0.0f}, size{1280.0f, 720.0f};  ///< canvas pixels
    Theme theme;
    Compare compare = Compare::yours;
    bool contains(vec2 p) const {
        return p.x >= at.x && p.y >= at.y && p.x < at.x + size.x && p.y < at.y + size.y;
    }
};

/// A stepper's state as the window shows it: the timeline under the picture and the pseudo-
/// code panel beside it. Step 0 is the state before the first step; `count` the last.
struct Steps {
    int count = 0;            ///< steps in this view; 0: the view has no timeline
    int at = 0;               ///< the current step, 0..count
    std::string unit;         ///< what one step is, for the help: "one SDF evaluation"
    std::string description;  ///< what the current step did, in the words of the lecture
    std::string pending;      ///< set while the steps are still being computed ("recording...")
    std::string code_title;   ///< "sphere tracing (lab02.t2)"
    std::vector<std::string> code;  ///< the algorithm as the lecture writes it
    int line = -1;                  ///< the line the current step is on (lit), or -1
    std::vector<std::pair<std::string, std::string>> values;  ///< its variables: {"t", "1.25"}
    /// Other methods stepped on the same timeline, shown below this one in the code panel,
    /// each with its own step (at / count), lit line and values: fixed steps beside sphere
    /// tracing on one ray. The timeline is this Steps' (count: the longest of them).
    std::vector<Steps> beside;
    /// With beside: this method's own step, "step 14 / 21", for its block's title (the
    /// timeline's count is the longest method's). Empty: step at / count.
    std::string step_label;
};

/// What the inspector shows under the cursor: a marker there and lines of values.
struct Inspection {
    vec2 marker{0.0f};               ///< canvas pixels (usually the centre of the pixel or cell)
    std::vector<std::string> lines;  ///< "f = -0.031", "steps 12, stopped: hit"
};

struct WindowOptions {
    std::string title = "Implicit Lab";
    int width = 1280, height = 720;
    std::vector<std::string> help;  ///< lab-specific lines of the help overlay ("Tab  mode")
    std::string record_dir;         ///< when set: write frame_0000.png ... one per frame
    /// Scripted input, replacing the keyboard: whitespace-separated events, one per frame:
    /// space backspace home end enter g p [ ] r tab + - h s f c y d esc left right up down,
    /// 0..9 (a number gives its digits), click:X,Y drag:X,Y release:X,Y move:X,Y wheel:X,Y,N,
    /// tick, wait:N (N ticks); and the prepared state's words: view N (or its name), step N,
    /// method NAME. Before each frame the run waits for the background work the
    /// event started, so each recorded frame shows its final picture. Errors name the bad
    /// token and its position.
    std::string script;
    bool latency = false;  ///< scripted: print each event's latencies and a summary (stdout)
    std::string screenshot_dir = ".";  ///< where S writes screenshot_NN.png
    /// --serve [ADDR:]PORT: the same window in a browser tab instead of on a display
    /// (kit/serve.hpp); S also downloads the screenshot in the browser. Not with a script.
    std::string serve;
    /// Files the window follows (kit/follow.hpp): when one changes it asks `check_follow`
    /// (empty: fine; else the message to show, e.g. a scene's "file:line:col: ..." or the
    /// compiler's first error) and, when fine, runs the program again in its place with its
    /// events so far (`replay`), so the view and step stay. Not with a script or --serve.
    std::vector<std::string> follow;
    std::function<std::string()> check_follow;
    /// Events applied before the first frame, in the script's words (--replay).
    std::string replay;
    /// --start "view 2 step 14 method sphere": the prepared state the window opens at, in the
    /// words of a script (parse_script), played before the first frame is shown.
    std::string start;
};

/// Play (P) advances the timeline this many steps a second at first; [ and ] halve and double.
inline constexpr double play_steps_per_s = 8;
/// A scripted frame lasts this long: the dt_s of its tick, and the clock that play follows.
inline constexpr double script_frame_s = 1.0 / 24;

/// What a lab gives the window. Only `draw` is required. Everything the window thread calls
/// must return at once: the student's code and any long work run in a kit::Background
/// (kit/background.hpp), and `draw` shows its latest result.
struct Lab {
    std::function<void(const Input&)> input;
    /// Draws the stage; returns the HUD line (mode, parameters). The window adds the rest.
    std::function<std::string(Canvas&, const Stage&)> draw;
    /// The current view's steps (count 0 for a view without), and the seek to step n
    /// (the window clamps n to 0..count).
    std::function<Steps()> steps;
    std::function<void(int)> seek;
    /// The values under a canvas point of the stage, or nullopt (nothing there).
    std::function<std::optional<Inspection>(vec2)> inspect;
    /// True while the lab animates (balls moving): the window then sends a Kind::tick at
    /// about 60 frames a second. Otherwise it draws only when something changed.
    std::function<bool()> animating;
    /// The prepared state's words (--start, scripts). `view 2` or `view slice`: the lab's
    /// views by number (from 1) or name; set_view(index from 0) shows one, or, when empty,
    /// view N is the digit key N. `method sphere`: set_method(index into methods).
    std::vector<std::string> views;
    std::function<void(int)> set_view;
    std::vector<std::string> methods;
    std::function<void(int)> set_method;
};

/// A short message in the HUD for two seconds ("epsilon 2e-4", "dt at its smallest, 0.001"):
/// every action a lab takes on a key should say what it did. Window thread only.
void notify(const std::string& message);

/// Runs the loop until Esc, the window closes, or the script ends. Without a display (and
/// with SDL_VIDEODRIVER=dummy) this still works when a script is given, or with `serve` (the
/// window in a browser, which needs no SDL at all; Esc in the page or Ctrl-C ends it).
/// Returns the number of frames drawn. Throws std::runtime_error with SDL's message if the
/// window cannot open, or naming --serve if it cannot listen.
/// A frame's inputs reach the lab in this order: its key or mouse input; a Kind::tick when
/// playing, animating or on a scripted `tick`/`wait:N` frame; then the steps play has due.
int run_window(const WindowOptions& options, const Lab& lab);

/// One scripted event (one frame): an input for the lab, or one of the window's own actions.
struct ScriptEvent {
    enum class Action {
        input,
        help,
        screenshot,
        fullscreen,
        quit,
        theme,       ///< C
        flip,        ///< Y: yours <-> reference
        difference,  ///< D
        step,        ///< Space (the timeline; Key::step in a view without one)
        step_back,   ///< Backspace
        home,
        end,
        go_to,  ///< G: type a step number, Enter
        digit,  ///< 0..9 (a digit key; a view digit unless typing a step number)
        enter,
        play,     ///< P
        slower,   ///< [
        faster,   ///< ]
        hover,    ///< move:X,Y (the inspector)
        view,     ///< view N / view NAME: the lab's view (its digit key)
        go_step,  ///< step N: the timeline at step N, once the view's steps are recorded
        method    ///< method NAME: the lab's method of that name (Lab::set_method)
    } action = Action::input;
    int digit = 0;     ///< for digit and view (0: by name), and step N
    std::string name;  ///< for view NAME and method NAME
    Input input;       ///< for Action::input; `tick` and each frame of `wait:N` are Kind::tick
};

/// Parses a script (see WindowOptions::script) into events, one per frame (`wait:N` gives N);
/// throws std::invalid_argument naming the bad token and its position. Exposed for tests and
/// for headless replays.
std::vector<ScriptEvent> parse_script(const std::string& script);
/// The event in the script's words: parse_script(script_token(e)) gives e back.
std::string script_token(const ScriptEvent& e);
/// The same, with errors naming `option` ("--start: token 3 'vew' is not an event; ...").
std::vector<ScriptEvent> parse_script(const std::string& script, const std::string& option);

/// Where a mouse position in window coordinates falls on the canvas, when the canvas is shown
/// centred with its aspect kept (letterboxed) in a window of `window` coordinates whose
/// renderer has `output` pixels (more than `window` on HiDPI). Outside the canvas in the bars.
vec2 canvas_from_window(vec2 p, ivec2 window, ivec2 output, ivec2 canvas);

/// The help overlay and HUD, drawn by the window over the lab's frame (exposed for figures).
void draw_hud(Canvas& canvas, const std::string& hud);
void draw_help(Canvas& canvas, const std::string& title, const std::vector<std::string>& lines);

}  // namespace kit
