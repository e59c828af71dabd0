#pragma once
// The stages a session's build runs (docs/formats.md, "Build stages"): the neutral first, then every
// other counted take with a scan against the neutral, each on its own, then the assembly of the
// model. `facecap build --list-stages` prints this graph; a scheduler runs its stages as separate
// processes over a shared folder.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "facecap/session/session.h"

namespace facecap::fusion {

// A take of the plan the build does not make, and why: "not captured" or "photo only".
struct SkippedTake {
  std::string take;
  std::string why;
};

struct BuildStageGraph {
  std::string session;             // the session folder, as given
  std::vector<std::string> takes;  // the takes after the neutral, in plan order
  std::vector<SkippedTake> skipped;

  // The neutral first, then `takes`: every face of the model, in the model's order.
  std::vector<std::string> faces() const;
  bool has_take(const std::string& name) const;
  // {"format": "facecap-build-stages", "version": 1, "session", "neutral", "takes", "skipped"}.
  nlohmann::json to_json() const;
  std::string text() const;
};

// Throws facecap::Error (inconsistent, naming the take) when the session has no counted neutral.
BuildStageGraph build_stage_graph(const session::Session& session);

}  // namespace facecap::fusion
