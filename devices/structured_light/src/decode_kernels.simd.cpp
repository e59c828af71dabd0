// The decoder's kernels (decode.cpp), written once and compiled once per instruction-set level by
// facecap_simd_kernel() (devices/structured_light/CMakeLists.txt; the scheme: core/cpu_features.h),
// never on its own. The vector code has to be compiled for its level from the start: GCC lowers
// vector operations wider than the target's registers, or helpers compiled for the baseline and
// inlined later, to scalar code. Each build ends in `kernel_set`, the table of its versions that
// decode.cpp picks from.
#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <type_traits>
#include <utility>

#include "decode_kernels.h"

// The register width of the level this file is built for, from its -march.
#if defined(__AVX512BW__)
#define FACECAP_LANES_BYTES 64
#elif defined(__AVX2__)
#define FACECAP_LANES_BYTES 32
#else
#define FACECAP_LANES_BYTES 16
#endif
#define FACECAP_INLINE [[gnu::always_inline]] inline

namespace facecap::structured_light::detail::FACECAP_SIMD_NAMESPACE {


// GCC vector extensions, one register of lanes. Comparisons give lanes of all
// ones or zero (Mask), so every select is branch-free.
template <typename Acc>
struct Lanes {
  typedef Acc V __attribute__((vector_size(FACECAP_LANES_BYTES)));
  typedef std::make_signed_t<Acc> Mask __attribute__((vector_size(FACECAP_LANES_BYTES)));
};

template <typename V>
FACECAP_INLINE V vmax(V a, V b) {
  return a > b ? a : b;
}
template <typename V>
FACECAP_INLINE V vmin(V a, V b) {
  return a < b ? a : b;
}
template <typename V>
FACECAP_INLINE V sat_sub(V a, V b) {  // max(a - b, 0)
  return vmax(a, b) - b;
}
template <typename V>
FACECAP_INLINE V sat_add(V a, V b) {  // min(a + b, the type's top)
  return a + vmin(b, static_cast<V>(~a));
}
// `n` lanes from p (n < all: the rest zero; only a row's last, partial
// register).
template <typename V, typename Acc>
FACECAP_INLINE V load(const Acc* p, int n) {
  V v{};
  std::memcpy(&v, p, static_cast<std::size_t>(n) * sizeof(Acc));
  return v;
}
template <typename V, typename Acc>
FACECAP_INLINE void store(Acc* p, V v, int n) {
  std::memcpy(p, &v, static_cast<std::size_t>(n) * sizeof(Acc));
}
// A 0/1 flag buffer as a mask, and back.
template <typename Acc>
FACECAP_INLINE typename Lanes<Acc>::Mask load_flag(const Acc* p, int n) {
  using V = typename Lanes<Acc>::V;
  return load<V>(p, n) != V{};
}
template <typename Acc, typename Mask>
FACECAP_INLINE void store_flag(Acc* p, Mask m, int n) {
  using V = typename Lanes<Acc>::V;
  store(p, std::bit_cast<V>(m) & static_cast<Acc>(1), n);
}

// Binary of a Gray code that fills the lane (prefix xor from the top bit down).
template <typename V>
FACECAP_INLINE V prefix_xor(V v) {
  for (unsigned shift = 1; shift < 8 * sizeof(v[0]); shift *= 2) v ^= v >> shift;
  return v;
}

// True when every lane is set: one movemask of the bytes (the generic form, word by word out of
// the register, costs a dozen instructions).
template <typename Mask>
FACECAP_INLINE bool all_lanes(Mask m) {
#if FACECAP_LANES_BYTES == 64
  return _mm512_movepi8_mask(reinterpret_cast<__m512i>(m)) == ~0ull;
#elif FACECAP_LANES_BYTES == 32
  return _mm256_movemask_epi8(reinterpret_cast<__m256i>(m)) == -1;
#else
  return _mm_movemask_epi8(reinterpret_cast<__m128i>(m)) == 0xffff;
#endif
}

// The band's rows of up to kGroupStreams frames, for one pass.
template <typename Acc>
struct Sources {
  const Acc* row[kGroupStreams];
  FACECAP_INLINE Sources(const BandPlan<Acc>& r, const int* streams, int count, int band_row) {
    for (int i = 0; i < count; ++i) row[i] = r.streams[streams[i]] + band_row * r.steps[streams[i]];
  }
};

// Pass 1: the brightest and darkest of hf[first, first + count) (count <=
// kGroupStreams), into hi, lo.
template <typename Acc>
FACECAP_INLINE void extremes_register(const Sources<Acc>& src, int count, bool first, Acc* hi_row, Acc* lo_row, int x,
                                      int n) {
  using V = typename Lanes<Acc>::V;
  V hi = first ? V{} : load<V>(hi_row + x, n);
  V lo = first ? ~V{} : load<V>(lo_row + x, n);
  for (int i = 0; i < count; ++i) {
    const V v = load<V>(src.row[i] + x, n);
    hi = vmax(hi, v);
    lo = vmin(lo, v);
  }
  store(hi_row + x, hi, n);
  store(lo_row + x, lo, n);
}
template <typename Acc>
FACECAP_INLINE void extremes_pass(const BandPlan<Acc>& r, int w, int rows, int first, int count) {
  constexpr int kLanes = FACECAP_LANES_BYTES / sizeof(Acc);
  for (int row = 0; row < rows; ++row) {
    const Sources<Acc> src(r, r.hf + first, count, row);
    Acc* hi_row = r.hi + row * w;
    Acc* lo_row = r.lo + row * w;
    int x = 0;
    for (; x + kLanes <= w; x += kLanes) extremes_register(src, count, first == 0, hi_row, lo_row, x, kLanes);
    if (x < w) extremes_register(src, count, first == 0, hi_row, lo_row, x, w - x);
  }
}

// The per-pixel bounds of the rule of decode.h that the plane passes test, from the light:
//   a bit is certain where min(p, q) <= lo_bound and max(p, q) >= hi_bound, and
//   faint where |p - q| < faint_below.
// Where the direct light dominates (or the pixel is unlit, and fails anyway), every bit is certain
// (lo_bound = top, hi_bound = 0) and p vs q decides; below min_bit_contrast it is faint. Elsewhere a
// bit is certain when it is 0 (p <= d and q >= g) or 1 (p >= g and q <= d); since d <= g there, that
// is min(p, q) <= d and max(p, q) >= g, and the bit of a certain pair is p > q again. Faint bits are
// counted where the direct light dominates only.
template <typename Acc>
FACECAP_INLINE void store_bounds(const BandPlan<Acc>& r, int j, int n, typename Lanes<Acc>::V d,
                                 typename Lanes<Acc>::V g, typename Lanes<Acc>::Mask strong,
                                 typename Lanes<Acc>::Mask lit) {
  using V = typename Lanes<Acc>::V;
  const V zero{};
  const auto sure = strong | ~lit;
  store(r.lo_bound + j, sure ? ~zero : d, n);
  store(r.hi_bound + j, sure ? zero : g, n);
  store(r.faint_below + j, strong ? zero + static_cast<Acc>(r.min_contrast) : zero, n);
}
// The same from the buffers, where the caller separated the light (projector black b > 0).
template <typename Acc>
FACECAP_INLINE void bounds_pass(const BandPlan<Acc>& r, int w, int rows) {
  constexpr int kLanes = FACECAP_LANES_BYTES / sizeof(Acc);
  const int all = w * rows;
  for (int j = 0; j < all; j += kLanes) {
    const int n = std::min(kLanes, all - j);
    store_bounds(r, j, n, load<typename Lanes<Acc>::V>(r.d + j, n), load<typename Lanes<Acc>::V>(r.g + j, n),
                 load_flag(r.strong + j, n), load_flag(r.lit + j, n));
  }
}

// Rows from a band's row `row` to the same row of the next band, whose frame rows the passes
// prefetch as they read this band's (0 where the next band has no such row: prefetch this one).
template <typename Acc>
FACECAP_INLINE int rows_ahead(const BandPlan<Acc>& r, int rows, int row) {
  return row < r.next_rows ? rows : 0;
}

// Pass 2: direct and global light in integers (exact for projector black 0: Ld
// = L+ - L-, Lg = 2 L-), each plus the ambient light of the black frame, and
// the gate `lit`.
template <typename Acc>
FACECAP_INLINE void light_register(const BandPlan<Acc>& r, const Acc* wh_row, const Acc* amb_row, int ahead, int j,
                                   int x, int n) {
  using V = typename Lanes<Acc>::V;
  using Mask = typename Lanes<Acc>::Mask;
  __builtin_prefetch(amb_row + x + ahead * r.steps[r.kBlack], 0, 3);
  __builtin_prefetch(wh_row + x + ahead * r.steps[r.kWhite], 0, 3);
  const V amb = load<V>(amb_row + x, n), wh = load<V>(wh_row + x, n);
  const V h = sat_sub(load<V>(r.hi + j, n), amb), l = sat_sub(load<V>(r.lo + j, n), amb);
  const V ld = h - l;          // h >= l: hi >= lo
  const V lg = sat_add(l, l);  // 2 l, clamped where Ld > Lg is false anyway
  const Mask lit =
      (ld >= static_cast<Acc>(r.min_direct)) & (wh >= amb) & (sat_sub(wh, amb) >= static_cast<Acc>(r.min_white_black));
  const V d = sat_add(ld, amb), g = sat_add(lg, amb);
  const Mask strong = ld > lg;
  store(r.d + j, d, n);
  store(r.g + j, g, n);
  store_flag(r.strong + j, strong, n);
  store_flag(r.lit + j, lit, n);
  store_bounds(r, j, n, d, g, strong, lit);
}
template <typename Acc>
FACECAP_INLINE void light_pass(const BandPlan<Acc>& r, int w, int rows) {
  constexpr int kLanes = FACECAP_LANES_BYTES / sizeof(Acc);
  for (int row = 0; row < rows; ++row) {
    const int o = row * w;
    const Acc* wh_row = r.streams[r.kWhite] + row * r.steps[r.kWhite];
    const Acc* amb_row = r.streams[r.kBlack] + row * r.steps[r.kBlack];
    const int ahead = r.white_black_built ? 0 : rows_ahead(r, rows, row);
    int x = 0;
    for (; x + kLanes <= w; x += kLanes) light_register(r, wh_row, amb_row, ahead, o + x, x, kLanes);
    if (x < w) light_register(r, wh_row, amb_row, ahead, o + x, x, w - x);
  }
}

// The float outputs, a register of floats at a time: the band's values that fill one (widened to
// 32-bit lanes), and the stores. The maps and the confidence are 12 bytes a pixel, written
// once and not read again here: where a row's outputs are aligned to the register they go out as
// non-temporal stores, which skip reading each line into the cache before overwriting it (what a
// regular store costs: as much memory traffic again). decode_all fences them.
template <typename Acc>
struct FloatLanes {
  static constexpr int kCount = FACECAP_LANES_BYTES / 4;
  typedef float F __attribute__((vector_size(FACECAP_LANES_BYTES)));
  typedef std::int32_t I __attribute__((vector_size(FACECAP_LANES_BYTES)));
};
// kCount values from p, zero-extended to 32 bits. Intrinsics, because GCC lowers the generic
// __builtin_convertvector of narrow lanes to scalar code. (AVX-512: the zero-masked forms, whose
// plain ones start from an undefined register that GCC 12 warns of.)
template <typename Acc>
FACECAP_INLINE typename FloatLanes<Acc>::I widen(const Acc* p) {
  using I = typename FloatLanes<Acc>::I;
#if FACECAP_LANES_BYTES == 64
  if constexpr (sizeof(Acc) == 1)
    return reinterpret_cast<I>(
        _mm512_maskz_cvtepu8_epi32(0xffff, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p))));
  else
    return reinterpret_cast<I>(
        _mm512_maskz_cvtepu16_epi32(0xffff, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))));
