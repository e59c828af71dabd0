#include "facecap/core/progress.h"

#include <cstdio>
#include <sstream>

#include "facecap/core/error.h"

namespace facecap {
namespace {

TerminalProgressSink& terminal_sink() {
  static TerminalProgressSink sink(ProgressStyle::none);
  return sink;
}

// The scope in force on this thread; null: the terminal sink, nothing to cancel.
thread_local ProgressSink* t_sink = nullptr;
thread_local const CancelToken* t_cancel = nullptr;

std::atomic<std::uint64_t> g_next_job{1};

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  std::ostringstream out;
  if (s >= 3600) out << s / 3600 << "h" << (s % 3600) / 60 << "m";
  else if (s >= 60) out << s / 60 << "m" << s % 60 << "s";
  else out << s << "s";
  return out.str();
}

}  // namespace

ProgressScope::ProgressScope(ProgressSink& sink, const CancelToken* cancel)
    : saved_sink_(t_sink), saved_cancel_(t_cancel) {
  t_sink = &sink;
  t_cancel = cancel;
}

ProgressScope::~ProgressScope() {
  t_sink = saved_sink_;
  t_cancel = saved_cancel_;
}

void set_progress_style(ProgressStyle style) { terminal_sink().style_ = style; }
ProgressStyle progress_style() { return terminal_sink().style_; }

void TerminalProgressSink::on_progress(const ProgressEvent& e) noexcept {
  const ProgressStyle style = style_.load();
  if (style == ProgressStyle::none || e.type == ProgressEvent::Type::started) return;
  const std::string& label = *e.label;
  if (e.type == ProgressEvent::Type::finished) {
    std::lock_guard lock(draw_mutex_);
    if (style == ProgressStyle::bar)
      std::fprintf(stderr, "\r%s\n", Progress::render_bar(label, e.done, e.total, e.elapsed_s, 30).c_str());
    else
      std::fprintf(stderr, "%s: %zu/%zu done in %s\n", label.c_str(), e.done, e.total,
                   format_duration(e.elapsed_s).c_str());
    return;
  }
  if (style == ProgressStyle::lines) {
    // A line at each tenth this step crossed (each crossing falls in exactly one step), not the last.
    const std::size_t tenth = e.total == 0 ? 10 : e.done * 10 / e.total;
    const std::size_t before = e.total == 0 ? 10 : e.previous * 10 / e.total;
    if (tenth <= before || tenth >= 10) return;
    std::lock_guard lock(draw_mutex_);
    std::fprintf(stderr, "%s: %zu/%zu\n", label.c_str(), e.done, e.total);
    return;
  }
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another thread is drawing; skipping one frame is fine
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  std::fprintf(stderr, "\r%s", Progress::render_bar(label, e.done, e.total, e.elapsed_s, 30).c_str());
  std::fflush(stderr);
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)),
      total_(total),
      job_(g_next_job.fetch_add(1)),
      sink_(t_sink ? t_sink : &terminal_sink()),
      cancel_(t_cancel),
      start_(std::chrono::steady_clock::now()) {
  sink_->on_progress(event(ProgressEvent::Type::started, 0, 0));
}

Progress::~Progress() { done(); }

ProgressEvent Progress::event(ProgressEvent::Type type, std::size_t done, std::size_t previous) const {
  ProgressEvent e;
  e.type = type;
  e.job = job_;
  e.label = &label_;
  e.done = done;
  e.previous = previous;
  e.total = total_;
  e.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return e;
}

std::string Progress::render_bar(const std::string& label, std::size_t done, std::size_t total, double elapsed_s,
                                 int width) {
  std::ostringstream out;
  out << label << "  " << done << "/" << total << " [";
  const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(fraction * width);
  for (int i = 0; i < width; ++i) out << (i < filled ? '#' : ' ');
  out << "]";
  if (done > 0 && done < total) {
    const double remaining = elapsed_s / static_cast<double>(done) * static_cast<double>(total - done);
    out << " ETA " << format_duration(remaining);
  } else if (done >= total) {
    out << " " << format_duration(elapsed_s);
  }
  return out.str();
}

void Progress::step(std::size_t count) {
  const std::size_t previous = done_.fetch_add(count);
  if (!finished_.load()) sink_->on_progress(event(ProgressEvent::Type::stepped, previous + count, previous));
  if (cancel_ && cancel_->cancelled()) throw Error(ErrorKind::cancelled, label_, "cancelled");
}

void Progress::done() {
  if (finished_.exchange(true)) return;
  const std::size_t n = done_.load();
  sink_->on_progress(event(ProgressEvent::Type::finished, n, n));
}

}  // namespace facecap
