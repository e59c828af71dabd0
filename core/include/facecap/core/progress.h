#pragma once
// Progress of a long job (decoding, rendering, solving), reported on stderr only.
//
// The executable picks the style once at start-up (set_progress_style): on a terminal a bar with
// counts and an ETA, redrawn in place; otherwise plain lines at each tenth when asked to be
// verbose, or nothing. Library code only creates Progress objects; it never decides the style.
// step() may be called from any thread.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace facecap {

enum class ProgressStyle { none, lines, bar };

void set_progress_style(ProgressStyle style);
ProgressStyle progress_style();

class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();  // finishes the bar if done() was not called
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void step(std::size_t count = 1);
  void done();

  // The text a bar shows for `done` of `total` after `elapsed` seconds ("label  12/42 [####   ] ETA 3s").
  static std::string render_bar(const std::string& label, std::size_t done, std::size_t total, double elapsed_s,
                                int width);

 private:
  void draw(std::size_t done_count, bool final_line);

  std::string label_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
  std::size_t last_tenth_ = 0;
  bool finished_ = false;
};

}  // namespace facecap