#elif FACECAP_LANES_BYTES == 32
  if constexpr (sizeof(Acc) == 1)
    return reinterpret_cast<I>(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
  else
    return reinterpret_cast<I>(_mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))));
#else
  const __m128i zero = _mm_setzero_si128();
  if constexpr (sizeof(Acc) == 1) {
    std::int32_t four;
    std::memcpy(&four, p, sizeof four);
    const __m128i bytes = _mm_cvtsi32_si128(four);
    return reinterpret_cast<I>(_mm_unpacklo_epi16(_mm_unpacklo_epi8(bytes, zero), zero));
  } else {
    return reinterpret_cast<I>(_mm_unpacklo_epi16(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), zero));
  }
#endif
}
template <typename F>
FACECAP_INLINE void put(float* p, F v, bool streaming) {
  static_assert(sizeof(F) == FACECAP_LANES_BYTES);
  if (!streaming) {
    std::memcpy(p, &v, sizeof v);
    return;
  }
#if FACECAP_LANES_BYTES == 64
  _mm512_stream_ps(p, reinterpret_cast<__m512>(v));
#elif FACECAP_LANES_BYTES == 32
  _mm256_stream_ps(p, reinterpret_cast<__m256>(v));
#else
  _mm_stream_ps(p, reinterpret_cast<__m128>(v));
#endif
}
// Whether every one of these rows starts on a register boundary (then so does each register).
FACECAP_INLINE bool aligned(std::initializer_list<const float*> rows) {
  bool all = true;
  for (const float* p : rows) all = all && reinterpret_cast<std::uintptr_t>(p) % FACECAP_LANES_BYTES == 0;
  return all;
}

