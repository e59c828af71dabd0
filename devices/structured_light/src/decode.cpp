// Robust Gray-code (+ phase) decoding, one camera row at a time (see decode.h for the method).
#include "facecap/structured_light/decode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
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

// The per-row kernels. Every buffer holds one value per camera pixel in the frames' own type `Acc`
// (uint8 for 8-bit frames: sixteen lanes per SSE2 register), flags are 0/1 in the same type, codes
// are packed eight (sixteen) bit planes to a lane, and every pointer is a restrict parameter, so
// GCC vectorises each loop.

template <typename T, typename Acc>
[[gnu::always_inline]] inline void max_min(const T* __restrict p, Acc* __restrict hi, Acc* __restrict lo, int w) {
  for (int x = 0; x < w; ++x) {
    const Acc v = p[x];
    hi[x] = std::max(hi[x], v);
    lo[x] = std::min(lo[x], v);
  }
}

// Direct/global separation once per pixel (float), giving the integer thresholds of the per-bit
// rule. Light that is there in the black frame too (ambient) is neither direct nor global: it is
// taken off before the separation and the thresholds sit on top of it.
template <typename Acc>
[[gnu::always_inline]] inline void separate(const Acc* __restrict hi, const Acc* __restrict lo, const Acc* __restrict wh, const Acc* __restrict amb,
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

// One bit plane (pattern p, inverse q) by the rule of decode.h, shifted into `code`.
template <typename T, typename Acc>
[[gnu::always_inline]] inline void classify_plane(const T* __restrict p, const T* __restrict q, const Acc* __restrict d, const Acc* __restrict g,
                    const Acc* __restrict strong, Acc min_contrast, Acc* __restrict code, Acc* __restrict ok,
                    Acc* __restrict weak, Acc* __restrict margin, int w) {
  for (int x = 0; x < w; ++x) {
    const Acc pv = p[x], qv = q[x];
    const Acc st = strong[x];
    const Acc above = pv > qv;
    const Acc is0 = (pv <= d[x]) & (qv >= g[x]);
    const Acc is1 = (pv >= g[x]) & (qv <= d[x]);
    const Acc bit = static_cast<Acc>((st & above) | ((st ^ 1) & (is0 ^ 1) & is1));
    const Acc diff = static_cast<Acc>(pv > qv ? pv - qv : qv - pv);
    // Where the direct light dominates, p vs q decides. A pixel on a stripe edge has p ~ q in one
    // plane, and either answer there is a neighbouring column (Gray code: neighbours differ in one
    // bit); p ~ q in a second plane means the optics wash the pattern out and noise would decide:
    // `weak` counts those bits, and more than one makes the pixel uncertain (gray_to_position).
    // p == q exactly (frequent on a stripe edge with 8-bit frames) is such a faint bit, not an
    // uncertain one: ruling it out made ~2 % of a face's pixels (noise speckle) undecodable.
    const Acc faint = static_cast<Acc>(st & (diff < min_contrast));
    weak[x] = static_cast<Acc>(weak[x] + faint);
    ok[x] = static_cast<Acc>(ok[x] & (st | ((st ^ 1) & (is0 | is1))));
    code[x] = static_cast<Acc>((code[x] << 1) | bit);
    margin[x] = std::min(margin[x], diff);
  }
}

// Gray to binary by prefix xor, range check, and the float map (NaN where not decoded).
// `hi` holds the more significant planes, `lo` the last `lo_bits` ones.
template <typename Acc>
[[gnu::always_inline]] inline void gray_to_position(const Acc* __restrict hi, const Acc* __restrict lo, int lo_bits,
                                                   const Acc* __restrict weak, Acc* __restrict ok,
                                                   Acc* __restrict beyond, int extent, float* __restrict dst, int w) {
  const float nan = kNaN;
  for (int x = 0; x < w; ++x) {
    ok[x] = static_cast<Acc>(ok[x] & (weak[x] <= 1));
    std::int32_t v = (static_cast<std::int32_t>(hi[x]) << lo_bits) | static_cast<std::int32_t>(lo[x]);
    v ^= v >> 1;
    v ^= v >> 2;
    v ^= v >> 4;
    v ^= v >> 8;
    const Acc in = v < extent;
    beyond[x] = static_cast<Acc>(beyond[x] | (ok[x] & (in ^ 1)));
    ok[x] = static_cast<Acc>(ok[x] & in);
    dst[x] = ok[x] ? static_cast<float>(v) : nan;
  }
}

// The row's outputs: mask, confidence (weakest bit over the direct light), white in 8-bit levels,
// and NaN in both maps where either direction failed.
template <typename Acc>
[[gnu::always_inline]] inline void finish_row(const Acc* __restrict ok, const Acc* __restrict margin, const Acc* __restrict d, const Acc* __restrict amb,
                const Acc* __restrict wh, float to8, std::uint8_t* __restrict mask, float* __restrict conf,
                float* __restrict white, float* __restrict col, float* __restrict row, int w) {
  const float nan = kNaN;
  for (int x = 0; x < w; ++x) {
    const bool good = ok[x] != 0;
    mask[x] = static_cast<std::uint8_t>(good ? 255 : 0);
    float direct = static_cast<float>(d[x] - amb[x]);
    direct = direct > 1.0f ? direct : 1.0f;
    float c = static_cast<float>(margin[x]) / direct;
    c = c < 1.0f ? c : 1.0f;
    conf[x] = good ? c : 0.0f;
    white[x] = static_cast<float>(wh[x]) * to8;
    col[x] = good ? col[x] : nan;
    row[x] = good ? row[x] : nan;
  }
}

// 8-bit frames are the common case: their kernels are compiled three times, for AVX-512 (x86-64-v4,
// 64 lanes), AVX2 (32 lanes) and the SSE2 baseline, and the loader picks one for the CPU at hand
// (GCC target_clones, glibc ifunc).
#define FACECAP_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
using u8 = std::uint8_t;
FACECAP_SIMD_CLONES void k_max_min(const u8* __restrict p, u8* __restrict hi, u8* __restrict lo, int w) {
  max_min<u8, u8>(p, hi, lo, w);
}
FACECAP_SIMD_CLONES void k_separate(const u8* __restrict hi, const u8* __restrict lo, const u8* __restrict wh,
                                    const u8* __restrict amb, float b, u8 min_direct, u8 min_white_black,
                                    u8* __restrict d, u8* __restrict g, u8* __restrict strong, u8* __restrict lit,
                                    int w) {
  separate<u8>(hi, lo, wh, amb, b, min_direct, min_white_black, d, g, strong, lit, w);
}
FACECAP_SIMD_CLONES void k_classify_plane(const u8* __restrict p, const u8* __restrict q, const u8* __restrict d,
                                          const u8* __restrict g, const u8* __restrict strong, u8 min_contrast,
                                          u8* __restrict code, u8* __restrict ok, u8* __restrict weak,
                                          u8* __restrict margin, int w) {
  classify_plane<u8, u8>(p, q, d, g, strong, min_contrast, code, ok, weak, margin, w);
}
FACECAP_SIMD_CLONES void k_gray_to_position(const u8* __restrict hi, const u8* __restrict lo, int lo_bits,
                                            const u8* __restrict weak, u8* __restrict ok, u8* __restrict beyond,
                                            int extent, float* __restrict dst, int w) {
  gray_to_position<u8>(hi, lo, lo_bits, weak, ok, beyond, extent, dst, w);
}
FACECAP_SIMD_CLONES void k_finish_row(const u8* __restrict ok, const u8* __restrict margin, const u8* __restrict d,
                                      const u8* __restrict amb, const u8* __restrict wh, float to8,
                                      std::uint8_t* __restrict mask, float* __restrict conf, float* __restrict white,
                                      float* __restrict col, float* __restrict row, int w) {
  finish_row<u8>(ok, margin, d, amb, wh, to8, mask, conf, white, col, row, w);
}
FACECAP_SIMD_CLONES void k_and(u8* __restrict a, const u8* __restrict b, int w) {
  for (int x = 0; x < w; ++x) a[x] = static_cast<u8>(a[x] & b[x]);
}
FACECAP_SIMD_CLONES void k_count(const u8* __restrict a, const u8* __restrict b, const u8* __restrict c, int w,
                                 int* na, int* nb, int* nc) {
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
void k_and(Acc* a, const Acc* b, int w) {
  for (int x = 0; x < w; ++x) a[x] = static_cast<Acc>(a[x] & b[x]);
}
template <typename Acc>
void k_count(const Acc* a, const Acc* b, const Acc* c, int w, int* na, int* nb, int* nc) {
  *na = *nb = *nc = 0;
  for (int x = 0; x < w; ++x) {
    *na += a[x];
    *nb += b[x];
    *nc += c[x];
  }
}
// Other depths: the templates as they are.
template <typename T, typename Acc>
void k_max_min(const T* p, Acc* hi, Acc* lo, int w) { max_min<T, Acc>(p, hi, lo, w); }
template <typename Acc>
void k_separate(const Acc* hi, const Acc* lo, const Acc* wh, const Acc* amb, float b, Acc md, Acc mwb, Acc* d, Acc* g,
                Acc* strong, Acc* lit, int w) {
  separate<Acc>(hi, lo, wh, amb, b, md, mwb, d, g, strong, lit, w);
}
template <typename T, typename Acc>
void k_classify_plane(const T* p, const T* q, const Acc* d, const Acc* g, const Acc* strong, Acc min_contrast,
                      Acc* code, Acc* ok, Acc* weak, Acc* margin, int w) {
  classify_plane<T, Acc>(p, q, d, g, strong, min_contrast, code, ok, weak, margin, w);
}
template <typename Acc>
void k_gray_to_position(const Acc* hi, const Acc* lo, int lo_bits, const Acc* weak, Acc* ok, Acc* beyond, int extent,
                        float* dst, int w) {
  gray_to_position<Acc>(hi, lo, lo_bits, weak, ok, beyond, extent, dst, w);
}
template <typename Acc>
void k_finish_row(const Acc* ok, const Acc* margin, const Acc* d, const Acc* amb, const Acc* wh, float to8,
                  std::uint8_t* mask, float* conf, float* white, float* col, float* row, int w) {
  finish_row<Acc>(ok, margin, d, amb, wh, to8, mask, conf, white, col, row, w);
}

template <typename T, typename Acc>
class RowDecoder {
 public:
  RowDecoder(const PatternSequence& s, const std::vector<cv::Mat>& frames, const DecodeOptions& o, Decoded& out)
      : frames_(frames), out_(out), w_(frames.front().cols) {
    for (auto* v : {&hi_, &lo_, &wh_, &amb_, &d_, &g_, &strong_, &lit_, &code_hi_, &code_lo_, &weak_, &ok_, &ok_all_, &margin_,
                    &beyond_, &spare_ok_, &spare_weak_, &spare_margin_})
      v->assign(static_cast<std::size_t>(w_), Acc(0));
    scale_ = sizeof(T) == 1 ? 1.0 : 65535.0 / 255.0;
    min_white_black_ = static_cast<Acc>(std::ceil(o.min_white_black * scale_));
    min_direct_ = static_cast<Acc>(std::ceil(o.min_direct * scale_));
    min_contrast_ = static_cast<Acc>(std::max(1.0, std::ceil(o.min_bit_contrast * scale_)));
    b_ = static_cast<float>(o.projector_black);
    min_modulation_ = o.min_phase_modulation * scale_;
    max_gap_ = o.max_phase_gray_gap;
    cols_ = direction_of(s, true);
    rows_ = direction_of(s, false);
    white_index_ = s.find(PatternKind::white);
    black_index_ = s.find(PatternKind::black);
    // The finest planes carry the direct/global separation (a pixel is lit in about half of them).
    // With phase, the lenient planes are left out here too: light that spreads under skin washes
    // them out, and as estimates of the direct light they would call a well-lit pixel dark.
    for (const Direction* d : {&cols_, &rows_}) {
      const int strict = d->bits - d->lenient;
      const int n = std::min(strict, o.direct_light_planes);
      for (int k = strict - n; k < strict; ++k) {
        hf_.push_back(d->pattern[static_cast<std::size_t>(k)]);
        hf_.push_back(d->inverse[static_cast<std::size_t>(k)]);
      }
    }
  }

  DecodeSummary counts;  // this decoder's rows only

  void run_row(int y) {
    const int w = w_;
    auto row_of = [&](int index) { return frames_[static_cast<std::size_t>(index)].template ptr<T>(y); };
    const Direction& first = cols_.present() ? cols_ : rows_;
    // White and black straight from their frames (Acc is the frames' type), else built.
    const Acc* wh = wh_.data();
    const Acc* amb = amb_.data();
    if (white_index_ >= 0 && black_index_ >= 0) {
      wh = row_of(white_index_);
      amb = row_of(black_index_);
    } else {
      // No white and black frames: the brighter of the coarsest pair is white, and nothing is known
      // of the ambient light.
      const T* pp = row_of(first.pattern[0]);
      const T* qp = row_of(first.inverse[0]);
      for (int x = 0; x < w; ++x) {
        wh_[static_cast<std::size_t>(x)] = std::max<Acc>(pp[x], qp[x]);
        amb_[static_cast<std::size_t>(x)] = 0;
      }
    }
    std::fill(hi_.begin(), hi_.end(), Acc(0));
    std::fill(lo_.begin(), lo_.end(), std::numeric_limits<Acc>::max());
    for (int index : hf_) k_max_min(row_of(index), hi_.data(), lo_.data(), w);
    k_separate(hi_.data(), lo_.data(), wh, amb, b_, min_direct_, min_white_black_, d_.data(),
                  g_.data(), strong_.data(), lit_.data(), w);

    std::fill(margin_.begin(), margin_.end(), std::numeric_limits<Acc>::max());
    std::fill(beyond_.begin(), beyond_.end(), Acc(0));
    ok_all_ = lit_;
    float* col_out = out_.column.template ptr<float>(y);
    float* row_out = out_.row.template ptr<float>(y);
    for (int dir = 0; dir < 2; ++dir) {
      const Direction& D = dir == 0 ? cols_ : rows_;
      float* dst = dir == 0 ? col_out : row_out;
      if (!D.present()) {
        std::fill(dst, dst + w, kNaN);
        continue;
      }
      std::fill(code_hi_.begin(), code_hi_.end(), Acc(0));
      std::fill(code_lo_.begin(), code_lo_.end(), Acc(0));
      std::fill(weak_.begin(), weak_.end(), Acc(0));
      ok_ = lit_;
      constexpr int kLaneBits = 8 * sizeof(Acc);
      const int lo_bits = std::min(D.bits, kLaneBits);
      for (int k = 0; k < D.bits; ++k) {
        // A lenient plane's bit still enters the code, but its doubts (and its contrast, which is
        // not what the confidence should report) go to scratch buffers that nothing reads.
        const bool lenient = D.bits - 1 - k < D.lenient;
        k_classify_plane(row_of(D.pattern[static_cast<std::size_t>(k)]), row_of(D.inverse[static_cast<std::size_t>(k)]),
                         d_.data(), g_.data(), strong_.data(), min_contrast_,
                         (k < D.bits - lo_bits ? code_hi_ : code_lo_).data(), (lenient ? spare_ok_ : ok_).data(),
                         (lenient ? spare_weak_ : weak_).data(), (lenient ? spare_margin_ : margin_).data(), w);
      }
      k_gray_to_position(code_hi_.data(), code_lo_.data(), lo_bits, weak_.data(), ok_.data(), beyond_.data(), D.extent, dst, w);
      if (!D.phase.empty()) refine_phase(D, row_of, dst);
      k_and(ok_all_.data(), ok_.data(), w);
    }
    k_finish_row(ok_all_.data(), margin_.data(), d_.data(), amb, wh,
               static_cast<float>(1.0 / scale_), out_.mask.template ptr<std::uint8_t>(y),
               out_.confidence.template ptr<float>(y), out_.white.template ptr<float>(y), col_out, row_out, w);
    int decoded = 0, lit = 0, beyond = 0;
    k_count(ok_all_.data(), lit_.data(), beyond_.data(), w, &decoded, &lit, &beyond);
    const int shadowed = w - lit;
    counts.decoded += decoded;
    counts.shadowed += shadowed;
    counts.out_of_range += beyond;
  }

 private:
  // N-step phase: phi = atan2(sum I_n sin t_n, sum I_n cos t_n), t_n = 2 pi n / N, is 2 pi x / P at
  // projector position x; the Gray integer picks the period.
  template <typename RowOf>
  void refine_phase(const Direction& D, RowOf& row_of, float* dst) {
    Acc* ok = ok_.data();
    const int w = w_;
    const int n_steps = static_cast<int>(D.phase.size());
    std::vector<float> s(static_cast<std::size_t>(w), 0.0f), c(static_cast<std::size_t>(w), 0.0f);
    for (int n = 0; n < n_steps; ++n) {
      const float sn = static_cast<float>(std::sin(2.0 * M_PI * n / n_steps));
      const float cn = static_cast<float>(std::cos(2.0 * M_PI * n / n_steps));
      const T* p = row_of(D.phase[static_cast<std::size_t>(n)]);
      for (int x = 0; x < w; ++x) {
        s[static_cast<std::size_t>(x)] += sn * static_cast<float>(p[x]);
        c[static_cast<std::size_t>(x)] += cn * static_cast<float>(p[x]);
      }
    }
    const double period = D.period;
    const double min_amp = min_modulation_ * n_steps / 2.0;
    // Automatic gap: what the lenient planes can be off by, plus a pixel for the phase itself.
    const double max_gap = max_gap_ > 0 ? max_gap_ : double(1 << D.lenient) + 1.0;
    long rejected = 0;
    for (int x = 0; x < w; ++x) {
      if (!ok[x]) continue;
      const double sx = s[static_cast<std::size_t>(x)], cx = c[static_cast<std::size_t>(x)];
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
  std::vector<Acc> hi_, lo_, wh_, amb_, d_, g_, strong_, lit_, code_hi_, code_lo_, weak_, ok_, ok_all_, margin_, beyond_;
  std::vector<Acc> spare_ok_, spare_weak_, spare_margin_;  // sinks for the lenient planes' doubts
  Direction cols_, rows_;
  std::vector<int> hf_;
  int white_index_ = -1, black_index_ = -1;
  double scale_ = 1, min_modulation_ = 0, max_gap_ = 1;
  float b_ = 0;
  Acc min_white_black_ = 0, min_direct_ = 0, min_contrast_ = 1;
};

template <typename T, typename Acc>
void decode_all(const PatternSequence& s, const std::vector<cv::Mat>& frames, const DecodeOptions& o, Decoded& out) {
  // Rows are independent: OpenCV's thread pool takes bands of rows (cv::setNumThreads sets how many
  // threads; 1 keeps it on the calling thread), each band with its own row buffers and counts.
  std::mutex merge;
  const int rows = frames.front().rows;
  cv::parallel_for_(
      cv::Range(0, rows),
      [&](const cv::Range& band) {
        RowDecoder<T, Acc> decoder(s, frames, o, out);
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
  if (frames.front().depth() == CV_8U) decode_all<std::uint8_t, std::uint8_t>(sequence, frames, options, out);
  else decode_all<std::uint16_t, std::uint16_t>(sequence, frames, options, out);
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
