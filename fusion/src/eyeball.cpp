#include "facecap/fusion/eyeball.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "part_geometry.h"

namespace facecap::fusion {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kSkirtRadii = 2.0;  // the skirt's outer edge, in globe radii from the axis
constexpr double kSkirtSlope = 0.5;  // how far back it reaches there, per radius outwards
constexpr int kSegments = 48;        // about the axis
constexpr int kSphereRings = 18;     // from the pole to kSphereThetaDeg
constexpr int kSkirtRings = 2;
// What the lids hide where no ring of the photo says otherwise: a white of the eye and a
// mid-brown iris (BGR); the skirt is the sclera in the shadow of the lids, tinted towards the
// pink of the conjunctiva and the caruncle that fill the corners of a real eye.
const cv::Vec3f kDefaultSclera(205, 212, 220);
const cv::Vec3f kDefaultIris(40, 60, 95);
const cv::Vec3f kConjunctiva(95, 105, 175);
constexpr float kSkirtShade = 0.7f, kSkirtTint = 0.35f;

const std::vector<int>& eye_loop(const StandardWireframe& w, const std::string& loop) {
  if (loop != "eye_left" && loop != "eye_right") throw Error(ErrorKind::usage, "eyeball", "loop must be eye_left or eye_right, not '" + loop + "'");
  return w.boundary_loops.at(loop);
}

double theta_of_rho(double rho) { return rho / kSphereRho * kSphereThetaDeg * kDeg; }

}  // namespace

bool EyeballOptions::IsValid(std::string* error) const {
  std::string why;
  if (!(diameter_m >= 0.015 && diameter_m <= 0.035)) why = "diameter_m must be 15 to 35 mm";
  else if (!(iris_diameter_m > pupil_diameter_m && pupil_diameter_m > 0 && iris_diameter_m < diameter_m)) why = "need 0 < pupil < iris < eyeball diameter";
  else if (!(lid_clearance_m >= 0 && lid_clearance_m < 0.005)) why = "lid_clearance_m must be 0 to 5 mm";
  else if (texture_size < 32 || texture_size > 4096) why = "texture_size must be 32 to 4096";
  else if (!(lid_margin_px >= 0 && lid_margin_px < 20)) why = "lid_margin_px must be 0 to 20";
  if (error) *error = why;
  return why.empty();
}

EyeballPlacement place_eyeball(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions, const std::string& loop,
                               const EyeballOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "eyeball options", why);
  check_vertex_count(wireframe, positions, "eyeball");
  const std::vector<int>& margin = eye_loop(wireframe, loop);
  const Eigen::Matrix3Xd points = gather(positions, margin);
  EyeballPlacement p;
  p.radius = options.diameter_m / 2;
  p.opening_centre = points.rowwise().mean();
  p.axis = mean_outward_normal(wireframe, positions, loop == "eye_left" ? FaceRegion::eye_left : FaceRegion::eye_right);
  p.right = (Eigen::Vector3d::UnitX() - p.axis.x() * p.axis).normalized();
  p.down = p.right.cross(p.axis);
  // Front pole at the centroid, then back until every margin vertex clears the globe: for a
  // vertex at `along` in front of the centroid and `across` from the axis, the centre must lie
  // sqrt((r + c)^2 - across^2) - along behind the centroid.
  const double keep = p.radius + options.lid_clearance_m;
  double depth = p.radius;
  for (int i = 0; i < points.cols(); ++i) {
    const Eigen::Vector3d d = points.col(i) - p.opening_centre;
    const double along = d.dot(p.axis);
    const double across2 = std::max(0.0, d.squaredNorm() - along * along);
    if (across2 < keep * keep) depth = std::max(depth, std::sqrt(keep * keep - across2) - along);
  }
  p.centre = p.opening_centre - depth * p.axis;
  return p;
}

Eigen::Vector3d eyeball_surface_point(const EyeballPlacement& p, const Eigen::Vector2d& uv) {
  const Eigen::Vector2d d = 2.0 * uv - Eigen::Vector2d(1, 1);
  const double rho = d.norm();
  const Eigen::Vector3d across = rho > 0 ? ((d.x() * p.right + d.y() * p.down) / rho).eval() : p.right;
  if (rho <= kSphereRho) {
    const double theta = theta_of_rho(rho);
    return p.centre + p.radius * (std::cos(theta) * p.axis + std::sin(theta) * across);
  }
  // The skirt: from the globe's last ring outwards, a shallow cone sloping back into the head.
  const double theta = kSphereThetaDeg * kDeg;
  const double inner = p.radius * std::sin(theta);
  const double t = std::min(1.0, (rho - kSphereRho) / (1 - kSphereRho));
  const double out = t * (kSkirtRadii * p.radius - inner);
  return p.centre + (p.radius * std::cos(theta) - kSkirtSlope * out) * p.axis + (inner + out) * across;
}

