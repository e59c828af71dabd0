#include "facecap/sim/subject.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "facecap/blend/expressions.h"
#include "facecap/blend/gltf.h"
#include "facecap/core/error.h"
#include "facecap/fusion/landmark_files.h"
#include "facecap/core/image_io.h"
#include "facecap/sim/identity.h"
#include "facecap/sim/raster.h"
#include "wrinkle_lines.h"

namespace facecap::sim {
namespace {

// The reference view the landmarks and wrinkles were placed in: an ideal 1280x1024 camera with
// f = 2400 px, the nose tip 0.75 m in front of it on its axis.
constexpr double kRefFocal = 2400, kRefCx = 639.5, kRefCy = 511.5, kRefDistance = 0.75;
constexpr double kMmPx = kRefFocal / (kRefDistance * 1000);  // pixels per millimetre at the face
// Scan units to metres, and the tilt that turns the bust's upward gaze towards the camera (read
// off renders: the scan's eye-corner distance becomes ~9.3 cm, a typical adult's).
constexpr float kScanScale = 0.052f;
constexpr float kTiltDeg = 12.f;

// The annotation's 68 points in the project's pixel convention (fusion's .pts reader shifts the
// format's 1-based coordinates); a point left out would leave a landmark without its place.
std::vector<cv::Point2d> read_annotation(const std::filesystem::path& path) {
  std::vector<cv::Point2d> pts;
  for (const std::optional<cv::Point2d>& p : fusion::read_pts(path)) {
    if (!p) throw Error(ErrorKind::malformed, path.string(), "every one of the 68 iBUG points must be given");
    pts.push_back(*p);
  }
  return pts;
}

float smoothstep(float x) {
  x = std::clamp(x, 0.f, 1.f);
  return x * x * (3 - 2 * x);
}

Pinhole reference_pinhole() { return {kRefFocal, kRefFocal, kRefCx, kRefCy, 1280, 1024}; }

}  // namespace

struct Subject::Move {
  std::vector<int> landmarks;  // centre: their mean rest position (+ offset)
  Eigen::Vector3f offset_mm = Eigen::Vector3f::Zero();
  float radius_mm = 10;
  Eigen::Vector3f d_mm = Eigen::Vector3f::Zero();
};

namespace {

using V3 = Eigen::Vector3f;

struct WrinkleGroup {
  std::string name;
  float depth;  // 0..1
};

struct ExpressionDef {
  std::vector<Subject::Move> moves;
  double jaw_deg = 0;
  double eye_openness = 1.0;
  std::vector<WrinkleGroup> wrinkles;
};

// Mirror helper: the same move on both sides (x of the displacement and offset flipped).
void both(std::vector<Subject::Move>& out, int right, int left, V3 d_mm, float r, V3 offset = V3::Zero()) {
  out.push_back({{right}, offset, r, d_mm});
  out.push_back({{left}, V3(-offset.x(), offset.y(), offset.z()), r, V3(-d_mm.x(), d_mm.y(), d_mm.z())});
}

// The expressions: displacements (mm, head frame: x right, y down, z into the head) centred on
// landmarks, a jaw rotation, eye openness and the wrinkles each one shows. The magnitudes follow
// what FACS describes for each action unit on an adult face.
ExpressionDef definition(const std::string& name) {
  ExpressionDef e;
  auto& m = e.moves;
  if (name == "neutral" || name == "viseme_sil") return e;
  if (name == "nose_wrinkle") {  // AU9: nose sides and upper lip pulled up, brows down a little
    both(m, 31, 35, V3(0, -2.5f, -0.8f), 9);
    m.push_back({{27, 28}, V3::Zero(), 8, V3(0, 1.0f, 0.5f)});
    m.push_back({{51}, V3::Zero(), 9, V3(0, -1.2f, 0)});
    both(m, 21, 22, V3(0.5f, 1.5f, 0), 10);
    e.eye_openness = 0.75;
    e.wrinkles = {{"nose_bridge", 1.0f}, {"nasolabial", 0.5f}};
  } else if (name == "brow_knit") {  // AU4: inner brows together and down
    both(m, 21, 22, V3(2.5f, 2.0f, 0), 12);
    both(m, 19, 24, V3(1.2f, 1.2f, 0), 12);
    e.eye_openness = 0.85;
    e.wrinkles = {{"glabella", 1.0f}};
  } else if (name == "eyes_wide") {  // AU5: upper lids up
    both(m, 37, 44, V3(0, -1.5f, -0.3f), 6);
    both(m, 38, 43, V3(0, -1.5f, -0.3f), 6);
    both(m, 19, 24, V3(0, -1.0f, 0), 14);
    e.eye_openness = 1.35;
    e.wrinkles = {{"forehead", 0.3f}};
  } else if (name == "brow_raise") {  // AU1+2: whole brows up, forehead skin bunches
    both(m, 18, 25, V3(0, -4.5f, 0), 14);
    both(m, 20, 23, V3(0, -5.0f, 0), 14);
    m.push_back({{21, 22}, V3(0, -20, 0), 25, V3(0, -2.0f, 0)});
    e.eye_openness = 1.15;
    e.wrinkles = {{"forehead", 1.0f}};
  } else if (name == "mouth_open_wide") {  // AU27
    e.jaw_deg = 17;
    both(m, 48, 54, V3(0.8f, 0, 0), 8);
    e.wrinkles = {{"nasolabial", 0.4f}};
  } else if (name == "eyes_close") {  // AU43
    e.eye_openness = 0;
    e.wrinkles = {{"crows_feet", 0.7f}};
  } else if (name == "cheek_raise") {  // AU6: cheeks up and out, lower lids up, eyes narrow
    both(m, 2, 14, V3(0, -3.0f, -1.5f), 16, V3(8, -6, 0));
    both(m, 40, 47, V3(0, -1.0f, 0), 6);
    both(m, 41, 46, V3(0, -1.0f, 0), 6);
    e.eye_openness = 0.55;
    e.wrinkles = {{"crows_feet", 1.0f}, {"lower_lid", 0.6f}, {"nasolabial", 0.8f}};
  } else if (name == "upper_lip_raise") {  // AU10
    m.push_back({{50, 51, 52}, V3::Zero(), 9, V3(0, -3.0f, -0.5f)});
    both(m, 31, 35, V3(0, -1.0f, 0), 8);
    e.wrinkles = {{"nasolabial", 1.0f}};
  } else if (name == "lower_lip_depress") {  // AU16
    m.push_back({{56, 57, 58}, V3::Zero(), 9, V3(0, 3.0f, -1.0f)});
    e.jaw_deg = 3;
    e.wrinkles = {{"chin_dimple", 0.4f}};
  } else if (name == "mouth_corner_depress") {  // AU15
    both(m, 48, 54, V3(0, 3.5f, 0), 9);
    m.push_back({{57}, V3(0, 8, 0), 10, V3(0, -1.0f, -0.8f)});
    e.wrinkles = {{"chin_dimple", 1.0f}};
  } else if (name == "mouth_stretch") {  // AU20
    both(m, 48, 54, V3(-5.0f, 1.0f, 0.5f), 11);
    e.wrinkles = {{"nasolabial", 0.5f}};
  } else if (name.rfind("viseme_", 0) == 0) {
    // Visemes: jaw opening, lip rounding (corners in, lips forward) and spreading (corners out).
    struct Shape { double jaw, spread, protrude, lower_lip_up; };
    static const std::map<std::string, Shape> shapes = {
        {"viseme_PP", {0, 0, 1.0, 1.0}}, {"viseme_FF", {2, 0, 0, 2.5}},  {"viseme_TH", {4, 0.5, 0, 0}},
        {"viseme_DD", {5, 1.0, 0, 0}},   {"viseme_kk", {6, 1.5, 0, 0}},  {"viseme_CH", {4, -3, 3, 0}},
        {"viseme_SS", {2, 3, 0, 0}},     {"viseme_nn", {4, 0.5, 0, 0}},  {"viseme_RR", {5, -2, 2, 0}},
        {"viseme_aa", {14, 1, 0, 0}},    {"viseme_E", {8, 4, 0, 0}},     {"viseme_ih", {6, 2.5, 0, 0}},
        {"viseme_oh", {11, -5, 3, 0}},   {"viseme_ou", {6, -7, 5, 0}},   {"viseme_a", {13, 1, 0, 0}},
        {"viseme_i", {5, 3.5, 0, 0}},    {"viseme_u", {5, -5, 3.5, 0}},  {"viseme_e", {8, 3, 0, 0}},
        {"viseme_o", {10, -4.5, 3, 0}},  {"viseme_N", {1, 0, 0, 0.5}}};
    const auto it = shapes.find(name);
    if (it == shapes.end()) throw Error(ErrorKind::usage, name, "the virtual subject has no such viseme");
    const Shape& s = it->second;
    e.jaw_deg = s.jaw;
    both(m, 48, 54, V3(static_cast<float>(-s.spread), 0, static_cast<float>(-0.4 * s.protrude)), 10);
    m.push_back({{51, 57}, V3::Zero(), 11, V3(0, 0, static_cast<float>(-s.protrude))});
    if (s.lower_lip_up > 0)
      m.push_back({{57}, V3::Zero(), 8, V3(0, static_cast<float>(-s.lower_lip_up), static_cast<float>(0.5 * s.lower_lip_up))});
  } else {
    throw Error(ErrorKind::usage, name, "the virtual subject has no such expression");
  }
  return e;
}

}  // namespace

Subject::Subject(const SubjectOptions& options) : identity_(options.identity) {
  require_identity(identity_, "identity");
  load_scan(options);
  see_reference_view();
  fit_landmarks(options.landmark_annotation);
  morph_identity();
  load_albedo(options);
  build_mouth();
}

// The scan in the head frame, subdivided: the rest mesh before the identity morph.
void Subject::load_scan(const SubjectOptions& options) {
  blend::Mesh scan = blend::read_glb_mesh(options.scan_dir / "LeePerrySmith.glb").mesh;
  // Any normals the file holds are of its own frame and level: the rest mesh's are computed below.
  scan.normals.resize(3, 0);
  // Scan frame (y up, face towards +z) to the head frame (y down, z into the head), metres,
  // tilted so the face looks at the camera, origin at the nose tip (the most forward vertex).
  const Eigen::Matrix3f tilt = Eigen::AngleAxisf(kTiltDeg * float(M_PI) / 180.f, V3::UnitX()).toRotationMatrix();
  for (int i = 0; i < scan.vertex_count(); ++i) {
    const V3 p = scan.positions.col(i);
    scan.positions.col(i) = tilt * V3(p.x(), -p.y(), -p.z()) * kScanScale;
  }
  int tip = 0;
  for (int i = 0; i < scan.vertex_count(); ++i)
    if (scan.positions(2, i) < scan.positions(2, tip) && std::abs(scan.positions(0, i)) < 0.02f) tip = i;
  const V3 origin = scan.positions.col(tip);
  scan.positions.colwise() -= origin;
  // This scan's TEXCOORD_0 counts v up from the bottom of Map-COL.jpg (the OBJ convention; three.js
  // loads the map with flipY for it), against glTF's v down from the top that the renderer and
  // every texture-space drawing here use. Read as glTF, the lips' colour lands on the chin.
  scan.uvs.row(1) = (1.f - scan.uvs.row(1).array()).matrix();
  for (int i = 0; i < options.subdivisions; ++i) {
    coarse_triangles_ = scan.triangles;
    scan = blend::subdivided(scan);
  }
  if (options.subdivisions == 0) coarse_triangles_ = scan.triangles;
  blend::compute_normals(scan.positions, scan.triangles, &scan.normals);
  rest_ = std::move(scan);
}

// The reference view (a frontal camera at kRefDistance) of the rest mesh: its G-buffer, which
// casts reference pixels onto the skin, and each vertex's pixel there.
void Subject::see_reference_view() {
  const Eigen::Matrix3Xf cam = rest_.positions.colwise() + V3(0, 0, float(kRefDistance));
  const GBuffer g = rasterize(cam, rest_.triangles, reference_pinhole());
  // Each vertex's pixel in the reference view, or (-1, -1) where it is hidden there (the back of
  // the head projects onto the face too).
  reference_vertex_pixels_.reserve(static_cast<std::size_t>(cam.cols()));
  for (const auto c : cam.colwise()) {
    const cv::Point2f q(float(kRefFocal * c.x() / c.z() + kRefCx), float(kRefFocal * c.y() / c.z() + kRefCy));
    const int x = cvRound(q.x), y = cvRound(q.y);
    const bool seen = x >= 0 && y >= 0 && x < g.depth.cols && y < g.depth.rows && c.z() < g.depth.at<float>(y, x) + 0.002f;
    reference_vertex_pixels_.push_back(seen ? q : cv::Point2f(-1, -1));
  }
  reference_triangle_ = g.triangle;
  reference_bary_ = g.bary;
}

// Landmarks: the subject's annotation in the reference view, cast onto the mesh.
void Subject::fit_landmarks(const std::filesystem::path& annotation) {
  landmark_pixels_ = read_annotation(annotation);
  const cv::Point2d nose_tip = landmark_pixels_[30];
  for (cv::Point2d& pixel : landmark_pixels_) {
    SurfacePoint hit = cast(pixel);
    // A jaw contour point placed on the silhouette may miss the head by a pixel: walk towards the
    // nose tip until the ray meets it.
    const cv::Point2d towards = nose_tip - pixel;
    for (int step = 1; hit.triangle < 0 && step < 200; ++step) {
      const cv::Point2d near = pixel + towards * (step / cv::norm(towards));
      hit = cast(near);
      if (hit.triangle >= 0) pixel = near;
    }
    landmarks_.push_back(hit);
    if (landmarks_.back().triangle < 0)
      throw Error(ErrorKind::internal, "sim subject", "a landmark does not land on the head scan");
  }
}

void Subject::morph_identity() {
  // Identity: this person has a wider, shorter face, a longer nose, a stronger chin and fuller
  // cheeks than the scanned one, and a different complexion.
  std::vector<Move> identity;
  identity.push_back({{30}, V3::Zero(), 14, V3(0, 1.0f, -3.0f)});
  identity.push_back({{8}, V3::Zero(), 22, V3(0, -2.5f, -3.5f)});
  both(identity, 2, 14, V3(-4.0f, 0, -1.0f), 24);
  both(identity, 40, 47, V3(0, 0, -1.5f), 18, V3(0, 12, 0));
  identity.push_back({{19, 24}, V3(0, -25, 0), 35, V3(0, 2.0f, -1.0f)});
  rest_.positions = displaced(identity, 0, 1.0);
  rest_.positions.row(0) *= 1.04f;
  rest_.positions.row(1) *= 0.97f;
  // Other identities reshape this face by the shape model of identity.h; the scanned one is 0.
  if (identity_ > 0) apply_identity(rest_.positions, rest_.triangles, landmarks_, identity_targets(identity_));
  blend::compute_normals(rest_.positions, rest_.triangles, &rest_.normals);
  jaw_weight_ = jaw_weights();
}

// The albedo: the scan's photograph as linear reflectance, in this person's complexion.
void Subject::load_albedo(const SubjectOptions& options) {
  cv::Mat tex = read_image(options.scan_dir / "Map-COL.jpg");
  if (tex.channels() != 3) throw Error(ErrorKind::malformed, (options.scan_dir / "Map-COL.jpg").string(), "not colour");
  cv::resize(tex, tex, cv::Size(options.texture_size, options.texture_size), 0, 0, cv::INTER_AREA);
  tex.convertTo(albedo_, CV_32FC3, 1.0 / 255);
  cv::pow(albedo_, 2.2, albedo_);  // sRGB-encoded photograph to linear reflectance
  cv::multiply(albedo_, cv::Scalar(0.88, 0.95, 1.06), albedo_);  // warmer, olive complexion
  if (options.skin != kScanSkin) {
    skin_tone_ = skin_tone_change(options.skin, median_skin_colour(albedo_));
    apply_skin_tone(albedo_, skin_tone_);
  }
}

void Subject::build_mouth() {
  // The mouth's inside is not in the scan: its lips curl inwards and end at an open hole, so an
  // open mouth would show the inside of the back of the head. It is a closed bag here, an
  // ellipsoid behind the lips (as wide as the mouth, ~4 cm high and deep, its front 2 cm behind
  // the lips' seam), which the lips and cheeks hide when the mouth is shut. Its lower half
  // turns with the jaw as the mouth's floor and tongue do.
  const V3 upper = rest_landmark(62), lower = rest_landmark(66);
  const V3 corner_right = rest_landmark(60), corner_left = rest_landmark(64);
  const float mouth_y = 0.5f * (upper.y() + lower.y());
  const float seam_z = 0.5f * (upper.z() + lower.z());
  const V3 centre(0.5f * (corner_right.x() + corner_left.x()), mouth_y, seam_z + 0.040f);
  const V3 axes(0.5f * (corner_left.x() - corner_right.x()), 0.020f, 0.020f);
  constexpr int kRings = 16, kSegments = 32;
  // Its colour: a spot of the albedo that no skin triangle uses, the throat's dark red (deep in
  // the bag) on one half and the tongue's lighter red (its floor at the front) on the other. The
  // spot is the centre of the widest unused disc of the atlas, found at 1024 texels so that it
  // is the same place at every texture size (the model command writes textures down to 64).
  constexpr int kAtlas = 1024;
  Eigen::Matrix3Xf in_texture(3, rest_.vertex_count());
  in_texture.topRows(2) = (rest_.uvs.array() * float(kAtlas) - 0.5f).matrix();
  in_texture.row(2).setOnes();
  const GBuffer used = rasterize(in_texture, rest_.triangles, {1, 1, 0, 0, kAtlas, kAtlas});
  cv::Mat free_texel = used.triangle < 0, clearance;
  cv::distanceTransform(free_texel, clearance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double widest = 0;
  cv::Point spot;
  cv::minMaxLoc(clearance, nullptr, &widest, nullptr, &spot);
  if (widest < 8) throw Error(ErrorKind::internal, "sim subject", "no free texels for the mouth's inside");
  const int tw = albedo_.cols, th = albedo_.rows;
  const float scale = float(tw) / kAtlas, reach = float(widest) * 0.8f;  // atlas texels
  const cv::Point2f centre_texel((spot.x + 0.5f) * scale - 0.5f, (spot.y + 0.5f) * scale - 0.5f);
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) {
      const cv::Point2f d = cv::Point2f(float(x), float(y)) - centre_texel;
      if (cv::norm(d) > reach * scale) continue;
      // BGR, linear; the cavity is dark also because little of the studio light reaches into it.
      albedo_.at<cv::Vec3f>(y, x) = d.x < 0 ? cv::Vec3f(0.010f, 0.008f, 0.045f) : cv::Vec3f(0.035f, 0.03f, 0.15f);
    }
  const Eigen::Vector2f deep((spot.x + 0.5f - 0.5f * reach) / kAtlas, (spot.y + 0.5f) / kAtlas);
  const Eigen::Vector2f front((spot.x + 0.5f + 0.5f * reach) / kAtlas, (spot.y + 0.5f) / kAtlas);

  // Rings from the front pole (towards the face, -z) to the back pole.
  const int vertex_count = 2 + (kRings - 1) * kSegments;
  mouth_ = blend::Mesh{};
  mouth_.positions.resize(3, vertex_count);
  mouth_.uvs.resize(2, vertex_count);
  int added = 0;
  auto add = [&](const V3& unit) {
    mouth_.positions.col(added) = centre + unit.cwiseProduct(axes);
    mouth_.uvs.col(added++) = deep + (front - deep) * (smoothstep(unit.y() * 3 + 0.3f) * smoothstep(-unit.z() * 2));  // the tongue
    mouth_jaw_weight_.push_back(smoothstep(unit.y() * 2.5f + 0.5f));  // the lower half with the jaw
  };
  add(V3(0, 0, -1));
  for (int ring = 1; ring < kRings; ++ring) {
    const float polar = float(M_PI) * ring / kRings;
    for (int seg = 0; seg < kSegments; ++seg) {
      const float azimuth = 2 * float(M_PI) * seg / kSegments;
      add(V3(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), -std::cos(polar)));
    }
  }
  add(V3(0, 0, 1));
  const int back = vertex_count - 1;
  auto at = [&](int ring, int seg) { return 1 + (ring - 1) * kSegments + (seg % kSegments); };
  mouth_.triangles.resize(3, 2 * (kRings - 1) * kSegments);  // a fan at each pole, two per quad between rings
  int triangles = 0;
  auto triangle = [&](int a, int b, int c) { mouth_.triangles.col(triangles++) << a, b, c; };
  for (int seg = 0; seg < kSegments; ++seg) {
    triangle(0, at(1, seg + 1), at(1, seg));
    for (int ring = 1; ring + 1 < kRings; ++ring) {
      triangle(at(ring, seg), at(ring, seg + 1), at(ring + 1, seg));
      triangle(at(ring + 1, seg), at(ring, seg + 1), at(ring + 1, seg + 1));
    }
    triangle(back, at(kRings - 1, seg), at(kRings - 1, seg + 1));
  }
}

