// Capture plans (session/plan.h): the three shipped plans load and say what docs/formats.md says;
// a malformed plan is refused naming the file's line and the entry and key that are wrong.
#include <gtest/gtest.h>

#include "facecap/blend/expressions.h"
#include "facecap/session/plan.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "test_support.h"

namespace facecap::session {
namespace {

TEST(Plan, TheShippedPlansAreTheFilesInFixturesAndLoad) {
  for (const std::string& name : builtin_plan_names()) {
    const auto path = test::fixtures() / "plans" / (name + ".yaml");
    EXPECT_EQ(builtin_plan_text(name), read_file(path)) << name << ": the built-in copy is the fixture's";
    const Plan plan = read_plan(path);
    EXPECT_EQ(plan.name, name);
    for (const PlanTake& t : plan.takes) {
      EXPECT_FALSE(t.prompt_en.empty()) << t.name;
      EXPECT_GT(t.prompt_ja.size(), 0u) << t.name;
      EXPECT_TRUE(static_cast<unsigned char>(t.prompt_ja.front()) >= 0x80) << t.name << ": a Japanese prompt";
      EXPECT_GE(t.max_attempts, 1) << t.name;
    }
  }
  EXPECT_EQ(builtin_plan_names(), (std::vector<std::string>{"default", "japanese_visemes", "quick"}));
}

TEST(Plan, TheDefaultPlanIsTheCanonicalOrderWithBoardCapturesAtBothEnds) {
  const Plan plan = builtin_plan("default");
  std::vector<std::string> canonical;
  for (const auto& e : blend::base_faces()) canonical.emplace_back(e.name);  // the neutral first
  for (const auto& e : blend::visemes()) canonical.emplace_back(e.name);
  EXPECT_EQ(plan.take_names(), canonical);
  EXPECT_EQ(default_take_names(), canonical);
  ASSERT_EQ(plan.takes.size(), 27u);
  ASSERT_TRUE(plan.board_start && plan.board_end);
  EXPECT_EQ(plan.board_start->poses, 12);
  EXPECT_TRUE(plan.requires_consent);
  EXPECT_EQ(plan.find("brow_raise")->facs, (std::vector<std::string>{"AU1", "AU2"}));
  EXPECT_EQ(plan.find("viseme_sil")->captures, CaptureKind::both);
  // The plan's defaults apply to every take; a take may override one.
  EXPECT_DOUBLE_EQ(plan.find("neutral")->qa.at("range_coverage_min"), 0.8);
  EXPECT_DOUBLE_EQ(plan.find("mouth_open_wide")->qa.at("range_coverage_min"), 0.7);
  EXPECT_EQ(plan.find("neutral")->qa.size(), qa_threshold_keys().size());
}

TEST(Plan, TheJapaneseAndQuickPlans) {
  const Plan ja = builtin_plan("japanese_visemes");
  EXPECT_EQ(ja.take_names(),
            (std::vector<std::string>{"neutral", "viseme_a", "viseme_i", "viseme_u", "viseme_e", "viseme_o", "viseme_N"}));
  const Plan quick = builtin_plan("quick");
  EXPECT_EQ(quick.takes.size(), 4u);
  EXPECT_EQ(quick.takes.front().name, "neutral");
  EXPECT_FALSE(quick.requires_consent);
  EXPECT_FALSE(quick.board_start || quick.board_end);
}

struct BadPlan {
  const char* what;
  std::string text;
  std::string expected;  // the message's start: "PLAN.yaml:LINE: ..."
  ErrorKind kind = ErrorKind::malformed;
};

std::string take_entry(const std::string& name, const std::string& extra = "", const std::string& attempts = "3") {
  return "  - take: " + name + "\n    prompt: {en: \"x\", ja: \"エックス\"}\n    facs: []\n    captures: both\n" +
         "    max_attempts: " + attempts + "\n" + extra;
}
const std::string kHead = "format: facecap-plan\nversion: 1\nname: t\nentries:\n";  // lines 1-4

TEST(Plan, MalformedPlansNameTheLineAndTheKey) {
  const std::vector<BadPlan> cases{
      {"bad YAML", kHead + "  - take: [neutral\n", "PLAN.yaml:6: not YAML"},
      {"unknown name", kHead + take_entry("neutral") + take_entry("brow_rase"),
       "PLAN.yaml:10: take 2 'brow_rase': not a canonical expression name (blend/expressions.h)"},
      {"missing field", kHead + "  - take: neutral\n    prompt: {en: a, ja: b}\n    facs: []\n    max_attempts: 3\n",
       "PLAN.yaml:5: take 1 'neutral': missing 'captures'"},
      {"wrong type", kHead + take_entry("neutral", "", "many"), "PLAN.yaml:9: take 1 'neutral' 'max_attempts' must be a whole number"},
      {"bad version", "format: facecap-plan\nversion: 2\nname: t\nentries: []\n", "PLAN.yaml:2: 'version' must be 1",
       ErrorKind::unsupported_version},
      {"unknown key", kHead + take_entry("neutral", "    max_attemps: 2\n"), "PLAN.yaml:10: take 1 'neutral': unknown key 'max_attemps'"},
      {"unknown QA key", kHead + take_entry("neutral", "    qa: {sharpness: 3}\n"),
       "PLAN.yaml:10: take 1 'neutral' 'qa': unknown QA threshold 'sharpness'"},
      {"QA out of range", kHead + take_entry("neutral", "    qa:\n      clipped_share_max: 1.5\n"),
       "PLAN.yaml:11: take 1 'neutral' 'qa' 'clipped_share_max' must be in 0..1"},
      {"FACS", kHead + "  - take: neutral\n    prompt: {en: a, ja: b}\n    facs: [nose]\n    captures: both\n    max_attempts: 1\n",
       "PLAN.yaml:7: take 1 'neutral' 'facs': 'nose' is not a FACS action unit"},
      {"captures", kHead + "  - take: neutral\n    prompt: {en: a, ja: b}\n    facs: []\n    captures: video\n    max_attempts: 1\n",
       "PLAN.yaml:8: take 1 'neutral' 'captures' must be photo, scan or both"},
      {"board in the middle", kHead + take_entry("neutral") + "  - board: start\n    poses: 3\n" + take_entry("brow_raise"),
       "PLAN.yaml:10: entry 2: board captures are 'start' (the first entry) or 'end' (the last)"},
      {"twice", kHead + take_entry("neutral") + take_entry("neutral"), "PLAN.yaml:10: take 'neutral' is listed twice"},
      {"no entries", "format: facecap-plan\nversion: 1\nname: t\nentries: []\n", "PLAN.yaml:4: 'entries' must be a non-empty list"},
      {"nested too deep", "entries: " + std::string(5000, '[') + std::string(5000, ']') + "\n", "PLAN.yaml:1: not YAML"},
      {"not a mapping", "- take: neutral\n", "PLAN.yaml:1: the top level must be a mapping"},
  };
  for (const BadPlan& c : cases) {
    try {
      parse_plan(c.text, "PLAN.yaml");
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), c.kind) << c.what << ": " << e.what();
      EXPECT_EQ(std::string(e.what()).substr(0, c.expected.size()), c.expected) << c.what;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << c.what << ": one line";
      EXPECT_EQ(exit_code_for(e.kind()), 3) << c.what;
    }
  }
}

TEST(Plan, AMissingPlanFileAndAnUnknownBuiltInPlan) {
  EXPECT_EQ(test::thrown_kind([] { read_plan("/nonexistent/plan.yaml"); }), ErrorKind::file_not_found);
  EXPECT_EQ(test::thrown_kind([] { builtin_plan("everything"); }), ErrorKind::usage);
}

}  // namespace
}  // namespace facecap::session
