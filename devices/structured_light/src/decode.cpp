// Robust Gray-code (+ phase) decoding, one camera row at a time (see decode.h for the method).
#include "facecap/structured_light/decode.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <immintrin.h>
#include <initializer_list>
#include <limits>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <sstream>
#include <utility>

#include "decode_kernels.h"
#include "facecap/core/cpu_features.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/core/parallel_tasks.h"
#include "facecap/structured_light/consistency.h"

namespace facecap::structured_light {
namespace {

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

using detail::BandPlan;
using detail::kBandPixels;
using detail::Kernels;
using detail::kNaN;

// The level a DecodeKernels names; automatic: the level kernels run at (core/cpu_features.h).
CpuLevel level_of(DecodeKernels k) {
  switch (k) {
    case DecodeKernels::avx512:
      return CpuLevel::avx512;
    case DecodeKernels::avx2:
      return CpuLevel::avx2;
    case DecodeKernels::sse2:
      return CpuLevel::baseline;
    default:
      return widest_supported();
  }
}

// The kernels' versions this build has, by level (decode_kernels.simd.cpp).
std::array<const detail::KernelSet*, kCpuLevelCount> built_kernel_sets() {
  std::array<const detail::KernelSet*, kCpuLevelCount> built{&detail::simd_baseline::kernel_set};
#if FACECAP_SIMD_DECODE_KERNELS_AVX2
  built[static_cast<std::size_t>(CpuLevel::avx2)] = &detail::simd_avx2::kernel_set;
#endif
#if FACECAP_SIMD_DECODE_KERNELS_AVX512
  built[static_cast<std::size_t>(CpuLevel::avx512)] = &detail::simd_avx512::kernel_set;
#endif
  return built;
}

template <typename Acc>
const Kernels<Acc>& kernels_of(DecodeKernels k) {
  return widest_built(built_kernel_sets(), level_of(k))->template of<Acc>();
}

// Decodes bands of rows; one per thread, its band buffers reused from band to band.
template <typename Acc>
class BandDecoder {
 public:
  BandDecoder(const PatternSequence& s, const std::vector<cv::Mat>& frames, const DecodeOptions& o,
              const Kernels<Acc>& kernels, Decoded& out)
      : frames_(frames), out_(out), k_(kernels), w_(frames.front().cols) {
    band_rows_ = std::max(1, kBandPixels / w_);
    const auto n = static_cast<std::size_t>(band_rows_) * static_cast<std::size_t>(w_);
    for (auto* v : {&hi_, &lo_, &wh_, &amb_, &d_, &g_, &strong_, &lit_, &lo_bound_, &hi_bound_, &faint_below_,
                    &margin_, &beyond_, &ok_all_, &pos_hi_[0],
                    &pos_hi_[1], &pos_lo_[0], &pos_lo_[1], &ok_[0], &ok_[1], &faint_[0], &faint_[1]})
      v->assign(n, Acc(0));
    scale_ = sizeof(Acc) == 1 ? 1.0 : 65535.0 / 255.0;
    b_ = static_cast<float>(o.projector_black);
    min_modulation_ = o.min_phase_modulation * scale_;
    max_gap_ = o.max_phase_gray_gap;
    has_phase_ = s.phase_column_steps() > 0 || s.phase_row_steps() > 0;
    dirs_[0] = direction_of(s, true);
    dirs_[1] = direction_of(s, false);
    white_index_ = s.find(PatternKind::white);
    black_index_ = s.find(PatternKind::black);
    plan_.white_black_built = white_index_ < 0 || black_index_ < 0;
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
      if (D.bits > BandPlan<Acc>::kMaxBits)
        throw Error(ErrorKind::internal, "decode", "more Gray planes than the kernel holds");
      for (int k = 0; k < D.bits; ++k) {
        P.p[k] = stream++;
        P.q[k] = stream++;
      }
      const int strict = D.bits - D.lenient;
      const int n_hf = std::min(strict, o.direct_light_planes);
      for (int k = strict - n_hf; k < strict; ++k) {
        hf_.push_back(D.pattern[static_cast<std::size_t>(k)]);
        hf_.push_back(D.inverse[static_cast<std::size_t>(k)]);
        plan_.hf[plan_.n_hf++] = P.p[k];
        plan_.hf[plan_.n_hf++] = P.q[k];
      }
      constexpr int kLaneBits = 8 * sizeof(Acc);
      P.bits = D.bits;
      P.strict = strict;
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
      P.faint = faint_[i].data();
    }
    plan_.n_streams = stream;
    plan_.ok_all = ok_all_.data();
    plan_.beyond = beyond_.data();
    plan_.margin = margin_.data();
    plan_.d = d_.data();
    plan_.g = g_.data();
    plan_.strong = strong_.data();
    plan_.lit = lit_.data();
    plan_.lo_bound = lo_bound_.data();
    plan_.hi_bound = hi_bound_.data();
    plan_.faint_below = faint_below_.data();
    plan_.hi = hi_.data();
    plan_.lo = lo_.data();
    plan_.light_given = b_ != 0.0f;
    if (has_phase_) {
      sin_.assign(static_cast<std::size_t>(w_), 0.0f);
      cos_.assign(static_cast<std::size_t>(w_), 0.0f);
    }
  }

