// Work off the window's thread. A lab asks for a result (a rendered panel, a recorded march, a
// contour) by key; the work runs on a worker thread in passes, coarse to fine, and is cancelled
// and restarted when the key changes. The window draws the newest result there is, answers
// every key at once, and shows the work's progress in the HUD, or, when the student's code does
// not return, how long it has been running and in which task.
//
//   kit::Background<Image> shaded;
//   shaded.want(key, {"rendering your scene", "lab01.t1"}, 3, [=](int pass) {
//       return render_at(scale_of(pass));          // pass 0 coarse ... pass 2 full size
//   });
//   if (auto img = shaded.latest()) canvas.image(*img, ...);
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace kit {

/// Thrown by cancel_point() on a job's thread once its job has been cancelled; the job ends
/// quietly. Never catch it in a lab (catch NotImplemented, not `...`).
struct Cancelled {};

/// Throws Cancelled when the job running on this thread has been cancelled (its key changed,
/// or the window is closing); does nothing on a thread that runs no job. Call it in long loops
/// of a job. parallel_tiles calls it before every tile, so every tiled render is cancellable.
void cancel_point();

/// The job a thread is running, as parallel_tiles sees it: its cancel flag and its tile count
/// (the HUD's percentage). nullptr on threads that run no job.
struct JobContext {
    std::atomic<bool> cancelled{false};
    std::atomic<long> tiles_done{0}, tiles_total{0};
    /// The clocks of the "has not returned" banner (student_part, engine_part): seconds of the
    /// engine's own work in this pass, and since when the student's code has been running.
    std::atomic<double> engine_s{0}, student_done_s{0};
    std::atomic<long long> student_from_ns{0};  ///< steady clock; 0: not in the student's code
    std::atomic<int> student_depth{0};          ///< student_part calls running (tiles nest)
};
JobContext* current_job();
/// parallel_tiles' pool threads take on the caller's job for the tiles they run.
void set_current_job(JobContext* job);

/// Runs f(), the student's code of the job running on this thread, on the banner's clock: the
/// window says "your code has not returned" only while f() runs, and only when it has run far
/// longer than the engine's own work on the same input (engine_part). Outside a job: just f().
template <class F> decltype(auto) student_part(F&& f);
/// Runs f(), the engine's own work on the input the job's student_part gets, and times it.
/// Run it first: the banner compares the student's code against it. `scale`: f did only a
/// sample of that work (every 4th pixel each way: 16), its time counts this many times.
template <class F> decltype(auto) engine_part(F&& f, double scale = 1);
/// How much longer than the engine's work the student's code may run before the banner says
/// it has not returned ("far longer": the solutions' code runs at most a few times the
/// engine's, measured by tests/window_check.sh), and the least time it waits in any case.
inline constexpr double alarm_ratio = 25, alarm_floor_s = 2.0, alarm_cancelled_s = 1.0;

/// What a job is, in the words of the course, for the HUD.
struct JobInfo {
    std::string what;  ///< "rendering the heatmaps"
    std::string task;  ///< the student's task whose code it runs ("lab02.t2"), or "" (engine)
};

/// One job as the HUD shows it.
struct JobStatus {
    JobInfo info;
    double seconds = 0;  ///< since the job started
    int pass = 0, passes = 1;
    double fraction = 0;     ///< of the current pass, from parallel_tiles' tiles (0 if untiled)
    bool cancelled = false;  ///< asked to stop but not yet returned: the student's code is stuck
    std::string error;       ///< set when the last job failed (its exception's message)
    double student_s = 0;    ///< how long the student's code has been running now (0: not)
    double engine_s = 0;     ///< the engine's own work on the same input, this pass
    /// True when the banner should say the student's code has not returned (see alarm_ratio).
    bool alarm() const;
};

/// The jobs of every Background, for the window.
std::vector<JobStatus> job_statuses();
/// True when no job is running or waiting to run.
bool jobs_idle();
/// Waits until no job is running (true) or `timeout_s` passes (false).
bool wait_for_jobs(double timeout_s);
/// Counts the results published so far (every pass of every job). The scripted driver waits
/// for it to change to time a key's first picture.
long results_published();
/// Waits until results_published() exceeds `count` or no job is running; false on timeout.
bool wait_for_result(long count, double timeout_s);
/// Asks every job to stop (the window is closing).
void cancel_all_jobs();
/// Called (from the worker thread) after each published result and each job's end: the window
/// sets it to wake its event loop.
void set_job_wake(std::function<void()> wake);

/// The most the student's code took against the engine's work on the same input, over every
/// pass that timed both (student_part, engine_part) since the start: {ratio, the job's what}.
/// The window check prints it, which proves the banner's margin on the solutions.
std::pair<double, std::string> worst_student_ratio();

namespace detail {
void student_begin(JobContext* job);
void student_end(JobContext* job);
void engine_add(JobContext* job, double seconds);
double now_s();

/// The type-erased worker behind Background<T>.
class Worker {
public:
    Worker();
    ~Worker();
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;
    using Work = std::function<std::shared_ptr<const void>(int pass)>;
    void want(const std::string& key, JobInfo info, int passes, Work work);
    std::shared_ptr<const void> latest() const;
    bool fresh() const;     ///< the latest result is of the key last wanted
    bool finished() const;  ///< ... and of its last pass
    void forget();          ///< drops the result and the wanted key (cancels the job)
    struct State;

private:
    std::shared_ptr<State> state_;
};
}  // namespace detail

/// A result computed off the window's thread. Ask for it with want() every frame (it does
/// nothing while the key is unchanged); draw latest(), which may still be a coarser pass or an
/// older key's result (say so on screen when !finished()). Hold the shared_ptr latest() gives
/// for as long as anything points into the result: the worker may publish a newer one at any
/// moment, and the older is freed as soon as nobody holds it.
template <class T> class Background {
public:
    /// Starts `work(pass)` for pass = 0 .. passes-1 on the worker thread when `key` differs
    /// from the key last wanted, cancelling the running job. Each pass's result replaces the
    /// previous one as soon as it is done. `work` runs on another thread: capture copies of
    /// what it reads, never references to state the window thread changes.
    void want(const std::string& key, JobInfo info, int passes, std::function<T(int pass)> work) {
        worker_.want(key, std::move(info), passes,
                     [w = std::move(work)](int pass) -> std::shared_ptr<const void> {
                         return std::make_shared<const T>(w(pass));
                     });
    }
    std::shared_ptr<const T> latest() const {
        return std::static_pointer_cast<const T>(worker_.latest());
    }
    bool fresh() const { return worker_.fresh(); }
    bool finished() const { return worker_.finished(); }
    void forget() { worker_.forget(); }

private:
    detail::Worker worker_;
};

template <class F> decltype(auto) student_part(F&& f) {
    JobContext* job = current_job();
    if (!job) return f();
    struct End {
        JobContext* job;
        ~End() { detail::student_end(job); }
    } end{job};
    detail::student_begin(job);
    return f();
}

template <class F> decltype(auto) engine_part(F&& f, double scale) {
    JobContext* job = current_job();
    if (!job) return f();
    struct End {
        JobContext* job;
        double scale, from = detail::now_s();
        ~End() { detail::engine_add(job, (detail::now_s() - from) * scale); }
    } end{job, scale};
    return f();
}

/// The usual passes of a progressive picture: pass 0 at 1/8 of the size, then 1/2, then full
/// (passes = 3); for sizes so small that a coarse pass gains nothing, fewer.
int progressive_passes(int width, int height);
/// The divisor of pass `pass` of `passes` (8, 2, 1 for three passes; 1 for the last).
int progressive_divisor(int pass, int passes);

}  // namespace kit
