// Tests of the window: script parsing, mouse mapping, and scripted runs under the dummy video
// driver (no display) that check inputs, recorded frames, help, screenshots and quitting.
#include "kit/window.hpp"

#include <SDL.h>
#include "grading/catch.hpp"

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;
using kit::Input;
using kit::Key;
using kit::ScriptEvent;

namespace {

std::string describe(const Input& in) {
    std::ostringstream os;
    switch (in.kind) {
    case Input::Kind::key: os << "key " << int(in.key); break;
    case Input::Kind::click: os << "click " << in.mouse; break;
    case Input::Kind::drag: os << "drag " << in.mouse; break;
    case Input::Kind::release: os << "release " << in.mouse; break;
    case Input::Kind::wheel: os << "wheel " << in.wheel << " at " << in.mouse; break;
    case Input::Kind::tick: os << "tick " << in.dt_s; break;
    }
    if (in.key == Key::digit) os << " digit " << in.digit;
    return os.str();
}

/// A fresh, empty directory under the system temp dir.
fs::path scratch(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / ("implicit_lab_window_test_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// A lab that records its inputs and draws a disc that moves with each step.
struct RecordingLab {
    std::vector<Input> inputs;
    int steps = 0;
    kit::Lab lab() {
        return {[this](const Input& in) {
                    inputs.push_back(in);
                    if (in.kind == Input::Kind::key && in.key == Key::step) ++steps;
                },
                [this](kit::Canvas& c, const kit::Stage&) {
                    c.disc(kit::vec2(100.0f + 20.0f * steps, 100.0f), 30,
                           kit::vec3(0.2f, 0.4f, 0.9f));
                    return "step " + std::to_string(steps);
                }};
    }
};

struct DummyDriver {
    DummyDriver() { setenv("SDL_VIDEODRIVER", "dummy", 1); }
};

kit::WindowOptions small_options(const fs::path& record, const std::string& script) {
    kit::WindowOptions o;
    o.width = 320;
    o.height = 180;
    o.record_dir = record.string();
    o.screenshot_dir = (record / "shots").string();
    o.script = script;
    o.help = {"Space  one march step", "1..9  scene"};
    return o;
}

}  // namespace

TEST_CASE("window script parses every shared key", "[kit][window]") {
    using A = ScriptEvent::Action;
    auto events = kit::parse_script(
        "space backspace home end enter g p [ ] h s f c y d esc 0 7 r tab + - left right up down "
        "tick");
    REQUIRE(events.size() == 27);
    const A actions[] = {A::step,   A::step_back, A::home,       A::end,
                         A::enter,  A::go_to,     A::play,       A::slower,
                         A::faster, A::help,      A::screenshot, A::fullscreen,
                         A::theme,  A::flip,      A::difference, A::quit};
    for (int i = 0; i < 16; ++i) {
        CAPTURE(i);
        CHECK(events[i].action == actions[i]);
    }
    CHECK(events[16].action == A::digit);
    CHECK(events[16].digit == 0);
    CHECK(events[17].digit == 7);
    const Key keys[] = {Key::reset, Key::next_mode, Key::plus, Key::minus,
                        Key::left,  Key::right,     Key::up,   Key::down};
    for (int i = 0; i < 8; ++i) {
        CAPTURE(i);
        CHECK(events[18 + i].action == A::input);
        CHECK(events[18 + i].input.kind == Input::Kind::key);
        CHECK(events[18 + i].input.key == keys[i]);
    }
    CHECK(events[26].input.kind == Input::Kind::tick);
}

TEST_CASE("window script parses mouse events, wait:N, case and whitespace", "[kit][window]") {
    auto events = kit::parse_script("  click:10,20\tdrag:30.5,-4\n release:0,0 wait:3 SPACE ");
    REQUIRE(events.size() == 7);
    CHECK(events[0].input.kind == Input::Kind::click);
    CHECK(events[0].input.mouse == kit::vec2(10.0f, 20.0f));
    CHECK(events[1].input.kind == Input::Kind::drag);
    CHECK(events[1].input.mouse == kit::vec2(30.5f, -4.0f));
    CHECK(events[2].input.kind == Input::Kind::release);
    for (int i = 3; i < 6; ++i) CHECK(events[i].input.kind == Input::Kind::tick);
    CHECK(events[6].action == ScriptEvent::Action::step);
    auto more = kit::parse_script("move:5,6 wheel:7,8,-1");
    REQUIRE(more.size() == 2);
    CHECK(more[0].action == ScriptEvent::Action::hover);
    CHECK(more[0].input.mouse == kit::vec2(5.0f, 6.0f));
    CHECK(more[1].input.kind == Input::Kind::wheel);
    CHECK(more[1].input.wheel == -1);
    CHECK(kit::parse_script("").empty());
    CHECK(kit::parse_script(" \n ").empty());
}

TEST_CASE("window script errors name the token and its position", "[kit][window]") {
    using Catch::Matchers::ContainsSubstring;
    CHECK_THROWS_WITH(kit::parse_script("space space spcae"),
                      ContainsSubstring("token 3 'spcae' is not an event") &&
                          ContainsSubstring("expected one of space backspace") &&
                          ContainsSubstring("click:X,Y drag:X,Y release:X,Y"));
    CHECK_THROWS_AS(kit::parse_script("spcae"), std::invalid_argument);
    CHECK_THROWS_WITH(kit::parse_script("x"), ContainsSubstring("token 1 'x'"));
    CHECK_THROWS_WITH(kit::parse_script("wheel:1,2,3"), ContainsSubstring("token 1 'wheel:1,2,3'"));
    CHECK_THROWS_WITH(kit::parse_script("move:1"), ContainsSubstring("token 1 'move:1'"));
    CHECK_THROWS_WITH(kit::parse_script("space wait:x"), ContainsSubstring("token 2 'wait:x'"));
    CHECK_THROWS_WITH(kit::parse_script("wait:0"), ContainsSubstring("token 1 'wait:0'"));
    CHECK_THROWS_WITH(kit::parse_script("wait:"), ContainsSubstring("token 1 'wait:'"));
    CHECK_THROWS_WITH(kit::parse_script("h click:10"), ContainsSubstring("token 2 'click:10'"));
    CHECK_THROWS_WITH(kit::parse_script("drag:1,2,3"), ContainsSubstring("token 1 'drag:1,2,3'"));
    CHECK_THROWS_WITH(kit::parse_script("release:a,b"), ContainsSubstring("token 1 'release:a,b'"));
    CHECK_THROWS_WITH(kit::parse_script("click:nan,1"), ContainsSubstring("token 1 'click:nan,1'"));
}

TEST_CASE("window maps window coordinates to canvas pixels with letterboxing", "[kit][window]") {
    using kit::ivec2;
    using kit::vec2;
    const ivec2 canvas{1280, 720};
    // Same size: the identity.
    CHECK(kit::canvas_from_window(vec2(100, 50), canvas, canvas, canvas) == vec2(100, 50));
    // HiDPI: window coordinates are half the output pixels, the canvas fills the output.
    CHECK(kit::canvas_from_window(vec2(320, 180), {1280, 720}, {2560, 1440}, canvas) ==
          vec2(320, 180));
    // A 4:3 fullscreen shows 16:9 with bars above and below: 1600x900 at y 150.
    vec2 p = kit::canvas_from_window(vec2(800, 600), {1600, 1200}, {1600, 1200}, canvas);
    CHECK(p.x == Approx(640));
    CHECK(p.y == Approx(360));
    vec2 top = kit::canvas_from_window(vec2(0, 150), {1600, 1200}, {1600, 1200}, canvas);
    CHECK(top.y == Approx(0).margin(1e-3));
    CHECK(kit::canvas_from_window(vec2(0, 10), {1600, 1200}, {1600, 1200}, canvas).y < 0);
}

TEST_CASE("window scripted run delivers the scripted inputs in order and records frames",
          "[kit][window]") {
    DummyDriver dummy;
    const fs::path dir = scratch("inputs");
    RecordingLab rec;
    const std::string script = "space backspace r tab + - left right up down 3 click:40,50 "
                               "drag:60,70 release:80,90 tick wait:2";
    auto expected = kit::parse_script(script);
    // In a view without steps, Space, Backspace and the digits reach the lab as keys.
    for (auto& e : expected) {
        using A = ScriptEvent::Action;
        if (e.action == A::step || e.action == A::step_back || e.action == A::digit) {
            const Key k = e.action == A::step        ? Key::step
                          : e.action == A::step_back ? Key::step_back
                                                     : Key::digit;
            e.input.kind = Input::Kind::key, e.input.key = k, e.input.digit = e.digit;
        }
    }
    const int frames = kit::run_window(small_options(dir, script), rec.lab());

    CHECK(frames == int(expected.size()) + 1);
    for (size_t i = 0; i < expected.size() + 1; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04zu.png", i);
        CAPTURE(name);
        CHECK(fs::exists(dir / name));
    }
    CHECK_FALSE(fs::exists(dir / "frame_0019.png"));

    REQUIRE(rec.inputs.size() == expected.size());
    for (size_t i = 0; i < expected.size(); ++i) {
        const Input &got = rec.inputs[i], &want = expected[i].input;
        INFO("input " << i << ": got " << describe(got) << ", expected " << describe(want));
        CHECK(got.kind == want.kind);
        CHECK(got.key == want.key);
        CHECK(got.digit == want.digit);
        CHECK(got.mouse == want.mouse);
        if (want.kind == Input::Kind::tick) CHECK(got.dt_s == Approx(kit::script_frame_s));
    }
    CHECK(SDL_WasInit(0) == 0);  // SDL is shut down after the run
}

TEST_CASE("window H toggles the help overlay and S writes a screenshot", "[kit][window]") {
    DummyDriver dummy;
    const fs::path dir = scratch("help");
    RecordingLab rec;
    const int frames = kit::run_window(small_options(dir, "h h s s f"), rec.lab());
    CHECK(frames == 6);
    CHECK(rec.inputs.empty());  // h, s and f belong to the window

    const kit::Image before = kit::read_image((dir / "frame_0000.png").string());
    const kit::Image help = kit::read_image((dir / "frame_0001.png").string());
    const kit::Image after = kit::read_image((dir / "frame_0002.png").string());
    // The overlay covers much of the frame: many pixels change, far beyond any tolerance.
    CHECK(kit::compare_images(before, help, 0.1f).failing_pixels > 1000);
    CHECK(kit::compare_images(before, after, 0.0f).failing_pixels == 0);

    CHECK(fs::exists(dir / "shots" / "screenshot_00.png"));
    CHECK(fs::exists(dir / "shots" / "screenshot_01.png"));
    CHECK_FALSE(fs::exists(dir / "shots" / "screenshot_02.png"));
    const kit::Image shot = kit::read_image((dir / "shots" / "screenshot_00.png").string());
    CHECK(shot.width == 320);
    CHECK(shot.height == 180);
}

TEST_CASE("window Esc ends a scripted run early", "[kit][window]") {
    DummyDriver dummy;
    const fs::path dir = scratch("esc");
    RecordingLab rec;
    const int frames = kit::run_window(small_options(dir, "space esc space space"), rec.lab());
    CHECK(frames == 2);
    CHECK(rec.inputs.size() == 1);
    CHECK(fs::exists(dir / "frame_0001.png"));
    CHECK_FALSE(fs::exists(dir / "frame_0002.png"));
    CHECK(SDL_WasInit(0) == 0);
}

TEST_CASE("window record dir is created and a throwing lab leaves SDL shut down", "[kit][window]") {
    DummyDriver dummy;
    const fs::path dir = scratch("throws") / "deeper" / "frames";
    RecordingLab rec;
    kit::Lab lab = rec.lab();
    lab.input = [](const Input&) { throw std::runtime_error("lab failed"); };
    CHECK_THROWS_WITH(kit::run_window(small_options(dir, "tick space"), lab), "lab failed");
    CHECK(fs::exists(dir / "frame_0000.png"));
    CHECK(SDL_WasInit(0) == 0);
}

TEST_CASE("window without a script refuses the invisible dummy driver", "[kit][window]") {
    DummyDriver dummy;
    RecordingLab rec;
    kit::WindowOptions o;
    CHECK_THROWS_WITH(kit::run_window(o, rec.lab()),
                      Catch::Matchers::ContainsSubstring("--headless"));
    CHECK(SDL_WasInit(0) == 0);
}

TEST_CASE("window bad script fails before any frame", "[kit][window]") {
    DummyDriver dummy;
    const fs::path dir = scratch("bad");
    RecordingLab rec;
    CHECK_THROWS_AS(kit::run_window(small_options(dir, "space spcae"), rec.lab()),
                    std::invalid_argument);
    CHECK(rec.inputs.empty());
    CHECK_FALSE(fs::exists(dir / "frame_0000.png"));
}

TEST_CASE("window HUD and help draw on any canvas", "[kit][window]") {
    kit::Canvas c(640, 360);
    kit::draw_hud(c, "mode sphere trace   step 3   eps 1e-3");
    const kit::Image hud = c.to_image();
    // The bottom-left corner is inside the dark HUD bar, the top-left corner stays white.
    CHECK(hud.rgb(2, 357).x < 0.5f);
    CHECK(hud.rgb(2, 2).x > 0.9f);
    kit::draw_help(c, "Lab 02 Ray marching",
                   {"Space  one march step", "Tab  fixed step / sphere trace", "a note line"});
    // The help panel covers the middle of the frame.
    CHECK(c.to_image().rgb(320, 180).x < 0.5f);
}

TEST_CASE("window scripted run works when SDL has no video driver at all", "[kit][window]") {
    setenv("SDL_VIDEODRIVER", "no_such_driver", 1);  // SDL_Init(SDL_INIT_VIDEO) fails
    const fs::path dir = scratch("no_sdl");
    RecordingLab rec;
    const int frames = kit::run_window(small_options(dir, "space h s space"), rec.lab());
    CHECK(frames == 5);
    CHECK(rec.steps == 2);
    CHECK(fs::exists(dir / "frame_0004.png"));
    CHECK(fs::exists(dir / "shots" / "screenshot_00.png"));
    CHECK(SDL_WasInit(0) == 0);

    // Without a script there is nothing to do without a display: say what to do instead.
    using Catch::Matchers::ContainsSubstring;
    CHECK_THROWS_WITH(kit::run_window(kit::WindowOptions{}, rec.lab()),
                      ContainsSubstring("--headless") && ContainsSubstring("DISPLAY"));
    CHECK(SDL_WasInit(0) == 0);
    setenv("SDL_VIDEODRIVER", "dummy", 1);
}

namespace {

/// A lab with a timeline of ten steps, a pseudo-code line per step, an inspector and the
/// compare state recorded from each frame's stage.
struct StepperLab {
    int at = 0, seeks = 0;
    std::vector<kit::Compare> compares;
    std::vector<kit::vec2> inspected;
    std::vector<kit::vec2> stage_sizes;
    kit::Lab lab() {
        kit::Lab l;
        l.draw = [this](kit::Canvas& c, const kit::Stage& s) {
            compares.push_back(s.compare);
            stage_sizes.push_back(s.size);
            c.disc(s.at + kit::vec2(30.0f + 20.0f * at, 40.0f), 12, kit::vec3(0.2f, 0.4f, 0.9f));
            return "step " + std::to_string(at);
        };
        l.steps = [this] {
            kit::Steps st;
            st.count = 10, st.at = at, st.unit = "one test step";
            st.code_title = "count (test)";
            st.code = {"for i in 1..10:", "    step(i)"};
            st.line = at == 0 ? 0 : 1;
            st.values = {{"i", std::to_string(at)}};
            return st;
        };
        l.seek = [this](int n) { at = n, ++seeks; };
        l.inspect = [this](kit::vec2 p) -> std::optional<kit::Inspection> {
            inspected.push_back(p);
            return kit::Inspection{p, {"x = " + std::to_string(int(p.x))}};
        };
        return l;
    }
};

int run_stepper(StepperLab& rec, const std::string& script, const std::string& name = "") {
    kit::WindowOptions o = small_options(scratch("stepper" + name), script);
    o.width = 1280, o.height = 720;
    if (name.empty()) o.record_dir.clear();
    return kit::run_window(o, rec.lab());
}

}  // namespace

TEST_CASE("window timeline: steps clamp at both ends and never wrap", "[kit][window]") {
    DummyDriver dummy;
    StepperLab rec;
    run_stepper(rec, "backspace space space");
    CHECK(rec.at == 2);
    StepperLab end;
    run_stepper(end, "end space space");
    CHECK(end.at == 10);
    CHECK(end.seeks == 1);  // the Spaces past the end ask for nothing
    StepperLab home;
    run_stepper(home, "end home backspace");
    CHECK(home.at == 0);
}

TEST_CASE("window timeline: G, a number and Enter go to a step, clamped", "[kit][window]") {
    DummyDriver dummy;
    StepperLab rec;
    run_stepper(rec, "g 7 enter");
    CHECK(rec.at == 7);
    run_stepper(rec, "g 42 enter");
    CHECK(rec.at == 10);  // 42 > 10 steps: the last one
    run_stepper(rec, "g 3 backspace 1 enter");
    CHECK(rec.at == 1);     // Backspace edits the number being typed
    run_stepper(rec, "3");  // a digit without G is the lab's (no step change)
    CHECK(rec.at == 1);
}

TEST_CASE("window timeline: P plays at its speed and stops at the end", "[kit][window]") {
    DummyDriver dummy;
    StepperLab rec;
    run_stepper(rec, "p wait:12 p wait:24");
    // 13 frames of 1/24 s at 8 steps a second: 4 steps; paused frames add none.
    CHECK(rec.at == 4);
    StepperLab fast;
    run_stepper(fast, "] p wait:48");
    CHECK(fast.at == 10);  // 16 steps a second for two seconds, stopped at the last step
    StepperLab again;
    run_stepper(again, "end p");
    CHECK(again.at == 0);  // play at the end starts from the beginning
}

TEST_CASE("window timeline: a click on the bar scrubs, a drag follows", "[kit][window]") {
    DummyDriver dummy;
    StepperLab rec;
    // The bar runs across the timeline just above the HUD; its far right is the last step.
    const int y = 720 - 37 - 24;  // inside the timeline (HUD bar 37 px, timeline 48 px)
    run_stepper(rec, "click:1100," + std::to_string(y) + " drag:20," + std::to_string(y) +
                         " release:20," + std::to_string(y));
    CHECK(rec.at == 0);  // dragged to the far left
    StepperLab right;
    run_stepper(right, "click:1270," + std::to_string(y));
    CHECK(right.at == 10);
}

TEST_CASE("window Y and D set the compare mode the lab draws, and move inspects", "[kit][window]") {
    DummyDriver dummy;
    StepperLab rec;
    const fs::path dir = scratch("stepperframes");
    kit::WindowOptions o = small_options(dir, "y y d move:200,150 c");
    o.width = 1280, o.height = 720;
    kit::run_window(o, rec.lab());
    REQUIRE(rec.compares.size() >= 5);
    using C = kit::Compare;
    CHECK(rec.compares.back() == C::difference);
    CHECK(std::find(rec.compares.begin(), rec.compares.end(), C::reference) != rec.compares.end());
    REQUIRE_FALSE(rec.inspected.empty());
    CHECK(rec.inspected.back() == kit::vec2(200.0f, 150.0f));
    // The code panel takes the right of the window: the stage is narrower than the canvas,
    // and the timeline and HUD are below it.
    CHECK(rec.stage_sizes.back().x < 1100);
    CHECK(rec.stage_sizes.back().y < 720 - 70);
    // High contrast (c) turns the stage black.
    const kit::Image last = kit::read_image((dir / "frame_0005.png").string());
    CHECK(last.rgb(600, 300).x < 0.1f);
    const kit::Image first = kit::read_image((dir / "frame_0000.png").string());
    CHECK(first.rgb(600, 300).x > 0.9f);
}

TEST_CASE("window grows its text with the window and keeps it at 18 px or more", "[kit][window]") {
    kit::Theme small, large;
    large.scale = 1.5;
    CHECK(small.small() >= 18);
    CHECK(large.body() == Approx(1.5 * small.body()));
}

TEST_CASE("window prepared state: view, step and method words, in --start and scripts",
          "[kit][window]") {
    using Catch::Matchers::ContainsSubstring;
    using A = ScriptEvent::Action;
    auto e = kit::parse_script("view 2 step 14 method sphere view:slice step:0 Method:Fixed");
    REQUIRE(e.size() == 6);
    CHECK((e[0].action == A::view && e[0].digit == 2));
    CHECK((e[1].action == A::go_step && e[1].digit == 14));
    CHECK((e[2].action == A::method && e[2].name == "sphere"));
    CHECK((e[3].action == A::view && e[3].name == "slice"));
    CHECK((e[4].action == A::go_step && e[4].digit == 0));
    CHECK((e[5].action == A::method && e[5].name == "fixed"));
    CHECK_THROWS_WITH(kit::parse_script("view 2 step fourteen", "--start"),
                      ContainsSubstring("--start: token 3 'step'") &&
                          ContainsSubstring("needs a step number"));
    CHECK_THROWS_WITH(kit::parse_script("view", "--start"),
                      ContainsSubstring("'view' needs the view's number"));
    CHECK_THROWS_WITH(kit::parse_script("method 3", "--start"),
                      ContainsSubstring("needs the method's name"));
    CHECK_THROWS_WITH(kit::parse_script("vew 2", "--start"),
                      ContainsSubstring("--start: token 1 'vew' is not an event") &&
                          ContainsSubstring("view N, step N, method NAME"));
}

TEST_CASE("window --start opens at a step, view and method, and a bad one names the lab's",
          "[kit][window]") {
    using Catch::Matchers::ContainsSubstring;
    DummyDriver dummy;
    StepperLab rec;
    int view = -1, method = -1;
    kit::Lab lab = rec.lab();
    lab.views = {"render", "slice"};
    lab.set_view = [&](int v) { view = v; };
    lab.methods = {"fixed", "sphere"};
    lab.set_method = [&](int m) { method = m; };
    kit::WindowOptions o = small_options(scratch("start"), "tick");
    o.record_dir.clear();
    o.start = "view slice step 7 method sph";
    kit::run_window(o, lab);
    CHECK(view == 1);
    CHECK(rec.at == 7);
    CHECK(method == 1);
    o.start = "step 11";
    CHECK_THROWS_WITH(kit::run_window(o, lab), ContainsSubstring("step 11: this view has steps 0 "
                                                                 "to 10"));
    o.start = "view 3";
    CHECK_THROWS_WITH(kit::run_window(o, lab),
                      ContainsSubstring("view 3: this lab has 2 views: 1 render, 2 slice"));
    o.start = "method marching";
    CHECK_THROWS_WITH(kit::run_window(o, lab),
                      ContainsSubstring("method 'marching': this lab's methods are fixed, sphere"));
}

TEST_CASE("window code panel keeps its width from step to step and steps two methods",
          "[kit][window]") {
    DummyDriver dummy;
    StepperLab rec;
    kit::Lab lab = rec.lab();
    const auto steps = lab.steps;
    lab.steps = [&, steps] {
        kit::Steps s = steps();
        s.code = {rec.at % 2 ? "a much longer line of pseudo-code at odd steps, wrapped" : "x"};
        kit::Steps other = s;
        other.code_title = "the other method";
        other.step_label = "step 3 / 3";
        s.beside = {other};
        return s;
    };
    const bool was = kit::text_check_on();
    kit::set_text_check(true);
    kit::take_clipped_texts();
    kit::WindowOptions o = small_options(scratch("panel"), "space space space");
    o.width = 1280, o.height = 720;
    kit::run_window(o, lab);
    kit::set_text_check(was);
    CHECK(kit::take_clipped_texts().empty());
    REQUIRE(rec.stage_sizes.size() >= 3);
    for (const kit::vec2& size : rec.stage_sizes) CHECK(size == rec.stage_sizes.front());
}
