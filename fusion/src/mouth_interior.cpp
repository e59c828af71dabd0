#include "facecap/fusion/mouth_interior.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "facecap/core/error.h"
#include "mouth_texture.h"
#include "part_geometry.h"

namespace facecap::fusion {
namespace {

constexpr double kPi = std::numbers::pi;

// The cavity's rings behind the margin: depth as a fraction of cavity_depth_m (behind each margin
// vertex's own depth, since the margin curves back towards the corners), how far the ring has
// turned from the margin's shape into the ellipse (0 the margin, 1 the ellipse), and the ellipse's
// scale. The ellipse's half-axes are fractions of the mouth's width: half of it across, the roof
// and the floor as deep as a mouth opened wide.
struct Ring {
  double depth, to_ellipse, scale;
};
constexpr std::array<Ring, 7> kRings{{{0, 0, 1}, {0.06, 0.2, 0.9}, {0.16, 0.5, 0.95}, {0.3, 0.85, 1}, {0.5, 1, 0.9}, {0.72, 1, 0.6}, {0.9, 1, 0.25}}};
constexpr double kRoofHeight = 0.22, kFloorDepth = 0.30;

// Teeth strips in the mouth frame, metres: half-width as a fraction of the mouth's width, how far
// behind the frame's origin the arch's front lies and how much further back its ends, and the rows from
// the root to the edge (down positive; the edge rises by `edge_rise` towards the ends).
struct Strip {
  double half_width, front, curve;
  std::array<double, 3> rows;
  double edge_rise;
};
constexpr Strip kUpperTeeth{0.40, 0.004, 0.014, {-0.010, -0.0065, 0.0005}, -0.0015};
constexpr Strip kLowerTeeth{0.37, 0.0055, 0.013, {0.010, 0.0065, -0.0005}, 0.0015};
constexpr int kStripColumns = 24;

// The tongue: a domed sheet on the cavity's floor behind the lower teeth, moving with the jaw.
// Across: half-width from 0.24 W at the tip to 0.32 W at the back; along: from 8 to 36 mm behind
// the frame's origin; its top 5 mm below the axis in the middle, 4 mm lower at its sides, humped 1.5 mm.
constexpr int kTongueColumns = kMouthTongueColumns, kTongueRows = kMouthTongueRows;

Eigen::Matrix3Xf tongue_positions(const MouthFrame& f, const Rigid3d& target_from_neutral) {
  Eigen::Matrix3Xf out(3, (kTongueRows + 1) * (kTongueColumns + 1));
  for (int r = 0; r <= kTongueRows; ++r) {
    const double t = static_cast<double>(r) / kTongueRows;
    for (int c = 0; c <= kTongueColumns; ++c) {
      const double a = -1 + 2.0 * c / kTongueColumns;
      const double down = 0.005 + 0.004 * a * a - 0.0015 * std::sin(kPi * t) * (1 - a * a);
      const Eigen::Vector3d p = f.origin + a * (0.24 + 0.08 * t) * f.width * f.right + down * f.down - (0.008 + 0.028 * t) * f.forward;
      out.col(r * (kTongueColumns + 1) + c) = (target_from_neutral * p).cast<float>();
    }
  }
  return out;
}

int loop_position(const std::vector<int>& loop, int vertex) {
  const auto it = std::find(loop.begin(), loop.end(), vertex);
  if (it == loop.end()) throw Error(ErrorKind::internal, "mouth interior", "an inner lip point is not on the mouth's boundary loop");
  return static_cast<int>(it - loop.begin());
}

// Per margin vertex the angle psi about the mouth's axis (pi at the right corner, pi/2 the upper
// lip's middle, 0 the left corner, -pi/2 the lower lip's middle), by arc length along each lip.
std::vector<double> margin_angles(const StandardWireframe& w, const Eigen::Matrix3Xf& neutral) {
  const std::vector<int>& loop = w.boundary_loops.at("mouth");
  const int n = static_cast<int>(loop.size());
  const int right = loop_position(loop, w.ibug68[60]), left = loop_position(loop, w.ibug68[64]);
  const int upper_middle = loop_position(loop, w.ibug68[62]);
  auto forward_steps = [&](int from, int to) { return (to - from + n) % n; };
  const bool upper_runs_forward = forward_steps(right, upper_middle) < forward_steps(right, left);
  std::vector<double> psi(static_cast<std::size_t>(n));
  // One lip: from `from` to `to` (loop order, `step` +1 or -1), psi from psi0 to psi1.
  auto lip = [&](int from, int to, int step, double psi0, double psi1) {
    std::vector<int> chain{from};
    while (chain.back() != to) chain.push_back((chain.back() + step + n) % n);
    std::vector<double> length{0};
    for (std::size_t i = 1; i < chain.size(); ++i)
      length.push_back(length.back() + (neutral.col(loop[chain[i]]) - neutral.col(loop[chain[i - 1]])).cast<double>().norm());
    for (std::size_t i = 0; i < chain.size(); ++i)
      psi[static_cast<std::size_t>(chain[i])] = psi0 + (psi1 - psi0) * length[i] / std::max(length.back(), 1e-9);
  };
  const int up = upper_runs_forward ? 1 : -1;
  lip(right, left, up, kPi, 0);
  lip(left, right, up, 0, -kPi);
  return psi;
}

// The point of the ellipse at angle psi, scaled, across the mouth frame's axis.
Eigen::Vector3d ellipse_point(const MouthFrame& f, double psi, double scale) {
  const double s = std::sin(psi);
  return scale * (0.5 * f.width * std::cos(psi) * f.right - s * f.width * (s > 0 ? kRoofHeight : kFloorDepth) * f.down);
}

// A neutral-frame point moved with the head (jaw = 0), the jaw (jaw = 1) or in between.
Eigen::Vector3d follow(const TakeMotion& m, double jaw, const Eigen::Vector3d& p) {
  return (1 - jaw) * (m.target_from_neutral_head * p) + jaw * (m.target_from_neutral_jaw * p);
}
Eigen::Vector3d follow_direction(const TakeMotion& m, double jaw, const Eigen::Vector3d& d) {
  return (1 - jaw) * (m.target_from_neutral_head.rotation * d) + jaw * (m.target_from_neutral_jaw.rotation * d);
}

// The cavity's vertices for one take: rings of (margin + 1) columns (the last closes the ring at
// the first margin vertex again, for the texture's seam), then the back point. `along` is each
// margin vertex's depth on the neutral (along the frame's forward axis, from its origin).
Eigen::Matrix3Xf cavity_positions(const StandardWireframe& w, const Eigen::Matrix3Xf& take, const MouthFrame& f,
                                  const std::vector<double>& psi, const std::vector<double>& along, const TakeMotion& motion,
                                  double depth_m) {
  const std::vector<int>& loop = w.boundary_loops.at("mouth");
  const int n = static_cast<int>(loop.size());
  Eigen::Matrix3Xf out(3, static_cast<Eigen::Index>(kRings.size()) * (n + 1) + 1);
  for (std::size_t k = 0; k < kRings.size(); ++k) {
    const Ring& ring = kRings[k];
    const Eigen::Vector3d back = -ring.depth * depth_m * f.forward;
    for (int c = 0; c <= n; ++c) {
      const auto i = static_cast<std::size_t>(c % n);
      const double jaw = 0.5 - 0.5 * std::sin(psi[i]);
      const Eigen::Vector3d margin = take.col(loop[i]).cast<double>() + follow_direction(motion, jaw, back);
      const Eigen::Vector3d ellipse = follow(motion, jaw, f.origin + ellipse_point(f, psi[i], ring.scale) + along[i] * f.forward + back);
      out.col(static_cast<Eigen::Index>(k) * (n + 1) + c) = ((1 - ring.to_ellipse) * margin + ring.to_ellipse * ellipse).cast<float>();
    }
  }
  out.col(out.cols() - 1) = follow(motion, 0.5, f.origin - depth_m * f.forward).cast<float>();
  return out;
}

// One teeth strip's vertices (rows x columns, row-major) for one take.
Eigen::Matrix3Xf strip_positions(const Strip& s, const MouthFrame& f, const Rigid3d& target_from_neutral) {
  Eigen::Matrix3Xf out(3, 3 * (kStripColumns + 1));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c <= kStripColumns; ++c) {
      const double a = -1 + 2.0 * c / kStripColumns;
      const double down = s.rows[static_cast<std::size_t>(r)] + (r == 2 ? s.edge_rise * a * a : 0.0);
      const Eigen::Vector3d p = f.origin + a * s.half_width * f.width * f.right + down * f.down - (s.front + s.curve * a * a) * f.forward;
      out.col(r * (kStripColumns + 1) + c) = (target_from_neutral * p).cast<float>();
    }
  }
  return out;
}

