#include "facecap/fusion/fitting.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Geometry>

#include "facecap/core/error.h"
#include "facecap/fusion/initial_warp.h"
#include "fit_residuals.h"
#include "mesh_laplacian.h"
#include "photo_flow.h"

namespace facecap::fusion {
namespace {

constexpr int kFirstInnerLandmark = 17;  // iBUG 18 (0-based 17): the jaw outline is 0..16
// How far from a vertex's pixel the nearest scan point is looked for when its ray misses the scan:
// a few pixels cover steep skin past the silhouette and the sides of the nose.
constexpr int kNearestWindowPx = 4;

// A vertex's tangent plane on the scan, along its current ray, or where the ray misses the scan
// narrowly, at the nearest scan point within kNearestWindowPx; empty when there is none or the
// vertex is farther than `max_gap_m` from it (a hole's or an opening's edge).
std::optional<SurfaceSample> scan_sample(const RangeSurface& range, const Eigen::Vector3d& vertex, double max_gap_m,
                                         double max_step_m) {
  const auto pixel = range.camera().project(vertex);
  if (!pixel) return std::nullopt;
  auto sample = range.sample(*pixel, max_step_m);
  if (!sample) sample = range.nearest(vertex, kNearestWindowPx);
  if (sample && (sample->point - vertex).norm() > max_gap_m) return std::nullopt;
  return sample;
}

void check_inputs(const StandardWireframe& wireframe, const FitInputs& in) {
  const std::string size = std::to_string(in.camera.width()) + "x" + std::to_string(in.camera.height());
  if (const std::string why = in.camera.validate(); !why.empty()) throw Error(ErrorKind::inconsistent, "photo camera", why);
  if (in.photo.cols != in.camera.width() || in.photo.rows != in.camera.height())
    throw Error(ErrorKind::inconsistent, "photo", "must be of the photo camera's size " + size);
  if (!in.range) throw Error(ErrorKind::inconsistent, "range surface", "is missing");
  if (in.range->camera().width() != in.camera.width() || in.range->camera().height() != in.camera.height())
    throw Error(ErrorKind::inconsistent, "range surface", "must be aligned to the photo (" + size + ")");
  if (in.neutral) {
    if (in.neutral->mesh.vertex_count() != wireframe.vertex_count() ||
        in.neutral->sources.size() != static_cast<std::size_t>(wireframe.vertex_count()))
      throw Error(ErrorKind::inconsistent, "neutral fit", "is not of the wireframe's topology");
    if (in.neutral_photo.size() != in.photo.size())
      throw Error(ErrorKind::inconsistent, "neutral photo", "is missing or not of the photo's size");
  }
  int inner = 0;
  for (int i = kFirstInnerLandmark; i < 68; ++i) inner += in.landmarks.valid[i] ? 1 : 0;
  if (inner < 6) throw Error(ErrorKind::inconsistent, "landmarks", std::to_string(inner) + " valid inner landmarks; the fit needs at least 6");
}

// The edge vectors of a reference shape (the template, or the fitted neutral for another take),
// turned and scaled onto the take by the similarity that best maps the reference onto the initial
// warp over `anchor` vertices. One column per edge
// (i, j) of `edges`: reference_i - reference_j.
Eigen::Matrix3Xd reference_edges(const Eigen::Matrix3Xd& reference, const Eigen::Matrix3Xd& initial, const std::vector<int>& anchor,
                                 const std::vector<std::pair<int, int>>& edges) {
  Eigen::Matrix3Xd from(3, anchor.size()), to(3, anchor.size());
  for (std::size_t k = 0; k < anchor.size(); ++k) {
    from.col(static_cast<Eigen::Index>(k)) = reference.col(anchor[k]);
    to.col(static_cast<Eigen::Index>(k)) = initial.col(anchor[k]);
  }
  const Eigen::Matrix3d scaled_rotation = Eigen::umeyama(from, to, true).topLeftCorner<3, 3>();
  Eigen::Matrix3Xd result(3, edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e)
    result.col(static_cast<Eigen::Index>(e)) = scaled_rotation * (reference.col(edges[e].first) - reference.col(edges[e].second));
  return result;
}

std::vector<std::pair<int, int>> mesh_edges(const std::vector<std::vector<int>>& neighbours) {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < static_cast<int>(neighbours.size()); ++i)
    for (const int j : neighbours[i])
      if (i < j) edges.emplace_back(i, j);
  return edges;
}

// Scan vertices of the initial warp the smoothness reference is aligned on: for a take, its rigid
// regions (the forehead and the nose bridge move least with an expression), unless too few of them
// are on the scan; for the neutral (and that fallback), all of them.
std::vector<int> alignment_anchor(const StandardWireframe& wireframe, const std::vector<VertexSource>& sources, bool take) {
  std::vector<int> anchor;
  if (take) {
    for (const auto& [name, vertices] : wireframe.rigid_regions)
      for (const int v : vertices)
        if (sources[v] == VertexSource::scan) anchor.push_back(v);
    if (anchor.size() >= 20) return anchor;
    anchor.clear();
  }
  for (int v = 0; v < static_cast<int>(sources.size()); ++v)
    if (sources[v] == VertexSource::scan) anchor.push_back(v);
  return anchor;
}

// The neutral's smoothness reference: its own initial warp along the edges it has on the scan
// (the landmarks' and the scan's shape, spread as the thin-plate spline spreads the template), and
// the template's shape, fitted onto the warp by a similarity, along the edges that reach a vertex
// off the scan, whose initial depth is only the harmonic fill's guess. The template's edges are held
// more loosely (`off_scan_sigma_m` in `sigmas`): they shape what the scan cannot, and should not
// pull the observed vertices towards the template's identity.
Eigen::Matrix3Xd neutral_reference_edges(const StandardWireframe& wireframe, const InitialWarp& warp,
                                         const std::vector<std::pair<int, int>>& edges, double on_scan_sigma_m,
                                         double off_scan_sigma_m, std::vector<double>* sigmas) {
  const Eigen::Matrix3Xd from_template = reference_edges(wireframe.mesh.positions.cast<double>(), warp.positions,
                                                         alignment_anchor(wireframe, warp.sources, false), edges);
  Eigen::Matrix3Xd result(3, edges.size());
  sigmas->resize(edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto [i, j] = edges[e];
    const bool on_scan = warp.sources[i] == VertexSource::scan && warp.sources[j] == VertexSource::scan;
    (*sigmas)[e] = on_scan ? on_scan_sigma_m : off_scan_sigma_m;
    result.col(static_cast<Eigen::Index>(e)) =
        on_scan ? Eigen::Vector3d(warp.positions.col(i) - warp.positions.col(j)) : Eigen::Vector3d(from_template.col(static_cast<Eigen::Index>(e)));
  }
  return result;
}

// A take's smoothness reference: the fitted neutral's edges, turned onto the take by the skull's
// similarity (aligned on the rigid regions), except within the jaw and the chin, which turn with
// the jaw: there by the similarity of the neutral's jaw and chin onto the take's initial warp.
Eigen::Matrix3Xd take_reference_edges(const StandardWireframe& wireframe, const Eigen::Matrix3Xd& neutral, const InitialWarp& warp,
                                      const std::vector<std::pair<int, int>>& edges) {
  const auto on_jaw = [&](int v) {
    const FaceRegion r = wireframe.vertex_regions[v];
    return r == FaceRegion::jaw || r == FaceRegion::chin;
  };
  std::vector<int> jaw_anchor;
  for (int v = 0; v < wireframe.vertex_count(); ++v)
    if (on_jaw(v) && warp.sources[v] == VertexSource::scan) jaw_anchor.push_back(v);
  Eigen::Matrix3Xd result = reference_edges(neutral, warp.positions, alignment_anchor(wireframe, warp.sources, true), edges);
  if (jaw_anchor.size() < 20) return result;
  const Eigen::Matrix3Xd jaw = reference_edges(neutral, warp.positions, jaw_anchor, edges);
  for (std::size_t e = 0; e < edges.size(); ++e)
    if (on_jaw(edges[e].first) && on_jaw(edges[e].second)) result.col(static_cast<Eigen::Index>(e)) = jaw.col(static_cast<Eigen::Index>(e));
  return result;
}

struct Refinement {
  const FitInputs& in;
  const FitOptions& options;
  const std::vector<std::pair<int, int>>& edges;
  const Eigen::Matrix3Xd& reference_edges;
  const std::vector<double>& edge_sigmas_m;
  const std::vector<FlowTarget>& flow;
  const std::array<int, 68>& ibug68;

