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
};
JobContext* current_job();
/// parallel_tiles' pool threads take on the caller's job for the tiles they run.
void set_current_job(JobContext* job);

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

namespace detail {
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
/// older key's result (say so on screen when !finished()).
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

/// The usual passes of a progressive picture: pass 0 at 1/8 of the size, then 1/2, then full
/// (passes = 3); for sizes so small that a coarse pass gains nothing, fewer.
int progressive_passes(int width, int height);
/// The divisor of pass `pass` of `passes` (8, 2, 1 for three passes; 1 for the last).
int progressive_divisor(int pass, int passes);

}  // namespace kit
