#include "facecap/batch/stage_list.h"

#include <nlohmann/json.hpp>

#include "facecap/batch/subprocess.h"
#include "facecap/core/error.h"

namespace facecap::batch {
namespace {

std::vector<std::string> names(const nlohmann::json& doc, const char* key, const std::string& subject) {
  if (!doc.contains(key)) return {};
  if (!doc[key].is_array()) throw Error(ErrorKind::malformed, subject, std::string("'") + key + "' is not a list");
  std::vector<std::string> out;
  for (const auto& entry : doc[key]) {
    // A skipped take comes with why: {"take": NAME, "why": ...}.
    const nlohmann::json& n = entry.is_object() && entry.contains("take") ? entry["take"] : entry;
    if (!n.is_string() || n.get<std::string>().empty())
      throw Error(ErrorKind::malformed, subject, std::string("'") + key + "' holds something that is not a take name");
    out.push_back(n.get<std::string>());
  }
  return out;
}

}  // namespace

StageList parse_stage_list(const std::string& json_text, const std::string& subject) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception&) {
    throw Error(ErrorKind::malformed, subject, "the stage list is not JSON");
  }
  if (!doc.is_object() || doc.value("format", "") != "facecap-build-stages")
    throw Error(ErrorKind::malformed, subject, "not a facecap-build-stages list");
  if (doc.value("version", 0) != 1) throw Error(ErrorKind::unsupported_version, subject, "stage list version is not 1");
  StageList list;
  list.session = doc.value("session", "");
  list.neutral = doc.value("neutral", "");
  if (list.neutral.empty()) throw Error(ErrorKind::malformed, subject, "the stage list names no neutral");
  list.takes = names(doc, "takes", subject);
  list.skipped = names(doc, "skipped", subject);
  return list;
}

StageList list_stages(const std::string& facecap, const std::filesystem::path& session,
                      const std::filesystem::path& model) {
  const CommandOutput r = run_command(
      {facecap, "--json", "build", "--session", session.string(), "--out", model.string(), "--list-stages"});
  // The child's line names its subject (the session, a take) already.
  if (r.exit_code != 0) throw Error(error_kind_for_exit(r.exit_code), "", facecap_error_line(r.err));
  return parse_stage_list(r.out, session.string());
}

}  // namespace facecap::batch
