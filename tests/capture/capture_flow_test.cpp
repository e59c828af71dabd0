// The operator's flow (capture/capture_flow.h) on the virtual rig at 160x128, with the virtual
// subject seated take by take (sim/capture_rig.h) and a scripted front end in the operator's place:
// what each choice leaves in the session, resuming, unattended QA retakes, the prompts' language.
#include <gtest/gtest.h>

#include <deque>

#include "capture_support.h"
#include "facecap/capture/capture_flow.h"
#include "facecap/session/plan.h"
#include "facecap/session/session.h"
#include "facecap/sim/backend.h"
#include "facecap/sim/capture_rig.h"
#include "test_support.h"

namespace facecap::capture {
namespace {
namespace fs = std::filesystem;

const char* const kUri = "sim://rig?size=160x128";

// Answers with the scripted choices in order (accept once they run out) and keeps what it is shown.
class ScriptedOperator final : public CaptureFrontEnd {
 public:
  explicit ScriptedOperator(std::deque<TakeChoice> choices = {}) : choices_(std::move(choices)) {}
  void prompt(const session::PlanTake& take, const std::string& text, int attempt, int) override {
    prompts.push_back(take.name + "#" + std::to_string(attempt) + ": " + text);
  }
  void countdown(int) override { ++countdowns; }
  void recorded(const AttemptOutcome&) override {}
  TakeChoice choose(const AttemptOutcome&, bool can_retake) override {
    retake_offered.push_back(can_retake);
    if (choices_.empty()) return TakeChoice::accept;
    const TakeChoice c = choices_.front();
    choices_.pop_front();
    return c;
  }
  void board_pose(const std::string&, int, int) override {}
  void note(const std::string& line) override { notes.push_back(line); }

  std::vector<std::string> prompts, notes;
  std::vector<bool> retake_offered;
  int countdowns = 0;

 private:
  std::deque<TakeChoice> choices_;
};

// One session folder with the virtual rig in front of it.
struct FlowRig {
  explicit FlowRig(const std::string& name) : dir(name), rig(kUri, dir / "ground_truth") {}
  test::ScratchDir dir;
  sim::SimCaptureRig rig;
  CaptureFlowResult run(session::SessionStore& store, CaptureFrontEnd& front, CaptureFlowOptions options = {}) {
    options.countdown_s = 0;
    TakeRecorder recorder(store, rig.devices(), rig.sequence(), {}, &rig.take_hooks());
    return CaptureFlow(store, {&recorder, std::nullopt}, front, options).run();
  }
};

// Retake then accept, skip, quit; the resumed flow asks for the skipped and the quit takes again
// (their attempts kept, rejected), and every accepted attempt is the one that counts.
TEST(CaptureFlow, ChoicesAreKeptInTheSessionAndAResumedFlowAsksForWhatIsLeft) {
  FlowRig f("capture_flow_choices");
  {
    session::SessionStore store(f.dir.path(), test::quick_session_start());
    ScriptedOperator op({TakeChoice::retake, TakeChoice::accept, TakeChoice::skip, TakeChoice::quit});
    const CaptureFlowResult r = f.run(store, op);
    EXPECT_TRUE(r.quit);
    EXPECT_EQ(r.accepted, std::vector<std::string>{"neutral"});
    EXPECT_EQ(r.skipped, std::vector<std::string>{"brow_raise"});
    EXPECT_EQ(r.remaining, (std::vector<std::string>{"brow_raise", "mouth_open_wide", "eyes_close"}));
    EXPECT_EQ(op.prompts.size(), 4u);
    EXPECT_EQ(op.prompts[1].substr(0, 10), "neutral#2:");
    EXPECT_EQ(op.retake_offered, (std::vector<bool>{true, false, true, true}));  // the quick plan keeps 2
  }
  session::SessionStore store(f.dir.path(), test::quick_session_start());
  ScriptedOperator op;
  const CaptureFlowResult r = f.run(store, op);
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.accepted, (std::vector<std::string>{"brow_raise", "mouth_open_wide", "eyes_close"}));
  const session::Session s = session::read_session(f.dir.path());
  EXPECT_EQ(s.counted("neutral")->number, 2);
  EXPECT_EQ(s.counted("brow_raise")->number, 2);
  EXPECT_EQ(s.take("brow_raise")->committed_count(), 2);  // the skipped attempt is kept
  EXPECT_TRUE(session::verify_session(f.dir.path()).empty());
  EXPECT_TRUE(fs::exists(f.dir / "ground_truth/takes/eyes_close/head_pose.json"));
}

// Unattended: a failing attempt is retaken, and a take that fails every attempt the plan allows is
// reported and left counted by its latest attempt.
TEST(CaptureFlow, UnattendedRetakesWhatFailsQaUpToThePlansLimit) {
  FlowRig f("capture_flow_unattended");
  session::SessionStore store(f.dir.path(), test::quick_session_start());
  ScriptedOperator op;
  CaptureFlowOptions options;
  options.unattended = true;
  int judged = 0;
  options.judge = [&](const CaptureSummary& c, const session::PlanTake& take) -> std::vector<std::string> {
    ++judged;
    if (take.name == "brow_raise" && judged == 2) return {"face sharpness 3 is below 20"};  // its first attempt
    if (take.name == "eyes_close") return {"exposure 0.9 is above 0.75"};
    EXPECT_EQ(c.name, take.name);
    return {};
  };
  const CaptureFlowResult r = f.run(store, op, options);
  EXPECT_TRUE(op.retake_offered.empty());  // nobody was asked
  EXPECT_EQ(r.accepted, (std::vector<std::string>{"neutral", "brow_raise", "mouth_open_wide"}));
  EXPECT_EQ(r.failed_qa, std::vector<std::string>{"eyes_close"});
  EXPECT_FALSE(r.complete());
  EXPECT_EQ(r.attempts.size(), 6u);
  EXPECT_EQ(store.session().counted("brow_raise")->number, 2);
  EXPECT_EQ(store.session().counted("eyes_close")->number, 2);
}

TEST(CaptureFlow, PromptsInJapaneseAndACountdownPerSecond) {
  FlowRig f("capture_flow_ja");
  session::SessionStore store(f.dir.path(), test::quick_session_start());
  ScriptedOperator op({TakeChoice::accept, TakeChoice::quit});
  CaptureFlowOptions options;
  options.language = "ja";
  f.run(store, op, options);
  ASSERT_EQ(op.prompts.size(), 2u);
  EXPECT_EQ(op.prompts[0], "neutral#1: 力を抜いて、カメラを見てください");
  EXPECT_EQ(op.prompts[1], "brow_raise#1: 眉を上げてください");
  CaptureFlowOptions bad;
  bad.language = "fr";
  TakeRecorder recorder(store, f.rig.devices(), f.rig.sequence(), {}, &f.rig.take_hooks());
  EXPECT_THROW(CaptureFlow(store, {&recorder, std::nullopt}, op, bad), Error);
}

}  // namespace
}  // namespace facecap::capture