SurfacePoint Subject::cast(const cv::Point2d& px) const {
  const int x = static_cast<int>(std::lround(px.x)), y = static_cast<int>(std::lround(px.y));
  SurfacePoint s;
  if (x < 0 || y < 0 || x >= reference_triangle_.cols || y >= reference_triangle_.rows) return s;
  s.triangle = reference_triangle_.at<int>(y, x);
  const cv::Vec3f b = reference_bary_.at<cv::Vec3f>(y, x);
  s.bary = V3(b[0], b[1], b[2]);
  return s;
}

Eigen::Vector3f Subject::rest_landmark(int i) const {
  const SurfacePoint& s = landmarks_[i];
  const auto t = rest_.triangles.col(s.triangle);
  return s.bary[0] * rest_.positions.col(t[0]) + s.bary[1] * rest_.positions.col(t[1]) + s.bary[2] * rest_.positions.col(t[2]);
}

Eigen::Vector3d Subject::point(const FaceState& f, const SurfacePoint& s) const {
  const auto t = rest_.triangles.col(s.triangle);
  return (s.bary[0] * f.positions.col(t[0]) + s.bary[1] * f.positions.col(t[1]) + s.bary[2] * f.positions.col(t[2])).cast<double>();
}

Eigen::Vector2f Subject::uv(const SurfacePoint& s) const {
  const auto t = rest_.triangles.col(s.triangle);
  return s.bary[0] * rest_.uvs.col(t[0]) + s.bary[1] * rest_.uvs.col(t[1]) + s.bary[2] * rest_.uvs.col(t[2]);
}

