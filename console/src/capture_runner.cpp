#include "facecap/console/capture_runner.h"

#include <chrono>

#include "facecap/core/error.h"
#include "facecap/core/progress.h"

namespace facecap::console {
namespace {

// Forwards a job's progress to the pages, at most ten events a second per job and always its
// start and end, so a scan of dozens of frames does not flood the stream.
class EventProgressSink final : public ProgressSink {
 public:
  explicit EventProgressSink(EventHub& events) : events_(events) {}
  void on_progress(const ProgressEvent& e) noexcept override {
    try {
      const auto now = std::chrono::steady_clock::now();
      {
        std::lock_guard lock(mutex_);
        if (e.type == ProgressEvent::Type::stepped && now - last_ < std::chrono::milliseconds(100)) return;
        last_ = now;
      }
      const char* type = e.type == ProgressEvent::Type::started ? "started"
                         : e.type == ProgressEvent::Type::finished ? "finished" : "stepped";
      events_.publish("progress", {{"job", e.job}, {"label", e.label ? *e.label : ""}, {"type", type},
                                   {"done", e.done}, {"total", e.total}});
    } catch (...) {
      // A sink must not throw: a lost progress event is only a bar that jumps.
    }
  }

 private:
  EventHub& events_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
};

std::string summary_line(const capture::CaptureFlowResult& r) {
  std::string line = std::to_string(r.accepted.size()) + " take(s) accepted";
  if (!r.skipped.empty()) line += ", " + std::to_string(r.skipped.size()) + " skipped";
  if (r.remaining.empty()) return line + "; the session is complete";
  return line + "; " + std::to_string(r.remaining.size()) + " left (start the console again to resume)";
}

}  // namespace

CaptureRunner::CaptureRunner(session::SessionStore& store, capture::CaptureRecorders recorders, WebFrontEnd& front,
                             EventHub& events, capture::CaptureFlowOptions options)
    : store_(store), recorders_(std::move(recorders)), front_(front), events_(events), options_(std::move(options)) {}

CaptureRunner::~CaptureRunner() { join(); }

void CaptureRunner::start() { thread_ = std::thread([this] { run(); }); }

void CaptureRunner::join() {
  if (thread_.joinable()) thread_.join();
}

void CaptureRunner::run() {
  EventProgressSink sink(events_);
  ProgressScope scope(sink);
  front_.begin_flow();
  try {
    result_ = capture::CaptureFlow(store_, recorders_, front_, options_).run();
    front_.end_flow("done", summary_line(*result_));
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::cancelled) failure_ = e;
    front_.end_flow(e.kind() == ErrorKind::cancelled ? "stopped" : "failed", e.what());
  } catch (const std::exception& e) {
    failure_ = Error(ErrorKind::internal, "console", e.what());
    front_.end_flow("failed", std::string("internal error: ") + e.what());
  }
}

}  // namespace facecap::console
