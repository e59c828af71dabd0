#pragma once
// The job graph of a batch: per session the neutral stage, then every take against it (side by
// side), then the assembly; the same graph whether Slurm runs it or the local pool does
// (docs/cluster.md). A stage is one `facecap build --stage ...` process.

#include <filesystem>
#include <string>
#include <vector>

#include "facecap/batch/stage_list.h"

namespace facecap::batch {

enum class StageKind { neutral, take, assemble };

struct Stage {
  StageKind kind = StageKind::neutral;
  std::string take;  // the take's name, for StageKind::take
  // "neutral", "take NAME" or "assemble": how status and errors name it.
  std::string label() const;
  bool operator==(const Stage&) const = default;
};

const char* to_string(StageKind kind);
// Throws facecap::Error (malformed) naming `subject` for a name that is not a kind.
StageKind stage_kind_from_string(const std::string& name, const std::string& subject);

// One session of the batch: where it is read from and where its model goes (OUT/NAME).
struct SessionJobs {
  std::string name;                 // the session folder's name, unique in the batch
  std::filesystem::path folder;     // absolute
  std::filesystem::path model;      // absolute: OUT/NAME
  StageList stages;
  // Every stage of the session's graph, in dependency order: neutral, the takes, assemble.
  std::vector<Stage> all_stages() const;
};

// The session folders a LIST file names, one a line (blank lines and lines starting with '#' are
// skipped; relative paths are taken from the current folder), made absolute. Throws
// facecap::Error: file_not_found for the list or a folder it names, usage for an empty list or two
// sessions of one name (their models would share OUT/NAME).
std::vector<std::filesystem::path> read_session_list(const std::filesystem::path& list);

// The argv of one stage: `FACECAP build --session S --out MODEL --stage ...`.
std::vector<std::string> stage_command(const std::string& facecap, const SessionJobs& session, const Stage& stage);

// Whether the stage's result is on disk: its record (MODEL/stages/neutral/stage.json,
// stages/takes/NAME/stage.json, stages/assemble.json; docs/formats.md, "Build stages"), which
// the stage writes last and atomically. Whether it is up to date is the stage's own question:
// a stage run again on a current result does nothing.
bool stage_done(const SessionJobs& session, const Stage& stage);

// Where the batch keeps one stage's log: OUT/logs/NAME/STAGE.log.
std::filesystem::path stage_log(const std::filesystem::path& out, const SessionJobs& session, const Stage& stage);

}  // namespace facecap::batch