Eigen::Matrix3Xf Subject::displaced(const std::vector<Move>& moves, double jaw_deg, double strength) const {
  Eigen::Matrix3Xf out = rest_.positions;
  for (const Move& mv : moves) {
    V3 c = V3::Zero();
    for (int i : mv.landmarks) c += rest_landmark(i);
    c = c / float(mv.landmarks.size()) + mv.offset_mm * 1e-3f;
    const float r = mv.radius_mm * 1e-3f;
    const V3 d = mv.d_mm * 1e-3f * float(strength);
    const float inv = 1.f / (2 * r * r);
    for (int i = 0; i < rest_.vertex_count(); ++i) {
      const float q = (rest_.positions.col(i) - c).squaredNorm() * inv;
      if (q < 9.f) out.col(i) += d * std::exp(-q);
    }
  }
  if (jaw_deg != 0) {
    // The jaw turns about the jaw joints (a line across the head ~8.5 cm behind the nose tip at
    // its height), carrying each vertex by its share of the jaw (jaw_weight_).
    const V3 pivot(0, 0, 0.085f);
    for (int i = 0; i < rest_.vertex_count(); ++i) {
      const float w = jaw_weight_[static_cast<std::size_t>(i)];
      if (w <= 0) continue;
      const float a = static_cast<float>(jaw_deg * strength * M_PI / 180.0) * w;
      const Eigen::Matrix3f r = Eigen::AngleAxisf(a, V3::UnitX()).toRotationMatrix();
      out.col(i) = pivot + r * (out.col(i) - pivot);
    }
  }
  return out;
}

