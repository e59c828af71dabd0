// `facecap session check|count|edit` and the subject id of `facecap sim session`, through the
// executable: the exit codes of docs/errors.md and the one-line messages.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facecap/session/session.h"
#include "facecap/session/session_store.h"
#include "facecap/core/file_io.h"
#include "session_fixtures.h"
#include "test_support.h"

namespace facecap::session {
namespace {
namespace fs = std::filesystem;
using test::run_facecap;

void make_session(const fs::path& dir) {
  SessionStore store(dir, fixtures::start_of({"neutral", "brow_raise"}));
  for (int i = 0; i < 2; ++i) {
    const PendingAttempt a = store.begin_attempt("neutral");
    write_file_atomic(a.dir / "photo.png", "photo " + std::to_string(i));
    store.commit_attempt(a);
  }
}

TEST(SessionCli, SubjectIdsThatWouldReachPathsAreRefusedWithExitTwo) {
  test::ScratchDir dir("session_cli_subject");
  for (const std::string subject : {"../../etc", "line\nbreak"}) {
    const auto r = run_facecap({"sim", "session", "--out", (dir / "s").string(), "--subject", subject});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err_lines().size(), 1u) << r.err;  // the newline is not echoed into a second line
    EXPECT_NE(r.err.find("--subject"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "s"));
  }
}

TEST(SessionCli, CheckCountAndEdit) {
  test::ScratchDir dir("session_cli");
  make_session(dir / "s");
  const std::string s = (dir / "s").string();
  auto r = run_facecap({"session", "check", s});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("sound"), std::string::npos) << r.out;

  r = run_facecap({"session", "count", s, "neutral", "1"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_session(dir / "s").counted("neutral")->number, 1);
  EXPECT_EQ(run_facecap({"session", "count", s, "neutral", "5"}).exit_code, 3);      // no such attempt
  EXPECT_EQ(run_facecap({"session", "count", s, "../../etc", "1"}).exit_code, 2);    // not a take of the plan

  test::write_text(dir / "landmarks.json", "{\"points\": []}");
  r = run_facecap({"session", "edit", s, "neutral", (dir / "landmarks.json").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_session(dir / "s").edits_for("neutral").count("landmarks.json"), 1u);

  r = run_facecap({"--json", "session", "check", s});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto sound = nlohmann::json::parse(r.out);
  EXPECT_EQ(sound["counted"]["neutral"], 1);
  EXPECT_EQ(sound["remaining"], nlohmann::json::array({"brow_raise"}));
}

TEST(SessionCli, CheckListsProblemsWithExitOneAndRefusesAFolderThatIsNoSession) {
  test::ScratchDir dir("session_cli_damage");
  make_session(dir / "s");
  write_file_atomic(dir / "s/takes/neutral/attempt-2/photo.png", "changed");
  const auto r = run_facecap({"--json", "session", "check", (dir / "s").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ok"], false);
  ASSERT_EQ(j["problems"].size(), 1u);
  EXPECT_NE(j["problems"][0].get<std::string>().find("attempt-2/photo.png"), std::string::npos);
  EXPECT_EQ(j["error"]["exit_code"], 1);

  const auto none = run_facecap({"session", "check", dir.path().string()});
  EXPECT_EQ(none.exit_code, 3) << none.err;
  EXPECT_NE(none.err.find("session.json"), std::string::npos) << none.err;
}

// A full disk through the executable: a file-size limit (util-linux's prlimit, RLIMIT_FSIZE; the
// executable ignores SIGXFSZ) stops an edit with exit 3 and one line naming the file; the session
// stays sound and takes the edit once the limit is gone.
TEST(SessionCli, AWriteLimitIsExitThreeAndTheSessionTakesTheEditAfterwards) {
  const fs::path prlimit = "/usr/bin/prlimit";
  if (!fs::exists(prlimit)) GTEST_SKIP() << prlimit << " is not installed (util-linux)";
  test::ScratchDir dir("session_cli_full");
  make_session(dir / "s");
  test::write_text(dir / "landmarks.json", std::string(1 << 20, ' ') + "{}");
  const std::vector<std::string> edit{"session", "edit", (dir / "s").string(), "neutral", (dir / "landmarks.json").string()};
  std::vector<std::string> limited{"--fsize=262144", test::facecap_executable().string()};
  limited.insert(limited.end(), edit.begin(), edit.end());
  const auto full = test::run_process(prlimit, limited);
  EXPECT_EQ(full.exit_code, 3) << full.err;
  ASSERT_EQ(full.err_lines().size(), 1u) << full.err;
  EXPECT_NE(full.err.find("landmarks.json"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("File too large"), std::string::npos) << full.err;
  EXPECT_TRUE(verify_session(dir / "s").empty());
  EXPECT_TRUE(read_session(dir / "s").edits.empty());
  EXPECT_EQ(check_session(dir / "s").leftovers, 0);  // the failed edit cleared its own files

  const auto r = run_facecap(edit);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_session(dir / "s").edits.size(), 1u);
  EXPECT_TRUE(verify_session(dir / "s").empty());
}

}  // namespace
}  // namespace facecap::session
