#pragma once
// Work spread over the machine's cores: body(i) for every i in [0, count), items interleaved
// over the threads. An exception thrown by any item reaches the caller (the first one, after
// every thread has stopped), instead of terminating the process from a worker thread.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace bubble {

template <typename Body> void parallelFor(size_t count, Body&& body) {
    const size_t threads = std::max<size_t>(1, std::min<size_t>(std::thread::hardware_concurrency(), count));
    std::exception_ptr first_error;
    std::mutex error_mutex;
    std::atomic<bool> failed{false};
    auto work = [&](size_t t) {
        try {
            for (size_t i = t; i < count && !failed.load(std::memory_order_relaxed); i += threads) body(i);
        } catch (...) {
            std::lock_guard lock(error_mutex);
            if (!first_error) first_error = std::current_exception();
            failed = true;
        }
    };
    std::vector<std::thread> workers;
    for (size_t t = 1; t < threads; ++t) workers.emplace_back(work, t);
    work(0);
    for (auto& w : workers) w.join();
    if (first_error) std::rethrow_exception(first_error);
}

} // namespace bubble