  // One Ceres solve with the scan re-sampled at the current positions; returns its iterations.
  int solve_round(Eigen::Matrix3Xd* positions, double max_scan_gap_m) const {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    const int n = static_cast<int>(positions->cols());
    for (int i = 0; i < n; ++i) problem.AddParameterBlock(positions->col(i).data(), 3);
    add_landmarks(&problem, positions);
    for (int i = 0; i < n; ++i) {
      const auto s = scan_sample(*in.range, positions->col(i), max_scan_gap_m, options.max_depth_step_m);
      if (!s) continue;
      problem.AddResidualBlock(new PointToPlaneResidual(s->point, s->normal, options.scan_sigma_m),
                               new ceres::HuberLoss(options.scan_huber_sigmas), positions->col(i).data());
    }
    for (std::size_t e = 0; e < edges.size(); ++e)
      problem.AddResidualBlock(new EdgeResidual(reference_edges.col(static_cast<Eigen::Index>(e)), edge_sigmas_m[e]),
                               nullptr, positions->col(edges[e].first).data(), positions->col(edges[e].second).data());
    for (const FlowTarget& f : flow)
      problem.AddResidualBlock(PixelResidual::create(in.camera, f.pixel, options.flow_sigma_px),
                               new ceres::CauchyLoss(options.flow_cauchy_sigmas), positions->col(f.vertex).data());
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solver.max_num_iterations = options.max_iterations_per_round;
    solver.num_threads = options.threads;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    // Every residual is finite for finite inputs and the inputs were checked, so a solve that
    // leaves no usable solution is a bug here, not bad data.
    if (!summary.IsSolutionUsable()) throw Error(ErrorKind::internal, "wireframe fitting", "Ceres: " + summary.message);
    return static_cast<int>(summary.iterations.size());
  }

