#pragma once
// Independent tasks (a frame to read, a file to write) side by side on OpenCV's thread pool, with
// their exceptions kept as thrown. cv::parallel_for_ alone would turn a facecap::Error into a
// cv::Exception and lose its kind, and with it the documented exit code (docs/errors.md).
//
// One task per stripe, so the pool hands them to whichever thread is free; cv::setNumThreads(1)
// runs them in order on the calling thread. Called from inside another parallel_for_ body, the
// tasks run in order on that thread (OpenCV runs nested loops serially).

#include <exception>
#include <functional>
#include <vector>

namespace facecap {

// Runs task(0) .. task(count - 1), each once, and returns when all have finished: what each threw,
// null where it finished normally. Every task runs even when an earlier one failed.
std::vector<std::exception_ptr> run_tasks_in_parallel(int count, const std::function<void(int)>& task);

// Rethrows the first non-null exception, so that callers report the failure a loop in order would
// have met first, whichever thread met it first. Returns when there is none.
void rethrow_first(const std::vector<std::exception_ptr>& failures);

}  // namespace facecap
