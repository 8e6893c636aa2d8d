// The window: SDL2 shows a Canvas and reads keys and the mouse; everything is drawn by Cairo, so
// every frame can be written as PNG without a display. Also the scripted, recorded runs
// (--record DIR --script "...") that tests and slides use, and the shared keys of every lab.
#pragma once

#include "kit/canvas.hpp"

#include <functional>
#include <string>
#include <vector>

namespace kit {

/// The keys every lab shares (DESIGN.md), plus arrows and digits for lab-specific use.
enum class Key {
    none,
    step,
    /* Space */ step_back,
    /* Backspace */ play,
    /* P */ reset, /* R */
    next_mode,
    /* Tab */ plus,
    /* + or = */ minus, /* - */
    left,
    right,
    up,
    down,
    digit,
    /* 1..9, value in Input::digit */ other
};

/// One input event, in canvas pixels. Help (H), screenshot (S), fullscreen (F) and quit
/// (Esc, Q) are handled by the window itself and never reach the lab. P reaches the lab as
/// Key::play, but the window does the playing: while playing it sends Key::step inputs,
/// play_steps_per_s of them a second, so a lab only has to know how to step.
struct Input {
    enum class Kind { key, click, drag, release, tick } kind = Kind::tick;
    Key key = Key::none;
    int digit = 0;
    bool shift = false;
    vec2 mouse{0.0f};  ///< position of click / drag / release
    double dt_s = 0;   ///< for tick: seconds since the last frame (P plays on ticks)
};

struct WindowOptions {
    std::string title = "Implicit Lab";
    int width = 1280, height = 720;
    std::vector<std::string> help;  ///< lab-specific lines of the help overlay ("Space  step")
    std::string record_dir;         ///< when set: write frame_0000.png ... one per frame
    /// Scripted input, replacing the keyboard: whitespace-separated events, one per frame:
    /// space backspace p r tab + - h s f esc left right up down 1..9, click:X,Y drag:X,Y
    /// release:X,Y, tick (one frame with no input), wait:N (N ticks). The run ends after the
    /// last event. Errors name the bad token and its position.
    std::string script;
    std::string screenshot_dir = ".";  ///< where S writes screenshot_NN.png
    bool animate = false;              ///< send a Kind::tick every frame, also when not playing
};

/// Play (P) sends this many Key::step inputs a second.
inline constexpr double play_steps_per_s = 8;
/// A scripted frame lasts this long: the dt_s of its tick, and the clock that play follows
/// (so while playing, every third scripted frame sends a step).
inline constexpr double script_frame_s = 1.0 / 24;

/// What a lab gives the window: how input changes its state, and how to draw it.
/// `draw` returns the HUD line (mode, step, parameters); the window adds "H help".
struct Lab {
    std::function<void(const Input&)> input;
    std::function<std::string(Canvas&)> draw;
};

/// Runs the loop until Esc, the window closes, or the script ends. Without a display (and
/// with SDL_VIDEODRIVER=dummy) this still works when a script is given. Returns the number of
/// frames drawn. Throws std::runtime_error with SDL's message if the window cannot open.
/// A frame's inputs reach the lab in this order: its key or mouse input; a Kind::tick when
/// playing, animating or on a scripted `tick`/`wait:N` frame; then the steps play has due.
int run_window(const WindowOptions& options, const Lab& lab);

/// One scripted event (one frame): an input for the lab, or one of the window's own actions.
struct ScriptEvent {
    enum class Action { input, help, screenshot, fullscreen, quit } action = Action::input;
    Input input;  ///< for Action::input; `tick` and each frame of `wait:N` are Kind::tick
};

/// Parses a script (see WindowOptions::script) into events, one per frame (`wait:N` gives N);
/// throws std::invalid_argument naming the bad token and its position. Exposed for tests and
/// for headless replays.
std::vector<ScriptEvent> parse_script(const std::string& script);

/// Where a mouse position in window coordinates falls on the canvas, when the canvas is shown
/// centred with its aspect kept (letterboxed) in a window of `window` coordinates whose
/// renderer has `output` pixels (more than `window` on HiDPI). Outside the canvas in the bars.
vec2 canvas_from_window(vec2 p, ivec2 window, ivec2 output, ivec2 canvas);

/// The help overlay and HUD, drawn by the window over the lab's frame (exposed for figures).
void draw_hud(Canvas& canvas, const std::string& hud);
void draw_help(Canvas& canvas, const std::string& title, const std::vector<std::string>& lines);

}  // namespace kit
