// The weighted-sum kernel (texture_kernel.h), written once with OpenCV's universal intrinsics and
// compiled once per instruction-set level by facecap_simd_kernel() (blend/CMakeLists.txt; the
// scheme: core/cpu_features.h), never on its own.
#include "simd_intrinsics.h"

#include <math.h>

#include "texture_kernel.h"

namespace facecap::blend::detail::FACECAP_SIMD_NAMESPACE {

inline unsigned char round_saturate(float f) {
  const long r = lrintf(f);  // round half to even, as v_round does
  return static_cast<unsigned char>(r < 0 ? 0 : r > 255 ? 255 : r);
}

void weighted_sum_row(const unsigned char* base, float c0, const Term* terms, int count, unsigned char* dst, int len) {
  int x = 0;
#if CV_SIMD
  const int lanes = cv::v_uint8::nlanes;
  const cv::v_float32 vc0 = cv::vx_setall_f32(c0);
  for (; x <= len - lanes; x += lanes) {
    const cv::v_uint8 b = cv::vx_load(base + x);
    cv::v_uint16 h0, h1;
    cv::v_expand(b, h0, h1);
    cv::v_uint32 q0, q1, q2, q3;
    cv::v_expand(h0, q0, q1);
    cv::v_expand(h1, q2, q3);
    cv::v_float32 f0 = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q0)) * vc0;
    cv::v_float32 f1 = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q1)) * vc0;
    cv::v_float32 f2 = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q2)) * vc0;
    cv::v_float32 f3 = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q3)) * vc0;
    for (int k = 0; k < count; ++k) {
      cv::v_uint8 s = cv::vx_load(terms[k].row + x);
      if (terms[k].mask) s = cv::v_select(cv::vx_load(terms[k].mask + x), s, b);
      const cv::v_float32 ck = cv::vx_setall_f32(terms[k].coef);
      cv::v_expand(s, h0, h1);
      cv::v_expand(h0, q0, q1);
      cv::v_expand(h1, q2, q3);
      f0 = cv::v_fma(cv::v_cvt_f32(cv::v_reinterpret_as_s32(q0)), ck, f0);
      f1 = cv::v_fma(cv::v_cvt_f32(cv::v_reinterpret_as_s32(q1)), ck, f1);
      f2 = cv::v_fma(cv::v_cvt_f32(cv::v_reinterpret_as_s32(q2)), ck, f2);
      f3 = cv::v_fma(cv::v_cvt_f32(cv::v_reinterpret_as_s32(q3)), ck, f3);
    }
    const cv::v_int16 s0 = cv::v_pack(cv::v_round(f0), cv::v_round(f1));
    const cv::v_int16 s1 = cv::v_pack(cv::v_round(f2), cv::v_round(f3));
    cv::v_store(dst + x, cv::v_pack_u(s0, s1));
  }
#endif
  for (; x < len; ++x) {
    float f = c0 * static_cast<float>(base[x]);
    for (int k = 0; k < count; ++k) {
      const unsigned char s = terms[k].mask && !terms[k].mask[x] ? base[x] : terms[k].row[x];
      f += static_cast<float>(s) * terms[k].coef;
    }
    dst[x] = round_saturate(f);
  }
}

}  // namespace facecap::blend::detail::FACECAP_SIMD_NAMESPACE
