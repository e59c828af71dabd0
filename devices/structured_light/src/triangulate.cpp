// Triangulation (see triangulate.h): per camera pixel, the depth along the viewing ray at which the
// point reprojects onto the decoded projector column (and row).
#include "facecap/structured_light/triangulate.h"

#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"

namespace facecap::structured_light {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Solver {
  const CameraModel& projector;
  Eigen::Matrix3d R;  // projector_from_camera
  Eigen::Vector3d T;

  // Projector pixel of the point at depth t on camera ray d, or nothing behind the projector.
  std::optional<Eigen::Vector2d> pixel_at(const Eigen::Vector3d& d, double t) const {
    return projector.project(R * (d * t) + T);
  }

  // Initial depth: midpoint of the camera ray and the projector ray through (column, row).
  std::optional<double> initial_depth(const Eigen::Vector3d& d, double column, double row) const {
    const auto e_p = projector.unproject({column, row});
    if (!e_p) return std::nullopt;
    // In the camera frame: camera ray t d, projector ray O + s e.
    const Eigen::Vector3d O = -(R.transpose() * T);
    const Eigen::Vector3d e = R.transpose() * *e_p;
    const double a = d.dot(d), b = d.dot(e), c = e.dot(e);
    const Eigen::Vector3d w = -O;  // camera origin minus projector origin
    const double dd = d.dot(w), ee = e.dot(w);
    const double den = a * c - b * b;
    if (std::abs(den) < 1e-12) return std::nullopt;
    const double t = (b * ee - c * dd) / den;
    const double s = (a * ee - b * dd) / den;
    const Eigen::Vector3d mid = 0.5 * (d * t + (O + e * s));
    return mid.z() / d.z();
  }

  // Gauss-Newton in t on the projector residuals (column only, or column and row).
  std::optional<double> solve(const Eigen::Vector3d& d, double t, double column, double row, bool use_row) const {
    for (int it = 0; it < 20; ++it) {
      const auto p = pixel_at(d, t);
      const double h = 1e-7 * std::max(t, 1e-3);
      const auto ph = pixel_at(d, t + h);
      if (!p || !ph) return std::nullopt;
      const Eigen::Vector2d J = (*ph - *p) / h;
      const Eigen::Vector2d r(p->x() - column, use_row ? p->y() - row : 0.0);
      const double jj = use_row ? J.squaredNorm() : J.x() * J.x();
      if (!(jj > 0)) return std::nullopt;
      const double step = -(use_row ? J.dot(r) : J.x() * r.x()) / jj;
      t += step;
      if (!(t > 0) || !std::isfinite(t)) return std::nullopt;
      if (std::abs(step) < 1e-10 * t) return t;
    }
    return t;
  }
};

}  // namespace

RangeGeometry RangeGeometry::from_rig(const Rig& rig) {
  const RigDevice& cam = rig.require("range_camera");
  const RigDevice& proj = rig.require("range_projector");
  return {cam.model, proj.model, cam.rig_from_device, proj.rig_from_device};
}

bool TriangulationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!(max_row_disagreement_px > 0)) return fail("max_row_disagreement_px must be positive");
  if (!(min_depth_m > 0 && max_depth_m > min_depth_m)) return fail("need 0 < min_depth_m < max_depth_m");
  if (!(max_neighbour_gap > 0)) return fail("max_neighbour_gap must be positive");
  if (!(max_column_span_px >= 0 && max_row_span_px >= 0)) return fail("fringe span limits must be >= 0 (0: off)");
  if (!(min_support_fraction >= 0 && min_support_fraction <= 1)) return fail("min_support_fraction must be in [0, 1]");
  if (support_radius_px < 1) return fail("support_radius_px must be at least 1");
  if (!(max_support_depth_gap_m > 0)) return fail("max_support_depth_gap_m must be positive");
  if (fringe_span_baseline_px < 1) return fail("fringe_span_baseline_px must be at least 1");
  return true;
}

std::string TriangulationSummary::FullReport() const {
  std::ostringstream o;
  o << "triangulated " << triangulated << " of " << decoded << " decoded pixels ("
    << (method == TriangulationMethod::ray_ray ? "ray-ray" : "ray-plane") << ")\n"
    << "  rejected: column/row disagree " << rejected_disagreement << ", depth out of range " << rejected_depth
    << ", no solution " << no_solution
    << ", fringe too compressed " << rejected_fringe_span
    << ", unsupported " << rejected_unsupported << "\n";
  o.precision(3);
  o << std::fixed << "  row disagreement " << rms_row_disagreement_px << " px RMS, " << seconds * 1000 << " ms\n";
  return o.str();
}

