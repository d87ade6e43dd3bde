// ThreadSanitizer builds only (MAV_SANITIZE=thread): replaces OpenCV's parallel_for_ thread pool
// with one made of std::thread, compiled with TSan.
//
// Why: Debian's OpenCV runs cv::parallel_for_ bodies on its TBB pool, which is not built with
// TSan, so TSan sees neither the hand-off of a body to a worker nor the join: every write a worker
// makes in this project's loop bodies (the renderer's shade pass, the depth map's observe) and the
// caller's later read of it are reported as races, and nothing about real races between the
// stripes of one loop can be learnt. With this pool every stripe still runs on its own thread, and
// thread start and join are the happens-before edges TSan knows: a report left is a real race.
//
// Loaded by every binary of the TSan build (cmake/MavTsanParallelBackend.cmake); installs itself
// from a load-time constructor, before main and before any other thread exists, as
// cv::parallel::setParallelForBackend requires.

#include <opencv2/core.hpp>
#include <opencv2/core/parallel/parallel_backend.hpp>

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace {

class StdThreadParallelFor final : public cv::parallel::ParallelForAPI {
 public:
  void parallel_for(int tasks, FN_parallel_for_body_cb_t body, void* data) override {
    if (tasks <= 0) return;
    const int workers = std::min(tasks, threads_);
    std::atomic<int> next_task{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto run = [&](int thread_index) {
      thread_index_ = thread_index;
      try {
        for (int task = next_task.fetch_add(1); task < tasks; task = next_task.fetch_add(1)) {
          body(task, task + 1, data);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
      thread_index_ = 0;
    };
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(workers - 1));
    for (int i = 1; i < workers; ++i) pool.emplace_back(run, i);
    run(0);
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  }

  int getThreadNum() const override { return thread_index_; }
  int getNumThreads() const override { return threads_; }

  /// OpenCV's meaning: 0 (or 1) runs every loop serially in the caller, a negative count restores
  /// the default.
  int setNumThreads(int n) override {
    const int previous = threads_;
    threads_ = n < 0 ? default_threads() : std::max(1, n);
    return previous;
  }

  const char* getName() const override { return "mav-tsan-std-thread"; }

 private:
  /// At least two, so that a one-core machine still runs stripes concurrently for TSan to check.
  static int default_threads() { return std::max(2, static_cast<int>(std::thread::hardware_concurrency())); }

  int threads_ = default_threads();
  static thread_local int thread_index_;
};

thread_local int StdThreadParallelFor::thread_index_ = 0;

__attribute__((constructor)) void install_std_thread_parallel_for() {
  cv::parallel::setParallelForBackend(std::make_shared<StdThreadParallelFor>(), /*propagateNumThreads=*/false);
}

}  // namespace
