// Which version of the weighted-sum kernel runs (texture_kernel.h).
#include <array>

#include "facecap/core/cpu_features.h"
#include "texture_kernel.h"

namespace facecap::blend::detail {

WeightedSumRow weighted_sum_row() {
  std::array<WeightedSumRow, kCpuLevelCount> built{&simd_baseline::weighted_sum_row};
#if FACECAP_SIMD_TEXTURE_KERNEL_AVX2
  built[static_cast<std::size_t>(CpuLevel::avx2)] = &simd_avx2::weighted_sum_row;
#endif
  return widest_built(built, widest_supported());
}

}  // namespace facecap::blend::detail
