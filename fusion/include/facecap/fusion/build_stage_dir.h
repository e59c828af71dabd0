#pragma once
// A build stage's result on disk (docs/formats.md, "Build stages"): MODEL_DIR/stages/neutral/ and
// MODEL_DIR/stages/takes/NAME/, each a folder of files with a stage.json that records the input
// checksums the result was made from and every output file's checksum. A folder is written whole in
// a temporary sibling and renamed into place, so a killed stage leaves the old result or the new
// one, never a part; a stage is up to date when its stage.json's inputs equal the inputs it would
// read now and every file it lists is there with its checksum.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace facecap::fusion {

std::filesystem::path stages_dir(const std::filesystem::path& model_dir);
std::filesystem::path neutral_stage_dir(const std::filesystem::path& model_dir);
std::filesystem::path take_stage_dir(const std::filesystem::path& model_dir, const std::string& take);
// The assembly's record, written after the model's files: MODEL_DIR/stages/assemble.json.
std::filesystem::path assemble_record_path(const std::filesystem::path& model_dir);

// A file of a stage's result, by its name in the folder.
using StageFile = std::pair<std::string, std::string>;  // name, bytes

// {"path": sha256} of `names` under `root`, as a stage record lists its outputs.
nlohmann::json file_checksums(const std::filesystem::path& root, const std::vector<std::string>& names);

// The stage.json that `write_stage_dir` writes: format, stage, inputs, result and the files' sums.
nlohmann::json stage_record(const std::string& stage, const nlohmann::json& inputs, const nlohmann::json& result,
                            const std::vector<StageFile>& files);

// Writes `files` and stage.json (the record above) into `dir`, replacing what was there, through a
// temporary sibling folder flushed to disk and renamed into place. Throws facecap::Error (io).
void write_stage_dir(const std::filesystem::path& dir, const nlohmann::json& record, const std::vector<StageFile>& files);

// The stage's record when it is whole: stage.json parses, and every file it lists is under `root`
// (the stage's folder; MODEL_DIR for the assembly) with its checksum. Else nothing.
std::optional<nlohmann::json> read_whole_record(const std::filesystem::path& record_file, const std::filesystem::path& root);

// The record when it is whole and its inputs are `inputs`: the stage need not run again.
std::optional<nlohmann::json> current_record(const std::filesystem::path& record_file, const std::filesystem::path& root,
                                             const nlohmann::json& inputs);

// Removes a stage's folder (a failed stage leaves no result a later stage could take for current).
void remove_stage_dir(const std::filesystem::path& dir);

// SHA-256 of a file's bytes (a stage's record, as the stages after it record it).
std::string file_sha256(const std::filesystem::path& path);

}  // namespace facecap::fusion
