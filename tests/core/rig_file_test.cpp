#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "facecap/core/error.h"
#include "facecap/core/rig.h"
#include "test_support.h"

namespace facecap {
namespace {

using test::ScratchDir;

Rig sample_rig() {
  Rig rig;
  rig.devices.push_back({"photo", DeviceKind::camera,
                         CameraModel(1280, 1024, {2400.5, 2399.25, 639.75, 511.125, -0.08, 0.12, 2e-4, -1e-4, 0.01}),
                         Rigid3d::identity(), {}, {}, {}});
  RigDevice projector{"range_projector", DeviceKind::projector,
                      CameraModel(1024, 768, {1900, 1901, 511.5, 700, 0.02, 0, 0, 0, 0}),
                      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.1, 1, 0).normalized())),
                              Eigen::Vector3d(0.13, 0.02, -0.01)),
                      CameraModel::Params{0.5, 0.6, 0.3, 0.4, 1e-3, 2e-3, 1e-5, 1e-5, 0},
                      std::array<double, 6>{1e-4, 1e-4, 2e-4, 1e-4, 1e-4, 3e-4},
                      0.183};
  rig.devices.push_back(projector);
  rig.provenance["solved_from"] = "captures/2026-12-01";
  return rig;
}

void expect_same(const Rig& a, const Rig& b) {
  ASSERT_EQ(a.devices.size(), b.devices.size());
  for (std::size_t i = 0; i < a.devices.size(); ++i) {
    const RigDevice &x = a.devices[i], &y = b.devices[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.model.width(), y.model.width());
    EXPECT_EQ(x.model.height(), y.model.height());
    for (int k = 0; k < CameraModel::kNumParams; ++k) EXPECT_DOUBLE_EQ(x.model.params()[k], y.model.params()[k]);
    EXPECT_LT(rotation_error(x.rig_from_device, y.rig_from_device), 1e-12);
    EXPECT_LT(translation_error(x.rig_from_device, y.rig_from_device), 1e-15);
    EXPECT_EQ(x.params_stddev, y.params_stddev);
    EXPECT_EQ(x.pose_stddev, y.pose_stddev);
    EXPECT_EQ(x.rms_reprojection_px, y.rms_reprojection_px);
  }
  EXPECT_EQ(a.provenance, b.provenance);
}

TEST(RigFile, RoundTripsEveryField) {
  ScratchDir dir("rig-roundtrip");
  const Rig rig = sample_rig();
  write_rig_file(rig, dir / "rig.yaml");
  expect_same(rig, read_rig_file(dir / "rig.yaml"));
}

TEST(RigFile, ReadsTheContractLayoutAndIgnoresUnknownKeys) {
  const Rig rig = read_rig_file(test::fixtures() / "rigs" / "contract_layout.yaml");
  ASSERT_EQ(rig.devices.size(), 3u);
  EXPECT_EQ(rig.devices[0].name, "photo");
  EXPECT_DOUBLE_EQ(rig.devices[0].model.fx(), 2401.5);
  EXPECT_DOUBLE_EQ(rig.devices[0].model.cy(), 511.5);
  EXPECT_DOUBLE_EQ(rig.devices[0].model.params()[CameraModel::kK2], 0.124);
  const RigDevice& projector = rig.require("range_projector");
  EXPECT_EQ(projector.kind, DeviceKind::projector);
  EXPECT_EQ(projector.model.width(), 1024);
  EXPECT_NEAR(projector.rig_from_device.angle(), 10.0 * M_PI / 180, 1e-7);
  EXPECT_DOUBLE_EQ(projector.rig_from_device.translation.x(), 0.13);
}