// A binary position from its parts (8-bit lanes: hi * 256 + lo; 16-bit: lo).
template <typename Acc>
FACECAP_INLINE float position(Acc hi, Acc lo) {
  constexpr int kHiShift = sizeof(Acc) == 1 ? 8 : 0;
  constexpr int kHiMask = sizeof(Acc) == 1 ? 0xff : 0;
  return static_cast<float>(((hi & kHiMask) << kHiShift) | lo);
}
template <typename Acc>
FACECAP_INLINE typename FloatLanes<Acc>::F position_lanes(const Acc* hi, const Acc* lo) {
  constexpr int kHiShift = sizeof(Acc) == 1 ? 8 : 0;
  constexpr int kHiMask = sizeof(Acc) == 1 ? 0xff : 0;
  return __builtin_convertvector(((widen(hi) & kHiMask) << kHiShift) | widen(lo), typename FloatLanes<Acc>::F);
}

// The float map of one direction, NaN where it did not decode (phase refines it
// afterwards).
template <typename Acc>
void positions(const Acc* __restrict hi, const Acc* __restrict lo, const Acc* __restrict ok, float* __restrict dst,
               int w) {
  const float nan = kNaN;
  for (int x = 0; x < w; ++x) {
    const float v = position(hi[x], lo[x]);
    dst[x] = ok[x] ? v : nan;
  }
}

