#pragma once
// The 68-point iBUG 300-W landmark scheme: its regions and the points measures are normalised by.
// Indices here are 0-based (iBUG numbers its points from 1: iBUG 37 is index 36).

#include <array>
#include <string_view>

namespace facecap::fusion {

inline constexpr int kIbugPoints = 68;

struct IbugRegion {
  std::string_view name;
  int first, last;  // inclusive, 0-based
};

// jaw 1-17, brows 18-27, nose 28-36, eyes 37-48, mouth 49-68 (1-based).
inline constexpr std::array<IbugRegion, 5> kIbugRegions = {{
    {"jaw", 0, 16}, {"brows", 17, 26}, {"nose", 27, 35}, {"eyes", 36, 47}, {"mouth", 48, 67}}};

// The outer eye corners (iBUG 37 and 46): their distance normalises landmark errors (300-W's
// inter-ocular measure).
inline constexpr int kIbugOuterEyeRight = 36, kIbugOuterEyeLeft = 45;
// The first of the 51 inner points (iBUG 18-68: everything but the jaw line).
inline constexpr int kIbugFirstInner = 17;

// The point each point becomes in the mirror image (left and right swapped): the jaw, brows, eyes,
// nostrils and lips reversed, the nose's bridge and the mid-line points kept.
constexpr std::array<int, kIbugPoints> ibug_mirror() {
  std::array<int, kIbugPoints> m{};
  for (int i = 0; i < kIbugPoints; ++i) m[i] = i;
  auto swap_runs = [&m](int a, int b, int n, int step_b) {
    for (int k = 0; k < n; ++k) m[a + k] = b + step_b * k, m[b + step_b * k] = a + k;
  };
  swap_runs(0, 16, 8, -1);   // jaw
  swap_runs(17, 26, 5, -1);  // brows
  swap_runs(31, 35, 2, -1);  // nostrils
  swap_runs(36, 45, 4, -1);  // upper lids and corners: 36-39 with 45-42
  swap_runs(40, 47, 2, -1);  // lower lids: 40, 41 with 47, 46
  swap_runs(48, 54, 3, -1);  // upper outer lip
  swap_runs(55, 59, 2, -1);  // lower outer lip
  swap_runs(60, 64, 2, -1);  // upper inner lip
  m[65] = 67, m[67] = 65;    // lower inner lip
  return m;
}

// The region of point `index`.
constexpr std::string_view ibug_region(int index) {
  for (const IbugRegion& r : kIbugRegions)
    if (index >= r.first && index <= r.last) return r.name;
  return {};
}

}  // namespace facecap::fusion
