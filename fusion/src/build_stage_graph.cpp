#include "facecap/fusion/build_stage_graph.h"

#include <algorithm>

#include "facecap/blend/expressions.h"
#include "facecap/core/error.h"

namespace facecap::fusion {

std::vector<std::string> BuildStageGraph::faces() const {
  std::vector<std::string> out{std::string(blend::kNeutral)};
  out.insert(out.end(), takes.begin(), takes.end());
  return out;
}

bool BuildStageGraph::has_take(const std::string& name) const {
  return std::find(takes.begin(), takes.end(), name) != takes.end();
}

nlohmann::json BuildStageGraph::to_json() const {
  nlohmann::json skipped_json = nlohmann::json::array();
  for (const SkippedTake& s : skipped) skipped_json.push_back({{"take", s.take}, {"why", s.why}});
  return {{"format", "facecap-build-stages"}, {"version", 1}, {"session", session},
          {"neutral", std::string(blend::kNeutral)}, {"takes", takes}, {"skipped", skipped_json}};
}

std::string BuildStageGraph::text() const {
  std::string out = "neutral\n";
  for (const std::string& t : takes) out += "take " + t + "\n";
  out += "assemble\n";
  for (const SkippedTake& s : skipped) out += "not built: " + s.take + " (" + s.why + ")\n";
  return out;
}

// The plan's takes that have a counted attempt with a scan; the others (not captured, or
// photo-only: no depth to fit) are listed with the reason.
BuildStageGraph build_stage_graph(const session::Session& s) {
  if (!s.counted(std::string(blend::kNeutral)))
    throw Error(ErrorKind::inconsistent, "take neutral",
                "the session has no counted attempt of the neutral, which every other take is built against");
  BuildStageGraph graph;
  graph.session = s.dir.string();
  for (const session::TakeState& t : s.takes) {
    if (t.name == blend::kNeutral) continue;
    const session::PlanTake* planned = s.plan.find(t.name);
    const bool photo_only = planned && planned->captures == session::CaptureKind::photo;
    if (!s.counted(t.name)) graph.skipped.push_back({t.name, "not captured"});
    else if (photo_only) graph.skipped.push_back({t.name, "photo only"});
    else graph.takes.push_back(t.name);
  }
  return graph;
}

}  // namespace facecap::fusion
