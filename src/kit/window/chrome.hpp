// The window's chrome, drawn around a lab's stage: internal to the window (the session draws a
// frame with these; a lab draws only its stage).
#pragma once

#include "kit/canvas.hpp"
#include "kit/window.hpp"

#include <string>
#include <vector>

namespace kit::window_detail {

/// The theme of a canvas of this size: scale 1 at 1280x720, growing with the window.
Theme theme_for(ivec2 canvas, bool high_contrast);
double code_size(const Theme& t);  ///< the code panel's text size

/// Where the window puts things this frame.
struct Layout {
    Stage stage;
    vec2 code_at{0.0f}, code_size{0.0f};          // the pseudo-code panel (size 0: none)
    vec2 timeline_at{0.0f}, timeline_size{0.0f};  // the timeline (size 0: none)
    double track_x0 = 0, track_x1 = 0;            // the scrub bar within the timeline
};

/// The stage, the code panel and the timeline for a frame of `steps` (none when it has no steps).
Layout layout_frame(const Canvas& canvas, const Theme& theme, const Steps& steps);

/// The bar at the bottom: `left` (the lab's line, then the jobs and the status, between
/// "   |   ") and `right`, shrunk to fit; when even the smallest size is too wide, the lab's
/// own line gives way first (its words are also in the titles), then the end.
void draw_hud_bar(Canvas& canvas, const Theme& t, const std::string& left,
                  const std::string& right);
/// The help overlay: the window's keys, then the lab's `lines` ("KEY  what it does").
void draw_help_with(Canvas& canvas, const Theme& theme, const std::string& title,
                    const std::vector<std::string>& lines);
/// The timeline: "step 12 / 449", the scrub bar with its knob, and the play state.
void draw_timeline(Canvas& c, Layout& L, const Theme& t, const Steps& s, bool playing, double speed,
                   const std::string& typing);
/// The pseudo-code panel: the algorithm with the current line lit, the values of its
/// variables at this step, and what the step did; below it, the methods stepped beside it
/// (Steps::beside), each with its own step and lit line.
void draw_code_panel(Canvas& c, const Layout& L, const Theme& t, const Steps& s);
/// The inspector: a ring at the marker and the values in a box beside the cursor.
void draw_inspection(Canvas& c, const Theme& t, vec2 cursor, const Inspection& in,
                     const Stage& stage);
/// A banner across the top of the stage: the student's code has not returned, or failed.
void draw_banner(Canvas& c, const Theme& t, const Stage& stage, const std::string& text);
/// The HUD's words for the running jobs ("rendering the heatmaps 45%, pass 2 of 3") and the
/// banner's, when the student's code has run long or was asked to stop and has not; true when
/// the banner should show.
bool describe_jobs(std::string& hud, std::string& banner);

}  // namespace kit::window_detail