// Arc length along a strip's edge row, metres, at each column (the teeth texture's u).
std::vector<double> strip_arc_length(const Eigen::Matrix3Xf& strip) {
  std::vector<double> s{0};
  for (int c = 1; c <= kStripColumns; ++c)
    s.push_back(s.back() + (strip.col(2 * (kStripColumns + 1) + c) - strip.col(2 * (kStripColumns + 1) + c - 1)).cast<double>().norm());
  return s;
}

}  // namespace

bool MouthInteriorOptions::IsValid(std::string* error) const {
  std::string why;
  if (texture_size < 64 || texture_size > 4096) why = "texture_size must be 64 to 4096";
  else if (!(cavity_depth_m >= 0.01 && cavity_depth_m <= 0.1)) why = "cavity_depth_m must be 10 to 100 mm";
  if (error) *error = why;
  return why.empty();
}

MouthFrame mouth_frame(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions) {
  check_vertex_count(wireframe, positions, "mouth interior");
  const std::vector<int>& loop = wireframe.boundary_loops.at("mouth");
  MouthFrame f;
  f.origin = gather(positions, loop).rowwise().mean();
  const Eigen::Vector3d across = (positions.col(wireframe.ibug68[64]) - positions.col(wireframe.ibug68[60])).cast<double>();
  f.width = across.norm();
  f.right = across.normalized();
  const Eigen::Vector3d normal = mean_outward_normal(wireframe, positions, FaceRegion::mouth);
  f.forward = (normal - normal.dot(f.right) * f.right).normalized();
  f.down = f.right.cross(f.forward);
  return f;
}

