// Tests of the background work behind the window: passes published in order, a new key
// cancelling the old job (also inside parallel_tiles), failures reported, and a job that
// ignores its cancel flag reported as such without blocking anything.
#include "kit/background.hpp"
#include "kit/trace.hpp"
#include "kit/parallel.hpp"

#include "grading/catch.hpp"

#include <atomic>
#include <chrono>  // the sleeps of the jobs, no timing
#include <thread>

using namespace std::chrono_literals;

namespace {

/// Waits (up to 10 s) until `done()` holds.
template <class F> bool eventually(F done) {
    for (int i = 0; i < 1000; ++i) {
        if (done()) return true;
        std::this_thread::sleep_for(10ms);
    }
    return done();
}

}  // namespace

TEST_CASE("background publishes every pass and ends finished", "[kit][background]") {
    kit::Background<int> b;
    CHECK_FALSE(b.latest());
    b.want("a", {"counting", ""}, 3, [](int pass) { return 10 + pass; });
    REQUIRE(kit::wait_for_jobs(10));
    REQUIRE(b.latest());
    CHECK(*b.latest() == 12);
    CHECK(b.fresh());
    CHECK(b.finished());
    // The same key again does nothing: the result stays, no job starts.
    std::atomic<int> calls{0};
    b.want("a", {"counting", ""}, 3, [&](int) { return ++calls; });
    CHECK(kit::jobs_idle());
    CHECK(calls == 0);
    CHECK(*b.latest() == 12);
}

TEST_CASE("background cancels a job when the key changes, also inside parallel_tiles",
          "[kit][background]") {
    kit::Background<int> b;
    std::atomic<long> tiles{0};
    std::atomic<bool> started{false};
    b.want("slow", {"tiling slowly", ""}, 1, [&](int) {
        started = true;
        kit::parallel_tiles(64, 64, 1, 2, [&](int, int, int, int) {
            ++tiles;
            std::this_thread::sleep_for(2ms);
        });
        return 1;
    });
    REQUIRE(eventually([&] { return started.load(); }));
    std::this_thread::sleep_for(20ms);
    b.want("fast", {"answering", ""}, 1, [](int) { return 2; });
    REQUIRE(kit::wait_for_jobs(10));
    CHECK(*b.latest() == 2);     // the slow job's result never appears
    CHECK(tiles < 64 * 64 / 4);  // it stopped at a tile, long before its 4096 tiles
    CHECK(b.finished());
}

TEST_CASE("background reports a failing job, and cancel_point ends a loop", "[kit][background]") {
    kit::Background<int> b;
    b.want("bad", {"reading the grid", ""}, 1,
           [](int) -> int { throw std::runtime_error("no such file"); });
    REQUIRE(kit::wait_for_jobs(10));
    CHECK_FALSE(b.latest());
    bool reported = false;
    for (const auto& s : kit::job_statuses())
        if (s.error.find("reading the grid failed: no such file") != std::string::npos)
            reported = true;
    CHECK(reported);

    std::atomic<long> rounds{0};
    b.want("loop", {"looping", ""}, 1, [&](int) {
        for (;;) {
            kit::cancel_point();
            ++rounds;
            std::this_thread::sleep_for(1ms);
        }
        return 0;
    });
    REQUIRE(eventually([&] { return rounds > 3; }));
    kit::cancel_all_jobs();
    CHECK(kit::wait_for_jobs(10));
    kit::cancel_point();  // no job on this thread: nothing happens
}

TEST_CASE("background shows a job that does not return, and never blocks on it",
          "[kit][background]") {
    std::atomic<bool> release{false}, running{false};
    auto b = std::make_unique<kit::Background<int>>();
    b->want("stuck", {"running your march", "lab02.t2"}, 1, [&](int) {
        running = true;
        while (!release) std::this_thread::sleep_for(1ms);  // ignores its cancel flag
        return 7;
    });
    REQUIRE(eventually([&] { return running.load(); }));
    kit::cancel_all_jobs();
    CHECK_FALSE(kit::wait_for_jobs(0.1));  // still running: it ignores the flag
    bool shown = false;
    for (const auto& s : kit::job_statuses())
        if (s.info.task == "lab02.t2" && s.cancelled) shown = true;
    CHECK(shown);
    // A new key does not wait for it either (were it to, this would never return, as the
    // stuck job is released only below): the new job is queued behind the stuck one.
    b->want("next", {"next", ""}, 1, [](int) { return 8; });
    CHECK_FALSE(kit::jobs_idle());
    CHECK_FALSE(b->latest());
    release = true;
    REQUIRE(kit::wait_for_jobs(10));
    CHECK(*b->latest() == 8);
}

TEST_CASE("progressive passes go from coarse to full size", "[kit][background]") {
    CHECK(kit::progressive_passes(1280, 720) == 3);
    CHECK(kit::progressive_divisor(0, 3) == 8);
    CHECK(kit::progressive_divisor(1, 3) == 2);
    CHECK(kit::progressive_divisor(2, 3) == 1);
    CHECK(kit::progressive_passes(32, 32) == 1);
    CHECK(kit::progressive_divisor(0, 1) == 1);
}

TEST_CASE("the 'has not returned' alarm is for the student's code only, measured against the "
          "engine's work on the same input",
          "[kit][background]") {
    kit::JobStatus j;
    j.info = {"rendering", "lab01.t1"};
    j.seconds = 30;  // the job's own time (the engine's work included) raises nothing
    CHECK_FALSE(j.alarm());
    j.student_s = 1.5;
    CHECK_FALSE(j.alarm());  // below the floor
    j.student_s = 3, j.engine_s = 1;
    CHECK_FALSE(j.alarm());  // 3 times the engine's: a heavy view, not a stuck loop
    j.student_s = kit::alarm_ratio * 1 + 0.1;
    CHECK(j.alarm());
    j.engine_s = 0, j.student_s = kit::alarm_floor_s + 0.1;
    CHECK(j.alarm());
    j.student_s = kit::alarm_cancelled_s + 0.1, j.cancelled = true, j.engine_s = 10;
    CHECK(j.alarm());  // asked to stop and still in the student's code
}

TEST_CASE("student_part and engine_part time a job's two parts for the window",
          "[kit][background]") {
    kit::Background<int> b;
    std::atomic<bool> release{false}, inside{false};
    b.want("timed", {"timing", "lab02.t1"}, 1, [&](int) {
        kit::engine_part([] { std::this_thread::sleep_for(50ms); });
        return kit::student_part([&] {
            inside = true;
            while (!release) std::this_thread::sleep_for(1ms);
            return 3;
        });
    });
    REQUIRE(eventually([&] { return inside.load(); }));
    std::this_thread::sleep_for(20ms);
    bool seen = false;
    for (const auto& s : kit::job_statuses())
        if (s.info.task == "lab02.t1") {
            seen = true;
            CHECK(s.engine_s >= 0.045);
            CHECK(s.student_s > 0.0);
            CHECK_FALSE(s.alarm());
        }
    CHECK(seen);
    release = true;
    REQUIRE(kit::wait_for_jobs(10));
    CHECK(*b.latest() == 3);
    CHECK(kit::student_part([] { return 4; }) == 4);  // outside a job: just the call
}
