// The fused row kernel of decode.cpp, included there once per instruction set, each time inside
// `#pragma GCC target` and a namespace of its own, with FACECAP_LANES_BYTES the register width
// (64 AVX-512, 32 AVX2, 16 SSE2). The vector code has to be compiled for its target from the start:
// GCC lowers vector operations wider than the target's registers, or helpers compiled for the
// baseline and inlined later, to scalar code. No include guard: it is meant to be included repeatedly.

// GCC vector extensions, one register of lanes. Comparisons give lanes of all ones or zero (Mask), so
// every select is branch-free.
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
// `n` lanes from p (n < all: the rest zero; only a row's last, partial register).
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

// Pixels [x, x + n) of the row, by the rule of decode.h; frame row i is read at in[i] + xin.
template <typename Acc>
FACECAP_INLINE void fuse_chunk(const RowPlan<Acc>& r, const Acc* const* in, int xin, int x, int n) {
  using V = typename Lanes<Acc>::V;
  using Mask = typename Lanes<Acc>::Mask;
  const V zero{};
  const V top = ~zero;
  const V amb = load<V>(in[r.kBlack] + xin, n);
  V d, g;
  Mask strong, lit;
  if (r.given_d) {
    d = load<V>(r.given_d + x, n);
    g = load<V>(r.given_g + x, n);
    strong = load<V>(r.given_strong + x, n) != zero;
    lit = load<V>(r.lit + x, n) != zero;
  } else {
    V hi = zero, lo = top;
    for (int i = 0; i < r.n_hf; ++i) {
      const V v = load<V>(in[r.hf[i]] + xin, n);
      hi = vmax(hi, v);
      lo = vmin(lo, v);
    }
    const V wh = load<V>(in[r.kWhite] + xin, n);
    const V h = sat_sub(hi, amb), l = sat_sub(lo, amb);  // max(0, L -+ ambient)
    const V ld = h - l;                                   // h >= l: hi >= lo
    const V lg = sat_add(l, l);                           // 2 l, clamped where Ld > Lg is false anyway
    strong = ld > lg;
    d = sat_add(ld, amb);
    g = sat_add(lg, amb);
    lit = (ld >= static_cast<Acc>(r.min_direct)) & (wh >= amb) & (sat_sub(wh, amb) >= static_cast<Acc>(r.min_white_black));
    store(r.lit + x, std::bit_cast<V>(lit) & static_cast<Acc>(1), n);
  }
  store(r.d + x, d, n);
  V margin = top;
  // Where every lit pixel of the register has more direct than global light (the common case), the
  // rule is p vs q alone, and "at most one strict bit faint" is "the second smallest |p - q| is at
  // least min_contrast": two running minima instead of the per-plane flags. Unlit pixels are never decoded, so what their bits come to does not matter.
  const bool all_strong = all_lanes(strong | ~lit);
  Mask ok_all = lit, beyond = lit ^ lit;
  for (const auto& D : r.dir) {
    if (D.bits == 0) continue;
    V code_hi = zero, code_lo = zero;
    Mask ok = lit;
    if (all_strong) {
      V min1 = top, min2 = top;
      for (int k = 0; k < D.bits; ++k) {
        const V p = load<V>(in[D.p[k]] + xin, n), q = load<V>(in[D.q[k]] + xin, n);
        // code << 1 | bit, with bit all ones: 2 code - (-1).
        const V bit = std::bit_cast<V>(p > q);
        if (k < D.hi_planes) code_hi = code_hi + code_hi - bit;
        else code_lo = code_lo + code_lo - bit;
        if (k < D.strict) {
          const V diff = vmax(p, q) - vmin(p, q);
          min2 = vmin(min2, vmax(min1, diff));
          min1 = vmin(min1, diff);
        }
      }
      ok &= min2 >= static_cast<Acc>(r.min_contrast);
      margin = vmin(margin, min1);
    } else {
      const Mask weak_light = ~strong;
      V faint = zero;
      for (int k = 0; k < D.bits; ++k) {
        const V p = load<V>(in[D.p[k]] + xin, n), q = load<V>(in[D.q[k]] + xin, n);
        const Mask is0 = (p <= d) & (q >= g);
        const Mask is1 = (p >= g) & (q <= d);
        const Mask bit = (strong & (p > q)) | (weak_light & ~is0 & is1);
        if (k < D.hi_planes) code_hi = code_hi + code_hi - std::bit_cast<V>(bit);
        else code_lo = code_lo + code_lo - std::bit_cast<V>(bit);
        if (k < D.strict) {
          const V diff = vmax(p, q) - vmin(p, q);
          // Where the direct light dominates, p vs q decides; p ~ q there is a faint bit (a stripe
          // edge, harmless once: either answer is a neighbouring column; twice: washed out). p == q
          // exactly, frequent on a stripe edge in 8-bit frames, is such a faint bit too.
          faint -= std::bit_cast<V>(strong & (diff < static_cast<Acc>(r.min_contrast)));
          ok &= strong | (weak_light & (is0 | is1));
          margin = vmin(margin, diff);
        }
      }
      ok &= faint <= static_cast<Acc>(1);
    }
    // Gray to binary by prefix xor. 8-bit lanes hold the code in two parts, value hi * 256 + lo: the
    // high part converts on its own, and its parity (its binary's lowest bit) flips every low bit.
    V bin_hi = prefix_xor(code_hi), bin_lo = prefix_xor(code_lo);
    Mask within;
    if constexpr (sizeof(Acc) == 1) {
      bin_lo ^= zero - (bin_hi & static_cast<Acc>(1));
      within = (bin_hi < D.extent_hi) | ((bin_hi == D.extent_hi) & (bin_lo < D.extent_lo));
    } else {
      within = bin_lo < D.extent_lo;
    }
    beyond |= ok & ~within;
    ok &= within;
    ok_all &= ok;
    store(D.pos_hi + x, bin_hi, n);
    store(D.pos_lo + x, bin_lo, n);
    store(D.ok + x, std::bit_cast<V>(ok) & static_cast<Acc>(1), n);
  }
  store(r.ok_all + x, std::bit_cast<V>(ok_all) & static_cast<Acc>(1), n);
  store(r.beyond + x, std::bit_cast<V>(beyond) & static_cast<Acc>(1), n);
  store(r.margin + x, margin, n);
}

