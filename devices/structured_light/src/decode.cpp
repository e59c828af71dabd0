// Robust Gray-code (+ phase) decoding, one camera row at a time (see decode.h for the method).
#include "facecap/structured_light/decode.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/structured_light/consistency.h"

namespace facecap::structured_light {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Frame indices of one direction's Gray planes, most significant first, and of its phase steps.
struct Direction {
  std::vector<int> pattern, inverse;  // [k]: plane bits-1-k
  std::vector<int> phase;             // [n]: phase step n
  int bits = 0, extent = 0, period = 0;
  // With phase, the Gray code only has to pick the period: its finest `lenient` planes may be
  // uncertain (washed out by blur or a coarse camera), since wrong low bits move the integer by
  // less than 2^lenient <= P/4 and the rounding to the nearest period still lands right.
  int lenient = 0;
  bool present() const { return bits > 0; }
};

Direction direction_of(const PatternSequence& s, bool columns) {
  Direction d;
  const PatternKind gray = columns ? PatternKind::gray_column : PatternKind::gray_row;
  const PatternKind phase = columns ? PatternKind::phase_column : PatternKind::phase_row;
  d.bits = columns ? s.column_bits() : s.row_bits();
  d.extent = columns ? s.width() : s.height();
  for (int b = d.bits - 1; b >= 0; --b) {
    d.pattern.push_back(s.find(gray, b, false));
    d.inverse.push_back(s.find(gray, b, true));
  }
  const int steps = columns ? s.phase_column_steps() : s.phase_row_steps();
  d.period = columns ? s.phase_column_period() : s.phase_row_period();
  for (int n = 0; n < steps; ++n) d.phase.push_back(s.find(phase, -1, false, n));
  if (steps > 0)
    while (d.lenient + 1 < d.bits && (2 << d.lenient) * 4 <= d.period) ++d.lenient;
  return d;
}

// The kernels. Per camera row, one fused pass (k_fuse_row) reads each frame's row once, a register of
// pixels at a time, and keeps the per-pixel state of the rule (code, certainty, faint-bit count,
// weakest contrast) in registers across all the bit planes of both directions. It leaves a handful of
// row buffers (Gray codes, flags, margin, direct light: one value per camera pixel in the frames' own
// type `Acc`, a few KB that stay in L1) for the short passes that turn codes into positions and write
// the float outputs. Writing the state of every plane back to memory instead, as a loop per plane
// does, costs more than the classification itself.

// One camera row's frame rows and row buffers, for k_fuse_row. Frame rows are named by their index
// in `streams` (k_fuse_row reads them through a staging copy).
template <typename Acc>
struct RowPlan {
  static constexpr int kMaxBits = 16;  // projectors up to 65536 px (sequences allow 16384)
  static constexpr int kMaxStreams = 4 * kMaxBits + 2;
  const Acc* streams[kMaxStreams] = {};  // white, black, then each direction's planes and inverses
  int n_streams = 0;
  static constexpr int kWhite = 0, kBlack = 1;
  int hf[4 * kMaxBits] = {};  // the planes that estimate direct and global light
  int n_hf = 0;
  // Set when the separation ran apart (projector black b > 0 needs float); else k_fuse_row does it
  // in integers, which is exact for b = 0 (Ld = L+ - L-, Lg = 2 L-).
  const Acc* given_d = nullptr;
  const Acc* given_g = nullptr;
  const Acc* given_strong = nullptr;
  Acc min_direct = 0, min_white_black = 0, min_contrast = 1;
  struct Dir {
    int p[kMaxBits] = {};  // [k]: plane bits-1-k and its inverse
    int q[kMaxBits] = {};
    int bits = 0;       // 0: direction absent
    int strict = 0;     // planes k < strict decide certainty; the rest (lenient) give only their bit
    int hi_planes = 0;  // planes k < hi_planes go to code_hi, the rest to code_lo
    Acc extent_hi = 0, extent_lo = 0;  // the projector's extent as a position: hi * 256 + lo (8-bit), lo
    Acc* pos_hi = nullptr;  // out: the binary position, in two parts for 8-bit lanes as code_hi, code_lo
    Acc* pos_lo = nullptr;
    Acc* ok = nullptr;  // out: 0/1, lit, every strict bit certain, at most one faint, within the projector
  } dir[2];
  Acc* ok_all = nullptr;  // out: 0/1, lit and ok in every direction present
  Acc* beyond = nullptr;  // out: 0/1, decodes in some direction to a code beyond the projector
  Acc* margin = nullptr;  // out: weakest |p - q| over the strict planes of both directions
  Acc* d = nullptr;       // out: direct light + ambient (the separation's d, clamped)
  Acc* lit = nullptr;     // in/out: 0/1 enough direct light and white-black (in when given_d)
};

#define FACECAP_INLINE [[gnu::always_inline]] inline
// k_fuse_row copies the frames' rows a tile at a time into one small block (10 KB for 42 frames)
// before it reads them register by register. Read in place, the 40-odd frames' lines for the same
// pixels would all fall in one L1 set (frames are separate page-aligned allocations, so their rows
// lie at the same offsets modulo 4 KB) and evict each other before use. Each tile's lines are
// prefetched into L2 a few tiles ahead: that many streams are more than the hardware prefetchers
// follow.
constexpr int kTileBytes = 256;
constexpr int kPrefetchAheadBytes = 1024;
// Vectors pass by value only between the inlined helpers of one instruction set, so GCC's note that
// vector arguments wider than the baseline's registers change the ABI does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
#define FACECAP_LANES_BYTES 64
namespace avx512 {
#include "decode_kernels.inc"
}  // namespace avx512
#undef FACECAP_LANES_BYTES
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("avx2")
#define FACECAP_LANES_BYTES 32
namespace avx2 {
#include "decode_kernels.inc"
}  // namespace avx2
#undef FACECAP_LANES_BYTES
#pragma GCC pop_options
#define FACECAP_LANES_BYTES 16
namespace sse2 {
#include "decode_kernels.inc"
}  // namespace sse2
#undef FACECAP_LANES_BYTES
// The float separation for b > 0 (a pass of its own; b = 0, the default, is done in fuse_row).
// Light that is there in the black frame too (ambient) is neither direct nor global: it is taken
// off before the separation and the thresholds sit on top of it.
template <typename Acc>
FACECAP_INLINE void separate(const Acc* __restrict hi, const Acc* __restrict lo, const Acc* __restrict wh,
                             const Acc* __restrict amb, float b, Acc min_direct, Acc min_white_black,
                             Acc* __restrict d, Acc* __restrict g, Acc* __restrict strong, Acc* __restrict lit,
                             int w) {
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
FACECAP_INLINE void max_min(const Acc* __restrict p, Acc* __restrict hi, Acc* __restrict lo, int w) {
  for (int x = 0; x < w; ++x) {
    hi[x] = std::max(hi[x], p[x]);
    lo[x] = std::min(lo[x], p[x]);
  }
}

// A binary position from its parts (8-bit lanes: hi * 256 + lo; 16-bit: lo).
template <typename Acc>
FACECAP_INLINE float position(Acc hi, Acc lo) {
  constexpr int kHiShift = sizeof(Acc) == 1 ? 8 : 0;
  constexpr int kHiMask = sizeof(Acc) == 1 ? 0xff : 0;
  return static_cast<float>(((hi & kHiMask) << kHiShift) | lo);
}

// The float map of one direction, NaN where it did not decode (phase refines it afterwards).
template <typename Acc>
FACECAP_INLINE void positions(const Acc* __restrict hi, const Acc* __restrict lo, const Acc* __restrict ok,
                              float* __restrict dst, int w) {
  const float nan = kNaN;
  for (int x = 0; x < w; ++x) {
    const float v = position(hi[x], lo[x]);
    dst[x] = ok[x] ? v : nan;
  }
}

// The row's outputs but the maps: mask, confidence (weakest bit over the direct light), white in
// 8-bit levels.
template <typename Acc>
FACECAP_INLINE void finish_common(const Acc* __restrict ok, const Acc* __restrict margin, const Acc* __restrict d,
                                  const Acc* __restrict amb, const Acc* __restrict wh, float to8,
                                  std::uint8_t* __restrict mask, float* __restrict conf, float* __restrict white,
                                  int w) {
  for (int x = 0; x < w; ++x) {
    const bool good = ok[x] != 0;
    mask[x] = static_cast<std::uint8_t>(good ? 255 : 0);
    float direct = static_cast<float>(d[x] - amb[x]);
    direct = direct > 1.0f ? direct : 1.0f;
    float c = static_cast<float>(margin[x]) / direct;
    c = c < 1.0f ? c : 1.0f;
    conf[x] = good ? c : 0.0f;
    white[x] = static_cast<float>(wh[x]) * to8;
  }
}

// finish_common, and NaN in both maps where either direction failed (with phase, where the maps were
// written per direction before refinement).
template <typename Acc>
FACECAP_INLINE void finish_row(const Acc* __restrict ok, const Acc* __restrict margin, const Acc* __restrict d,
                               const Acc* __restrict amb, const Acc* __restrict wh, float to8,
                               std::uint8_t* __restrict mask, float* __restrict conf, float* __restrict white,
                               float* __restrict col, float* __restrict row, int w) {
  finish_common(ok, margin, d, amb, wh, to8, mask, conf, white, w);
  const float nan = kNaN;
  for (int x = 0; x < w; ++x) {  // a second short pass over a row that is still in L1
    col[x] = ok[x] != 0 ? col[x] : nan;
    row[x] = ok[x] != 0 ? row[x] : nan;
  }
}

template <typename Acc>
FACECAP_INLINE void count(const Acc* __restrict a, const Acc* __restrict b, const Acc* __restrict c, int w, int* na,
                          int* nb, int* nc) {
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
FACECAP_INLINE void bit_and(Acc* __restrict a, const Acc* __restrict b, int w) {
  for (int x = 0; x < w; ++x) a[x] = static_cast<Acc>(a[x] & b[x]);
}

// Each kernel is compiled three times, for AVX-512 (x86-64-v4), AVX2 and the SSE2 baseline, and the
// loader picks one for the CPU at hand (GCC target_clones or function versions, glibc ifunc); one call
// covers a row. The fused kernel's versions are the three inclusions of decode_kernels.inc above.
#define FACECAP_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#define FACECAP_KERNELS(Acc)                                                                                    \
  [[gnu::target("arch=x86-64-v4")]] void k_fuse_row(const RowPlan<Acc>& r, int w) { avx512::fuse_row(r, w); } \
  [[gnu::target("avx2")]] void k_fuse_row(const RowPlan<Acc>& r, int w) { avx2::fuse_row(r, w); }              \
  [[gnu::target("default")]] void k_fuse_row(const RowPlan<Acc>& r, int w) { sse2::fuse_row(r, w); }           \
  FACECAP_SIMD_CLONES void k_max_min(const Acc* p, Acc* hi, Acc* lo, int w) { max_min<Acc>(p, hi, lo, w); }     \
  FACECAP_SIMD_CLONES void k_separate(const Acc* hi, const Acc* lo, const Acc* wh, const Acc* amb, float b,     \
                                      Acc md, Acc mwb, Acc* d, Acc* g, Acc* strong, Acc* lit, int w) {          \
    separate<Acc>(hi, lo, wh, amb, b, md, mwb, d, g, strong, lit, w);                                           \
  }                                                                                                             \
  FACECAP_SIMD_CLONES void k_positions(const Acc* hi, const Acc* lo, const Acc* ok, float* dst, int w) {        \
    positions<Acc>(hi, lo, ok, dst, w);                                                                         \
  }                                                                                                             \
  FACECAP_SIMD_CLONES void k_finish_common(const Acc* ok, const Acc* margin, const Acc* d, const Acc* amb,      \
                                           const Acc* wh, float to8, std::uint8_t* mask, float* conf, float* white, \
                                           int w) {                                                             \
    finish_common<Acc>(ok, margin, d, amb, wh, to8, mask, conf, white, w);                                      \
  }                                                                                                             \
  FACECAP_SIMD_CLONES void k_finish_row(const Acc* ok, const Acc* margin, const Acc* d, const Acc* amb,         \
                                        const Acc* wh, float to8, std::uint8_t* mask, float* conf,              \
                                        float* white, float* col, float* row, int w) {                          \
    finish_row<Acc>(ok, margin, d, amb, wh, to8, mask, conf, white, col, row, w);                               \
  }                                                                                                             \
  FACECAP_SIMD_CLONES void k_and(Acc* a, const Acc* b, int w) { bit_and<Acc>(a, b, w); }                        \
  FACECAP_SIMD_CLONES void k_count(const Acc* a, const Acc* b, const Acc* c, int w, int* na, int* nb, int* nc) { \
    count<Acc>(a, b, c, w, na, nb, nc);                                                                         \
  }
FACECAP_KERNELS(std::uint8_t)
FACECAP_KERNELS(std::uint16_t)
#undef FACECAP_KERNELS

// Decodes rows; one per thread, its row buffers reused from row to row.
template <typename Acc>
class RowDecoder {
 public:
  RowDecoder(const PatternSequence& s, const std::vector<cv::Mat>& frames, const DecodeOptions& o, Decoded& out)
      : frames_(frames), out_(out), w_(frames.front().cols) {
    for (auto* v : {&hi_, &lo_, &wh_, &amb_, &d_, &g_, &strong_, &lit_, &margin_, &beyond_, &ok_all_, &pos_hi_[0],
                    &pos_hi_[1], &pos_lo_[0], &pos_lo_[1], &ok_[0], &ok_[1]})
      v->assign(static_cast<std::size_t>(w_), Acc(0));
    scale_ = sizeof(Acc) == 1 ? 1.0 : 65535.0 / 255.0;
    b_ = static_cast<float>(o.projector_black);
    min_modulation_ = o.min_phase_modulation * scale_;
    max_gap_ = o.max_phase_gray_gap;
    has_phase_ = s.phase_column_steps() > 0 || s.phase_row_steps() > 0;
    dirs_[0] = direction_of(s, true);
    dirs_[1] = direction_of(s, false);
    white_index_ = s.find(PatternKind::white);
    black_index_ = s.find(PatternKind::black);
    plan_.min_white_black = static_cast<Acc>(std::ceil(o.min_white_black * scale_));
    plan_.min_direct = static_cast<Acc>(std::ceil(o.min_direct * scale_));
    plan_.min_contrast = static_cast<Acc>(std::max(1.0, std::ceil(o.min_bit_contrast * scale_)));
    // The finest planes carry the direct/global separation (a pixel is lit in about half of them).
    // With phase, the lenient planes are left out here too: light that spreads under skin washes
    // them out, and as estimates of the direct light they would call a well-lit pixel dark.
    // Streams: white, black, then the planes and inverses of columns, then of rows.
    int stream = 2;
    for (int i = 0; i < 2; ++i) {
      auto& P = plan_.dir[i];
      const Direction& D = dirs_[i];
      if (D.bits > RowPlan<Acc>::kMaxBits)
        throw Error(ErrorKind::internal, "decode", "more Gray planes than the kernel holds");
      for (int k = 0; k < D.bits; ++k) {
        P.p[k] = stream++;
        P.q[k] = stream++;
      }
      const int strict = D.bits - D.lenient;
      const int n = std::min(strict, o.direct_light_planes);
      for (int k = strict - n; k < strict; ++k) {
        hf_.push_back(D.pattern[static_cast<std::size_t>(k)]);
        hf_.push_back(D.inverse[static_cast<std::size_t>(k)]);
        plan_.hf[plan_.n_hf++] = P.p[k];
        plan_.hf[plan_.n_hf++] = P.q[k];
      }
      constexpr int kLaneBits = 8 * sizeof(Acc);
      P.bits = D.bits;
      P.strict = D.bits - D.lenient;
      P.hi_planes = D.bits - std::min(D.bits, kLaneBits);
      // Sequences are at most 16384 px wide: the high part fits 8 bits, the whole 16.
      if constexpr (sizeof(Acc) == 1) {
        P.extent_hi = static_cast<Acc>(D.extent >> 8);
        P.extent_lo = static_cast<Acc>(D.extent & 255);
      } else {
        P.extent_lo = static_cast<Acc>(D.extent);
      }
      P.pos_hi = pos_hi_[i].data();
      P.pos_lo = pos_lo_[i].data();
      P.ok = ok_[i].data();
    }
    plan_.n_streams = stream;
    plan_.ok_all = ok_all_.data();
    plan_.beyond = beyond_.data();
    plan_.margin = margin_.data();
    plan_.d = d_.data();
    plan_.lit = lit_.data();
    if (b_ != 0.0f) {
      plan_.given_d = d_.data();
      plan_.given_g = g_.data();
      plan_.given_strong = strong_.data();
    }
    for (const Direction& D : dirs_)
      if (!D.phase.empty()) {
        sin_.assign(static_cast<std::size_t>(w_), 0.0f);
        cos_.assign(static_cast<std::size_t>(w_), 0.0f);
      }
  }

  DecodeSummary counts;  // this decoder's rows only

  void run_row(int y) {
    const int w = w_;
    auto row_of = [&](int index) { return frames_[static_cast<std::size_t>(index)].template ptr<Acc>(y); };
    const Direction& first = dirs_[0].present() ? dirs_[0] : dirs_[1];
    // White and black straight from their frames (Acc is the frames' type), else built.
    const Acc* wh = wh_.data();
    const Acc* amb = amb_.data();
    if (white_index_ >= 0 && black_index_ >= 0) {
      wh = row_of(white_index_);
      amb = row_of(black_index_);
    } else {
      // No white and black frames: the brighter of the coarsest pair is white, and nothing is known
      // of the ambient light.
      const Acc* pp = row_of(first.pattern[0]);
      const Acc* qp = row_of(first.inverse[0]);
      for (int x = 0; x < w; ++x) {
        wh_[static_cast<std::size_t>(x)] = std::max<Acc>(pp[x], qp[x]);
        amb_[static_cast<std::size_t>(x)] = 0;
      }
    }
    plan_.streams[RowPlan<Acc>::kWhite] = wh;
    plan_.streams[RowPlan<Acc>::kBlack] = amb;
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < dirs_[i].bits; ++k) {
        plan_.streams[plan_.dir[i].p[k]] = row_of(dirs_[i].pattern[static_cast<std::size_t>(k)]);
        plan_.streams[plan_.dir[i].q[k]] = row_of(dirs_[i].inverse[static_cast<std::size_t>(k)]);
      }
    if (plan_.given_d) {
      std::fill(hi_.begin(), hi_.end(), Acc(0));
      std::fill(lo_.begin(), lo_.end(), std::numeric_limits<Acc>::max());
      for (int index : hf_) k_max_min(row_of(index), hi_.data(), lo_.data(), w);
      k_separate(hi_.data(), lo_.data(), wh, amb, b_, plan_.min_direct, plan_.min_white_black, d_.data(), g_.data(),
                 strong_.data(), lit_.data(), w);
    }
    k_fuse_row(plan_, w);

    float* col_out = out_.column.template ptr<float>(y);
    float* row_out = out_.row.template ptr<float>(y);
    const float to8 = static_cast<float>(1.0 / scale_);
    if (!has_phase_) {
      k_positions(pos_hi_[0].data(), pos_lo_[0].data(), ok_all_.data(), col_out, w);
      k_positions(pos_hi_[1].data(), pos_lo_[1].data(), ok_all_.data(), row_out, w);
      k_finish_common(ok_all_.data(), margin_.data(), d_.data(), amb, wh, to8, out_.mask.template ptr<std::uint8_t>(y),
                      out_.confidence.template ptr<float>(y), out_.white.template ptr<float>(y), w);
      for (int i = 0; i < 2; ++i)
        if (!dirs_[i].present()) std::fill(i == 0 ? col_out : row_out, (i == 0 ? col_out : row_out) + w, kNaN);
    } else {
      for (int i = 0; i < 2; ++i) {
        const Direction& D = dirs_[i];
        float* dst = i == 0 ? col_out : row_out;
        if (!D.present()) {
          std::fill(dst, dst + w, kNaN);
          continue;
        }
        k_positions(pos_hi_[i].data(), pos_lo_[i].data(), ok_[i].data(), dst, w);
        if (!D.phase.empty()) {
          refine_phase(D, ok_[i].data(), row_of, dst);
          k_and(ok_all_.data(), ok_[i].data(), w);
        }
      }
      k_finish_row(ok_all_.data(), margin_.data(), d_.data(), amb, wh, to8, out_.mask.template ptr<std::uint8_t>(y),
                   out_.confidence.template ptr<float>(y), out_.white.template ptr<float>(y), col_out, row_out, w);
    }
    int decoded = 0, lit = 0, beyond = 0;
    k_count(ok_all_.data(), lit_.data(), beyond_.data(), w, &decoded, &lit, &beyond);
    counts.decoded += decoded;
    counts.shadowed += w - lit;
    counts.out_of_range += beyond;
  }

 private:
  // N-step phase: phi = atan2(sum I_n sin t_n, sum I_n cos t_n), t_n = 2 pi n / N, is 2 pi x / P at
  // projector position x; the Gray integer picks the period.
  template <typename RowOf>
  void refine_phase(const Direction& D, Acc* ok, RowOf& row_of, float* dst) {
    const int w = w_;
    const int n_steps = static_cast<int>(D.phase.size());
    float* s = sin_.data();
    float* c = cos_.data();
    std::fill(s, s + w, 0.0f);
    std::fill(c, c + w, 0.0f);
    for (int n = 0; n < n_steps; ++n) {
      const float sn = static_cast<float>(std::sin(2.0 * M_PI * n / n_steps));
      const float cn = static_cast<float>(std::cos(2.0 * M_PI * n / n_steps));
      const Acc* p = row_of(D.phase[static_cast<std::size_t>(n)]);
      for (int x = 0; x < w; ++x) {
        s[x] += sn * static_cast<float>(p[x]);
        c[x] += cn * static_cast<float>(p[x]);
      }
    }
    const double period = D.period;
    const double min_amp = min_modulation_ * n_steps / 2.0;
    // Automatic gap: what the lenient planes can be off by, plus a pixel for the phase itself.
    const double max_gap = max_gap_ > 0 ? max_gap_ : double(1 << D.lenient) + 1.0;
    long rejected = 0;
    for (int x = 0; x < w; ++x) {
      if (!ok[x]) continue;
      const double sx = s[x], cx = c[x];
      if (std::hypot(sx, cx) < min_amp) {
        ok[x] = 0;
        dst[x] = kNaN;
        ++rejected;
        continue;
      }
      double phi = std::atan2(sx, cx);
      if (phi < 0) phi += 2.0 * M_PI;
      const double within = phi / (2.0 * M_PI) * period;  // [0, P)
      const double gray = dst[x];
      const double k = std::round((gray - within) / period);
      const double refined = k * period + within;
      if (std::abs(refined - gray) > max_gap || refined < -0.5 || refined > D.extent - 0.5) {
        ok[x] = 0;
        dst[x] = kNaN;
        ++rejected;
        continue;
      }
      dst[x] = static_cast<float>(refined);
    }
    counts.phase_rejected += rejected;
  }

  const std::vector<cv::Mat>& frames_;
  Decoded& out_;
  int w_;
  std::vector<Acc> hi_, lo_, wh_, amb_, d_, g_, strong_, lit_, margin_, beyond_;
  std::vector<Acc> ok_all_;
  std::vector<Acc> pos_hi_[2], pos_lo_[2], ok_[2];  // per direction: columns, rows
  std::vector<float> sin_, cos_;                       // phase sums
  Direction dirs_[2];                                  // columns, rows
  std::vector<int> hf_;
  RowPlan<Acc> plan_;
  int white_index_ = -1, black_index_ = -1;
  double scale_ = 1, min_modulation_ = 0, max_gap_ = 1;
  float b_ = 0;
  bool has_phase_ = false;
};

template <typename Acc>
void decode_all(const PatternSequence& s, const std::vector<cv::Mat>& frames, const DecodeOptions& o, Decoded& out) {
  // Rows are independent: OpenCV's thread pool takes bands of rows (cv::setNumThreads sets how many
  // threads; 1 keeps it on the calling thread), each band with its own row buffers and counts.
  std::mutex merge;
  const int rows = frames.front().rows;
  cv::parallel_for_(
      cv::Range(0, rows),
      [&](const cv::Range& band) {
        RowDecoder<Acc> decoder(s, frames, o, out);
        for (int y = band.start; y < band.end; ++y) decoder.run_row(y);
        const std::lock_guard<std::mutex> lock(merge);
        out.summary.decoded += decoder.counts.decoded;
        out.summary.shadowed += decoder.counts.shadowed;
        out.summary.out_of_range += decoder.counts.out_of_range;
        out.summary.phase_rejected += decoder.counts.phase_rejected;
      },
      // A band of ~64 rows amortises the decoder's set-up and keeps the pool's hand-offs rare.
      std::max(1.0, rows / 64.0));
}

}  // namespace

bool DecodeOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!(min_white_black >= 0 && min_white_black <= 255)) return fail("min_white_black must be in 0 .. 255");
  if (!(min_direct >= 0 && min_direct <= 255)) return fail("min_direct must be in 0 .. 255");
  if (!(min_bit_contrast >= 0 && min_bit_contrast <= 255)) return fail("min_bit_contrast must be in 0 .. 255");
  if (!(projector_black >= 0 && projector_black < 1)) return fail("projector_black must be in [0, 1)");
  if (direct_light_planes < 1 || direct_light_planes > 16) return fail("direct_light_planes must be in 1 .. 16");
  if (!(min_phase_modulation >= 0 && min_phase_modulation <= 255)) return fail("min_phase_modulation must be in 0 .. 255");
  if (!(max_phase_gray_gap >= 0 && max_phase_gray_gap <= 64))
    return fail("max_phase_gray_gap must be in 0 (automatic) .. 64");
  if (!(max_neighbour_jump_periods >= 0 && max_neighbour_jump_periods <= 64))
    return fail("max_neighbour_jump_periods must be in 0 (off) .. 64");
  return true;
}