  DecodeSummary counts;  // this decoder's rows only
  int band_rows() const { return band_rows_; }

  // Rows [y0, y0 + rows), rows <= band_rows().
  // One function (about 110 lines) on purpose: it is the decoder's hot loop (bench_structured_light),
  // and split into a member function per step (white and black, planes, light separation, outputs,
  // per-row finish) it measured slower in an A/B run of bench/compare.sh, so its steps are marked
  // by comments instead.
  void run_band(int y0, int rows, int next_rows) {
    const int w = w_;
    auto row_of = [&](int index, int y) { return frames_[static_cast<std::size_t>(index)].template ptr<Acc>(y); };
    auto step_of = [&](int index) {
      return static_cast<std::ptrdiff_t>(frames_[static_cast<std::size_t>(index)].step1());
    };
    const Direction& first = dirs_[0].present() ? dirs_[0] : dirs_[1];
    // White and black straight from their frames (Acc is the frames' type), else built.
    if (!plan_.white_black_built) {
      plan_.streams[BandPlan<Acc>::kWhite] = row_of(white_index_, y0);
      plan_.streams[BandPlan<Acc>::kBlack] = row_of(black_index_, y0);
      plan_.steps[BandPlan<Acc>::kWhite] = step_of(white_index_);
      plan_.steps[BandPlan<Acc>::kBlack] = step_of(black_index_);
    } else {
      // No white and black frames: the brighter of the coarsest pair is white, and nothing is known
      // of the ambient light.
      for (int r = 0; r < rows; ++r) {
        const Acc* pp = row_of(first.pattern[0], y0 + r);
        const Acc* qp = row_of(first.inverse[0], y0 + r);
        Acc* wh = wh_.data() + r * w;
        Acc* amb = amb_.data() + r * w;
        for (int x = 0; x < w; ++x) {
          wh[x] = std::max<Acc>(pp[x], qp[x]);
          amb[x] = 0;
        }
      }
      plan_.streams[BandPlan<Acc>::kWhite] = wh_.data();
      plan_.streams[BandPlan<Acc>::kBlack] = amb_.data();
      plan_.steps[BandPlan<Acc>::kWhite] = plan_.steps[BandPlan<Acc>::kBlack] = w;
    }
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < dirs_[i].bits; ++k) {
        const int p = dirs_[i].pattern[static_cast<std::size_t>(k)], q = dirs_[i].inverse[static_cast<std::size_t>(k)];
        plan_.streams[plan_.dir[i].p[k]] = row_of(p, y0);
        plan_.streams[plan_.dir[i].q[k]] = row_of(q, y0);
        plan_.steps[plan_.dir[i].p[k]] = step_of(p);
        plan_.steps[plan_.dir[i].q[k]] = step_of(q);
      }
    const Acc* wh_rows = plan_.streams[BandPlan<Acc>::kWhite];
    const Acc* amb_rows = plan_.streams[BandPlan<Acc>::kBlack];
    const std::ptrdiff_t wh_step = plan_.steps[BandPlan<Acc>::kWhite], amb_step = plan_.steps[BandPlan<Acc>::kBlack];
    if (plan_.light_given) {
      for (int r = 0; r < rows; ++r) {
        Acc* hi = hi_.data() + r * w;
        Acc* lo = lo_.data() + r * w;
        std::fill(hi, hi + w, Acc(0));
        std::fill(lo, lo + w, std::numeric_limits<Acc>::max());
        for (int index : hf_) k_.max_min(row_of(index, y0 + r), hi, lo, w);
        k_.separate(hi, lo, wh_rows + r * wh_step, amb_rows + r * amb_step, b_, plan_.min_direct,
                    plan_.min_white_black, d_.data() + r * w, g_.data() + r * w, strong_.data() + r * w,
                    lit_.data() + r * w, w);
      }
    }
    plan_.next_rows = next_rows;
    if (!has_phase_) {
      plan_.out_col = out_.column.template ptr<float>(y0);
      plan_.out_row = out_.row.template ptr<float>(y0);
      plan_.out_conf = out_.confidence.template ptr<float>(y0);
      plan_.out_mask = out_.mask.template ptr<std::uint8_t>(y0);
      plan_.out_col_step = static_cast<std::ptrdiff_t>(out_.column.step1());
      plan_.out_row_step = static_cast<std::ptrdiff_t>(out_.row.step1());
      plan_.out_conf_step = static_cast<std::ptrdiff_t>(out_.confidence.step1());
      plan_.out_mask_step = static_cast<std::ptrdiff_t>(out_.mask.step1());
    }
    k_.fuse_band(plan_, w, rows);

