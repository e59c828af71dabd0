#include "facecap/capture/take_recorder.h"

#include <algorithm>

#include "facecap/core/error.h"

namespace facecap::capture {

namespace {

nlohmann::json describe_camera(const devices::Camera& camera) {
  const devices::CameraInfo i = camera.info();
  return {{"uri", i.uri}, {"vendor", i.vendor}, {"model", i.model}, {"serial", i.serial},
          {"sensor_width", i.sensor_width}, {"sensor_height", i.sensor_height}};
}

// What the recorder sets on the devices for every take, beside their identities.
nlohmann::json with_settings(nlohmann::json devices, const structured_light::PatternSequence& sequence,
                             const PhotoAndScanOptions& options) {
  devices["photo"]["settings"] = {{"photo_timeout_ms", options.photo_timeout.count()}};
  devices["range_camera"]["settings"] = nlohmann::json::object();
  if (options.range_exposure_us) devices["range_camera"]["settings"]["exposure_us"] = *options.range_exposure_us;
  devices["range_projector"]["settings"] = {{"sequence_frames", sequence.size()},
                                            {"gray_column_bits", sequence.column_bits()},
                                            {"gray_row_bits", sequence.row_bits()},
                                            {"phase_column_steps", sequence.phase_column_steps()},
                                            {"phase_row_steps", sequence.phase_row_steps()},
                                            {"phase_period_px", sequence.phase_column_period()}};
  return devices;
}

}  // namespace

nlohmann::json describe_devices(const RigDevices& devices) {
  nlohmann::json out = nlohmann::json::object();
  if (devices.photo) out["photo"] = describe_camera(*devices.photo);
  if (devices.range_camera) out["range_camera"] = describe_camera(*devices.range_camera);
  if (devices.projector) {
    const devices::ProjectorInfo p = devices.projector->info();
    out["range_projector"] = {{"uri", p.uri}, {"model", p.model}, {"width", p.width}, {"height", p.height},
                              {"settle_us", p.settle.count()}};
  }
  return out;
}

TakeRecorder::TakeRecorder(session::SessionStore& store, const RigDevices& devices, structured_light::PatternSequence sequence,
                           const PhotoAndScanOptions& options, CaptureHooks* hooks)
    : store_(store), capture_(devices, sequence, options, "take recorder"), hooks_(hooks ? hooks : &no_hooks_) {
  store_.record_devices(with_settings(describe_devices(devices), sequence, options));
}

int TakeRecorder::plan_index(const std::string& name) const {
  const auto& takes = store_.session().plan.takes;
  const auto it = std::find_if(takes.begin(), takes.end(), [&](const session::PlanTake& t) { return t.name == name; });
  if (it == takes.end()) throw Error(ErrorKind::usage, name, "is not a take of the session's plan");
  return static_cast<int>(it - takes.begin());
}

std::vector<std::string> TakeRecorder::remaining() const { return store_.session().remaining(); }

CaptureSummary TakeRecorder::record(const std::string& name) {
  const int index = plan_index(name);
  const session::PendingAttempt attempt = store_.begin_attempt(name);
  bool committed = false;
  std::map<std::string, double> qa;
  try {
    CaptureSummary summary = capture_.record(attempt.dir, "scan", name, index, attempt.number, *hooks_, [&] {
      if (qa_measure_) qa = qa_measure_(attempt.dir, name);
      const auto dir = store_.commit_attempt(attempt, qa);
      committed = true;
      return dir;
    });
    summary.qa = std::move(qa);
    return summary;
  } catch (const Error& e) {
    if (committed) throw;  // a hook failed after the commit: the attempt stands
    try {
      store_.fail_attempt(attempt, e.what());
    } catch (const Error&) {
      // The journal cannot take the failure either (a full disk): the attempt stays unrecorded,
      // which is what a crash would leave, and the first error is the one to report.
    }
    throw;
  }
}

}  // namespace facecap::capture
