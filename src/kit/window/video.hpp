// The window's SDL side, internal to the window: the video of one run (RAII: SDL_Quit on every
// path), the canvas shown letterboxed, and SDL's keys as the window's events.
#pragma once

#include "kit/canvas.hpp"
#include "kit/window.hpp"

#include <SDL.h>
#include <cairo.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>

namespace kit::window_detail {

/// Where the canvas goes in the renderer output: centred, aspect kept, in output pixels.
SDL_Rect letterbox(ivec2 output, ivec2 canvas);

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
std::unique_ptr<SdlVideo> open_video(const WindowOptions& o, std::string& error);

/// The key's event, or nullopt for keys the window ignores (modifiers, repeats of toggles).
std::optional<ScriptEvent> event_from_key(const SDL_KeyboardEvent& k);

}  // namespace kit::window_detail
