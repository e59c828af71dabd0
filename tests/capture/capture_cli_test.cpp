// facecap capture end to end on the virtual rig at 320x256 with the quick plan: unattended, driven
// by keys in a real terminal (tmux) as an operator would, resumed, in Japanese, and refusing
// subject ids that would reach paths.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "capture_support.h"
#include "facecap/core/file_io.h"
#include "facecap/core/rig.h"
#include "facecap/session/session.h"
#include "facecap/sim/virtual_rig.h"
#include "test_support.h"

namespace facecap {
namespace {
namespace fs = std::filesystem;
using test::run_facecap;
using test::run_process;

const char* const kUri = "sim://rig?size=320x256";

// The rig file a lab would have for the virtual rig at that size.
fs::path rig_file(const test::ScratchDir& dir) { return test::sim_rig_file(dir.path(), 320, 256); }

std::vector<std::string> capture_args(const fs::path& rig, const fs::path& session) {
  return test::quick_capture_args(rig, kUri, session);
}

TEST(CaptureCli, UnattendedCaptureCompletesWithQaStoredAndTheSessionChecks) {
  test::ScratchDir dir("capture_cli_yes");
  std::vector<std::string> args = capture_args(rig_file(dir), dir / "session");
  args.insert(args.begin(), "--json");
  args.push_back("--yes");
  const auto r = run_facecap(args, 600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["accepted"].size(), 4u);
  EXPECT_EQ(run_facecap({"session", "check", (dir / "session").string()}).exit_code, 0);
  const session::Session s = session::read_session(dir / "session");
  for (const char* take : {"neutral", "brow_raise", "mouth_open_wide", "eyes_close"}) {
    ASSERT_NE(s.counted(take), nullptr) << take;
    // Every attempt keeps its QA figures; the virtual subject's face is found and sharp.
    EXPECT_EQ(s.counted(take)->qa.at("face_found"), 1.0) << take;
    EXPECT_GT(s.counted(take)->qa.at("face_sharpness"), 20.0) << take;
  }
  EXPECT_TRUE(fs::exists(dir / "session/ground_truth/takes/eyes_close/head_pose.json"));
}

TEST(CaptureCli, SubjectIdsThatWouldReachPathsAndBadFlagsAreUsageErrors) {
  test::ScratchDir dir("capture_cli_bad");
  const fs::path rig = rig_file(dir);
  for (const std::string subject : {"../../etc", "a\nb"}) {
    std::vector<std::string> args = capture_args(rig, dir / "session");
    args[args.size() - 3] = subject;  // the value of --subject
    const auto r = run_facecap(args);
    EXPECT_EQ(r.exit_code, 2) << subject << ": " << r.err;
    EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  }
  std::vector<std::string> ja = capture_args(rig, dir / "session");
  ja.insert(ja.end(), {"--lang", "fr"});
  EXPECT_EQ(run_facecap(ja).exit_code, 2);
  std::vector<std::string> mixed = capture_args(rig, dir / "session");
  mixed[8] = "replay:///nowhere";  // the range finder is another device than the virtual camera
  EXPECT_EQ(run_facecap(mixed).exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "session" / "session.json"));  // nothing was started
}

// An operator at a terminal: tmux runs the command in a pseudo-terminal and types the keys.
class Terminal {
 public:
  explicit Terminal(std::string name) : name_(std::move(name)) {}
  ~Terminal() { tmux({"kill-session", "-t", name_}); }
  static bool available() { return run_process("/usr/bin/env", {"tmux", "-V"}).exit_code == 0; }

  void start(const std::vector<std::string>& command, const fs::path& exit_file) {
    std::string line;
    for (const auto& a : command) line += "'" + a + "' ";
    line += "; echo $? > '" + exit_file.string() + "'; sleep 600";
    ASSERT_EQ(tmux({"new-session", "-d", "-s", name_, "-x", "200", "-y", "60", "sh", "-c", line}), 0);
  }
  // Waits until the screen has shown `text` `times` times in all (the pane's history included).
  bool wait_for(const std::string& text, int times, double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      if (count(screen(), text) >= times) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return false;
  }
  void press(const std::string& key) { tmux({"send-keys", "-t", name_, key}); }
  std::string screen() {
    return run_process("/usr/bin/env", {"tmux", "capture-pane", "-p", "-J", "-S", "-1000", "-t", name_}).out;
  }

 private:
  static int count(const std::string& s, const std::string& what) {
    int n = 0;
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
  }
  int tmux(const std::vector<std::string>& args) {
    std::vector<std::string> all{"tmux"};
    all.insert(all.end(), args.begin(), args.end());
    return run_process("/usr/bin/env", all).exit_code;
  }
  std::string name_;
};

int exit_code_in(const fs::path& file, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (fs::exists(file) && fs::file_size(file) > 0) return std::stoi(read_file(file));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return -1;
}

// Retake, accept, skip, quit; then resumed in Japanese, accepting the rest: the session holds the
// operator's choices and asks again for what was skipped and what was left at the quit.
TEST(CaptureCli, AnOperatorAtATerminalRetakesSkipsQuitsAndResumesInJapanese) {
  if (!Terminal::available()) GTEST_SKIP() << "tmux is not installed (scripts/debian-packages.txt)";
  test::ScratchDir dir("capture_cli_tmux");
  const fs::path rig = rig_file(dir), session = dir / "session";
  std::vector<std::string> command{test::facecap_executable().string()};
  const auto args = capture_args(rig, session);
  command.insert(command.end(), args.begin(), args.end());
  {
    Terminal t("facecap-capture-test-1");
    t.start(command, dir / "exit1");
    const std::string prompt = "[s]kip  [q]uit > ";
    ASSERT_TRUE(t.wait_for(prompt, 1, 120)) << t.screen();
    t.press("r");  // neutral again
    ASSERT_TRUE(t.wait_for("attempt 2/2", 1, 120)) << t.screen();
    ASSERT_TRUE(t.wait_for(prompt, 2, 120)) << t.screen();
    t.press("a");
    ASSERT_TRUE(t.wait_for(prompt, 3, 120)) << t.screen();
    t.press("s");  // brow_raise
    ASSERT_TRUE(t.wait_for(prompt, 4, 120)) << t.screen();
    t.press("q");  // at mouth_open_wide
    EXPECT_EQ(exit_code_in(dir / "exit1", 60), 0) << t.screen();
  }
  session::Session s = session::read_session(session);
  EXPECT_EQ(s.counted("neutral")->number, 2);
  EXPECT_EQ(s.remaining(), (std::vector<std::string>{"brow_raise", "mouth_open_wide", "eyes_close"}));
  {
    Terminal t("facecap-capture-test-2");
    std::vector<std::string> resumed = command;
    resumed.insert(resumed.end(), {"--lang", "ja"});
    t.start(resumed, dir / "exit2");
    const std::string prompt = "[q] 終了 > ";
    for (int i = 1; i <= 3; ++i) {
      ASSERT_TRUE(t.wait_for(prompt, i, 120)) << t.screen();
      t.press("a");
    }
    EXPECT_EQ(exit_code_in(dir / "exit2", 60), 0) << t.screen();
    const std::string screen = t.screen();
    EXPECT_NE(screen.find("眉を上げてください"), std::string::npos) << screen;
  }
  s = session::read_session(session);
  EXPECT_TRUE(s.remaining().empty());
  EXPECT_EQ(s.counted("brow_raise")->number, 2);  // the skipped first attempt is kept, not counted
  EXPECT_EQ(run_facecap({"session", "check", session.string()}).exit_code, 0);
}

}  // namespace
}  // namespace facecap
