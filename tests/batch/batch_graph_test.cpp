// The batch layer without a cluster: the session list, the stage list, the scripts, Slurm's
// answers as text, the local pool, and a whole local batch on the stand-in of facecap's stages
// (stand_in_facecap.sh) with a failing take and its retry.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "batch_test_support.h"
#include "facecap/batch/batch_runs.h"
#include "facecap/batch/batch_status.h"
#include "facecap/batch/job_graph.h"
#include "facecap/batch/local_runner.h"
#include "facecap/batch/slurm_client.h"
#include "facecap/batch/slurm_scripts.h"
#include "facecap/batch/subprocess.h"
#include "facecap/core/file_io.h"
#include "test_support.h"

namespace facecap::batch {
namespace {
namespace fs = std::filesystem;
using test::ScratchDir;
using test::thrown_kind;

TEST(BatchSessionList, SkipsCommentsAndRefusesTwoSessionsOfOneName) {
  ScratchDir dir("batch_list");
  fs::create_directories(dir / "a" / "s1");
  fs::create_directories(dir / "b" / "s1");
  test::write_text(dir / "ok.txt", "# two\n\n" + (dir / "a" / "s1").string() + "/\n  " + (dir / "b").string() + "  \n");
  const auto folders = read_session_list(dir / "ok.txt");
  ASSERT_EQ(folders.size(), 2u);
  EXPECT_EQ(folders[0], dir / "a" / "s1");
  EXPECT_EQ(folders[1], dir / "b");
  test::write_text(dir / "twice.txt", (dir / "a" / "s1").string() + "\n" + (dir / "b" / "s1").string() + "\n");
  EXPECT_EQ(thrown_kind([&] { read_session_list(dir / "twice.txt"); }), ErrorKind::usage);
  test::write_text(dir / "missing.txt", (dir / "nowhere").string() + "\n");
  EXPECT_EQ(thrown_kind([&] { read_session_list(dir / "missing.txt"); }), ErrorKind::file_not_found);
  test::write_text(dir / "empty.txt", "# nothing\n");
  EXPECT_EQ(thrown_kind([&] { read_session_list(dir / "empty.txt"); }), ErrorKind::usage);
}

TEST(BatchStageList, ReadsTheListAndRefusesOtherDocuments) {
  const StageList l = parse_stage_list(
      R"({"format":"facecap-build-stages","version":1,"session":"s","neutral":"neutral","takes":["smile","jaw_open"],"skipped":[{"take":"brow_knit","why":"no scan"}]})",
      "s");
  EXPECT_EQ(l.neutral, "neutral");
  EXPECT_EQ(l.takes, (std::vector<std::string>{"smile", "jaw_open"}));
  EXPECT_EQ(l.skipped, (std::vector<std::string>{"brow_knit"}));
  EXPECT_EQ(thrown_kind([] { parse_stage_list("{", "s"); }), ErrorKind::malformed);
  EXPECT_EQ(thrown_kind([] { parse_stage_list(R"({"format":"facecap-build-report"})", "s"); }), ErrorKind::malformed);
  EXPECT_EQ(thrown_kind([] { parse_stage_list(R"({"format":"facecap-build-stages","version":2,"neutral":"n"})", "s"); }),
            ErrorKind::unsupported_version);
  EXPECT_EQ(thrown_kind([] { parse_stage_list(R"({"format":"facecap-build-stages","version":1,"neutral":"n","takes":[3]})", "s"); }),
            ErrorKind::malformed);
}

// Lines as Slurm 22.05 prints them (shortened to the fields read).
TEST(BatchSlurmAnswers, SpreadsArrayRecordsOverTheirTasks) {
  const auto jobs = parse_scontrol_jobs(
      "JobId=7 ArrayJobId=5 ArrayTaskId=2 JobName=x JobState=FAILED Reason=NonZeroExitCode Dependency=(null)\n"
      "JobId=5 ArrayJobId=5 ArrayTaskId=3-4%2 JobName=x JobState=PENDING Reason=JobArrayTaskLimit\n"
      "JobId=9 JobName=y JobState=CANCELLED Reason=DependencyNeverSatisfied\n");
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs.at("5_2").state, "FAILED");
  EXPECT_EQ(jobs.at("5_3").reason, "JobArrayTaskLimit");
  EXPECT_EQ(jobs.at("5_4").state, "PENDING");
  EXPECT_EQ(jobs.at("9").reason, "DependencyNeverSatisfied");
  const auto queue = parse_squeue_jobs("5_3|PENDING|JobArrayTaskLimit\n9|RUNNING|None\nbroken line\n");
  ASSERT_EQ(queue.size(), 2u);
  EXPECT_EQ(queue.at("9").state, "RUNNING");
  EXPECT_EQ(base_job_id("5_3"), "5");
}

SessionJobs two_take_session(const fs::path& root) {
  SessionJobs s;
  s.name = "s1";
  s.folder = root / "sessions" / "s1";
  s.model = root / "out" / "s1";
  s.stages.neutral = "neutral";
  s.stages.takes = {"smile", "jaw_open"};
  return s;
}

// The takes' script is the one an admin reads and sbatch runs: its #SBATCH lines and, run by hand
// with an array index, the stage of that take.
TEST(BatchSlurmScripts, TheTakesScriptRunsTheTakeOfItsArrayIndex) {
  ScratchDir dir("batch_script");
  test::write_stand_in_sessions(dir.path(), {"s1"}, {"smile", "jaw_open"});
  const SessionJobs s = two_take_session(dir.path());
  const std::string text = stage_script(s, StageKind::take, {test::stand_in_facecap().string(), "lab", dir / "out"});
  EXPECT_NE(text.find("#SBATCH --partition=lab\n"), std::string::npos);
  EXPECT_NE(text.find("#SBATCH --time="), std::string::npos);
  EXPECT_NE(text.find("#SBATCH --mem="), std::string::npos);
  EXPECT_NE(text.find("takes=('smile' 'jaw_open')"), std::string::npos);
  EXPECT_NE(text.find("--stage take --take \"$take\""), std::string::npos);
  fs::create_directories(dir / "out" / "logs" / "s1");
  write_file_atomic(dir / "takes.sh", stage_script(s, StageKind::neutral, {test::stand_in_facecap().string(), "", dir / "out"}));
  ASSERT_EQ(run_command({"bash", (dir / "takes.sh").string()}).exit_code, 0);
  write_file_atomic(dir / "takes.sh", text);
  const CommandOutput r = run_command({"env", "SLURM_ARRAY_TASK_ID=1", "bash", (dir / "takes.sh").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(stage_done(s, {StageKind::take, "jaw_open"}));
  EXPECT_FALSE(stage_done(s, {StageKind::take, "smile"}));
}

// Each job records how many of the pool's jobs are running while it does (a marker file each).
LocalJob counting_job(const fs::path& dir, int i, std::vector<std::size_t> after, bool fail = false) {
  const std::string marker = (dir / "running" / std::to_string(i)).string();
  const std::string script = "mkdir -p " + (dir / "running").string() + " && touch " + marker + " && ls " +
                             (dir / "running").string() + " | wc -l > " + (dir / ("count-" + std::to_string(i))).string() +
                             " && sleep 0.3 && rm " + marker + (fail ? " && exit 3" : "");
  return {{"sh", "-c", script}, dir / "logs" / (std::to_string(i) + ".log"), std::move(after)};
}

int count_of(const fs::path& dir, int i) {
  std::ifstream in(dir / ("count-" + std::to_string(i)));
  int n = -1;
  in >> n;
  return n;
}

TEST(BatchLocalPool, RunsAtMostNAtOnceAndBlocksWhatWaitsOnAFailure) {
  ScratchDir dir("batch_pool");
  // 0 and 1 independent; 2 fails; 3 waits on 2 (blocked); 4 waits on 0 and 1.
  std::vector<LocalJob> jobs{counting_job(dir.path(), 0, {}), counting_job(dir.path(), 1, {}),
                             counting_job(dir.path(), 2, {}, true), counting_job(dir.path(), 3, {2}),
                             counting_job(dir.path(), 4, {0, 1})};
  std::size_t most_running = 0;
  const auto codes = run_local_graph(jobs, 2, [&](const LocalProgress& p) { most_running = std::max(most_running, p.running); });
  EXPECT_EQ(codes, (std::vector<int>{0, 0, 3, -1, 0}));
  EXPECT_LE(most_running, 2u);
  for (int i : {0, 1, 2, 4}) EXPECT_LE(count_of(dir.path(), i), 2) << "job " << i;
  EXPECT_FALSE(fs::exists(dir / "count-3")) << "a job behind a failure ran";
  EXPECT_EQ(thrown_kind([&] { run_local_graph(jobs, 0); }), ErrorKind::usage);
}

SubmitOptions local_options(const fs::path& list, const fs::path& out) {
  SubmitOptions o;
  o.sessions = list;
  o.out = out;
  o.facecap = test::stand_in_facecap().string();
  o.local = true;
  o.jobs = 2;
  return o;
}

// A bad take fails its session only, naming the take; retry after the fix runs that take and the
// assembly, and nothing that was done.
TEST(BatchLocal, AFailedTakeFailsOnlyItsSessionAndRetryRedoesOnlyIt) {
  ScratchDir dir("batch_local");
  const fs::path list = test::write_stand_in_sessions(dir.path(), {"s1", "s2", "s3"}, {"smile", "jaw_open", "viseme_aa"});
  test::write_text(dir / "sessions" / "s2" / "fail-jaw_open", "");
  submit_batch(local_options(list, dir / "out"));
  BatchStatus status = batch_status(read_batch_record(dir / "out"));
  ASSERT_EQ(status.sessions.size(), 3u);
  EXPECT_TRUE(status.finished());
  EXPECT_EQ(status.done(), 2u);
  EXPECT_EQ(status.sessions[1].state, StageState::failed);
  EXPECT_NE(status.sessions[1].message.find("take jaw_open"), std::string::npos) << status.sessions[1].message;
  EXPECT_NE(status.sessions[1].message.find("not a PNG image"), std::string::npos) << status.sessions[1].message;
  EXPECT_EQ(status.sessions[1].stages.back().state, StageState::blocked);

  fs::remove(dir / "sessions" / "s2" / "fail-jaw_open");
  retry_batch(dir / "out");
  status = batch_status(read_batch_record(dir / "out"));
  EXPECT_EQ(status.done(), 3u);
  const fs::path s2 = dir / "out" / "s2";
  EXPECT_EQ(test::stage_runs(s2, "take-jaw_open"), 2);
  for (const char* stage : {"neutral", "take-smile", "take-viseme_aa", "assemble"}) EXPECT_EQ(test::stage_runs(s2, stage), 1) << stage;
  EXPECT_EQ(test::stage_runs(dir / "out" / "s1", "take-jaw_open"), 1);
  EXPECT_EQ(thrown_kind([&] { submit_batch(local_options(list, dir / "out")); }), ErrorKind::usage);
}

TEST(BatchRecordFile, RefusesWhatIsNotABatch) {
  ScratchDir dir("batch_record");
  EXPECT_EQ(thrown_kind([&] { read_batch_record(dir.path()); }), ErrorKind::file_not_found);
  test::write_text(dir / "batch.json", R"({"format":"facecap-batch","version":1,"scheduler":"pbs","facecap":"/x","sessions":[]})");
  EXPECT_EQ(thrown_kind([&] { read_batch_record(dir.path()); }), ErrorKind::malformed);
  test::write_text(dir / "batch.json", "[1,2");
  EXPECT_EQ(thrown_kind([&] { read_batch_record(dir.path()); }), ErrorKind::malformed);
}

}  // namespace
}  // namespace facecap::batch
