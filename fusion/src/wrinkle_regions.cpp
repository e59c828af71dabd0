#include "facecap/fusion/wrinkle_regions.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "line_traces.h"

namespace facecap::fusion {
namespace {

using internal::LineTrace;

struct TargetTrace {
  std::string target;
  LineTrace trace;
  double score() const { return trace.mean_strength * trace.length_px(); }
};

// A region being grown: the traces of several targets on the same skin, and the pixels near them.
struct Group {
  std::vector<const TargetTrace*> members;
  cv::Mat near;  // CV_8UC1: within the grouping radius of a member
  double score = 0;
  bool has(const std::string& target) const {
    return std::any_of(members.begin(), members.end(), [&](const TargetTrace* m) { return m->target == target; });
  }
};

double scale_of(const cv::Size& size) { return size.width / 1024.0; }

void check_inputs(const cv::Mat& neutral, const std::vector<std::pair<std::string, cv::Mat>>& targets,
                  const WrinkleFinderOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw Error(ErrorKind::usage, "wrinkle finder", problem);
  if (neutral.empty()) throw Error(ErrorKind::inconsistent, "wrinkle finder", "the neutral texture is empty");
  for (const auto& [name, texture] : targets)
    if (texture.size() != neutral.size())
      throw Error(ErrorKind::inconsistent, "wrinkle finder", "texture of '" + name + "' is " +
                                               std::to_string(texture.cols) + "x" + std::to_string(texture.rows) +
                                               ", the neutral's is " + std::to_string(neutral.cols) + "x" +
                                               std::to_string(neutral.rows));
  if (!options.mask.empty() && (options.mask.size() != neutral.size() || options.mask.type() != CV_8UC1))
    throw Error(ErrorKind::inconsistent, "wrinkle finder", "the mask must be CV_8UC1 of the textures' size");
}

// A trace's axis and its two ends, computed once per piece.
struct PieceShape {
  internal::Axis axis;
  std::vector<cv::Point2f> ends;
};

PieceShape shape_of(const LineTrace& trace) {
  const internal::Axis axis = internal::principal_axis(trace.pixels);
  return {axis, internal::polyline_along(trace.pixels, axis, 2)};
}

// Whether two pieces of one target's traces belong to one furrow broken where it fades: an end of
// one lies within `gap` pixels of an end of the other, and both run along the line joining them.
bool continues(const PieceShape& a, const PieceShape& b, double gap) {
  const double kCosLimit = std::cos(25.0 * CV_PI / 180.0);
  if (std::abs(a.axis.direction.dot(b.axis.direction)) < kCosLimit) return false;
  for (const cv::Point2f& ea : a.ends)
    for (const cv::Point2f& eb : b.ends) {
      const cv::Point2f join = eb - ea;
      const double length = cv::norm(join);
      if (length > gap) continue;
      // Across a gap of a few pixels the joining direction says nothing.
      if (length <= 3.0) return true;
      const cv::Point2f unit = join / float(length);
      if (std::abs(unit.dot(a.axis.direction)) >= kCosLimit && std::abs(unit.dot(b.axis.direction)) >= kCosLimit)
        return true;
    }
  return false;
}

int root_of(std::vector<int>& parent, int i) {
  while (parent[std::size_t(i)] != i) i = parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
  return i;
}

// Joins a target's pieces that continue one another (transitively) into one trace each.
std::vector<LineTrace> join_pieces(const std::vector<LineTrace>& pieces, double gap) {
  std::vector<PieceShape> shapes;
  for (const LineTrace& piece : pieces) shapes.push_back(shape_of(piece));
  std::vector<int> parent(pieces.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = int(i);
  for (std::size_t i = 0; i < pieces.size(); ++i)
    for (std::size_t j = i + 1; j < pieces.size(); ++j)
      if (continues(shapes[i], shapes[j], gap)) parent[std::size_t(root_of(parent, int(i)))] = root_of(parent, int(j));
  std::map<int, LineTrace> joined;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    LineTrace& trace = joined[root_of(parent, int(i))];
    trace.mean_strength += pieces[i].mean_strength * pieces[i].length_px();
    trace.pixels.insert(trace.pixels.end(), pieces[i].pixels.begin(), pieces[i].pixels.end());
  }
  std::vector<LineTrace> out;
  for (auto& [root, trace] : joined) {
    trace.mean_strength /= trace.length_px();
    out.push_back(std::move(trace));
  }
  return out;
}

std::vector<TargetTrace> trace_targets(const cv::Mat& neutral,
                                       const std::vector<std::pair<std::string, cv::Mat>>& targets,
                                       const WrinkleFinderOptions& options) {
  const double scale = scale_of(neutral.size());
  RidgeMapOptions ridges = options.ridges;
  for (double& sigma : ridges.sigmas_px) sigma *= scale;
  const cv::Mat base = luminance(neutral);
  std::vector<TargetTrace> out;
  for (const auto& [name, texture] : targets) {
    cv::Mat direction;
    const cv::Mat strength = dark_line_strength(luminance(texture) - base, ridges, &direction);
    // Pieces shorter than a wrinkle still count once joined: trace down to a quarter of the length.
    const std::vector<LineTrace> pieces =
        internal::trace_lines(strength, direction, options.mask, options.min_strength, 0.25 * options.min_length_px * scale);
    for (LineTrace& trace : join_pieces(pieces, options.max_gap_px * scale))
      if (trace.length_px() >= options.min_length_px * scale) out.push_back({name, std::move(trace)});
  }
  return out;
}

cv::Mat near_mask(const std::vector<cv::Point>& pixels, const cv::Size& size, int radius) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  for (const cv::Point& p : pixels) cv::circle(mask, p, radius, cv::Scalar(255), cv::FILLED);
  return mask;
}

double share_inside(const std::vector<cv::Point>& pixels, const cv::Mat& mask) {
  int inside = 0;
  for (const cv::Point& p : pixels) inside += mask.at<std::uint8_t>(p) != 0;
  return double(inside) / double(pixels.size());
}

// Strongest traces first: each joins the group whose neighbourhood holds most of it (a target
// joins a group once), or starts a group of its own.
std::vector<Group> group_traces(const std::vector<TargetTrace>& traces, const cv::Size& size, int radius) {
  std::vector<const TargetTrace*> order;
  for (const TargetTrace& t : traces) order.push_back(&t);
  std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->score() > b->score(); });
  std::vector<Group> groups;
  for (const TargetTrace* trace : order) {
    Group* best = nullptr;
    double best_share = 0.5;  // at least half of the trace on the group's skin
    for (Group& g : groups) {
      if (g.has(trace->target)) continue;
      const double share = share_inside(trace->trace.pixels, g.near);
      if (share >= best_share) best_share = share, best = &g;
    }
    if (!best) {
      groups.push_back({{}, cv::Mat::zeros(size, CV_8UC1), 0});
      best = &groups.back();
    }
    best->members.push_back(trace);
    best->near |= near_mask(trace->trace.pixels, size, radius);
    best->score += trace->score();
  }
  std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) { return a.score > b.score; });
  return groups;
}

