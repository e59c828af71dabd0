#pragma once
// The live preview of the photo camera (docs/console.md, "Capture page"): while at least one page
// watches, a thread of its own grabs frames, encodes each as JPEG and hands the latest to every
// watcher (an MJPEG stream each), and publishes the frame rate once a second as a "preview" event.
//
// It grabs only through `gate`, which runs the grab only while the capture flow is not using the
// devices (WebFrontEnd::try_while_flow_idle): no frame is taken from the photo camera while a take
// is captured, and during a take the page shows the last frame.
//
// Threads: its own for grabbing; wait_frame() from any thread.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <thread>

#include "facecap/console/event_hub.h"

namespace facecap::console {

struct PreviewOptions {
  int max_width = 640;     // frames are scaled down to this width for the page
  double max_fps = 30;     // the pump never asks the camera for more
  int jpeg_quality = 80;
};

struct PreviewFrame {
  std::uint64_t number = 0;  // 1, 2, ...; 0: none yet
  std::string jpeg;
};

class PreviewPump {
 public:
  using Grab = std::function<cv::Mat()>;
  using Gate = std::function<bool(const std::function<void()>&)>;

  PreviewPump(Grab grab, Gate gate, EventHub& events, PreviewOptions options = {});
  ~PreviewPump();  // stops and joins
  PreviewPump(const PreviewPump&) = delete;
  PreviewPump& operator=(const PreviewPump&) = delete;

  // A watcher comes and goes: the pump grabs only while there is one.
  void watch();
  void unwatch();
  // The first frame after `after`, waiting up to `timeout`; number 0 when none came or stopping.
  PreviewFrame wait_frame(std::uint64_t after, std::chrono::milliseconds timeout);
  void stop();
  double fps() const;

 private:
  void run();
  void grab_one();
  void report_rate();

  Grab grab_;
  Gate gate_;
  EventHub& events_;
  PreviewOptions options_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  PreviewFrame latest_;
  int watchers_ = 0;
  bool stopping_ = false;
  double fps_ = 0;
  std::string error_;
  std::chrono::steady_clock::time_point last_frame_{};
  std::chrono::steady_clock::time_point last_report_{};
  std::thread thread_;
};

}  // namespace facecap::console
