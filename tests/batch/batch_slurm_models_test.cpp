// Three virtual-rig sessions (the quick plan's takes at 320x256) built by `facecap batch` on a
// real single-node Slurm cluster and by `--local --jobs 2` equal what `facecap build` writes for
// each in one process: the same files; vertices within 1 µm and texture levels within 1 where a
// file is not byte-equal. Measured: 25 of 27 files byte-equal, all but rig.yaml (the rig solved
// from the calibration captures differs in its last digits between processes) and model.json
// (which holds the rig file's checksum); for seed 2 the take mouth_open_wide moved by more than
// 1 µm in 2 of 4 runs through Slurm and 3 of 4 with --local: this test fails today (docs/accuracy.md, "Batch builds"). Heavy: it renders three sessions
// and builds each three times (minutes); batch_slurm_test covers the same batch code on a
// stand-in of the stages under the sanitizers.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "facecap/core/file_io.h"
#include "slurm_cluster_fixture.h"
#include "test_support.h"

namespace facecap::batch {
namespace {
namespace fs = std::filesystem;

const std::vector<std::string> kSessions{"vr1", "vr2", "vr3"};

// Every file under `root`, relative. The build's report and the stages' records name the folders
// and times of the run, so they differ between two runs by design; the model's files are compared.
std::set<std::string> model_files(const fs::path& root) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), root).string();
    if (rel == "build.json" || rel.rfind("stages/", 0) == 0) continue;
    out.insert(rel);
  }
  return out;
}

std::vector<double> obj_vertices(const fs::path& file) {
  std::istringstream in(read_file(file));
  std::vector<double> v;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream l(line.substr(2));
    for (double x; l >> x;) v.push_back(x);
  }
  return v;
}

// The rig solved from a session's calibration captures differs between two processes beyond its
// last digits (measured: more than 1e-6 relative + 1e-9 in some parameter, which is still to be
// pinned down): rig.yaml's numbers are compared to 1e-6 relative plus 1e-9 (SI units: a nanometre, a
// nanoradian; parameters near zero), far finer than a calibration means,
// and model.json without the rig file's checksum that follows from them.
bool same_numbers(const std::string& a, const std::string& b) {
  const auto tokens = [](std::string text) {
    for (char& c : text)
      if (c == ',' || c == '[' || c == ']') c = ' ';
    std::istringstream in(text);
    std::vector<std::string> out;
    for (std::string t; in >> t;) out.push_back(t);
    return out;
  };
  const auto ta = tokens(a), tb = tokens(b);
  if (ta.size() != tb.size()) return false;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    if (ta[i] == tb[i]) continue;
    char* end_a = nullptr;
    char* end_b = nullptr;
    const double x = std::strtod(ta[i].c_str(), &end_a), y = std::strtod(tb[i].c_str(), &end_b);
    if (*end_a != '\0' || *end_b != '\0' || std::abs(x - y) > 1e-6 * std::max(std::abs(x), std::abs(y)) + 1e-9) return false;
  }
  return true;
}

void drop_rig_checksums(nlohmann::json& doc) {
  if (!doc.is_object() && !doc.is_array()) return;
  if (doc.is_object() && doc.contains("rig") && doc["rig"].is_object()) doc["rig"].erase("sha256");
  for (auto& child : doc) drop_rig_checksums(child);
}

// Why two versions of a model file are not the same, or empty when they are (byte-equal, or within
// the tolerances above).
std::string difference(const fs::path& a, const fs::path& b, bool& byte_equal) {
  const std::string x = read_file(a), y = read_file(b);
  byte_equal = x == y;
  if (byte_equal) return "";
  if (a.filename() == "rig.yaml") return same_numbers(x, y) ? "" : "the rig differs by more than 1e-6 relative + 1e-9";
  if (a.filename() == "model.json") {
    auto ja = nlohmann::json::parse(x), jb = nlohmann::json::parse(y);
    drop_rig_checksums(ja);
    drop_rig_checksums(jb);
    return ja == jb ? "" : "the manifests differ beyond the rig's checksum";
  }
  if (a.extension() == ".obj") {
    const auto va = obj_vertices(a), vb = obj_vertices(b);
    if (va.size() != vb.size()) return "vertex counts differ";
    for (std::size_t i = 0; i < va.size(); ++i)
      if (std::abs(va[i] - vb[i]) > 1e-6) return "a vertex moved by more than 1 µm";
    return "";
  }
  if (a.extension() == ".png") {
    const cv::Mat ia = cv::imread(a.string(), cv::IMREAD_UNCHANGED), ib = cv::imread(b.string(), cv::IMREAD_UNCHANGED);
    if (ia.size() != ib.size() || ia.type() != ib.type()) return "image sizes differ";
    cv::Mat diff;
    cv::absdiff(ia, ib, diff);
    double most = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &most);
    return most <= 1 ? "" : "a texture level differs by " + std::to_string(most);
  }
  return "not byte-equal";
}

// Compares a model with the one-process build's, returning how many files are byte-equal.
std::size_t expect_same_model(const fs::path& reference, const fs::path& model) {
  const auto files = model_files(reference);
  EXPECT_EQ(model_files(model), files) << model;
  std::size_t equal = 0;
  for (const auto& f : files) {
    if (!fs::exists(model / f)) continue;
    bool byte_equal = false;
    EXPECT_EQ(difference(reference / f, model / f, byte_equal), "") << (model / f);
    equal += byte_equal;
  }
  return equal;
}

TEST_F(SlurmCluster, ThreeVirtualRigSessionsEqualTheirOneProcessBuilds) {
  const fs::path root = scratch() / "models";
  std::string list;
  for (std::size_t i = 0; i < kSessions.size(); ++i) {
    const fs::path session = root / "sessions" / kSessions[i];
    auto r = test::run_facecap({"sim", "session", "--out", session.string(), "--size", "320x256", "--seed",
                                std::to_string(i + 1), "--takes", "neutral,brow_raise,mouth_open_wide,eyes_close"},
                               600);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_facecap({"build", "--session", session.string(), "--out", (root / "one-process" / kSessions[i]).string()}, 900);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    list += session.string() + "\n";
  }
  test::write_text(root / "sessions.txt", list);

  SubmitOptions o = slurm_options(root / "sessions.txt", root / "slurm", test::facecap_executable().string());
  submit_batch(o);
  const BatchStatus status = wait_until_finished(root / "slurm", 900);
  ASSERT_EQ(status.done(), kSessions.size()) << status.text();

  const auto local = test::run_facecap({"batch", "submit", "--local", "--jobs", "2", "--sessions",
                                        (root / "sessions.txt").string(), "--out", (root / "local").string()},
                                       900);
  ASSERT_EQ(local.exit_code, 0) << local.err;

  for (const auto& name : kSessions) {
    const fs::path reference = root / "one-process" / name;
    const std::size_t files = model_files(reference).size();
    const std::size_t slurm_equal = expect_same_model(reference, root / "slurm" / name);
    const std::size_t local_equal = expect_same_model(reference, root / "local" / name);
    std::cout << name << ": " << files << " model files; byte-equal: " << slurm_equal << " through Slurm, "
              << local_equal << " with --local\n";
  }
}

}  // namespace
}  // namespace facecap::batch
