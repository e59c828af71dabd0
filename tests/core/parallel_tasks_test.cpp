// run_tasks_in_parallel: every task once, failures kept as thrown by index, and two tasks really
// side by side when the pool has two threads.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <stdexcept>
#include <thread>
#include <vector>

#include "facecap/core/error.h"
#include "facecap/core/parallel_tasks.h"

namespace {

// Restores OpenCV's thread count when a test leaves.
class ThreadCount {
 public:
  explicit ThreadCount(int n) : saved_(cv::getNumThreads()) { cv::setNumThreads(n); }
  ~ThreadCount() { cv::setNumThreads(saved_); }

 private:
  int saved_;
};

}  // namespace

TEST(ParallelTasks, RunsEveryTaskOnce) {
  const ThreadCount threads(2);
  std::vector<std::atomic<int>> runs(57);
  const auto failures = facecap::run_tasks_in_parallel(57, [&](int i) { ++runs[static_cast<std::size_t>(i)]; });
  ASSERT_EQ(failures.size(), 57u);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].load(), 1) << "task " << i;
    EXPECT_FALSE(failures[i]) << "task " << i;
  }
  EXPECT_TRUE(facecap::run_tasks_in_parallel(0, [](int) { FAIL() << "no task to run"; }).empty());
}

// The lowest failing index is rethrown with its own type and kind, whichever thread failed first:
// a facecap::Error keeps its exit code (parallel_for_ alone would make it a cv::Exception).
TEST(ParallelTasks, RethrowsTheFirstFailureInIndexOrder) {
  const ThreadCount threads(2);
  for (int round = 0; round < 20; ++round) {
    std::atomic<int> ran{0};
    const auto failures = facecap::run_tasks_in_parallel(40, [&](int i) {
      ++ran;
      if (i == 31) throw std::runtime_error("late");
      if (i == 17) throw facecap::Error(facecap::ErrorKind::malformed, "task 17", "is bad");
    });
    EXPECT_EQ(ran.load(), 40);  // a failure does not stop the others
    try {
      facecap::rethrow_first(failures);
      FAIL() << "nothing rethrown";
    } catch (const facecap::Error& e) {
      EXPECT_EQ(e.kind(), facecap::ErrorKind::malformed);
      EXPECT_EQ(e.subject(), "task 17");
    }
  }
  EXPECT_NO_THROW(facecap::rethrow_first(facecap::run_tasks_in_parallel(3, [](int) {})));
}

// With two threads, task 0 and task 1 meet: each waits for the other. Run one after the other, the
// first would wait in vain (the bound only keeps a broken pool from hanging the test).
TEST(ParallelTasks, TwoThreadsRunTwoTasksAtOnce) {
  const ThreadCount threads(2);
  std::mutex m;
  std::condition_variable cv;
  int arrived = 0;
  bool met = true;
  facecap::rethrow_first(facecap::run_tasks_in_parallel(2, [&](int) {
    std::unique_lock<std::mutex> lock(m);
    ++arrived;
    cv.notify_all();
    if (!cv.wait_for(lock, std::chrono::seconds(20), [&] { return arrived == 2; })) met = false;
  }));
  EXPECT_TRUE(met) << "the two tasks never ran at the same time";
}

// With one thread the tasks run in order on the calling thread.
TEST(ParallelTasks, OneThreadRunsInOrder) {
  const ThreadCount threads(1);
  std::vector<int> order;
  const auto caller = std::this_thread::get_id();
  bool on_caller = true;
  facecap::rethrow_first(facecap::run_tasks_in_parallel(9, [&](int i) {
    order.push_back(i);
    on_caller = on_caller && std::this_thread::get_id() == caller;
  }));
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_TRUE(on_caller);
}
