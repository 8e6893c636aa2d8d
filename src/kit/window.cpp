// The window: one loop for the SDL window, scripted runs under any video driver, and scripted
// runs with no SDL at all; the HUD and help overlay; the shared keys and script parsing.
//
// Sections:
//   1. Script parsing          parse_script
//   2. HUD and help overlay    draw_hud, draw_help
//   3. SDL                     SdlVideo (RAII), letterboxing, key and mouse translation
//   4. The loop                Session (state of one run), run_window
//
// Why one Session for all three ways of running: the frame a test records under the dummy
// driver, the frame a student sees, and the frame written without any SDL come from the same
// code (draw_frame), and scripted events go through the same apply() as keys do. SDL only
// shows the Cairo surface and turns keys and the mouse into ScriptEvents.
#include "kit/window.hpp"

#include <SDL.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

namespace kit {

namespace fs = std::filesystem;

// ============================================================================================
// 1. Script parsing
// ============================================================================================

namespace {

constexpr const char* expected_tokens =
    "space backspace p r tab + - h s f esc left right up down 1..9 tick wait:N click:X,Y "
    "drag:X,Y release:X,Y";
constexpr long max_wait_frames = 100000;  // wait:N beyond an hour of frames is a typo

std::string script_error(size_t position, const std::string& token, const std::string& what) {
    return "--script: token " + std::to_string(position) + " '" + token + "' " + what;
}

ScriptEvent key_event(Key key, int digit = 0) {
    ScriptEvent e;
    e.input.kind = Input::Kind::key;
    e.input.key = key;
    e.input.digit = digit;
    return e;
}

ScriptEvent action_event(ScriptEvent::Action action) {
    ScriptEvent e;
    e.action = action;
    return e;
}

ScriptEvent tick_event(double dt_s) {
    ScriptEvent e;
    e.input.kind = Input::Kind::tick;
    e.input.dt_s = dt_s;
    return e;
}

ScriptEvent mouse_event(Input::Kind kind, vec2 at) {
    ScriptEvent e;
    e.input.kind = kind;
    e.input.mouse = at;
    return e;
}

/// The events of the tokens without arguments (space, h, 3, ...), or nullopt.
std::optional<ScriptEvent> simple_token(const std::string& t) {
    using A = ScriptEvent::Action;
    if (t == "space") return key_event(Key::step);
    if (t == "backspace") return key_event(Key::step_back);
    if (t == "p") return key_event(Key::play);
    if (t == "r") return key_event(Key::reset);
    if (t == "tab") return key_event(Key::next_mode);
    if (t == "+") return key_event(Key::plus);
    if (t == "-") return key_event(Key::minus);
    if (t == "left") return key_event(Key::left);
    if (t == "right") return key_event(Key::right);
    if (t == "up") return key_event(Key::up);
    if (t == "down") return key_event(Key::down);
    if (t.size() == 1 && t[0] >= '1' && t[0] <= '9') return key_event(Key::digit, t[0] - '0');
    if (t == "h") return action_event(A::help);
    if (t == "s") return action_event(A::screenshot);
    if (t == "f") return action_event(A::fullscreen);
    if (t == "esc") return action_event(A::quit);
    if (t == "tick") return tick_event(script_frame_s);
    return std::nullopt;
}

/// Parses "X,Y" (two finite numbers, canvas pixels).
std::optional<vec2> parse_point(const std::string& s) {
    auto comma = s.find(',');
    if (comma == std::string::npos) return std::nullopt;
    auto number = [](const std::string& n) -> std::optional<float> {
        if (n.empty()) return std::nullopt;
        char* end = nullptr;
        double v = std::strtod(n.c_str(), &end);
        if (end != n.c_str() + n.size() || !std::isfinite(v)) return std::nullopt;
        return float(v);
    };
    auto x = number(s.substr(0, comma)), y = number(s.substr(comma + 1));
    if (!x || !y) return std::nullopt;
    return vec2(*x, *y);
}

}  // namespace

std::vector<ScriptEvent> parse_script(const std::string& script) {
    std::vector<ScriptEvent> events;
    size_t position = 0, i = 0;
    while (i < script.size()) {
        if (std::isspace(static_cast<unsigned char>(script[i]))) {
            ++i;
            continue;
        }
        size_t end = i;
        while (end < script.size() && !std::isspace(static_cast<unsigned char>(script[end]))) ++end;
        const std::string token = script.substr(i, end - i);
        i = end;
        ++position;

        std::string t = token;  // keys are matched case-insensitively ("Space", "ESC")
        std::transform(t.begin(), t.end(), t.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
        if (auto e = simple_token(t)) {
            events.push_back(*e);
            continue;
        }
        auto colon = t.find(':');
        const std::string name = t.substr(0, colon),
                          arg = colon == std::string::npos ? std::string() : t.substr(colon + 1);
        if (colon != std::string::npos && name == "wait") {
            char* stop = nullptr;
            long n = arg.empty() ? 0 : std::strtol(arg.c_str(), &stop, 10);
            if (arg.empty() || stop != arg.c_str() + arg.size() || n < 1 || n > max_wait_frames)
                throw std::invalid_argument(script_error(
                    position, token,
                    "needs a whole number of frames from 1 to " + std::to_string(max_wait_frames) +
                        ", as in wait:24 (one second)"));
            events.insert(events.end(), size_t(n), tick_event(script_frame_s));
            continue;
        }
        if (colon != std::string::npos &&
            (name == "click" || name == "drag" || name == "release")) {
            auto at = parse_point(arg);
            if (!at)
                throw std::invalid_argument(
                    script_error(position, token,
                                 "needs a position in canvas pixels, as in " + name + ":320,180"));
            auto kind = name == "click"  ? Input::Kind::click
                        : name == "drag" ? Input::Kind::drag
                                         : Input::Kind::release;
            events.push_back(mouse_event(kind, *at));
            continue;
        }
        throw std::invalid_argument(script_error(
            position, token, std::string("is not an event; expected one of ") + expected_tokens));
    }
    return events;
}

// ============================================================================================
// 2. HUD and help overlay
// ============================================================================================

namespace {

const vec3 panel_colour{0.07f, 0.08f, 0.10f};
const vec3 text_colour{1.0f};
const vec3 key_colour{1.0f, 0.80f, 0.30f};      // amber: keys stand out from what they do
const vec3 heading_colour{0.55f, 0.78f, 1.0f};  // light blue section headings

/// The bar at the bottom: `left` (the lab's line) and `right` ("H help"), shrunk to fit.
void draw_hud_bar(Canvas& canvas, const std::string& left, const std::string& right) {
    const double w = canvas.width(), h = canvas.height();
    double size = text_size::body;
    const double margin = 14, gap = 40;
    auto needed = [&](double s) {
        return 2 * margin + canvas.text_width(left, s) +
               (right.empty() ? 0 : gap + canvas.text_width(right, s, true));
    };
    if (double n = needed(size); n > w) size = std::max(10.0, size * w / n);
    const double bar_h = std::round(size * 1.7);
    canvas.fill_rect(vec2(0.0f, float(h - bar_h)), vec2(float(w), float(bar_h)), panel_colour, 0.8);
    const float baseline = float(h - bar_h * 0.5 + size * 0.36);
    if (!left.empty()) canvas.text(vec2(float(margin), baseline), left, size, text_colour);
    if (!right.empty())
        canvas.text(vec2(float(w - margin), baseline), right, size, key_colour,
                    Canvas::Align::right, true);
}

struct HelpRow {
    std::string key, what;
};
struct HelpSection {
    std::string heading;
    std::vector<HelpRow> rows;
};

const std::vector<HelpRow> shared_keys = {
    {"Space", "step"},  {"Backspace", "step back"}, {"P", "play / pause"},
    {"R", "reset"},     {"Tab", "next mode"},       {"+ / -", "main parameter"},
    {"H", "this help"}, {"S", "screenshot"},        {"F", "fullscreen"},
    {"Esc", "quit"},
};

/// "Space  one march step" -> {"Space", "one march step"}: the key ends at the first run of
/// two spaces or a tab; a line without one is a note across both columns.
HelpRow split_help_line(const std::string& line) {
    size_t at = line.find('\t');
    size_t two = line.find("  ");
    if (two != std::string::npos && (at == std::string::npos || two < at)) at = two;
    if (at == std::string::npos) return {"", line};
    size_t rest = line.find_first_not_of(" \t", at);
    return {line.substr(0, at), rest == std::string::npos ? "" : line.substr(rest)};
}

}  // namespace

void draw_hud(Canvas& canvas, const std::string& hud) { draw_hud_bar(canvas, hud, ""); }

void draw_help(Canvas& canvas, const std::string& title, const std::vector<std::string>& lines) {
    std::vector<HelpSection> sections{{"Every lab", shared_keys}};
    if (!lines.empty()) {
        HelpSection lab{"This lab", {}};
        for (const auto& l : lines) lab.rows.push_back(split_help_line(l));
        sections.push_back(lab);
    }
    const double W = canvas.width(), H = canvas.height();
    const double avail_w = W * 0.94, avail_h = H * 0.86;  // leave the HUD bar visible

    // Lays out at text size s; the sizes scale with s, so one measure gives the fitting s.
    struct Layout {
        double s, pad, row, col_gap, title_h, w, h;
        std::vector<double> key_w, col_w;
        bool side_by_side;
    };
    auto layout = [&](double s) {
        Layout L{s, s * 1.1, s * 1.5, s * 2.2, s * 2.4, 0, 0, {}, {}, true};
        for (const auto& sec : sections) {
            double kw = 0, dw = canvas.text_width(sec.heading, s, true), note = 0;
            for (const auto& r : sec.rows) {
                if (r.key.empty()) {
                    note = std::max(note, canvas.text_width(r.what, s));
                } else {
                    kw = std::max(kw, canvas.text_width(r.key, s, true));
                    dw = std::max(dw, canvas.text_width(r.what, s));
                }
            }
            if (kw > 0) kw += s;  // gap between key and what it does
            L.key_w.push_back(kw);
            L.col_w.push_back(std::max(kw + dw, note));
        }
        const double title_w =
            canvas.text_width(title, text_size::title * s / text_size::body, true) + s * 2 +
            canvas.text_width("H close", s, true);
        auto rows_h = [&](const HelpSection& sec) { return (sec.rows.size() + 1) * L.row; };
        double side_w = 0, side_h = 0, stack_w = 0, stack_h = 0;
        for (size_t i = 0; i < sections.size(); ++i) {
            side_w += L.col_w[i] + (i ? L.col_gap : 0);
            side_h = std::max(side_h, rows_h(sections[i]));
            stack_w = std::max(stack_w, L.col_w[i]);
            stack_h += rows_h(sections[i]) + (i ? L.row * 0.5 : 0);
        }
        L.side_by_side = 2 * L.pad + std::max(side_w, title_w) <= avail_w;
        L.w = 2 * L.pad + std::max(L.side_by_side ? side_w : stack_w, title_w);
        L.h = 2 * L.pad + L.title_h + (L.side_by_side ? side_h : stack_h);
        return L;
    };
    Layout L = layout(text_size::body);
    const double fit = std::min({1.0, avail_w / L.w, avail_h / L.h});
    if (fit < 1.0) L = layout(std::max(9.0, text_size::body * fit * 0.98));

    const double x0 = std::round((W - L.w) / 2), y0 = std::round((avail_h - L.h) / 2 + H * 0.02);
    canvas.fill_rect(vec2(float(x0), float(y0)), vec2(float(L.w), float(L.h)), panel_colour, 0.9);
    canvas.rect(vec2(float(x0), float(y0)), vec2(float(L.w), float(L.h)), heading_colour, 1.5);
    const double s = L.s, title_s = text_size::title * s / text_size::body;
    canvas.text(vec2(float(x0 + L.pad), float(y0 + L.pad + title_s)), title, title_s, text_colour,
                Canvas::Align::left, true);
    canvas.text(vec2(float(x0 + L.w - L.pad), float(y0 + L.pad + title_s)), "H close", s,
                key_colour, Canvas::Align::right, true);

    double x = x0 + L.pad, y = y0 + L.pad + L.title_h;
    for (size_t i = 0; i < sections.size(); ++i) {
        const auto& sec = sections[i];
        double cy = y + s;  // baseline of the heading
        canvas.text(vec2(float(x), float(cy)), sec.heading, s, heading_colour, Canvas::Align::left,
                    true);
        for (const auto& r : sec.rows) {
            cy += L.row;
            if (!r.key.empty())
                canvas.text(vec2(float(x), float(cy)), r.key, s, key_colour, Canvas::Align::left,
                            true);
            canvas.text(vec2(float(x + (r.key.empty() ? 0 : L.key_w[i])), float(cy)), r.what, s,
                        text_colour);
        }
        if (L.side_by_side) x += L.col_w[i] + L.col_gap;
        else y += (sec.rows.size() + 1.5) * L.row;
    }
}

// ============================================================================================
// 3. SDL
// ============================================================================================

namespace {

/// Where the canvas goes in the renderer output: centred, aspect kept, in output pixels.
SDL_Rect letterbox(ivec2 output, ivec2 canvas) {
    const double scale = std::min(double(output.x) / canvas.x, double(output.y) / canvas.y);
    const int w = std::max(1, int(std::lround(canvas.x * scale)));
    const int h = std::max(1, int(std::lround(canvas.y * scale)));
    return SDL_Rect{(output.x - w) / 2, (output.y - h) / 2, w, h};
}

/// Owns SDL for one run: the destructor always ends with SDL_Quit, also on exceptions.
struct SdlVideo {
    SDL_Window* window = nullptr;
    SDL_Renderer* renderer = nullptr;
    SDL_Texture* texture = nullptr;
    std::string driver;  // "x11", "wayland", "dummy", ...
    bool fullscreen = false;

    SdlVideo() = default;
    SdlVideo(const SdlVideo&) = delete;
    SdlVideo& operator=(const SdlVideo&) = delete;
    ~SdlVideo() {
        if (texture) SDL_DestroyTexture(texture);
        if (renderer) SDL_DestroyRenderer(renderer);
        if (window) SDL_DestroyWindow(window);
        SDL_Quit();
    }

    /// A driver that shows nothing to anybody (no one could press a key).
    bool invisible() const { return driver == "dummy" || driver == "offscreen"; }

    ivec2 window_size() const {
        int w = 0, h = 0;
        SDL_GetWindowSize(window, &w, &h);
        return {std::max(w, 1), std::max(h, 1)};
    }
    ivec2 output_size() const {
        int w = 0, h = 0;
        if (SDL_GetRendererOutputSize(renderer, &w, &h) != 0) return window_size();
        return {std::max(w, 1), std::max(h, 1)};
    }

    /// Shows the canvas: Cairo's ARGB32 is SDL's ARGB8888 (both native-endian words); the
    /// texture stays at BLENDMODE_NONE, since everything was already composited by Cairo.
    void present(const Canvas& canvas) {
        cairo_surface_t* s = canvas.surface();
        cairo_surface_flush(s);
        SDL_UpdateTexture(texture, nullptr, cairo_image_surface_get_data(s),
                          cairo_image_surface_get_stride(s));
        SDL_SetRenderDrawColor(renderer, 0, 0, 0, 255);
        SDL_RenderClear(renderer);
        const SDL_Rect dest = letterbox(output_size(), {canvas.width(), canvas.height()});
        SDL_RenderCopy(renderer, texture, nullptr, &dest);
        SDL_RenderPresent(renderer);
    }

    void toggle_fullscreen() {
        // Under the dummy driver (or a window manager that refuses) this fails: keep going.
        if (SDL_SetWindowFullscreen(window, fullscreen ? 0 : SDL_WINDOW_FULLSCREEN_DESKTOP) == 0)
            fullscreen = !fullscreen;
    }
};

/// Opens SDL, a window, a renderer and a canvas-sized streaming texture. On failure returns
/// nullptr (SDL already shut down again) and SDL's reason in `error`.
std::unique_ptr<SdlVideo> open_video(const WindowOptions& o, std::string& error) {
    auto video = std::make_unique<SdlVideo>();  // from here on, SDL_Quit runs on every path
    if (SDL_Init(SDL_INIT_VIDEO) != 0) {
        error = SDL_GetError();
        return nullptr;
    }
    if (const char* d = SDL_GetCurrentVideoDriver()) video->driver = d;
    SDL_SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "linear");  // smooth when scaled up
    SDL_SetHint(SDL_HINT_MOUSE_FOCUS_CLICKTHROUGH, "1");   // first click reaches the lab
    video->window =
        SDL_CreateWindow(o.title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, o.width,
                         o.height, SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI);
    if (video->window) video->renderer = SDL_CreateRenderer(video->window, -1, 0);
    if (video->renderer)
        video->texture = SDL_CreateTexture(video->renderer, SDL_PIXELFORMAT_ARGB8888,
                                           SDL_TEXTUREACCESS_STREAMING, o.width, o.height);
    if (!video->texture) {
        error = SDL_GetError();
        return nullptr;
    }
    return video;
}

/// The key's event, or nullopt for keys the window ignores (modifiers, repeats of toggles).
std::optional<ScriptEvent> event_from_key(const SDL_KeyboardEvent& k) {
    using A = ScriptEvent::Action;
    const SDL_Keycode sym = k.keysym.sym;
    const bool repeat = k.repeat != 0;
    auto key = [&](Key key, int digit = 0) {
        ScriptEvent e = key_event(key, digit);
        e.input.shift = (k.keysym.mod & KMOD_SHIFT) != 0;
        return e;
    };
    // Held keys repeat for stepping and parameters, never for toggles.
    switch (sym) {
    case SDLK_SPACE: return key(Key::step);
    case SDLK_BACKSPACE: return key(Key::step_back);
    case SDLK_LEFT: return key(Key::left);
    case SDLK_RIGHT: return key(Key::right);
    case SDLK_UP: return key(Key::up);
    case SDLK_DOWN: return key(Key::down);
    case SDLK_PLUS:
    case SDLK_EQUALS:
    case SDLK_KP_PLUS: return key(Key::plus);
    case SDLK_MINUS:
    case SDLK_KP_MINUS: return key(Key::minus);
    default: break;
    }
    if (repeat) return std::nullopt;
    if (sym >= SDLK_1 && sym <= SDLK_9) return key(Key::digit, int(sym - SDLK_0));
    if (sym >= SDLK_KP_1 && sym <= SDLK_KP_9) return key(Key::digit, int(sym - SDLK_KP_1) + 1);
    switch (sym) {
    case SDLK_p: return key(Key::play);
    case SDLK_r: return key(Key::reset);
    case SDLK_TAB: return key(Key::next_mode);
    case SDLK_h:
    case SDLK_F1: return action_event(A::help);
    case SDLK_s:
    case SDLK_F12: return action_event(A::screenshot);
    case SDLK_f:
    case SDLK_F11: return action_event(A::fullscreen);
    case SDLK_ESCAPE:
    case SDLK_q: return action_event(A::quit);
    case SDLK_LSHIFT:
    case SDLK_RSHIFT:
    case SDLK_LCTRL:
    case SDLK_RCTRL:
    case SDLK_LALT:
    case SDLK_RALT:
    case SDLK_LGUI:
    case SDLK_RGUI:
    case SDLK_CAPSLOCK:
    case SDLK_NUMLOCKCLEAR:
    case SDLK_MODE: return std::nullopt;
    default: return key(Key::other);
    }
}

}  // namespace

vec2 canvas_from_window(vec2 p, ivec2 window, ivec2 output, ivec2 canvas) {
    const vec2 in_output = p * vec2(output) / vec2(max(window, ivec2(1)));
    const SDL_Rect d = letterbox(output, canvas);
    return (in_output - vec2(float(d.x), float(d.y))) * vec2(canvas) / vec2(float(d.w), float(d.h));
}

// ============================================================================================
// 4. The loop
// ============================================================================================

namespace {

using Clock = std::chrono::steady_clock;

/// The state of one run, whichever way events arrive and frames leave.
class Session {
public:
    Session(const WindowOptions& o, const Lab& lab, SdlVideo* video)
        : o_(o), lab_(lab), video_(video), canvas_(o.width, o.height) {}