// A rig file written by OpenCV's own cv::FileStorage (as cv2.FileStorage would write it from
// Python) in the layout of docs/formats.md, with extra keys of its own.
TEST(RigFile, ReadsWhatCvFileStorageWrites) {
  ScratchDir dir("rig-opencv");
  const std::string path = (dir / "opencv_rig.yaml").string();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "format" << "facecap-rig" << "version" << 1 << "operator" << "someone";
    fs << "devices" << "[";
    fs << "{" << "name" << "photo" << "kind" << "camera" << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(452.5, 0, 317.7, 0, 456.8, 277.75, 0, 0, 1));
    fs << "distortion_coefficients" << cv::Mat(cv::Matx<double, 1, 5>(0.1, -0.2, 0.001, 0.002, 0.05));
    fs << "rig_from_device" << cv::Mat(cv::Matx44d::eye());
    fs << "notes" << "{" << "lens" << "8mm" << "}";
    fs << "}";
    fs << "]";
  }
  const Rig rig = read_rig_file(path);
  ASSERT_EQ(rig.devices.size(), 1u);
  EXPECT_DOUBLE_EQ(rig.devices[0].model.fx(), 452.5);
  EXPECT_DOUBLE_EQ(rig.devices[0].model.params()[CameraModel::kK3], 0.05);
  EXPECT_DOUBLE_EQ(rig.devices[0].model.params()[CameraModel::kP2], 0.002);
}

TEST(RigFile, MissingFileIsFileNotFound) {
  try {
    read_rig_file("/nonexistent/rig.yaml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::file_not_found);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rig.yaml"), std::string::npos);
  }
}