// The row a tile at a time: the tile of every frame row copied into `stage` (see kTileBytes), then
// classified register by register.
template <typename Acc>
void fuse_row(const RowPlan<Acc>& r, int w) {
  constexpr int kLanes = FACECAP_LANES_BYTES / sizeof(Acc);
  constexpr int kTile = kTileBytes / sizeof(Acc);
  alignas(64) Acc stage[RowPlan<Acc>::kMaxStreams][kTile];
  const Acc* in[RowPlan<Acc>::kMaxStreams];
  for (int i = 0; i < r.n_streams; ++i) in[i] = stage[i];
  for (int x0 = 0; x0 < w; x0 += kTile) {
    const int n = std::min(kTile, w - x0);
    for (int i = 0; i < r.n_streams; ++i) {
      const char* ahead = reinterpret_cast<const char*>(r.streams[i] + x0) + kPrefetchAheadBytes;
      for (int b = 0; b < kTileBytes; b += 64) __builtin_prefetch(ahead + b, 0, 2);
      if (n == kTile) std::memcpy(stage[i], r.streams[i] + x0, kTileBytes);
      else std::memcpy(stage[i], r.streams[i] + x0, static_cast<std::size_t>(n) * sizeof(Acc));
    }
    int x = 0;
    for (; x + kLanes <= n; x += kLanes) fuse_chunk(r, in, x, x0 + x, kLanes);
    if (x < n) fuse_chunk(r, in, x, x0 + x, n - x);
  }
}
