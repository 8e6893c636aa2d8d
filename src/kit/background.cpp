// The workers behind Background<T>: one thread each, started at the first want(), and the
// registry the window reads (status, idle, cancel all).
//
// A worker runs one job at a time. want() with a new key sets the running job's cancel flag
// and leaves the new job pending; the thread picks it up as soon as the old one returns. A job
// whose code never returns (a student's endless loop) keeps its thread: the pending job waits,
// and the HUD says how long the code has been running. Nothing here ever blocks the window.
#include "kit/background.hpp"

#include "kit/task.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

namespace kit {

namespace {

using Clock = std::chrono::steady_clock;

thread_local JobContext* this_thread_job = nullptr;

double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// The registry of workers and the counters the window waits on.
struct Board {
    std::mutex mutex;
    std::condition_variable changed;
    std::vector<std::weak_ptr<detail::Worker::State>> workers;
    long published = 0;
    int running = 0;  // jobs running or pending
    std::function<void()> wake;
    double worst_ratio = 0;  // student_part against engine_part, the worst pass so far
    std::string worst_what;

    static Board& get() {
        static Board* board = new Board;  // never destroyed: worker threads may outlive main
        return *board;
    }
    void notify() {
        std::function<void()> w;
        {
            std::lock_guard<std::mutex> lock(mutex);
            w = wake;
        }
        changed.notify_all();
        if (w) w();
    }
};

}  // namespace

void cancel_point() {
    if (this_thread_job && this_thread_job->cancelled.load(std::memory_order_relaxed))
        throw Cancelled{};
}

JobContext* current_job() { return this_thread_job; }

double detail::now_s() {
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

void detail::student_begin(JobContext* job) {
    if (job->student_depth++ == 0)
        job->student_from_ns =
            std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
                .count();
}

void detail::student_end(JobContext* job) {
    if (--job->student_depth != 0) return;
    const long long from = job->student_from_ns.exchange(0);
    if (from == 0) return;
    const double s = now_s() - double(from) * 1e-9;
    job->student_done_s = job->student_done_s + s;
}

void detail::engine_add(JobContext* job, double seconds) {
    job->engine_s = job->engine_s + seconds;
}

bool JobStatus::alarm() const {
    if (student_s <= 0) return false;  // the engine's work, or nothing of the student's yet
    if (cancelled) return student_s > alarm_cancelled_s;
    return student_s > std::max(alarm_floor_s, alarm_ratio * engine_s);
}

std::pair<double, std::string> worst_student_ratio() {
    Board& board = Board::get();
    std::lock_guard<std::mutex> lock(board.mutex);
    return {board.worst_ratio, board.worst_what};
}
void set_current_job(JobContext* job) { this_thread_job = job; }

struct detail::Worker::State {
    struct Job {
        std::string key;
        JobInfo info;
        int passes = 1;
        Work work;
    };
    std::mutex mutex;
    std::condition_variable wakeup;
    std::thread thread;
    bool stop = false;

    std::string wanted;          // the key last wanted
    std::optional<Job> pending;  // waiting for the thread
    // the running job
    bool running = false;
    Job current;
    Clock::time_point started;
    int pass = 0;
    std::shared_ptr<JobContext> context;
    // the newest result
    std::shared_ptr<const void> result;
    std::string result_key;
    bool result_final = false;
    std::string error;

    void loop(const std::shared_ptr<State>& self);
};

void detail::Worker::State::loop(const std::shared_ptr<State>& self) {
    Board& board = Board::get();
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
        wakeup.wait(lock, [&] { return stop || pending.has_value(); });
        if (stop) return;
        current = std::move(*pending);
        pending.reset();
        running = true;
        started = Clock::now();
        error.clear();
        bool cancelled = false;
        for (pass = 0; pass < current.passes && !cancelled; ++pass) {
            auto context = std::make_shared<JobContext>();
            context->cancelled = !pending.has_value() && !stop ? false : true;
            this->context = context;
            Work work = current.work;
            const int p = pass;
            lock.unlock();
            std::shared_ptr<const void> value;
            std::string failure;
            set_current_job(context.get());
            try {
                value = work(p);
            } catch (const Cancelled&) { cancelled = true; } catch (const NotImplemented& e) {
                failure = std::string(e.what()) + " (the lab should have caught this)";
            } catch (const std::exception& e) { failure = e.what(); } catch (...) {
                failure = "an unknown exception";
            }
            set_current_job(nullptr);
            if (!cancelled && failure.empty() && context->engine_s > 0 &&
                context->student_done_s > 0) {
                // Only passes long enough to time: a pass of 20 ms is mostly the clock's noise.
                const double ratio = context->student_done_s / context->engine_s;
                std::lock_guard<std::mutex> b(board.mutex);
                if (context->student_done_s + context->engine_s > 0.05 && ratio > board.worst_ratio)
                    board.worst_ratio = ratio, board.worst_what = current.info.what;
            }
            lock.lock();
            if (context->cancelled) cancelled = true;
            if (!failure.empty()) {
                error = current.info.what + " failed: " + failure;
                cancelled = true;
            }
            if (!cancelled && value) {
                result = std::move(value);
                result_key = current.key;
                result_final = p == current.passes - 1;
                lock.unlock();
                {
                    std::lock_guard<std::mutex> b(board.mutex);
                    ++board.published;
                }
                board.notify();
                lock.lock();
            }
        }
        running = false;
        this->context.reset();
        lock.unlock();
        {
            std::lock_guard<std::mutex> b(board.mutex);
            --board.running;
        }
        board.notify();
        lock.lock();
    }
    (void)self;
}

detail::Worker::Worker() : state_(std::make_shared<State>()) {
    Board& board = Board::get();
    std::lock_guard<std::mutex> lock(board.mutex);
    board.workers.erase(std::remove_if(board.workers.begin(), board.workers.end(),
                                       [](const auto& w) { return w.expired(); }),
                        board.workers.end());
    board.workers.push_back(state_);
}

detail::Worker::~Worker() {
    std::thread thread;
    bool busy = false;
    {
        std::lock_guard<std::mutex> lock(state_->mutex);
        state_->stop = true;
        if (state_->pending) {
            state_->pending.reset();
            std::lock_guard<std::mutex> b(Board::get().mutex);
            --Board::get().running;
        }
        if (state_->context) state_->context->cancelled = true;
        busy = state_->running;
        thread = std::move(state_->thread);
    }
    state_->wakeup.notify_all();
    if (!thread.joinable()) return;
    // A job that ignores its cancel flag (the student's endless loop) would hang the exit:
    // give it a moment, then leave the thread behind (it holds its own reference to State).
    if (busy) {
        for (int i = 0; i < 50; ++i) {
            {
                std::lock_guard<std::mutex> lock(state_->mutex);
                if (!state_->running) break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        std::lock_guard<std::mutex> lock(state_->mutex);
        if (state_->running) {
            thread.detach();
            return;
        }
    }
    thread.join();
}

void detail::Worker::want(const std::string& key, JobInfo info, int passes, Work work) {
    bool started = false;
    {
        std::lock_guard<std::mutex> lock(state_->mutex);
        if (key == state_->wanted &&
            (state_->pending || state_->running || state_->result || !state_->error.empty()))
            return;
        state_->wanted = key;
        if (state_->context) state_->context->cancelled = true;
        if (!state_->pending) started = true;
        state_->pending = State::Job{key, std::move(info), std::max(1, passes), std::move(work)};
        if (!state_->thread.joinable()) {
            auto self = state_;
            state_->thread = std::thread([self] { self->loop(self); });
        }
    }
    if (started) {
        std::lock_guard<std::mutex> b(Board::get().mutex);
        ++Board::get().running;
    }
    state_->wakeup.notify_all();
}

std::shared_ptr<const void> detail::Worker::latest() const {
    std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->result;
}

bool detail::Worker::fresh() const {
    std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->result && state_->result_key == state_->wanted;
}

bool detail::Worker::finished() const {
    std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->result && state_->result_key == state_->wanted && state_->result_final;
}

void detail::Worker::forget() {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->wanted.clear();
    state_->result.reset();
    state_->result_key.clear();
    state_->error.clear();
    if (state_->context) state_->context->cancelled = true;
    if (state_->pending) {
        state_->pending.reset();
        std::lock_guard<std::mutex> b(Board::get().mutex);
        --Board::get().running;
    }
}

std::vector<JobStatus> job_statuses() {
    Board& board = Board::get();
    std::vector<std::shared_ptr<detail::Worker::State>> workers;
    {
        std::lock_guard<std::mutex> lock(board.mutex);
        for (auto& w : board.workers)
            if (auto s = w.lock()) workers.push_back(s);
    }
    std::vector<JobStatus> out;
    for (auto& s : workers) {
        std::lock_guard<std::mutex> lock(s->mutex);
        if (s->running) {
            JobStatus st;
            st.info = s->current.info;
            st.seconds = seconds_since(s->started);
            st.pass = s->pass, st.passes = s->current.passes;
            if (s->context) {
                const long total = s->context->tiles_total, done = s->context->tiles_done;
                st.fraction = total > 0 ? std::min(1.0, double(done) / double(total)) : 0.0;
                st.cancelled = s->context->cancelled;
                st.engine_s = s->context->engine_s;
                if (const long long from = s->context->student_from_ns; from != 0)
                    st.student_s = detail::now_s() - double(from) * 1e-9;
            }
            out.push_back(st);
        } else if (s->pending) {
            JobStatus st;
            st.info = s->pending->info;
            st.passes = s->pending->passes;
            out.push_back(st);
        } else if (!s->error.empty()) {
            JobStatus st;
            st.info = s->current.info;
            st.error = s->error;
            out.push_back(st);
        }
    }
    return out;
}

bool jobs_idle() {
    Board& board = Board::get();
    std::lock_guard<std::mutex> lock(board.mutex);
    return board.running <= 0;
}

bool wait_for_jobs(double timeout_s) {
    Board& board = Board::get();
    std::unique_lock<std::mutex> lock(board.mutex);
    return board.changed.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                  [&] { return board.running <= 0; });
}

long results_published() {
    Board& board = Board::get();
    std::lock_guard<std::mutex> lock(board.mutex);
    return board.published;
}

bool wait_for_result(long count, double timeout_s) {
    Board& board = Board::get();
    std::unique_lock<std::mutex> lock(board.mutex);
    return board.changed.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                  [&] { return board.published > count || board.running <= 0; });
}

void cancel_all_jobs() {
    Board& board = Board::get();
    std::vector<std::shared_ptr<detail::Worker::State>> workers;
    {
        std::lock_guard<std::mutex> lock(board.mutex);
        for (auto& w : board.workers)
            if (auto s = w.lock()) workers.push_back(s);
    }
    for (auto& s : workers) {
        std::lock_guard<std::mutex> lock(s->mutex);
        if (s->context) s->context->cancelled = true;
        if (s->pending) {
            s->pending.reset();
            std::lock_guard<std::mutex> b(board.mutex);
            --board.running;
        }
    }
    board.changed.notify_all();
}

void set_job_wake(std::function<void()> wake) {
    Board& board = Board::get();
    std::lock_guard<std::mutex> lock(board.mutex);
    board.wake = std::move(wake);
}

int progressive_passes(int width, int height) {
    const long pixels = long(width) * long(height);
    if (pixels >= 200 * 200) return 3;
    if (pixels >= 64 * 64) return 2;
    return 1;
}

int progressive_divisor(int pass, int passes) {
    if (pass >= passes - 1) return 1;
    return passes == 3 ? (pass == 0 ? 8 : 2) : 4;
}

}  // namespace kit
