#include "wrinkle_lines.h"

#include <algorithm>
#include <cmath>

#include "facecap/sim/sensor.h"

namespace facecap::sim {
namespace {

// A stable hash of a group's name (std::hash may differ between standard libraries).
std::uint64_t name_hash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : s) h = (h ^ std::uint64_t(static_cast<unsigned char>(c))) * 1099511628211ull;
  return h;
}

// Draws one group's strokes in millimetres about the landmarks.
class StrokeDrawer {
 public:
  StrokeDrawer(double mm, std::uint64_t seed) : mm_(mm), rng_(seed) {}
  double uniform(double a, double b) { return rng_.uniform(a, b); }
  bool chance(double p) { return rng_.uniform(0.0, 1.0) < p; }

  // From a to b, bowed by `bulge_mm` at the middle and wavering by `wiggle_mm`, its depth rising
  // from both ends over a seeded share of its length to `depth` at the middle.
  WrinkleStroke line(const std::string& region, cv::Point2d a, cv::Point2d b, double bulge_mm, double wiggle_mm, double depth,
                     int n = 24) {
    WrinkleStroke s{region, {}, {}};
    const cv::Point2d d = b - a;
    const cv::Point2d normal(-d.y / cv::norm(d), d.x / cv::norm(d));
    const double phase1 = uniform(0, 2 * M_PI), phase2 = uniform(0, 2 * M_PI), turns = uniform(1.0, 2.2);
    const double taper = uniform(0.12, 0.22);
    for (int i = 0; i <= n; ++i) {
      const double t = double(i) / n;
      const double wave = 0.6 * std::sin(2 * M_PI * turns * t + phase1) + 0.4 * std::sin(2 * M_PI * 2.7 * turns * t + phase2);
      const double off_mm = bulge_mm * 4 * t * (1 - t) + wiggle_mm * wave * std::sin(M_PI * t);
      s.px.push_back(a + d * t + normal * (off_mm * mm_));
      const double rise = std::min(1.0, std::min(t, 1 - t) / taper);
      s.depth.push_back(float(depth * rise * (2 - rise)));  // a smooth rise, steepest at the very end
    }
    return s;
  }

  // A short side line leaving `parent` between its middle third, at 15-35 degrees, shallower
  // than the parent where it leaves and tapering to nothing at its free end.
  WrinkleStroke branch(const WrinkleStroke& parent) {
    const int n = int(parent.px.size()) - 1;
    const int at = std::clamp(int(uniform(0.3, 0.7) * n), 1, n - 1);
    const cv::Point2d tangent = parent.px[at + 1] - parent.px[at - 1];
    const double angle = (chance(0.5) ? 1 : -1) * uniform(15, 35) * M_PI / 180;
    const double length = uniform(0.15, 0.35) * cv::norm(parent.px.back() - parent.px.front());
    const cv::Point2d dir(tangent.x * std::cos(angle) - tangent.y * std::sin(angle),
                          tangent.x * std::sin(angle) + tangent.y * std::cos(angle));
    const cv::Point2d start = parent.px[at];
    WrinkleStroke b = line(parent.region, start, start + dir * (length / cv::norm(dir)), uniform(-0.5, 0.5), 0.2, 1.0, 10);
    const float joined = 0.7f * parent.depth[std::size_t(at)];
    for (std::size_t i = 0; i < b.depth.size(); ++i) {
      const double t = double(i) / double(b.depth.size() - 1);
      b.depth[i] = joined * float(std::min(1.0, std::min((t + 0.4) / 0.7, (1 - t) / 0.35)));
    }
    return b;
  }

  // `stroke`, and a branch off it with probability `p`.
  void add(std::vector<WrinkleStroke>& out, WrinkleStroke stroke, double p) {
    const bool branched = chance(p);
    out.push_back(std::move(stroke));
    if (branched) out.push_back(branch(out.back()));
  }

  double mm_;

 private:
  cv::RNG rng_;
};

