// The weighted-sum kernel for AVX2 + FMA, compiled with -mavx2 -mfma (blend/CMakeLists.txt).
// OpenCV's headers enable their 256-bit intrinsics only inside OpenCV's own build, so this file says
// what the flags give it, and CV_CPU_DISPATCH_MODE puts the intrinsics in their own namespace
// (cv::hal_AVX2), as OpenCV's dispatched sources do, so they never mix with the baseline ones.
#define CV_CPU_DISPATCH_MODE AVX2
#include <immintrin.h>
#define CV_AVX 1
#define CV_AVX2 1
#define CV_FMA3 1
#define CV_POPCNT 1
#define CV_SSE4_1 1
#define CV_SSE4_2 1
#define CV_SSSE3 1
#define CV_SSE3 1
#include <math.h>
#include <opencv2/core/hal/intrin.hpp>

#include "texture_kernel.h"

#if !CV_SIMD256
#error "texture_kernel_avx2.cpp must be built with -mavx2 -mfma"
#endif

namespace facecap::blend::detail {

#define FACECAP_KERNEL_NAME weighted_sum_row_avx2
#include "texture_kernel.inl"
#undef FACECAP_KERNEL_NAME

}  // namespace facecap::blend::detail
