// The engine's one way to run in parallel: one pool of threads, kept from call to call, that
// parallel_for and parallel_tiles share; the default thread count; and Recycler, scratch memory
// kept between calls.
//
// Every call carries the caller's job (kit/background.hpp) to the threads that help it: a
// cancelled job stops before its next item, and the student_part / engine_part clocks see the
// work as the job's. The calling thread works too, so a call never waits idle; calls may nest
// (a tile that splits its work again) and may come from several threads at once (the window's
// job and its drawing): the pool's idle threads help whichever call wants them.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace kit {

/// The threads a call uses when asked for 0 (or fewer): one per core of this machine.
int default_threads();
/// `asked` when it is > 0, else default_threads().
inline int thread_count(int asked) { return asked > 0 ? asked : default_threads(); }

/// Runs work(index, worker) for every index in [0, count), each once, in index order as the
/// threads take them, on up to `threads` threads (0: all cores) of which the caller is one.
/// `worker` is in [0, min(threads, count)): one per thread of this call, for per-thread scratch.
/// Before each item it checks the caller's job (cancel_point). The first exception any item
/// throws stops the items not yet started and is rethrown here, once every thread is done.
void parallel_for(int count, int threads, const std::function<void(int index, int worker)>& work);

/// Runs work(x0, y0, x1, y1) over square tiles of a w x h image (rows of tiles, top to bottom),
/// on `threads` threads (0: all cores), as parallel_for; the job's tile count (the HUD's
/// percentage) counts them.
void parallel_tiles(int w, int h, int tile, int threads,
                    const std::function<void(int, int, int, int)>& work);

/// Objects of type T kept between calls (buffers whose pages are already faulted in): take
/// gives kept ones first, then new ones; give_back keeps at most `keep` of them. A Lease takes
/// one for a scope. Safe from any thread.
template <class T> class Recycler {
public:
    explicit Recycler(size_t keep) : keep_(keep) {}
    std::vector<std::unique_ptr<T>> take(size_t n) {
        std::vector<std::unique_ptr<T>> out;
        {
            std::lock_guard<std::mutex> lock(m_);
            while (out.size() < n && !free_.empty())
                out.push_back(std::move(free_.back())), free_.pop_back();
        }
        while (out.size() < n) out.push_back(std::make_unique<T>());
        return out;
    }
    void give_back(std::vector<std::unique_ptr<T>>& items) {
        std::lock_guard<std::mutex> lock(m_);
        for (auto& item : items)
            if (item && free_.size() < keep_) free_.push_back(std::move(item));
        items.clear();
    }
    class Lease {
    public:
        explicit Lease(Recycler& r) : from_(r), items_(r.take(1)) {}
        ~Lease() { from_.give_back(items_); }
        Lease(const Lease&) = delete;
        Lease& operator=(const Lease&) = delete;
        T& operator*() const { return *items_[0]; }
        T* operator->() const { return items_[0].get(); }

    private:
        Recycler& from_;
        std::vector<std::unique_ptr<T>> items_;
    };

private:
    std::mutex m_;
    std::vector<std::unique_ptr<T>> free_;
    size_t keep_;
};

}  // namespace kit