// Horizontal forehead lines above the brows: 4 to 6, irregularly spaced, each over a part of the
// forehead's width, some broken in two.
void forehead(StrokeDrawer& d, const std::vector<cv::Point2d>& L, std::vector<WrinkleStroke>& out) {
  const double mm = d.mm_;
  const double brow_y = 0.5 * (L[19].y + L[24].y);
  const double left = L[18].x - 2 * mm, width = L[25].x + 2 * mm - left;
  const int count = 4 + int(d.uniform(0, 2.999));
  double up = d.uniform(7.5, 10.0);
  for (int i = 0; i < count; ++i) {
    const double y = brow_y - up * mm;
    const double x0 = left + d.uniform(0, 0.25) * width, x1 = left + width - d.uniform(0, 0.25) * width;
    const double bulge = d.uniform(1.5, 4.0), wiggle = d.uniform(0.3, 0.9), depth = d.uniform(0.6, 1.0);
    if (d.chance(0.3)) {
      const double gap_at = d.uniform(0.35, 0.65), gap = d.uniform(0.06, 0.15);
      const double xm0 = x0 + (x1 - x0) * (gap_at - gap / 2), xm1 = x0 + (x1 - x0) * (gap_at + gap / 2);
      d.add(out, d.line("forehead", {x0, y}, {xm0, y + d.uniform(-1, 1) * mm}, 0.5 * bulge, wiggle, depth, 20), 0.2);
      d.add(out, d.line("forehead", {xm1, y + d.uniform(-1, 1) * mm}, {x1, y}, 0.5 * bulge, wiggle, depth, 20), 0.2);
    } else {
      d.add(out, d.line("forehead", {x0, y}, {x1, y + d.uniform(-1.5, 1.5) * mm}, bulge, wiggle, depth, 40), 0.3);
    }
    up += 5.2 * d.uniform(0.55, 1.5);
  }
}

// Vertical lines between the brows, one or two a side.
void glabella(StrokeDrawer& d, const std::vector<cv::Point2d>& L, std::vector<WrinkleStroke>& out) {
  const double mm = d.mm_, cx = 0.5 * (L[21].x + L[22].x);
  for (double side : {-1.0, 1.0}) {
    const std::string region = side < 0 ? "glabella_right" : "glabella_left";
    const int count = d.chance(0.5) ? 2 : 1;
    double x = d.uniform(2.5, 3.5);
    for (int i = 0; i < count; ++i) {
      const cv::Point2d a(cx + side * x * mm, L[21].y - d.uniform(0, 2) * mm);
      const cv::Point2d b(cx + side * (x + d.uniform(0.5, 2.5)) * mm, a.y - d.uniform(8, 15) * mm);
      d.add(out, d.line(region, a, b, side * d.uniform(0.2, 0.8), d.uniform(0.1, 0.4), d.uniform(0.7, 1.0)), 0.15);
      x += d.uniform(1.8, 3.0);
    }
  }
}

// Crow's feet fanning out of the outer eye corners at irregular angles and lengths.
void crows_feet(StrokeDrawer& d, const std::vector<cv::Point2d>& L, std::vector<WrinkleStroke>& out) {
  const double mm = d.mm_;
  for (double side : {-1.0, 1.0}) {
    const cv::Point2d corner = side < 0 ? L[36] : L[45];
    const std::string region = side < 0 ? "crows_feet_right" : "crows_feet_left";
    const int count = 3 + int(d.uniform(0, 2.999));
    double deg = d.uniform(-42, -28);
    for (int i = 0; i < count; ++i) {
      const double a = deg * M_PI / 180;
      const cv::Point2d dir(side * std::cos(a), std::sin(a));
      const double start = d.uniform(3, 5), length = d.uniform(5, 10);
      d.add(out, d.line(region, corner + dir * (start * mm), corner + dir * ((start + length) * mm), d.uniform(-0.8, 0.8),
                        d.uniform(0.1, 0.4), d.uniform(0.6, 1.0)), 0.25);
      deg += d.uniform(10, 26) * 3 / count;
    }
  }
}

// Folds under the lower lids, one or two a side.
void lower_lid(StrokeDrawer& d, const std::vector<cv::Point2d>& L, std::vector<WrinkleStroke>& out) {
  const double mm = d.mm_;
  for (auto [inner, outer, region] : {std::tuple{41, 40, "lower_lid_right"}, std::tuple{47, 46, "lower_lid_left"}}) {
    const int count = d.chance(0.4) ? 2 : 1;
    double below = d.uniform(3, 4);
    for (int i = 0; i < count; ++i) {
      d.add(out, d.line(region, L[inner] + cv::Point2d(-d.uniform(1, 3) * mm, below * mm),
                        L[outer] + cv::Point2d(d.uniform(1, 3) * mm, (below + d.uniform(-0.5, 0.5)) * mm), d.uniform(0.6, 1.4),
                        d.uniform(0.1, 0.3), d.uniform(0.6, 1.0)), 0.0);
      below += d.uniform(1.8, 3);
    }
  }
}

