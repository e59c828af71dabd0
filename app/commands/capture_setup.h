#pragma once
// What `facecap capture` and `facecap console` share: the flags that name the session, the plan
// and the rig's devices, and the wiring of those into a session store, the devices (the virtual
// rig or the hardware) and the take recorder with QA, ready for capture's flow (capture_flow.h),
// whichever front end drives it.

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "facecap/capture/capture_flow.h"
#include "facecap/capture/session_replay.h"
#include "facecap/devices/camera.h"
#include "facecap/session/session_store.h"
#include "facecap/sim/capture_rig.h"
#include "facecap/structured_light/replay.h"

namespace facecap::app {

struct CaptureArgs {
  std::string plan = "default", rig, camera, rangefinder, session, subject, operator_name, consent, board, lang = "en";
  int countdown = 3;
  std::string exposure = "fixed";  // the range camera's, per take: fixed or auto
};

// Adds the flags above to `cmd`.
void add_capture_options(CLI::App* cmd, CaptureArgs& a);

// The devices: the virtual rig, with the virtual subject seated take by take, a recorded
// session served attempt by attempt, or the hardware.
struct OpenedRig {
  std::unique_ptr<sim::SimCaptureRig> sim;
  std::unique_ptr<capture::SessionReplay> replay;
  std::unique_ptr<devices::Camera> photo;
  devices::RangeFinderDevices range;
  capture::RigDevices devices() const {
    if (sim) return sim->devices();
    if (replay) return replay->devices();
    return capture::RigDevices{photo.get(), range.camera.get(), range.projector.get()};
  }
  capture::CaptureHooks* take_hooks() const {
    if (sim) return &sim->take_hooks();
    return replay ? &replay->take_hooks() : nullptr;
  }
};

// The session, its devices and the recorders, opened in that order once the flags are checked
// (a bad flag fails before the session is made). Members are declared so that they are destroyed
// in the reverse order: the recorder before the devices and the store it uses.
struct CaptureSetup {
  std::unique_ptr<session::SessionStore> store;
  OpenedRig rig;
  std::unique_ptr<capture::TakeRecorder> recorder;
  capture::CaptureRecorders recorders;
  capture::CaptureFlowOptions options;  // language, countdown and the QA judge; attended
};

// Throws facecap::Error: usage (flags), the store's, the rig file's and the devices' errors.
CaptureSetup set_up_capture(const CaptureArgs& a);

}  // namespace facecap::app