std::vector<float> Subject::jaw_weights() const {
  // Everything below the lip line moves with the jaw, the neck under the chin partly. The scan's
  // lips are two sheets that touch along the closed mouth's seam and join only at the mouth
  // corners (each curls into the mouth and ends at the mouth's hole), and the two sheets overlap
  // in height along the seam by a few tenths of a millimetre. A share of the jaw by height alone
  // gives the edge of each lip part of the other's motion, stretching it over the opening (and
  // the inner lip landmarks on it with it). So between the corners a vertex goes with the sheet
  // it belongs to: the lower lip's sheet, found by walking the mesh from the lower lip's middle
  // without leaving the mouth, turns with the jaw entirely, the upper lip's not at all.
  const V3 upper = rest_landmark(62), lower = rest_landmark(66), chin = rest_landmark(8);
  const V3 corner_right = rest_landmark(60), corner_left = rest_landmark(64);
  const float mouth_y = 0.5f * (upper.y() + lower.y());
  const float corner_y = 0.5f * (corner_right.y() + corner_left.y());
  const float corner_x = 0.5f * (std::abs(corner_right.x()) + std::abs(corner_left.x()));
  // The seam, by height: level in the middle, up to the corners, then down towards the cheeks.
  auto lip_line = [&](float x) {
    const float ax = std::abs(x);
    const float middle = 0.5f * corner_x;
    if (ax < middle) return mouth_y;
    if (ax < corner_x) return mouth_y + (corner_y - mouth_y) * (ax - middle) / (corner_x - middle);
    return corner_y + 0.35f * (ax - corner_x);
  };
  std::vector<float> w(static_cast<std::size_t>(rest_.vertex_count()), 0.f);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const V3 p = rest_.positions.col(static_cast<Eigen::Index>(i));
    // Beside the mouth the skin stretches over the cheeks and the corners, a band ~8 mm high
    // (the lips' two sheets override this between the corners).
    float v = smoothstep((p.y() - lip_line(p.x())) / 0.008f + 0.5f);
    v *= smoothstep((0.095f - p.z()) / 0.02f);
    v *= 1.f - 0.7f * smoothstep((p.y() - chin.y()) / 0.02f);
    v *= smoothstep((0.075f - std::abs(p.x())) / 0.02f);
    w[i] = v;
  }
  // The two sheets, within 0.8 of the corners' half-width (where they do not yet join).
  const float half_width = 0.8f * corner_x;
  // Up and down from the seam, 13 mm or, for an identity with fuller lips, a lip's height and 6 mm.
  const float reach_y = std::max(0.013f, 0.5f * (rest_landmark(51) - rest_landmark(57)).norm() + 0.006f);
  auto in_mouth = [&](int v) {
    const V3 p = rest_.positions.col(v);
    return std::abs(p.x()) < half_width && std::abs(p.y() - mouth_y) < reach_y && p.z() < 0.05f;
  };
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(rest_.vertex_count()));
  for (const auto t : rest_.triangles.colwise())
    for (int k = 0; k < 3; ++k) {
      neighbours[t[k]].push_back(t[(k + 1) % 3]);
      neighbours[t[(k + 1) % 3]].push_back(t[k]);
    }
  std::vector<int> sheet(static_cast<std::size_t>(rest_.vertex_count()), 0);  // 1 upper lip, 2 lower lip
  auto flood = [&](int from, int label) {
    if (sheet[from] != 0 || !in_mouth(from)) return false;
    std::vector<int> stack{from};
    sheet[from] = label;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int u : neighbours[v])
        if (sheet[u] == 0 && in_mouth(u)) sheet[u] = label, stack.push_back(u);
    }
    return true;
  };
  // Seeded from the outer lip points' middles (iBUG 51 and 57), which lie well inside each sheet
  // at every subdivision level; the inner ones sit on the seam where the two sheets meet.
  const bool apart = flood(rest_.triangles(0, landmarks_[51].triangle), 1) &&
                     flood(rest_.triangles(0, landmarks_[57].triangle), 2);
  if (!apart) throw Error(ErrorKind::internal, "sim subject", "the head scan's lips are not two sheets");
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (sheet[i] == 0) continue;
    // Full sheet membership in the middle, the height rule again towards the corners, where the
    // lips join and the corners stretch.
    const float share = smoothstep((half_width - std::abs(rest_.positions(0, static_cast<Eigen::Index>(i)))) / 0.006f);
    w[i] += share * ((sheet[i] == 2 ? 1.f : 0.f) - w[i]);
  }
  return w;
}