blend::Polyline polyline_of(const std::vector<cv::Point>& pixels, const internal::Axis& axis, int count) {
  return internal::polyline_along(pixels, axis, count);
}

std::string region_name(const internal::Axis& axis, const WrinkleFinderOptions& options,
                        std::map<std::string, int>& used) {
  const std::string area = options.area_name ? options.area_name(axis.centre) : std::string("wrinkle");
  return area + "_" + std::to_string(++used[area]);
}

}  // namespace

std::string WrinkleFinderOptions::validate() const {
  if (max_regions < 1) return "max_regions must be >= 1";
  if (polyline_points < 2) return "polyline_points must be >= 2";
  if (!(min_strength > 0)) return "min_strength must be > 0";
  if (!(min_length_px >= 2)) return "min_length_px must be >= 2";
  if (!(group_radius_px >= 1)) return "group_radius_px must be >= 1";
  return {};
}

WrinkleFinding find_wrinkle_regions(const cv::Mat& neutral_texture,
                                    const std::vector<std::pair<std::string, cv::Mat>>& target_textures,
                                    const WrinkleFinderOptions& options) {
  check_inputs(neutral_texture, target_textures, options);
  const std::vector<TargetTrace> traces = trace_targets(neutral_texture, target_textures, options);
  const int radius = std::max(1, int(std::lround(options.group_radius_px * scale_of(neutral_texture.size()))));
  const std::vector<Group> groups = group_traces(traces, neutral_texture.size(), radius);

  WrinkleFinding finding;
  finding.traces = int(traces.size());
  finding.wrinkles.texture_width = neutral_texture.cols;
  finding.wrinkles.texture_height = neutral_texture.rows;
  std::map<std::string, int> used;
  for (const Group& g : groups) {
    if (int(finding.found.size()) == options.max_regions) break;
    std::vector<cv::Point> all;
    for (const TargetTrace* m : g.members) all.insert(all.end(), m->trace.pixels.begin(), m->trace.pixels.end());
    const internal::Axis axis = internal::principal_axis(all);
    blend::WrinkleRegion region;
    region.neutral = polyline_of(all, axis, options.polyline_points);
    // A trace that crosses the group's axis spans almost nothing along it: it draws no line there,
    // and a model refuses polylines shorter than a pixel (docs/formats.md, "Wrinkle regions").
    if (blend::polyline_length(region.neutral) < 1.0) continue;
    std::vector<std::string> drawn_by;
    for (const TargetTrace* m : g.members) {
      blend::Polyline line = polyline_of(m->trace.pixels, axis, options.polyline_points);
      if (blend::polyline_length(line) < 1.0) continue;
      region.targets[m->target] = std::move(line);
      drawn_by.push_back(m->target);
    }
    if (drawn_by.empty()) continue;
    region.name = region_name(axis, options, used);
    FoundWrinkle found{region.name, g.score, std::move(drawn_by)};
    finding.wrinkles.regions.push_back(std::move(region));
    finding.found.push_back(std::move(found));
  }
  return finding;
}

WrinkleFinding find_wrinkle_regions(const blend::Model& model, const WrinkleFinderOptions& options) {
  std::vector<std::pair<std::string, cv::Mat>> targets;
  for (const blend::Face& face : model.targets) targets.emplace_back(face.name, face.texture);
  return find_wrinkle_regions(model.neutral.texture, targets, options);
}

}  // namespace facecap::fusion
