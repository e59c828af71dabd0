#pragma once
// Records the takes of a session through the devices: for each take the still camera's photo and
// the range finder's pattern sequence (photo_and_scan.h), written into the take's folder and then
// committed to the session (session.h). The same code records from hardware (a camera beside a
// projector), from the virtual rig (sim://rig) and from a recorded session (replay://), so a
// recording made on any of them is made by the code a lab runs.
//
// Hooks (CaptureHooks) let the caller act at the take's instants: prompt the person before the
// photo, stage the virtual subject, write ground truth once the take is safe. Threads: everything,
// the devices' calls and the hooks included, runs on the calling thread. Ownership: the recorder
// does not take ownership of the writer, the devices or the hooks; each must outlive it.

#include <filesystem>
#include <string>
#include <vector>

#include "facecap/capture/photo_and_scan.h"
#include "facecap/capture/session.h"
#include "facecap/structured_light/sequence.h"

namespace facecap::capture {

class TakeRecorder {
 public:
  // `sequence` is what the range finder projects for every take; it must be of the projector's
  // size. Throws facecap::Error: usage (options, a device missing), inconsistent (sizes).
  TakeRecorder(SessionWriter& writer, const RigDevices& devices, structured_light::PatternSequence sequence,
               const PhotoAndScanOptions& options = {}, CaptureHooks* hooks = nullptr);

  // Records take `name` of the plan and commits it. Files are written before the commit, each
  // atomically, so an interruption leaves the take uncommitted and the session as it was.
  // Throws facecap::Error: usage (a name outside the plan), inconsistent (already committed), the
  // devices' errors, io.
  CaptureSummary record(const std::string& name);

  // The takes of the plan not yet committed, in plan order: what a resumed session records.
  std::vector<std::string> remaining() const;

 private:
  int plan_index(const std::string& name) const;

  SessionWriter& writer_;
  PhotoAndScan capture_;
  CaptureHooks* hooks_;
  CaptureHooks no_hooks_;
};

}  // namespace facecap::capture
