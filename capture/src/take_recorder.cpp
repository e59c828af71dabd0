#include "facecap/capture/take_recorder.h"

#include <algorithm>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/structured_light/scan_frames.h"

namespace facecap::capture {
namespace fs = std::filesystem;

void TakeHooks::before_photo(const std::string&, int) {}
void TakeHooks::before_scan(const std::string&, int) {}
void TakeHooks::after_commit(const std::string&, int, const fs::path&) {}

bool TakeRecorderOptions::IsValid(std::string* error) const {
  std::string why;
  if (photo_timeout.count() <= 0) why = "photo_timeout must be positive";
  else if (!scan.IsValid(&why)) why = "scan: " + why;
  if (error) *error = why;
  return why.empty();
}

TakeRecorder::TakeRecorder(SessionWriter& writer, const TakeDevices& devices, structured_light::PatternSequence sequence,
                           const TakeRecorderOptions& options, TakeHooks* hooks)
    : writer_(writer), devices_(devices), sequence_(std::move(sequence)), options_(options),
      hooks_(hooks ? hooks : &no_hooks_) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "take recorder options", why);
  if (!devices.photo || !devices.range_camera || !devices.projector)
    throw Error(ErrorKind::usage, "take recorder", "needs a still camera, a range camera and a projector");
  const devices::ProjectorInfo projector = devices.projector->info();
  if (projector.width != sequence_.width() || projector.height != sequence_.height())
    throw Error(ErrorKind::inconsistent, projector.uri,
                "is " + std::to_string(projector.width) + "x" + std::to_string(projector.height) +
                    " but the scan sequence is for " + std::to_string(sequence_.width()) + "x" +
                    std::to_string(sequence_.height()));
}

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

TakeSummary TakeRecorder::record(const std::string& name) {
  const int index = plan_index(name);
  if (writer_.manifest().find(name))
    throw Error(ErrorKind::inconsistent, name, "is already committed to " + writer_.dir().string());
  // What an interrupted attempt left here was never committed; a shorter sequence must not leave
  // its frames beside this one's.
  const fs::path dir = writer_.take_dir(name);
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (ec) throw Error(ErrorKind::io, dir.string(), "cannot clear an uncommitted attempt: " + ec.message());
  ensure_directory(dir);

  hooks_->before_photo(name, index);
  const devices::Frame photo = devices_.photo->capture(options_.photo_timeout);
  if (photo.image.empty()) throw Error(ErrorKind::incomplete_frame, devices_.photo->info().uri, "delivered an empty photo");
  write_image(dir / "photo.png", photo.image);

  hooks_->before_scan(name, index);
  const structured_light::ScanFrames scan =
      structured_light::acquire_sequence(*devices_.range_camera, *devices_.projector, sequence_, options_.scan);
  structured_light::write_scan_frames(dir / "scan", scan.sequence, scan.images);

  writer_.commit_take(name);
  hooks_->after_commit(name, index, dir);
  return {name, index, photo.image.size(), scan.images.front().size(), static_cast<int>(scan.images.size())};
}

}  // namespace facecap::capture