// The row's mask, 255 where the pixel decoded (a loop of its own, which GCC vectorises: bytes
// out of 32-bit lanes it would not).
template <typename Acc>
FACECAP_INLINE void mask_row(const Acc* __restrict ok, std::uint8_t* __restrict mask, int w) {
  for (int x = 0; x < w; ++x) mask[x] = static_cast<std::uint8_t>(ok[x] != 0 ? 255 : 0);
}
// One pixel's confidence: the weakest bit over the direct light. finish_register
// computes the same for a register of pixels, operation for operation.
template <typename Acc>
FACECAP_INLINE void finish_pixel(bool good, Acc margin, Acc d, Acc amb, float& conf) {
  float direct = static_cast<float>(d - amb);
  direct = direct > 1.0f ? direct : 1.0f;
  float c = static_cast<float>(margin) / direct;
  c = c < 1.0f ? c : 1.0f;
  conf = good ? c : 0.0f;
}
template <typename Acc>
FACECAP_INLINE void finish_register(typename FloatLanes<Acc>::I good, const Acc* margin, const Acc* d,
                                    const Acc* amb, float* conf, bool streaming) {
  using F = typename FloatLanes<Acc>::F;
  F direct = __builtin_convertvector(widen(d) - widen(amb), F);
  direct = direct > 1.0f ? direct : F{} + 1.0f;
  F c = __builtin_convertvector(widen(margin), F) / direct;
  c = c < 1.0f ? c : F{} + 1.0f;
  put(conf, good != 0 ? c : F{}, streaming);
}