blend::Mesh eyeball_mesh(const EyeballPlacement& p) {
  std::vector<double> ring_rho;
  for (int k = 1; k <= kSphereRings; ++k) ring_rho.push_back(kSphereRho * k / kSphereRings);
  for (int k = 1; k <= kSkirtRings; ++k) ring_rho.push_back(kSphereRho + (0.999 - kSphereRho) * k / kSkirtRings);
  // Out of the globe on the sphere; towards the front on the skirt (seen through the opening).
  // (A triangle's centroid lies inside the sphere on the globe, outside it on the skirt.)
  auto outward = [&](const Eigen::Vector3d& at) -> Eigen::Vector3d {
    const Eigen::Vector3d d = at - p.centre;
    return d.norm() > p.radius ? p.axis : d;
  };
  return polar_grid_mesh(ring_rho, kSegments, [&](const Eigen::Vector2d& uv) { return eyeball_surface_point(p, uv); }, outward);
}

namespace {

// A texel's colour on the photo, bilinear.
cv::Vec3f photo_colour(const cv::Mat& photo, const Eigen::Vector2d& pixel) {
  cv::Mat patch;
  cv::getRectSubPix(photo, cv::Size(1, 1), cv::Point2f(static_cast<float>(pixel.x()), static_cast<float>(pixel.y())), patch, CV_32F);
  return patch.at<cv::Vec3f>(0, 0);
}

cv::Vec3f median_colour(std::vector<cv::Vec3f> colours) {
  cv::Vec3f out;
  for (int c = 0; c < 3; ++c) {
    std::vector<float> v;
    v.reserve(colours.size());
    for (const cv::Vec3f& x : colours) v.push_back(x[c]);
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    out[c] = v[v.size() / 2];
  }
  return out;
}

// The lid margin on the photo.
std::vector<cv::Point2f> projected_loop(const Eigen::Matrix3Xd& margin, const CameraModel& camera, const Rigid3d& camera_from_mesh) {
  std::vector<cv::Point2f> polygon;
  for (int i = 0; i < margin.cols(); ++i) {
    if (const auto pixel = camera.project(camera_from_mesh * Eigen::Vector3d(margin.col(i))))
      polygon.emplace_back(static_cast<float>(pixel->x()), static_cast<float>(pixel->y()));
  }
  return polygon;
}

}  // namespace

namespace {

// The seen texels' colours, gathered by ring about the axis (two texels wide over the globe) and,
// for the iris's and the sclera's medians, by anatomy.
struct RingSamples {
  int rings = 8;
  std::vector<std::vector<cv::Vec3f>> by_ring;
  std::vector<cv::Vec3f> iris, sclera;
  explicit RingSamples(int texture_size) : rings(std::max(8, static_cast<int>(kSphereRho * texture_size / 4))), by_ring(static_cast<std::size_t>(rings)) {}
  int ring_of(double rho) const { return std::min(rings - 1, static_cast<int>(rho / kSphereRho * rings)); }
};

double texel_rho(int x, int y, int n) { return std::hypot((x + 0.5) / n * 2 - 1, (y + 0.5) / n * 2 - 1); }

// Samples the photo at every texel of the globe's front that the camera sees through `opening`
// (the projected lid margin) at least lid_margin_px inside it; returns the fraction of the front seen.
double sample_seen_texels(const EyeballPlacement& placement, const std::vector<cv::Point2f>& opening, const cv::Mat& photo,
                          const CameraModel& camera, const Rigid3d& camera_from_mesh, const EyeballOptions& options,
                          cv::Mat* colour, cv::Mat* seen, RingSamples* samples) {
  const int n = options.texture_size;
  const double theta_pupil = std::asin(options.pupil_diameter_m / 2 / placement.radius);
  const double theta_iris = std::asin(options.iris_diameter_m / 2 / placement.radius);
  long front = 0, count = 0;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double rho = texel_rho(x, y, n);
      if (rho > kSphereRho) continue;
      const double theta = theta_of_rho(rho);
      if (theta < 90 * kDeg) ++front;
      const Eigen::Vector3d on_globe = eyeball_surface_point(placement, Eigen::Vector2d((x + 0.5) / n, (y + 0.5) / n));
      const Eigen::Vector3d point = camera_from_mesh * on_globe;
      if ((camera_from_mesh.rotation * (on_globe - placement.centre)).dot(point) >= 0) continue;  // faces away
      const auto pixel = camera.project(point);
      if (!pixel || opening.size() < 3) continue;
      const cv::Point2f at(static_cast<float>(pixel->x()), static_cast<float>(pixel->y()));
      if (cv::pointPolygonTest(opening, at, true) < options.lid_margin_px) continue;
      const cv::Vec3f c = photo_colour(photo, *pixel);
      colour->at<cv::Vec3f>(y, x) = c;
      seen->at<uchar>(y, x) = 255;
      ++count;
      samples->by_ring[static_cast<std::size_t>(samples->ring_of(rho))].push_back(c);
      if (theta > theta_pupil + 3 * kDeg && theta < theta_iris - 3 * kDeg) samples->iris.push_back(c);
      if (theta > theta_iris + 8 * kDeg && theta < 90 * kDeg) samples->sclera.push_back(c);
    }
  }
  return front > 0 ? static_cast<double>(count) / static_cast<double>(front) : 0.0;
}

