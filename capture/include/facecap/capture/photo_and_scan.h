#pragma once
// One photo and one range scan through a rig's devices: what a session's take and a calibration
// pose both record (take_recorder.h, calibration_recorder.h). The still camera's photo is written
// as photo.png and the range finder's pattern sequence as a raw scan folder, each file atomically,
// into a folder the recorder commits only afterwards.
//
// Threads: everything, the devices' calls and the hooks included, runs on the calling thread.
// Ownership: nothing here owns the devices or the hooks; each must outlive its user.

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "facecap/devices/camera.h"
#include "facecap/devices/projector.h"
#include "facecap/structured_light/acquire.h"
#include "facecap/structured_light/exposure_control.h"
#include "facecap/structured_light/sequence.h"

namespace facecap::capture {

// The devices of one rig; none is owned.
struct RigDevices {
  devices::Camera* photo = nullptr;         // the still camera
  devices::Camera* range_camera = nullptr;  // the range finder's camera
  devices::Projector* projector = nullptr;  // the range finder's projector
};

struct PhotoAndScanOptions {
  std::chrono::milliseconds photo_timeout{3000};  // longest wait for the photo
  structured_light::AcquisitionOptions scan;      // the range finder's pattern sequence
  // Set on the range camera before every scan when given: a calibration board's white paper
  // clips at an exposure that suits skin. The camera keeps it afterwards.
  std::optional<double> range_exposure_us;
  // When given, the range camera's exposure is set from white frames before every scan, for the
  // face in front of it (structured_light/exposure_control.h), after range_exposure_us, which is
  // then where the control starts from; the scan's sequence.json records it.
  std::optional<structured_light::ExposureControlOptions> exposure_control;

  bool IsValid(std::string* error) const;
};

// What a caller does at the instants of a take or a calibration pose: prompt the person before
// the photo, stage the virtual subject or board, write ground truth once the capture is safe.
// Each defaults to nothing. `name` and `index` are the take's (its place in the plan) or the
// pose's. An exception thrown by a hook ends the capture as a failure of the devices would:
// nothing of it is committed.
class CaptureHooks {
 public:
  virtual ~CaptureHooks() = default;
  // Before anything of attempt `attempt` (1, 2, ... per take; a calibration pose's is 1) is
  // captured: devices that reproduce or seed captures by take and attempt (the virtual rig's
  // noise, a session's replay) learn here what they are about to serve (docs/devices.md).
  virtual void before_attempt(const std::string& name, int index, int attempt);
  virtual void before_photo(const std::string& name, int index);
  virtual void before_scan(const std::string& name, int index);
  // The capture is committed into `dir`: whatever the hook does now, it is kept.
  virtual void after_commit(const std::string& name, int index, const std::filesystem::path& dir);
};

struct CaptureSummary {
  std::string name;
  int index = 0;        // the take's place in the plan, or the pose's index
  cv::Size photo_size;  // pixels
  cv::Size scan_size;   // the range camera's frames
  int scan_frames = 0;
  std::map<std::string, double> qa;  // the take's QA figures (take_qa.h) when the recorder measures them
};

// The devices, the sequence they record and the options, checked once.
class PhotoAndScan {
 public:
  // `sequence` must be of the projector's size. `what` names the recorder in errors. Throws
  // facecap::Error: usage (options, a device missing), inconsistent (sizes).
  PhotoAndScan(const RigDevices& devices, structured_light::PatternSequence sequence, const PhotoAndScanOptions& options,
               const std::string& what);

  // Clears `dir` (what an interrupted attempt left there was never committed, and a shorter
  // sequence must not leave its frames beside this one's), writes dir/photo.png and the scan into
  // dir/`scan_folder`, calling the hooks before the attempt (`attempt`) and before each, then calls `commit`, which returns the folder
  // the capture is in once committed, and the hooks' after_commit with that folder. Throws
  // facecap::Error: the devices' errors, incomplete_frame (an empty photo), io, and what `commit`
  // throws.
  CaptureSummary record(const std::filesystem::path& dir, const std::string& scan_folder, const std::string& name,
                        int index, int attempt, CaptureHooks& hooks,
                        const std::function<std::filesystem::path()>& commit) const;

 private:
  RigDevices devices_;
  structured_light::PatternSequence sequence_;
  PhotoAndScanOptions options_;
};

}  // namespace facecap::capture
