#include "facecap/batch/batch_runs.h"

#include <algorithm>

#include "facecap/batch/batch_status.h"
#include "facecap/batch/slurm_client.h"
#include "facecap/batch/slurm_scripts.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::batch {
namespace fs = std::filesystem;

bool SubmitOptions::IsValid(std::string* why) const {
  const auto fail = [&](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (local && jobs < 1) return fail("--jobs must be at least 1");
  if (!local && throttle < 1) return fail("--throttle must be at least 1");
  if (facecap.empty() || fs::path(facecap).is_relative()) return fail("the facecap executable must be an absolute path");
  return true;
}

namespace {

void require_slurm() {
  if (!slurm_installed())
    throw Error(ErrorKind::device_not_found, "facecap batch",
                "no scheduler: Slurm's sbatch is not on PATH (install Slurm's client, or run with --local)");
}

SessionRecord new_session_record(const fs::path& folder, const fs::path& out, const std::string& facecap) {
  SessionRecord r;
  r.session.name = folder.filename().string();
  r.session.folder = folder;
  r.session.model = out / r.session.name;
  r.session.stages = list_stages(facecap, folder, r.session.model);
  for (const auto& stage : r.session.all_stages()) r.jobs.push_back({stage, "", "", -1, 0});
  return r;
}

bool contains(const std::vector<Stage>& stages, StageKind kind) {
  return std::any_of(stages.begin(), stages.end(), [&](const Stage& s) { return s.kind == kind; });
}

// The take indices (into the session's takes) among `stages`, as an --array list: "0,2,3".
std::string array_indices(const SessionJobs& session, const std::vector<Stage>& stages, std::vector<std::size_t>& picked) {
  std::string list;
  for (std::size_t i = 0; i < session.stages.takes.size(); ++i) {
    if (std::find(stages.begin(), stages.end(), Stage{StageKind::take, session.stages.takes[i]}) == stages.end()) continue;
    list += (list.empty() ? "" : ",") + std::to_string(i);
    picked.push_back(i);
  }
  return list;
}

fs::path write_script(const BatchRecord& record, const SessionJobs& session, StageKind kind) {
  const fs::path relative = script_path(session, kind);
  write_file_atomic(record.out / relative, stage_script(session, kind, {record.facecap, record.partition, record.out}));
  return relative;
}

void note_submission(JobRecord* job, const std::string& id, const fs::path& script) {
  job->job_id = id;
  job->script = script.string();
  job->exit_code = -1;
  ++job->submissions;
}

// Neutral, then the array of takes after it, then the assembly after both: the jobs of `run`.
void submit_to_slurm(const BatchRecord& record, SessionRecord& s, const std::vector<Stage>& run) {
  ensure_directory(record.out / "logs" / s.session.name);
  std::vector<std::string> after;
  if (contains(run, StageKind::neutral)) {
    const fs::path script = write_script(record, s.session, StageKind::neutral);
    const std::string id = sbatch({}, record.out / script);
    note_submission(s.job({StageKind::neutral, ""}), id, script);
    after.push_back(id);
  }
  std::vector<std::size_t> picked;
  if (const std::string indices = array_indices(s.session, run, picked); !indices.empty()) {
    const fs::path script = write_script(record, s.session, StageKind::take);
    std::vector<std::string> flags{"--array=" + indices + "%" + std::to_string(record.throttle)};
    if (!after.empty()) flags.push_back("--dependency=afterok:" + after.front());
    const std::string id = sbatch(flags, record.out / script);
    for (std::size_t i : picked)
      note_submission(s.job({StageKind::take, s.session.stages.takes[i]}), id + "_" + std::to_string(i), script);
    after = {id};
  }
  if (contains(run, StageKind::assemble)) {
    const fs::path script = write_script(record, s.session, StageKind::assemble);
    std::vector<std::string> flags;
    if (!after.empty()) flags.push_back("--dependency=afterok:" + after.front());
    note_submission(s.job({StageKind::assemble, ""}), sbatch(flags, record.out / script), script);
  }
}

// Every session's stages of `runs` as one graph for the pool: the neutrals first (each one frees
// a session's takes), then the takes, then the assemblies.
void run_here(BatchRecord& record, const std::vector<std::vector<Stage>>& runs,
              const std::function<void(const LocalProgress&)>& on_change) {
  std::vector<LocalJob> jobs;
  std::vector<JobRecord*> records;
  std::vector<std::vector<std::size_t>> before(record.sessions.size());  // per session: what its next wave waits for
  for (StageKind wave : {StageKind::neutral, StageKind::take, StageKind::assemble}) {
    std::vector<std::vector<std::size_t>> added(record.sessions.size());
    for (std::size_t i = 0; i < record.sessions.size(); ++i) {
      SessionRecord& s = record.sessions[i];
      for (const Stage& stage : runs[i]) {
        if (stage.kind != wave) continue;
        added[i].push_back(jobs.size());
        jobs.push_back({stage_command(record.facecap, s.session, stage), stage_log(record.out, s.session, stage), before[i]});
        records.push_back(s.job(stage));
        note_submission(records.back(), "", "");
      }
      if (!added[i].empty()) before[i] = added[i];
    }
  }
  write_batch_record(record);
  const std::vector<int> codes = run_local_graph(jobs, record.jobs, on_change);
  for (std::size_t j = 0; j < jobs.size(); ++j) records[j]->exit_code = codes[j];
}

// What still has to run for a session: every stage without a result.
std::vector<Stage> missing_stages(const SessionRecord& s) {
  std::vector<Stage> out;
  for (const auto& stage : s.session.all_stages())
    if (!stage_done(s.session, stage)) out.push_back(stage);
  return out;
}

void launch(BatchRecord& record, const std::vector<std::vector<Stage>>& runs,
            const std::function<void(const LocalProgress&)>& on_change) {
  if (record.scheduler == Scheduler::local) {
    run_here(record, runs, on_change);
  } else {
    for (std::size_t i = 0; i < record.sessions.size(); ++i) {
      if (runs[i].empty()) continue;
      submit_to_slurm(record, record.sessions[i], runs[i]);
      write_batch_record(record);  // what is submitted is on record before the next sbatch
    }
  }
  write_batch_record(record);
}

}  // namespace

BatchRecord submit_batch(const SubmitOptions& o, const std::function<void(const LocalProgress&)>& on_change) {
  if (std::string why; !o.IsValid(&why)) throw Error(ErrorKind::usage, "facecap batch submit", why);
  if (!o.local) require_slurm();
  if (fs::exists(o.out / "batch.json"))
    throw Error(ErrorKind::usage, "--out", o.out.string() + " holds a batch already (see facecap batch status, retry)");
  BatchRecord record;
  record.scheduler = o.local ? Scheduler::local : Scheduler::slurm;
  record.out = fs::absolute(o.out).lexically_normal();
  record.facecap = o.facecap;
  record.partition = o.partition;
  record.throttle = o.throttle;
  record.jobs = o.jobs;
  for (const auto& folder : read_session_list(o.sessions))
    record.sessions.push_back(new_session_record(folder, record.out, o.facecap));
  ensure_directory(record.out);
  write_batch_record(record);
  std::vector<std::vector<Stage>> runs;
  for (const auto& s : record.sessions) runs.push_back(missing_stages(s));
  launch(record, runs, on_change);
  return record;
}

BatchRecord retry_batch(const fs::path& out, const std::function<void(const LocalProgress&)>& on_change) {
  BatchRecord record = read_batch_record(out);
  if (record.scheduler == Scheduler::slurm) require_slurm();
  const BatchStatus status = batch_status(record);
  std::vector<std::vector<Stage>> runs(record.sessions.size());
  std::vector<std::string> stale;
  for (std::size_t i = 0; i < record.sessions.size(); ++i) {
    const auto& stages = status.sessions[i].stages;
    // A session with stages still under way is left to finish; retry it once they have.
    if (std::any_of(stages.begin(), stages.end(), [](const StageStatus& st) { return active(st.state); })) continue;
    for (const auto& st : stages)
      if (st.state == StageState::blocked && !st.job_id.empty()) stale.push_back(st.job_id);
    runs[i] = missing_stages(record.sessions[i]);
  }
  if (record.scheduler == Scheduler::slurm) scancel(stale);
  launch(record, runs, on_change);
  return record;
}

}  // namespace facecap::batch