std::vector<std::string> Subject::expressions() {
  std::vector<std::string> out;
  for (const auto& e : blend::base_faces()) out.emplace_back(e.name);
  for (const auto& e : blend::visemes()) out.emplace_back(e.name);
  return out;
}

// The steps of face(), over one face being built: its texture's size, and the skin casting and
// texel mapping every step draws with.
struct Subject::FaceSteps {
  const Subject& subject;
  FaceState& f;
  int tw, th;

  cv::Point2f to_texel(const SurfacePoint& s) const {
    const Eigen::Vector2f t = subject.uv(s);
    return cv::Point2f(t.x() * tw - 0.5f, t.y() * th - 0.5f);
  }
  std::vector<std::vector<cv::Point>> cast_line(const std::vector<cv::Point2d>& px, const std::vector<float>& profile,
                                                std::vector<SurfacePoint>* anchors, std::vector<std::vector<float>>* depths) const;
  cv::Mat draw_grooves(const std::vector<WrinkleGroup>& groups, double strength) const;
  void press_grooves(cv::Mat groove) const;
  void turn_mouth_floor(double jaw_deg, double strength) const;
  std::array<cv::Point2d, 6> lid_outline(int first, double aperture) const;
  void open_eye(const std::array<cv::Point2d, 6>& lid) const;
  void paint_eye(const std::vector<cv::Point>& texels, const cv::Point2d& centre) const;
  void compute_normals() const;
};

