// Which version of the G-buffer span kernel runs (gbuffer_kernel.h).
#include <array>

#include "facecap/core/cpu_features.h"
#include "gbuffer_kernel.h"

namespace facecap::blend::render::detail {

DrawSpan draw_span() {
  std::array<DrawSpan, kCpuLevelCount> built{&simd_baseline::draw_span};
#if FACECAP_SIMD_GBUFFER_KERNEL_AVX2
  built[static_cast<std::size_t>(CpuLevel::avx2)] = &simd_avx2::draw_span;
#endif
  return widest_built(built, widest_supported());
}

}  // namespace facecap::blend::render::detail
