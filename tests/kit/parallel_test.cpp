// Tests of kit/parallel: parallel_for and parallel_tiles visit every item once, on the threads
// asked for, with worker numbers in range; an exception surfaces in the caller; calls nest and
// come from several threads at once; a cancelled job stops them; Recycler keeps its objects.
#include "kit/parallel.hpp"

#include "kit/background.hpp"

#include "grading/catch.hpp"

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace kit;

namespace {
/// Pixels of a w x h image that parallel_tiles (tiles of 8) did not visit exactly once.
int pixels_not_visited_once(int w, int h, int threads) {
    std::vector<std::atomic<int>> seen(size_t(w) * size_t(h));
    parallel_tiles(w, h, 8, threads, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) ++seen[size_t(y) * size_t(w) + size_t(x)];
    });
    int wrong = 0;
    for (auto& s : seen) wrong += s != 1;
    return wrong;
}
}  // namespace

TEST_CASE("parallel_for runs every index once, with workers in range", "[kit][parallel]") {
    CHECK(default_threads() >= 1);
    CHECK(thread_count(3) == 3);
    CHECK(thread_count(0) == default_threads());
    for (int threads : {1, 2, 3, 8}) {
        for (int count : {0, 1, 2, 7, 1000}) {
            std::vector<std::atomic<int>> seen(static_cast<size_t>(count));
            std::mutex m;
            std::set<int> workers;
            std::set<std::thread::id> ids;
            parallel_for(count, threads, [&](int i, int worker) {
                ++seen[size_t(i)];
                std::lock_guard<std::mutex> lock(m);
                workers.insert(worker);
                ids.insert(std::this_thread::get_id());
            });
            int wrong = 0;
            for (auto& s : seen) wrong += s != 1;
            CAPTURE(threads, count);
            CHECK(wrong == 0);
            const int most = std::min(threads, count);
            CHECK(int(ids.size()) <= most);
            CHECK(int(workers.size()) <= most);
            for (int w : workers) CHECK((w >= 0 && w < most));
        }
    }
}

TEST_CASE("parallel_tiles covers every pixel exactly once", "[kit][parallel]") {
    for (int threads : {1, 2, 3}) {
        const int wrong = pixels_not_visited_once(37, 21, threads);  // not multiples of the tile
        CAPTURE(threads, wrong);
        CHECK(wrong == 0);
    }
    // An empty image runs nothing; a tile size of 0 is an error.
    bool ran = false;
    parallel_tiles(0, 10, 8, 2, [&](int, int, int, int) { ran = true; });
    CHECK_FALSE(ran);
    CHECK_THROWS_AS(parallel_tiles(4, 4, 0, 2, [](int, int, int, int) {}), std::invalid_argument);
}

TEST_CASE("parallel_tiles rethrows an exception from a tile", "[kit][parallel]") {
    for (int threads : {1, 2}) {
        CAPTURE(threads);
        std::atomic<int> tiles{0};
        CHECK_THROWS_WITH(parallel_tiles(64, 64, 16, threads,
                                         [&](int x0, int y0, int, int) {
                                             ++tiles;
                                             if (x0 == 32 && y0 == 16)
                                                 throw std::runtime_error("tile (32, 16) failed");
                                         }),
                          "tile (32, 16) failed");
        CHECK(tiles <= 16);
    }
}

TEST_CASE("parallel calls nest and come from several threads at once", "[kit][parallel]") {
    // Every call is served by the one pool: a call from inside an item, or beside another call,
    // is helped by whichever pool threads are idle, and its caller works on it in any case.
    std::atomic<int> inner_wrong{0};
    parallel_tiles(4, 4, 2, 2,
                   [&](int, int, int, int) { inner_wrong += pixels_not_visited_once(40, 24, 2); });
    CHECK(inner_wrong == 0);
    std::atomic<int> wrong{0};
    std::vector<std::thread> callers;
    for (int c = 0; c < 3; ++c)
        callers.emplace_back([&] {
            for (int r = 0; r < 20; ++r) wrong += pixels_not_visited_once(40, 24, 3);
        });
    for (std::thread& t : callers) t.join();
    CHECK(wrong == 0);
}

TEST_CASE("parallel_for carries the caller's job and stops once it is cancelled",
          "[kit][parallel]") {
    // Item 10 cancels the job; items after it wait until it has, so no thread can run past it
    // first. Then every thread finishes the item it holds and starts no other.
    for (int threads : {1, 2}) {
        CAPTURE(threads);
        JobContext job;
        set_current_job(&job);
        std::atomic<int> ran{0}, wrong_job{0};
        CHECK_THROWS_AS(parallel_for(1000, threads,
                                     [&](int i, int) {
                                         if (current_job() != &job) ++wrong_job;
                                         if (i == 10) job.cancelled = true;
                                         while (i > 10 && !job.cancelled) std::this_thread::yield();
                                         ++ran;
                                     }),
                        Cancelled);
        set_current_job(nullptr);
        CHECK(wrong_job == 0);
        if (threads == 1) CHECK(ran == 11);  // items 0 to 10, then the cancel
        else CHECK(ran <= 11 + threads);
    }
    // parallel_tiles counts its tiles on the job (the HUD's percentage).
    JobContext counted;
    set_current_job(&counted);
    parallel_tiles(40, 24, 8, 2, [](int, int, int, int) {});
    set_current_job(nullptr);
    CHECK(counted.tiles_total == 15);
    CHECK(counted.tiles_done == 15);
}

TEST_CASE("Recycler gives back what it kept, up to its limit", "[kit][parallel]") {
    Recycler<std::vector<int>> r(2);
    std::vector<int>* first = nullptr;
    {
        Recycler<std::vector<int>>::Lease lease(r);
        lease->assign(1000, 7);
        first = &*lease;
    }
    {
        Recycler<std::vector<int>>::Lease again(r);
        CHECK(&*again == first);  // the same object, its memory kept
        CHECK(again->size() == 1000);
    }
    auto three = r.take(3);
    CHECK(three.size() == 3);
    r.give_back(three);
    CHECK(three.empty());
    CHECK(r.take(3).size() == 3);  // two kept, one new
}
