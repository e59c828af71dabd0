// OpenCV's universal intrinsics for a kernel written once and compiled once per instruction-set
// level by facecap_simd_kernel() (blend/CMakeLists.txt; the scheme: core/cpu_features.h). Include
// it first in such a NAME.simd.cpp, and in nothing else.
//
// OpenCV's headers enable their 256-bit intrinsics only inside OpenCV's own build (from its
// configuration, not from the compiler's macros), so the avx2 build says what its flags give it,
// and CV_CPU_DISPATCH_MODE puts those intrinsics in a namespace of their own (cv::hal_AVX2), as
// OpenCV's dispatched sources do, so that they never mix with the baseline ones.
#pragma once

#if defined(__AVX2__) && defined(__FMA__)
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
#endif

#include <opencv2/core/hal/intrin.hpp>

#if defined(__AVX2__) && !CV_SIMD256
#error "OpenCV's 256-bit intrinsics are off in a SIMD kernel's avx2 build"
#endif
