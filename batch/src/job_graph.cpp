#include "facecap/batch/job_graph.h"

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::batch {
namespace fs = std::filesystem;

std::string Stage::label() const {
  return kind == StageKind::take ? "take " + take : std::string(to_string(kind));
}

const char* to_string(StageKind kind) {
  switch (kind) {
    case StageKind::neutral: return "neutral";
    case StageKind::take: return "take";
    case StageKind::assemble: return "assemble";
  }
  return "?";
}

StageKind stage_kind_from_string(const std::string& name, const std::string& subject) {
  for (StageKind k : {StageKind::neutral, StageKind::take, StageKind::assemble})
    if (name == to_string(k)) return k;
  throw Error(ErrorKind::malformed, subject, "'" + name + "' is not a stage (neutral, take, assemble)");
}

std::vector<Stage> SessionJobs::all_stages() const {
  std::vector<Stage> out{{StageKind::neutral, ""}};
  for (const auto& t : stages.takes) out.push_back({StageKind::take, t});
  out.push_back({StageKind::assemble, ""});
  return out;
}

std::vector<fs::path> read_session_list(const fs::path& list) {
  std::istringstream in(read_file(list, 16u << 20));
  std::vector<fs::path> folders;
  std::map<std::string, fs::path> by_name;
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto last = line.find_last_not_of(" \t\r");
    const fs::path folder = fs::absolute(line.substr(first, last - first + 1)).lexically_normal();
    const fs::path trimmed = folder.has_filename() ? folder : folder.parent_path();
    if (!fs::is_directory(trimmed))
      throw Error(ErrorKind::file_not_found, list.string(), "'" + trimmed.string() + "' is not a session folder");
    const std::string name = trimmed.filename().string();
    if (const auto [at, fresh] = by_name.emplace(name, trimmed); !fresh)
      throw Error(ErrorKind::usage, list.string(),
                  "two sessions are named '" + name + "' (" + at->second.string() + ", " + trimmed.string() +
                      "): their models would share one folder");
    folders.push_back(trimmed);
  }
  if (folders.empty()) throw Error(ErrorKind::usage, list.string(), "names no session folder");
  return folders;
}

std::vector<std::string> stage_command(const std::string& facecap, const SessionJobs& session, const Stage& stage) {
  std::vector<std::string> argv{facecap, "build", "--session", session.folder.string(), "--out",
                                session.model.string(), "--stage", to_string(stage.kind)};
  if (stage.kind == StageKind::take) {
    argv.push_back("--take");
    argv.push_back(stage.take);
  }
  return argv;
}

namespace {

// Where the stage writes its record last (docs/formats.md, "Build stages").
fs::path stage_result_file(const SessionJobs& session, const Stage& stage) {
  const fs::path stages = session.model / "stages";
  switch (stage.kind) {
    case StageKind::neutral: return stages / "neutral" / "stage.json";
    case StageKind::take: return stages / "takes" / stage.take / "stage.json";
    case StageKind::assemble: return stages / "assemble.json";
  }
  return {};
}

}  // namespace

bool stage_done(const SessionJobs& session, const Stage& stage) {
  const fs::path file = stage_result_file(session, stage);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  try {
    const auto doc = nlohmann::json::parse(read_file(file, 64u << 20));
    // A result file says what it holds; one that records a failure is not a result.
    return doc.is_object() && doc.value("state", "done") == "done";
  } catch (const std::exception&) {
    return false;
  }
}

fs::path stage_log(const fs::path& out, const SessionJobs& session, const Stage& stage) {
  const std::string file = stage.kind == StageKind::take ? "take-" + stage.take : to_string(stage.kind);
  return out / "logs" / session.name / (file + ".log");
}

}  // namespace facecap::batch
