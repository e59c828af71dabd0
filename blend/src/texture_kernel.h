#pragma once
// The per-row kernel every pixel rule reduces to: dst = saturate(round(c0 * base + sum_k coef_k *
// src_k)), where src_k is face k's row, or (emphasis) the neutral's byte wherever face k's mask
// byte is 0. Written once with OpenCV's universal intrinsics (texture_kernel.simd.cpp) and built
// for two of the instruction-set levels of core/cpu_features.h: the baseline (SSE2, 16 bytes a
// step) and avx2 (AVX2 + FMA, 32 bytes a step).

namespace facecap::blend::detail {

struct Term {
  const unsigned char* row;
  float coef;
  const unsigned char* mask;  // may be null
};

using WeightedSumRowFunction = void(const unsigned char* base, float c0, const Term* terms, int count,
                                    unsigned char* dst, int len);
using WeightedSumRow = WeightedSumRowFunction*;

// Each level's version; avx2 only where the build has it (FACECAP_SIMD_TEXTURE_KERNEL_AVX2).
namespace simd_baseline {
WeightedSumRowFunction weighted_sum_row;
}
namespace simd_avx2 {
WeightedSumRowFunction weighted_sum_row;
}
// The same by the names the tests compare them by.
inline constexpr WeightedSumRow weighted_sum_row_baseline = &simd_baseline::weighted_sum_row;
inline constexpr WeightedSumRow weighted_sum_row_avx2 = &simd_avx2::weighted_sum_row;

// The version for the level kernels run at (widest_supported(), core/cpu_features.h).
WeightedSumRow weighted_sum_row();

}  // namespace facecap::blend::detail
