#pragma once
// A single-node Slurm cluster for one test executable (single-node-slurm.sh: munged, slurmctld
// and slurmd from Debian's packages in a temporary folder), started before its first test and
// stopped, its jobs cancelled first, after its last. Tests are skipped (exit 77) where the
// executable is not root or Slurm's packages are absent.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "facecap/batch/batch_runs.h"
#include "facecap/batch/batch_status.h"
#include "facecap/batch/subprocess.h"
#include "test_support.h"

namespace facecap::batch {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline const fs::path kClusterScript = fs::path(FACECAP_BATCH_TEST_DIR) / "single-node-slurm.sh";

class SlurmCluster : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScratchDir("batch_slurm_cluster");
    // slurmd makes a Unix socket per job step in its spool folder, and a socket's path has room
    // for 107 bytes only: the cluster lives in a short folder of its own.
    char folder[] = "/tmp/facecap-slurm-XXXXXX";
    if (!mkdtemp(folder)) {
      failure_ = "cannot make the cluster's folder";
      return;
    }
    slurm_dir_ = folder;
    const CommandOutput r = run_command({"bash", kClusterScript.string(), "start", slurm_dir_.string()});
    if (r.exit_code == 77) skip_ = "no Slurm cluster here: " + r.err;
    else if (r.exit_code != 0) failure_ = "the cluster did not start: " + r.err;
    ::setenv("SLURM_CONF", (slurm_dir_ / "slurm.conf").c_str(), 1);
  }
  static void TearDownTestSuite() {
    if (!slurm_dir_.empty()) {
      run_command({"bash", kClusterScript.string(), "stop", slurm_dir_.string()});
      std::error_code ec;
      fs::remove_all(slurm_dir_, ec);
    }
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    ASSERT_TRUE(failure_.empty()) << failure_;
  }

  static fs::path scratch() { return dir_->path(); }

  // Polls `status` until every session is done or failed (or `limit_s` passes).
  static BatchStatus wait_until_finished(const fs::path& out, double limit_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(limit_s);
    for (;;) {
      BatchStatus status = batch_status(read_batch_record(out));
      if (status.finished() || Clock::now() > deadline) return status;
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
  }

  // The first Slurm job of the batch that runs, once one does.
  static std::string wait_for_running(const fs::path& out, StageKind kind, double limit_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(limit_s);
    while (Clock::now() < deadline) {
      for (const auto& s : batch_status(read_batch_record(out)).sessions)
        for (const auto& st : s.stages)
          if (st.state == StageState::running && st.stage.kind == kind) return st.job_id;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return "";
  }

  static SubmitOptions slurm_options(const fs::path& list, const fs::path& out, const std::string& facecap) {
    SubmitOptions o;
    o.sessions = list;
    o.out = out;
    o.facecap = facecap;
    o.partition = "facecap";
    o.throttle = 2;
    return o;
  }

  static inline test::ScratchDir* dir_ = nullptr;
  static inline fs::path slurm_dir_;
  static inline std::string skip_, failure_;
};

}  // namespace facecap::batch
