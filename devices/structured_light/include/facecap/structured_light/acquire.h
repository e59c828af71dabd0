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
// Threads: runs on the calling thread; the camera and projector are used from it only.

#include <chrono>
#include <string>

#include "facecap/devices/camera.h"
#include "facecap/devices/projector.h"
#include "facecap/structured_light/scan_frames.h"

namespace facecap::structured_light {

struct AcquisitionOptions {
  std::chrono::milliseconds frame_timeout{3000};
  std::chrono::microseconds extra_settle{0};  // on top of the projector's own settle
  bool IsValid(std::string* error) const;
};

// Captures `sequence` (its patterns must be of the projector's size). Does not take ownership of
// the devices; leaves the projector blank and the camera stopped, also on failure.
// Throws facecap::Error: usage (options), inconsistent (projector size vs sequence, frames of
// changing size), timeout / disconnected / incomplete_frame (the devices), and, naming the pattern,
// incomplete_frame for a frame late, twice or missing.
ScanFrames acquire_sequence(devices::Camera& camera, devices::Projector& projector, const PatternSequence& sequence,
                            const AcquisitionOptions& options = {});

}  // namespace facecap::structured_light