long RangeScan::point_count() const { return summary.triangulated; }

namespace {

// Takes the points marked non-zero in `drop` out of the scan (after the marks were all decided, so
// that one test's decisions never see its own rejections); returns how many.
long drop_points(const cv::Mat& drop, RangeScan& scan) {
  long n = 0;
  for (int y = 0; y < drop.rows; ++y)
    for (int x = 0; x < drop.cols; ++x)
      if (drop.at<std::uint8_t>(y, x)) {
        scan.xyz.at<cv::Vec3f>(y, x) = cv::Vec3f(kNaN, kNaN, kNaN);
        scan.depth.at<float>(y, x) = kNaN;
        scan.confidence.at<float>(y, x) = 0;
        ++n;
      }
  return n;
}

std::string size_text(cv::Size size) { return std::to_string(size.width) + "x" + std::to_string(size.height); }

// The decoded maps must be the range camera's size and the projector the sequence's; the maps a
// caller assembles by hand must also agree with each other (the per-pixel pass reads them as float
// rows of the column map's size).
void check_inputs(const Decoded& decoded, const RangeGeometry& g) {
  const cv::Size size = decoded.column.size();
  if (size.width != g.camera.width() || size.height != g.camera.height())
    throw Error(ErrorKind::inconsistent, "range_camera",
                "is " + std::to_string(g.camera.width()) + "x" + std::to_string(g.camera.height()) +
                    " in the rig but the frames are " + std::to_string(size.width) + "x" + std::to_string(size.height));
  if (decoded.summary.projector_width != g.projector.width() || decoded.summary.projector_height != g.projector.height())
    throw Error(ErrorKind::inconsistent, "range_projector",
                "is " + std::to_string(g.projector.width()) + "x" + std::to_string(g.projector.height()) +
                    " in the rig but the sequence codes " + std::to_string(decoded.summary.projector_width) + "x" +
                    std::to_string(decoded.summary.projector_height));
  const std::pair<const char*, const cv::Mat*> floats[] = {
      {"column", &decoded.column}, {"row", &decoded.row}, {"confidence", &decoded.confidence}};
  for (const auto& [name, map] : floats)
    if (map->type() != CV_32FC1 || map->size() != size)
      throw Error(ErrorKind::inconsistent, std::string("decoded ") + name,
                  "must be a 32-bit float map of " + size_text(size) + ", not type " + std::to_string(map->type()) +
                      " of " + size_text(map->size()));
  if (decoded.white.size() != size || (decoded.white.depth() != CV_8U && decoded.white.depth() != CV_16U) ||
      decoded.white.channels() != 1)
    throw Error(ErrorKind::inconsistent, "decoded white",
                "must be an 8- or 16-bit grey image of " + size_text(size) + ", not type " +
                    std::to_string(decoded.white.type()) + " of " + size_text(decoded.white.size()));
}

bool any_row_decoded(const cv::Mat& row) {
  for (int y = 0; y < row.rows; ++y)
    for (int x = 0; x < row.cols; ++x)
      if (!std::isnan(row.at<float>(y, x))) return true;
  return false;
}

// The per-pixel pass's counts (TriangulationSummary's, before the neighbourhood tests).
struct PixelCounts {
  long decoded = 0, ok = 0, disagree = 0, depth = 0, none = 0;
  double sum_row2 = 0;
};

// Allocates the scan's maps, and its intensity in 8-bit grey levels whatever the frames' depth.
RangeScan empty_scan(const Decoded& decoded) {
  const cv::Size size = decoded.column.size();
  RangeScan scan;
  scan.xyz.create(size, CV_32FC3);
  scan.depth.create(size, CV_32FC1);
  scan.normal.create(size, CV_32FC3);
  scan.confidence.create(size, CV_32FC1);
  decoded.white.convertTo(scan.intensity, CV_32F, decoded.white.depth() == CV_16U ? 255.0 / 65535.0 : 1.0);
  return scan;
}

// Every decoded camera pixel on its own: the depth along its ray where it reprojects onto its
// projector column (and row), within the depth range and the row agreement the options allow.
PixelCounts triangulate_pixels(const Decoded& decoded, const RangeGeometry& g, const TriangulationOptions& options,
                               bool ray_ray, RangeScan& scan) {
  const cv::Size size = decoded.column.size();
  const Rigid3d projector_from_camera = g.rig_from_projector.inverse() * g.rig_from_camera;
  const Solver solver{g.projector, projector_from_camera.rotation.toRotationMatrix(), projector_from_camera.translation};
  const Eigen::Matrix3d rig_R = g.rig_from_camera.rotation.toRotationMatrix();
  const Eigen::Vector3d rig_t = g.rig_from_camera.translation;
  std::atomic<long> n_decoded{0}, n_ok{0}, n_disagree{0}, n_depth{0}, n_none{0};
  std::mutex sum_mutex;
  double sum_row2 = 0;

  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& range) {
    long l_dec = 0, l_ok = 0, l_dis = 0, l_dep = 0, l_none = 0;
    double l_row2 = 0;
    for (int y = range.start; y < range.end; ++y) {
      const float* col = decoded.column.ptr<float>(y);
      const float* row = decoded.row.ptr<float>(y);
      const float* conf = decoded.confidence.ptr<float>(y);
      cv::Vec3f* xyz = scan.xyz.ptr<cv::Vec3f>(y);
      float* depth = scan.depth.ptr<float>(y);
      float* out_conf = scan.confidence.ptr<float>(y);
      for (int x = 0; x < size.width; ++x) {
        xyz[x] = cv::Vec3f(kNaN, kNaN, kNaN);
        depth[x] = kNaN;
        out_conf[x] = 0;
        if (std::isnan(col[x])) continue;
        ++l_dec;
        const auto ray = g.camera.unproject({double(x), double(y)});
        if (!ray) {
          ++l_none;
          continue;
        }
        const bool has_row = !std::isnan(row[x]);
        // Without a row the initial projector ray goes through the principal row.
        const double r0 = has_row ? row[x] : g.projector.cy();
        auto t0 = solver.initial_depth(*ray, col[x], r0);
        std::optional<double> t;
        if (t0 && *t0 > 0) t = solver.solve(*ray, *t0, col[x], row[x], ray_ray && has_row);
        if (!t) {
          ++l_none;
          continue;
        }
        const Eigen::Vector3d p_cam = *ray * *t;
        if (p_cam.z() < options.min_depth_m || p_cam.z() > options.max_depth_m) {
          ++l_dep;
          continue;
        }
        if (has_row) {
          const auto pix = solver.pixel_at(*ray, *t);
          const double dr = pix->y() - row[x];
          const double dc = pix->x() - col[x];
          if (std::abs(dr) > options.max_row_disagreement_px || std::abs(dc) > options.max_row_disagreement_px) {
            ++l_dis;
            continue;
          }
          l_row2 += dr * dr;
        }
        const Eigen::Vector3d p_rig = rig_R * p_cam + rig_t;
        xyz[x] = cv::Vec3f(float(p_rig.x()), float(p_rig.y()), float(p_rig.z()));
        depth[x] = float(p_cam.z());
        out_conf[x] = conf[x];
        ++l_ok;
      }
    }
    n_decoded += l_dec;
    n_ok += l_ok;
    n_disagree += l_dis;
    n_depth += l_dep;
    n_none += l_none;
    std::lock_guard<std::mutex> lock(sum_mutex);
    sum_row2 += l_row2;
  });
  return {n_decoded, n_ok, n_disagree, n_depth, n_none, sum_row2};
}

