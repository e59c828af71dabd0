#include "facecap/batch/slurm_client.h"

#include <set>
#include <sstream>

#include "facecap/batch/subprocess.h"
#include "facecap/core/error.h"

namespace facecap::batch {
namespace {

std::string first_line(const std::string& text) {
  const auto start = text.find_first_not_of(" \n");
  if (start == std::string::npos) return "";
  return text.substr(start, text.find('\n', start) - start);
}

std::map<std::string, std::string> key_values(const std::string& line) {
  std::map<std::string, std::string> out;
  std::istringstream in(line);
  std::string token;
  while (in >> token)
    if (const auto eq = token.find('='); eq != std::string::npos) out.emplace(token.substr(0, eq), token.substr(eq + 1));
  return out;
}

// "3", "0-4%2", "1,3,5-6" as task numbers.
std::vector<std::string> task_ids(const std::string& spec) {
  std::vector<std::string> out;
  std::istringstream in(spec.substr(0, spec.find('%')));
  std::string part;
  while (std::getline(in, part, ',')) {
    const auto dash = part.find('-');
    try {
      if (dash == std::string::npos) {
        out.push_back(std::to_string(std::stoi(part)));
        continue;
      }
      for (int t = std::stoi(part.substr(0, dash)); t <= std::stoi(part.substr(dash + 1)); ++t)
        out.push_back(std::to_string(t));
    } catch (const std::exception&) {
      // A form this reader does not know is left out: status then falls back on the disk.
    }
  }
  return out;
}

}  // namespace

bool slurm_installed() { return find_program("sbatch").has_value(); }

std::string sbatch(const std::vector<std::string>& flags, const std::filesystem::path& script) {
  std::vector<std::string> argv{"sbatch", "--parsable"};
  argv.insert(argv.end(), flags.begin(), flags.end());
  argv.push_back(script.string());
  const CommandOutput r = run_command(argv);
  const std::string id = first_line(r.out).substr(0, first_line(r.out).find(';'));  // "ID;CLUSTER"
  if (r.exit_code != 0 || id.empty())
    throw Error(ErrorKind::device_not_found, "sbatch", "refused " + script.string() + ": " + first_line(r.err));
  return id;
}

std::map<std::string, SlurmJobState> parse_squeue_jobs(const std::string& text) {
  std::map<std::string, SlurmJobState> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto a = line.find('|');
    const auto b = a == std::string::npos ? a : line.find('|', a + 1);
    if (b == std::string::npos) continue;
    out[line.substr(0, a)] = {line.substr(a + 1, b - a - 1), line.substr(b + 1)};
  }
  return out;
}

std::map<std::string, SlurmJobState> parse_scontrol_jobs(const std::string& text) {
  std::map<std::string, SlurmJobState> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto kv = key_values(line);
    const auto id = kv.find("JobId"), state = kv.find("JobState");
    if (id == kv.end() || state == kv.end()) continue;
    const std::string reason = kv.count("Reason") ? kv.at("Reason") : "";
    const auto array = kv.find("ArrayJobId"), task = kv.find("ArrayTaskId");
    if (array == kv.end() || task == kv.end()) {
      out[id->second] = {state->second, reason};
      continue;
    }
    for (const auto& t : task_ids(task->second)) out[array->second + "_" + t] = {state->second, reason};
  }
  return out;
}

std::string base_job_id(const std::string& job_id) { return job_id.substr(0, job_id.find('_')); }

std::map<std::string, SlurmJobState> query_jobs(const std::vector<std::string>& job_ids) {
  const std::set<std::string> wanted(job_ids.begin(), job_ids.end());
  std::map<std::string, SlurmJobState> found;
  const CommandOutput queue = run_command({"squeue", "-h", "-r", "-o", "%i|%T|%r"});
  if (queue.exit_code == 0)
    for (auto& [id, s] : parse_squeue_jobs(queue.out))
      if (wanted.count(id)) found[id] = s;
  std::set<std::string> asked;
  for (const auto& id : wanted) {
    if (found.count(id) || !asked.insert(base_job_id(id)).second) continue;
    const CommandOutput shown = run_command({"scontrol", "show", "job", "-o", base_job_id(id)});
    if (shown.exit_code != 0) continue;  // forgotten by Slurm
    for (auto& [sid, s] : parse_scontrol_jobs(shown.out))
      if (wanted.count(sid) && !found.count(sid)) found[sid] = s;
  }
  return found;
}

void scancel(const std::vector<std::string>& job_ids) {
  if (job_ids.empty()) return;
  std::vector<std::string> argv{"scancel"};
  argv.insert(argv.end(), job_ids.begin(), job_ids.end());
  run_command(argv);
}

}  // namespace facecap::batch
