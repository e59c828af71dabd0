#pragma once
// The virtual subject's identities: a seeded shape model over the head scan that gives repeatable
// people whose face proportions differ the way adult faces do (docs/formats.md, "The virtual subject's identities").
//
// A proportion is a distance between true landmarks (iBUG 68, each standing in for the
// anthropometric point it approximates), in millimetres. Identity 0 is the subject as it always
// was; identity N > 0 draws a target for every proportion inside its adult range and reaches it by
// smooth displacement fields anchored at landmarks (compactly supported, twice differentiable:
// the skin neither tears nor folds, and the expressions apply on top unchanged).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "facecap/sim/subject.h"

namespace facecap::sim {

enum class Proportion { face_width, face_height, jaw_width, nose_length, nose_width, eye_spacing, lip_height, brow_ridge };
constexpr int kProportionCount = 8;
using Proportions = std::array<double, kProportionCount>;  // mm, indexed by Proportion

struct ProportionRange {
  const char* name;        // as in ground_truth/subject.json ("face_width", ...)
  const char* landmarks;   // how it is measured on the iBUG points
  double low_mm, high_mm;  // the adult range the identities stay in
};

// The eight proportions' definitions and adult ranges, in Proportion order.
const std::array<ProportionRange, kProportionCount>& adult_ranges();

// The proportions of a face given its 68 landmarks (head frame, metres).
Proportions measure_proportions(const std::vector<Eigen::Vector3f>& landmarks);

// What identity `identity` (>= 1) aims at: for identities 1..8 a Latin hypercube over the ranges
// (each proportion's eight values fall in the eight eighths of its range, in a seeded order), so
// any eight of them span every range; beyond, independent seeded draws. Throws facecap::Error
// (usage) for a negative identity.
Proportions identity_targets(int identity);

// Moves `positions` (the rest mesh, head frame) so that the landmarks on it measure `targets`
// (within a few hundredths of a millimetre), by the shape model's displacement fields.
void apply_identity(Eigen::Matrix3Xf& positions, const Eigen::Matrix3Xi& triangles,
                    const std::vector<SurfacePoint>& landmarks, const Proportions& targets);

// Refuses a negative identity: facecap::Error (usage) naming `flag`.
void require_identity(int identity, const std::string& flag);

}  // namespace facecap::sim
