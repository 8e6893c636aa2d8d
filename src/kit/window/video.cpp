// The window's SDL side: opening the video, showing a canvas letterboxed, and SDL's keys as the
// window's events.
#include "kit/window/video.hpp"

#include "kit/window/script.hpp"

#include <algorithm>
#include <cmath>

namespace kit {

namespace window_detail {

SDL_Rect letterbox(ivec2 output, ivec2 canvas) {
    const double scale = std::min(double(output.x) / canvas.x, double(output.y) / canvas.y);
    const int w = std::max(1, int(std::lround(canvas.x * scale)));
    const int h = std::max(1, int(std::lround(canvas.y * scale)));
    return SDL_Rect{(output.x - w) / 2, (output.y - h) / 2, w, h};
}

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

}  // namespace window_detail

using window_detail::letterbox;

vec2 canvas_from_window(vec2 p, ivec2 window, ivec2 output, ivec2 canvas) {
    const vec2 in_output = p * vec2(output) / vec2(max(window, ivec2(1)));
    const SDL_Rect d = letterbox(output, canvas);
    return (in_output - vec2(float(d.x), float(d.y))) * vec2(canvas) / vec2(float(d.w), float(d.h));
}

}  // namespace kit