// The nasolabial folds from beside the nose wings to beyond the mouth corners, now and then with a
// shorter fold beside.
void nasolabial(StrokeDrawer& d, const std::vector<cv::Point2d>& L, std::vector<WrinkleStroke>& out) {
  const double mm = d.mm_;
  for (auto [wing, corner, side, region] :
       {std::tuple{31, 48, -1.0, "nasolabial_right"}, std::tuple{35, 54, 1.0, "nasolabial_left"}}) {
    const cv::Point2d a = L[wing] + cv::Point2d(side * d.uniform(4, 6) * mm, -d.uniform(1, 3) * mm);
    const cv::Point2d b = L[corner] + cv::Point2d(side * d.uniform(3, 5) * mm, d.uniform(5, 9) * mm);
    const double bulge = -side * d.uniform(2.0, 3.0);
    d.add(out, d.line(region, a, b, bulge, d.uniform(0.2, 0.5), 1.0), 0.2);
    if (d.chance(0.4)) {
      const cv::Point2d shift(side * d.uniform(2, 3) * mm, 0);
      const double from = d.uniform(0.2, 0.4), to = from + d.uniform(0.35, 0.5);
      d.add(out, d.line(region, a + (b - a) * from + shift, a + (b - a) * to + shift, 0.5 * bulge, 0.2, d.uniform(0.4, 0.7)), 0.0);
    }
  }
}

// Short horizontal lines across the nose's root and a line down each side of it.
void nose_bridge(StrokeDrawer& d, const std::vector<cv::Point2d>& L, std::vector<WrinkleStroke>& out) {
  const double mm = d.mm_, cx = 0.5 * (L[21].x + L[22].x);
  const int count = 2 + int(d.uniform(0, 2.999));
  double down = d.uniform(0.5, 1.5);
  for (int i = 0; i < count; ++i) {
    const double half = d.uniform(4, 6), shift = d.uniform(-1, 1);
    d.add(out, d.line("nose_bridge", {cx + (shift - half) * mm, L[27].y + down * mm},
                      {cx + (shift + half) * mm, L[27].y + (down + d.uniform(-0.6, 0.6)) * mm}, d.uniform(0.4, 1.2),
                      d.uniform(0.1, 0.3), d.uniform(0.6, 1.0)), 0.0);
    down += d.uniform(2.5, 4.0);
  }
  for (auto [side, region] : {std::pair{-1.0, "nose_side_right"}, std::pair{1.0, "nose_side_left"}})
    d.add(out, d.line(region, L[28] + cv::Point2d(side * d.uniform(2.5, 3.5) * mm, 0),
                      L[29] + cv::Point2d(side * d.uniform(6, 8) * mm, d.uniform(1, 3) * mm), side * 0.8, 0.2, d.uniform(0.6, 1.0)), 0.0);
}

// The dimpled chin of AU15/AU17: small pits over the chin boss, as short closed loops.
void chin_dimple(StrokeDrawer& d, const std::vector<cv::Point2d>& L, std::vector<WrinkleStroke>& out) {
  const double mm = d.mm_;
  const cv::Point2d centre = 0.45 * L[57] + 0.55 * L[8];
  for (int j = -2; j <= 2; ++j)
    for (int i = -3; i <= 3; ++i) {
      if (std::abs(i) + std::abs(j) > 4 || d.chance(0.2)) continue;
      const cv::Point2d c = centre + cv::Point2d((i * 2.6 + d.uniform(-0.8, 0.8)) * mm, (j * 2.4 + d.uniform(-0.8, 0.8)) * mm);
      const double r = d.uniform(0.5, 0.9) * mm;
      WrinkleStroke loop{"chin", {}, {}};
      for (int k = 0; k <= 8; ++k) {
        loop.px.push_back(c + cv::Point2d(std::cos(k * M_PI / 4), std::sin(k * M_PI / 4)) * r);
        loop.depth.push_back(1.f);
      }
      out.push_back(std::move(loop));
    }
}

