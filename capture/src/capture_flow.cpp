#include "facecap/capture/capture_flow.h"

#include "facecap/core/error.h"

namespace facecap::capture {

bool CaptureFlowOptions::IsValid(std::string* error) const {
  std::string why;
  if (language != "en" && language != "ja") why = "language must be en or ja, not '" + language + "'";
  else if (countdown_s < 0 || countdown_s > 60) why = "countdown_s must be 0..60 seconds";
  if (error) *error = why;
  return why.empty();
}

CaptureFlow::CaptureFlow(session::SessionStore& store, CaptureRecorders recorders, CaptureFrontEnd& front,
                         CaptureFlowOptions options)
    : store_(store), recorders_(std::move(recorders)), front_(front), options_(std::move(options)) {
  if (std::string why; !options_.IsValid(&why)) throw Error(ErrorKind::usage, "capture flow options", why);
  if (!recorders_.takes) throw Error(ErrorKind::usage, "capture flow", "needs a take recorder");
}

CaptureFlowResult CaptureFlow::run() {
  CaptureFlowResult result;
  // A copy: the store replaces its session, plan included, at every change.
  const session::Plan plan = store_.session().plan;
  if (plan.board_start && !store_.session().calibration_dir("calibration"))
    record_boards("calibration", plan.board_start->poses, result);
  for (const std::string& name : store_.session().remaining()) {
    if (!record_take(*plan.find(name), result)) {
      result.quit = true;
      break;
    }
  }
  if (!result.quit && plan.board_end && !store_.session().calibration_dir("calibration_end"))
    record_boards("calibration_end", plan.board_end->poses, result);
  result.remaining = store_.session().remaining();
  return result;
}

void CaptureFlow::record_boards(const std::string& name, int poses, CaptureFlowResult& result) {
  if (!recorders_.boards)
    throw Error(ErrorKind::usage, "capture flow", "the plan asks for board captures (" + name + ") but no board was given");
  const BoardRecording& b = *recorders_.boards;
  CalibrationCapturesWriter writer(store_.calibration_dir(name), b.board);
  CalibrationRecorder recorder(writer, b.devices, b.sequence, b.options, b.hooks ? b.hooks(name) : nullptr);
  for (int i = 0; i < poses; ++i) {
    if (writer.committed(calibration_pose_name(i))) continue;
    front_.board_pose(name, i, poses);
    recorder.record(i);
  }
  store_.commit_calibration(name);
  result.board_captures.push_back(name);
  front_.note(name + ": " + std::to_string(poses) + " board poses committed");
}

const std::string& CaptureFlow::prompt_text(const session::PlanTake& take) const {
  return options_.language == "ja" && !take.prompt_ja.empty() ? take.prompt_ja : take.prompt_en;
}

AttemptOutcome CaptureFlow::attempt(const session::PlanTake& take) {
  AttemptOutcome out;
  out.take = take.name;
  out.attempt = store_.session().take(take.name)->next_attempt_number();
  front_.prompt(take, prompt_text(take), out.attempt, take.max_attempts);
  for (int s = options_.countdown_s; s > 0; --s) front_.countdown(s);
  try {
    out.capture = recorders_.takes->record(take.name);
  } catch (const Error& e) {
    // The recorder journalled the attempt as failed; the operator sees why before the exit.
    out.error = e.what();
    front_.recorded(out);
    throw;
  }
  out.recorded = true;
  out.qa = out.capture.qa;
  if (options_.judge) out.qa_failures = options_.judge(out.capture, take);
  front_.recorded(out);
  return out;
}

TakeChoice CaptureFlow::decide(const AttemptOutcome& outcome, bool can_retake) {
  if (!options_.unattended) return front_.choose(outcome, can_retake);
  if (outcome.passed()) return TakeChoice::accept;
  return can_retake ? TakeChoice::retake : TakeChoice::skip;
}

bool CaptureFlow::record_take(const session::PlanTake& take, CaptureFlowResult& result) {
  for (;;) {
    const AttemptOutcome outcome = attempt(take);
    result.attempts.push_back(outcome);
    const bool can_retake = store_.session().take(take.name)->committed_count() < take.max_attempts;
    TakeChoice choice = decide(outcome, can_retake);
    while (choice == TakeChoice::retake && !can_retake) {
      front_.note(take.name + ": the plan keeps " + std::to_string(take.max_attempts) + " attempts; accept, skip or quit");
      choice = front_.choose(outcome, false);
    }
    if (choice == TakeChoice::retake) continue;
    if (choice == TakeChoice::quit) {
      // Kept, but not accepted: the resumed session asks for the take again.
      store_.reject_attempt(take.name, outcome.attempt);
      return false;
    }
    if (choice == TakeChoice::accept) {
      // Marking the attempt records that the operator chose it, not merely that it came last.
      store_.mark_counted(take.name, outcome.attempt);
      result.accepted.push_back(take.name);
    } else if (options_.unattended) {
      // Out of attempts and still failing QA: the attempts stay and the latest counts, so a build
      // can go on; the run reports the take and exits 1 (docs/cli.md).
      result.failed_qa.push_back(take.name);
      front_.note(take.name + ": failed QA in every attempt the plan allows");
    } else {
      store_.reject_attempt(take.name, outcome.attempt);
      result.skipped.push_back(take.name);
      front_.note(take.name + ": skipped; a resumed session asks for it again");
    }
    return true;
  }
}

}  // namespace facecap::capture