    int frames() const { return frames_; }
    bool quit() const { return quit_; }
    bool ticking() const { return playing_ || o_.animate; }
    double status_until() const { return status_until_; }
    /// When the next ticking frame is due: 60 a second when animating; when only playing,
    /// the moment the next step falls due (the picture changes only then, so why draw more).
    double next_frame_at(double last_frame_s) const {
        if (o_.animate) return last_frame_s + 1.0 / 60;
        return last_frame_s + std::max(0.0, 1.0 - play_due_s_) / play_steps_per_s;
    }

    /// Acts on one event: the window's own keys here, everything else to the lab.
    void apply(const ScriptEvent& e) {
        using A = ScriptEvent::Action;
        switch (e.action) {
        case A::help: help_ = !help_; break;
        case A::screenshot: screenshot_due_ = true; break;
        case A::fullscreen:
            if (video_) video_->toggle_fullscreen();
            break;
        case A::quit: quit_ = true; break;
        case A::input:
            if (e.input.kind == Input::Kind::key && e.input.key == Key::play) {
                playing_ = !playing_;
                play_due_s_ = 0;
            }
            send(e.input);
            break;
        }
    }

    /// Lets dt_s pass: a tick (when playing, animating or `forced` by a scripted tick), then
    /// the steps play has due. Counting in whole frames avoids 3 * (1/24) < 1/8 in floats.
    void advance(double dt_s, bool forced_tick) {
        clock_s_ += dt_s;
        if (ticking() || forced_tick) {
            Input tick;
            tick.kind = Input::Kind::tick;
            tick.dt_s = dt_s;
            send(tick);
        }
        if (!playing_) return;
        play_due_s_ += dt_s * play_steps_per_s;
        while (play_due_s_ >= 1.0 - 1e-9) {
            play_due_s_ -= 1.0;
            Input step;
            step.kind = Input::Kind::key;
            step.key = Key::step;
            send(step);
        }
    }

