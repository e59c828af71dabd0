#include "facecap/fusion/registration.h"

#include <sstream>

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace {

// Runs `step`, naming the take in any facecap::Error it throws.
template <typename Step>
auto for_take(const std::string& take, Step&& step) {
  try {
    return step();
  } catch (const Error& e) {
    throw Error(e.kind(), "take " + take, e.subject() + ": " + e.problem());
  }
}

void check(const RegistrationOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "registration options", why);
}

}  // namespace

bool RegistrationOptions::IsValid(std::string* error) const {
  std::string why;
  if (!photo_scan.IsValid(&why)) why = "photo_scan: " + why;
  else if (!alignment.IsValid(&why)) why = "alignment: " + why;
  else if (!depth.IsValid(&why)) why = "depth: " + why;
  else if (alignment_stride < 1) why = "alignment_stride must be 1 or more";
  if (error) *error = why;
  return why.empty();
}

std::string TakeRegistration::FullReport() const {
  std::ostringstream o;
  o << take << ":\n  " << photo_scan.FullReport() << "  " << to_neutral.FullReport() << "  neutral_from_take "
    << neutral_from_take.angle() * 180 / M_PI << " deg, " << neutral_from_take.translation.norm() * 1000 << " mm\n  "
    << depth.FullReport();
  return o.str();
}

TakeRegistration register_neutral(const TakeCapture& neutral, const Rig& rig, const RegistrationOptions& options) {
  check(options);
  TakeRegistration out;
  out.take = neutral.name;
  out.photo_scan = for_take(neutral.name, [&] {
    return estimate_photo_from_scan(neutral.photo, neutral.scan, rig, options.photo_scan);
  });
  out.to_neutral.converged = true;
  out.depth = for_take(neutral.name, [&] {
    return depth_in_photo(neutral.scan, out.photo_scan.photo_from_scan, rig, options.depth);
  });
  return out;
}

TakeRegistration register_take(const TakeCapture& take, const cv::Mat& take_mask, const TakeCapture& neutral,
                               const TakeRegistration& neutral_registration, const cv::Mat& neutral_mask, const Rig& rig,
                               const RegistrationOptions& options) {
  check(options);
  TakeRegistration out;
  out.take = take.name;
  out.photo_scan = for_take(take.name, [&] {
    return estimate_photo_from_scan(take.photo, take.scan, rig, options.photo_scan);
  });
  out.to_neutral = for_take(take.name, [&] {
    const AreaPoints source =
        area_points(take.scan, out.photo_scan.photo_from_scan, rig, take_mask, options.alignment_stride);
    const AreaPoints target =
        area_points(neutral.scan, neutral_registration.photo_scan.photo_from_scan, rig, neutral_mask, 1);
    return align_areas(source, target, options.alignment);
  });
  out.neutral_from_take = out.to_neutral.target_from_source;
  out.depth = for_take(take.name, [&] {
    return depth_in_photo(take.scan, out.photo_scan.photo_from_scan, rig, options.depth);
  });
  return out;
}

}  // namespace facecap::fusion
