#include "facecap/batch/batch_status.h"

#include <map>
#include <sstream>

#include "facecap/batch/slurm_client.h"
#include "facecap/batch/subprocess.h"
#include "facecap/core/file_io.h"

namespace facecap::batch {
namespace fs = std::filesystem;

const char* to_string(StageState state) {
  switch (state) {
    case StageState::waiting: return "waiting";
    case StageState::running: return "running";
    case StageState::done: return "done";
    case StageState::failed: return "failed";
    case StageState::cancelled: return "cancelled";
    case StageState::blocked: return "blocked";
  }
  return "?";
}

bool active(StageState state) { return state == StageState::waiting || state == StageState::running; }

namespace {

// The error line the stage's log ends on, or empty when it has none (or no log).
std::string log_error(const fs::path& log) {
  std::error_code ec;
  if (!fs::is_regular_file(log, ec)) return "";
  const std::string text = read_file(log, 256u << 20);
  if (text.find("facecap: error: ") == std::string::npos) return "";
  return facecap_error_line(text);
}

StageState from_slurm(const SlurmJobState& s) {
  const bool dependency = s.reason.rfind("Dependency", 0) == 0;
  if (s.state == "PENDING" || s.state == "REQUEUED")
    return s.reason == "DependencyNeverSatisfied" ? StageState::blocked : StageState::waiting;
  if (s.state == "RUNNING" || s.state == "COMPLETING" || s.state == "CONFIGURING" || s.state == "SUSPENDED")
    return StageState::running;
  if (s.state == "CANCELLED") return dependency ? StageState::blocked : StageState::cancelled;
  return StageState::failed;  // COMPLETED without a result, FAILED, TIMEOUT, NODE_FAIL, OUT_OF_MEMORY ...
}

StageStatus stage_status(const BatchRecord& record, const SessionRecord& s, const JobRecord& job,
                         const std::map<std::string, SlurmJobState>& slurm) {
  StageStatus st{job.stage, StageState::waiting, job.job_id, ""};
  if (stage_done(s.session, job.stage)) {
    st.state = StageState::done;
    return st;
  }
  const std::string error = log_error(stage_log(record.out, s.session, job.stage));
  if (record.scheduler == Scheduler::local) {
    st.state = job.submissions == 0 ? StageState::waiting
               : job.exit_code < 0  ? StageState::blocked
                                    : StageState::failed;
    st.detail = job.exit_code > 0 ? "exit " + std::to_string(job.exit_code) + (error.empty() ? "" : ": " + error) : "";
    if (job.exit_code == 0) st.detail = "exited 0 but left no stage result";
    return st;
  }
  if (job.job_id.empty()) {
    st.state = StageState::failed;
    st.detail = "never submitted";
  } else if (const auto it = slurm.find(job.job_id); it != slurm.end()) {
    st.state = from_slurm(it->second);
    st.detail = it->second.state + (it->second.reason.empty() || it->second.reason == "None" ? "" : " (" + it->second.reason + ")");
  } else {
    st.state = StageState::failed;
    st.detail = "Slurm no longer knows job " + job.job_id + " and it left no stage result";
  }
  if (!active(st.state) && !error.empty()) st.detail = error;
  return st;
}

// A session is done with its assembly, failed once nothing of it moves any more and a stage failed
// or was cancelled (the first such names the take), and otherwise running or waiting.
void summarise(SessionStatus& s) {
  if (s.stages.back().state == StageState::done) {
    s.state = StageState::done;
    return;
  }
  bool running = false, moving = false;
  for (const auto& st : s.stages) {
    running |= st.state == StageState::running;
    moving |= active(st.state);
    if (s.message.empty() && (st.state == StageState::failed || st.state == StageState::cancelled))
      s.message = s.name + ": " + st.stage.label() + " " + to_string(st.state) + (st.detail.empty() ? "" : ": " + st.detail);
  }
  if (moving) {
    s.state = running ? StageState::running : StageState::waiting;
    return;
  }
  s.state = StageState::failed;
  if (s.message.empty()) s.message = s.name + ": the assembly is blocked behind stages that did not finish";
}

}  // namespace

std::size_t BatchStatus::done() const {
  std::size_t n = 0;
  for (const auto& s : sessions) n += s.state == StageState::done;
  return n;
}

std::size_t BatchStatus::failed() const {
  std::size_t n = 0;
  for (const auto& s : sessions) n += s.state == StageState::failed;
  return n;
}

bool BatchStatus::finished() const { return done() + failed() == sessions.size(); }

nlohmann::json BatchStatus::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : sessions) {
    nlohmann::json stages = nlohmann::json::array();
    for (const auto& st : s.stages) {
      nlohmann::json j = {{"stage", to_string(st.stage.kind)}, {"state", to_string(st.state)}};
      if (st.stage.kind == StageKind::take) j["take"] = st.stage.take;
      if (!st.job_id.empty()) j["job_id"] = st.job_id;
      if (!st.detail.empty()) j["detail"] = st.detail;
      stages.push_back(j);
    }
    list.push_back({{"name", s.name}, {"model", s.model.string()}, {"state", to_string(s.state)},
                    {"message", s.message}, {"stages", stages}});
  }
  return {{"scheduler", to_string(scheduler)}, {"sessions", list}, {"done", done()},
          {"failed", failed()},               {"finished", finished()}};
}

std::string BatchStatus::text() const {
  std::ostringstream out;
  for (const auto& s : sessions) {
    std::size_t stages_done = 0;
    for (const auto& st : s.stages) stages_done += st.state == StageState::done;
    out << s.name << ": " << to_string(s.state) << ", " << stages_done << " of " << s.stages.size() << " stages done";
    if (!s.message.empty()) out << " (" << s.message << ")";
    out << "\n";
    for (const auto& st : s.stages)
      if (st.state != StageState::done)
        out << "  " << st.stage.label() << ": " << to_string(st.state) << (st.detail.empty() ? "" : ", " + st.detail) << "\n";
  }
  out << done() << " of " << sessions.size() << " sessions done, " << failed() << " failed"
      << (finished() ? "" : ", the rest under way") << "\n";
  return out.str();
}

BatchStatus batch_status(const BatchRecord& record) {
  std::map<std::string, SlurmJobState> slurm;
  if (record.scheduler == Scheduler::slurm) {
    std::vector<std::string> ids;
    for (const auto& s : record.sessions)
      for (const auto& j : s.jobs)
        if (!j.job_id.empty() && !stage_done(s.session, j.stage)) ids.push_back(j.job_id);
    if (!ids.empty()) slurm = query_jobs(ids);
  }
  BatchStatus status;
  status.scheduler = record.scheduler;
  for (const auto& s : record.sessions) {
    SessionStatus ss{s.session.name, s.session.model, StageState::waiting, "", {}};
    for (const auto& j : s.jobs) ss.stages.push_back(stage_status(record, s, j, slurm));
    summarise(ss);
    status.sessions.push_back(ss);
  }
  return status;
}

}  // namespace facecap::batch
