#include "facecap/sim/skin_tone.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "facecap/core/error.h"

namespace facecap::sim {
namespace {

// The renderer's channels, in its BGR order, as one wavelength each (nm).
constexpr std::array<double, 3> kWavelengthNm = {450, 550, 650};
// The grey weights the range camera sees the albedo through (cv::COLOR_BGR2GRAY), BGR.
constexpr std::array<double, 3> kGreyWeight = {0.114, 0.587, 0.299};

constexpr double kEpidermisCm = 0.006;  // 60 um
// The light's path through the epidermis in its thicknesses: once in, near the normal (the studio
// light comes from the front), once out, diffuse (a Lambertian exit's mean 1 / cos is 2).
constexpr double kEpidermisPasses = 3;
// The share of the diffused light's depth that lies in the epidermis (60 um of the ~1 mm from
// which light comes back): how much of its absorption the skin's mean absorption carries.
constexpr double kEpidermisShareOfPath = 0.06;
constexpr double kBloodOxygenation = 0.75;

// Absorption coefficients, 1/cm.
double melanin_absorption(double nm) { return 6.6e11 * std::pow(nm, -3.33); }
double baseline_absorption(double nm) { return 0.244 + 85.3 * std::exp(-(nm - 154) / 66.2); }
double blood_absorption(int channel) {
  // Molar extinction (cm^-1 / M) of oxy- and deoxy-haemoglobin at 450, 550, 650 nm, times
  // ln 10 x 150 g/l / 64500 g/mol.
  constexpr std::array<double, 3> oxy = {62816, 43016, 368}, deoxy = {103292, 53412, 3750.4};
  constexpr double per_molar = 2.303 * 150 / 64500;
  return per_molar * (kBloodOxygenation * oxy[channel] + (1 - kBloodOxygenation) * deoxy[channel]);
}
// The dermis's reduced scattering coefficient (Mie and Rayleigh parts), 1/cm.
double dermis_scattering(double nm) { return 2e5 * std::pow(nm, -1.5) + 2e12 * std::pow(nm, -4); }

double epidermis_absorption(const Chromophores& c, int channel) {
  const double nm = kWavelengthNm[channel];
  return c.melanin * melanin_absorption(nm) + (1 - c.melanin) * baseline_absorption(nm);
}
double dermis_absorption(const Chromophores& c, int channel) {
  return c.blood * blood_absorption(channel) + (1 - c.blood) * baseline_absorption(kWavelengthNm[channel]);
}

// The light returned from under the surface, one channel.
double diffuse_reflectance(const Chromophores& c, int channel) {
  const double mua = dermis_absorption(c, channel), musp = dermis_scattering(kWavelengthNm[channel]);
  const double dermis = std::exp(-7.0 / std::sqrt(3 * (1 + musp / mua)));
  return std::exp(-kEpidermisPasses * kEpidermisCm * epidermis_absorption(c, channel)) * dermis;
}

double effective_attenuation(const Chromophores& c) {
  double sum = 0;
  for (int ch = 0; ch < 3; ++ch) {
    const double mua = dermis_absorption(c, ch) + kEpidermisShareOfPath * epidermis_absorption(c, ch);
    sum += kGreyWeight[ch] * std::sqrt(3 * mua * (mua + dermis_scattering(kWavelengthNm[ch])));
  }
  return sum;
}

}  // namespace

Chromophores fitzpatrick_chromophores(SkinType type) {
  // Epidermal melanin across the published ranges (light adults 1.3-6.3 %, moderately pigmented
  // 11-16 %, darkly pigmented 18-43 %); dermal blood at 0.5 % throughout (resting skin).
  static constexpr std::array<double, 6> melanin = {0.015, 0.04, 0.08, 0.14, 0.24, 0.43};
  if (type < 1 || type > 6) throw Error(ErrorKind::usage, "skin type", "must be 1..6 (Fitzpatrick I..VI)");
  return {melanin[type - 1], 0.005};
}

cv::Vec3d skin_reflectance(const Chromophores& c) {
  cv::Vec3d out;
  for (int ch = 0; ch < 3; ++ch) out[ch] = kSkinSurfaceReflectance + diffuse_reflectance(c, ch);
  return out;
}

Chromophores estimate_chromophores(const cv::Vec3d& bgr) {
  // A grid search in log steps: the model is smooth and cheap, and two parameters need no solver.
  Chromophores best;
  double best_error = 1e300;
  for (double m = std::log(0.005); m <= std::log(0.5) + 1e-9; m += 0.01)
    for (double b = std::log(0.002); b <= std::log(0.1) + 1e-9; b += 0.01) {
      const Chromophores c{std::exp(m), std::exp(b)};
      const cv::Vec3d r = skin_reflectance(c);
      double e = 0;
      for (int ch = 0; ch < 3; ++ch) e += std::pow(std::log(r[ch]) - std::log(std::max(bgr[ch], 1e-4)), 2);
      if (e < best_error) best_error = e, best = c;
    }
  return best;
}

double spread_scale(const Chromophores& c, const Chromophores& reference) {
  return effective_attenuation(reference) / effective_attenuation(c);
}

SkinToneChange skin_tone_change(SkinType type, const cv::Vec3d& scan_bgr) {
  if (type == kScanSkin) return {};
  const Chromophores scan = estimate_chromophores(scan_bgr);
  const Chromophores tone = fitzpatrick_chromophores(type);
  SkinToneChange change;
  change.type = type;
  for (int ch = 0; ch < 3; ++ch) change.factor[ch] = diffuse_reflectance(tone, ch) / diffuse_reflectance(scan, ch);
  change.spread_scale = spread_scale(tone, scan);
  return change;
}

cv::Vec3d median_skin_colour(const cv::Mat& albedo) {
  CV_Assert(albedo.type() == CV_32FC3);
  std::array<std::vector<float>, 3> channels;
  for (int y = 0; y < albedo.rows; ++y)
    for (int x = 0; x < albedo.cols; ++x) {
      const cv::Vec3f a = albedo.at<cv::Vec3f>(y, x);
      const float grey = 0.114f * a[0] + 0.587f * a[1] + 0.299f * a[2];
      if (grey < 0.03f || grey > 0.9f) continue;
      for (int ch = 0; ch < 3; ++ch) channels[ch].push_back(a[ch]);
    }
  if (channels[0].empty()) throw Error(ErrorKind::malformed, "sim subject albedo", "has no texel of skin brightness");
  cv::Vec3d out;
  for (int ch = 0; ch < 3; ++ch) {
    auto& v = channels[ch];
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    out[ch] = v[v.size() / 2];
  }
  return out;
}

void apply_skin_tone(cv::Mat& albedo, const SkinToneChange& change) {
  CV_Assert(albedo.type() == CV_32FC3);
  const float s = static_cast<float>(kSkinSurfaceReflectance);
  for (int y = 0; y < albedo.rows; ++y) {
    cv::Vec3f* row = albedo.ptr<cv::Vec3f>(y);
    for (int x = 0; x < albedo.cols; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        const float a = row[x][ch];
        row[x][ch] = std::min(a, s) + std::max(a - s, 0.f) * static_cast<float>(change.factor[ch]);
      }
  }
}

SkinType parse_skin_type(const std::string& text, const std::string& subject) {
  static const std::array<const char*, 7> names = {"scan", "I", "II", "III", "IV", "V", "VI"};
  for (int t = 0; t < 7; ++t)
    if (text == names[t] || text == std::to_string(t)) return t;
  throw Error(ErrorKind::usage, subject, "skin tone must be a Fitzpatrick type I..VI (or 1..6), or scan, not '" + text + "'");
}

std::string skin_type_name(SkinType type) {
  static const std::array<const char*, 7> names = {"scan", "I", "II", "III", "IV", "V", "VI"};
  if (type < 0 || type > 6) throw Error(ErrorKind::internal, "skin type", "out of range");
  return names[type];
}

}  // namespace facecap::sim
