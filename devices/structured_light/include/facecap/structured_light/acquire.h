#pragma once
// Synchronised acquisition of one pattern sequence over the Camera and Projector interfaces.
//
// For every pattern i: the projector shows it (show() returns once it is steady on the scene, the
// projector's settle included), an optional extra settle passes, the camera is triggered in software
// and its next frame is taken. The frame must carry pattern_index i: a frame of an earlier pattern
// is late, a second frame of the previous pattern is a duplicate, a frame of a later pattern means
// the one for i went missing, and no frame within the timeout is a timeout. Each of those fails the
// scan with facecap::Error naming the pattern, rather than letting a wrong frame be decoded.
//
// Hardware synchronisation (acquire_sequence_triggered): a pattern-sequence projector plays the
// whole sequence by itself and pulses its trigger output at the start of every pattern; the pulse
// drives the camera's hardware trigger input, so each exposure starts with its pattern and nothing
// on the host has to keep pace. The camera does not know the pattern, so frames are matched to
// patterns by trigger order: frame k of the stream is pattern k. That is only sound when every
// pulse gave exactly one frame, which is checked: fewer frames than patterns within the timeout
// (a missed trigger), a gap in the camera's frame counter (a dropped frame), a frame that names a
// different pattern, or any frame beyond the last pattern (a doubled trigger: from that point the
// order no longer says which frame belongs to which pattern) fails the scan.
//
// Threads: runs on the calling thread; the camera and projector are used from it only.

#include <chrono>
#include <string>

#include "facecap/devices/camera.h"
#include "facecap/devices/projector.h"
#include "facecap/structured_light/scan_frames.h"

namespace facecap::structured_light {

enum class Synchronisation { software, hardware };

struct AcquisitionOptions {
  std::chrono::milliseconds frame_timeout{3000};
  std::chrono::microseconds extra_settle{0};  // on top of the projector's own settle (software)
  // Hardware: after the last pattern's frame, how long to listen for a frame that must not come.
  std::chrono::milliseconds extra_frame_wait{200};
  bool IsValid(std::string* error) const;
};

// Captures `sequence` (its patterns must be of the projector's size). Does not take ownership of
// the devices; leaves the projector blank and the camera stopped, also on failure.
// Throws facecap::Error: usage (options), inconsistent (projector size vs sequence, frames of
// changing size), timeout / disconnected / incomplete_frame (the devices), and, naming the pattern,
// incomplete_frame for a frame late, twice or missing.
ScanFrames acquire_sequence(devices::Camera& camera, devices::Projector& projector, const PatternSequence& sequence,
                            const AcquisitionOptions& options = {});

// A projector that plays a loaded pattern sequence on its own, once, and pulses a trigger output
// at the start of every pattern's exposure (the DLPC350's pattern sequence with TRIG_OUT_1).
class TriggeringProjector {
 public:
  virtual ~TriggeringProjector() = default;
  virtual std::string uri() const = 0;
  virtual cv::Size size() const = 0;
  // Makes `sequence` the one play() shows. Throws facecap::Error (unsupported_setting when the
  // device cannot hold it, device errors).
  virtual void load(const PatternSequence& sequence) = 0;
  virtual void play() = 0;  // starts the loaded sequence once; returns at once
  virtual void stop() = 0;  // ends or aborts it and leaves the projector dark
};

// Captures `sequence` with the projector's trigger output wired into the camera's hardware trigger
// (see above). Same ownership and clean-up as acquire_sequence. Throws facecap::Error: usage,
// inconsistent (sizes), device errors, and incomplete_frame naming the pattern for a missed,
// doubled or dropped trigger.
ScanFrames acquire_sequence_triggered(devices::Camera& camera, TriggeringProjector& projector,
                                      const PatternSequence& sequence, const AcquisitionOptions& options = {});

}  // namespace facecap::structured_light
