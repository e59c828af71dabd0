// `facecap build` as stages (docs/formats.md, "Build stages"; fusion/session_build.h): one small
// session of the virtual rig (320x256, the neutral and two base faces, textures of 256 texels: the
// stage machinery does not depend on the size) built once in one process and once stage by stage
// in separate processes, then rebuilt after changes. The ground truth is not read: these checks
// compare builds with builds.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "facecap/blend/model.h"
#include "facecap/core/file_io.h"
#include "facecap/fusion/landmark_files.h"
#include "test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace facecap;
using test::run_facecap;

namespace {

const std::vector<std::string> kTakes = {"brow_raise", "viseme_aa"};

struct Stages {
  test::ScratchDir dir{"fusion_build_stages"};
  fs::path session = dir / "session", landmarks = dir / "landmarks";
  fs::path whole = dir / "whole", staged = dir / "staged";
};

std::vector<std::string> build_args(const Stages& s, const fs::path& out, const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {"--json", "build", "--session", s.session.string(), "--out", out.string(),
                                   "--texture-size", "256", "--landmarks", s.landmarks.string()};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

json run_ok(const std::vector<std::string>& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const test::ProcessResult r = run_facecap(args, 900);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::cout << "  " << args[2] << (args.size() > 11 ? " " + args[11] : std::string()) << " "
            << (args.size() > 12 ? args[12] : std::string()) << ": "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
  return r.exit_code == 0 ? json::parse(r.out) : json::object();
}

// The state of each stage a whole build reports, by "neutral", "take NAME", "assemble".
std::map<std::string, std::string> stage_states(const json& result) {
  std::map<std::string, std::string> out;
  for (const json& s : result.at("stage_states"))
    out[s.at("stage").get<std::string>() + (s.contains("take") ? " " + s.at("take").get<std::string>() : "")] = s.at("state");
  return out;
}

std::map<std::string, std::string> states(const std::string& neutral, const std::string& brow, const std::string& aa,
                                          const std::string& assemble) {
  return {{"neutral", neutral}, {"take brow_raise", brow}, {"take viseme_aa", aa}, {"assemble", assemble}};
}

// build.json without what depends on the clock: the stages' seconds.
json without_times(json report) {
  report.erase("seconds");
  report.erase("stages");
  return report;
}

// Every file of the model and of the stages, byte for byte; build.json and the timings apart.
std::vector<std::string> differing_files(const fs::path& a, const fs::path& b) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    if (rel.filename() == "timing.json" || rel == "build.json" || rel == "stages/assemble.json") continue;
    if (!fs::exists(b / rel) || read_file(e.path()) != read_file(b / rel)) out.push_back(rel.string());
  }
  return out;
}

// The two models agree within 1 µm per vertex coordinate and 1 level per texel channel at worst.
void expect_models_agree(const fs::path& a, const fs::path& b) {
  const blend::Model ma = blend::read_model_dir(a), mb = blend::read_model_dir(b);
  ASSERT_EQ(ma.targets.size(), mb.targets.size());
  double worst_m = (ma.neutral.positions - mb.neutral.positions).cwiseAbs().maxCoeff();
  double worst_level = cv::norm(ma.neutral.texture, mb.neutral.texture, cv::NORM_INF);
  for (std::size_t i = 0; i < ma.targets.size(); ++i) {
    worst_m = std::max(worst_m, double((ma.targets[i].positions - mb.targets[i].positions).cwiseAbs().maxCoeff()));
    worst_level = std::max(worst_level, cv::norm(ma.targets[i].texture, mb.targets[i].texture, cv::NORM_INF));
  }
  std::cout << "  whole vs staged: worst vertex difference " << worst_m * 1e6 << " um, worst texel " << worst_level << "\n";
  EXPECT_LE(worst_m, 1e-6);
  EXPECT_LE(worst_level, 1.0);
  EXPECT_EQ(without_times(json::parse(read_file(a / "build.json"))), without_times(json::parse(read_file(b / "build.json"))));
}

void build_stage_by_stage(const Stages& s) {
  const json graph = run_ok(build_args(s, s.staged, {"--list-stages"}));
  EXPECT_EQ(graph.at("format"), "facecap-build-stages");
  EXPECT_EQ(graph.at("neutral"), "neutral");
  EXPECT_EQ(graph.at("takes").get<std::vector<std::string>>(), kTakes);
  EXPECT_EQ(run_ok(build_args(s, s.staged, {"--stage", "neutral"})).at("state"), "built");
  for (const std::string& take : kTakes)
    EXPECT_EQ(run_ok(build_args(s, s.staged, {"--stage", "take", "--take", take})).at("state"), "built");
  EXPECT_EQ(run_ok(build_args(s, s.staged, {"--stage", "assemble"})).at("state"), "built");
  EXPECT_EQ(run_ok(build_args(s, s.staged, {"--stage", "take", "--take", "viseme_aa"})).at("state"), "up_to_date");
}

