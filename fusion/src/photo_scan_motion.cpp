#include "facecap/fusion/photo_scan_motion.h"

#include <cmath>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/fusion/face_box.h"
#include "feature_motion.h"
#include "photometric_alignment.h"

namespace facecap::fusion {
namespace sl = structured_light;

namespace {

void check_sizes(const cv::Mat& photo, const sl::RangeScan& scan, const Rig& rig) {
  const CameraModel& p = rig.require("photo").model;
  const CameraModel& r = rig.require("range_camera").model;
  if (photo.cols != p.width() || photo.rows != p.height() || scan.xyz.cols != r.width() || scan.xyz.rows != r.height())
    throw Error(ErrorKind::inconsistent, "photo vs scan", "the photo or the scan is not of the rig's camera sizes");
}

}  // namespace

bool PhotoScanOptions::IsValid(std::string* error) const {
  std::string why;
  if (max_features < 10) why = "max_features must be 10 or more";
  else if (!(ratio > 0 && ratio <= 1)) why = "ratio must be in (0, 1]";
  else if (!(search_radius > 0 && search_radius <= 1)) why = "search_radius must be in (0, 1]";
  else if (!(ransac_px > 0)) why = "ransac_px must be positive";
  else if (min_inliers < 6) why = "min_inliers must be 6 or more (PnP needs them)";
  else if (!(max_motion_deg > 0 && max_motion_mm > 0)) why = "max_motion_deg and max_motion_mm must be positive";
  else if (!(min_correlation >= -1 && min_correlation < 1)) why = "min_correlation must be in [-1, 1)";
  if (error) *error = why;
  return why.empty();
}

std::string PhotoScanMotion::FullReport() const {
  std::ostringstream o;
  o << "photo vs scan: " << scan_features << " scan and " << photo_features << " photo features, " << matches
    << " matches, " << inliers << " inliers (" << feature_rms_px << " px RMS)" << (from_features ? "" : ", not used")
    << "; photometric: " << photometric_samples << " points, " << photometric_rms << " RMS, correlation "
    << photometric_correlation << "; motion " << photo_from_scan.angle() * 180 / M_PI
    << " deg, " << photo_from_scan.translation.norm() * 1000 << " mm\n";
  return o.str();
}

PhotoScanMotion estimate_photo_from_scan(const cv::Mat& photo, const sl::RangeScan& scan, const Rig& rig,
                                         const PhotoScanOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "photo-scan options", why);
  const RigDevice& photo_dev = rig.require("photo");
  check_sizes(photo, scan, rig);
  PhotoScanMotion out;
  const cv::Mat grey = grey8(photo);
  const std::optional<Rigid3d> start = detail::feature_motion(grey, scan, photo_dev, options, out);
  out.from_features = start.has_value();
  const detail::PhotometricResult refined =
      detail::refine_photometric(grey, scan, rig, start.value_or(Rigid3d::identity()), options.photometric);
  out.photometric_samples = refined.samples;
  out.photometric_rms = refined.rms;
  out.photometric_correlation = refined.correlation;
  out.photo_from_scan = refined.photo_from_scan;
  const double degrees = out.photo_from_scan.angle() * 180 / M_PI, mm = out.photo_from_scan.translation.norm() * 1000;
  if (refined.samples < 100 || refined.correlation < options.min_correlation || degrees > options.max_motion_deg ||
      mm > options.max_motion_mm)
    throw Error(ErrorKind::malformed, "photo vs scan",
                "the photo and the scan's white frame do not agree on one face (" + std::to_string(refined.samples) +
                    " points compared, correlation " + std::to_string(refined.correlation) + ", motion " + std::to_string(degrees) + " deg, " + std::to_string(mm) + " mm)");
  return out;
}

}  // namespace facecap::fusion
