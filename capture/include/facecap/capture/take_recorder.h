#pragma once
// Records the takes of a session through the devices: for each attempt of a take the still
// camera's photo and the range finder's pattern sequence (photo_and_scan.h), written into the
// attempt's folder and then committed to the session (session_store.h). The same code records from
// hardware (a camera beside a projector), from the virtual rig (sim://rig) and from a recorded
// session (replay://), so a recording made on any of them is made by the code a lab runs.
//
// Hooks (CaptureHooks) let the caller act at the take's instants: prompt the person before the
// photo, stage the virtual subject, write ground truth once the take is safe. Threads: everything,
// the devices' calls and the hooks included, runs on the calling thread. Ownership: the recorder
// does not take ownership of the store, the devices or the hooks; each must outlive it.
//
// QA: a measure set with set_qa_measure (take_qa.h's take_qa_measure) runs on every attempt's files
// once they are written and before the commit; its figures are journalled with the attempt and
// returned in CaptureSummary::qa. An attempt that fails QA is committed all the same: the operator
// decides whether to retake it, and a retake keeps both.

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "facecap/capture/photo_and_scan.h"
#include "facecap/session/session_store.h"
#include "facecap/structured_light/sequence.h"

namespace facecap::capture {

// What the session journal records of a rig's devices: each one's URI and identity.
nlohmann::json describe_devices(const RigDevices& devices);

// QA figures by name of the attempt whose files are in `attempt_dir`, for take `take`.
using TakeQaMeasure =
    std::function<std::map<std::string, double>(const std::filesystem::path& attempt_dir, const std::string& take)>;

class TakeRecorder {
 public:
  // `sequence` is what the range finder projects for every take; it must be of the projector's
  // size. Journals the devices (describe_devices) with what the recorder sets on them (the
  // sequence, the range camera's exposure) when they differ from the journal's last. Throws facecap::Error: usage (options, a device
  // missing), inconsistent (sizes), io.
  TakeRecorder(session::SessionStore& store, const RigDevices& devices, structured_light::PatternSequence sequence,
               const PhotoAndScanOptions& options = {}, CaptureHooks* hooks = nullptr);

  // Records a new attempt of take `name` of the plan and commits it; a retake keeps the earlier
  // attempts and counts unless the operator has marked one (SessionStore::mark_counted). Files are written before the commit, so an interruption
  // leaves the session as it was; an attempt that fails with an error (the QA measure's included)
  // is journalled as failed. Throws facecap::Error: usage (a name outside the plan), inconsistent
  // (the plan's max_attempts reached), the devices' errors, the QA measure's, io.
  CaptureSummary record(const std::string& name);

  // Measures QA on every later attempt before its commit; an empty function measures nothing
  // (the default: the attempts' qa stay empty).
  void set_qa_measure(TakeQaMeasure measure) { qa_measure_ = std::move(measure); }

  // The takes of the plan without a counted attempt, in plan order: what a resumed session records.
  std::vector<std::string> remaining() const;

 private:
  int plan_index(const std::string& name) const;

  session::SessionStore& store_;
  PhotoAndScan capture_;
  CaptureHooks* hooks_;
  CaptureHooks no_hooks_;
  TakeQaMeasure qa_measure_;
};

}  // namespace facecap::capture
