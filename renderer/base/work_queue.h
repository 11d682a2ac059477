#pragma once
// Jobs run in order on one worker thread, at most `depth` of them waiting: `render` encodes and
// writes a frame there while it simulates and draws the next. A job's exception reaches the
// caller at its next push() or at finish(), and no later job runs.
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace bubble {

class WorkQueue {
public:
    explicit WorkQueue(size_t depth) : depth_(depth), worker_([this] { run(); }) {}
    ~WorkQueue() {
        {
            std::lock_guard lock(mutex_);
            closing_ = true;
        }
        changed_.notify_all();
        worker_.join();
    }
    WorkQueue(const WorkQueue&) = delete;
    WorkQueue& operator=(const WorkQueue&) = delete;

    void push(std::function<void()> job) {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return jobs_.size() < depth_ || error_; });
        rethrow(lock);
        jobs_.push_back(std::move(job));
        changed_.notify_all();
    }
    // Waits for every job pushed so far.
    void finish() {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return (jobs_.empty() && !busy_) || error_; });
        rethrow(lock);
    }

private:
    void rethrow(std::unique_lock<std::mutex>&) {
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    }
    void run() {
        std::unique_lock lock(mutex_);
        for (;;) {
            changed_.wait(lock, [&] { return !jobs_.empty() || closing_; });
            if (jobs_.empty()) return; // closing, all done
            std::function<void()> job = std::move(jobs_.front());
            jobs_.pop_front();
            busy_ = true;
            lock.unlock();
            std::exception_ptr error;
            try {
                job();
            } catch (...) {
                error = std::current_exception();
            }
            lock.lock();
            busy_ = false;
            if (error) {
                error_ = error;
                jobs_.clear();
            }
            changed_.notify_all();
        }
    }

    const size_t depth_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::function<void()>> jobs_;
    std::exception_ptr error_;
    bool busy_ = false, closing_ = false;
    std::thread worker_;
};

} // namespace bubble
