// The window's session: one loop for the SDL window, scripted runs under any video driver, and
// scripted runs with no SDL at all. Beside it in kit/window/: script.cpp (the script's words),
// chrome.cpp (HUD, help overlay, timeline, code panel, inspector, banner) and video.cpp (SDL).
//
// Sections:
//   1. The loop                Session (state of one run), the scripted and interactive loops
//   2. The screens             SdlScreen (the SDL window), BrowserScreen (--serve), run_window
//
// Why one Session for all four ways of running: the frame a test records under the dummy
// driver, the frame a student sees, the frame a browser tab shows and the frame written without
// any SDL come from the same code (draw_frame), and scripted events go through the same apply()
// as keys do. SDL, or the browser, only shows the Cairo surface and turns keys and the mouse
// into ScriptEvents; the browser's keys arrive as --script tokens, parsed by parse_script.
#include "kit/window.hpp"

#include "kit/animation.hpp"
#include "kit/background.hpp"
#include "kit/follow.hpp"
#include "kit/serve.hpp"
#include "kit/window/chrome.hpp"
#include "kit/window/script.hpp"
#include "kit/window/video.hpp"

#include <SDL.h>
#include <cairo.h>

#include <algorithm>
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
using namespace window_detail;

// ============================================================================================
// 1. The loop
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
// 2. The screens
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
        // many motion events a frame: keep the last (a flag, not an optional: GCC 12 warns of an
        // uninitialised string in an optional ScriptEvent)
        ScriptEvent pending_motion;
        bool motion = false;
        const ivec2 canvas = session.canvas_size();
        auto mouse_at = [&](int x, int y) {
            const vec2 p = canvas_from_window(vec2(float(x), float(y)), video_.window_size(),
                                              video_.output_size(), canvas);
            return clamp(p, vec2(0.0f), vec2(canvas) - vec2(1.0f));
        };
        auto flush_motion = [&] {
            if (motion) out.events.push_back(pending_motion);
            motion = false;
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
                    pending_motion = mouse_event(Input::Kind::drag, p), motion = true;
                else if (session.wants_hover()) pending_motion = hover_event(p), motion = true;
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
