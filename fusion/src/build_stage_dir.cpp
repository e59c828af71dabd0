#include "facecap/fusion/build_stage_dir.h"

#include <unistd.h>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/session/durable_files.h"
#include "facecap/session/file_digest.h"

namespace facecap::fusion {
namespace fs = std::filesystem;
using nlohmann::json;

fs::path stages_dir(const fs::path& model_dir) { return model_dir / "stages"; }
fs::path neutral_stage_dir(const fs::path& model_dir) { return stages_dir(model_dir) / "neutral"; }
fs::path take_stage_dir(const fs::path& model_dir, const std::string& take) {
  return stages_dir(model_dir) / "takes" / take;
}
fs::path assemble_record_path(const fs::path& model_dir) { return stages_dir(model_dir) / "assemble.json"; }

std::string file_sha256(const fs::path& path) { return session::sha256_hex(read_file(path)); }

json file_checksums(const fs::path& root, const std::vector<std::string>& names) {
  json out = json::object();
  for (const std::string& name : names) out[name] = file_sha256(root / name);
  return out;
}

json stage_record(const std::string& stage, const json& inputs, const json& result, const std::vector<StageFile>& files) {
  json sums = json::object();
  for (const auto& [name, bytes] : files) sums[name] = session::sha256_hex(bytes);
  return {{"format", "facecap-build-stage"}, {"version", 1}, {"stage", stage},
          {"inputs", inputs}, {"result", result}, {"files", sums}};
}

namespace {

// A sibling of `dir` no other process writes: hidden, named by this process.
fs::path temporary_sibling(const fs::path& dir, const char* what) {
  return dir.parent_path() / ("." + dir.filename().string() + "." + what + "-" + std::to_string(::getpid()));
}

void remove_quietly(const fs::path& path) {
  std::error_code ignored;
  fs::remove_all(path, ignored);
}

}  // namespace

// The old result is moved aside before the new one is renamed in (a folder cannot be renamed over a
// folder with files), so a stage killed in between leaves no result: it is simply not done.
void write_stage_dir(const fs::path& dir, const json& record, const std::vector<StageFile>& files) {
  ensure_directory(dir.parent_path());
  const fs::path temporary = temporary_sibling(dir, "new"), old = temporary_sibling(dir, "old");
  remove_quietly(temporary);
  remove_quietly(old);
  ensure_directory(temporary);
  for (const auto& [name, bytes] : files) write_file_atomic(temporary / name, bytes);
  write_file_atomic(temporary / "stage.json", record.dump(1) + "\n");
  session::sync_tree(temporary);
  std::error_code error;
  if (fs::exists(dir)) fs::rename(dir, old, error);
  if (error) throw Error(ErrorKind::io, dir.string(), "cannot move the old stage result aside: " + error.message());
  session::rename_durably(temporary, dir);
  remove_quietly(old);
}

std::optional<json> read_whole_record(const fs::path& record_file, const fs::path& root) {
  std::error_code error;
  if (!fs::is_regular_file(record_file, error)) return std::nullopt;
  try {
    json record = json::parse(read_file(record_file, 64u << 20));
    for (const auto& [name, sha] : record.at("files").items())
      if (!fs::is_regular_file(root / name, error) || file_sha256(root / name) != sha.get<std::string>()) return std::nullopt;
    return record;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable or damaged: the stage runs again and replaces it
  }
}

std::optional<json> current_record(const fs::path& record_file, const fs::path& root, const json& inputs) {
  std::optional<json> record = read_whole_record(record_file, root);
  if (!record || !record->contains("inputs") || record->at("inputs") != inputs) return std::nullopt;
  return record;
}

void remove_stage_dir(const fs::path& dir) { remove_quietly(dir); }

}  // namespace facecap::fusion
