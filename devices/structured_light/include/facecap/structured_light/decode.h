#pragma once
// Decoding a structured-light sequence: which projector column and row lit each camera pixel.
//
// Bits are classified robustly in the manner of Moreno & Taubin ("Simple, accurate, and robust
// projector-camera calibration", 3DIMPVT 2012, after Xu & Aliaga and Nayar et al.): per pixel, the
// direct light Ld and the global (indirect) light Lg are estimated from the highest-frequency Gray
// planes and their inverses, where a pixel is lit in about half of the frames:
//   L+ = max, L- = min over those frames;  Ld = (L+ - L-) / (1 - b);  Lg = 2 (L- - b L+) / (1 - b^2)
// (b: the projector's black level as a fraction of its white). A bit with pattern p and inverse q is
//   uncertain        when Ld < m (too little direct light: the pixel is not decodable at all),
//   p > q            when Ld > Lg (faint when |p - q| < min_bit_contrast; two faint bits: uncertain),
//   0                when p <= Ld and q >= Lg,   1 when p >= Lg and q <= Ld,   uncertain otherwise.
// A pixel with any uncertain bit, too little white-black contrast, or a code beyond the projector is
// not decoded. Gray code goes to binary by prefix xor; where phase frames are present the Gray
// integer is refined to sub-pixel by the N-step phase and checked against it.
//
// Speed: a band of a few camera rows at a time, in a handful of passes that each read a dozen
// frames' rows of the band (the hardware prefetchers follow a few streams, not 40-odd; each pass
// prefetches its frames' rows of the next band) and keep the per-pixel state (code, faint-bit
// count and failure, weakest contrast) in small buffers that stay in L1/L2: the classification of
// every bit plane of both directions, Gray to binary and the range check, a register of pixels at a
// time (integer arithmetic, exact for projector black 0; a float pass separates the light first
// otherwise). Branch-free per pixel, in 8- or 16-bit lanes, compiled for AVX-512, AVX2 and SSE2 and
// picked for the CPU at run time (src/decode_kernels.simd.cpp, one build per level of
// core/cpu_features.h; DecodeOptions::kernels names one, for tests). The float maps go out as non-temporal stores (they are most of the memory traffic), from
// the last pass without phase, from short row passes with it. Threads: stripes of rows run on
// OpenCV's thread pool (cv::setNumThreads; with 1, on the calling thread only); decode() of
// different outputs may run concurrently.
//
// Phase: the phase of the N steps, phi = atan2(sum I_n sin t_n, sum I_n cos t_n), gives the position
// within a period; the Gray integer only picks the period (round((gray - within) / P)). So the Gray
// planes finer than a quarter period may be uncertain without losing the pixel (blur or a coarse
// camera washes them out first): their errors move the integer by less than P/4. A pixel whose
// refined position lies further from the Gray integer than those planes can explain is rejected.
// Then a spatial-consistency pass (consistency.h) rejects neighbours more than half a phase
// period apart: the errors the per-pixel checks cannot see.
// Gamma: a projector shows value v as (v/255)^gamma, which adds harmonics to the sinusoid; N steps
// cancel harmonics 2 .. N-2, so the range finder uses 8 steps (facecap scan's default), which leaves
// the 7th, negligible at gamma ~2.2, instead of estimating the gamma or pre-compensating patterns.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "facecap/structured_light/sequence.h"