blend::Part make_mouth_interior(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& neutral,
                                const std::vector<Eigen::Matrix3Xf>& targets, const std::vector<TakeMotion>& motions,
                                const MouthInteriorOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "mouth interior options", why);
  if (motions.size() != targets.size()) throw Error(ErrorKind::inconsistent, "mouth interior", "one motion per target needed");
  const MouthFrame f = mouth_frame(wireframe, neutral);
  const std::vector<double> psi = margin_angles(wireframe, neutral);
  const std::vector<int>& loop = wireframe.boundary_loops.at("mouth");
  const int n = static_cast<int>(loop.size());
  std::vector<double> along;
  for (int v : loop) along.push_back((neutral.col(v).cast<double>() - f.origin).dot(f.forward));
  auto take_positions = [&](const Eigen::Matrix3Xf& take, const TakeMotion& motion) {
    check_vertex_count(wireframe, take, "mouth interior");
    const Eigen::Matrix3Xf cavity = cavity_positions(wireframe, take, f, psi, along, motion, options.cavity_depth_m);
    const Eigen::Matrix3Xf upper = strip_positions(kUpperTeeth, f, motion.target_from_neutral_head);
    const Eigen::Matrix3Xf lower = strip_positions(kLowerTeeth, f, motion.target_from_neutral_jaw);
    const Eigen::Matrix3Xf tongue = tongue_positions(f, motion.target_from_neutral_jaw);
    Eigen::Matrix3Xf all(3, cavity.cols() + upper.cols() + lower.cols() + tongue.cols());
    all << cavity, upper, lower, tongue;
    return all;
  };
  blend::Part part;
  part.name = "mouth";
  part.mesh.positions = take_positions(neutral, TakeMotion{});
  const Eigen::Matrix3Xf upper = strip_positions(kUpperTeeth, f, Rigid3d::identity());
  const Eigen::Matrix3Xf lower = strip_positions(kLowerTeeth, f, Rigid3d::identity());
  const MouthAtlas atlas{static_cast<int>(kRings.size()), n, kStripColumns, kTongueColumns, kTongueRows, strip_arc_length(upper), strip_arc_length(lower),
                         kUpperTeeth.rows, kLowerTeeth.rows};
  mouth_mesh_layout(atlas, &part.mesh);
  // Triangles face the inside of the cavity and the front of the teeth: what the camera sees
  // through the open lips.
  orient_triangles(&part.mesh, [&](const Eigen::Vector3d& at) -> Eigen::Vector3d {
    const Eigen::Vector3d d = at - f.origin;
    const Eigen::Vector3d to_axis = -(d - d.dot(f.forward) * f.forward);
    return to_axis + 0.3 * f.width * f.forward;
  });
  blend::compute_normals(part.mesh.positions, part.mesh.triangles, &part.mesh.normals);
  part.texture = draw_mouth_texture(atlas, options.texture_size);
  for (std::size_t t = 0; t < targets.size(); ++t) part.target_positions.push_back(take_positions(targets[t], motions[t]));
  return part;
}

MouthLayout mouth_layout(const StandardWireframe& wireframe) {
  const int margin = static_cast<int>(wireframe.boundary_loops.at("mouth").size());
  MouthLayout l;
  l.upper_teeth = static_cast<int>(kRings.size()) * (margin + 1) + 1;
  l.lower_teeth = l.upper_teeth + 3 * (kStripColumns + 1);
  l.tongue = l.lower_teeth + 3 * (kStripColumns + 1);
  l.end = l.tongue + (kTongueRows + 1) * (kTongueColumns + 1);
  return l;
}

}  // namespace facecap::fusion
