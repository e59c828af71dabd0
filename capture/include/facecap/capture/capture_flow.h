#pragma once
// The operator's flow over a session (docs/cli.md, `facecap capture`): the plan's board captures
// at the start, then for each take still to do its prompt, a countdown, the photo and the scan,
// QA, and the operator's choice (accept, retake, skip, quit); the board captures at the end last.
// A resumed session starts at what is left: takes without a counted attempt, poses not committed.
// An attempt the operator skips or quits after is kept but rejected (session_store.h), so that
// the resumed session asks for its take again.
//
// The flow is a library so that any front end can drive it: the terminal (`facecap capture`) is
// one, a browser console another. The front end shows and asks; the flow decides what is recorded
// and everything it records goes through the session store, so quitting, a crash or a device that
// fails leaves every committed attempt as it was.
//
// Unattended (`--yes`): the front end is told what happens but not asked; a take that passes QA is
// accepted, one that fails is retaken up to the plan's max_attempts, and one that still fails is
// left with its attempts kept and none accepted, reported in `failed_qa`.
//
// Threads: one thread; the front end is called on it. Ownership: nothing here takes ownership of
// the store, the recorders or the front end; each must outlive the flow.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "facecap/calib/board.h"
#include "facecap/capture/calibration_captures.h"
#include "facecap/capture/calibration_recorder.h"
#include "facecap/capture/take_recorder.h"
#include "facecap/session/session_store.h"

namespace facecap::capture {

enum class TakeChoice { accept, retake, skip, quit };

// One attempt of a take as the flow saw it.
struct AttemptOutcome {
  std::string take;
  int attempt = 0;                          // its number in the session (1, 2, ...)
  bool recorded = false;                    // false: the devices failed (`error`); journalled as failed
  CaptureSummary capture;
  std::map<std::string, double> qa;         // the figures stored with the attempt
  std::vector<std::string> qa_failures;     // one line per threshold missed
  std::string error;
  bool passed() const { return recorded && qa_failures.empty(); }
};

class CaptureFrontEnd {
 public:
  virtual ~CaptureFrontEnd() = default;
  // Before an attempt: the take, its prompt in the session's language, the attempt's number and
  // how many the plan keeps.
  virtual void prompt(const session::PlanTake& take, const std::string& text, int attempt, int max_attempts) = 0;
  // Once a second before the photo, down to 1 (not called with a countdown of 0).
  virtual void countdown(int seconds_left) = 0;
  virtual void recorded(const AttemptOutcome& outcome) = 0;
  // The operator's choice after an attempt; `can_retake` is false once the plan's limit is reached.
  virtual TakeChoice choose(const AttemptOutcome& outcome, bool can_retake) = 0;
  // Before board pose `pose` (0-based) of `poses` of the captures `name` ("calibration" at the start,
  // "calibration_end").
  virtual void board_pose(const std::string& name, int pose, int poses) = 0;
  // A line to show (what unattended mode decided, a skipped take, the session's state).
  virtual void note(const std::string& line) = 0;
};

// How a front end's choices are judged when nobody is asked (unattended).
struct CaptureFlowOptions {
  std::string language = "en";  // "en" or "ja": which prompt to show
  int countdown_s = 3;
  bool unattended = false;
  // The QA verdict of a recorded attempt: one line per threshold missed. Default: none missed.
  std::function<std::vector<std::string>(const CaptureSummary&, const session::PlanTake&)> judge;
  bool IsValid(std::string* error) const;
};

struct CaptureFlowResult {
  std::vector<AttemptOutcome> attempts;  // in the order they were made
  std::vector<std::string> accepted;     // takes accepted in this run
  std::vector<std::string> skipped;
  std::vector<std::string> failed_qa;    // unattended: takes that never passed QA
  std::vector<std::string> board_captures;  // "calibration", "calibration_end" recorded in this run
  bool quit = false;
  std::vector<std::string> remaining;    // the plan's takes without a counted attempt afterwards
  bool complete() const { return remaining.empty() && failed_qa.empty(); }
};

// How the plan's board captures are recorded (calibration_recorder.h): the board held in front of
// the rig and what records it. Needed only when the plan has board captures not yet committed.
struct BoardRecording {
  calib::BoardSpec board;
  RigDevices devices;
  structured_light::PatternSequence sequence;
  PhotoAndScanOptions options;     // range_exposure_us lowered for the board's white paper
  // The hooks of the captures `name` (they stage the virtual board), or null; prompts are the
  // front end's.
  std::function<CaptureHooks*(const std::string& name)> hooks;
};

struct CaptureRecorders {
  TakeRecorder* takes = nullptr;
  std::optional<BoardRecording> boards;
};

class CaptureFlow {
 public:
  // Throws facecap::Error (usage) for invalid options or a missing take recorder.
  CaptureFlow(session::SessionStore& store, CaptureRecorders recorders, CaptureFrontEnd& front,
              CaptureFlowOptions options = {});

  // Runs the flow to the end of the plan or the operator's quit. Throws facecap::Error: the
  // store's (io: a full disk), and usage when the plan has board captures but no board recorder.
  // A device error during a take is recorded as a failed attempt and rethrown (exit 4): the
  // session is left resumable.
  CaptureFlowResult run();

 private:
  void record_boards(const std::string& name, int poses, CaptureFlowResult& result);
  // Records a take until the operator accepts, skips or quits; false when they quit.
  bool record_take(const session::PlanTake& take, CaptureFlowResult& result);
  AttemptOutcome attempt(const session::PlanTake& take);
  TakeChoice decide(const AttemptOutcome& outcome, bool can_retake);
  const std::string& prompt_text(const session::PlanTake& take) const;

  session::SessionStore& store_;
  CaptureRecorders recorders_;
  CaptureFrontEnd& front_;
  CaptureFlowOptions options_;
};

}  // namespace facecap::capture
