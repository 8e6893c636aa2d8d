// The events a script token stands for, made the same way by the script parser, the SDL keys
// (kit/window/video.hpp) and the browser's clicks (the session): internal to the window.
#pragma once

#include "kit/window.hpp"

namespace kit::window_detail {

ScriptEvent key_event(Key key, int digit = 0);
ScriptEvent action_event(ScriptEvent::Action action, int digit = 0);
ScriptEvent tick_event(double dt_s);  ///< time passing: dt_s seconds
ScriptEvent mouse_event(Input::Kind kind, vec2 at);
ScriptEvent hover_event(vec2 at);

}  // namespace kit::window_detail
