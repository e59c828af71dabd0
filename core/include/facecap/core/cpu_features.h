#pragma once
// The instruction-set levels facecap builds its SIMD kernels for, and the one this CPU runs them at.
//
// Every kernel uses the one scheme (docs/development.md, "SIMD kernels"):
// - Building: the kernel's source (NAME.simd.cpp) is compiled once per level it is written for, each
//   compilation a translation unit of its own with the level's -march, all of its code inside the
//   level's namespace FACECAP_SIMD_NAMESPACE (simd_baseline, simd_avx2, simd_avx512):
//   facecap_simd_kernel() in cmake/FacecapSimd.cmake.
// - Choosing: the caller asks widest_supported() for the level (or takes the one a test forces) and
//   runs the widest version it has that is not wider, widest_built().
//
// Why per-file flags rather than `#pragma GCC target` regions in one file: with the flags, the whole
// translation unit, the headers it includes and the compiler's own macros (__AVX2__, __AVX512BW__)
// agree on the level. OpenCV's universal intrinsics pick their register width from those macros when
// their header is read, so a pragma cannot widen them; and GCC vector extensions stay in vector
// registers only where every helper they pass through was compiled for the level (one compiled for
// the baseline and inlined into a target region is lowered to scalar code).
// Why the namespace: an inline function or template instantiated in two levels' files would be one
// symbol to the linker, which keeps either copy (the AVX-512 one, say) for every caller. In the
// level's namespace each level's copy has a name of its own. What a kernel file calls outside it
// (the standard library's inline helpers) must inline away: the kernel is a leaf.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace facecap {

// Narrowest first; cmake/FacecapSimd.cmake gives each its flags:
//   baseline  x86-64 (SSE2): what the rest of the program is built for;
//   avx2      x86-64-v3: AVX2, FMA, BMI1/2, F16C, LZCNT, MOVBE;
//   avx512    x86-64-v4: x86-64-v3 and AVX-512 F, BW, CD, DQ, VL.
enum class CpuLevel { baseline, avx2, avx512 };
inline constexpr std::size_t kCpuLevelCount = 3;

// "baseline", "avx2", "avx512", the names FACECAP_CPU_LEVEL takes.
std::string_view to_string(CpuLevel level) noexcept;
std::optional<CpuLevel> cpu_level_from_string(std::string_view name) noexcept;

// Whether this CPU, and the OS (which must save the wider registers), runs code built for `level`.
bool cpu_supports(CpuLevel level) noexcept;

// The level kernels run at when nobody asks for one: the widest the CPU supports, or narrower
// when the environment variable FACECAP_CPU_LEVEL names a narrower level, so that a test or a
// benchmark runs the narrower versions on a wide machine. Throws usage when FACECAP_CPU_LEVEL is set
// to something that is not a level's name.
CpuLevel widest_supported();

// One kernel's versions, indexed by CpuLevel, null where this build has none (a level its
// compiler or processor lacks, or one the kernel is not written for; the baseline is always built):
// the widest one not wider than `level`.
template <typename Version>
Version widest_built(const std::array<Version, kCpuLevelCount>& versions, CpuLevel level) {
  for (std::size_t i = static_cast<std::size_t>(level) + 1; i-- > 0;)
    if (versions[i]) return versions[i];
  return nullptr;
}

}  // namespace facecap