std::string DecodeSummary::FullReport() const {
  std::ostringstream o;
  const double total = std::max(1.0, static_cast<double>(camera_width) * camera_height);
  o << "decoded " << decoded << " of " << camera_width << "x" << camera_height << " camera pixels ("
    << std::fixed;
  o.precision(1);
  o << 100.0 * decoded / total << " %) into a " << projector_width << "x" << projector_height << " projector\n"
    << "  shadowed (weak white-black or direct light) " << shadowed << "\n"
    << "  uncertain bits " << uncertain << ", codes beyond the projector " << out_of_range << "\n";
  if (phase_columns || phase_rows)
    o << "  phase refinement on " << (phase_columns ? "columns" : "") << (phase_columns && phase_rows ? " and " : "")
      << (phase_rows ? "rows" : "") << ", rejected " << phase_rejected << ", inconsistent with neighbours "
      << inconsistent << "\n";
  o.precision(3);
  o << "  " << seconds * 1000.0 << " ms\n";
  return o.str();
}

void decode_into(const PatternSequence& sequence, const std::vector<cv::Mat>& frames, const DecodeOptions& options,
                 Decoded& out) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "decode options", why);
  if (static_cast<int>(frames.size()) != sequence.size())
    throw Error(ErrorKind::inconsistent, "frames",
                std::to_string(frames.size()) + " frames for a sequence of " + std::to_string(sequence.size()));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const cv::Mat& f = frames[i];
    if (f.empty() || f.size() != frames.front().size() || f.type() != frames.front().type() ||
        (f.type() != CV_8UC1 && f.type() != CV_16UC1))
      throw Error(ErrorKind::inconsistent, "frame " + std::to_string(i),
                  "differs in size or type from frame 0, or is not 8/16-bit grey");
  }
  const auto start = std::chrono::steady_clock::now();
  const cv::Size size = frames.front().size();
  // create() keeps the buffers when they already have this size and type.
  out.column.create(size, CV_32FC1);
  out.row.create(size, CV_32FC1);
  out.mask.create(size, CV_8UC1);
  out.confidence.create(size, CV_32FC1);
  out.white.create(size, CV_32FC1);
  out.summary = DecodeSummary{};
  if (frames.front().depth() == CV_8U) decode_all<std::uint8_t>(sequence, frames, options, out);
  else decode_all<std::uint16_t>(sequence, frames, options, out);
  DecodeSummary& s = out.summary;
  // The spatial-consistency pass (consistency.h), in phase periods of each direction.
  const double jump = options.max_neighbour_jump_periods;
  s.inconsistent = reject_neighbour_jumps(out, jump * sequence.phase_column_period() * (sequence.phase_column_steps() > 0),
                                          jump * sequence.phase_row_period() * (sequence.phase_row_steps() > 0));
  s.decoded -= s.inconsistent;
  s.camera_width = size.width;
  s.camera_height = size.height;
  s.projector_width = sequence.width();
  s.projector_height = sequence.height();
  s.phase_columns = sequence.phase_column_steps() > 0;
  s.phase_rows = sequence.phase_row_steps() > 0;
  s.uncertain = static_cast<long>(size.area()) - s.decoded - s.shadowed - s.out_of_range - s.phase_rejected - s.inconsistent;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (s.decoded == 0)
    throw Error(ErrorKind::malformed, "frames",
                "not a single pixel decodes: the frames show no projected pattern (all dark, or all alike)");
}

Decoded decode(const PatternSequence& sequence, const std::vector<cv::Mat>& frames, const DecodeOptions& options) {
  Decoded out;
  decode_into(sequence, frames, options, out);
  return out;
}

void write_decoded(const Decoded& decoded, const std::filesystem::path& dir) {
  write_image(dir / "column.tiff", decoded.column);
  write_image(dir / "row.tiff", decoded.row);
  write_image(dir / "mask.png", decoded.mask);
}

}  // namespace facecap::structured_light
