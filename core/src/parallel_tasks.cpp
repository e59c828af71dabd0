#include "facecap/core/parallel_tasks.h"

#include <algorithm>
#include <opencv2/core/utility.hpp>

namespace facecap {

std::vector<std::exception_ptr> run_tasks_in_parallel(int count, const std::function<void(int)>& task) {
  std::vector<std::exception_ptr> failures(static_cast<std::size_t>(std::max(count, 0)));
  if (count <= 0) return failures;
  // Each task writes only its own slot, and parallel_for_ returns after every stripe has: no lock.
  cv::parallel_for_(
      cv::Range(0, count),
      [&](const cv::Range& range) {
        for (int i = range.start; i < range.end; ++i) {
          try {
            task(i);
          } catch (...) {
            failures[static_cast<std::size_t>(i)] = std::current_exception();
          }
        }
      },
      static_cast<double>(count));
  return failures;
}

void rethrow_first(const std::vector<std::exception_ptr>& failures) {
  for (const std::exception_ptr& failure : failures)
    if (failure) std::rethrow_exception(failure);
}

}  // namespace facecap
