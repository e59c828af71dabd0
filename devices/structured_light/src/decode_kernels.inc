// The kernels of decode.cpp, included there once per instruction set, each time
// inside
// `#pragma GCC target` and a namespace of its own, with FACECAP_LANES_BYTES the
// register width (64 AVX-512, 32 AVX2, 16 SSE2). The vector code has to be
// compiled for its target from the start: GCC lowers vector operations wider
// than the target's registers, or helpers compiled for the baseline and inlined
// later, to scalar code. Each inclusion ends in `kernels<Acc>`, the table of
// its versions that decode.cpp picks from. No include guard: it is meant to be
// included repeatedly.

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

// True when every lane is set.
template <typename Mask>
FACECAP_INLINE bool all_lanes(Mask m) {
  typedef unsigned long long Words __attribute__((vector_size(FACECAP_LANES_BYTES)));
  const Words words = std::bit_cast<Words>(m);
  unsigned long long all = ~0ull;
  for (int i = 0; i < FACECAP_LANES_BYTES / 8; ++i) all &= words[i];
  return all == ~0ull;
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

// Pass 2: direct and global light in integers (exact for projector black 0: Ld
// = L+ - L-, Lg = 2 L-), each plus the ambient light of the black frame, and
// the gate `lit`.
template <typename Acc>
FACECAP_INLINE void light_register(const BandPlan<Acc>& r, const Acc* wh_row, const Acc* amb_row, int j, int x, int n) {
  using V = typename Lanes<Acc>::V;
  using Mask = typename Lanes<Acc>::Mask;
  const V amb = load<V>(amb_row + x, n), wh = load<V>(wh_row + x, n);
  const V h = sat_sub(load<V>(r.hi + j, n), amb), l = sat_sub(load<V>(r.lo + j, n), amb);
  const V ld = h - l;          // h >= l: hi >= lo
  const V lg = sat_add(l, l);  // 2 l, clamped where Ld > Lg is false anyway
  const Mask lit =
      (ld >= static_cast<Acc>(r.min_direct)) & (wh >= amb) & (sat_sub(wh, amb) >= static_cast<Acc>(r.min_white_black));
  store(r.d + j, sat_add(ld, amb), n);
  store(r.g + j, sat_add(lg, amb), n);
  store_flag(r.strong + j, ld > lg, n);
  store_flag(r.lit + j, lit, n);
}
template <typename Acc>
FACECAP_INLINE void light_pass(const BandPlan<Acc>& r, int w, int rows) {
  constexpr int kLanes = FACECAP_LANES_BYTES / sizeof(Acc);
  for (int row = 0; row < rows; ++row) {
    const int o = row * w;
    const Acc* wh_row = r.streams[r.kWhite] + row * r.steps[r.kWhite];
    const Acc* amb_row = r.streams[r.kBlack] + row * r.steps[r.kBlack];
    int x = 0;
    for (; x + kLanes <= w; x += kLanes) light_register(r, wh_row, amb_row, o + x, x, kLanes);
    if (x < w) light_register(r, wh_row, amb_row, o + x, x, w - x);
  }
}

// Pass 3: planes [k0, k1) of direction D (k1 - k0 <= kGroupStreams / 2), by the
// rule of decode.h. The per-pixel state between passes (code, certainty,
// faint-bit count, weakest contrast) waits in the band's buffers; the pass with
// the last plane leaves the binary position, ok, ok_all and beyond.
template <typename Acc>
FACECAP_INLINE void planes_register(const BandPlan<Acc>& r, const typename BandPlan<Acc>::Dir& D,
                                    const Sources<Acc>& src, int k0, int k1, bool first, bool last,
                                    bool first_direction, bool first_pass, int j, int x, int n) {
  using V = typename Lanes<Acc>::V;
  using Mask = typename Lanes<Acc>::Mask;
  const V zero{};
  const V top = ~zero;
  const Mask lit = load_flag(r.lit + j, n);
  const Mask strong = load_flag(r.strong + j, n);
  V code_hi = zero, code_lo = zero, faint = zero;
  Mask ok = lit;
  if (!first) {
    code_hi = load<V>(D.pos_hi + j, n);
    code_lo = load<V>(D.pos_lo + j, n);
    faint = load<V>(D.faint + j, n);
    ok = load_flag(D.ok + j, n);
  }
  V margin = first_pass ? top : load<V>(r.margin + j, n);
  // Where every lit pixel of the register has more direct than global light
  // (the common case), the rule is p vs q alone. Unlit pixels are never
  // decoded, so what their bits come to does not matter.
  if (all_lanes(strong | ~lit)) {
    for (int k = k0; k < k1; ++k) {
      const V p = load<V>(src.row[2 * (k - k0)] + x, n), q = load<V>(src.row[2 * (k - k0) + 1] + x, n);
      // code << 1 | bit, with bit all ones: 2 code - (-1).
      const V bit = std::bit_cast<V>(p > q);
      if (k < D.hi_planes)
        code_hi = code_hi + code_hi - bit;
      else
        code_lo = code_lo + code_lo - bit;
      if (k < D.strict) {
        const V diff = vmax(p, q) - vmin(p, q);
        faint -= std::bit_cast<V>(diff < static_cast<Acc>(r.min_contrast));
        margin = vmin(margin, diff);
      }
    }
  } else {
    const Mask weak_light = ~strong;
    const V d = load<V>(r.d + j, n), g = load<V>(r.g + j, n);
    for (int k = k0; k < k1; ++k) {
      const V p = load<V>(src.row[2 * (k - k0)] + x, n), q = load<V>(src.row[2 * (k - k0) + 1] + x, n);
      const Mask is0 = (p <= d) & (q >= g);
      const Mask is1 = (p >= g) & (q <= d);
      const Mask bit = (strong & (p > q)) | (weak_light & ~is0 & is1);
      if (k < D.hi_planes)
        code_hi = code_hi + code_hi - std::bit_cast<V>(bit);
      else
        code_lo = code_lo + code_lo - std::bit_cast<V>(bit);
      if (k < D.strict) {
        const V diff = vmax(p, q) - vmin(p, q);
        // Where the direct light dominates, p vs q decides; p ~ q there is a
        // faint bit (a stripe edge, harmless once: either answer is a
        // neighbouring column; twice: washed out). p == q exactly, frequent on
        // a stripe edge in 8-bit frames, is such a faint bit too.
        faint -= std::bit_cast<V>(strong & (diff < static_cast<Acc>(r.min_contrast)));
        ok &= strong | (weak_light & (is0 | is1));
        margin = vmin(margin, diff);
      }
    }
  }
  store(r.margin + j, margin, n);
  if (!last) {
    store(D.pos_hi + j, code_hi, n);
    store(D.pos_lo + j, code_lo, n);
    store(D.faint + j, faint, n);
    store_flag(D.ok + j, ok, n);
    return;
  }
  ok &= faint <= static_cast<Acc>(1);
  // Gray to binary by prefix xor. 8-bit lanes hold the code in two parts, value
  // hi * 256 + lo: the high part converts on its own, and its parity (its
  // binary's lowest bit) flips every low bit.
  V bin_hi = prefix_xor(code_hi), bin_lo = prefix_xor(code_lo);
  Mask within;
  if constexpr (sizeof(Acc) == 1) {
    bin_lo ^= zero - (bin_hi & static_cast<Acc>(1));
    within = (bin_hi < D.extent_hi) | ((bin_hi == D.extent_hi) & (bin_lo < D.extent_lo));
  } else {
    within = bin_lo < D.extent_lo;
  }
  Mask beyond = ok & ~within;
  ok &= within;
  Mask ok_all = ok;
  if (!first_direction) {
    beyond |= load_flag(r.beyond + j, n);
    ok_all &= load_flag(r.ok_all + j, n);
  }
  store(D.pos_hi + j, bin_hi, n);
  store(D.pos_lo + j, bin_lo, n);
  store_flag(D.ok + j, ok, n);
  store_flag(r.ok_all + j, ok_all, n);
  store_flag(r.beyond + j, beyond, n);
}

template <typename Acc>
FACECAP_INLINE void planes_pass(const BandPlan<Acc>& r, const typename BandPlan<Acc>::Dir& D, int w, int rows, int k0,
                                int k1, bool first_direction, bool first_pass) {
  constexpr int kLanes = FACECAP_LANES_BYTES / sizeof(Acc);
  const bool first = k0 == 0, last = k1 == D.bits;
  int streams[kGroupStreams];
  for (int k = k0; k < k1; ++k) {
    streams[2 * (k - k0)] = D.p[k];
    streams[2 * (k - k0) + 1] = D.q[k];
  }
  for (int row = 0; row < rows; ++row) {
    const Sources<Acc> src(r, streams, 2 * (k1 - k0), row);
    const int o = row * w;
    int x = 0;
    for (; x + kLanes <= w; x += kLanes)
      planes_register(r, D, src, k0, k1, first, last, first_direction, first_pass, o + x, x, kLanes);
    if (x < w) planes_register(r, D, src, k0, k1, first, last, first_direction, first_pass, o + x, x, w - x);
  }
}

// A band of `rows` camera rows, in passes that each read a few frames over the
// whole band (the hardware prefetchers follow that many streams, as they do not
// the 40-odd of a pass that reads all frames at once), with the per-pixel state
// in the band's buffers between passes.
template <typename Acc>
void fuse_band(const BandPlan<Acc>& r, int w, int rows) {
  if (!r.light_given) {
    for (int first = 0; first < r.n_hf; first += kGroupStreams)
      extremes_pass(r, w, rows, first, std::min(kGroupStreams, r.n_hf - first));
    light_pass(r, w, rows);
  }
  bool first_direction = true, first_pass = true;
  for (const auto& D : r.dir) {
    if (D.bits == 0) continue;
    for (int k0 = 0; k0 < D.bits; k0 += kGroupStreams / 2) {
      planes_pass(r, D, w, rows, k0, std::min(D.bits, k0 + kGroupStreams / 2), first_direction, first_pass);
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

// A binary position from its parts (8-bit lanes: hi * 256 + lo; 16-bit: lo).
template <typename Acc>
FACECAP_INLINE float position(Acc hi, Acc lo) {
  constexpr int kHiShift = sizeof(Acc) == 1 ? 8 : 0;
  constexpr int kHiMask = sizeof(Acc) == 1 ? 0xff : 0;
  return static_cast<float>(((hi & kHiMask) << kHiShift) | lo);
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

// The row's outputs but the maps: mask, confidence (weakest bit over the direct
// light), white in 8-bit levels.
template <typename Acc>
FACECAP_INLINE void finish_common_inline(const Acc* __restrict ok, const Acc* __restrict margin,
                                         const Acc* __restrict d, const Acc* __restrict amb, const Acc* __restrict wh,
                                         float to8, std::uint8_t* __restrict mask, float* __restrict conf,
                                         float* __restrict white, int w) {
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
// Without phase, every output of the row in one pass: both maps (NaN where the pixel did not decode
// in every direction), mask, confidence and white. One pass instead of three: each flag is read once
// and every output row is written while the row's buffers are in L1.
template <typename Acc>
void finish_plain(const Acc* __restrict col_hi, const Acc* __restrict col_lo, const Acc* __restrict row_hi,
                  const Acc* __restrict row_lo, const Acc* __restrict ok, const Acc* __restrict margin,
                  const Acc* __restrict d, const Acc* __restrict amb, const Acc* __restrict wh, float to8,
                  std::uint8_t* __restrict mask, float* __restrict conf, float* __restrict white, float* __restrict col,
                  float* __restrict row, int w) {
  const float nan = kNaN;
  for (int x = 0; x < w; ++x) {
    const bool good = ok[x] != 0;
    const float c = position(col_hi[x], col_lo[x]), r = position(row_hi[x], row_lo[x]);
    col[x] = good ? c : nan;
    row[x] = good ? r : nan;
    mask[x] = static_cast<std::uint8_t>(good ? 255 : 0);
    float direct = static_cast<float>(d[x] - amb[x]);
    direct = direct > 1.0f ? direct : 1.0f;
    float contrast = static_cast<float>(margin[x]) / direct;
    contrast = contrast < 1.0f ? contrast : 1.0f;
    conf[x] = good ? contrast : 0.0f;
    white[x] = static_cast<float>(wh[x]) * to8;
  }
}

// finish_common, and NaN in both maps where either direction failed (with
// phase, where the maps were written per direction before refinement).
template <typename Acc>
void finish_row(const Acc* __restrict ok, const Acc* __restrict margin, const Acc* __restrict d,
                const Acc* __restrict amb, const Acc* __restrict wh, float to8, std::uint8_t* __restrict mask,
                float* __restrict conf, float* __restrict white, float* __restrict col, float* __restrict row, int w) {
  finish_common_inline(ok, margin, d, amb, wh, to8, mask, conf, white, w);
  const float nan = kNaN;
  for (int x = 0; x < w; ++x) {  // a second short pass over a row that is still in L1
    col[x] = ok[x] != 0 ? col[x] : nan;
    row[x] = ok[x] != 0 ? row[x] : nan;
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
constexpr Kernels<Acc> kernels{&fuse_band<Acc>,    &max_min<Acc>,    &separate<Acc>, &positions<Acc>,
                               &finish_plain<Acc>, &finish_row<Acc>, &bit_and<Acc>,  &count<Acc>};