// Identity 0's wrinkles: evenly spaced strokes of one depth, as the scanned person has always
// worn them (the fusion and blend tests are tuned on them). Polylines of a wrinkle group in
// reference-view pixels, from the landmarks' pixels.
std::vector<std::pair<std::string, std::vector<cv::Point2d>>> ruled_lines(const std::string& group,
                                                                          const std::vector<cv::Point2d>& L, double mm) {
  std::vector<std::pair<std::string, std::vector<cv::Point2d>>> out;
  auto arc = [&](cv::Point2d a, cv::Point2d b, double bulge_mm, int n = 24) {
    std::vector<cv::Point2d> p;
    const cv::Point2d d = b - a;
    const cv::Point2d nrm(-d.y / cv::norm(d), d.x / cv::norm(d));
    for (int i = 0; i <= n; ++i) {
      const double t = double(i) / n;
      p.push_back(a + d * t + nrm * (bulge_mm * mm * 4 * t * (1 - t)));
    }
    return p;
  };
  const double cx = 0.5 * (L[21].x + L[22].x);
  if (group == "forehead") {
    const double brow_y = 0.5 * (L[19].y + L[24].y);
    for (double up : {11.0, 17.0, 23.0, 29.0})
      out.push_back({"forehead", arc({L[18].x - 2 * mm, brow_y - up * mm + 3 * mm}, {L[25].x + 2 * mm, brow_y - up * mm + 3 * mm},
                                     3.0, 40)});
  } else if (group == "glabella") {
    for (double side : {-1.0, 1.0})
      out.push_back({side < 0 ? "glabella_right" : "glabella_left",
                     arc({cx + side * 3.0 * mm, L[21].y - 1 * mm}, {cx + side * 4.5 * mm, L[21].y - 13 * mm}, 0.5 * side)});
  } else if (group == "crows_feet") {
    for (double side : {-1.0, 1.0}) {
      const cv::Point2d corner = side < 0 ? L[36] : L[45];
      for (double deg : {-28.0, 0.0, 26.0}) {
        const double a = deg * M_PI / 180;
        const cv::Point2d dir(side * std::cos(a), std::sin(a));
        out.push_back({side < 0 ? "crows_feet_right" : "crows_feet_left",
                       arc(corner + dir * (4 * mm), corner + dir * (12 * mm), 0.6)});
      }
    }
  } else if (group == "lower_lid") {
    out.push_back({"lower_lid_right", arc(L[41] + cv::Point2d(-2 * mm, 3.5 * mm), L[40] + cv::Point2d(2 * mm, 3.5 * mm), 1.0)});
    out.push_back({"lower_lid_left", arc(L[47] + cv::Point2d(-2 * mm, 3.5 * mm), L[46] + cv::Point2d(2 * mm, 3.5 * mm), 1.0)});
  } else if (group == "nasolabial") {
    out.push_back({"nasolabial_right", arc(L[31] + cv::Point2d(-5 * mm, -2 * mm), L[48] + cv::Point2d(-4 * mm, 7 * mm), 2.5)});
    out.push_back({"nasolabial_left", arc(L[35] + cv::Point2d(5 * mm, -2 * mm), L[54] + cv::Point2d(4 * mm, 7 * mm), -2.5)});
  } else if (group == "nose_bridge") {
    for (double down : {1.0, 3.5, 6.0})
      out.push_back({"nose_bridge", arc({cx - 5.5 * mm, L[27].y + down * mm}, {cx + 5.5 * mm, L[27].y + down * mm}, 0.8)});
    out.push_back({"nose_side_right", arc(L[28] + cv::Point2d(-3 * mm, 0), L[29] + cv::Point2d(-7 * mm, 2 * mm), 0.8)});
    out.push_back({"nose_side_left", arc(L[28] + cv::Point2d(3 * mm, 0), L[29] + cv::Point2d(7 * mm, 2 * mm), -0.8)});
  } else if (group == "chin_dimple") {
    // The dimpled chin of AU15/AU17: small pits over the chin boss, as short closed loops.
    const cv::Point2d centre = 0.45 * L[57] + 0.55 * L[8];
    cv::RNG rng(17);
    for (int j = -2; j <= 2; ++j)
      for (int i = -3; i <= 3; ++i) {
        if (std::abs(i) + std::abs(j) > 4) continue;
        const cv::Point2d c = centre + cv::Point2d((i * 2.6 + rng.uniform(-0.6, 0.6)) * mm, (j * 2.4 + rng.uniform(-0.6, 0.6)) * mm);
        std::vector<cv::Point2d> loop;
        for (int k = 0; k <= 8; ++k)
          loop.push_back(c + cv::Point2d(std::cos(k * M_PI / 4), std::sin(k * M_PI / 4)) * (0.7 * mm));
        out.push_back({"chin", loop});
      }
  }
  return out;
}


}  // namespace

std::vector<WrinkleStroke> wrinkle_strokes(const std::string& group, const std::vector<cv::Point2d>& L, double px_per_mm,
                                           int identity) {
  if (identity == 0) {
    std::vector<WrinkleStroke> out;
    for (auto& [region, px] : ruled_lines(group, L, px_per_mm))
      out.push_back({region, px, std::vector<float>(px.size(), 1.f)});
    return out;
  }
  StrokeDrawer d(px_per_mm, mix_seed(mix_seed(0x771eu, std::uint64_t(identity)), name_hash(group)));
  std::vector<WrinkleStroke> out;
  if (group == "forehead") forehead(d, L, out);
  else if (group == "glabella") glabella(d, L, out);
  else if (group == "crows_feet") crows_feet(d, L, out);
  else if (group == "lower_lid") lower_lid(d, L, out);
  else if (group == "nasolabial") nasolabial(d, L, out);
  else if (group == "nose_bridge") nose_bridge(d, L, out);
  else if (group == "chin_dimple") chin_dimple(d, L, out);
  return out;
}

}  // namespace facecap::sim