// Without phase, the row's outputs in one pass: both maps (NaN where the pixel did not decode in
// every direction), mask and confidence. One pass instead of three: each flag is read once and
// every output row is written while the row's buffers are in L1.
template <typename Acc>
FACECAP_INLINE void finish_plain(const Acc* __restrict col_hi, const Acc* __restrict col_lo,
                                 const Acc* __restrict row_hi, const Acc* __restrict row_lo,
                                 const Acc* __restrict ok, const Acc* __restrict margin, const Acc* __restrict d,
                                 const Acc* __restrict amb, std::uint8_t* __restrict mask, float* __restrict conf,
                                 float* __restrict col, float* __restrict row, int w) {
  using L = FloatLanes<Acc>;
  using F = typename L::F;
  const float nan = kNaN;
  const bool streaming = aligned({conf, col, row});
  mask_row(ok, mask, w);
  int x = 0;
  for (; x + L::kCount <= w; x += L::kCount) {
    const typename L::I good = widen(ok + x) != 0;
    put(col + x, good ? position_lanes(col_hi + x, col_lo + x) : F{} + nan, streaming);
    put(row + x, good ? position_lanes(row_hi + x, row_lo + x) : F{} + nan, streaming);
    finish_register(good, margin + x, d + x, amb + x, conf + x, streaming);
  }
  for (; x < w; ++x) {
    const bool good = ok[x] != 0;
    const float c = position(col_hi[x], col_lo[x]), r = position(row_hi[x], row_lo[x]);
    col[x] = good ? c : nan;
    row[x] = good ? r : nan;
    finish_pixel(good, margin[x], d[x], amb[x], conf[x]);
  }
}

// Pass 3: planes [k0, k0 + NP) of direction D (NP <= kGroupStreams / 2), by the
// rule of decode.h with the bounds above. The per-pixel state between passes
// (code, faint-bit count, weakest contrast) waits in the band's buffers; a
// pixel that fails (unlit, or an uncertain bit) gets kFailed in its faint
// count, which then never passes. The pass with the last plane leaves the
// binary position, ok, ok_all and beyond.
//
// What one row of a pass reads, copied out of the plan: a local the stores
// cannot reach. Stores of 8-bit lanes may alias any memory, so fields read
// through a pointer to the plan would be reloaded after each of them.
template <typename Acc>
struct PlanesRow {
  const Acc* row[kGroupStreams];    // planes' rows, pattern and inverse in turn
  const Acc* ahead[kGroupStreams];  // the same rows of the next band, to prefetch
  const Acc *lit, *faint_below, *lo_bound, *hi_bound, *strong, *d, *g;
  Acc *margin, *pos_hi, *pos_lo, *faint, *ok, *ok_all, *beyond;
  int k0, strict, hi_planes;
  Acc extent_hi, extent_lo;
  bool first, last, first_direction, first_pass;
  // emit: this pass writes the outputs (BandPlan::out_col); then this row's, and both directions'
  // positions and the black frame's row.
  bool emit;
  float *col_out, *row_out, *conf_out;
  std::uint8_t* mask_out;
  const Acc *col_hi, *col_lo, *row_hi, *row_lo, *amb_row;
};

