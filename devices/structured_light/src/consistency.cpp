// The spatial-consistency pass after decoding (see consistency.h).
#include "facecap/structured_light/consistency.h"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/core/utility.hpp>

namespace facecap::structured_light {
namespace {

// 1 where the map jumps by more than `limit` to one of the 8 neighbours (sqrt(2) limit to the
// diagonal ones, which are that much further away). NaN compares false, so undecoded neighbours
// never mark anything.
void mark_jumps(const cv::Mat& map, float limit, cv::Mat& reject) {
  const int h = map.rows, w = map.cols;
  const float diagonal = limit * std::sqrt(2.0f);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& band) {
    for (int y = band.start; y < band.end; ++y) {
      const float* here = map.ptr<float>(y);
      const float* up = y > 0 ? map.ptr<float>(y - 1) : nullptr;
      const float* down = y + 1 < h ? map.ptr<float>(y + 1) : nullptr;
      std::uint8_t* out = reject.ptr<std::uint8_t>(y);
      // Each row writes only itself, reading its neighbours' values: rows stay independent.
      const float* lines[3] = {up, here, down};
      for (int x = 0; x < w; ++x) {
        const float c = here[x];
        bool jump = false;
        for (int dy = 0; dy < 3; ++dy) {
          if (!lines[dy]) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dy == 1 && dx == 0) || x + dx < 0 || x + dx >= w) continue;
            jump |= std::abs(lines[dy][x + dx] - c) > (dy != 1 && dx != 0 ? diagonal : limit);
          }
        }
        out[x] = static_cast<std::uint8_t>(out[x] | static_cast<std::uint8_t>(jump));
      }
    }
  });
}

}  // namespace

long reject_neighbour_jumps(Decoded& decoded, double max_column_jump_px, double max_row_jump_px) {
  const bool columns = max_column_jump_px > 0, rows = max_row_jump_px > 0;
  if (!columns && !rows) return 0;
  cv::Mat reject(decoded.column.size(), CV_8UC1, cv::Scalar(0));
  if (columns) mark_jumps(decoded.column, static_cast<float>(max_column_jump_px), reject);
  if (rows) mark_jumps(decoded.row, static_cast<float>(max_row_jump_px), reject);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  std::atomic<long> rejected{0};
  cv::parallel_for_(cv::Range(0, reject.rows), [&](const cv::Range& band) {
    long local = 0;
    for (int y = band.start; y < band.end; ++y) {
      const std::uint8_t* r = reject.ptr<std::uint8_t>(y);
      std::uint8_t* mask = decoded.mask.ptr<std::uint8_t>(y);
      float* col = decoded.column.ptr<float>(y);
      float* row = decoded.row.ptr<float>(y);
      float* conf = decoded.confidence.ptr<float>(y);
      for (int x = 0; x < reject.cols; ++x) {
        if (!r[x] || !mask[x]) continue;
        mask[x] = 0;
        col[x] = kNaN;
        row[x] = kNaN;
        conf[x] = 0;
        ++local;
      }
    }
    rejected += local;
  });
  return rejected;
}

}  // namespace facecap::structured_light
