#pragma once
// Records the takes of a session through the devices: for each take the still camera's photo and
// the range finder's pattern sequence, written into the take's folder and then committed to the
// session (session.h). The same code records from hardware (a camera beside a projector), from the
// virtual rig (sim://rig) and from a recorded session (replay://), so a recording made on any of
// them is made by the code a lab runs.
//
// Hooks let the caller act at the take's instants: prompt the person before the photo, stage the
// virtual subject, write ground truth once the take is safe. Threads: everything, the devices'
// calls and the hooks included, runs on the calling thread. Ownership: the recorder does not take
// ownership of the writer, the devices or the hooks; each must outlive it.

#include <chrono>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "facecap/capture/session.h"
#include "facecap/devices/camera.h"
#include "facecap/devices/projector.h"
#include "facecap/structured_light/acquire.h"
#include "facecap/structured_light/sequence.h"

namespace facecap::capture {

// The devices of one rig; none is owned.
struct TakeDevices {
  devices::Camera* photo = nullptr;         // the still camera
  devices::Camera* range_camera = nullptr;  // the range finder's camera
  devices::Projector* projector = nullptr;  // the range finder's projector
};

struct TakeRecorderOptions {
  std::chrono::milliseconds photo_timeout{3000};  // longest wait for the photo
  structured_light::AcquisitionOptions scan;      // the range finder's pattern sequence

  bool IsValid(std::string* error) const;
};

// What a caller does at a take's instants; each defaults to nothing. `index` is the take's place
// in the session's plan. An exception thrown by a hook ends the take as a failure of the devices
// would: nothing of it is committed.
class TakeHooks {
 public:
  virtual ~TakeHooks() = default;
  virtual void before_photo(const std::string& take, int index);
  virtual void before_scan(const std::string& take, int index);
  // The take is committed: whatever the hook does now, the take is kept.
  virtual void after_commit(const std::string& take, int index, const std::filesystem::path& take_dir);
};

struct TakeSummary {
  std::string name;
  int index = 0;         // place in the plan
  cv::Size photo_size;   // pixels
  cv::Size scan_size;    // the range camera's frames
  int scan_frames = 0;
};

class TakeRecorder {
 public:
  // `sequence` is what the range finder projects for every take; it must be of the projector's
  // size. Throws facecap::Error: usage (options, a device missing), inconsistent (sizes).
  TakeRecorder(SessionWriter& writer, const TakeDevices& devices, structured_light::PatternSequence sequence,
               const TakeRecorderOptions& options = {}, TakeHooks* hooks = nullptr);

  // Records take `name` of the plan and commits it. Files are written before the commit, each
  // atomically, so an interruption leaves the take uncommitted and the session as it was.
  // Throws facecap::Error: usage (a name outside the plan), inconsistent (already committed), the
  // devices' errors, io.
  TakeSummary record(const std::string& name);

  // The takes of the plan not yet committed, in plan order: what a resumed session records.
  std::vector<std::string> remaining() const;

 private:
  int plan_index(const std::string& name) const;

  SessionWriter& writer_;
  TakeDevices devices_;
  structured_light::PatternSequence sequence_;
  TakeRecorderOptions options_;
  TakeHooks* hooks_;
  TakeHooks no_hooks_;
};

}  // namespace facecap::capture