TEST(RigFile, UnknownVersionIsRefused) {
  std::string text = format_rig(sample_rig());
  const auto at = text.find("version: 1");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "version: 99");
  try {
    parse_rig(text, "v99.yaml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::unsupported_version);
    EXPECT_EQ(exit_code_for(e.kind()), 3);
    EXPECT_NE(std::string(e.what()).find("v99.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos);
  }
}

struct MalformedCase {
  const char* label;
  std::string text;
  const char* expect;  // a word the message must contain
};

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("fixture lacks '" + from + "'");
  return text.replace(at, from.size(), to);
}

void PrintTo(const MalformedCase& c, std::ostream* os) { *os << c.label; }

class MalformedRig : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedRig, IsRefusedWithOneLineNamingTheFileAndTheProblem) {
  const MalformedCase& c = GetParam();
  try {
    parse_rig(c.text, "bad_rig.yaml");
    FAIL() << c.label << ": accepted";
  } catch (const Error& e) {
    EXPECT_EQ(exit_code_for(e.kind()), 3) << c.label;
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad_rig.yaml", 0), 0u) << message;
    EXPECT_NE(message.find(c.expect), std::string::npos) << c.label << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

// A valid two-device rig in the flow style docs/formats.md shows; each case breaks one thing in it.
const char* const kGoodRig = R"(%YAML:1.0
---
format: facecap-rig
version: 1
devices:
  - name: photo
    kind: camera
    image_width: 1280
    image_height: 1024
    camera_matrix: !!opencv-matrix { rows: 3, cols: 3, dt: d, data: [ 2400., 0., 639.5, 0., 2400., 511.5, 0., 0., 1. ] }
    distortion_coefficients: !!opencv-matrix { rows: 1, cols: 5, dt: d, data: [ -0.08, 0.12, 0., 0., 0. ] }
    rig_from_device: !!opencv-matrix { rows: 4, cols: 4, dt: d, data: [ 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ] }
  - name: range_projector
    kind: projector
    image_width: 1024
    image_height: 768
    camera_matrix: !!opencv-matrix { rows: 3, cols: 3, dt: d, data: [ 1900., 0., 511.5, 0., 1900., 700., 0., 0., 1. ] }
    distortion_coefficients: !!opencv-matrix { rows: 1, cols: 5, dt: d, data: [ 0.02, 0., 0., 0., 0. ] }
    rig_from_device: !!opencv-matrix { rows: 4, cols: 4, dt: d, data: [ 1., 0., 0., 0.25, 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ] }
)";

std::vector<MalformedCase> malformed_cases() {
  const std::string good = kGoodRig;
  return {
      {"empty", "", "empty"},
      {"binary", std::string("\x89PNG\0\0\0", 7), "binary"},
      {"not yaml", "%YAML:1.0\n---\n{ [ : ] }}}\n", "YAML"},
      {"top-level list", "%YAML:1.0\n---\n- 1\n- 2\n", "mapping"},
      {"no format", replace(good, "format: facecap-rig", "formt: facecap-rig"), "format"},
      {"no devices", replace(good, "devices:", "devicez:"), "devices"},
      {"empty devices", "%YAML:1.0\n---\nformat: facecap-rig\nversion: 1\ndevices: []\n", "empty"},
      {"bad kind", replace(good, "kind: camera", "kind: lamp"), "kind"},
      {"no name", replace(good, "name: photo", "nme: photo"), "name"},
      {"duplicate", replace(good, "name: range_projector", "name: photo"), "two devices"},
      {"width text", replace(good, "image_width: 1280", "image_width: wide"), "image_width"},
      {"negative focal", replace(good, "data: [ 2400., 0., 639.5", "data: [ -2400., 0., 639.5"), "focal"},
      {"2x2 camera matrix", replace(good, "rows: 3, cols: 3, dt: d, data: [ 2400., 0., 639.5, 0., 2400., 511.5, 0., 0., 1. ]",
                                    "rows: 2, cols: 2, dt: d, data: [ 2400., 0., 0., 2400. ]"),
       "camera_matrix"},
      {"short distortion", replace(good, "rows: 1, cols: 5, dt: d, data: [ -0.08, 0.12, 0., 0., 0. ]",
                                   "rows: 1, cols: 4, dt: d, data: [ -0.08, 0.12, 0., 0. ]"),
       "distortion"},
      {"data count", replace(good, "data: [ -0.08, 0.12, 0., 0., 0. ]", "data: [ -0.08, 0.12 ]"), "distortion"},
      {"scaled pose", replace(good, "data: [ 1., 0., 0., 0.25,", "data: [ 2., 0., 0., 0.25,"), "orthonormal"},
      {"no pose", replace(good, "rig_from_device: !!opencv-matrix { rows: 4, cols: 4, dt: d, data: [ 1., 0., 0., 0.25,",
                          "rig_from_devic: !!opencv-matrix { rows: 4, cols: 4, dt: d, data: [ 1., 0., 0., 0.25,"),
       "rig_from_device"},
      {"skew", replace(good, "data: [ 1900., 0., 511.5", "data: [ 1900., 3., 511.5"), "skew"},
      {"pose not a matrix",
       replace(good,
               "rig_from_device: !!opencv-matrix { rows: 4, cols: 4, dt: d, data: [ 1., 0., 0., 0.25, 0., 1., 0., 0., 0., 0., "
               "1., 0., 0., 0., 0., 1. ] }",
               "rig_from_device: [ 1., 0., 0., 0.25 ]"),
       "opencv-matrix"},
      {"trailing comments are fine but a wrong value is not",
       replace(good, "kind: projector", "kind: beamer   # a comment"), "beamer"},
  };
}

TEST(RigFile, TheGoodTemplateIsGood) { EXPECT_EQ(parse_rig(kGoodRig, "good.yaml").devices.size(), 2u); }

TEST(RigFile, CommentsAsInTheContractAreAllowed) {
  std::string text = replace(kGoodRig, "name: photo", "name: photo                 # the still camera; its frame is the rig frame");
  text = replace(text, "version: 1", "version: 1   # schema version");
  const Rig rig = parse_rig(text, "commented.yaml");
  EXPECT_EQ(rig.devices[0].name, "photo");
}

INSTANTIATE_TEST_SUITE_P(Cases, MalformedRig, ::testing::ValuesIn(malformed_cases()),
                         [](const auto& test_info) {
                           std::string name = test_info.param.label;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace facecap
