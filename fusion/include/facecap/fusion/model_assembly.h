#pragma once
// The assembly stage of a session's build (docs/formats.md, "Build stages"): every take's stage
// result brought into the neutral's head pose as one face of the model, the eyeballs and the mouth
// interior, the wrinkle regions chosen across the base faces' textures, and the build's report.

#include <vector>

#include <opencv2/core.hpp>

#include "facecap/blend/model.h"
#include "facecap/core/rig.h"
#include "facecap/fusion/build_report.h"
#include "facecap/fusion/take_stage.h"

namespace facecap::fusion {

struct AssemblyInputs {
  const BuildOptions& options;
  const StandardWireframe& wireframe;
  const TextureBaker& baker;
  const Rig& rig;
  cv::Mat neutral_photo;               // 8-bit BGR
  std::vector<TakeStageResult> takes;  // the neutral first, then the graph's order
  BuildReport report;                  // what the report holds beside the takes' figures
};

struct AssembledModel {
  blend::Model model;
  BuildReport report;
};

// Throws facecap::Error as the model's parts and wrinkle finder do (eyes_and_mouth.h, wrinkle_regions.h).
AssembledModel assemble_model(AssemblyInputs inputs, const std::string& subject);

}  // namespace facecap::fusion