// Fills the texels the photo does not show: each ring its seen median, else the iris's or the
// sclera's colour by where the ring lies; the skirt the sclera in shadow.
void fill_hidden_texels(const RingSamples& samples, double theta_iris, const EyeTexture& eye, cv::Mat* colour) {
  std::vector<cv::Vec3f> ring_colour(static_cast<std::size_t>(samples.rings));
  for (int k = 0; k < samples.rings; ++k) {
    const auto& s = samples.by_ring[static_cast<std::size_t>(k)];
    const double theta = theta_of_rho((k + 0.5) / samples.rings * kSphereRho);
    ring_colour[static_cast<std::size_t>(k)] = s.size() >= 6 ? median_colour(s) : (theta < theta_iris ? eye.iris : eye.sclera);
  }
  const cv::Vec3f skirt = (1 - kSkirtTint) * kSkirtShade * eye.sclera + kSkirtTint * kConjunctiva;
  const int n = colour->rows;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      if (eye.seen.at<uchar>(y, x)) continue;
      const double rho = texel_rho(x, y, n);
      colour->at<cv::Vec3f>(y, x) = rho <= kSphereRho ? ring_colour[static_cast<std::size_t>(samples.ring_of(rho))] : skirt;
    }
  }
}

}  // namespace

EyeTexture sample_eye_texture(const StandardWireframe& wireframe, const Eigen::Matrix3Xf& positions, const std::string& loop,
                              const EyeballPlacement& placement, const cv::Mat& photo, const CameraModel& camera,
                              const Rigid3d& camera_from_mesh, const EyeballOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "eyeball options", why);
  check_vertex_count(wireframe, positions, "eyeball");
  if (photo.type() != CV_8UC3 || photo.cols != camera.width() || photo.rows != camera.height())
    throw Error(ErrorKind::inconsistent, "eyeball", "the photo must be 8-bit RGB of the camera's size");
  const std::vector<cv::Point2f> opening = projected_loop(gather(positions, eye_loop(wireframe, loop)), camera, camera_from_mesh);
  const int n = options.texture_size;
  EyeTexture out;
  cv::Mat colour(n, n, CV_32FC3, cv::Scalar(0, 0, 0));
  out.seen = cv::Mat(n, n, CV_8U, cv::Scalar(0));
  RingSamples samples(n);
  out.seen_fraction = sample_seen_texels(placement, opening, photo, camera, camera_from_mesh, options, &colour, &out.seen, &samples);
  out.sclera = samples.sclera.size() >= 10 ? median_colour(samples.sclera) : kDefaultSclera;
  out.iris = samples.iris.size() >= 10 ? median_colour(samples.iris) : kDefaultIris;
  fill_hidden_texels(samples, std::asin(options.iris_diameter_m / 2 / placement.radius), out, &colour);
  colour.convertTo(out.texture, CV_8UC3);
  return out;
}

}  // namespace facecap::fusion
