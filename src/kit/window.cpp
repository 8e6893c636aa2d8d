// The window: one loop for the SDL window, scripted runs under any video driver, and scripted
// runs with no SDL at all; the HUD and help overlay; the shared keys and script parsing.
//
// Sections:
//   1. Script parsing          parse_script
//   2. The chrome              HUD, help overlay, timeline, code panel, inspector, banner
//   3. SDL                     SdlVideo (RAII), letterboxing, key and mouse translation
//   4. The loop                Session (state of one run), the scripted and interactive loops
//   5. The screens             SdlScreen (the SDL window), BrowserScreen (--serve), run_window
//
// Why one Session for all four ways of running: the frame a test records under the dummy
// driver, the frame a student sees, the frame a browser tab shows and the frame written without
// any SDL come from the same code (draw_frame), and scripted events go through the same apply()
// as keys do. SDL, or the browser, only shows the Cairo surface and turns keys and the mouse
// into ScriptEvents; the browser's keys arrive as --script tokens, parsed by parse_script.
#include "kit/window.hpp"

#include "kit/animation.hpp"
#include "kit/follow.hpp"

#include "kit/background.hpp"
#include "kit/serve.hpp"

#include <SDL.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

namespace kit {

namespace fs = std::filesystem;

// ============================================================================================
// 1. Script parsing
// ============================================================================================

namespace {

constexpr const char* expected_tokens =
    "space backspace home end enter g p [ ] r tab + - h s f c y d esc left right up down 0..9 "
    "(or a number: its digits) "
    "tick wait:N click:X,Y drag:X,Y release:X,Y move:X,Y wheel:X,Y,N, "
    "or a prepared state: view N, step N, method NAME";
constexpr long max_wait_frames = 100000;  // wait:N beyond an hour of frames is a typo

ScriptEvent key_event(Key key, int digit = 0) {
    ScriptEvent e;
    e.input.kind = Input::Kind::key;
    e.input.key = key;
    e.input.digit = digit;
    return e;
}

ScriptEvent action_event(ScriptEvent::Action action, int digit = 0) {
    ScriptEvent e;
    e.action = action;
    e.digit = digit;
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

ScriptEvent hover_event(vec2 at) {
    ScriptEvent e = action_event(ScriptEvent::Action::hover);
    e.input.mouse = at;
    return e;
}

/// The events of the tokens without arguments (space, h, 3, ...), or nullopt.
std::optional<ScriptEvent> simple_token(const std::string& t) {
    using A = ScriptEvent::Action;
    static const std::pair<const char*, A> actions[] = {
        {"space", A::step},   {"backspace", A::step_back},
        {"home", A::home},    {"end", A::end},
        {"enter", A::enter},  {"g", A::go_to},
        {"p", A::play},       {"[", A::slower},
        {"]", A::faster},     {"h", A::help},
        {"s", A::screenshot}, {"f", A::fullscreen},
        {"c", A::theme},      {"y", A::flip},
        {"d", A::difference}, {"esc", A::quit}};
    for (const auto& [name, action] : actions)
        if (t == name) return action_event(action);
    if (t == "r") return key_event(Key::reset);
    if (t == "tab") return key_event(Key::next_mode);
    if (t == "+") return key_event(Key::plus);
    if (t == "-") return key_event(Key::minus);
    if (t == "left") return key_event(Key::left);
    if (t == "right") return key_event(Key::right);
    if (t == "up") return key_event(Key::up);
    if (t == "down") return key_event(Key::down);
    if (t == "tick") return tick_event(script_frame_s);
    return std::nullopt;
}

/// Parses "X,Y" or "X,Y,N": exactly `count` finite numbers between commas.
std::optional<std::vector<float>> parse_numbers(const std::string& s, size_t count) {
    std::vector<float> out;
    size_t at = 0;
    for (;;) {
        const size_t comma = s.find(',', at);
        const std::string n = s.substr(at, comma == std::string::npos ? s.npos : comma - at);
        char* end = nullptr;
        const double v = n.empty() ? NAN : std::strtod(n.c_str(), &end);
        if (n.empty() || end != n.c_str() + n.size() || !std::isfinite(v)) return std::nullopt;
        out.push_back(float(v));
        if (comma == std::string::npos) break;
        at = comma + 1;
    }
    if (out.size() != count) return std::nullopt;
    return out;
}

}  // namespace

std::vector<ScriptEvent> parse_script(const std::string& script) {
    return parse_script(script, "--script");
}

std::vector<ScriptEvent> parse_script(const std::string& script, const std::string& option) {
    std::vector<std::string> tokens;
    for (size_t i = 0; i < script.size();) {
        if (std::isspace(static_cast<unsigned char>(script[i]))) {
            ++i;
            continue;
        }
        size_t end = i;
        while (end < script.size() && !std::isspace(static_cast<unsigned char>(script[end]))) ++end;
        tokens.push_back(script.substr(i, end - i));
        i = end;
    }
    auto error = [&](size_t position, const std::string& token, const std::string& what) {
        return std::invalid_argument(option + ": token " + std::to_string(position) + " '" + token +
                                     "' " + what);
    };
    std::vector<ScriptEvent> events;
    for (size_t k = 0; k < tokens.size(); ++k) {
        const std::string& token = tokens[k];
        const size_t position = k + 1;
        std::string t = token;  // keys are matched case-insensitively ("Space", "ESC")
        std::transform(t.begin(), t.end(), t.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
        // The prepared state's words, each with its argument: view 2, step 14, method sphere
        // (or view:2, step:14, method:sphere as one word).
        if (const size_t colon = t.find(':');
            t == "view" || t == "step" || t == "method" ||
            (colon != std::string::npos &&
             (t.substr(0, colon) == "view" || t.substr(0, colon) == "step" ||
              t.substr(0, colon) == "method"))) {
            const std::string word = colon == std::string::npos ? t : t.substr(0, colon);
            std::string arg = colon == std::string::npos ? "" : t.substr(colon + 1);
            if (colon == std::string::npos && k + 1 < tokens.size()) arg = tokens[++k];
            std::transform(arg.begin(), arg.end(), arg.begin(),
                           [](unsigned char c) { return char(std::tolower(c)); });
            const bool number =
                !arg.empty() && arg.size() <= 7 &&
                std::all_of(arg.begin(), arg.end(), [](char c) { return c >= '0' && c <= '9'; });
            ScriptEvent e;
            if (word == "step") {
                if (!number)
                    throw error(position, token,
                                "needs a step number after it, as in 'step 14' (step 0 is the "
                                "state before the first step)");
                e = action_event(ScriptEvent::Action::go_step, std::stoi(arg));
            } else if (word == "view") {
                if (arg.empty() || (number && (std::stoi(arg) < 1 || std::stoi(arg) > 9)))
                    throw error(position, token,
                                "needs the view's number (its key, 1 to 9) or its name after it, "
                                "as in 'view 2'");
                e = action_event(ScriptEvent::Action::view, number ? std::stoi(arg) : 0);
                if (!number) e.name = arg;
            } else {
                if (arg.empty() || number)
                    throw error(position, token,
                                "needs the method's name after it, as in 'method sphere'");
                e = action_event(ScriptEvent::Action::method);
                e.name = arg;
            }
            events.push_back(e);
            continue;
        }
        if (auto e = simple_token(t)) {
            events.push_back(*e);
            continue;
        }
        if (t.size() <= 7 && std::all_of(t.begin(), t.end(), [](char c) {
                return c >= '0' && c <= '9';
            })) {  // a digit key, or a number's digit keys, one a frame (g 200 enter)
            for (char c : t) events.push_back(action_event(ScriptEvent::Action::digit, c - '0'));
            continue;
        }
        auto colon = t.find(':');
        const std::string name = t.substr(0, colon),
                          arg = colon == std::string::npos ? std::string() : t.substr(colon + 1);
        if (colon != std::string::npos && name == "wait") {
            char* stop = nullptr;
            long n = arg.empty() ? 0 : std::strtol(arg.c_str(), &stop, 10);
            if (arg.empty() || stop != arg.c_str() + arg.size() || n < 1 || n > max_wait_frames)
                throw error(position, token,
                            "needs a whole number of frames from 1 to " +
                                std::to_string(max_wait_frames) + ", as in wait:24 (one second)");
            events.insert(events.end(), size_t(n), tick_event(script_frame_s));
            continue;
        }
        if (colon != std::string::npos &&
            (name == "click" || name == "drag" || name == "release" || name == "move")) {
            auto at = parse_numbers(arg, 2);
            if (!at)
                throw error(position, token,
                            "needs a position in canvas pixels, as in " + name + ":320,180");
            const vec2 p((*at)[0], (*at)[1]);
            if (name == "move") {
                events.push_back(hover_event(p));
                continue;
            }
            auto kind = name == "click"  ? Input::Kind::click
                        : name == "drag" ? Input::Kind::drag
                                         : Input::Kind::release;
            events.push_back(mouse_event(kind, p));
            continue;
        }
        if (colon != std::string::npos && name == "wheel") {
            auto v = parse_numbers(arg, 3);
            if (!v || ((*v)[2] != 1 && (*v)[2] != -1))
                throw error(position, token,
                            "needs a position and +1 (zoom in) or -1 (out), as in wheel:320,180,1");
            ScriptEvent e = mouse_event(Input::Kind::wheel, vec2((*v)[0], (*v)[1]));
            e.input.wheel = int((*v)[2]);
            events.push_back(e);
            continue;
        }
        throw error(position, token,
                    std::string("is not an event; expected one of ") + expected_tokens);
    }
    return events;
}

std::string script_token(const ScriptEvent& e) {
    using A = ScriptEvent::Action;
    auto at = [](vec2 p) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g,%g", double(p.x), double(p.y));
        return std::string(buf);
    };
    if (e.action == A::digit) return std::to_string(e.digit);
    if (e.action == A::hover) return "move:" + at(e.input.mouse);
    if (e.action == A::input) switch (e.input.kind) {
        case Input::Kind::click: return "click:" + at(e.input.mouse);
        case Input::Kind::drag: return "drag:" + at(e.input.mouse);
        case Input::Kind::release: return "release:" + at(e.input.mouse);
        case Input::Kind::wheel:
            return "wheel:" + at(e.input.mouse) + (e.input.wheel > 0 ? ",1" : ",-1");
        default: break;
        }
    for (const char* name :
         {"space", "backspace", "home", "end",   "enter", "g",    "p",   "[", "]",
          "h",     "s",         "f",    "c",     "y",     "d",    "esc", "r", "tab",
          "+",     "-",         "left", "right", "up",    "down", "tick"}) {
        const ScriptEvent t = *simple_token(name);
        if (t.action == e.action && t.input.kind == e.input.kind && t.input.key == e.input.key)
            return name;
    }
    return "tick";
}

// ============================================================================================
// 2. The chrome: HUD, help overlay, timeline, code panel, inspector, banner
// ============================================================================================

const char* compare_name(Compare c) {
    switch (c) {
    case Compare::yours: return "yours";
    case Compare::reference: return "reference";
    case Compare::difference: return "difference";
    }
    return "?";
}

namespace {

const vec3 panel_colour{0.07f, 0.08f, 0.10f};
const vec3 text_colour{1.0f};
const vec3 key_colour{1.0f, 0.80f, 0.30f};      // amber: keys stand out from what they do
const vec3 heading_colour{0.55f, 0.78f, 1.0f};  // light blue section headings
const vec3 lit_colour{1.0f, 0.80f, 0.30f};      // the current line of the pseudo-code
const vec3 warning_colour{0.75f, 0.10f, 0.08f};

/// The theme of a canvas of this size: scale 1 at 1280x720, growing with the window.
Theme theme_for(ivec2 canvas, bool high_contrast) {
    Theme t;
    t.scale = std::max(1.0, std::min(canvas.x / 1280.0, canvas.y / 720.0));
    t.high_contrast = high_contrast;
    return t;
}

double bar_height(const Theme& t) { return std::round(t.body() * 1.7); }
double timeline_height(const Theme& t) { return std::round(t.body() * 2.2); }
double code_size(const Theme& t) { return std::max(18.0 * t.scale, t.body() * 0.86); }
constexpr double code_fraction = 0.34;  // of the window's width, when the view has code

/// Words of `text` in lines no wider than `width` at `size`.
std::vector<std::string> wrap(const Canvas& c, const std::string& text, double size, double width) {
    std::vector<std::string> lines;
    std::string line, word;
    auto flush_word = [&] {
        if (word.empty()) return;
        const std::string candidate = line.empty() ? word : line + " " + word;
        if (!line.empty() && c.text_width(candidate, size) > width) {
            lines.push_back(line);
            line = word;
        } else {
            line = candidate;
        }
        word.clear();
    };
    for (char ch : text) {
        if (ch == ' ') flush_word();
        else if (ch == '\n') flush_word(), lines.push_back(line), line.clear();
        else word += ch;
    }
    flush_word();
    if (!line.empty()) lines.push_back(line);
    return lines;
}

/// `text` shortened at a word to at most `width` at `size`, ending in "…" when shortened.
std::string elide(const Canvas& c, const std::string& text, double size, double width) {
    if (c.text_width(text, size) <= width) return text;
    std::string t = text;
    while (!t.empty()) {
        const size_t cut = t.find_last_of(' ');
        t = cut == std::string::npos ? std::string() : t.substr(0, cut);
        while (!t.empty() && (t.back() == ' ' || t.back() == '|')) t.pop_back();
        if (c.text_width(t + "…", size) <= width) return t + "…";
    }
    return "…";
}

/// The bar at the bottom: `left` (the lab's line, then the jobs and the status, between
/// "   |   ") and `right`, shrunk to fit; when even the smallest size is too wide, the lab's
/// own line gives way first (its words are also in the titles), then the end.
void draw_hud_bar(Canvas& canvas, const Theme& t, const std::string& left,
                  const std::string& right) {
    const double w = canvas.width(), h = canvas.height();
    const double margin = 14 * t.scale, gap = 40 * t.scale;
    const double bar_h = bar_height(t);
    canvas.fill_rect(vec2(0.0f, float(h - bar_h)), vec2(float(w), float(bar_h)), panel_colour,
                     t.high_contrast ? 1.0 : 0.92);
    TextBox bar(canvas, vec2(0.0f, float(h - bar_h)), vec2(float(w), float(bar_h)));
    auto room = [&](double s) {
        return w - 2 * margin - (right.empty() ? 0 : gap + canvas.text_width(right, s, true));
    };
    double size = t.body();
    if (canvas.text_width(left, size) > room(size))
        size = std::max(t.small(), size * room(size) / canvas.text_width(left, size));
    std::string shown = left;
    if (canvas.text_width(shown, size) > room(size)) {
        const std::string sep = "   |   ";
        const size_t first = left.find(sep);
        if (first != std::string::npos) {
            const std::string rest = left.substr(first);
            const double rest_w = canvas.text_width(rest, size);
            shown = elide(canvas, left.substr(0, first), size, room(size) - rest_w) + rest;
        }
        shown = elide(canvas, shown, size, room(size));
    }
    const float baseline = float(h - bar_h * 0.5 + size * 0.36);
    if (!shown.empty()) canvas.text(vec2(float(margin), baseline), shown, size, text_colour);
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

const std::vector<HelpRow> timeline_keys = {
    {"Space / Backspace", "next / previous step"},
    {"Home / End", "first / last step"},
    {"G, a number, Enter", "go to that step"},
    {"click / drag the bar", "scrub"},
    {"P", "play / pause"},
    {"[ / ]", "slower / faster"},
};
const std::vector<HelpRow> shared_keys = {
    {"Y", "yours <-> reference"},
    {"D", "difference"},
    {"R", "reset"},
    {"Tab", "next mode"},
    {"+ / -", "main parameter"},
    {"mouse", "inspect values"},
    {"C", "high contrast"},
    {"S", "screenshot"},
    {"F", "fullscreen"},
    {"H", "this help"},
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

void draw_help_with(Canvas& canvas, const Theme& theme, const std::string& title,
                    const std::vector<std::string>& lines) {
    std::vector<HelpSection> sections{{"Timeline (every stepper)", timeline_keys},
                                      {"Every lab", shared_keys}};
    if (!lines.empty()) {
        HelpSection lab{"This lab", {}};
        for (const auto& l : lines) lab.rows.push_back(split_help_line(l));
        sections.push_back(lab);
    }
    const double W = canvas.width(), H = canvas.height();
    const double avail_w = W * 0.96, avail_h = H - bar_height(theme) - H * 0.03;

    // The sections go into columns, each column's sections stacked: all side by side, the
    // first two stacked beside the rest, or all stacked, whichever fits at the largest size.
    const size_t n = sections.size();
    std::vector<std::vector<std::vector<size_t>>> arrangements;
    {
        std::vector<std::vector<size_t>> side, pair, stack(1);
        for (size_t i = 0; i < n; ++i) side.push_back({i}), stack[0].push_back(i);
        arrangements.push_back(side);
        if (n == 3) arrangements.push_back({{0, 1}, {2}});
        arrangements.push_back(stack);
    }
    struct Layout {
        double s = 0, pad = 0, row = 0, col_gap = 0, title_h = 0, w = 0, h = 0;
        std::vector<double> key_w, col_w;  // per section
        std::vector<std::vector<size_t>> columns;
    };
    auto layout = [&](double s, const std::vector<std::vector<size_t>>& columns) {
        Layout L{s, s * 1.0, s * 1.45, s * 1.8, s * 2.3, 0, 0, {}, {}, columns};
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
        const double title_w = canvas.text_width(title, s * 28 / 22, true) + s * 2 +
                               canvas.text_width("H close", s, true);
        double total_w = 0, total_h = 0;
        for (size_t c = 0; c < columns.size(); ++c) {
            double cw = 0, ch = 0;
            for (size_t k = 0; k < columns[c].size(); ++k) {
                const size_t i = columns[c][k];
                cw = std::max(cw, L.col_w[i]);
                ch += (sections[i].rows.size() + 1) * L.row + (k ? L.row * 0.5 : 0);
            }
            total_w += cw + (c ? L.col_gap : 0);
            total_h = std::max(total_h, ch);
        }
        L.w = 2 * L.pad + std::max(total_w, title_w);
        L.h = 2 * L.pad + L.title_h + total_h;
        return L;
    };
    auto fits = [&](const Layout& L) { return L.w <= avail_w && L.h <= avail_h; };
    // The largest size that fits, in any arrangement, never below the theme's small size.
    Layout L;
    bool found = false;
    for (double s = theme.body(); !found && s >= theme.small() - 1e-9;
         s = s > theme.small() ? std::max(theme.small(), s * 0.93) : 0) {
        for (const auto& arrangement : arrangements) {
            L = layout(s, arrangement);
            if (fits(L)) {
                found = true;
                break;
            }
        }
    }
    // Nothing fits at the theme's smallest size (high contrast's is larger): down to the
    // 18 px floor, then the arrangement that overflows least.
    for (double s = theme.small() * 0.95; !found && s >= 18 * theme.scale - 1e-9;
         s = s > 18 * theme.scale ? std::max(18 * theme.scale, s * 0.95) : 0) {
        for (const auto& arrangement : arrangements) {
            L = layout(s, arrangement);
            if (fits(L)) {
                found = true;
                break;
            }
        }
    }
    if (!found) {
        double best = 1e300;
        for (const auto& arrangement : arrangements) {
            Layout c = layout(18 * theme.scale, arrangement);
            const double over = std::max(c.w / avail_w, c.h / avail_h);
            if (over < best) best = over, L = c;
        }
    }
    const double s = L.s;

    const double x0 = std::max(0.0, std::round((W - L.w) / 2)),
                 y0 = std::max(0.0, std::round((avail_h - L.h) / 2));
    // Opaque: the picture under it would make the keys hard to read from the back row.
    canvas.fill_rect(vec2(float(x0), float(y0)), vec2(float(L.w), float(L.h)), panel_colour, 1.0);
    canvas.rect(vec2(float(x0), float(y0)), vec2(float(L.w), float(L.h)), heading_colour, 1.5);
    TextBox box(canvas, vec2(float(x0), float(y0)), vec2(float(L.w), float(L.h)));
    const double title_s = s * 28 / 22;
    canvas.text(vec2(float(x0 + L.pad), float(y0 + L.pad + title_s)), title, title_s, text_colour,
                Canvas::Align::left, true);
    canvas.text(vec2(float(x0 + L.w - L.pad), float(y0 + L.pad + title_s)), "H close", s,
                key_colour, Canvas::Align::right, true);

    double x = x0 + L.pad;
    for (const auto& column : L.columns) {
        double y = y0 + L.pad + L.title_h, cw = 0;
        for (size_t i : column) {
            const auto& sec = sections[i];
            cw = std::max(cw, L.col_w[i]);
            double cy = y + s;  // baseline of the heading
            canvas.text(vec2(float(x), float(cy)), sec.heading, s, heading_colour,
                        Canvas::Align::left, true);
            for (const auto& r : sec.rows) {
                cy += L.row;
                if (!r.key.empty())
                    canvas.text(vec2(float(x), float(cy)), r.key, s, key_colour,
                                Canvas::Align::left, true);
                canvas.text(vec2(float(x + (r.key.empty() ? 0 : L.key_w[i])), float(cy)), r.what, s,
                            text_colour);
            }
            y += (sec.rows.size() + 1.5) * L.row;
        }
        x += cw + L.col_gap;
    }
}

/// Where the window puts things this frame.
struct Layout {
    Stage stage;
    vec2 code_at{0.0f}, code_size{0.0f};          // the pseudo-code panel (size 0: none)
    vec2 timeline_at{0.0f}, timeline_size{0.0f};  // the timeline (size 0: none)
    double track_x0 = 0, track_x1 = 0;            // the scrub bar within the timeline
};

Layout layout_frame(const Canvas& canvas, const Theme& theme, const Steps& steps) {
    Layout L;
    const double W = canvas.width(), H = canvas.height();
    const double bottom = bar_height(theme);
    const bool timeline = steps.count > 0 || !steps.pending.empty();
    const double th = timeline ? timeline_height(theme) : 0;
    // The code panel's width is the window's, not its text's: the picture beside it keeps its
    // size from step to step (lines too long for it wrap, draw_code_panel).
    (void)canvas;
    const double code_w = steps.code.empty() ? 0 : std::round(code_fraction * W);
    L.stage.theme = theme;
    L.stage.at = vec2(0.0f);
    L.stage.size = vec2(float(W - code_w), float(std::max(1.0, H - bottom - th)));
    if (code_w > 0) {
        L.code_at = vec2(float(W - code_w), 0.0f);
        L.code_size = vec2(float(code_w), float(H - bottom - th));
    }
    if (timeline) {
        L.timeline_at = vec2(0.0f, float(H - bottom - th));
        L.timeline_size = vec2(float(W), float(th));
    }
    return L;
}

std::string step_text(const Steps& s) {
    return "step " + std::to_string(s.at) + " / " + std::to_string(s.count);
}

/// The timeline: "step 12 / 449", the scrub bar with its knob, and the play state.
void draw_timeline(Canvas& c, Layout& L, const Theme& t, const Steps& s, bool playing, double speed,
                   const std::string& typing) {
    const vec2 at = L.timeline_at, size = L.timeline_size;
    c.fill_rect(at, size, t.high_contrast ? vec3(0.0f) : vec3(0.16f, 0.18f, 0.22f), 1.0);
    TextBox box(c, at, size);
    const double body = t.body(), mid = at.y + size.y * 0.5, base = mid + body * 0.36;
    const double margin = 14 * t.scale;
    std::string left = !typing.empty()      ? "go to step: " + typing + "_  (Enter)"
                       : !s.pending.empty() ? s.pending
                                            : step_text(s);
    const double left_w =
        std::max(c.text_width(left, body, true), c.text_width("step 8888 / 8888", body, true));
    c.text(vec2(float(at.x + margin), float(base)), left, body,
           typing.empty() ? text_colour : key_colour, Canvas::Align::left, true);
    char rate[48];
    std::snprintf(rate, sizeof rate, "%s %g/s", playing ? "playing" : "P play", speed);
    const double right_w = c.text_width("playing 256/s", body, true);
    c.text(vec2(float(at.x + size.x - margin), float(base)), rate, body,
           playing ? key_colour : text_colour, Canvas::Align::right, true);
    L.track_x0 = at.x + margin * 2 + left_w;
    L.track_x1 = at.x + size.x - margin * 2 - right_w;
    if (L.track_x1 <= L.track_x0 + 10) return;
    const float h = float(std::max(6.0, body * 0.3));
    c.fill_rect(vec2(float(L.track_x0), float(mid - h / 2)),
                vec2(float(L.track_x1 - L.track_x0), h), vec3(0.45f), 1.0);
    if (s.count > 0) {
        const double x = L.track_x0 + (L.track_x1 - L.track_x0) * double(s.at) / s.count;
        c.fill_rect(vec2(float(L.track_x0), float(mid - h / 2)), vec2(float(x - L.track_x0), h),
                    key_colour, 1.0);
        c.disc(vec2(float(x), float(mid)), body * 0.5, vec3(1.0f));
        c.circle(vec2(float(x), float(mid)), body * 0.5, vec3(0.1f), 2 * t.scale);
    }
}

/// `line` of code in pieces no wider than `width`: broken at spaces, the pieces after the
/// first indented two more than the line's own indent.
std::vector<std::string> wrap_code(const Canvas& c, const std::string& line, double size,
                                   double width) {
    if (c.code_width(line, size) <= width) return {line};
    const size_t indent = std::min(line.find_first_not_of(' '), line.size());
    const std::string more(indent + 2, ' ');
    std::vector<std::string> out;
    std::string rest = line;
    while (c.code_width(rest, size) > width) {
        size_t cut = std::string::npos;
        for (size_t at = rest.find(' ', indent + 1); at != std::string::npos;
             at = rest.find(' ', at + 1)) {
            if (c.code_width(rest.substr(0, at), size) > width) break;
            cut = at;
        }
        if (cut == std::string::npos || cut <= more.size()) break;  // one long word: as it is
        out.push_back(rest.substr(0, cut));
        rest = more + rest.substr(rest.find_first_not_of(' ', cut));
    }
    out.push_back(rest);
    return out;
}

/// One method's block of the code panel, laid out (lines wrapped) at code size `cs`.
struct CodeBlock {
    std::string title, step;  ///< the step on the title's line, or on its own below it
    std::vector<std::pair<std::string, bool>> lines;  ///< wrapped, lit
    std::vector<std::string> values, description;
    double cs = 0, row = 0, height = 0;  ///< code size, row height, the block's height
    bool step_below = false;
};

CodeBlock layout_block(const Canvas& c, const Theme& t, const Steps& s, bool with_step, double cs,
                       double row_k, double width, bool describe, bool values) {
    CodeBlock b;
    b.cs = cs, b.row = cs * row_k;
    const double row = b.row;
    b.title = s.code_title;
    if (with_step)
        b.step = !s.pending.empty()      ? s.pending
                 : !s.step_label.empty() ? s.step_label
                                         : step_text(s);
    b.step_below =
        !b.step.empty() && c.text_width(b.title + "   " + b.step, t.small(), true) > width;
    b.height = t.body() * 1.25 + row * 0.4 + (b.step_below ? t.body() * 1.15 : 0);
    for (size_t i = 0; i < s.code.size(); ++i) {
        const bool lit = int(i) == s.line;
        for (const std::string& piece : wrap_code(c, "  " + s.code[i], cs, width))
            b.lines.push_back({piece, lit}), b.height += row;
    }
    // Values two to a row when they fit ("t = 1.25   d = 0.31"), one a row otherwise.
    std::string joined;
    for (const auto& [name, value] : s.values) {
        const std::string v = name + " = " + value;
        const std::string both = joined.empty() ? v : joined + "   " + v;
        if (!joined.empty() && c.code_width(both, cs) > width)
            b.values.push_back(joined), joined = v;
        else joined = both;
    }
    if (!joined.empty()) b.values.push_back(joined);
    if (!values) b.values.clear();
    std::vector<std::string> wrapped;
    for (const std::string& v : b.values)
        for (const std::string& piece : wrap_code(c, v, cs, width)) wrapped.push_back(piece);
    b.values = wrapped;
    if (!b.values.empty()) b.height += row * 0.3 + row * double(b.values.size());
    if (describe && !s.description.empty()) {
        b.description = wrap(c, s.description, t.small(), width);
        b.height += t.small() * 0.4 + t.small() * 1.4 * double(b.description.size());
    }
    return b;
}

/// The pseudo-code panel: the algorithm with the current line lit, the values of its
/// variables at this step, and what the step did; below it, the methods stepped beside it
/// (Steps::beside), each with its own step and lit line.
void draw_code_panel(Canvas& c, const Layout& L, const Theme& t, const Steps& s) {
    const vec2 at = L.code_at, size = L.code_size;
    const vec3 bg = t.high_contrast ? vec3(0.0f) : vec3(0.11f, 0.12f, 0.15f);
    c.fill_rect(at, size, bg, 1.0);
    const double pad = t.body() * 0.8, width = size.x - 2 * pad;
    std::vector<const Steps*> methods{&s};
    for (const Steps& b : s.beside) methods.push_back(&b);
    const bool several = methods.size() > 1;
    // The largest code size (down to the 18 px floor) at which every block fits: with the
    // descriptions, then without them, then with closer rows, then with only the first
    // method's values (the others keep their lit line and step).
    std::vector<CodeBlock> blocks;
    const double floor = 18.0 * t.scale;
    struct Try {
        bool describe;
        double row_k;
        bool all_values;
    };
    const Try tries[] = {
        {true, 1.45, true}, {false, 1.45, true}, {false, 1.25, true}, {false, 1.2, false}};
    for (const Try& k : tries) {
        for (double cs = code_size(t);; cs = std::max(floor, cs * 0.92)) {
            std::vector<CodeBlock> tried;
            double h = 2 * pad;
            for (const Steps* m : methods) {
                const bool values = k.all_values || m == methods.front();
                tried.push_back(
                    layout_block(c, t, *m, several, cs, k.row_k, width, k.describe, values));
                h += tried.back().height + (tried.size() > 1 ? pad : 0);
            }
            if (h <= size.y || (cs <= floor && &k == &tries[3])) blocks = tried;
            if (!blocks.empty() || cs <= floor) break;
        }
        if (!blocks.empty()) break;
    }
    cairo_save(c.cr());
    cairo_rectangle(c.cr(), at.x, at.y, size.x, size.y);
    cairo_clip(c.cr());
    TextBox box(c, at, size);
    double y = at.y + pad;
    for (const CodeBlock& b : blocks) {
        const double cs = b.cs, row = b.row;
        if (&b != &blocks.front()) {
            c.line(vec2(float(at.x + pad), float(y + pad * 0.3)),
                   vec2(float(at.x + size.x - pad), float(y + pad * 0.3)), vec3(0.45f), 1);
            y += pad;
        }
        const std::string title =
            b.step_below || b.step.empty() ? b.title : b.title + "   " + b.step;
        const double title_s = c.fit_size(title, t.body(), t.small(), width, true);
        c.text(vec2(float(at.x + pad), float(y + t.body())), title, title_s, heading_colour,
               Canvas::Align::left, true);
        if (b.step_below) {
            y += t.body() * 1.15;
            c.text(vec2(float(at.x + pad), float(y + t.body())), b.step,
                   c.fit_size(b.step, t.body(), t.small(), width, true), key_colour,
                   Canvas::Align::left, true);
        }
        y += t.body() * 1.25 + row * 0.4;
        for (const auto& [text, lit] : b.lines) {
            y += row;
            if (lit)
                c.fill_rect(vec2(float(at.x + pad * 0.4), float(y - cs * 1.05)),
                            vec2(float(size.x - pad * 0.8), float(row)), lit_colour, 1.0);
            std::string shown = text;
            if (lit && shown.size() >= 2 && shown[0] == ' ' && shown[1] == ' ') shown[0] = '>';
            c.code(vec2(float(at.x + pad), float(y)), shown, cs, lit ? vec3(0.05f) : vec3(0.92f),
                   lit);
        }
        if (!b.values.empty()) {
            y += row * 0.3;
            for (const std::string& v : b.values) {
                y += row;
                c.code(vec2(float(at.x + pad), float(y)), v, cs, key_colour);
            }
        }
        if (!b.description.empty()) {
            y += t.small() * 0.4;
            for (const auto& line : b.description) {
                y += t.small() * 1.4;
                c.text(vec2(float(at.x + pad), float(y)), line, t.small(), text_colour);
            }
        }
        y += row * 0.3;
    }
    cairo_restore(c.cr());
}

/// The inspector: a ring at the marker and the values in a box beside the cursor.
void draw_inspection(Canvas& c, const Theme& t, vec2 cursor, const Inspection& in,
                     const Stage& stage) {
    const double r = 9 * t.scale;
    c.circle(in.marker, r + 2 * t.scale, vec3(0.0f), 4 * t.scale);
    c.circle(in.marker, r, vec3(1.0f), 2 * t.scale);
    if (in.lines.empty()) return;
    const double s = t.small(), row = s * 1.35, pad = s * 0.5;
    double w = 0;
    for (const auto& l : in.lines) w = std::max(w, c.code_width(l, s));
    w += 2 * pad;
    const double h = row * in.lines.size() + pad;
    double x = cursor.x + 22 * t.scale, y = cursor.y + 22 * t.scale;
    if (x + w > stage.at.x + stage.size.x) x = cursor.x - 22 * t.scale - w;
    if (y + h > stage.at.y + stage.size.y) y = cursor.y - 22 * t.scale - h;
    x = std::max(double(stage.at.x), x), y = std::max(double(stage.at.y), y);
    c.fill_rect(vec2(float(x), float(y)), vec2(float(w), float(h)), panel_colour, 0.9);
    TextBox box(c, vec2(float(x), float(y)), vec2(float(w), float(h)));
    for (size_t i = 0; i < in.lines.size(); ++i)
        c.code(vec2(float(x + pad), float(y + row * (i + 1) - s * 0.2)), in.lines[i], s,
               text_colour);
}

/// A banner across the top of the stage: the student's code has not returned, or failed.
void draw_banner(Canvas& c, const Theme& t, const Stage& stage, const std::string& text) {
    const double s = t.body(), pad = s * 0.5;
    const auto lines = wrap(c, text, s, stage.size.x - 4 * pad);
    const double h = lines.size() * s * 1.4 + 2 * pad;
    c.fill_rect(stage.at, vec2(stage.size.x, float(h)), warning_colour, 0.95);
    TextBox box(c, stage.at, vec2(stage.size.x, float(h)));
    double y = stage.at.y + pad;
    for (const auto& l : lines) {
        y += s * 1.4;
        c.text(vec2(float(stage.at.x + 2 * pad), float(y - s * 0.3)), l, s, vec3(1.0f),
               Canvas::Align::left, true);
    }
}

std::string seconds_text(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, s < 10 ? "%.1f s" : "%.0f s", s);
    return buf;
}

/// The HUD's words for the running jobs ("rendering the heatmaps 45%, pass 2 of 3") and the
/// banner's, when the student's code has run long or was asked to stop and has not.
bool describe_jobs(std::string& hud, std::string& banner) {
    bool alarm = false;
    for (const JobStatus& j : job_statuses()) {
        if (!j.error.empty()) {
            banner = j.error;
            continue;
        }
        // Only the student's code, and only far longer than the engine's work on the same
        // input (JobStatus::alarm): the engine's own work, however heavy, is progress.
        if (!j.info.task.empty() && j.alarm()) {
            alarm = true;
            banner = "your code (" + j.info.task + ") has not returned for " +
                     seconds_text(j.student_s) + ": " + j.info.what +
                     (j.cancelled ? ". Look for a loop that never ends; Esc quits."
                                  : ". It is still running; keys work meanwhile.");
        }
        if (j.seconds < 0.15 && !j.cancelled) continue;  // quick work needs no words
        std::string line = j.info.what;
        if (j.fraction > 0) line += " " + std::to_string(int(j.fraction * 100)) + "%";
        if (j.passes > 1)
            line +=
                " (pass " + std::to_string(j.pass + 1) + " of " + std::to_string(j.passes) + ")";
        hud += (hud.empty() ? "" : "   |   ") + line;
    }
    return alarm;
}

}  // namespace

void draw_hud(Canvas& canvas, const std::string& hud) {
    draw_hud_bar(canvas, theme_for({canvas.width(), canvas.height()}, false), hud, "");
}

void draw_help(Canvas& canvas, const std::string& title, const std::vector<std::string>& lines) {
    draw_help_with(canvas, theme_for({canvas.width(), canvas.height()}, false), title, lines);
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
    ivec2 texture_size{0};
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
        if (!fit_texture({canvas.width(), canvas.height()})) return;
        SDL_UpdateTexture(texture, nullptr, cairo_image_surface_get_data(s),
                          cairo_image_surface_get_stride(s));
        SDL_SetRenderDrawColor(renderer, 0, 0, 0, 255);
        SDL_RenderClear(renderer);
        const SDL_Rect dest = letterbox(output_size(), {canvas.width(), canvas.height()});
        SDL_RenderCopy(renderer, texture, nullptr, &dest);
        SDL_RenderPresent(renderer);
    }

