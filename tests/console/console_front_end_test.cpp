// The browser's front end of capture's flow without devices: a thread plays the flow's part
// (calls the CaptureFrontEnd methods holding the flow lock), the test plays the page's (act, stop)
// and the preview's (try_while_flow_idle).
//
// A test that fails stops the front end before it ends (StopOnExit), so the flow's thread never
// waits for an operator who is gone.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "facecap/console/web_front_end.h"
#include "facecap/core/error.h"
#include "facecap/session/plan.h"
#include "test_support.h"

namespace facecap::console {
namespace {

class ConsoleFrontEndTest : public ::testing::Test {
 protected:
  ConsoleFrontEndTest() {
    session::SessionStart start;
    start.subject = "S001";
    start.operator_name = "tester";
    start.plan_text = session::builtin_plan_text("quick");
    store = std::make_unique<session::SessionStore>(dir / "session", start);
    front = std::make_unique<WebFrontEnd>(events, *store, "ja");
    take = *store->session().plan.find("neutral");
  }

  // Waits (up to 10 s) until the front end offers `action`.
  bool offered(const std::string& action) {
    for (int i = 0; i < 1000; ++i) {
      const nlohmann::json state = front->state();
      for (const auto& a : state["actions"])
        if (a == action) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  test::ScratchDir dir{"console_front_end"};
  EventHub events;
  std::unique_ptr<session::SessionStore> store;
  std::unique_ptr<WebFrontEnd> front;
  session::PlanTake take;
};

struct StopOnExit {
  WebFrontEnd& front;
  ~StopOnExit() { front.stop(); }
};

TEST_F(ConsoleFrontEndTest, ThePromptWaitsForTakeAndTheChoiceIsThePages) {
  std::promise<void> go;
  std::future<capture::TakeChoice> choice = std::async(std::launch::async, [&] {
    front->begin_flow();
    go.get_future().wait();  // working, with the flow lock held
    front->prompt(take, take.prompt_ja, 1, 2);
    capture::AttemptOutcome outcome;
    outcome.take = "neutral";
    outcome.attempt = 1;
    outcome.recorded = true;
    front->recorded(outcome);
    const capture::TakeChoice c = front->choose(outcome, true);
    front->end_flow("done", "finished");
    return c;
  });
  const StopOnExit guard{*front};
  while (front->state()["phase"] != "running") std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // While the flow works, nobody else gets the devices or the store.
  EXPECT_FALSE(front->try_while_flow_idle([] {}));
  EXPECT_FALSE(front->act("take").ok);  // not asked yet
  go.set_value();
  ASSERT_TRUE(offered("take"));
  EXPECT_EQ(front->state()["take"]["prompt"], take.prompt_ja);
  EXPECT_TRUE(front->try_while_flow_idle([] {}));  // waiting for the operator: the preview may grab
  EXPECT_FALSE(front->act("accept").ok);            // only take or quit fit a prompt
  EXPECT_TRUE(front->act("take").ok);
  EXPECT_FALSE(front->act("take").ok);  // a second click does not queue behind the first
  ASSERT_TRUE(offered("retake"));
  EXPECT_EQ(front->state()["phase"], "review");
  EXPECT_TRUE(front->act("retake").ok);
  EXPECT_EQ(choice.get(), capture::TakeChoice::retake);
  EXPECT_EQ(front->state()["phase"], "done");
  EXPECT_TRUE(events.latest("state"));
}

TEST_F(ConsoleFrontEndTest, StoppingEndsAPromptAsCancelledAndAChoiceAsQuit) {
  std::future<std::string> prompt = std::async(std::launch::async, [&] {
    front->begin_flow();
    try {
      front->prompt(take, take.prompt_en, 1, 2);
      front->end_flow("done", "");
      return std::string("returned");
    } catch (const Error& e) {
      front->end_flow("stopped", e.what());
      return std::string(to_string(e.kind()));
    }
  });
  const StopOnExit guard{*front};
  ASSERT_TRUE(offered("take"));
  front->stop();
  EXPECT_EQ(prompt.get(), "cancelled");
  EXPECT_EQ(front->state()["phase"], "stopped");

  WebFrontEnd second(events, *store, "en");
  second.stop();  // before the flow asks: it must not wait at all
  second.begin_flow();
  EXPECT_EQ(second.choose(capture::AttemptOutcome{}, true), capture::TakeChoice::quit);
  second.end_flow("stopped", "");
}

}  // namespace
}  // namespace facecap::console
