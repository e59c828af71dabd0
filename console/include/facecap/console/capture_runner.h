#pragma once
// The capture flow (capture/capture_flow.h) on a thread of its own, driven by the console's front
// end (web_front_end.h), with the progress of its long steps (a scan's frames, QA) published as
// "progress" events. The flow's end, whatever it is, becomes the front end's last state: "done"
// (the plan finished or the operator quit after a take), "stopped" (the operator quit before a take,
// or the console stopped) or "failed" (a device or the disk failed; the line says which).
//
// Threads: result() and failure() once join() has returned. Ownership: the store, recorders' targets and front end must outlive the runner.

#include <optional>
#include <thread>

#include "facecap/capture/capture_flow.h"
#include "facecap/console/event_hub.h"
#include "facecap/console/web_front_end.h"
#include "facecap/core/error.h"

namespace facecap::console {

class CaptureRunner {
 public:
  CaptureRunner(session::SessionStore& store, capture::CaptureRecorders recorders, WebFrontEnd& front,
                EventHub& events, capture::CaptureFlowOptions options);
  ~CaptureRunner();  // joins
  CaptureRunner(const CaptureRunner&) = delete;
  CaptureRunner& operator=(const CaptureRunner&) = delete;

  void start();
  void join();
  // What the flow returned, once it has ended without an error.
  const std::optional<capture::CaptureFlowResult>& result() const { return result_; }
  // The error the flow ended with, when it was not a stop (a device, the disk).
  const std::optional<Error>& failure() const { return failure_; }

 private:
  void run();

  session::SessionStore& store_;
  capture::CaptureRecorders recorders_;
  WebFrontEnd& front_;
  EventHub& events_;
  capture::CaptureFlowOptions options_;
  std::optional<capture::CaptureFlowResult> result_;
  std::optional<Error> failure_;
  std::thread thread_;
};

}  // namespace facecap::console