// Fringe compression: where the decoded position moves by more than max_*_span_px projector px per
// camera px, a camera pixel spans too much of a phase period for the phase to mean anything (a
// grazing surface washes the fringe out; a pixel mixing both sides of an occlusion carries a
// neighbour's code). The slope is measured over +-baseline camera px, not between adjacent pixels:
// the wrong bands are self-consistent a few pixels wide, so only a longer baseline sees them
// against the surface around. Decisions are taken on the decoded maps, so they do not spread.
// Returns how many points it dropped.
long reject_compressed_fringes(const Decoded& decoded, const TriangulationOptions& options, RangeScan& scan) {
  if (!(options.max_column_span_px > 0 || options.max_row_span_px > 0)) return 0;
  const cv::Size size = decoded.column.size();
  const int k = options.fringe_span_baseline_px;
  // The largest slope of `map` at (x, y) along the camera's rows or columns over +-k px; 0 where
  // either end of a baseline is not decoded (nothing to measure there).
  auto slope = [&](const cv::Mat& map, int x, int y) {
    float worst = 0;
    if (x - k >= 0 && x + k < size.width) {
      const float d = std::abs(map.at<float>(y, x + k) - map.at<float>(y, x - k));
      if (d > worst) worst = d;  // NaN compares false
    }
    if (y - k >= 0 && y + k < size.height) {
      const float d = std::abs(map.at<float>(y + k, x) - map.at<float>(y - k, x));
      if (d > worst) worst = d;
    }
    return worst / float(2 * k);
  };
  cv::Mat compressed(size, CV_8UC1, cv::Scalar(0));
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y)
      for (int x = 0; x < size.width; ++x) {
        if (std::isnan(scan.depth.at<float>(y, x))) continue;
        const bool too_steep =
            (options.max_column_span_px > 0 && slope(decoded.column, x, y) > options.max_column_span_px) ||
            (options.max_row_span_px > 0 && slope(decoded.row, x, y) > options.max_row_span_px);
        compressed.at<std::uint8_t>(y, x) = too_steep;
      }
  });
  return drop_points(compressed, scan);
}

