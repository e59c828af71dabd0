#pragma once
// replay://SESSION: a session folder written by `facecap capture` or `facecap sim session` played
// back as the still camera and the range finder (docs/devices.md, "Replay of a session"). Before
// each attempt the recorders tell their hooks which take and attempt they are about to record
// (CaptureHooks::before_attempt); the replay's hooks then load that attempt's recorded photo and
// scan, so that capturing the same plan again from the replay writes every take file byte for
// byte as it was recorded. Board poses are served from the session's calibration captures the
// same way.
//
// A take the session lacks, an attempt it never recorded (the replay has run out) and an attempt
// that failed when it was recorded are device errors (exit 4, docs/errors.md): the replayed
// devices cannot deliver what was never captured.
//
// Threads: one thread, as every Camera. Ownership: the replay owns its devices; the recorders
// that use them and its hooks must not outlive it.

#include <filesystem>
#include <memory>
#include <string>

#include "facecap/calib/board.h"
#include "facecap/capture/photo_and_scan.h"
#include "facecap/devices/backend.h"
#include "facecap/session/session.h"
#include "facecap/structured_light/replay.h"

namespace facecap::capture {

// Whether `uri` is replay://DIR of a session folder (DIR holds session.json).
bool is_session_replay_uri(const std::string& uri);

class SessionReplay {
 public:
  // Reads the session (session.h's reader) and loads its first committed attempt, so that the
  // devices describe themselves before any take. Throws facecap::Error: device_not_found (no
  // session there, or one without a committed attempt), and the session reader's kinds.
  explicit SessionReplay(const std::string& uri);
  ~SessionReplay();
  SessionReplay(const SessionReplay&) = delete;
  SessionReplay& operator=(const SessionReplay&) = delete;

  RigDevices devices() const;
  // The hooks of the takes: each attempt's photo and scan come from the recorded attempt.
  CaptureHooks& take_hooks();
  // The hooks of the board captures `name` ("calibration", "calibration_end").
  CaptureHooks& board_hooks(const std::string& name);
  // What the recorded range finder projected (the loaded scan's sequence).
  structured_light::PatternSequence sequence() const;
  // The recorded session's board captures `name`: their board (board.yaml) and what the range
  // finder projected on it (the first pose's sequence). Throws facecap::Error (device_not_found)
  // when the session has none of that name.
  calib::BoardSpec board(const std::string& name) const;
  structured_light::PatternSequence board_sequence(const std::string& name) const;

  class Hooks;

 private:
  void load(const std::filesystem::path& photo, const std::filesystem::path& scan);
  std::filesystem::path calibration_captures(const std::string& name) const;

  std::string uri_;
  session::Session recorded_;
  std::shared_ptr<cv::Mat> photo_;
  std::shared_ptr<structured_light::ScanReplay> scan_;
  std::unique_ptr<devices::Camera> photo_camera_;
  devices::RangeFinderDevices range_;
  std::unique_ptr<Hooks> takes_, boards_;
};

}  // namespace facecap::capture
