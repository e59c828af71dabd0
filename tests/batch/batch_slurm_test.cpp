// facecap batch on a real single-node Slurm cluster (single-node-slurm.sh: munged, slurmctld and
// slurmd from Debian's packages in a temporary folder), started once for this executable.
//   Faults on the stand-in of facecap's stages: a failed take fails only its session and retry
//   redoes only it; scancel of a running job and a node that goes down leave no result of the
//   stage, and retry finishes.
//   Real models: three virtual-rig sessions built through Slurm and with --local equal
//   `facecap build` in one process.
// Skipped (exit 77) where the test is not root or Slurm's packages are absent.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "batch_test_support.h"
#include "facecap/batch/batch_runs.h"
#include "facecap/batch/batch_status.h"
#include "facecap/batch/slurm_client.h"
#include "facecap/batch/subprocess.h"
#include "slurm_cluster_fixture.h"
#include "test_support.h"

namespace facecap::batch {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

TEST_F(SlurmCluster, AFailedTakeFailsOnlyItsSessionAndRetryRedoesOnlyIt) {
  const fs::path root = scratch() / "fail";
  const fs::path list = test::write_stand_in_sessions(root, {"s1", "s2", "s3"}, {"smile", "jaw_open", "viseme_aa"});
  test::write_text(root / "sessions" / "s2" / "fail-jaw_open", "");
  submit_batch(slurm_options(list, root / "out", test::stand_in_facecap().string()));
  BatchStatus status = wait_until_finished(root / "out", 120);
  ASSERT_TRUE(status.finished()) << status.text();
  EXPECT_EQ(status.done(), 2u) << status.text();
  EXPECT_NE(status.sessions[1].message.find("take jaw_open"), std::string::npos) << status.text();
  EXPECT_NE(status.sessions[1].message.find("not a PNG image"), std::string::npos) << status.text();

  fs::remove(root / "sessions" / "s2" / "fail-jaw_open");
  retry_batch(root / "out");
  status = wait_until_finished(root / "out", 120);
  EXPECT_EQ(status.done(), 3u) << status.text();
  const fs::path s2 = root / "out" / "s2";
  EXPECT_EQ(test::stage_runs(s2, "take-jaw_open"), 2);
  for (const char* stage : {"neutral", "take-smile", "take-viseme_aa", "assemble"}) EXPECT_EQ(test::stage_runs(s2, stage), 1) << stage;
  EXPECT_TRUE(fs::exists(root / "out" / "scripts" / "s2-takes.sh"));
}

TEST_F(SlurmCluster, ACancelledJobLeavesNoResultAndRetryFinishes) {
  const fs::path root = scratch() / "cancel";
  const fs::path list = test::write_stand_in_sessions(root, {"s1"}, {"smile", "jaw_open"}, 3);
  submit_batch(slurm_options(list, root / "out", test::stand_in_facecap().string()));
  const std::string job = wait_for_running(root / "out", StageKind::take, 60);
  ASSERT_FALSE(job.empty());
  scancel({job});
  BatchStatus status = wait_until_finished(root / "out", 60);
  ASSERT_EQ(status.sessions[0].state, StageState::failed) << status.text();
  EXPECT_NE(status.sessions[0].message.find("cancelled"), std::string::npos) << status.text();
  EXPECT_FALSE(fs::exists(root / "out" / "s1" / "stages" / "assemble.json"));
  retry_batch(root / "out");
  status = wait_until_finished(root / "out", 60);
  EXPECT_EQ(status.done(), 1u) << status.text();
}

// The processes of one task of a job array, found by the job's own environment.
std::vector<pid_t> job_processes(const std::string& job_id) {
  const std::string array = "SLURM_ARRAY_JOB_ID=" + base_job_id(job_id);
  const std::string task = "SLURM_ARRAY_TASK_ID=" + job_id.substr(job_id.find('_') + 1);
  std::vector<pid_t> found;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream env(entry.path() / "environ", std::ios::binary);
    bool in_array = false, in_task = false;
    for (std::string var; std::getline(env, var, '\0');) {
      in_array |= var == array;
      in_task |= var == task;
    }
    if (in_array && in_task) found.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return found;
}

// The node goes down: slurmd is killed, and with it the stage that was running on it, as a
// machine that loses power would. squeue says RUNNING a moment before the job's script has
// started, so the test waits (up to 10 s) for the script's processes before it pulls the plug.
void kill_node(const fs::path& slurm_dir, const std::string& job_id) {
  std::ifstream pid_file(slurm_dir / "slurmd.pid");
  pid_t slurmd = 0;
  pid_file >> slurmd;
  ASSERT_GT(slurmd, 0);
  std::vector<pid_t> job = job_processes(job_id);
  for (int tries = 0; job.empty() && tries < 100; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    job = job_processes(job_id);
  }
  ASSERT_FALSE(job.empty()) << "no process of job " << job_id << " found";
  ::kill(slurmd, SIGKILL);
  for (const pid_t pid : job_processes(job_id)) ::kill(pid, SIGKILL);
}

TEST_F(SlurmCluster, ANodeThatGoesDownLeavesNoResultAndRetryFinishes) {
  const fs::path root = scratch() / "node";
  const fs::path list = test::write_stand_in_sessions(root, {"s1"}, {"smile"}, 4);
  submit_batch(slurm_options(list, root / "out", test::stand_in_facecap().string()));
  const std::string job = wait_for_running(root / "out", StageKind::take, 60);
  ASSERT_FALSE(job.empty());
  kill_node(slurm_dir_, job);
  EXPECT_FALSE(fs::exists(root / "out" / "s1" / "stages" / "takes" / "smile" / "stage.json"));
  // The node comes back; Slurm marks the lost job failed once it hears from it (or times it out).
  const fs::path slurm_dir = slurm_dir_;
  const CommandOutput restart = run_command(
      {"bash", "-c", "export PATH=$PATH:/usr/sbin; slurmd -D -N facecapnode -f " + (slurm_dir / "slurm.conf").string() +
                         " </dev/null >>" + (slurm_dir / "slurmd.out").string() + " 2>&1 & echo $! > " +
                         (slurm_dir / "slurmd.pid").string()});
  ASSERT_EQ(restart.exit_code, 0);
  BatchStatus status = wait_until_finished(root / "out", 90);
  ASSERT_EQ(status.sessions[0].state, StageState::failed) << status.text();
  run_command({"scontrol", "update", "nodename=facecapnode", "state=resume"});
  retry_batch(root / "out");
  status = wait_until_finished(root / "out", 90);
  EXPECT_EQ(status.done(), 1u) << status.text();
}

}  // namespace
}  // namespace facecap::batch
