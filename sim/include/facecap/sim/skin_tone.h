#pragma once
// Skin tones of the virtual subject, on the six Fitzpatrick types I (very light) to VI (very dark),
// from a two-chromophore model of skin (docs/formats.md, "Skin tones of the virtual subject"):
//
//  - a thin epidermis (60 um) holding melanin at a volume fraction, over
//  - a diffusing dermis holding blood (haemoglobin, 75 % oxygenated) at a volume fraction,
//  - under a surface that reflects a fixed share of the light before it enters (Fresnel, n = 1.4).
//
// The light that comes back is the surface's share plus the dermis's diffuse reflectance seen
// through the epidermis (three thicknesses of it: in near the normal, out diffusely). Absorption spectra are the published fits of skin optics (melanin
// 6.6e11 lambda^-3.33 /cm, the bloodless tissue's baseline, haemoglobin's extinction at 150 g/l),
// the dermis's reflectance the diffusion approximation exp(-7 / sqrt(3 (1 + mu_s' / mu_a))), each
// reduced to the renderer's blue, green and red at 450, 550 and 650 nm.
//
// A tone keeps the head scan's photograph as the texture of the skin: the scan's own chromophores
// are estimated from its median colour, and every texel's light below the surface is scaled, per
// channel, by the tone's reflectance over the scan's. The darker the skin, the less of its light
// has travelled under the surface (more of what comes back is the surface's) and the shorter that
// light's path (melanin absorbs the long ones): both sharpen the range finder's stripes.

#include <opencv2/core.hpp>
#include <string>

namespace facecap::sim {

// 0: the head scan's own complexion, untouched (the default); 1..6: Fitzpatrick type I..VI.
using SkinType = int;
constexpr SkinType kScanSkin = 0;

// The skin's share of light reflected at its surface, before it enters (no spread under it).
constexpr double kSkinSurfaceReflectance = 0.028;

struct Chromophores {
  double melanin = 0;  // volume fraction of melanosomes in the epidermis
  double blood = 0;    // volume fraction of blood in the dermis
};

// The chromophores of a Fitzpatrick type (1..6). Throws facecap::Error (usage) for another type.
Chromophores fitzpatrick_chromophores(SkinType type);

// The model's reflectance (BGR, linear, surface share included) for `c`.
cv::Vec3d skin_reflectance(const Chromophores& c);

// The chromophores whose reflectance is nearest `bgr` (linear, surface share included), over the
// model's range (melanin 0.005..0.5, blood 0.002..0.1).
Chromophores estimate_chromophores(const cv::Vec3d& bgr);

// The sigma of the light's spread under skin of `c`, as a share of the spread under `reference`:
// diffusion's reach 1 / mu_eff, mu_eff = sqrt(3 mu_a (mu_a + mu_s')), of the skin's mean absorption
// for the projector's white (the grey weights of the three channels).
double spread_scale(const Chromophores& c, const Chromophores& reference);

// How a tone changes the subject: the albedo's per-channel factor below the surface, and the
// spread's scale. `scan_bgr` is the scan's median skin colour (linear).
struct SkinToneChange {
  SkinType type = kScanSkin;  // kScanSkin: no change
  cv::Vec3d factor{1, 1, 1};
  double spread_scale = 1;
};
SkinToneChange skin_tone_change(SkinType type, const cv::Vec3d& scan_bgr);

// The median colour of `albedo`'s skin (CV_32FC3, linear): texels neither near black (unused atlas,
// hair) nor near white.
cv::Vec3d median_skin_colour(const cv::Mat& albedo);

// Applies `change` to `albedo` (CV_32FC3, linear) in place: each texel's light below the surface
// (what exceeds kSkinSurfaceReflectance) times the factor.
void apply_skin_tone(cv::Mat& albedo, const SkinToneChange& change);

// "I".."VI" or "1".."6" (and "0" or "scan" for the default); throws facecap::Error (usage) naming
// `subject` for anything else.
SkinType parse_skin_type(const std::string& text, const std::string& subject);
// "scan" or the roman numeral.
std::string skin_type_name(SkinType type);

}  // namespace facecap::sim