// A polyline cast densely onto the skin, in texels (points that miss the head are dropped), as
// runs, with the depth `profile` gives its points carried to every texel point (`depths`, one
// list per run): a run is cut where the line crosses a seam of the texture atlas (one reference
// pixel is ~1 texel on the face, so a jump of many texels is a seam), or the drawing would join
// texels of two islands with a line across unrelated skin.
std::vector<std::vector<cv::Point>> Subject::FaceSteps::cast_line(const std::vector<cv::Point2d>& px,
                                                                  const std::vector<float>& profile,
                                                                  std::vector<SurfacePoint>* anchors,
                                                                  std::vector<std::vector<float>>* depths) const {
  std::vector<std::vector<cv::Point>> runs(1);
  depths->assign(1, {});
  cv::Point2f previous(-1e9f, -1e9f);
  for (std::size_t i = 0; i + 1 < px.size(); ++i) {
    const int n = std::max(1, int(cv::norm(px[i + 1] - px[i])));
    for (int k = 0; k < n || (i + 2 == px.size() && k == n); ++k) {
      const double along = double(k) / n;
      const SurfacePoint s = subject.cast(px[i] + (px[i + 1] - px[i]) * along);
      if (s.triangle < 0) continue;
      // A polyline's points are its segments' starts and, on the last segment, its end: the
      // line drawn below runs through all of them, so the truth ends where the groove does.
      if (anchors && (k == 0 || k == n)) anchors->push_back(s);
      const cv::Point2f t = to_texel(s);
      if (cv::norm(t - previous) > 6 && !runs.back().empty()) runs.emplace_back(), depths->emplace_back();
      previous = t;
      runs.back().emplace_back(cvRound(t.x * 16), cvRound(t.y * 16));  // 4 fractional bits for cv::line
      depths->back().push_back(float(profile[i] + (profile[i + 1] - profile[i]) * along));
    }
  }
  std::vector<std::vector<cv::Point>> out;
  std::vector<std::vector<float>> out_depths;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (runs[r].size() == 1) {  // a lone point past a seam: a dot
      runs[r].push_back(runs[r].front());
      (*depths)[r].push_back((*depths)[r].front());
    }
    if (runs[r].empty()) continue;
    out.push_back(std::move(runs[r]));
    out_depths.push_back(std::move((*depths)[r]));
  }
  *depths = std::move(out_depths);
  return out;
}

// Wrinkles: the grooves' depth drawn in texture space (CV_32F), each line's depth following its
// stroke's taper, and their polylines recorded as the face's true wrinkles.
cv::Mat Subject::FaceSteps::draw_grooves(const std::vector<WrinkleGroup>& groups, double strength) const {
  cv::Mat groove(th, tw, CV_32F, cv::Scalar(0));
  for (const WrinkleGroup& group : groups) {
    const float depth = group.depth * static_cast<float>(strength);
    cv::Mat one(th, tw, CV_8U, cv::Scalar(0));
    for (const WrinkleStroke& stroke : wrinkle_strokes(group.name, subject.landmark_pixels_, kMmPx, subject.identity_)) {
      WrinklePolyline line{stroke.region, {}};
      std::vector<std::vector<float>> depths;
      const auto runs = cast_line(stroke.px, stroke.depth, &line.points, &depths);
      if (runs.empty()) continue;
      const bool even = std::all_of(stroke.depth.begin(), stroke.depth.end(), [](float d) { return d == 1.f; });
      if (even) cv::polylines(one, runs, false, cv::Scalar(255), 1, cv::LINE_AA, 4);  // identity 0's strokes
      for (std::size_t r = 0; r < runs.size() && !even; ++r)
        for (std::size_t k = 0; k + 1 < runs[r].size(); ++k)
          cv::line(one, runs[r][k], runs[r][k + 1], cv::Scalar(std::round(127.5 * (depths[r][k] + depths[r][k + 1]))), 1,
                   cv::LINE_AA, 4);
      f.wrinkles.push_back(std::move(line));
    }
    cv::Mat scaled;
    one.convertTo(scaled, CV_32F, depth / 255.0);
    groove = cv::max(groove, scaled);
  }
  return groove;
}

