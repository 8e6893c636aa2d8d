// The tracer's non-template parts: tiles over threads, stop-reason names, the shading model.
#include "kit/trace.hpp"

#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace kit {

const char* stop_reason_name(StopReason r) {
    switch (r) {
    case StopReason::hit: return "hit";
    case StopReason::miss: return "miss";
    case StopReason::budget: return "budget spent";
    case StopReason::bad_value: return "bad value (NaN)";
    }
    return "?";
}

vec3 shade_phong(vec3 p, vec3 n, vec3 eye, vec3 light) {
    vec3 colour(0.15f);
    vec3 L = normalize(light - p), V = normalize(eye - p), R = reflect(-L, n);
    float ndl = dot(n, L), rdv = dot(R, V);
    if (ndl > 0) colour += vec3(0.75f, 0.55f, 0.35f) * ndl;
    if (rdv > 0) colour += vec3(0.6f) * std::pow(rdv, 16.0f);
    return min(colour, vec3(1.0f));
}

void parallel_tiles(int w, int h, int tile, int threads,
                    const std::function<void(int, int, int, int)>& work) {
    if (w <= 0 || h <= 0) return;
    const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
    const int count = tiles_x * tiles_y;
    int n = threads > 0 ? threads : int(std::thread::hardware_concurrency());
    n = std::max(1, std::min(n, count));
    std::atomic<int> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
        for (int i; !failed && (i = next++) < count;) {
            int x0 = (i % tiles_x) * tile, y0 = (i / tiles_x) * tile;
            try {
                work(x0, y0, std::min(x0 + tile, w), std::min(y0 + tile, h));
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
                failed = true;
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < n; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace kit