  void add_landmarks(ceres::Problem* problem, Eigen::Matrix3Xd* positions) const {
    for (int l = 0; l < 68; ++l) {
      if (!in.landmarks.valid[l]) continue;
      const double sigma = l < kFirstInnerLandmark ? options.jaw_sigma_px : options.landmark_sigma_px;
      problem->AddResidualBlock(PixelResidual::create(in.camera, in.landmarks.pixels[l], sigma), nullptr,
                                positions->col(ibug68[l]).data());
    }
  }
};

double inner_landmark_rms_px(const FitInputs& in, const std::array<int, 68>& ibug68, const Eigen::Matrix3Xd& positions, int* used) {
  double sum = 0;
  int n = 0;
  for (int l = kFirstInnerLandmark; l < 68; ++l) {
    if (!in.landmarks.valid[l]) continue;
    const auto p = in.camera.project(positions.col(ibug68[l]));
    if (!p) continue;
    sum += (*p - in.landmarks.pixels[l]).squaredNorm();
    ++n;
  }
  if (used) *used = n;
  return n ? std::sqrt(sum / n) : 0.0;
}

void fill_final_figures(const FitInputs& in, const FitOptions& options, const std::vector<FlowTarget>& flow,
                        const Eigen::Matrix3Xd& positions, FitResult* result) {
  FitSummary& s = result->summary;
  result->sources.assign(positions.cols(), VertexSource::interpolated);
  double scan_sum = 0;
  for (Eigen::Index i = 0; i < positions.cols(); ++i) {
    const auto sample = scan_sample(*in.range, positions.col(i), options.max_scan_gap_m, options.max_depth_step_m);
    if (!sample) continue;
    result->sources[i] = VertexSource::scan;
    scan_sum += std::pow(sample->normal.dot(positions.col(i) - sample->point), 2);
    ++s.scan_vertices;
  }
  s.interpolated_vertices = static_cast<int>(positions.cols()) - s.scan_vertices;
  s.scan_rms_mm = s.scan_vertices ? 1e3 * std::sqrt(scan_sum / s.scan_vertices) : 0.0;
  double flow_sum = 0;
  for (const FlowTarget& f : flow)
    if (const auto p = in.camera.project(positions.col(f.vertex))) flow_sum += (*p - f.pixel).squaredNorm();
  s.flow_vertices = static_cast<int>(flow.size());
  s.flow_rms_px = flow.empty() ? 0.0 : std::sqrt(flow_sum / static_cast<double>(flow.size()));
}

}  // namespace

