// facecap batch submit|status|retry: many sessions' builds as one job graph, on Slurm or on this
// machine (batch/batch_runs.h, docs/cluster.md). OUT/batch.json records what was submitted.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "../cli.h"
#include "facecap/batch/batch_runs.h"
#include "facecap/batch/batch_status.h"
#include "facecap/core/error.h"

namespace facecap::app {
namespace {
namespace fs = std::filesystem;

std::string this_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error(ErrorKind::internal, "/proc/self/exe", "cannot find the running facecap: " + ec.message());
  return self.string();
}

// A one-line count redrawn in place, only on a terminal and never with --json.
std::function<void(const batch::LocalProgress&)> progress_line(const Context& ctx) {
  if (ctx.json || ctx.verbosity < 0 || !isatty(STDERR_FILENO)) return {};
  return [](const batch::LocalProgress& p) {
    std::cerr << "\rbatch: " << p.done << " of " << p.total << " stages done, " << p.running << " running, "
              << p.failed << " failed, " << p.blocked << " blocked   " << std::flush;
    if (p.done + p.failed + p.blocked == p.total) std::cerr << "\n";
  };
}

// A batch's state as a command's result: failed sessions make it fail (exit 1) with the first one's
// line, which names the stage (the take) that failed.
CommandResult status_result(const batch::BatchRecord& record, std::string lead) {
  const batch::BatchStatus status = batch::batch_status(record);
  CommandResult r{status.to_json(), lead + status.text(), std::nullopt};
  r.json["out"] = record.out.string();
  for (const auto& s : status.sessions)
    if (s.state == batch::StageState::failed && status.finished()) {
      r.failure = Error(ErrorKind::check_failed, record.out.string(),
                        std::to_string(status.failed()) + " of " + std::to_string(status.sessions.size()) +
                            " sessions failed, the first: " + s.message);
      break;
    }
  return r;
}

std::size_t submitted_jobs(const batch::BatchRecord& record) {
  std::size_t n = 0;
  for (const auto& s : record.sessions)
    for (const auto& j : s.jobs) n += !j.job_id.empty();
  return n;
}

CommandResult after_launch(const batch::BatchRecord& record) {
  if (record.scheduler == batch::Scheduler::local) return status_result(record, "");
  std::ostringstream lead;
  lead << "submitted to Slurm: " << record.sessions.size() << " session(s), their jobs recorded in "
       << (record.out / "batch.json").string() << "; follow with facecap batch status --out " << record.out.string()
       << "\n";
  CommandResult r = status_result(record, lead.str());
  r.json["slurm_jobs"] = submitted_jobs(record);
  return r;
}

void add_submit(CLI::App& group, Context& ctx) {
  auto a = std::make_shared<batch::SubmitOptions>();
  CLI::App* cmd = group.add_subcommand("submit", "build many sessions: the stage graph on Slurm, or here with --local");
  cmd->footer(
      "Per session: the neutral stage, then its takes (a Slurm job array, --dependency=afterok on the neutral),\n"
      "then the assembly (afterok on the takes); OUT/SESSION is each model, OUT/batch.json the record,\n"
      "OUT/scripts/ the batch scripts, OUT/logs/ each stage's output. With --local the same graph runs on\n"
      "this machine, at most --jobs processes at once, and the command returns when it is done.\n"
      "What a cluster needs: docs/cluster.md. Formats: docs/formats.md, \"Batch record\".");
  cmd->add_option("--sessions", a->sessions, "a text file naming one session folder a line")->required();
  cmd->add_option("--out", a->out, "the batch folder: OUT/SESSION per model, batch.json, scripts, logs")->required();
  cmd->add_option("--partition", a->partition, "Slurm's partition for every job (default: the cluster's)");
  CLI::Option* local = cmd->add_flag("--local", a->local, "run the graph on this machine instead of submitting it to Slurm");
  cmd->add_option("--jobs", a->jobs, "with --local: at most this many stage processes at once (default 2)")->needs(local);
  cmd->add_option("--throttle", a->throttle,
                  "Slurm: at most this many takes of one session run at once (the array's %N, default 4)")
      ->excludes(local);
  cmd->add_option("--facecap", a->facecap,
                  "the facecap executable the stages run, as every node finds it (default: this one)");
  cmd->callback([&ctx, a] {
    ctx.action = [&ctx, a] {
      if (a->facecap.empty()) a->facecap = this_executable();
      return ctx.finish(after_launch(batch::submit_batch(*a, progress_line(ctx))));
    };
  });
}

void add_status(CLI::App& group, Context& ctx) {
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = group.add_subcommand("status", "every session's stages: from the files on disk and from Slurm");
  cmd->add_option("--out", *out, "the batch folder (holding batch.json)")->required();
  cmd->callback([&ctx, out] {
    ctx.action = [&ctx, out] { return ctx.finish(status_result(batch::read_batch_record(*out), "")); };
  });
}

void add_retry(CLI::App& group, Context& ctx) {
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = group.add_subcommand("retry", "submit again what failed or was cancelled, nothing that is done");
  cmd->add_option("--out", *out, "the batch folder (holding batch.json)")->required();
  cmd->callback([&ctx, out] {
    ctx.action = [&ctx, out] { return ctx.finish(after_launch(batch::retry_batch(*out, progress_line(ctx)))); };
  });
}

}  // namespace

void add_batch_commands(CLI::App& root, Context& ctx) {
  CLI::App* group = root.add_subcommand("batch", "build many sessions as one job graph, on Slurm or on this machine");
  group->require_subcommand(1);
  add_submit(*group, ctx);
  add_status(*group, ctx);
  add_retry(*group, ctx);
}

}  // namespace facecap::app
