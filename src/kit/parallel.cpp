// The engine's thread pool (kit/parallel.hpp). Threads are started once and kept: a pruned
// frame of the classic scene is a few milliseconds, and a new thread also starts with cold
// thread-local buffers and a malloc arena of its own.
#include "kit/parallel.hpp"

#include "kit/background.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <list>
#include <stdexcept>
#include <thread>

namespace kit {

int default_threads() {
    static const int n = std::max(1, int(std::thread::hardware_concurrency()));
    return n;
}

namespace {

/// One parallel_for call: its items, the threads it may still take, and its first error.
struct Batch {
    const std::function<void(int, int)>& work;
    const int count;
    JobContext* const job;  // the caller's (nullptr outside a job)
    int helpers_wanted;     // pool threads it may still take (under the pool's lock)
    int helpers_joined = 0, helpers_running = 0;
    std::atomic<int> next{0};
    std::atomic<bool> failed{false};
    std::mutex error_mutex;
    std::exception_ptr error;

    /// Takes items until none is left (or one failed), as thread `worker` of this call.
    void drain(int worker) {
        JobContext* const before = current_job();
        set_current_job(job);
        for (int i; !failed.load(std::memory_order_relaxed) && (i = next++) < count;) {
            try {
                cancel_point();
                work(i, worker);
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
                failed = true;
            }
        }
        set_current_job(before);
    }
    bool wants_help() const { return helpers_joined < helpers_wanted && next < count; }
};

class Pool {
public:
    static Pool& get() {
        static Pool pool;
        return pool;
    }

    void run(Batch& b) {
        {
            std::lock_guard<std::mutex> lock(m_);
            while (int(threads_.size()) < b.helpers_wanted)
                threads_.emplace_back([this] { loop(); });
            open_.push_back(&b);
        }
        wake_.notify_all();
        b.drain(0);
        std::unique_lock<std::mutex> lock(m_);
        open_.remove(&b);  // no thread joins it any more
        done_.wait(lock, [&] { return b.helpers_running == 0; });
    }

    ~Pool() {
        {
            std::lock_guard<std::mutex> lock(m_);
            stop_ = true;
        }
        wake_.notify_all();
        for (std::thread& t : threads_) t.join();
    }

private:
    Batch* wanting() const {
        for (Batch* b : open_)
            if (b->wants_help()) return b;
        return nullptr;
    }
    void loop() {
        std::unique_lock<std::mutex> lock(m_);
        for (;;) {
            Batch* b = nullptr;
            wake_.wait(lock, [&] { return stop_ || (b = wanting()) != nullptr; });
            if (stop_) return;
            const int worker = ++b->helpers_joined;
            ++b->helpers_running;
            lock.unlock();
            b->drain(worker);
            lock.lock();
            if (--b->helpers_running == 0) done_.notify_all();
        }
    }
    std::mutex m_;
    std::condition_variable wake_, done_;
    std::vector<std::thread> threads_;
    std::list<Batch*> open_;
    bool stop_ = false;
};

}  // namespace

void parallel_for(int count, int threads, const std::function<void(int, int)>& work) {
    if (count <= 0) return;
    const int n = std::min(thread_count(threads), count);
    Batch b{work, count, current_job(), n - 1};
    if (n == 1) b.drain(0);
    else Pool::get().run(b);
    if (b.error) std::rethrow_exception(b.error);
}

void parallel_tiles(int w, int h, int tile, int threads,
                    const std::function<void(int, int, int, int)>& work) {
    if (tile <= 0) throw std::invalid_argument("parallel_tiles: the tile size must be > 0");
    if (w <= 0 || h <= 0) return;
    const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
    const int count = tiles_x * tiles_y;
    // A job's render (kit/background.hpp) counts its tiles for the HUD.
    JobContext* const job = current_job();
    if (job) job->tiles_total += count;
    parallel_for(count, threads, [&](int i, int) {
        const int x0 = (i % tiles_x) * tile, y0 = (i / tiles_x) * tile;
        work(x0, y0, std::min(x0 + tile, w), std::min(y0 + tile, h));
        if (job) ++job->tiles_done;
    });
}

}  // namespace kit