    /// Draws the frame (lab, HUD, help), writes it when recording or asked for a screenshot.
    void draw_frame() {
        canvas_.clear(vec3(1.0f));
        std::string hud = lab_.draw(canvas_);
        if (playing_) hud += hud.empty() ? "playing" : "   |   playing";
        if (!status_.empty() && clock_s_ < status_until_)
            hud += (hud.empty() ? "" : "   |   ") + status_;
        draw_hud_bar(canvas_, hud, "H help");
        if (help_) draw_help(canvas_, o_.title, o_.help);
        if (!o_.record_dir.empty()) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%04d.png", frames_);
            canvas_.write_png((fs::path(o_.record_dir) / name).string());
        }
        ++frames_;
        if (screenshot_due_) {
            screenshot_due_ = false;
            const std::string path = write_screenshot();
            std::cout << "wrote " << path << std::endl;
            status_ = "saved " + fs::path(path).filename().string();
            status_until_ = clock_s_ + 2.0;
        }
    }

    void present() {
        if (video_) video_->present(canvas_);
    }

    double clock_s() const { return clock_s_; }
    void set_clock(double s) { clock_s_ = s; }

private:
    void send(const Input& in) {
        if (lab_.input) lab_.input(in);
    }

    std::string write_screenshot() {
        const fs::path dir =
            o_.screenshot_dir.empty() ? fs::path(".") : fs::path(o_.screenshot_dir);
        std::error_code ec;
        fs::create_directories(dir, ec);
        for (int n = 0;; ++n) {
            char name[32];
            std::snprintf(name, sizeof name, "screenshot_%02d.png", n);
            const fs::path path = dir / name;
            if (!fs::exists(path)) {
                canvas_.write_png(path.string());
                return path.string();
            }
        }
    }

