#include "facecap/lipsync/expression_curve.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

#include "facecap/core/error.h"

namespace facecap::lipsync {
namespace {

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::optional<double> finite_number(std::string_view text) {
  text = trimmed(text);
  double value = 0;
  const auto [at, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || at != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::pair<double, double> parse_point(std::string_view item, const std::string& flag) {
  const std::string shown = "'" + std::string(trimmed(item)) + "'";
  const auto colon = item.find(':');
  if (colon == std::string_view::npos) throw Error(ErrorKind::usage, flag, "point " + shown + " is not TIME:WEIGHT");
  const auto time = finite_number(item.substr(0, colon));
  const auto weight = finite_number(item.substr(colon + 1));
  if (!time || !weight) throw Error(ErrorKind::usage, flag, "point " + shown + " is not TIME:WEIGHT of two numbers");
  if (*time < 0) throw Error(ErrorKind::usage, flag, "point " + shown + " has a negative time");
  if (*weight < 0 || *weight > 1) throw Error(ErrorKind::usage, flag, "point " + shown + " has a weight outside [0, 1]");
  return {*time, *weight};
}

}  // namespace

double ExpressionCurve::at(double t) const {
  if (points.empty()) return 0;
  if (t <= points.front().first) return points.front().second;
  if (t >= points.back().first) return points.back().second;
  const auto next = std::upper_bound(points.begin(), points.end(), t,
                                     [](double time, const std::pair<double, double>& p) { return time < p.first; });
  const auto& [t1, w1] = *next;
  const auto& [t0, w0] = *(next - 1);
  return w0 + (w1 - w0) * (t - t0) / (t1 - t0);
}

ExpressionCurve parse_expression_curve(const std::string& text, const std::string& flag) {
  const auto equals = text.find('=');
  if (equals == std::string::npos) throw Error(ErrorKind::usage, flag, "'" + text + "' is not NAME=TIME:WEIGHT,...");
  ExpressionCurve curve;
  curve.target = std::string(trimmed(std::string_view(text).substr(0, equals)));
  if (curve.target.empty()) throw Error(ErrorKind::usage, flag, "'" + text + "' names no target before '='");
  std::string_view rest = std::string_view(text).substr(equals + 1);
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    if (trimmed(item).empty()) throw Error(ErrorKind::usage, flag, "'" + text + "' has an empty point");
    curve.points.push_back(parse_point(item, flag));
    if (curve.points.size() > 1 && curve.points.back().first <= curve.points[curve.points.size() - 2].first)
      throw Error(ErrorKind::usage, flag, "the times of '" + curve.target + "' must increase from point to point");
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return curve;
}

void mix_expression(WeightTrack& track, const ExpressionCurve& curve) {
  const auto it = std::find(track.targets.begin(), track.targets.end(), curve.target);
  if (it == track.targets.end()) {
    std::string names;
    for (const std::string& t : track.targets) names += (names.empty() ? "" : ", ") + t;
    throw Error(ErrorKind::inconsistent, curve.target, "is not a target of the model (its targets: " + names + ")");
  }
  const std::size_t k = std::size_t(it - track.targets.begin());
  for (int f = 0; f < track.frame_count(); ++f) {
    float& w = track.frames[std::size_t(f)][k];
    w = float(std::min(1.0, double(w) + curve.at(f / track.fps)));
  }
}

}  // namespace facecap::lipsync
