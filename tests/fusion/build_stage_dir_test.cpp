// A build stage's folder (fusion/build_stage_dir.h; docs/formats.md, "Build stages"): written
// whole, found current only with its own inputs and intact files, replaced whole, removed.
#include <gtest/gtest.h>

#include <algorithm>

#include "facecap/core/file_io.h"
#include "facecap/fusion/build_stage_dir.h"
#include "test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace facecap;
using namespace facecap::fusion;

namespace {

const json kInputs = {{"take", "brow_raise"}, {"files", {{"takes/brow_raise/attempt-1/photo.png", "ab12"}}}};

void write_result(const fs::path& dir, const std::string& texture, const json& inputs = kInputs) {
  const std::vector<StageFile> files = {{"texture.png", texture}, {"positions.f32", std::string(12, '\x01')}};
  write_stage_dir(dir, stage_record("take", inputs, {{"figures", 1}}, files), files);
}

TEST(FusionBuildStageDir, AWrittenResultIsCurrentForItsOwnInputsOnly) {
  const test::ScratchDir scratch("fusion_stage_dir_inputs");
  const fs::path dir = take_stage_dir(scratch.path(), "brow_raise");
  write_result(dir, "first");
  const auto record = current_record(dir / "stage.json", dir, kInputs);
  ASSERT_TRUE(record.has_value());
  EXPECT_EQ(record->at("stage"), "take");
  EXPECT_EQ(record->at("files").size(), 2u);
  json other = kInputs;
  other["files"]["takes/brow_raise/attempt-1/photo.png"] = "cd34";
  EXPECT_FALSE(current_record(dir / "stage.json", dir, other).has_value());
}

TEST(FusionBuildStageDir, AChangedOrMissingFileMakesTheResultStale) {
  const test::ScratchDir scratch("fusion_stage_dir_damaged");
  const fs::path dir = neutral_stage_dir(scratch.path());
  write_result(dir, "first");
  write_file_atomic(dir / "texture.png", "damaged");
  EXPECT_FALSE(read_whole_record(dir / "stage.json", dir).has_value());
  write_result(dir, "first");
  fs::remove(dir / "positions.f32");
  EXPECT_FALSE(read_whole_record(dir / "stage.json", dir).has_value());
  write_file_atomic(dir / "stage.json", "{ not json");
  EXPECT_FALSE(read_whole_record(dir / "stage.json", dir).has_value());
}

// A rewrite replaces the folder whole (no file of the old result stays) and leaves no temporary
// sibling of its own; another process's temporary folder is left alone (it may still be writing).
TEST(FusionBuildStageDir, ARewriteReplacesTheWholeFolder) {
  const test::ScratchDir scratch("fusion_stage_dir_rewrite");
  const fs::path dir = take_stage_dir(scratch.path(), "viseme_aa");
  write_result(dir, "first");
  write_file_atomic(dir / "left_over.txt", "from an older build");
  fs::create_directories(dir.parent_path() / ".viseme_aa.new-1");
  write_result(dir, "second");
  EXPECT_EQ(read_file(dir / "texture.png"), "second");
  EXPECT_FALSE(fs::exists(dir / "left_over.txt"));
  std::vector<std::string> siblings;
  for (const auto& e : fs::directory_iterator(dir.parent_path())) siblings.push_back(e.path().filename().string());
  std::sort(siblings.begin(), siblings.end());
  EXPECT_EQ(siblings, (std::vector<std::string>{".viseme_aa.new-1", "viseme_aa"}));
  remove_stage_dir(dir);
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_FALSE(current_record(dir / "stage.json", dir, kInputs).has_value());
}

}  // namespace
