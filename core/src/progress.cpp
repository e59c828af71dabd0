#include "facecap/core/progress.h"

#include <cstdio>
#include <sstream>

namespace facecap {
namespace {

std::atomic<ProgressStyle> g_style{ProgressStyle::none};

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  std::ostringstream out;
  if (s >= 3600) out << s / 3600 << "h" << (s % 3600) / 60 << "m";
  else if (s >= 60) out << s / 60 << "m" << s % 60 << "s";
  else out << s << "s";
  return out.str();
}

}  // namespace

void set_progress_style(ProgressStyle style) { g_style = style; }
ProgressStyle progress_style() { return g_style; }

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { done(); }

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
  const std::size_t now_done = done_.fetch_add(count) + count;
  if (g_style.load() != ProgressStyle::none) draw(now_done, false);
}

void Progress::done() {
  std::lock_guard lock(draw_mutex_);
  if (finished_) return;
  finished_ = true;
  const ProgressStyle style = g_style.load();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (style == ProgressStyle::bar) {
    std::fprintf(stderr, "\r%s\n", render_bar(label_, done_.load(), total_, elapsed, 30).c_str());
  } else if (style == ProgressStyle::lines) {
    std::fprintf(stderr, "%s: %zu/%zu done in %s\n", label_.c_str(), done_.load(), total_,
                 format_duration(elapsed).c_str());
  }
}

void Progress::draw(std::size_t done_count, bool final_line) {
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;  // another thread is drawing; skipping one frame is fine
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (g_style.load() == ProgressStyle::bar) {
    if (!final_line && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    std::fprintf(stderr, "\r%s", render_bar(label_, done_count, total_, elapsed, 30).c_str());
    std::fflush(stderr);
  } else {
    const std::size_t tenth = total_ == 0 ? 10 : done_count * 10 / total_;
    if (tenth <= last_tenth_ || tenth >= 10) return;
    last_tenth_ = tenth;
    std::fprintf(stderr, "%s: %zu/%zu\n", label_.c_str(), done_count, total_);
  }
}

}  // namespace facecap
