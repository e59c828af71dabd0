#pragma once
// A base-face model built from a capture session (docs/cli.md, `facecap build`), as a graph of
// stages (docs/formats.md, "Build stages"; build_stage_graph.h):
//   neutral    the rig (the given file, or solved from the session's calibration: build_rig.h), then
//              the neutral's landmarks, registration, fit and texture (take_stage.h)
//   take NAME  every other counted take with a scan, on its own against the neutral's result
//   assemble   the faces in the neutral's head pose, eyeballs and mouth interior, wrinkle regions,
//              the model directory and its report (model_assembly.h)
// Each stage keeps its result under MODEL_DIR/stages/ with the checksums of its inputs and is not
// run again while they hold, so a rerun redoes only what changed or failed. The stages run as
// separate processes (`facecap build --stage`) or all in this one (build_session); both give the
// same files. Every face of the model stands in the neutral's head pose, in the rig frame (the photo
// camera's frame at the neutral photo's instant).

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "facecap/fusion/build_stage_graph.h"
#include "facecap/fusion/session_build_options.h"

namespace facecap::fusion {

enum class StageState { built, up_to_date };
std::string_view to_string(StageState state);

struct StageRun {
  std::string stage;  // "neutral", "take" or "assemble"
  std::string take;   // the take of a take's stage, else empty
  StageState state = StageState::built;
  nlohmann::json to_json() const;
};

// The session's graph (reads only the session).
BuildStageGraph list_build_stages(const std::filesystem::path& session_dir);

// One stage. Throws facecap::Error, one line naming the take: usage (options; `take` not a take of
// the graph), file_not_found (no session, no rig), inconsistent (no counted neutral, a take's file
// that does not match the journal, photos of other sizes than the rig's, a rig that does not match
// the session's devices; for a take, a missing or stale neutral result; for the assembly, the takes
// whose results are missing or stale), malformed (no face found in a photo: the line says to give a
// landmarks file; a landmarks file without 68 points), and the errors of the steps. A failed
// stage leaves no result behind.
StageRun run_neutral_stage(const std::filesystem::path& session_dir, const std::filesystem::path& model_dir,
                           const BuildOptions& options);
StageRun run_take_stage(const std::filesystem::path& session_dir, const std::filesystem::path& model_dir,
                        const BuildOptions& options, const std::string& take);
StageRun run_assemble_stage(const std::filesystem::path& session_dir, const std::filesystem::path& model_dir,
                            const BuildOptions& options);

struct SessionBuild {
  std::vector<StageRun> stages;  // the neutral, the takes in the graph's order, assemble
  bool up_to_date() const;       // no stage had to run
};

// Every stage in this process, the takes side by side (core/parallel_tasks.h); a take that fails
// does not stop the others, and the first failure in the graph's order is thrown once they end.
SessionBuild build_session(const std::filesystem::path& session_dir, const std::filesystem::path& model_dir,
                           const BuildOptions& options);

// Writes the pictures an operator checks into `debug_dir` (docs/formats.md, "Build debug
// pictures") from an assembled model's stage results: per take NAME_fit.png and NAME_depth.png,
// and textures.png. Throws facecap::Error (inconsistent) when the model is not assembled.
void write_debug_pictures(const std::filesystem::path& model_dir, const std::filesystem::path& debug_dir);

}  // namespace facecap::fusion