// The grooves darken the albedo and press the skin in.
void Subject::FaceSteps::press_grooves(cv::Mat groove) const {
  const double sigma = 1.1;  // texels: a groove ~1 mm wide on the face
  cv::GaussianBlur(groove, groove, cv::Size(), sigma);
  groove *= std::sqrt(2 * M_PI) * sigma;  // a blurred one-texel line peaks at the depth again
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) {
      const float g = std::min(1.f, groove.at<float>(y, x));
      if (g > 0) f.albedo.at<cv::Vec3f>(y, x) *= 1.f - 0.5f * g;
    }
  // Geometry: 0.45 mm deep at full depth, into the skin along the rest normal.
  const blend::Mesh& rest = subject.rest_;
  for (int i = 0; i < rest.vertex_count(); ++i) {
    const Eigen::Vector2f t = rest.uvs.col(i);
    const float gx = t.x() * tw - 0.5f, gy = t.y() * th - 0.5f;
    const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= tw || y0 + 1 >= th) continue;
    const float ax = gx - x0, ay = gy - y0;
    const float g = (groove.at<float>(y0, x0) * (1 - ax) + groove.at<float>(y0, x0 + 1) * ax) * (1 - ay) +
                    (groove.at<float>(y0 + 1, x0) * (1 - ax) + groove.at<float>(y0 + 1, x0 + 1) * ax) * ay;
    if (g > 0) f.positions.col(i) -= rest.normals.col(i) * (0.00045f * std::min(1.f, g));
  }
}

// The mouth's inside: the cavity behind the lips, its floor turning with the jaw.
void Subject::FaceSteps::turn_mouth_floor(double jaw_deg, double strength) const {
  f.mouth_positions = subject.mouth_.positions;
  if (jaw_deg == 0) return;
  const V3 pivot(0, 0, 0.085f);
  for (int i = 0; i < f.mouth_positions.cols(); ++i) {
    const float a = static_cast<float>(jaw_deg * strength * M_PI / 180.0) * subject.mouth_jaw_weight_[static_cast<std::size_t>(i)];
    f.mouth_positions.col(i) = pivot + Eigen::AngleAxisf(a, V3::UnitX()).toRotationMatrix() * (f.mouth_positions.col(i) - pivot);
  }
}

// The lid margins of the eye whose landmarks start at `first` (corners first and first+3, upper
// first+1, first+2, lower first+5, first+4, paired), in outline order: corner, upper 1, upper 2,
// corner, lower 2, lower 1. Each lid point's height above the corner line is scaled by the
// aperture; when nearly shut, an upper point and its lower partner also meet along the line, so
// the seam is one line. The face's lid landmarks move to the margins.
std::array<cv::Point2d, 6> Subject::FaceSteps::lid_outline(int first, double aperture) const {
  const auto& pixels = subject.landmark_pixels_;
  const cv::Point2d a = pixels[first], b = pixels[first + 3];
  const cv::Point2d d = b - a;
  auto on_line = [&](const cv::Point2d& p) { return a + d * ((p - a).dot(d) / d.dot(d)); };
  const double meet = std::min(1.0, aperture / 0.4);
  auto lid_point = [&](int index, int partner) {
    const cv::Point2d p = pixels[index];
    const cv::Point2d on = on_line(p), mid = 0.5 * (on + on_line(pixels[partner]));
    return mid + (on - mid) * meet + (p - on) * aperture;
  };
  const int upper[2] = {first + 1, first + 2}, lower[2] = {first + 5, first + 4};
  std::array<cv::Point2d, 6> lid;
  for (int j = 0; j < 2; ++j) {
    lid[1 + j] = lid_point(upper[j], lower[j]);
    lid[5 - j] = lid_point(lower[j], upper[j]);
  }
  lid[0] = a, lid[3] = b;
  for (int j = 0; j < 2; ++j) {
    for (const auto& [index, pixel] : {std::pair{upper[j], lid[1 + j]}, std::pair{lower[j], lid[5 - j]}}) {
      const SurfacePoint sp = subject.cast(pixel);
      if (sp.triangle >= 0) f.landmarks[index] = sp;
    }
  }
  return lid;
}

// An open eye between the lid margins: the skin inside the almond gives way to the eyeball.
void Subject::FaceSteps::open_eye(const std::array<cv::Point2d, 6>& lid) const {
  // Smooth the almond with a few points per side.
  std::vector<cv::Point2f> dense;
  for (int i = 0; i < 6; ++i)
    for (int s = 0; s < 6; ++s) dense.push_back(lid[i] + (lid[(i + 1) % 6] - lid[i]) * (s / 6.0));
  // Geometry: the eyeball 1 mm behind the lids' surface, reached within 0.6 mm of the margin
  // (the lid margin is about that thick).
  const cv::Rect2f box = cv::boundingRect(dense);
  for (int i = 0; i < f.positions.cols(); ++i) {
    const cv::Point2f& q = subject.reference_vertex_pixels_[static_cast<std::size_t>(i)];
    if (!box.contains(q)) continue;
    const double inside_px = cv::pointPolygonTest(dense, q, true);
    if (inside_px <= 0) continue;
    f.positions.col(i) += subject.rest_.normals.col(i) * (-0.001f * smoothstep(float(inside_px / (0.6 * kMmPx))));
  }
  std::vector<cv::Point> texels;
  for (const auto& p : dense) {
    const SurfacePoint sp = subject.cast(p);
    if (sp.triangle < 0) continue;
    const cv::Point2f t = to_texel(sp);
    texels.emplace_back(cvRound(t.x * 16), cvRound(t.y * 16));
  }
  if (texels.size() < 3) return;
  paint_eye(texels, 0.5 * (lid[0] + lid[3]) + cv::Point2d(0, 0.3 * kMmPx));
}

