#include "facecap/batch/batch_record.h"

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::batch {
namespace fs = std::filesystem;
using nlohmann::json;

const char* to_string(Scheduler scheduler) { return scheduler == Scheduler::slurm ? "slurm" : "local"; }

JobRecord* SessionRecord::job(const Stage& stage) {
  for (auto& j : jobs)
    if (j.stage == stage) return &j;
  return nullptr;
}

const JobRecord* SessionRecord::job(const Stage& stage) const {
  return const_cast<SessionRecord*>(this)->job(stage);
}

namespace {

json job_json(const JobRecord& j) {
  json out = {{"stage", to_string(j.stage.kind)}, {"submissions", j.submissions}};
  if (j.stage.kind == StageKind::take) out["take"] = j.stage.take;
  if (!j.job_id.empty()) out["job_id"] = j.job_id;
  if (!j.script.empty()) out["script"] = j.script;
  if (j.exit_code >= 0) out["exit_code"] = j.exit_code;
  return out;
}

json session_json(const SessionRecord& s) {
  json jobs = json::array();
  for (const auto& j : s.jobs) jobs.push_back(job_json(j));
  return {{"name", s.session.name},
          {"folder", s.session.folder.string()},
          {"model", s.session.model.string()},
          {"neutral", s.session.stages.neutral},
          {"takes", s.session.stages.takes},
          {"skipped", s.session.stages.skipped},
          {"jobs", jobs}};
}

template <typename T>
T field(const json& doc, const char* key, const std::string& subject) {
  if (!doc.contains(key)) throw Error(ErrorKind::malformed, subject, std::string("no '") + key + "'");
  try {
    return doc.at(key).get<T>();
  } catch (const json::exception&) {
    throw Error(ErrorKind::malformed, subject, std::string("'") + key + "' has the wrong type");
  }
}

JobRecord job_from_json(const json& doc, const std::string& subject) {
  JobRecord j;
  j.stage.kind = stage_kind_from_string(field<std::string>(doc, "stage", subject), subject);
  if (j.stage.kind == StageKind::take) j.stage.take = field<std::string>(doc, "take", subject);
  j.job_id = doc.value("job_id", "");
  j.script = doc.value("script", "");
  j.exit_code = doc.value("exit_code", -1);
  j.submissions = doc.value("submissions", 0);
  return j;
}

SessionRecord session_from_json(const json& doc, const std::string& subject) {
  SessionRecord s;
  s.session.name = field<std::string>(doc, "name", subject);
  s.session.folder = field<std::string>(doc, "folder", subject);
  s.session.model = field<std::string>(doc, "model", subject);
  s.session.stages.neutral = field<std::string>(doc, "neutral", subject);
  s.session.stages.takes = field<std::vector<std::string>>(doc, "takes", subject);
  s.session.stages.skipped = doc.value("skipped", std::vector<std::string>{});
  for (const auto& j : field<json>(doc, "jobs", subject)) s.jobs.push_back(job_from_json(j, subject));
  if (s.jobs.size() != s.session.all_stages().size())
    throw Error(ErrorKind::malformed, subject, "session '" + s.session.name + "' does not list one job per stage");
  return s;
}

}  // namespace

json BatchRecord::to_json() const {
  json list = json::array();
  for (const auto& s : sessions) list.push_back(session_json(s));
  return {{"format", "facecap-batch"}, {"version", 1},   {"scheduler", to_string(scheduler)},
          {"out", out.string()},      {"facecap", facecap}, {"partition", partition},
          {"throttle", throttle},     {"jobs", jobs},        {"sessions", list}};
}

void write_batch_record(const BatchRecord& record) {
  write_file_atomic(record.out / "batch.json", record.to_json().dump(1) + "\n");
}

BatchRecord read_batch_record(const fs::path& out) {
  const fs::path file = out / "batch.json";
  if (!fs::exists(file)) throw Error(ErrorKind::file_not_found, out.string(), "holds no batch (no batch.json)");
  const std::string subject = file.string();
  json doc;
  try {
    doc = json::parse(read_file(file, 64u << 20));
  } catch (const json::exception&) {
    throw Error(ErrorKind::malformed, subject, "is not JSON");
  }
  if (!doc.is_object() || doc.value("format", "") != "facecap-batch")
    throw Error(ErrorKind::malformed, subject, "is not a facecap-batch record");
  if (doc.value("version", 0) != 1) throw Error(ErrorKind::unsupported_version, subject, "version is not 1");
  BatchRecord r;
  const auto scheduler = field<std::string>(doc, "scheduler", subject);
  if (scheduler != "slurm" && scheduler != "local")
    throw Error(ErrorKind::malformed, subject, "scheduler '" + scheduler + "' is neither slurm nor local");
  r.scheduler = scheduler == "slurm" ? Scheduler::slurm : Scheduler::local;
  r.out = fs::absolute(out).lexically_normal();
  r.facecap = field<std::string>(doc, "facecap", subject);
  r.partition = doc.value("partition", "");
  r.throttle = doc.value("throttle", 0);
  r.jobs = doc.value("jobs", 0);
  for (const auto& s : field<json>(doc, "sessions", subject)) r.sessions.push_back(session_from_json(s, subject));
  return r;
}

}  // namespace facecap::batch