    for (int r = 0; r < rows; ++r) {
      const int y = y0 + r;
      const std::size_t o = static_cast<std::size_t>(r) * static_cast<std::size_t>(w);
      const Acc* amb = amb_rows + r * amb_step;
      std::memcpy(out_.white.template ptr<Acc>(y), wh_rows + r * wh_step, static_cast<std::size_t>(w) * sizeof(Acc));
      float* col_out = out_.column.template ptr<float>(y);
      float* row_out = out_.row.template ptr<float>(y);
      if (!has_phase_) {
        // fuse_band wrote the outputs; a direction the sequence lacks has none.
        for (int i = 0; i < 2; ++i)
          if (!dirs_[i].present()) std::fill(i == 0 ? col_out : row_out, (i == 0 ? col_out : row_out) + w, kNaN);
      } else {
        // Phase rejects pixels that pass the Gray code in every direction: those that are ok_all
        // before refinement and not after (a pixel rejected in both directions counts once).
        auto decoded_in_row = [&] {
          int decoded = 0, lit = 0, beyond = 0;
          k_.count(ok_all_.data() + o, lit_.data() + o, beyond_.data() + o, w, &decoded, &lit, &beyond);
          return decoded;
        };
        const int gray_decoded = decoded_in_row();
        for (int i = 0; i < 2; ++i) {
          const Direction& D = dirs_[i];
          float* dst = i == 0 ? col_out : row_out;
          if (!D.present()) {
            std::fill(dst, dst + w, kNaN);
            continue;
          }
          k_.positions(pos_hi_[i].data() + o, pos_lo_[i].data() + o, ok_[i].data() + o, dst, w);
          if (!D.phase.empty()) {
            refine_phase(D, ok_[i].data() + o, y, dst);
            k_.bit_and(ok_all_.data() + o, ok_[i].data() + o, w);
          }
        }
        counts.phase_rejected += gray_decoded - decoded_in_row();
        k_.finish_row(ok_all_.data() + o, margin_.data() + o, d_.data() + o, amb,
                      out_.mask.template ptr<std::uint8_t>(y), out_.confidence.template ptr<float>(y), col_out,
                      row_out, w);
      }
    }
    int decoded = 0, lit = 0, beyond = 0;
    k_.count(ok_all_.data(), lit_.data(), beyond_.data(), rows * w, &decoded, &lit, &beyond);
    counts.decoded += decoded;
    counts.shadowed += rows * w - lit;
    counts.out_of_range += beyond;
  }