template <typename Acc, int NP>
FACECAP_INLINE void planes_register(const PlanesRow<Acc>& P, int j, int x, int n) {
  using V = typename Lanes<Acc>::V;
  using Mask = typename Lanes<Acc>::Mask;
  constexpr Acc kFailed = static_cast<Acc>(Acc(1) << (8 * sizeof(Acc) - 1));  // above any count of faint bits
  const V zero{};
  V code_hi = zero, code_lo = zero, faint;
  if (P.first) {
    faint = std::bit_cast<V>(~load_flag(P.lit + j, n)) & kFailed;
  } else {
    code_hi = load<V>(P.pos_hi + j, n);
    code_lo = load<V>(P.pos_lo + j, n);
    faint = load<V>(P.faint + j, n);
  }
  V margin = P.first_pass ? ~zero : load<V>(P.margin + j, n);
  const V faint_below = load<V>(P.faint_below + j, n);
  const V lo_bound = load<V>(P.lo_bound + j, n), hi_bound = load<V>(P.hi_bound + j, n);
  // Where every bit of the register is certain (the common case: the direct light dominates or the
  // pixel is unlit), the bounds need no test.
  const bool all_certain = all_lanes((lo_bound == ~zero) & (hi_bound == zero));
#pragma GCC unroll 16
  for (int i = 0; i < NP; ++i) {
    const int k = P.k0 + i;
    __builtin_prefetch(P.ahead[2 * i] + x, 0, 3);
    __builtin_prefetch(P.ahead[2 * i + 1] + x, 0, 3);
    const V p = load<V>(P.row[2 * i] + x, n), q = load<V>(P.row[2 * i + 1] + x, n);
    Mask bit = p > q;
    if (k < P.strict) {
      const V hi = vmax(p, q), lo = vmin(p, q), diff = hi - lo;
      // A faint bit is a stripe edge, harmless once (either answer is a neighbouring column) and
      // washed out twice. p == q exactly, frequent on a stripe edge in 8-bit frames, is one too.
      faint -= std::bit_cast<V>(diff < faint_below);
      margin = vmin(margin, diff);
      if (!all_certain) faint |= std::bit_cast<V>(~((lo <= lo_bound) & (hi >= hi_bound))) & kFailed;
    } else {
      // A lenient plane gives only its bit, certain or not: where global light dominates, 1 only
      // when it is certainly 1.
      const Mask strong = load_flag(P.strong + j, n);
      const V d = load<V>(P.d + j, n), g = load<V>(P.g + j, n);
      const Mask is0 = (p <= d) & (q >= g);
      const Mask is1 = (p >= g) & (q <= d);
      bit = (strong & bit) | (~strong & ~is0 & is1);
    }
    // code << 1 | bit, with bit all ones: 2 code - (-1).
    if (k < P.hi_planes)
      code_hi = code_hi + code_hi - std::bit_cast<V>(bit);
    else
      code_lo = code_lo + code_lo - std::bit_cast<V>(bit);
  }
  store(P.margin + j, margin, n);
  if (!P.last) {
    store(P.pos_hi + j, code_hi, n);
    store(P.pos_lo + j, code_lo, n);
    store(P.faint + j, faint, n);
    return;
  }
  Mask ok = faint <= static_cast<Acc>(1);
  // Gray to binary by prefix xor. 8-bit lanes hold the code in two parts, value
  // hi * 256 + lo: the high part converts on its own, and its parity (its
  // binary's lowest bit) flips every low bit.
  V bin_hi = prefix_xor(code_hi), bin_lo = prefix_xor(code_lo);
  Mask within;
  if constexpr (sizeof(Acc) == 1) {
    bin_lo ^= zero - (bin_hi & static_cast<Acc>(1));
    within = (bin_hi < P.extent_hi) | ((bin_hi == P.extent_hi) & (bin_lo < P.extent_lo));
  } else {
    within = bin_lo < P.extent_lo;
  }
  Mask beyond = ok & ~within;
  ok &= within;
  Mask ok_all = ok;
  if (!P.first_direction) {
    beyond |= load_flag(P.beyond + j, n);
    ok_all &= load_flag(P.ok_all + j, n);
  }
  store(P.pos_hi + j, bin_hi, n);
  store(P.pos_lo + j, bin_lo, n);
  store_flag(P.ok + j, ok, n);
  store_flag(P.ok_all + j, ok_all, n);
  store_flag(P.beyond + j, beyond, n);
  // The register's outputs now, rather than in a pass of their own: their stores (most of the
  // decoder's memory traffic) then overlap this pass's arithmetic, and what they read is in L1.
  if (P.emit)
    finish_plain(P.col_hi + j, P.col_lo + j, P.row_hi + j, P.row_lo + j, P.ok_all + j, P.margin + j, P.d + j,
                 P.amb_row + x, P.mask_out + x, P.conf_out + x, P.col_out + x, P.row_out + x, n);
}