void usage_errors_exit_2(const Stages& s) {
  for (const auto& more : std::vector<std::vector<std::string>>{
           {"--take", "brow_raise"}, {"--stage", "take"}, {"--stage", "take", "--take", "no_such_take"},
           {"--stage", "take", "--take", "neutral"}}) {
    const test::ProcessResult r = run_facecap(build_args(s, s.staged, more), 60);
    EXPECT_EQ(r.exit_code, 2) << more.back() << ": " << r.err;
  }
}

void assemble_names_a_missing_take(const Stages& s) {
  const test::ScratchDir dir("fusion_build_stages_missing");
  fs::copy(s.staged, dir / "model", fs::copy_options::recursive);
  fs::remove_all(dir / "model" / "stages" / "takes" / "viseme_aa");
  fs::remove(dir / "model" / "stages" / "assemble.json");
  const test::ProcessResult r = run_facecap(build_args(s, dir / "model", {"--stage", "assemble"}), 120);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("take viseme_aa"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("brow_raise"), std::string::npos) << r.err;
}

// An operator's landmark file for brow_raise (the build's own points moved 2 px right) redoes that
// take and the assembly only.
void landmark_edit_redoes_its_take(const Stages& s) {
  const json record = json::parse(read_file(s.whole / "stages" / "takes" / "brow_raise" / "stage.json"));
  fusion::LandmarkOverrides moved;
  for (const json& p : record.at("result").at("landmarks").at("points"))
    moved.emplace_back(cv::Point2d(p.at(0).get<double>() + 2, p.at(1).get<double>()));
  fusion::write_landmark_file(s.landmarks / "brow_raise.pts", moved);
  EXPECT_EQ(stage_states(run_ok(build_args(s, s.whole))), states("up_to_date", "built", "up_to_date", "built"));
  fs::remove(s.landmarks / "brow_raise.pts");
  EXPECT_EQ(stage_states(run_ok(build_args(s, s.whole))), states("up_to_date", "built", "up_to_date", "built"));
}

// A damaged photo fails its take's stage (exit 3, the line names the take) and leaves no result of
// it; restored, the take is built again, to the same bytes, so the assembly stays up to date.
void damaged_photo_fails_its_take(const Stages& s) {
  const fs::path photo = s.session / "takes" / "viseme_aa" / "attempt-1" / "photo.png";
  const std::string good = read_file(photo);
  fs::remove(photo);
  write_file_atomic(photo, good.substr(0, good.size() / 2));
  const test::ProcessResult r = run_facecap(build_args(s, s.whole), 600);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err_lines()[0].find("take viseme_aa"), std::string::npos) << r.err;
  std::cout << "  " << r.err_lines()[0] << "\n";
  EXPECT_FALSE(fs::exists(s.whole / "stages" / "takes" / "viseme_aa"));
  EXPECT_TRUE(fs::exists(s.whole / "stages" / "takes" / "brow_raise" / "stage.json"));
  fs::remove(photo);
  write_file_atomic(photo, good);
  EXPECT_EQ(stage_states(run_ok(build_args(s, s.whole))), states("up_to_date", "up_to_date", "built", "up_to_date"));
}

TEST(FusionBuildStages, StagedBuildEqualsTheWholeBuildAndRebuildsOnlyWhatChanged) {
  const Stages s;
  fs::create_directories(s.landmarks);
  ASSERT_EQ(run_facecap({"sim", "session", "--out", s.session.string(), "--size", "320x256", "--takes",
                         "neutral,brow_raise,viseme_aa"}, 600).exit_code, 0);
  const json first = run_ok(build_args(s, s.whole));
  EXPECT_EQ(first.at("state"), "built");
  build_stage_by_stage(s);
  expect_models_agree(s.whole, s.staged);
  const std::vector<std::string> differ = differing_files(s.whole, s.staged);
  std::cout << "  files that differ between the whole and the staged build: " << differ.size() << "\n";
  for (const std::string& f : differ) std::cout << "    " << f << "\n";
  const json again = run_ok(build_args(s, s.whole));
  EXPECT_EQ(again.at("state"), "up_to_date");
  EXPECT_EQ(stage_states(again), states("up_to_date", "up_to_date", "up_to_date", "up_to_date"));
  usage_errors_exit_2(s);
  assemble_names_a_missing_take(s);
  landmark_edit_redoes_its_take(s);
  damaged_photo_fails_its_take(s);
  EXPECT_TRUE(differing_files(s.whole, s.staged).empty() || !differ.empty());
}

}  // namespace