    const WindowOptions& o_;
    const Lab& lab_;
    SdlVideo* video_;
    Canvas canvas_;
    int frames_ = 0;
    bool help_ = false, playing_ = false, quit_ = false, screenshot_due_ = false;
    double clock_s_ = 0, play_due_s_ = 0;
    std::string status_;
    double status_until_ = -1;
};

/// True for a window close or Esc/Q: the only user input a scripted run listens to.
bool pump_for_quit() {
    SDL_Event ev;
    bool quit = false;
    while (SDL_PollEvent(&ev)) {
        if (ev.type == SDL_QUIT) quit = true;
        if (ev.type == SDL_KEYDOWN &&
            (ev.key.keysym.sym == SDLK_ESCAPE || ev.key.keysym.sym == SDLK_q))
            quit = true;
    }
    return quit;
}

int run_script(Session& session, const std::vector<ScriptEvent>& events, SdlVideo* video) {
    // On a screen nobody records, play the script at its own pace so it can be watched.
    const bool paced = video && !video->invisible();
    auto next = Clock::now();
    session.draw_frame();  // frame 0: the state before the first event
    session.present();
    for (const auto& e : events) {
        if (video && pump_for_quit()) break;
        // A tick frame's input is the tick that advance() sends, so the lab gets one, not two.
        const bool tick_frame =
            e.action == ScriptEvent::Action::input && e.input.kind == Input::Kind::tick;
        if (!tick_frame) session.apply(e);
        if (session.quit()) break;
        session.advance(script_frame_s, tick_frame);
        session.draw_frame();
        session.present();
        if (paced) {
            next += std::chrono::microseconds(long(script_frame_s * 1e6));
            std::this_thread::sleep_until(next);
        }
    }
    return session.frames();
}

/// The interactive loop: waits for events when idle; frames at the play rate while playing,
/// at about 60 a second while animating.
int run_interactive(Session& session, SdlVideo& video, ivec2 canvas_size) {
    using namespace std::chrono;
    const auto start = Clock::now();
    auto seconds = [&] { return duration<double>(Clock::now() - start).count(); };
    bool dragging = false;
    double last_frame = seconds(), cleared_status_until = session.status_until();

    session.draw_frame();
    session.present();
    while (!session.quit()) {
        // How long to sleep: until the next frame when ticking, until the status line
        // expires, or (idle) a long while; any event wakes us earlier.
        double now = seconds();
        double wait_s = 1.0;
        if (session.ticking()) wait_s = std::max(0.0, session.next_frame_at(last_frame) - now);
        else if (session.status_until() > now) wait_s = session.status_until() - now;
        SDL_Event ev;
        bool got = SDL_WaitEventTimeout(&ev, std::max(1, int(std::ceil(wait_s * 1000)))) != 0;

        std::vector<ScriptEvent> events;
        bool present_again = false;
        std::optional<ScriptEvent> pending_drag;  // many motion events a frame: keep the last
        auto mouse_at = [&](int x, int y) {
            return canvas_from_window(vec2(float(x), float(y)), video.window_size(),
                                      video.output_size(), canvas_size);
        };
        auto inside = [&](vec2 p) {
            return p.x >= 0 && p.y >= 0 && p.x < canvas_size.x && p.y < canvas_size.y;
        };
        auto clamp_to_canvas = [&](vec2 p) {
            return clamp(p, vec2(0.0f), vec2(canvas_size) - vec2(1.0f));
        };
        auto flush_drag = [&] {
            if (pending_drag) events.push_back(*pending_drag);
            pending_drag.reset();
        };
        while (got) {
            switch (ev.type) {
            case SDL_QUIT: events.push_back(action_event(ScriptEvent::Action::quit)); break;
            case SDL_KEYDOWN:
                if (auto e = event_from_key(ev.key)) {
                    flush_drag();
                    events.push_back(*e);
                }
                break;
            case SDL_MOUSEBUTTONDOWN:
                if (ev.button.button == SDL_BUTTON_LEFT) {
                    vec2 p = mouse_at(ev.button.x, ev.button.y);
                    if (inside(p)) {
                        flush_drag();
                        events.push_back(mouse_event(Input::Kind::click, p));
                        dragging = true;
                    }
                }
                break;
            case SDL_MOUSEMOTION:
                if (dragging && (ev.motion.state & SDL_BUTTON_LMASK))
                    pending_drag = mouse_event(Input::Kind::drag,
                                               clamp_to_canvas(mouse_at(ev.motion.x, ev.motion.y)));
                break;
            case SDL_MOUSEBUTTONUP:
                if (ev.button.button == SDL_BUTTON_LEFT && dragging) {
                    flush_drag();
                    events.push_back(mouse_event(
                        Input::Kind::release, clamp_to_canvas(mouse_at(ev.button.x, ev.button.y))));
                    dragging = false;
                }
                break;
            case SDL_WINDOWEVENT:
                if (ev.window.event == SDL_WINDOWEVENT_EXPOSED ||
                    ev.window.event == SDL_WINDOWEVENT_SIZE_CHANGED)
                    present_again = true;
                break;
            default: break;
            }
            got = SDL_PollEvent(&ev) != 0;
        }
        flush_drag();

        now = seconds();
        bool redraw = !events.empty();
        const bool was_ticking = session.ticking();
        for (const auto& e : events) {
            session.apply(e);
            if (session.quit()) return session.frames();
        }
        const bool frame_due = session.ticking() && now >= session.next_frame_at(last_frame) - 1e-4;
        if (frame_due || redraw) {
            // Time passes for ticks and play only on ticking frames, from the frame where
            // ticking began; dt is capped so a stalled window (dragged, suspended) does not
            // release a burst of steps.
            const double dt = was_ticking ? std::min(now - last_frame, 0.25) : 0.0;
            if (session.ticking()) session.advance(dt, false);
            session.set_clock(now);
            last_frame = now;
            redraw = true;
        } else {
            session.set_clock(now);
        }
        // The status line ("saved screenshot_00.png") disappears by itself.
        if (session.status_until() != cleared_status_until && now >= session.status_until()) {
            cleared_status_until = session.status_until();
            redraw = true;
        }
        if (redraw) {
            session.draw_frame();
            session.present();
        } else if (present_again) {
            session.present();
        }
    }
    return session.frames();
}

}  // namespace

