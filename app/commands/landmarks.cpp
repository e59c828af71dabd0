// facecap landmarks --photo FILE [--landmarks FILE] [--out FILE.json|.pts] [--draw FILE.png]: the 68
// iBUG landmarks of one photo, by the detector (fusion/landmarks.h), with an operator's landmark
// file overriding it point by point (docs/formats.md, "Landmark files").
#include <filesystem>
#include <memory>
#include <sstream>

#include "../cli.h"
#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/fusion/landmark_drawing.h"
#include "facecap/fusion/ibug68.h"
#include "facecap/fusion/landmark_files.h"
#include "facecap/fusion/landmarks.h"

namespace facecap::app {
namespace {
namespace fs = std::filesystem;

struct LandmarksArgs {
  std::string photo, landmarks, out, draw;
};

// Flags are checked before the photo is read or the network loaded.
void check_flags(const LandmarksArgs& a) {
  if (!a.out.empty() && !fusion::is_landmark_file_path(a.out))
    throw Error(ErrorKind::usage, "--out", "'" + a.out + "' must end in .json or .pts");
  if (!a.landmarks.empty() && !fusion::is_landmark_file_path(a.landmarks))
    throw Error(ErrorKind::usage, "--landmarks", "'" + a.landmarks + "' must end in .json or .pts");
  if (!a.draw.empty() && fs::path(a.draw).extension() != ".png")
    throw Error(ErrorKind::usage, "--draw", "'" + a.draw + "' must end in .png");
}

nlohmann::json result_json(const LandmarksArgs& a, const fusion::FaceLandmarks& f) {
  nlohmann::json j = {{"photo", a.photo}, {"points", nlohmann::json::array()}, {"sources", nlohmann::json::array()}};
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    j["points"].push_back({f.points[i].x, f.points[i].y});
    j["sources"].push_back(std::string(fusion::to_string(f.sources[i])));
  }
  j["face_box"] = f.face_box ? nlohmann::json::array({f.face_box->x, f.face_box->y, f.face_box->width, f.face_box->height})
                             : nlohmann::json();
  j["landmarks"] = a.landmarks.empty() ? nlohmann::json() : nlohmann::json(a.landmarks);
  j["out"] = a.out.empty() ? nlohmann::json() : nlohmann::json(a.out);
  j["draw"] = a.draw.empty() ? nlohmann::json() : nlohmann::json(a.draw);
  return j;
}

std::string human_text(const LandmarksArgs& a, const fusion::FaceLandmarks& f) {
  int from_file = 0;
  for (fusion::LandmarkSource s : f.sources) from_file += s == fusion::LandmarkSource::operator_file;
  std::ostringstream out;
  out << a.photo << ": 68 landmarks, " << 68 - from_file << " from the detector";
  if (!a.landmarks.empty()) out << ", " << from_file << " from " << a.landmarks;
  if (f.face_box) out << "; face box " << f.face_box->width << "x" << f.face_box->height << " px at (" << f.face_box->x
                      << ", " << f.face_box->y << ")";
  out << "\n";
  if (!a.out.empty()) out << "wrote " << a.out << "\n";
  if (!a.draw.empty()) out << "wrote " << a.draw << "\n";
  if (a.out.empty())
    for (std::size_t i = 0; i < f.points.size(); ++i)
      out << "  " << i + 1 << " " << f.points[i].x << " " << f.points[i].y << " " << fusion::to_string(f.sources[i]) << "\n";
  return out.str();
}

CommandResult run_landmarks(const LandmarksArgs& a) {
  check_flags(a);
  const cv::Mat photo = read_image(a.photo);
  const fusion::LandmarkOverrides overrides =
      a.landmarks.empty() ? fusion::LandmarkOverrides(fusion::kIbugPoints) : fusion::read_landmark_file(a.landmarks);
  // An operator's file with every point needs neither the network nor the cascade.
  const std::optional<fusion::FaceLandmarks> given = fusion::all_from_operator(overrides);
  const fusion::FaceLandmarks found =
      given ? *given : fusion::LandmarkDetector::load_default().detect(photo, a.photo, overrides);
  if (!a.out.empty()) {
    fusion::LandmarkFileExtras extras;
    for (fusion::LandmarkSource s : found.sources) extras.sources.emplace_back(fusion::to_string(s));
    extras.face_box = found.face_box;
    fusion::write_landmark_file(a.out, fusion::LandmarkOverrides(found.points.begin(), found.points.end()), extras);
  }
  if (!a.draw.empty()) write_image(a.draw, fusion::draw_landmarks(photo, found));
  return {result_json(a, found), human_text(a, found), std::nullopt};
}

}  // namespace

void add_landmarks_command(CLI::App& root, Context& ctx) {
  auto args = std::make_shared<LandmarksArgs>();
  CLI::App* cmd = root.add_subcommand("landmarks", "find the 68 iBUG landmarks of a photo, with an operator's corrections");
  cmd->footer(
      "The detector: OpenCV's face cascade, then the 68-point landmark network of face-api (fetched by\n"
      "scripts/setup.sh) on the face and its mirror image. A landmark file (--landmarks: iBUG .pts,\n"
      "1-based, or facecap-landmarks2d JSON, whose null points are left to the detector) overrides it point by\n"
      "point. Pixels: the top-left pixel's centre is (0, 0). A photo with no face found exits 3: give its\n"
      "landmarks in a file. Formats: docs/formats.md, \"Landmark files\".");
  cmd->add_option("--photo", args->photo, "the photo (PNG, JPEG, PPM; grey or colour, 8 or 16 bit)")->required();
  cmd->add_option("--landmarks", args->landmarks, "an operator's landmark file (.pts or .json) overriding the detector");
  cmd->add_option("--out", args->out, "write the landmarks to this .json (facecap-landmarks2d) or .pts file");
  cmd->add_option("--draw", args->draw, "write a picture of the photo with its landmarks (.png)");
  cmd->callback([&ctx, args] { ctx.action = [&ctx, args] { return ctx.finish(run_landmarks(*args)); }; });
}

}  // namespace facecap::app