template <typename Acc, int NP>
FACECAP_INLINE void planes_pass(const BandPlan<Acc>& r, const typename BandPlan<Acc>::Dir& D, int w, int rows, int k0,
                                bool first_direction, bool first_pass, bool emit) {
  constexpr int kLanes = FACECAP_LANES_BYTES / sizeof(Acc);
  PlanesRow<Acc> P{};
  P.lit = r.lit;
  P.faint_below = r.faint_below;
  P.lo_bound = r.lo_bound;
  P.hi_bound = r.hi_bound;
  P.strong = r.strong;
  P.d = r.d;
  P.g = r.g;
  P.margin = r.margin;
  P.pos_hi = D.pos_hi;
  P.pos_lo = D.pos_lo;
  P.faint = D.faint;
  P.ok = D.ok;
  P.ok_all = r.ok_all;
  P.beyond = r.beyond;
  P.k0 = k0;
  P.strict = D.strict;
  P.hi_planes = D.hi_planes;
  P.extent_hi = D.extent_hi;
  P.extent_lo = D.extent_lo;
  P.first = k0 == 0;
  P.last = k0 + NP == D.bits;
  P.first_direction = first_direction;
  P.first_pass = first_pass;
  P.emit = emit && P.last;
  P.col_hi = r.dir[0].pos_hi;
  P.col_lo = r.dir[0].pos_lo;
  P.row_hi = r.dir[1].pos_hi;
  P.row_lo = r.dir[1].pos_lo;
  for (int row = 0; row < rows; ++row) {
    if (P.emit) {
      P.col_out = r.out_col + row * r.out_col_step;
      P.row_out = r.out_row + row * r.out_row_step;
      P.conf_out = r.out_conf + row * r.out_conf_step;
      P.mask_out = r.out_mask + row * r.out_mask_step;
      P.amb_row = r.streams[r.kBlack] + row * r.steps[r.kBlack];
    }
    for (int i = 0; i < 2 * NP; ++i) {
      const int s = i % 2 == 0 ? D.p[k0 + i / 2] : D.q[k0 + i / 2];
      P.row[i] = r.streams[s] + row * r.steps[s];
      P.ahead[i] = P.row[i] + rows_ahead(r, rows, row) * r.steps[s];
    }
    const int o = row * w;
    int x = 0;
    for (; x + kLanes <= w; x += kLanes) planes_register<Acc, NP>(P, o + x, x, kLanes);
    if (x < w) planes_register<Acc, NP>(P, o + x, x, w - x);
  }
}
// planes_pass for a count of planes known only at run time (1 .. kGroupStreams / 2).
template <typename Acc, int... N>
FACECAP_INLINE void planes_pass_of(std::integer_sequence<int, N...>, int count, const BandPlan<Acc>& r,
                                   const typename BandPlan<Acc>::Dir& D, int w, int rows, int k0,
                                   bool first_direction, bool first_pass, bool emit) {
  ((count == N + 1 ? planes_pass<Acc, N + 1>(r, D, w, rows, k0, first_direction, first_pass, emit) : void()), ...);
}

// A band of `rows` camera rows, in passes that each read a dozen frames' rows
// over the whole band (and prefetch the same rows of the next band), with the
// per-pixel state in the band's buffers between passes. Without phase the last
// pass also writes the band's outputs (BandPlan::out_col).
template <typename Acc>
void fuse_band(const BandPlan<Acc>& r, int w, int rows) {
  if (!r.light_given) {
    for (int first = 0; first < r.n_hf; first += kGroupStreams)
      extremes_pass(r, w, rows, first, std::min(kGroupStreams, r.n_hf - first));
    light_pass(r, w, rows);
  } else {
    bounds_pass(r, w, rows);
  }
  bool first_direction = true, first_pass = true;
  const int last_direction = r.dir[1].bits > 0 ? 1 : 0;
  for (int i = 0; i < 2; ++i) {
    const auto& D = r.dir[i];
    if (D.bits == 0) continue;
    const bool emit = r.out_col != nullptr && i == last_direction;
    for (int k0 = 0; k0 < D.bits; k0 += kGroupStreams / 2) {
      planes_pass_of(std::make_integer_sequence<int, kGroupStreams / 2>(), std::min(D.bits - k0, kGroupStreams / 2), r,
                     D, w, rows, k0, first_direction, first_pass, emit);
      first_pass = false;
    }
    first_direction = false;
  }
}

