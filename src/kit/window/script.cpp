// The window's scripts: --script, --start and --replay words into events, and events back
// into words (the browser's keys arrive as these words too).
#include "kit/window/script.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace kit {

using namespace window_detail;

namespace {

constexpr const char* expected_tokens =
    "space backspace home end enter g p [ ] r tab + - h s f c y d esc left right up down 0..9 "
    "(or a number: its digits) "
    "tick wait:N click:X,Y drag:X,Y release:X,Y move:X,Y wheel:X,Y,N, "
    "or a prepared state: view N, step N, method NAME";
constexpr long max_wait_frames = 100000;  // wait:N beyond an hour of frames is a typo

}  // namespace

namespace window_detail {

ScriptEvent key_event(Key key, int digit) {
    ScriptEvent e;
    e.input.kind = Input::Kind::key;
    e.input.key = key;
    e.input.digit = digit;
    return e;
}

ScriptEvent action_event(ScriptEvent::Action action, int digit) {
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

}  // namespace window_detail

namespace {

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

}  // namespace kit