int run_window(const WindowOptions& options, const Lab& lab) {
    if (!lab.draw) throw std::invalid_argument("run_window: Lab::draw is empty");
    if (options.width <= 0 || options.height <= 0)
        throw std::invalid_argument("run_window: window size " + std::to_string(options.width) +
                                    "x" + std::to_string(options.height) + " is not positive");
    const bool scripted = !options.script.empty();
    std::vector<ScriptEvent> events;
    if (scripted) events = parse_script(options.script);  // bad scripts fail before any window
    if (!options.record_dir.empty()) {
        std::error_code ec;
        fs::create_directories(options.record_dir, ec);
        if (ec)
            throw std::runtime_error("--record: cannot create directory '" + options.record_dir +
                                     "': " + ec.message());
    }

    std::string error;
    std::unique_ptr<SdlVideo> video = open_video(options, error);
    if (!video && !scripted)
        throw std::runtime_error(
            "cannot open a window (SDL: " + error +
            "). Without a display, run with --headless (figures only) or --record DIR --script "
            "\"...\"; or set DISPLAY, e.g. run under xvfb-run -a.");
    if (video && !scripted && video->invisible())
        throw std::runtime_error(
            "the SDL video driver '" + video->driver +
            "' shows no window, so nobody could press a key: give a --script, run with "
            "--headless, or set DISPLAY (and unset SDL_VIDEODRIVER).");
    if (!video)  // scripted with no SDL at all: the same loop, frames only
        std::cerr << "note: no display (SDL: " << error << "); running the script without a "
                  << "window\n";

    Session session(options, lab, video.get());
    if (scripted) return run_script(session, events, video.get());
    return run_interactive(session, *video, {options.width, options.height});
}

}  // namespace kit