bool FitOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const std::pair<const char*, double> positive[] = {
      {"landmark_sigma_px", landmark_sigma_px}, {"jaw_sigma_px", jaw_sigma_px},
      {"scan_sigma_m", scan_sigma_m},           {"scan_huber_sigmas", scan_huber_sigmas},
      {"smoothness_sigma_m", smoothness_sigma_m}, {"take_smoothness_sigma_m", take_smoothness_sigma_m}, {"flow_sigma_px", flow_sigma_px},
      {"flow_cauchy_sigmas", flow_cauchy_sigmas}, {"flow_consistency_px", flow_consistency_px},
      {"max_template_depth_gap_m", max_template_depth_gap_m}, {"max_scan_gap_m", max_scan_gap_m},
      {"max_depth_step_m", max_depth_step_m}};
  for (const auto& [name, value] : positive)
    if (!(value > 0) || !std::isfinite(value)) return fail(std::string(name) + " must be a positive number");
  if (rounds < 1) return fail("rounds must be at least 1");
  if (max_iterations_per_round < 1) return fail("max_iterations_per_round must be at least 1");
  if (threads < 1) return fail("threads must be at least 1");
  return true;
}

std::string FitSummary::report() const {
  std::ostringstream out;
  out.precision(3);
  out << "landmarks: " << landmarks_used << " inner, reprojection RMS " << initial_landmark_rms_px << " px warped, "
      << landmark_rms_px << " px fitted\n"
      << "scan: " << scan_vertices << " vertices on the scan, " << interpolated_vertices
      << " interpolated, point-to-plane RMS " << scan_rms_mm << " mm\n"
      << "flow: " << flow_vertices << " vertices held to the neutral, RMS " << flow_rms_px << " px\n"
      << "solver: " << rounds << " rounds, " << iterations << " iterations, " << seconds << " s\n";
  return out.str();
}

FitResult fit_wireframe(const StandardWireframe& wireframe, const FitInputs& in, const FitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "fitting options", why);
  check_inputs(wireframe, in);

  const InitialWarp warp = initial_warp(wireframe, in.landmarks, *in.range, options.max_template_depth_gap_m, options.max_depth_step_m);
  const auto neighbours = vertex_neighbours(wireframe.mesh.triangles, wireframe.vertex_count());
  const bool take = in.neutral != nullptr;
  const auto edges = mesh_edges(neighbours);
  std::vector<double> edge_sigmas(edges.size(), options.take_smoothness_sigma_m);
  const Eigen::Matrix3Xd edge_vectors =
      take ? take_reference_edges(wireframe, in.neutral->mesh.positions.cast<double>(), warp, edges)
           : neutral_reference_edges(wireframe, warp, edges, options.smoothness_sigma_m, options.take_smoothness_sigma_m, &edge_sigmas);
  const std::vector<FlowTarget> flow =
      take ? flow_targets(*in.neutral, in.neutral_photo, in.photo, in.camera, options.flow_consistency_px)
           : std::vector<FlowTarget>{};

  FitResult result;
  Eigen::Matrix3Xd positions = warp.positions;
  result.summary.initial_landmark_rms_px = inner_landmark_rms_px(in, wireframe.ibug68, positions, nullptr);
  const Refinement refinement{in, options, edges, edge_vectors, edge_sigmas, flow, wireframe.ibug68};
  for (int round = 0; round < options.rounds; ++round) {
    result.summary.iterations += refinement.solve_round(&positions, options.max_scan_gap_m);
    ++result.summary.rounds;
  }

  result.mesh = wireframe.mesh;
  result.mesh.positions = positions.cast<float>();
  blend::compute_normals(result.mesh.positions, result.mesh.triangles, &result.mesh.normals);
  result.summary.landmark_rms_px = inner_landmark_rms_px(in, wireframe.ibug68, positions, &result.summary.landmarks_used);
  fill_final_figures(in, options, flow, positions, &result);
  result.summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace facecap::fusion