    /// A streaming texture of the canvas's size (recreated when the window was resized).
    bool fit_texture(ivec2 size) {
        if (texture && texture_size == size) return true;
        if (texture) SDL_DestroyTexture(texture);
        texture = SDL_CreateTexture(renderer, SDL_PIXELFORMAT_ARGB8888, SDL_TEXTUREACCESS_STREAMING,
                                    size.x, size.y);
        texture_size = size;
        return texture != nullptr;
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
    if (video->renderer) video->fit_texture({o.width, o.height});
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
    case SDLK_SPACE: return action_event(A::step);
    case SDLK_BACKSPACE: return action_event(A::step_back);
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
    if (sym >= SDLK_0 && sym <= SDLK_9) return action_event(A::digit, int(sym - SDLK_0));
    if (sym >= SDLK_KP_1 && sym <= SDLK_KP_9)
        return action_event(A::digit, int(sym - SDLK_KP_1) + 1);
    if (sym == SDLK_KP_0) return action_event(A::digit, 0);
    switch (sym) {
    case SDLK_HOME: return action_event(A::home);
    case SDLK_END: return action_event(A::end);
    case SDLK_RETURN:
    case SDLK_KP_ENTER: return action_event(A::enter);
    case SDLK_g: return action_event(A::go_to);
    case SDLK_p: return action_event(A::play);
    case SDLK_LEFTBRACKET: return action_event(A::slower);
    case SDLK_RIGHTBRACKET: return action_event(A::faster);
    case SDLK_c: return action_event(A::theme);
    case SDLK_y: return action_event(A::flip);
    case SDLK_d: return action_event(A::difference);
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

std::string pending_notice;  // notify(): shown by the next frame (window thread only)

constexpr double min_speed = 0.5, max_speed = 512;
constexpr double status_s = 2.5;  // how long a status line stays

/// The state of one run, whichever way events arrive and frames leave.
class Session {
public:
    Session(const WindowOptions& o, const Lab& lab, SdlVideo* video)
        : o_(o), lab_(lab), video_(video), canvas_(o.width, o.height) {}

    int frames() const { return frames_; }
    /// --record FILE.png: writes the animation of the frames drawn (kit/animation.hpp).
    void finish_recording() {
        if (!animation_) return;
        const int stored = animation_->finish();
        std::cout << "wrote " << o_.record_dir << " (animated PNG, " << stored << " frames)\n";
    }
    bool quit() const { return quit_; }
    const WindowOptions& options() const { return o_; }
    bool animating() const { return lab_.animating && lab_.animating(); }
    bool ticking() const { return playing_ || animating(); }
    double status_until() const { return status_until_; }
    ivec2 canvas_size() const { return {canvas_.width(), canvas_.height()}; }
    bool wants_hover() const { return bool(lab_.inspect); }

    /// When the next ticking frame is due: 60 a second when animating; when only playing, the
    /// moment the next step falls due (the picture changes only then), at most 60 a second.
    double next_frame_at(double last_frame_s) const {
        if (animating()) return last_frame_s + 1.0 / 60;
        return last_frame_s + std::max(1.0 / 60, std::max(0.0, 1.0 - play_due_) / speed_);
    }

    void resize(ivec2 size) {
        if (size == canvas_size() || size.x < 1 || size.y < 1) return;
        canvas_ = Canvas(size.x, size.y);
    }

    /// Acts on one event: the window's own keys here, everything else to the lab.
    void apply(const ScriptEvent& e) {
        using A = ScriptEvent::Action;
        // (what makes the state, for a restart's --replay: not the help, screenshots or hovers)
        if (e.action != A::help && e.action != A::screenshot && e.action != A::fullscreen &&
            e.action != A::quit && e.action != A::hover &&
            !(e.action == A::input && e.input.kind == Input::Kind::tick))
            history_.push_back(script_token(e));
        const Steps s = steps();
        const bool stepper = s.count > 0;
        switch (e.action) {
        case A::help: help_ = !help_; break;
        case A::screenshot: screenshot_due_ = true; break;
        case A::fullscreen:
            if (video_ && !video_->invisible()) {
                video_->toggle_fullscreen();
                say(video_->fullscreen ? "fullscreen (F to leave)" : "windowed");
            } else {
                say("fullscreen needs a display");
            }
            break;
        case A::quit: quit_ = true; break;
        case A::theme:
            high_contrast_ = !high_contrast_;
            say(high_contrast_ ? "high contrast (C to leave)" : "normal contrast");
            break;
        case A::flip:
            compare_ = compare_ == Compare::reference ? Compare::yours : Compare::reference;
            say(compare_ == Compare::yours ? "showing yours (Y: the reference)"
                                           : "showing the reference (Y: yours)");
            break;
        case A::difference:
            compare_ = compare_ == Compare::difference ? Compare::yours : Compare::difference;
            say(compare_ == Compare::difference ? "showing |yours - reference| (D: yours)"
                                                : "showing yours");
            break;
        case A::step:
        case A::step_back:
            if (!typing_.empty() && e.action == A::step_back) {
                typing_.pop_back();
                if (typing_.empty()) typing_ = " ";  // still typing, nothing typed
                break;
            }
            if (stepper) seek(s.at + (e.action == A::step ? 1 : -1));
            else if (!s.pending.empty()) say(s.pending);
            else send_key(e.action == A::step ? Key::step : Key::step_back);
            break;
        case A::home:
        case A::end:
            if (stepper) seek(e.action == A::home ? 0 : s.count);
            else say("this view has no steps");
            break;
        case A::go_to:
            if (!stepper) say("this view has no steps");
            else typing_ = typing_.empty() ? " " : "";  // " ": typing, nothing typed yet
            break;
        case A::digit:
            if (!typing_.empty()) {
                if (typing_ == " ") typing_.clear();
                if (typing_.size() < 7) typing_ += char('0' + e.digit);
            } else if (e.digit > 0) {
                send_key(Key::digit, e.digit);
            }
            break;
        case A::enter:
            if (!typing_.empty() && typing_ != " " && stepper) {
                const long n = std::stol(typing_);
                typing_.clear();
                if (n > s.count) say("there are " + std::to_string(s.count) + " steps");
                seek(int(std::min<long>(n, s.count)), n <= s.count);
            } else {
                typing_.clear();
            }
            break;
        case A::play:
            if (!stepper) {
                playing_ = false;
                say("this view has no steps to play");
                break;
            }
            playing_ = !playing_;
            play_due_ = 0;
            if (playing_ && s.at >= s.count) seek(0, false), say("playing from the start");
            break;
        case A::slower:
        case A::faster: {
            const double before = speed_;
            speed_ = std::clamp(speed_ * (e.action == A::faster ? 2.0 : 0.5), min_speed, max_speed);
            char buf[64];
            std::snprintf(buf, sizeof buf, "%s %g steps/s",
                          speed_ == before ? "play speed stays at" : "play speed", speed_);
            say(buf);
            break;
        }
        case A::hover:
            hover_ = e.input.mouse;
            has_hover_ = true;
            break;
        case A::view:
            if (lab_.set_view) lab_.set_view(view_number(e) - 1);
            else send_key(Key::digit, view_number(e));
            break;
        case A::go_step:
            if (!stepper)
                throw std::invalid_argument(
                    "step " + std::to_string(e.digit) + ": " +
                    (s.pending.empty() ? "this view has no steps (choose a view with steps first, "
                                         "as in 'view 2 step 14')"
                                       : "the steps are still being recorded (" + s.pending + ")"));
            if (e.digit > s.count)
                throw std::invalid_argument("step " + std::to_string(e.digit) +
                                            ": this view has steps 0 to " +
                                            std::to_string(s.count));
            seek(e.digit, false);
            break;
        case A::method: choose_method(e.name); break;
        case A::input: input(e.input); break;
        }
    }

    /// Lets dt_s pass: a tick (when animating, or `forced` by a scripted tick), then the steps
    /// play has due, all in one seek. Play stops at the last step, saying so.
    void advance(double dt_s, bool forced_tick) {
        clock_s_ += dt_s;
        if (animating() || forced_tick) {
            Input tick;
            tick.kind = Input::Kind::tick;
            tick.dt_s = dt_s;
            send(tick);
        }
        if (!playing_) return;
        play_due_ += dt_s * speed_;
        const int n = int(std::floor(play_due_ + 1e-9));
        if (n <= 0) return;
        play_due_ -= n;
        const Steps s = steps();
        if (s.count <= 0) return;
        if (s.at + n >= s.count) {
            seek(s.count, false);
            playing_ = false;
            say("end of the timeline: Home goes back to the start");
        } else {
            seek(s.at + n, false);
        }
    }

    /// Draws the frame (lab, chrome, help) and writes it when recording or asked for a
    /// screenshot.
    void draw_frame(bool record = true) {
        if (!pending_notice.empty()) say(pending_notice), pending_notice.clear();
        const Theme theme = theme_for(canvas_size(), high_contrast_);
        canvas_.clear(theme.background());
        const Steps s = steps();
        layout_ = layout_frame(canvas_, theme, s);
        layout_.stage.compare = compare_;
        const Stage& stage = layout_.stage;
        canvas_.set_ui_scale(theme.small() / 18);
        cairo_save(canvas_.cr());  // the lab draws on its stage only
        cairo_rectangle(canvas_.cr(), stage.at.x, stage.at.y, stage.size.x, stage.size.y);
        cairo_clip(canvas_.cr());
        std::optional<TextBox> stage_box(std::in_place, canvas_, stage.at, stage.size);
        std::string hud = lab_.draw(canvas_, stage);
        std::string banner;
        const bool alarm = describe_jobs(hud, banner);
        if (!follow_error_.empty()) banner = follow_error_ + (banner.empty() ? "" : "\n" + banner);
        if (!banner.empty()) draw_banner(canvas_, theme, stage, banner);
        if (alarm && text_check_on())  // the window check: no alarm with the solutions' code
            std::cerr << "alarm shown (frame " << frames_ << "): " << banner << std::endl;
        if (has_hover_ && lab_.inspect && stage.contains(hover_))
            if (auto in = lab_.inspect(hover_)) draw_inspection(canvas_, theme, hover_, *in, stage);
        stage_box.reset();
        cairo_restore(canvas_.cr());
        // The steps again, after the lab drew and inspected: what the code panel shows may
        // follow the mouse (Lab 06's tile), and must be this frame's, not the last one's.
        Steps now = steps();
        if (now.code.empty() != s.code.empty() || (now.count > 0) != (s.count > 0)) now = s;
        if (layout_.code_size.x > 0) draw_code_panel(canvas_, layout_, theme, now);
        if (layout_.timeline_size.x > 0)
            draw_timeline(canvas_, layout_, theme, now, playing_, speed_,
                          typing_ == " " ? std::string("") + " " : typing_);
        if (!status_.empty() && clock_s_ < status_until_)
            hud += (hud.empty() ? "" : "   |   ") + status_;
        draw_hud_bar(canvas_, theme, hud, std::string(compare_name(compare_)) + " (Y/D)   H help");
        if (help_) draw_help_with(canvas_, theme, o_.title, help_lines(now));
        if (text_check_on())  // the debug check of tests: every text stays in its box
            for (const std::string& line : take_clipped_texts())
                std::cerr << "clipped text (frame " << frames_
                          << (high_contrast_ ? ", high contrast" : "") << "): " << line
                          << std::endl;
        if (record && animation_) {
            animation_->add(canvas_);
        } else if (record && !o_.record_dir.empty()) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%04d.png", frames_);
            canvas_.write_png((fs::path(o_.record_dir) / name).string());
        }
        if (record) ++frames_;
        if (screenshot_due_ && record) {
            screenshot_due_ = false;
            try {  // a full disk or a folder that cannot be written: said, and the window goes on
                const std::string path = write_screenshot();
                std::cout << "wrote " << path << std::endl;
                say("saved " + path);
                screenshot_path_ = path;
            } catch (const std::exception& e) {
                std::cerr << "screenshot not saved: " << e.what() << std::endl;
                say(std::string("screenshot not saved: ") + e.what());
            }
        }
    }

    void present() {
        if (video_) video_->present(canvas_);
    }

    double clock_s() const { return clock_s_; }
    void set_clock(double s) { clock_s_ = s; }
    /// The events so far, in the script's words (a restart replays them).
    std::string history() const {
        std::string out;
        for (const std::string& t : history_) out += (out.empty() ? "" : " ") + t;
        return out;
    }
    /// A followed file's change that could not be taken (shown as a banner until the next).
    void set_follow_error(const std::string& text) { follow_error_ = text; }
    bool steps_pending() const { return !steps().pending.empty(); }
    const Canvas& canvas() const { return canvas_; }
    /// The screenshot S wrote in the last frame (then forgotten), or "".
    std::string take_screenshot() { return std::exchange(screenshot_path_, std::string()); }

private:
    Steps steps() const { return lab_.steps ? lab_.steps() : Steps{}; }

    void say(const std::string& what) {
        status_ = what;
        status_until_ = clock_s_ + status_s;
    }

    /// Goes to step n, clamped to the timeline; says so when a key asked for more.
    void seek(int n, bool announce = true) {
        const Steps s = steps();
        if (s.count <= 0 || !lab_.seek) return;
        const int to = std::clamp(n, 0, s.count);
        if (announce && to != n)
            say(to == 0 ? "at the first step"
                        : "at the last step (" + std::to_string(s.count) + ")");
        if (to != s.at) lab_.seek(to);
    }

    std::vector<std::string> help_lines(const Steps& s) const {
        std::vector<std::string> lines = o_.help;
        if (!s.unit.empty()) lines.push_back("one step here  " + s.unit);
        return lines;
    }

    /// The digit key of `view N` or `view NAME`; throws naming the lab's views.
    int view_number(const ScriptEvent& e) const {
        const auto& views = lab_.views;
        std::string list;
        for (size_t i = 0; i < views.size(); ++i)
            list += (i ? ", " : "") + std::to_string(i + 1) + " " + views[i];
        if (e.name.empty()) {
            if (!views.empty() && e.digit > int(views.size()))
                throw std::invalid_argument("view " + std::to_string(e.digit) + ": this lab has " +
                                            std::to_string(views.size()) + " views: " + list);
            return e.digit;
        }
        for (size_t i = 0; i < views.size(); ++i) {
            std::string v = views[i];
            std::transform(v.begin(), v.end(), v.begin(),
                           [](unsigned char c) { return char(std::tolower(c)); });
            if (v == e.name || v.rfind(e.name, 0) == 0) return int(i) + 1;
        }
        throw std::invalid_argument("view '" + e.name + "': " +
                                    (views.empty()
                                         ? std::string("this lab's views have numbers only")
                                         : "this lab's views are " + list));
    }

    /// Shows the lab's method `name` (or the only one it starts); throws naming them.
    void choose_method(const std::string& name) {
        const auto& methods = lab_.methods;
        std::string list;
        int want = -1;
        for (size_t i = 0; i < methods.size(); ++i) {
            list += (i ? ", " : "") + methods[i];
            std::string m = methods[i];
            std::transform(m.begin(), m.end(), m.begin(),
                           [](unsigned char c) { return char(std::tolower(c)); });
            if (want < 0 && (m == name || m.rfind(name, 0) == 0)) want = int(i);
        }
        if (methods.empty() || !lab_.set_method)
            throw std::invalid_argument("method '" + name +
                                        "': this lab has no methods to choose (Tab changes its "
                                        "mode)");
        if (want < 0)
            throw std::invalid_argument("method '" + name + "': this lab's methods are " + list);
        lab_.set_method(want);
    }

    bool on_timeline(vec2 p) const {
        const vec2 a = layout_.timeline_at, z = layout_.timeline_size;
        return z.x > 0 && p.x >= a.x && p.y >= a.y && p.x < a.x + z.x && p.y < a.y + z.y;
    }

    void scrub_to(vec2 p) {
        const Steps s = steps();
        if (s.count <= 0 || layout_.track_x1 <= layout_.track_x0) return;
        const double f = (p.x - layout_.track_x0) / (layout_.track_x1 - layout_.track_x0);
        seek(int(std::lround(std::clamp(f, 0.0, 1.0) * s.count)), false);
    }

    void input(const Input& in) {
        if (in.kind == Input::Kind::click && on_timeline(in.mouse)) {
            scrubbing_ = true;
            scrub_to(in.mouse);
            return;
        }
        if (scrubbing_ && (in.kind == Input::Kind::drag || in.kind == Input::Kind::release)) {
            scrub_to(in.mouse);
            if (in.kind == Input::Kind::release) scrubbing_ = false;
            return;
        }
        if (in.kind == Input::Kind::click || in.kind == Input::Kind::drag ||
            in.kind == Input::Kind::release || in.kind == Input::Kind::wheel) {
            hover_ = in.mouse;
            has_hover_ = true;
        }
        if (in.kind == Input::Kind::key) typing_.clear();
        send(in);
    }

    void send_key(Key k, int digit = 0) {
        Input in;
        in.kind = Input::Kind::key;
        in.key = k;
        in.digit = digit;
        send(in);
    }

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
    Layout layout_;
    int frames_ = 0;
    std::unique_ptr<AnimationWriter> animation_ =
        records_animation(o_.record_dir)
            ? std::make_unique<AnimationWriter>(o_.record_dir, script_frame_s)
            : nullptr;
    bool help_ = false, playing_ = false, quit_ = false, screenshot_due_ = false;
    bool high_contrast_ = false, scrubbing_ = false, has_hover_ = false;
    Compare compare_ = Compare::yours;
    vec2 hover_{0.0f};
    std::string typing_;  // the step number being typed after G (" ": none typed yet)
    double clock_s_ = 0, play_due_ = 0, speed_ = play_steps_per_s;
    std::string status_;
    double status_until_ = -1;
    std::string screenshot_path_;
    std::vector<std::string> history_;  // the events so far, as script tokens (history())
    std::string follow_error_;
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

/// A scripted event's name, for the latency table.
std::string event_name(const ScriptEvent& e) {
    using A = ScriptEvent::Action;
    switch (e.action) {
    case A::input:
        switch (e.input.kind) {
        case Input::Kind::key: return "key " + std::to_string(int(e.input.key));
        case Input::Kind::click: return "click";
        case Input::Kind::drag: return "drag";
        case Input::Kind::release: return "release";
        case Input::Kind::wheel: return "wheel";
        case Input::Kind::tick: return "tick";
        }
        break;
    case A::digit: return std::to_string(e.digit);
    case A::step: return "space";
    case A::step_back: return "backspace";
    case A::hover: return "move";
    case A::view: return "view " + (e.name.empty() ? std::to_string(e.digit) : e.name);
    case A::go_step: return "step " + std::to_string(e.digit);
    case A::method: return "method " + e.name;
    default: break;
    }
    static const char* names[] = {"input", "h",     "s",         "f",    "esc", "c", "y",
                                  "d",     "space", "backspace", "home", "end", "g", "digit",
                                  "enter", "p",     "[",         "]",    "move"};
    return names[int(e.action)];
}

struct Latency {
    std::string event;
    double answered_ms, first_ms, final_ms;
    bool work;  // the event started background work
};

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void print_latency(const std::vector<Latency>& rows) {
    std::printf("latency: %-10s %12s %14s %14s\n", "event", "answered ms", "first pic. ms",
                "final pic. ms");
    std::vector<double> answered, first, final_;
    for (const auto& r : rows) {
        std::printf("latency: %-10s %12.1f %14.1f %14.1f%s\n", r.event.c_str(), r.answered_ms,
                    r.first_ms, r.final_ms, r.work ? "" : "   (no background work)");
        answered.push_back(r.answered_ms);
        first.push_back(r.first_ms), final_.push_back(r.final_ms);
    }
    if (rows.empty()) return;
    auto max = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
    std::printf("latency summary (%zu events): answered median %.1f ms, max %.1f ms; first picture "
                "median %.1f ms, max %.1f ms; final picture median %.1f ms, max %.1f ms\n",
                rows.size(), median(answered), max(answered), median(first), max(first),
                median(final_), max(final_));
}

/// The longest a scripted frame waits for its background work (a student's endless loop must
/// not hang a recorded run forever).
constexpr double script_work_timeout_s = 120;

/// The lab asks for its pictures while it draws: draw (unrecorded) until nothing more is
/// wanted, waiting for the work each frame asked for.
void settle(Session& session) {
    for (int round = 0; round < 16; ++round) {
        if (jobs_idle()) return;
        if (!wait_for_jobs(script_work_timeout_s)) {
            std::cerr << "note: background work still running after " << script_work_timeout_s
                      << " s; recording the frame as it is\n";
            return;
        }
        session.draw_frame(false);
    }
}

/// --start: each event of the prepared state gets its unrecorded frame and the work it asked
/// for, so the first frame shown (or recorded) is the state the lecture begins at.
void play_start(Session& session, const std::vector<ScriptEvent>& events) {
    if (events.empty()) return;
    session.draw_frame(false);
    settle(session);
    for (const auto& e : events) {
        const bool tick_frame =
            e.action == ScriptEvent::Action::input && e.input.kind == Input::Kind::tick;
        if (!tick_frame) session.apply(e);
        session.advance(script_frame_s, tick_frame);
        session.draw_frame(false);
        settle(session);
    }
}

int run_script(Session& session, const std::vector<ScriptEvent>& events, SdlVideo* video,
               bool latency) {
    // On a screen nobody records, play the script at its own pace so it can be watched.
    const bool paced = video && !video->invisible();
    auto next = Clock::now();
    using ms = std::chrono::duration<double, std::milli>;
    std::vector<Latency> rows;
    auto settle = [&] { kit::settle(session); };
    session.draw_frame(false);  // frame 0: the state before the first event, once settled
    settle();
    session.draw_frame();
    session.present();
    for (const auto& e : events) {
        if (video && pump_for_quit()) break;
        // A tick frame's input is the tick that advance() sends, so the lab gets one, not two.
        const bool tick_frame =
            e.action == ScriptEvent::Action::input && e.input.kind == Input::Kind::tick;
        const auto t0 = Clock::now();
        const long published = results_published();
        if (!tick_frame) session.apply(e);
        if (session.quit()) break;
        session.advance(script_frame_s, tick_frame);
        session.draw_frame(false);  // the frame the event gets at once; it asks for the work
        const auto answered = Clock::now();
        const bool work = !jobs_idle() || results_published() > published;
        if (latency && !tick_frame && work) wait_for_result(published, script_work_timeout_s);
        const auto first = Clock::now();
        settle();
        const auto final_ = Clock::now();
        if (latency && !tick_frame)
            rows.push_back({event_name(e), ms(answered - t0).count(),
                            ms((work ? first : answered) - t0).count(),
                            ms((work ? final_ : answered) - t0).count(), work});
        session.draw_frame();
        session.present();
        if (paced) {
            next += std::chrono::microseconds(long(script_frame_s * 1e6));
            std::this_thread::sleep_until(next);
        }
    }
    if (latency) print_latency(rows);
    return session.frames();
}

/// Where the interactive loop's input comes from and its frames go: the SDL window, or the
/// browser tabs of --serve (section 5).
class Screen {
public:
    virtual ~Screen() = default;
    /// What one wait brought: events for the session, and whether to draw or show again.
    struct Arrivals {
        std::vector<ScriptEvent> events;
        bool redraw = false, present_again = false;
    };
    /// Waits up to `wait_s` for input (or a result of background work: redraw).
    virtual Arrivals wait(Session& session, double wait_s) = 0;
    /// Shows the frame just drawn; `settled`: no background work is left for it.
    virtual void show(Session& session, bool settled) = 0;
};

/// The interactive loop: sleeps until an event, a result of background work, the next play
/// step or the end of a status line; draws only when something changed.
int run_interactive(Session& session, Screen& screen) {
    using namespace std::chrono;
    const auto start = Clock::now();
    auto seconds = [&] { return duration<double>(Clock::now() - start).count(); };
    double last_frame = seconds(), cleared_status_until = session.status_until(), last_progress = 0;
    bool settled = false;
    auto draw = [&] {
        const long published = results_published();
        session.draw_frame();
        settled = jobs_idle() && results_published() == published && !session.ticking();
        screen.show(session, settled);
    };

    // --replay: the events of the window a restart replaced, before the first frame. A stepper
    // whose steps are still being computed (Lab 02 records its rays) is given time first.
    if (!session.options().replay.empty())
        for (const ScriptEvent& e : parse_script(session.options().replay)) {
            for (int k = 0; k < 100 && session.steps_pending(); ++k) wait_for_jobs(0.05);
            session.apply(e);
        }
    FileFollower follow(session.options().follow);
    double next_look = 0;

    draw();
    while (!session.quit()) {
        double now = seconds();
        const bool working = !jobs_idle();
        double wait_s = 5.0;  // idle: nothing to draw until an event arrives
        if (!follow.empty()) wait_s = std::min(wait_s, std::max(0.0, next_look - now));
        if (session.ticking()) wait_s = std::max(0.0, session.next_frame_at(last_frame) - now);
        if (working) wait_s = std::min(wait_s, std::max(0.0, last_progress + 0.2 - now));
        if (session.status_until() > now) wait_s = std::min(wait_s, session.status_until() - now);
        Screen::Arrivals got = screen.wait(session, wait_s);
        bool redraw = got.redraw;

        now = seconds();
        if (!got.events.empty()) redraw = true;
        const bool was_ticking = session.ticking();
        for (const auto& e : got.events) {
            session.apply(e);
            if (session.quit()) return session.frames();
        }
        const bool frame_due = session.ticking() && now >= session.next_frame_at(last_frame) - 1e-4;
        if (frame_due || redraw) {
            // Time passes for ticks and play only on ticking frames, from the frame where
            // ticking began; dt is capped so a stalled window does not release a burst.
            const double dt = was_ticking ? std::min(now - last_frame, 0.25) : 0.0;
            if (session.ticking()) session.advance(dt, false);
            session.set_clock(now);
            last_frame = now;
            redraw = true;
        } else {
            session.set_clock(now);
        }
        if (working && now >= last_progress + 0.2) redraw = true, last_progress = now;
        if (!working && !jobs_idle()) last_progress = now;
        // A followed file changed: take it (run again, as it is now, with this state), or say
        // why not and keep what is shown.
        if (!follow.empty() && now >= next_look) {
            next_look = now + 0.25;
            if (!follow.changed().empty()) {
                const WindowOptions& o = session.options();
                std::string why = o.check_follow ? o.check_follow() : "";
                if (why.empty()) {
                    const ivec2 size = max(session.canvas_size(), ivec2(320, 180));
                    std::cout.flush();
                    why = restart_program({"--replay", session.history(), "--window",
                                           std::to_string(size.x) + "x" + std::to_string(size.y)});
                }
                session.set_follow_error(why);
                redraw = true;
            }
        }
        // The status line ("saved screenshot_00.png") disappears by itself.
        if (session.status_until() != cleared_status_until && now >= session.status_until()) {
            cleared_status_until = session.status_until();
            redraw = true;
        }
        if (redraw) draw();
        else if (got.present_again) screen.show(session, settled);
    }
    return session.frames();
}

/// After the loop: stop the background work. Work that does not return within 0.4 s (the
/// student's code in an endless loop) is left behind: the process ends here, so quitting
/// never waits for it.
void finish_jobs(std::unique_ptr<SdlVideo>& video) {
    set_job_wake(nullptr);
    cancel_all_jobs();
    if (wait_for_jobs(0.4)) return;
    std::string who;
    for (const JobStatus& j : job_statuses())
        if (!j.info.task.empty()) who = " (" + j.info.task + ")";
    std::cerr << "note: your code" << who
              << " was still running when the window closed; quit without waiting for it\n";
    video.reset();
    std::cout.flush();
    std::fflush(nullptr);
    std::_Exit(0);
}

}  // namespace

// ============================================================================================
// 5. The screens
// ============================================================================================

namespace {

/// The SDL window: its events become the session's, its frames go to the texture.
class SdlScreen : public Screen {
public:
    SdlScreen(Session& session, SdlVideo& video) : video_(video) {
        wake_event_ = SDL_RegisterEvents(1);
        if (wake_event_ != Uint32(-1))
            set_job_wake([e = wake_event_] {
                SDL_Event ev{};
                ev.type = e;
                SDL_PushEvent(&ev);  // thread-safe: wakes SDL_WaitEventTimeout below
            });
        session.resize(video.output_size());
    }
    ~SdlScreen() override { set_job_wake(nullptr); }

    Arrivals wait(Session& session, double wait_s) override {
        Arrivals out;
        SDL_Event ev;
        bool got = SDL_WaitEventTimeout(&ev, std::max(1, int(std::ceil(wait_s * 1000)))) != 0;
        std::optional<ScriptEvent> pending_motion;  // many motion events a frame: keep the last
        const ivec2 canvas = session.canvas_size();
        auto mouse_at = [&](int x, int y) {
            const vec2 p = canvas_from_window(vec2(float(x), float(y)), video_.window_size(),
                                              video_.output_size(), canvas);
            return clamp(p, vec2(0.0f), vec2(canvas) - vec2(1.0f));
        };
        auto flush_motion = [&] {
            if (pending_motion) out.events.push_back(*pending_motion);
            pending_motion.reset();
        };
        auto push = [&](const ScriptEvent& e) { flush_motion(), out.events.push_back(e); };
        while (got) {
            if (ev.type == wake_event_) out.redraw = true;
            switch (ev.type) {
            case SDL_QUIT: push(action_event(ScriptEvent::Action::quit)); break;
            case SDL_KEYDOWN:
                if (auto e = event_from_key(ev.key)) push(*e);
                break;
            case SDL_MOUSEBUTTONDOWN:
                if (ev.button.button == SDL_BUTTON_LEFT) {
                    push(mouse_event(Input::Kind::click, mouse_at(ev.button.x, ev.button.y)));
                    dragging_ = true;
                }
                break;
            case SDL_MOUSEMOTION: {
                const vec2 p = mouse_at(ev.motion.x, ev.motion.y);
                if (dragging_ && (ev.motion.state & SDL_BUTTON_LMASK))
                    pending_motion = mouse_event(Input::Kind::drag, p);
                else if (session.wants_hover()) pending_motion = hover_event(p);
                break;
            }
            case SDL_MOUSEBUTTONUP:
                if (ev.button.button == SDL_BUTTON_LEFT && dragging_) {
                    push(mouse_event(Input::Kind::release, mouse_at(ev.button.x, ev.button.y)));
                    dragging_ = false;
                }
                break;
            case SDL_MOUSEWHEEL:
                if (ev.wheel.y != 0) {
                    int x = 0, y = 0;
                    SDL_GetMouseState(&x, &y);
                    ScriptEvent e = mouse_event(Input::Kind::wheel, mouse_at(x, y));
                    e.input.wheel =
                        (ev.wheel.y > 0) != (ev.wheel.direction == SDL_MOUSEWHEEL_FLIPPED) ? 1 : -1;
                    push(e);
                }
                break;
            case SDL_WINDOWEVENT:
                if (ev.window.event == SDL_WINDOWEVENT_SIZE_CHANGED) {
                    session.resize(video_.output_size());  // the layout fills the new size
                    out.redraw = true;
                } else if (ev.window.event == SDL_WINDOWEVENT_EXPOSED) {
                    out.present_again = true;
                }
                break;
            default: break;
            }
            got = SDL_PollEvent(&ev) != 0;
        }
        flush_motion();
        return out;
    }

    void show(Session& session, bool) override { video_.present(session.canvas()); }

private:
    SdlVideo& video_;
    Uint32 wake_event_ = Uint32(-1);
    bool dragging_ = false;
};

volatile std::sig_atomic_t interrupted = 0;  // Ctrl-C (or SIGTERM) during --serve

/// The browser tabs of --serve: the controlling tab's keys and mouse arrive as --script tokens
/// (parse_script makes them events, as for a script), its size as a resize; every frame goes
/// to every tab, and S's screenshot is downloaded by the controlling one.
class BrowserScreen : public Screen {
public:
    explicit BrowserScreen(Server& server) : server_(server) {
        interrupted = 0;
        old_int_ = std::signal(SIGINT, [](int) { interrupted = 1; });
        old_term_ = std::signal(SIGTERM, [](int) { interrupted = 1; });
        set_job_wake([&server] { server.wake(); });
    }
    ~BrowserScreen() override {
        set_job_wake(nullptr);
        std::signal(SIGINT, old_int_);
        std::signal(SIGTERM, old_term_);
    }

    Arrivals wait(Session& session, double wait_s) override {
        Arrivals out;
        bool woken = false;
        // Ctrl-C sets a flag, which a signal handler cannot signal to a condition variable:
        // waits are cut into tenths of a second to see it.
        for (const ServeMessage& m : server_.wait(std::min(wait_s, 0.1), &woken)) {
            if (m.kind == ServeMessage::Kind::size) {
                const ivec2 size = clamp(m.size, ivec2(320, 180), ivec2(7680, 4320));
                if (size != session.canvas_size()) session.resize(size), out.redraw = true;
                continue;
            }
            std::vector<ScriptEvent> events;
            try {
                events = parse_script(m.token);
            } catch (const std::invalid_argument&) {
                continue;  // a token this kit does not know (a newer page): nothing to do
            }
            for (ScriptEvent& e : events) {
                if (e.action == ScriptEvent::Action::fullscreen) continue;  // the page's own
                e.input.shift = m.shift;
                out.events.push_back(e);
            }
            seq_ = std::max(seq_, m.seq);
        }
        if (woken) out.redraw = true;
        if (interrupted) out.events.push_back(action_event(ScriptEvent::Action::quit));
        return out;
    }

    void show(Session& session, bool settled) override {
        cairo_surface_t* s = cairo_get_target(session.canvas().cr());
        cairo_surface_flush(s);
        server_.send_frame({session.frames(), seq_, settled}, cairo_image_surface_get_data(s),
                           cairo_image_surface_get_width(s), cairo_image_surface_get_height(s),
                           cairo_image_surface_get_stride(s));
        const std::string shot = session.take_screenshot();
        if (shot.empty()) return;
        std::ifstream in(shot, std::ios::binary);
        const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                               std::istreambuf_iterator<char>());
        server_.send_download(fs::path(shot).filename().string(), bytes);
    }

private:
    Server& server_;
    long seq_ = 0;  // the last input of the page that the session has applied
    void (*old_int_)(int) = nullptr;
    void (*old_term_)(int) = nullptr;
};

/// --serve: the window in browser tabs, with no SDL at all.
int run_served(const WindowOptions& options, const Lab& lab) {
    if (!options.script.empty())
        throw std::invalid_argument("--serve shows the window in a browser and --script replays "
                                    "keys without one: give one of them");
    int frames = 0;
    {
        Server server(parse_serve_address(options.serve), options.title);
        std::cout << options.title << ": the window is served at\n\n    " << server.url()
                  << "\n\nOpen it in a browser (only with its token). Esc in the page, or Ctrl-C "
                     "here, ends the program."
                  << std::endl;
        Session session(options, lab, nullptr);
        BrowserScreen screen(server);
        play_start(session, parse_script(options.start, "--start"));
        frames = run_interactive(session, screen);
    }  // the server tells the tabs, closes them and joins its threads
    std::unique_ptr<SdlVideo> no_video;
    finish_jobs(no_video);
    return frames;
}

}  // namespace

void notify(const std::string& message) { pending_notice = message; }

int run_window(const WindowOptions& options, const Lab& lab) {
    if (!lab.draw) throw std::invalid_argument("run_window: Lab::draw is empty");
    if (options.width <= 0 || options.height <= 0)
        throw std::invalid_argument("run_window: window size " + std::to_string(options.width) +
                                    "x" + std::to_string(options.height) + " is not positive");
    if (!options.serve.empty()) return run_served(options, lab);
    const bool scripted = !options.script.empty();
    std::vector<ScriptEvent> events;
    if (scripted) events = parse_script(options.script);  // bad scripts fail before any window
    const std::vector<ScriptEvent> start = parse_script(options.start, "--start");
    if (!options.record_dir.empty()) {
        std::error_code ec;
        const fs::path dir = records_animation(options.record_dir)
                                 ? fs::path(options.record_dir).parent_path()
                                 : fs::path(options.record_dir);
        if (!dir.empty()) fs::create_directories(dir, ec);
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

    int frames = 0;
    {
        Session session(options, lab, video.get());
        if (scripted) {
            play_start(session, start);
            frames = run_script(session, events, video.get(), options.latency);
            session.finish_recording();
        } else {
            SdlScreen screen(session, *video);
            play_start(session, start);
            frames = run_interactive(session, screen);
        }
        if (options.latency) {  // the banner's margin (JobStatus::alarm), measured
            const auto [ratio, what] = worst_student_ratio();
            if (ratio > 0)
                std::printf("alarm margin: your code took at most %.1f times the engine's work on "
                            "the same input (%s); the banner waits for %.0f times\n",
                            ratio, what.c_str(), alarm_ratio);
        }
    }
    finish_jobs(video);
    return frames;
}

}  // namespace kit