// Surface support: a point needs at least min_support_fraction of its (2r+1)^2 camera neighbourhood
// (the part inside the image) to be points within max_support_depth_gap_m of its depth. What is
// left after the per-pixel checks and the fringe test are small fragments -- a few pixels decoded
// with a carried code beside an occlusion, flyers mixing two surfaces -- that sit apart from the
// surface they seem to belong to; a point on a surface, even at its silhouette (about 4/7 of the
// window at a straight edge), has the neighbours. Decided on the maps as they are, no spreading.
// Returns how many points it dropped.
long reject_unsupported(const TriangulationOptions& options, RangeScan& scan) {
  if (!(options.min_support_fraction > 0)) return 0;
  const cv::Size size = scan.depth.size();
  const int r = options.support_radius_px;
  const float max_gap = static_cast<float>(options.max_support_depth_gap_m);
  cv::Mat unsupported(size, CV_8UC1, cv::Scalar(0));
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y)
      for (int x = 0; x < size.width; ++x) {
        const float z = scan.depth.at<float>(y, x);
        if (std::isnan(z)) continue;
        const int y0 = std::max(0, y - r), y1 = std::min(size.height - 1, y + r);
        const int x0 = std::max(0, x - r), x1 = std::min(size.width - 1, x + r);
        int near = 0;
        for (int yy = y0; yy <= y1; ++yy) {
          const float* d = scan.depth.ptr<float>(yy);
          for (int xx = x0; xx <= x1; ++xx) {
            const int steps = std::max({std::abs(xx - x), std::abs(yy - y), 1});
            near += std::abs(d[xx] - z) < max_gap * float(steps);  // NaN: false
          }
        }
        const int window = (y1 - y0 + 1) * (x1 - x0 + 1);
        unsupported.at<std::uint8_t>(y, x) = near < options.min_support_fraction * window;
      }
  });
  return drop_points(unsupported, scan);
}

