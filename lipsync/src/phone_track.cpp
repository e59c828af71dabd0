#include "facecap/lipsync/phone_track.h"

#include <cmath>

#include "facecap/core/error.h"

namespace facecap::lipsync {

namespace {
constexpr double kRoundingSlack_s = 0.001;  // aligners write times rounded to the millisecond or the frame
}

void validate_track(const PhoneTrack& track) {
  double previous_end = 0;
  for (const TimedUnit& u : track.units) {
    const std::string where = "unit " + std::to_string(u.position) + " ('" + u.label + "')";
    if (!std::isfinite(u.start_s) || !std::isfinite(u.end_s) || u.start_s < 0)
      throw Error(ErrorKind::malformed, track.source, where + ": its times must be finite and not negative");
    if (u.end_s < u.start_s) throw Error(ErrorKind::malformed, track.source, where + ": it ends before it starts");
    if (u.start_s < previous_end - kRoundingSlack_s)
      throw Error(ErrorKind::malformed, track.source, where + ": it starts before the previous unit ends (times go backwards)");
    previous_end = u.end_s;
  }
  if (!std::isfinite(track.duration_s) || track.duration_s < previous_end - kRoundingSlack_s)
    throw Error(ErrorKind::malformed, track.source, "the track is shorter than its last unit");
}

}  // namespace facecap::lipsync
