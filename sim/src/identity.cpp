#include "facecap/sim/identity.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "facecap/core/error.h"
#include "facecap/sim/sensor.h"

namespace facecap::sim {
namespace {

using V3 = Eigen::Vector3f;

// Adult ranges: mean - 2 SD of women to mean + 2 SD of men in Farkas' norms for North American
// adults (Farkas, "Anthropometry of the Head and Face", 2nd ed., 1994), rounded to the millimetre;
// the brow ridge has no norm there (docs/formats.md says how its range was chosen).
const std::array<ProportionRange, kProportionCount> kRanges = {{
    {"face_width", "iBUG 3-13 (for zygion-zygion, zy-zy)", 119, 146},
    {"face_height", "iBUG 27-8 (nasion-gnathion, n-gn)", 102, 135},
    {"jaw_width", "iBUG 6-10 (for gonion-gonion, go-go)", 79, 109},
    {"nose_length", "iBUG 27-33 (nasion-subnasale, n-sn)", 44, 61},
    {"nose_width", "iBUG 31-35 (alare-alare, al-al)", 28, 39},
    {"eye_spacing", "iBUG 36-45 (exocanthion-exocanthion, ex-ex)", 81, 97},
    {"lip_height", "iBUG 51-57 (labrale superius-labrale inferius, ls-li)", 14, 24},
    {"brow_ridge", "iBUG 21,22 in front of 27 along the view (brow over nasion)", 0, 7},
}};

double distance_mm(const std::vector<V3>& l, int a, int b) { return 1000.0 * (l[a] - l[b]).norm(); }

// One displacement field, along `direction` per millimetre of its handle's amplitude. Radial: the
// landmarks' mean (+ offset) as its centre, full strength within `plateau_mm` of it, falling to
// nothing at `reach_mm` by a quintic smoothstep (twice differentiable). A band (band_end >= 0):
// nothing above the landmark's height, rising by the same smoothstep to full strength at
// band_end's height and below, so that the face's lower part moves as a whole and the band
// between the two stretches evenly across the head.
struct Field {
  std::vector<int> landmarks;
  V3 offset_mm;
  float plateau_mm, reach_mm;
  V3 direction;
  int band_end = -1;
};

float smootherstep(float t) {
  t = std::clamp(t, 0.f, 1.f);
  return t * t * t * (t * (6 * t - 15) + 10);
}

// Each proportion's handle: the fields that change it, one millimetre per unit of amplitude.
// Paired fields move their sides apart by half a millimetre each.
std::vector<std::vector<Field>> handles() {
  const V3 x = V3::UnitX(), y = V3::UnitY(), z = V3::UnitZ(), none = V3::Zero();
  auto pair = [&](int right, int left, float plateau, float reach, V3 offset = V3::Zero()) {
    const V3 mirrored(-offset.x(), offset.y(), offset.z());
    return std::vector<Field>{{{right}, offset, plateau, reach, -0.5f * x}, {{left}, mirrored, plateau, reach, 0.5f * x}};
  };
  std::vector<std::vector<Field>> h(kProportionCount);
  h[int(Proportion::face_width)] = pair(3, 13, 12, 35);
  // The face's lower third (mouth to chin) and middle third (nasion to the nose's base) lengthen
  // as bands: everything below moves down with them.
  h[int(Proportion::face_height)] = {{{33}, none, 0, 0, y, 8}};
  h[int(Proportion::jaw_width)] = pair(6, 10, 10, 38);
  h[int(Proportion::nose_length)] = {{{27}, none, 0, 0, y, 33}};
  h[int(Proportion::nose_width)] = pair(31, 35, 3, 10);
  h[int(Proportion::eye_spacing)] = {{{36, 37, 38, 39, 40, 41}, none, 17, 30, -0.5f * x},
                                     {{42, 43, 44, 45, 46, 47}, none, 17, 30, 0.5f * x}};
  // Fuller lips turn out and forward, centred beyond the lips' outer edges; the upper one moves up
  // little, as the short skin below the nose would fold. Both reach past the seam by about the
  // same amount, and both lips' sheets meet there, where a field moves them alike.
  h[int(Proportion::lip_height)] = {{{51}, V3(0, -2, 0), 3, 15, -0.3f * y - 0.3f * z},
                                    {{57}, V3(0, 2, 0), 3, 15, 0.7f * y - 0.3f * z}};
  // The brows forward and the nasion back, so that the handle acts on their difference alone.
  h[int(Proportion::brow_ridge)] = {{{21, 22}, V3(0, -4, 0), 8, 26, -0.6f * z}, {{27}, V3(0, 2, 0), 3, 14, 0.4f * z}};
  return h;
}

float falloff(float distance_mm, const Field& f) {
  return 1.f - smootherstep((distance_mm - f.plateau_mm) / (f.reach_mm - f.plateau_mm));
}

V3 landmark_point(const Eigen::Matrix3Xf& p, const Eigen::Matrix3Xi& tris, const SurfacePoint& s) {
  const auto t = tris.col(s.triangle);
  return s.bary[0] * p.col(t[0]) + s.bary[1] * p.col(t[1]) + s.bary[2] * p.col(t[2]);
}

// The fields with their centres placed on the undeformed landmarks; displacement(p, a) is linear
// in the handles' amplitudes a (mm).
class ShapeModel {
 public:
  explicit ShapeModel(const std::vector<V3>& landmarks) : handles_(handles()) {
    for (auto& handle : handles_)
      for (Field& f : handle) {
        V3 c = V3::Zero();
        for (int i : f.landmarks) c += landmarks[i];
        centres_.push_back(c / float(f.landmarks.size()) + 1e-3f * f.offset_mm);
        band_ends_.push_back(f.band_end >= 0 ? landmarks[f.band_end].y() : 0.f);
      }
  }
  // Per handle, the displacement (metres per mm of amplitude) at `p`.
  Eigen::Matrix<float, 3, kProportionCount> basis(const V3& p) const {
    Eigen::Matrix<float, 3, kProportionCount> b = Eigen::Matrix<float, 3, kProportionCount>::Zero();
    std::size_t field = 0;
    for (int k = 0; k < kProportionCount; ++k)
      for (const Field& f : handles_[k]) {
        const V3& c = centres_[field];
        const float band_end = band_ends_[field++];
        if (f.band_end >= 0) {
          b.col(k) += 1e-3f * smootherstep((p.y() - c.y()) / (band_end - c.y())) * f.direction;
          continue;
        }
        const float d_mm = 1000.f * (p - c).norm();
        if (d_mm < f.reach_mm) b.col(k) += 1e-3f * falloff(d_mm, f) * f.direction;
      }
    return b;
  }