// Normals from the organised neighbours, in the rig frame, facing the camera at `camera_centre`;
// no normal across neighbours further apart than max_neighbour_gap of the depth.
void estimate_normals(const TriangulationOptions& options, const Eigen::Vector3f& camera_centre, RangeScan& scan) {
  const cv::Size size = scan.xyz.size();
  const float gap = static_cast<float>(options.max_neighbour_gap);
  auto at = [&](int x, int y) -> const cv::Vec3f* {
    if (x < 0 || y < 0 || x >= size.width || y >= size.height) return nullptr;
    const cv::Vec3f& p = scan.xyz.at<cv::Vec3f>(y, x);
    return std::isnan(p[0]) ? nullptr : &p;
  };
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y)
      for (int x = 0; x < size.width; ++x) {
        cv::Vec3f& n_out = scan.normal.at<cv::Vec3f>(y, x);
        n_out = cv::Vec3f(kNaN, kNaN, kNaN);
        const cv::Vec3f* c = at(x, y);
        if (!c) continue;
        const float limit = gap * scan.depth.at<float>(y, x);
        auto near = [&](const cv::Vec3f* p) { return p && cv::norm(*p - *c) < limit * 2; };
        // Central differences where both neighbours are on the surface, else one-sided.
        auto diff = [&](const cv::Vec3f* a, const cv::Vec3f* b) -> std::optional<cv::Vec3f> {
          const bool na = near(a), nb = near(b);
          if (na && nb) return *b - *a;
          if (nb) return *b - *c;
          if (na) return *c - *a;
          return std::nullopt;
        };
        const auto du = diff(at(x - 1, y), at(x + 1, y));
        const auto dv = diff(at(x, y - 1), at(x, y + 1));
        if (!du || !dv) continue;
        Eigen::Vector3f n = Eigen::Vector3f((*du)[0], (*du)[1], (*du)[2]).cross(Eigen::Vector3f((*dv)[0], (*dv)[1], (*dv)[2]));
        if (!(n.norm() > 0)) continue;
        n.normalize();
        const Eigen::Vector3f to_camera = camera_centre - Eigen::Vector3f((*c)[0], (*c)[1], (*c)[2]);
        if (n.dot(to_camera) < 0) n = -n;
        n_out = cv::Vec3f(n.x(), n.y(), n.z());
      }
  });
}

}  // namespace

RangeScan triangulate(const Decoded& decoded, const RangeGeometry& g, const TriangulationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "triangulation options", why);
  check_inputs(decoded, g);
  const auto start = std::chrono::steady_clock::now();
  TriangulationMethod method = options.method;
  const bool rows_decoded = any_row_decoded(decoded.row);
  if (method == TriangulationMethod::automatic)
    method = rows_decoded ? TriangulationMethod::ray_ray : TriangulationMethod::ray_plane;
  if (method == TriangulationMethod::ray_ray && !rows_decoded)
    throw Error(ErrorKind::inconsistent, "triangulation", "ray-ray needs decoded rows; the sequence has none");

  RangeScan scan = empty_scan(decoded);
  const PixelCounts n = triangulate_pixels(decoded, g, options, method == TriangulationMethod::ray_ray, scan);
  const long n_span = reject_compressed_fringes(decoded, options, scan);
  const long n_support = reject_unsupported(options, scan);
  estimate_normals(options, g.rig_from_camera.translation.cast<float>(), scan);

  TriangulationSummary& s = scan.summary;
  s.method = method;
  s.decoded = n.decoded;
  s.triangulated = n.ok - n_span - n_support;
  s.rejected_unsupported = n_support;
  s.rejected_fringe_span = n_span;
  s.rejected_disagreement = n.disagree;
  s.rejected_depth = n.depth;
  s.no_solution = n.none;
  s.rms_row_disagreement_px = n.ok > 0 && rows_decoded ? std::sqrt(n.sum_row2 / double(n.ok)) : 0.0;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return scan;
}

long write_ply(const RangeScan& scan, const std::filesystem::path& path) {
  std::string body;
  long n = 0;
  for (int y = 0; y < scan.xyz.rows; ++y)
    for (int x = 0; x < scan.xyz.cols; ++x) {
      const cv::Vec3f& p = scan.xyz.at<cv::Vec3f>(y, x);
      const cv::Vec3f& nn = scan.normal.at<cv::Vec3f>(y, x);
      if (std::isnan(p[0]) || std::isnan(nn[0])) continue;
      const float v[10] = {p[0], p[1], p[2], scan.intensity.at<float>(y, x), nn[0], nn[1], nn[2], nn[0], nn[1], nn[2]};
      body.append(reinterpret_cast<const char*>(v), sizeof v);  // x86/ARM hosts are little-endian
      ++n;
    }
  static_assert(std::endian::native == std::endian::little, "the PLY writer assumes a little-endian host");
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment facecap range scan, rig frame, metres\n"
         << "element vertex " << n << "\n"
         << "property float x\nproperty float y\nproperty float z\nproperty float intensity\n"
         << "property float nx\nproperty float ny\nproperty float nz\n"
         << "property float normal_x\nproperty float normal_y\nproperty float normal_z\nend_header\n";
  write_file_atomic(path, header.str() + body);
  return n;
}

void write_depth(const RangeScan& scan, const std::filesystem::path& path) { write_image(path, scan.depth); }

}  // namespace facecap::structured_light