// The float separation for b > 0 (the caller's pass; b = 0, the default, is
// done in fuse_band). Light that is there in the black frame too (ambient) is
// neither direct nor global: it is taken off before the separation and the
// thresholds sit on top of it.
template <typename Acc>
void separate(const Acc* __restrict hi, const Acc* __restrict lo, const Acc* __restrict wh, const Acc* __restrict amb,
              float b, Acc min_direct, Acc min_white_black, Acc* __restrict d, Acc* __restrict g,
              Acc* __restrict strong, Acc* __restrict lit, int w) {
  const float fd = 1.0f / (1.0f - b);
  const float fg = 2.0f / (1.0f - b * b);
  const float top = static_cast<float>(std::numeric_limits<Acc>::max());
  const float md = static_cast<float>(min_direct);
  for (int x = 0; x < w; ++x) {
    const float a = static_cast<float>(amb[x]);
    const float h = std::max(0.0f, static_cast<float>(hi[x]) - a);
    const float l = std::max(0.0f, static_cast<float>(lo[x]) - a);
    const float ld = (h - l) * fd;
    const float lg = std::max(0.0f, (l - b * h) * fg);
    strong[x] = static_cast<Acc>(ld > lg);
    d[x] = static_cast<Acc>(std::min(ld + a, top));
    g[x] = static_cast<Acc>(std::min(lg + a, top));
    lit[x] = static_cast<Acc>((ld >= md) & ((wh[x] - amb[x]) >= min_white_black));
  }
}

template <typename Acc>
void max_min(const Acc* __restrict p, Acc* __restrict hi, Acc* __restrict lo, int w) {
  for (int x = 0; x < w; ++x) {
    hi[x] = std::max(hi[x], p[x]);
    lo[x] = std::min(lo[x], p[x]);
  }
}

// With phase: the maps were written per direction before refinement and are
// still in the cache; here they get NaN where either direction failed, beside
// the other outputs.
template <typename Acc>
void finish_row(const Acc* __restrict ok, const Acc* __restrict margin, const Acc* __restrict d,
                const Acc* __restrict amb, std::uint8_t* __restrict mask, float* __restrict conf,
                float* __restrict col, float* __restrict row, int w) {
  using L = FloatLanes<Acc>;
  using F = typename L::F;
  const float nan = kNaN;
  const bool streaming = aligned({conf});
  mask_row(ok, mask, w);
  int x = 0;
  for (; x + L::kCount <= w; x += L::kCount) {
    const typename L::I good = widen(ok + x) != 0;
    finish_register(good, margin + x, d + x, amb + x, conf + x, streaming);
    F c, r;
    std::memcpy(&c, col + x, sizeof c);
    std::memcpy(&r, row + x, sizeof r);
    c = good ? c : F{} + nan;
    r = good ? r : F{} + nan;
    std::memcpy(col + x, &c, sizeof c);
    std::memcpy(row + x, &r, sizeof r);
  }
  for (; x < w; ++x) {
    const bool good = ok[x] != 0;
    finish_pixel(good, margin[x], d[x], amb[x], conf[x]);
    col[x] = good ? col[x] : nan;
    row[x] = good ? row[x] : nan;
  }
}

template <typename Acc>
void count(const Acc* __restrict a, const Acc* __restrict b, const Acc* __restrict c, int w, int* na, int* nb,
           int* nc) {
  int sa = 0, sb = 0, sc = 0;
  for (int x = 0; x < w; ++x) {
    sa += a[x];
    sb += b[x];
    sc += c[x];
  }
  *na = sa;
  *nb = sb;
  *nc = sc;
}

template <typename Acc>
void bit_and(Acc* __restrict a, const Acc* __restrict b, int w) {
  for (int x = 0; x < w; ++x) a[x] = static_cast<Acc>(a[x] & b[x]);
}

template <typename Acc>
constexpr Kernels<Acc> kernels{&fuse_band<Acc>,   &max_min<Acc>, &separate<Acc>, &positions<Acc>,
                               &finish_row<Acc>, &bit_and<Acc>, &count<Acc>};

const KernelSet kernel_set{kernels<std::uint8_t>, kernels<std::uint16_t>};

}  // namespace facecap::structured_light::detail::FACECAP_SIMD_NAMESPACE