 private:
  std::vector<std::vector<Field>> handles_;
  std::vector<V3> centres_;
  std::vector<float> band_ends_;  // per field: the band's lower height (head frame y), 0 for radial fields
};

// The amplitudes that make the landmarks measure `targets`: Gauss-Newton on the eight
// proportions (the landmarks move linearly with the amplitudes, the distances nearly so).
Eigen::Matrix<float, kProportionCount, 1> solve_amplitudes(const std::vector<V3>& rest,
                                                            const std::vector<Eigen::Matrix<float, 3, kProportionCount>>& basis,
                                                            const Proportions& targets) {
  using Vec = Eigen::Matrix<double, kProportionCount, 1>;
  Eigen::Matrix<float, kProportionCount, 1> a = Eigen::Matrix<float, kProportionCount, 1>::Zero();
  auto measure = [&](const Eigen::Matrix<float, kProportionCount, 1>& amp) {
    std::vector<V3> moved(rest.size());
    for (std::size_t i = 0; i < rest.size(); ++i) moved[i] = rest[i] + basis[i] * amp;
    const Proportions m = measure_proportions(moved);
    return Vec(Eigen::Map<const Vec>(m.data()));
  };
  const Vec goal = Eigen::Map<const Vec>(targets.data());
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Vec now = measure(a), residual = goal - now;
    if (residual.cwiseAbs().maxCoeff() < 0.01) break;
    Eigen::Matrix<double, kProportionCount, kProportionCount> jacobian;
    for (int k = 0; k < kProportionCount; ++k) {
      Eigen::Matrix<float, kProportionCount, 1> step = a;
      step[k] += 0.5f;
      jacobian.col(k) = (measure(step) - now) / 0.5;
    }
    // Steps of at most 4 mm, so that a far target is approached where the distances stay near linear.
    Vec step = jacobian.partialPivLu().solve(residual);
    if (step.cwiseAbs().maxCoeff() > 4) step *= 4 / step.cwiseAbs().maxCoeff();
    a += step.cast<float>();
  }
  return a;
}

}  // namespace

