#include "landmark_measures.h"

#include <sstream>

#include "facecap/fusion/ibug68.h"

namespace facecap::test {

LandmarkErrors landmark_errors(const std::vector<cv::Point2d>& found, const std::vector<cv::Point2d>& reference,
                               const std::vector<bool>& use) {
  LandmarkErrors e;
  std::map<std::string, int> region_count;
  double sum = 0, inner_sum = 0;
  int inner = 0;
  for (int i = 0; i < fusion::kIbugPoints; ++i) {
    if (!use.empty() && !use[i]) continue;
    const double d = cv::norm(found[i] - reference[i]);
    e.mean_offset += found[i] - reference[i];
    sum += d;
    ++e.compared;
    if (i >= fusion::kIbugFirstInner) inner_sum += d, ++inner;
    const std::string region(fusion::ibug_region(i));
    e.region_mean_px[region] += d;
    ++region_count[region];
  }
  for (auto& [region, total] : e.region_mean_px) total /= region_count[region];
  e.mean_px = e.compared ? sum / e.compared : 0;
  if (e.compared) e.mean_offset /= e.compared;
  e.inner_mean_px = inner ? inner_sum / inner : 0;
  e.normalised = e.mean_px / cv::norm(reference[fusion::kIbugOuterEyeRight] - reference[fusion::kIbugOuterEyeLeft]);
  return e;
}

std::string describe(const LandmarkErrors& e, double mm_per_px) {
  std::ostringstream out;
  out.precision(3);
  out << "mean " << e.mean_px << " px (" << 100 * e.normalised << " % of the outer-eye-corner distance), inner "
      << e.inner_mean_px << " px, over " << e.compared << " points, mean offset (" << e.mean_offset.x << ", "
      << e.mean_offset.y << ") px;";
  for (const auto& [region, px] : e.region_mean_px) {
    out << ' ' << region << ' ' << px << " px";
    if (mm_per_px > 0) out << " (" << px * mm_per_px << " mm)";
  }
  return out.str();
}

}  // namespace facecap::test
