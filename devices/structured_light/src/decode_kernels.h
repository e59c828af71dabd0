#pragma once
// What decode.cpp and its kernels (decode_kernels.simd.cpp, one version per instruction-set level:
// core/cpu_features.h) share: the band plan the kernels work from and the table of their versions.

#include <cstddef>
#include <cstdint>
#include <limits>

namespace facecap::structured_light::detail {

inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The kernels. The frames are decoded a band of a few camera rows at a time (fuse_band): a handful
// of passes over the band, each reading a few frames' rows of the band (one direction's next Gray
// planes and inverses, say) and keeping the per-pixel state of the rule (code, certainty, faint-bit
// count, weakest contrast) in the band's buffers, a few KB that stay in L1/L2, between passes. Short
// row passes then turn codes into positions and write the float outputs (with phase).
//
// Why bands of few streams: the frames are separate allocations, and reading all 40-odd of them at
// once, a register of pixels at a time, asks the hardware prefetchers to follow more streams than
// they track; that reads the same bytes at about half the speed of reading them frame after frame.
// So each pass reads a dozen frames' rows of the band, and prefetches the same rows of the next
// band as it goes: by the time a pass reaches a band, its rows wait in L2. Without phase, the last
// pass also writes the outputs (non-temporal stores: no read of the lines they overwrite).

// Frames one pass reads together. Each pass prefetches its frames' rows of the next band, so the
// band's frame rows come from L2; more frames a pass means less per-pixel state loaded and stored
// between passes, but they share the L1's ways (frames are page-aligned allocations, so their rows
// lie at the same offsets modulo 4 KB), and more than a dozen or so thrash it.
inline constexpr int kGroupStreams = 12;
// Pixels per band: the band's state (about 16 buffers of one value per pixel) then fits in L2, and a
// pass reads a few KB of each frame in a row.
inline constexpr int kBandPixels = 4096;

// One band's frame rows and buffers, for fuse_band. Frame rows are named by their index in
// `streams`. Buffers hold one value per band pixel (row-major, rows * w) in the frames' type `Acc`.
template <typename Acc>
struct BandPlan {
  static constexpr int kMaxBits = 16;  // projectors up to 65536 px (sequences allow 16384)
  static constexpr int kMaxStreams = 4 * kMaxBits + 2;
  const Acc* streams[kMaxStreams] = {};  // white, black, then each direction's planes and inverses
  std::ptrdiff_t steps[kMaxStreams] = {};  // elements from one row of a stream to the next
  int n_streams = 0;
  static constexpr int kWhite = 0, kBlack = 1;
  int hf[4 * kMaxBits] = {};  // the planes that estimate direct and global light
  int n_hf = 0;
  // Set when the caller filled d, g, strong and lit (projector black b > 0 needs the float
  // separation); else fuse_band does it in integers, which is exact for b = 0.
  bool light_given = false;
  int next_rows = 0;  // rows of the next band (0: none), whose frame rows the passes prefetch
  bool white_black_built = false;  // white and black are band buffers (no such frames), not frame rows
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
    Acc* ok = nullptr;     // out: 0/1, lit, every strict bit certain, at most one faint, within the projector
    Acc* faint = nullptr;  // scratch: faint bits so far, plus a flag once the pixel failed (unlit, uncertain)
  } dir[2];
  Acc* ok_all = nullptr;  // out: 0/1, lit and ok in every direction present
  Acc* beyond = nullptr;  // out: 0/1, decodes in some direction to a code beyond the projector
  Acc* margin = nullptr;  // out: weakest |p - q| over the strict planes of both directions
  Acc* d = nullptr;       // out (in when light_given): direct light + ambient (the separation's d, clamped)
  Acc* g = nullptr;       // likewise global light + ambient
  Acc* strong = nullptr;  // likewise 0/1, more direct than global light
  Acc* lit = nullptr;     // likewise 0/1, enough direct light and white-black
  // Out (from the light, in fuse_band): the bounds the plane passes test (decode_kernels.simd.cpp).
  Acc* lo_bound = nullptr;
  Acc* hi_bound = nullptr;
  Acc* faint_below = nullptr;
  // Without phase, the last plane pass writes the band's outputs itself (no row pass after it):
  // row r of each map at out_* + r * out_*_step elements. Null: the caller finishes the rows.
  float* out_col = nullptr;
  float* out_row = nullptr;
  float* out_conf = nullptr;
  std::uint8_t* out_mask = nullptr;
  std::ptrdiff_t out_col_step = 0, out_row_step = 0, out_conf_step = 0, out_mask_step = 0;
  Acc* hi = nullptr;      // scratch: brightest and darkest of the direct-light planes
  Acc* lo = nullptr;
};

// One instruction set's versions of the kernels.
template <typename Acc>
struct Kernels {
  void (*fuse_band)(const BandPlan<Acc>& r, int w, int rows);
  void (*max_min)(const Acc* p, Acc* hi, Acc* lo, int w);
  void (*separate)(const Acc* hi, const Acc* lo, const Acc* wh, const Acc* amb, float b, Acc md, Acc mwb, Acc* d,
                   Acc* g, Acc* strong, Acc* lit, int w);
  void (*positions)(const Acc* hi, const Acc* lo, const Acc* ok, float* dst, int w);
  void (*finish_row)(const Acc* ok, const Acc* margin, const Acc* d, const Acc* amb, std::uint8_t* mask, float* conf,
                     float* col, float* row, int w);
  void (*bit_and)(Acc* a, const Acc* b, int w);
  void (*count)(const Acc* a, const Acc* b, const Acc* c, int w, int* na, int* nb, int* nc);
};

// Both frame types' kernels of one level.
struct KernelSet {
  Kernels<std::uint8_t> u8;
  Kernels<std::uint16_t> u16;
  template <typename Acc>
  const Kernels<Acc>& of() const {
    if constexpr (sizeof(Acc) == 1) return u8;
    else return u16;
  }
};

// Each level's, defined by its build of decode_kernels.simd.cpp (the levels this build has:
// FACECAP_SIMD_DECODE_KERNELS_<LEVEL>).
namespace simd_baseline { extern const KernelSet kernel_set; }
namespace simd_avx2 { extern const KernelSet kernel_set; }
namespace simd_avx512 { extern const KernelSet kernel_set; }

}  // namespace facecap::structured_light::detail
