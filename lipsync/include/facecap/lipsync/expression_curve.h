#pragma once
// An expression over time mixed into the speech: one target's weight as a piecewise linear curve
// ("cheek_raise=0:0,0.5:0.6,3:0.6,3.5:0" a smile held while speaking, "eyes_close=1:0,1.1:1,1.2:0"
// a blink), given as NAME=t0:w0,t1:w1,... (docs/formats.md, "Expression curves"; speak's
// --expression).

#include <string>
#include <utility>
#include <vector>

#include "facecap/lipsync/viseme_track.h"

namespace facecap::lipsync {

struct ExpressionCurve {
  std::string target;                               // a model target's name
  std::vector<std::pair<double, double>> points;    // (seconds, weight), times increasing

  // The weight at `t`: linear between points, the first point's before it, the last one's after
  // it (so one point is a constant weight); zero without points.
  double at(double t) const;
};

// Parses NAME=t0:w0,t1:w1,... (blanks around items allowed). Throws facecap::Error (usage, subject
// `flag`) for a missing name or '=', no point, a point that is not TIME:WEIGHT of finite numbers,
// a negative time, times that do not increase, a weight outside [0, 1].
ExpressionCurve parse_expression_curve(const std::string& text, const std::string& flag);

// Adds the curve to its target's weight at every frame, the sum held at one. Throws
// facecap::Error (inconsistent) when the target is not one of the track's.
void mix_expression(WeightTrack& track, const ExpressionCurve& curve);

}  // namespace facecap::lipsync