namespace facecap::structured_light {

// The instruction set of the decoder's kernels: automatic is the level kernels run at
// (widest_supported(), core/cpu_features.h); the others name one version (sse2: the baseline level),
// so that tests check each on a machine that has it.
enum class DecodeKernels { automatic, avx512, avx2, sse2 };
// Whether this CPU runs that version and this build has it (automatic: always).
bool kernels_supported(DecodeKernels kernels);

struct DecodeOptions {
  // Thresholds are in 8-bit grey levels; 16-bit frames scale them by 65535 / 255.
  // White - black below this: shadow, not decoded. Only a shadow gate (each bit has its own tests
  // below): 12 grey levels is ~6 sigma of an 8-bit camera's noise, and dark skin, brows and eyes
  // (white - black 12..20 on the virtual face) decode as accurately as the rest.
  double min_white_black = 12;
  double min_direct = 5;          // Moreno & Taubin's m: less direct light makes every bit uncertain
  // |p - q| below this is a faint bit even where direct light dominates: one faint bit per direction
  // is a stripe edge (either value is a neighbouring column), two mean the pattern is washed out.
  double min_bit_contrast = 3;
  double projector_black = 0.0;   // Moreno & Taubin's b, in [0, 1): the projector's black level / white
  int direct_light_planes = 4;    // finest Gray planes per direction used to estimate Ld and Lg
  double min_phase_modulation = 4;  // phase amplitude below this: keep the pixel out (phase present)
  // Projector px: phase and Gray code disagreeing more is rejected. 0: automatic, what the Gray
  // planes finer than a quarter period (whose doubts phase makes up for) can be off by, plus 1.
  double max_phase_gray_gap = 0;
  // Spatial consistency after the per-pixel decoding (consistency.h): two neighbouring camera
  // pixels whose positions differ by more than this fraction of the phase period are both rejected
  // (a wrong period, a washed-out phase, or a pixel mixing both sides of an occlusion). Half a
  // period: a surface moves a few projector px per camera px even at grazing angles, a wrong
  // period moves a whole one. 0 turns it off; directions without phase are never checked.
  double max_neighbour_jump_periods = 0.5;
  DecodeKernels kernels = DecodeKernels::automatic;  // decoding throws usage where the CPU lacks them

  bool IsValid(std::string* error) const;
};

struct DecodeSummary {
  int camera_width = 0, camera_height = 0;
  int projector_width = 0, projector_height = 0;
  long decoded = 0;         // pixels with a column (and a row, when the sequence codes rows)
  long shadowed = 0;        // too little white-black contrast or direct light
  long uncertain = 0;       // lit, but some bit could not be classified
  long out_of_range = 0;    // a code beyond the projector
  long phase_rejected = 0;  // Gray code decodes, phase (in either direction) too weak or disagreeing
  long inconsistent = 0;    // decoded, then rejected by the spatial-consistency pass
  bool phase_columns = false, phase_rows = false;
  double seconds = 0;

  std::string FullReport() const;
};

struct Decoded {
  cv::Mat column;      // CV_32F, projector column of each camera pixel, NaN where not decoded
  cv::Mat row;         // CV_32F, projector row, NaN where not decoded (all NaN without row code)
  cv::Mat mask;        // CV_8U, 255 where decoded
  cv::Mat confidence;  // CV_32F in [0, 1]: the weakest bit's |p - q| over Ld; 0 where not decoded
  // The white frame, a copy in the frames' own type (CV_8U or CV_16U; the brighter of the coarsest
  // Gray pair in a sequence without white). Not float: a decoder writes 12 bytes a pixel instead of
  // 16, and the memory traffic of its writes is much of its time.
  cv::Mat white;
  DecodeSummary summary;
};

// Decodes one sequence. `frames` are the camera frames in sequence order, all CV_8UC1 or all
// CV_16UC1 and of one size. Throws facecap::Error: usage (options invalid), inconsistent (frame count,
// sizes or types), malformed (not a single pixel decodes: the frames show no pattern, e.g. all black).
Decoded decode(const PatternSequence& sequence, const std::vector<cv::Mat>& frames, const DecodeOptions& options = {});
// The same into `out`, reusing its buffers when they already have the camera's size (a scanner that
// decodes scan after scan then allocates, and page-faults, nothing). Same throws as decode().
void decode_into(const PatternSequence& sequence, const std::vector<cv::Mat>& frames, const DecodeOptions& options,
                 Decoded& out);

// Writes column.tiff, row.tiff (32-bit float, NaN where not decoded) and mask.png into `dir`
// (docs/formats.md, "Decoded sequence"), each atomically, the three side by side on OpenCV's thread
// pool. Throws facecap::Error (io; the first of the three files that failed).
void write_decoded(const Decoded& decoded, const std::filesystem::path& dir);

}  // namespace facecap::structured_light
