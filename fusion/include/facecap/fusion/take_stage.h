#pragma once
// One take's stage of a session's build (docs/formats.md, "Build stages"): the take's photo and scan
// read with the rig, its 68 landmarks (the detector, an operator's file over them), its scan
// registered into its photo and, for a take other than the neutral, onto the neutral's rigid areas,
// the standard wireframe fitted to it and its photo baked into the wireframe's layout. The neutral's
// stage runs first; every other take's stage reads only the neutral's result, so the takes run in
// any order, side by side or as separate processes.

#include <string>

#include <opencv2/core.hpp>

#include "facecap/core/rig.h"
#include "facecap/fusion/build_report.h"
#include "facecap/fusion/fitting.h"
#include "facecap/fusion/landmarks.h"
#include "facecap/fusion/registration.h"
#include "facecap/fusion/session_build_options.h"
#include "facecap/fusion/take_capture.h"
#include "facecap/fusion/texture_bake.h"
#include "facecap/fusion/wireframe.h"
#include "facecap/session/session.h"

namespace facecap::fusion {

// A take as its stage gives it. Read back from a stage folder (take_stage_result.h) it keeps what
// the later stages use: of the registration only the two motions; the fit's mesh is the wireframe's
// with the fitted positions; of the texture the texels and their states.
struct TakeStageResult {
  std::string name;
  FaceLandmarks landmarks;
  TakeRegistration registration;
  FitResult fit;            // in the take's own photo camera frame
  BakedTexture texture;
  TakeBuildFigures figures;
};

// What a build's take stages share: read once per process.
struct TakeStageContext {
  const session::Session& session;
  const Rig& rig;
  const BuildOptions& options;
  const StandardWireframe& wireframe;
  const TextureBaker& baker;
};

// What every other take is built against: the neutral's capture (its scan's rigid areas), its photo
// (8-bit BGR), the mask of its rigid areas and its stage's result.
struct NeutralForTakes {
  TakeCapture capture;
  cv::Mat photo;
  cv::Mat rigid_mask;
  TakeStageResult result;
};

// Throws facecap::Error naming the take, one line (session_build.h lists the kinds).
TakeStageResult build_neutral_take(const TakeStageContext& context);
NeutralForTakes neutral_for_takes(const TakeStageContext& context, TakeStageResult neutral);
TakeStageResult build_other_take(const TakeStageContext& context, const std::string& take, const NeutralForTakes& neutral);

}  // namespace facecap::fusion
