#include "facecap/capture/take_recorder.h"

#include <algorithm>

#include "facecap/core/error.h"

namespace facecap::capture {

TakeRecorder::TakeRecorder(SessionWriter& writer, const RigDevices& devices, structured_light::PatternSequence sequence,
                           const PhotoAndScanOptions& options, CaptureHooks* hooks)
    : writer_(writer), capture_(devices, std::move(sequence), options, "take recorder"),
      hooks_(hooks ? hooks : &no_hooks_) {}

int TakeRecorder::plan_index(const std::string& name) const {
  const auto& plan = writer_.manifest().plan;
  const auto it = std::find(plan.begin(), plan.end(), name);
  if (it == plan.end()) throw Error(ErrorKind::usage, name, "is not a take of the session's plan");
  return static_cast<int>(it - plan.begin());
}

std::vector<std::string> TakeRecorder::remaining() const {
  std::vector<std::string> out;
  for (const auto& name : writer_.manifest().plan)
    if (!writer_.manifest().find(name)) out.push_back(name);
  return out;
}

CaptureSummary TakeRecorder::record(const std::string& name) {
  const int index = plan_index(name);
  if (writer_.manifest().find(name))
    throw Error(ErrorKind::inconsistent, name, "is already committed to " + writer_.dir().string());
  return capture_.record(writer_.take_dir(name), "scan", name, index, *hooks_, [&] { writer_.commit_take(name); });
}

}  // namespace facecap::capture