// The eyeball's colours inside the almond `texels`: sclera, an iris and a pupil about `centre`.
void Subject::FaceSteps::paint_eye(const std::vector<cv::Point>& texels, const cv::Point2d& centre) const {
  cv::Mat eye(th, tw, CV_8U, cv::Scalar(0)), iris(th, tw, CV_8U, cv::Scalar(0)), pupil(th, tw, CV_8U, cv::Scalar(0));
  cv::fillPoly(eye, std::vector<std::vector<cv::Point>>{texels}, cv::Scalar(255), cv::LINE_AA, 4);
  for (auto [mask, radius] : {std::pair{&iris, 5.8 * kMmPx}, std::pair{&pupil, 2.0 * kMmPx}}) {
    std::vector<cv::Point> circle;
    for (int s = 0; s < 32; ++s) {
      const SurfacePoint sp = subject.cast(centre + cv::Point2d(std::cos(s * M_PI / 16), std::sin(s * M_PI / 16)) * radius);
      if (sp.triangle < 0) continue;
      const cv::Point2f t = to_texel(sp);
      circle.emplace_back(cvRound(t.x * 16), cvRound(t.y * 16));
    }
    if (circle.size() > 3) cv::fillPoly(*mask, std::vector<std::vector<cv::Point>>{circle}, cv::Scalar(255), cv::LINE_AA, 4);
  }
  const cv::Rect tbox = cv::boundingRect(texels);
  const cv::Rect area = cv::Rect(tbox.x / 16 - 2, tbox.y / 16 - 2, tbox.width / 16 + 5, tbox.height / 16 + 5) &
                        cv::Rect(0, 0, tw, th);
  for (int y = area.y; y < area.y + area.height; ++y)
    for (int x = area.x; x < area.x + area.width; ++x) {
      const float e = eye.at<std::uint8_t>(y, x) / 255.f;
      if (e <= 0) continue;
      const float ir = iris.at<std::uint8_t>(y, x) / 255.f, pu = pupil.at<std::uint8_t>(y, x) / 255.f;
      cv::Vec3f c = cv::Vec3f(0.50f, 0.55f, 0.60f);                 // sclera
      c = c * (1 - ir) + cv::Vec3f(0.035f, 0.07f, 0.09f) * ir;      // hazel iris
      c = c * (1 - pu) + cv::Vec3f(0.005f, 0.005f, 0.005f) * pu;    // pupil
      cv::Vec3f& dst = f.albedo.at<cv::Vec3f>(y, x);
      dst = dst * (1 - e) + c * e;
    }
}

void Subject::FaceSteps::compute_normals() const {
  blend::compute_normals(f.positions, subject.rest_.triangles, &f.normals);
}

FaceState Subject::face(const std::string& expression, double strength) const {
  if (!blend::find_expression(expression) && expression.rfind("viseme_", 0) != 0)
    throw Error(ErrorKind::usage, expression, "not a canonical expression name");
  const ExpressionDef def = definition(expression);
  FaceState f;
  f.expression = expression;
  f.eye_openness = 1.0 + (def.eye_openness - 1.0) * strength;
  f.positions = displaced(def.moves, def.jaw_deg, strength);
  f.albedo = albedo_.clone();
  const FaceSteps steps{*this, f, albedo_.cols, albedo_.rows};
  const cv::Mat groove = steps.draw_grooves(def.wrinkles, strength);
  if (!f.wrinkles.empty()) steps.press_grooves(groove);
  steps.turn_mouth_floor(def.jaw_deg, strength);

  // Eyes. The scan's lids are closed: its surface there is the closed lids over the eyeballs. An
  // open eye is an almond between the lid margins, its size scaled by openness about the line
  // joining the corners; inside it the skin gives way to the eyeball, which lies ~1 mm behind the
  // closed lids' surface, and shows sclera, iris and pupil. Closing (openness -> 0) brings both
  // margins to the seam, the almond vanishes and the lids' own skin and geometry are left.
  // A blink is eyes_close at a strength between 0 and 1.
  f.landmarks = landmarks_;
  const double aperture = std::min(f.eye_openness, 1.4) * 0.8;
  for (const int first : {36, 42}) {
    const std::array<cv::Point2d, 6> lid = steps.lid_outline(first, aperture);
    if (f.eye_openness > 0.05) steps.open_eye(lid);
  }
  steps.compute_normals();
  return f;
}

Surface Subject::surface(const FaceState& f, const Rigid3d& rig_from_head) const {
  // The mouth's inside after the skin: skin triangle and vertex indices stay those of the rest
  // mesh (landmarks and wrinkles address them).
  Eigen::Matrix3Xf mouth_normals;
  blend::compute_normals(f.mouth_positions, mouth_.triangles, &mouth_normals);
  const Eigen::Index skin_vertices = f.positions.cols(), vertices = skin_vertices + f.mouth_positions.cols();
  Surface s;
  blend::Mesh& m = s.mesh;
  Eigen::Matrix3Xf head(3, vertices);
  head << f.positions, f.mouth_positions;
  m.positions = to_frame(rig_from_head, head);
  head << f.normals, mouth_normals;
  const Eigen::Matrix3f r = rig_from_head.rotation.toRotationMatrix().cast<float>();
  m.normals.resize(3, vertices);
  for (Eigen::Index i = 0; i < vertices; ++i) m.normals.col(i) = r * head.col(i);
  m.uvs.resize(2, vertices);
  m.uvs << rest_.uvs, mouth_.uvs;
  m.triangles.resize(3, rest_.triangle_count() + mouth_.triangle_count());
  m.triangles << rest_.triangles, (mouth_.triangles.array() + static_cast<int>(skin_vertices)).matrix();
  s.albedo = f.albedo;
  s.skin = true;
  if (skin_tone_.type != kScanSkin) {
    s.spread_scale = skin_tone_.spread_scale;
    s.surface_reflectance = kSkinSurfaceReflectance;
  }
  return s;
}

Rigid3d default_head_pose(double distance_m) { return Rigid3d(Eigen::Quaterniond::Identity(), {0, 0, distance_m}); }

}  // namespace facecap::sim