 private:
  // N-step phase: phi = atan2(sum I_n sin t_n, sum I_n cos t_n), t_n = 2 pi n / N, is 2 pi x / P at
  // projector position x; the Gray integer picks the period.
  void refine_phase(const Direction& D, Acc* ok, int y, float* dst) {
    const int w = w_;
    const int n_steps = static_cast<int>(D.phase.size());
    float* s = sin_.data();
    float* c = cos_.data();
    std::fill(s, s + w, 0.0f);
    std::fill(c, c + w, 0.0f);
    for (int n = 0; n < n_steps; ++n) {
      const float sn = static_cast<float>(std::sin(2.0 * M_PI * n / n_steps));
      const float cn = static_cast<float>(std::cos(2.0 * M_PI * n / n_steps));
      const Acc* p = frames_[static_cast<std::size_t>(D.phase[static_cast<std::size_t>(n)])].template ptr<Acc>(y);
      for (int x = 0; x < w; ++x) {
        s[x] += sn * static_cast<float>(p[x]);
        c[x] += cn * static_cast<float>(p[x]);
      }
    }
    const double period = D.period;
    const double min_amp = min_modulation_ * n_steps / 2.0;
    // Automatic gap: what the lenient planes can be off by, plus a pixel for the phase itself.
    const double max_gap = max_gap_ > 0 ? max_gap_ : double(1 << D.lenient) + 1.0;
    for (int x = 0; x < w; ++x) {
      if (!ok[x]) continue;
      const double sx = s[x], cx = c[x];
      if (std::hypot(sx, cx) < min_amp) {
        ok[x] = 0;
        dst[x] = kNaN;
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
        continue;
      }
      dst[x] = static_cast<float>(refined);
    }
  }

  const std::vector<cv::Mat>& frames_;
  Decoded& out_;
  const Kernels<Acc>& k_;
  int w_, band_rows_ = 1;
  std::vector<Acc> hi_, lo_, wh_, amb_, d_, g_, strong_, lit_, lo_bound_, hi_bound_, faint_below_, margin_, beyond_;
  std::vector<Acc> ok_all_;
  std::vector<Acc> pos_hi_[2], pos_lo_[2], ok_[2], faint_[2];  // per direction: columns, rows
  std::vector<float> sin_, cos_;                                // phase sums, one row
  Direction dirs_[2];                                           // columns, rows
  std::vector<int> hf_;
  BandPlan<Acc> plan_;
  int white_index_ = -1, black_index_ = -1;
  double scale_ = 1, min_modulation_ = 0, max_gap_ = 1;
  float b_ = 0;
  bool has_phase_ = false;
};

template <typename Acc>
void decode_all(const PatternSequence& s, const std::vector<cv::Mat>& frames, const DecodeOptions& o, Decoded& out) {
  // Rows are independent: OpenCV's thread pool takes stripes of rows (cv::setNumThreads sets how
  // many threads; 1 keeps it on the calling thread), each stripe with its own band buffers and counts.
  std::mutex merge;
  const int rows = frames.front().rows;
  const Kernels<Acc>& kernels = kernels_of<Acc>(o.kernels);
  cv::parallel_for_(
      cv::Range(0, rows),
      [&](const cv::Range& stripe) {
        BandDecoder<Acc> decoder(s, frames, o, kernels, out);
        for (int y = stripe.start; y < stripe.end; y += decoder.band_rows())
          decoder.run_band(y, std::min(decoder.band_rows(), stripe.end - y),
                           std::max(0, std::min(decoder.band_rows(), stripe.end - y - decoder.band_rows())));
        _mm_sfence();  // the kernels' non-temporal stores are weakly ordered: out is complete past here
        const std::lock_guard<std::mutex> lock(merge);
        out.summary.decoded += decoder.counts.decoded;
        out.summary.shadowed += decoder.counts.shadowed;
        out.summary.out_of_range += decoder.counts.out_of_range;
        out.summary.phase_rejected += decoder.counts.phase_rejected;
      },
      // A stripe of ~64 rows amortises the decoder's set-up and keeps the pool's hand-offs rare.
      std::max(1.0, rows / 64.0));
}

}  // namespace

bool kernels_supported(DecodeKernels kernels) {
  if (kernels == DecodeKernels::automatic) return true;
  const CpuLevel level = level_of(kernels);
  return cpu_supports(level) && built_kernel_sets()[static_cast<std::size_t>(level)] != nullptr;
}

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
  if (!kernels_supported(kernels))
    return fail("this CPU or build lacks the instruction set of the decoder kernels asked for");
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
  out.white.create(size, frames.front().type());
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
  // Three files side by side: encoding and flushing each to disk is most of the time they take.
  // The folder first, so the three do not race to create it.
  ensure_directory(dir);
  const std::pair<const char*, const cv::Mat*> files[] = {
      {"column.tiff", &decoded.column}, {"row.tiff", &decoded.row}, {"mask.png", &decoded.mask}};
  rethrow_first(run_tasks_in_parallel(3, [&](int i) { write_image(dir / files[i].first, *files[i].second); }));
}

}  // namespace facecap::structured_light
