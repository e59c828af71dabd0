#include "facecap/capture/photo_and_scan.h"

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/structured_light/scan_frames.h"

namespace facecap::capture {
namespace fs = std::filesystem;

void CaptureHooks::before_attempt(const std::string&, int, int) {}
void CaptureHooks::before_photo(const std::string&, int) {}
void CaptureHooks::before_scan(const std::string&, int) {}
void CaptureHooks::after_commit(const std::string&, int, const fs::path&) {}

bool PhotoAndScanOptions::IsValid(std::string* error) const {
  std::string why;
  if (photo_timeout.count() <= 0) why = "photo_timeout must be positive";
  else if (!scan.IsValid(&why)) why = "scan: " + why;
  else if (range_exposure_us && !(*range_exposure_us > 0)) why = "range_exposure_us must be positive";
  else if (exposure_control && !exposure_control->IsValid(&why)) why = "exposure control: " + why;
  if (error) *error = why;
  return why.empty();
}

PhotoAndScan::PhotoAndScan(const RigDevices& devices, structured_light::PatternSequence sequence,
                           const PhotoAndScanOptions& options, const std::string& what)
    : devices_(devices), sequence_(std::move(sequence)), options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, what + " options", why);
  if (!devices.photo || !devices.range_camera || !devices.projector)
    throw Error(ErrorKind::usage, what, "needs a still camera, a range camera and a projector");
  const devices::ProjectorInfo projector = devices.projector->info();
  if (projector.width != sequence_.width() || projector.height != sequence_.height())
    throw Error(ErrorKind::inconsistent, projector.uri,
                "is " + std::to_string(projector.width) + "x" + std::to_string(projector.height) +
                    " but the scan sequence is for " + std::to_string(sequence_.width()) + "x" +
                    std::to_string(sequence_.height()));
}

CaptureSummary PhotoAndScan::record(const fs::path& dir, const std::string& scan_folder, const std::string& name,
                                    int index, int attempt, CaptureHooks& hooks,
                                    const std::function<fs::path()>& commit) const {
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (ec) throw Error(ErrorKind::io, dir.string(), "cannot clear an uncommitted attempt: " + ec.message());
  ensure_directory(dir);

  hooks.before_attempt(name, index, attempt);
  hooks.before_photo(name, index);
  const devices::Frame photo = devices_.photo->capture(options_.photo_timeout);
  if (photo.image.empty()) throw Error(ErrorKind::incomplete_frame, devices_.photo->info().uri, "delivered an empty photo");
  write_image(dir / "photo.png", photo.image);

  hooks.before_scan(name, index);
  if (options_.range_exposure_us) devices_.range_camera->set_exposure_us(*options_.range_exposure_us);
  std::optional<structured_light::SequenceExposure> exposure;
  if (options_.exposure_control)
    exposure = structured_light::control_exposure(*devices_.range_camera, *devices_.projector, *options_.exposure_control,
                                                  options_.scan);
  const structured_light::ScanFrames scan =
      structured_light::acquire_sequence(*devices_.range_camera, *devices_.projector, sequence_, options_.scan);
  structured_light::write_scan_frames(dir / scan_folder, scan.sequence, scan.images, exposure);

  const fs::path committed = commit();
  hooks.after_commit(name, index, committed);
  return {name, index, photo.image.size(), scan.images.front().size(), static_cast<int>(scan.images.size()), {}};
}

}  // namespace facecap::capture
