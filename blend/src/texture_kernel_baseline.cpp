// The weighted-sum kernel for the x86-64 baseline (and any other CPU OpenCV's intrinsics serve).
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>

#include "texture_kernel.h"

namespace facecap::blend::detail {

#define FACECAP_KERNEL_NAME weighted_sum_row_baseline
#include "texture_kernel.inl"
#undef FACECAP_KERNEL_NAME

WeightedSumRow weighted_sum_row() {
#if defined(FACECAP_HAVE_AVX2_KERNEL)
  static const WeightedSumRow chosen =
      cv::checkHardwareSupport(CV_CPU_AVX2) && cv::checkHardwareSupport(CV_CPU_FMA3) ? &weighted_sum_row_avx2 : &weighted_sum_row_baseline;
  return chosen;
#else
  return &weighted_sum_row_baseline;
#endif
}

}  // namespace facecap::blend::detail
