#pragma once
// What each build stage's result depends on, as the checksums its stage.json records
// (docs/formats.md, "Build stages"): the counted attempt's files as the session's journal sums
// them, the operator's landmark file of the take, the rig (the --rig file, or the session's
// calibration captures), the build's options, and for a take the neutral stage's record. Equal
// inputs mean an equal result, so a stage whose recorded inputs equal these is not run again.

#include <string>

#include <nlohmann/json.hpp>

#include "facecap/fusion/build_stage_graph.h"
#include "facecap/fusion/session_build_options.h"
#include "facecap/session/session.h"

namespace facecap::fusion {

// The neutral's inputs. Throws facecap::Error naming the take: inconsistent (a file of the counted
// attempt does not match its checksum in the journal), the landmark file's errors.
nlohmann::json neutral_stage_inputs(const session::Session& session, const BuildOptions& options);

// A take's inputs, against the neutral stage's record whose SHA-256 is `neutral_record_sha256`.
// Throws as neutral_stage_inputs.
nlohmann::json take_stage_inputs(const session::Session& session, const std::string& take, const BuildOptions& options,
                                 const std::string& neutral_record_sha256);

// The assembly's inputs: the session's manifest, the options, the graph, and every stage's record.
nlohmann::json assemble_stage_inputs(const session::Session& session, const BuildStageGraph& graph,
                                     const BuildOptions& options, const nlohmann::json& record_sums);

}  // namespace facecap::fusion
