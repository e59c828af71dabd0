#pragma once
// The per-row kernel every pixel rule reduces to: dst = saturate(round(c0 * base + sum_k coef_k *
// src_k)), where src_k is face k's row, or (emphasis) the neutral's byte wherever face k's mask
// byte is 0. Built twice from one source (texture_kernel.inl) with OpenCV's universal intrinsics:
// for the x86-64 baseline (SSE2, 16 bytes a step) and for AVX2 + FMA (32 bytes a step), the latter
// chosen at run time when the CPU has it, as OpenCV's own dispatch does.

namespace facecap::blend::detail {

struct Term {
  const unsigned char* row;
  float coef;
  const unsigned char* mask;  // may be null
};

using WeightedSumRow = void (*)(const unsigned char* base, float c0, const Term* terms, int count, unsigned char* dst, int len);

void weighted_sum_row_baseline(const unsigned char* base, float c0, const Term* terms, int count, unsigned char* dst, int len);
void weighted_sum_row_avx2(const unsigned char* base, float c0, const Term* terms, int count, unsigned char* dst, int len);

// The fastest kernel this CPU runs.
WeightedSumRow weighted_sum_row();

}  // namespace facecap::blend::detail
