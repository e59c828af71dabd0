#include "facecap/batch/slurm_scripts.h"

#include <sstream>

#include "facecap/batch/stage_resources.h"

namespace facecap::batch {
namespace fs = std::filesystem;

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

fs::path script_path(const SessionJobs& session, StageKind kind) {
  const std::string stage = kind == StageKind::take ? "takes" : to_string(kind);
  return fs::path("scripts") / (session.name + "-" + stage + ".sh");
}

namespace {

std::string what_it_does(const SessionJobs& session, StageKind kind) {
  switch (kind) {
    case StageKind::neutral:
      return "the neutral of session " + session.name + ": landmarks, registration and fitting";
    case StageKind::take:
      return "the takes of session " + session.name + " against its neutral, one array task per take";
    case StageKind::assemble:
      return "the assembly of session " + session.name + ": wrinkle regions, textures, glb, the model's manifest";
  }
  return "";
}

void sbatch_lines(std::ostream& s, const SessionJobs& session, StageKind kind, const ScriptOptions& o) {
  const StageResources r = stage_resources(kind);
  const std::string stage = kind == StageKind::take ? "takes" : to_string(kind);
  s << "#SBATCH --job-name=" << "facecap-" << session.name << "-" << stage << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  s << "#SBATCH --time=" << slurm_time(r.minutes) << "\n"
    << "#SBATCH --mem=" << r.memory_mb << "M\n"
    << "#SBATCH --cpus-per-task=" << r.cpus << "\n"
    << "#SBATCH --ntasks=1\n"
    // Slurm's own messages about the job (a time limit hit, a cancel); facecap's go to the log below.
    << "#SBATCH --output=" << (o.out / "logs" / session.name / ("slurm-" + stage + "-%A_%a.out")).string() << "\n"
    // A stage whose node went down is resubmitted by `facecap batch retry`, which knows what is done.
    << "#SBATCH --no-requeue\n";
}

}  // namespace

std::string stage_script(const SessionJobs& session, StageKind kind, const ScriptOptions& o) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# facecap batch: " << what_it_does(session, kind) << ".\n"
    << "# Written by `facecap batch submit`; see docs/cluster.md. sbatch adds --dependency (and --array for\n"
    << "# the takes) on its command line, as OUT/batch.json records.\n";
  sbatch_lines(s, session, kind, o);
  s << "set -euo pipefail\n";
  const fs::path logs = o.out / "logs" / session.name;
  std::string stage_flags = std::string("--stage ") + to_string(kind);
  std::string log = shell_quote((logs / (std::string(to_string(kind)) + ".log")).string());
  if (kind == StageKind::take) {
    s << "takes=(";
    for (std::size_t i = 0; i < session.stages.takes.size(); ++i) s << (i ? " " : "") << shell_quote(session.stages.takes[i]);
    s << ")\n"
      << "take=${takes[$SLURM_ARRAY_TASK_ID]}\n";
    stage_flags += " --take \"$take\"";
    log = shell_quote(logs.string() + "/take-") + "\"$take\".log";
  }
  s << "exec " << shell_quote(o.facecap) << " build --session " << shell_quote(session.folder.string()) << " --out "
    << shell_quote(session.model.string()) << " " << stage_flags << " >>" << log << " 2>&1\n";
  return s.str();
}

}  // namespace facecap::batch