const std::array<ProportionRange, kProportionCount>& adult_ranges() { return kRanges; }

Proportions measure_proportions(const std::vector<V3>& l) {
  Proportions p{};
  p[int(Proportion::face_width)] = distance_mm(l, 3, 13);
  p[int(Proportion::face_height)] = distance_mm(l, 27, 8);
  p[int(Proportion::jaw_width)] = distance_mm(l, 6, 10);
  p[int(Proportion::nose_length)] = distance_mm(l, 27, 33);
  p[int(Proportion::nose_width)] = distance_mm(l, 31, 35);
  p[int(Proportion::eye_spacing)] = distance_mm(l, 36, 45);
  p[int(Proportion::lip_height)] = distance_mm(l, 51, 57);
  // z points into the head: the inner brows stand in front of the nasion by the difference.
  p[int(Proportion::brow_ridge)] = 1000.0 * (l[27].z() - 0.5 * (l[21].z() + l[22].z()));
  return p;
}

void require_identity(int identity, const std::string& flag) {
  if (identity < 0) throw Error(ErrorKind::usage, flag, "an identity is 0 (the scanned subject) or a positive number");
}

Proportions identity_targets(int identity) {
  require_identity(identity, "identity");
  constexpr int kStrata = 8;
  Proportions t{};
  for (int k = 0; k < kProportionCount; ++k) {
    double u;
    cv::RNG draw(mix_seed(mix_seed(0x1de7u, std::uint64_t(identity)), std::uint64_t(k)));
    if (identity >= 1 && identity <= kStrata) {
      // The proportion's eighths in a seeded order of its own.
      std::array<int, kStrata> order;
      for (int s = 0; s < kStrata; ++s) order[s] = s;
      cv::RNG shuffle(mix_seed(0x5a3du, std::uint64_t(k)));
      for (int s = kStrata - 1; s > 0; --s) std::swap(order[s], order[shuffle.uniform(0, s + 1)]);
      u = (order[identity - 1] + draw.uniform(0.15, 0.85)) / kStrata;
    } else {
      u = draw.uniform(0.0, 1.0);
    }
    // A margin of 3 % of the range on each side, so the face the fields reach stays inside it.
    const ProportionRange& r = kRanges[k];
    t[k] = r.low_mm + (r.high_mm - r.low_mm) * (0.03 + 0.94 * u);
  }
  return t;
}

void apply_identity(Eigen::Matrix3Xf& positions, const Eigen::Matrix3Xi& triangles,
                    const std::vector<SurfacePoint>& landmarks, const Proportions& targets) {
  std::vector<V3> rest;
  for (const SurfacePoint& s : landmarks) rest.push_back(landmark_point(positions, triangles, s));
  const ShapeModel model(rest);
  // A landmark moves as the barycentric mix of its triangle's vertices does.
  std::vector<Eigen::Matrix<float, 3, kProportionCount>> landmark_basis;
  for (const SurfacePoint& s : landmarks) {
    const auto t = triangles.col(s.triangle);
    Eigen::Matrix<float, 3, kProportionCount> b = Eigen::Matrix<float, 3, kProportionCount>::Zero();
    for (int c = 0; c < 3; ++c) b += s.bary[c] * model.basis(positions.col(t[c]));
    landmark_basis.push_back(b);
  }
  const Eigen::Matrix<float, kProportionCount, 1> a = solve_amplitudes(rest, landmark_basis, targets);
  for (Eigen::Index i = 0; i < positions.cols(); ++i) positions.col(i) += model.basis(positions.col(i)) * a;
}

}  // namespace facecap::sim
