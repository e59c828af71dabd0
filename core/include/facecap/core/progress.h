#pragma once
// Progress of a long job (decoding, rendering, solving), and the means to stop it.
//
// Library code only creates Progress objects and steps them; where the events go is the caller's
// choice. A Progress reports to the sink in force on the thread that created it: the one a
// ProgressScope installed there, else the process's default, the terminal sink (stderr only: on a
// terminal a bar with counts and an ETA, redrawn in place; otherwise plain lines at each tenth when
// asked to be verbose, or nothing), whose style the executable picks once (set_progress_style).
//
// Cancelling: a ProgressScope may carry a CancelToken. Once it is cancelled, the next step() of
// any Progress created under that scope throws facecap::Error of kind `cancelled` (exit 130,
// docs/errors.md), so a job ends at its next step, by the same unwinding as any other error.
// step() may be called from any thread; the sink receives the events of one Progress from the
// threads that step it.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>

namespace facecap {

struct ProgressEvent {
  enum class Type { started, stepped, finished };
  Type type = Type::started;
  std::uint64_t job = 0;      // tells concurrent jobs apart: unique per Progress in this process
  const std::string* label = nullptr;
  std::size_t done = 0;       // steps done so far
  std::size_t previous = 0;   // steps done before this event (done - the step's count)
  std::size_t total = 0;
  double elapsed_s = 0;
};

// Receives progress events. Called from the threads that step a job, possibly at once from
// several: a sink that keeps state guards it. It must not throw.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  virtual void on_progress(const ProgressEvent& event) noexcept = 0;
};

// A caller's request to stop the jobs of a scope; cancel() may be called from any thread.
class CancelToken {
 public:
  void cancel() noexcept { cancelled_.store(true); }
  bool cancelled() const noexcept { return cancelled_.load(); }

 private:
  std::atomic<bool> cancelled_{false};
};

// Makes `sink` (and `cancel`, when given) the ones of every Progress created on this thread while
// the scope lives; scopes nest. Neither is owned: both must outlive the jobs started under it.
class ProgressScope {
 public:
  explicit ProgressScope(ProgressSink& sink, const CancelToken* cancel = nullptr);
  ~ProgressScope();
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;

 private:
  ProgressSink* saved_sink_;
  const CancelToken* saved_cancel_;
};

enum class ProgressStyle { none, lines, bar };

// The terminal sink's style (the process's default sink).
void set_progress_style(ProgressStyle style);
ProgressStyle progress_style();

// The terminal as a sink: what the process's default sink draws, in the style it is given.
class TerminalProgressSink : public ProgressSink {
 public:
  explicit TerminalProgressSink(ProgressStyle style) : style_(style) {}
  void on_progress(const ProgressEvent& event) noexcept override;

 private:
  std::atomic<ProgressStyle> style_;
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point last_draw_{};
  friend void set_progress_style(ProgressStyle style);
  friend ProgressStyle progress_style();
};

class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();  // finishes the job if done() was not called
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Counts `count` steps and reports them. Throws facecap::Error (cancelled, naming the label) when
  // the scope's CancelToken has been cancelled.
  void step(std::size_t count = 1);
  void done();

  // The text a bar shows for `done` of `total` after `elapsed` seconds ("label  12/42 [####   ] ETA 3s").
  static std::string render_bar(const std::string& label, std::size_t done, std::size_t total, double elapsed_s,
                                int width);

 private:
  ProgressEvent event(ProgressEvent::Type type, std::size_t done, std::size_t previous) const;

  std::string label_;
  std::size_t total_;
  std::uint64_t job_;
  ProgressSink* sink_;
  const CancelToken* cancel_;
  std::atomic<std::size_t> done_{0};
  std::atomic<bool> finished_{false};
  std::chrono::steady_clock::time_point start_;
};

}  // namespace facecap
