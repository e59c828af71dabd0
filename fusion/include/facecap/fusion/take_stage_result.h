#pragma once
// A take stage's result as its stage folder holds it (docs/formats.md, "Build stages"): the fitted
// positions and vertex sources as raw little-endian arrays, the texture and its texel states as
// PNG, the two pictures an operator checks the take by, and in stage.json's "result" the
// landmarks, the two motions and the report's figures. Every number is kept exactly (floats as
// their bytes, doubles in JSON's shortest round-trip form), so a result read back is the result
// that was computed, and a build in one process equals one run stage by stage.

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "facecap/core/camera_model.h"
#include "facecap/fusion/build_stage_dir.h"
#include "facecap/fusion/take_stage.h"

namespace facecap::fusion {

// The files of the folder: positions.f32, vertex_sources.u8, texture.png, texel_states.png, and
// the pictures fit.png (the fit over `photo`, 8-bit BGR) and depth.png (the registered depth).
std::vector<StageFile> take_result_files(const TakeStageResult& take, const cv::Mat& photo, const CameraModel& camera);

// stage.json's "result".
nlohmann::json take_result_json(const TakeStageResult& take);

// The result back from `dir` and its record (read_whole_record). Throws facecap::Error
// (malformed, naming the file) for a folder that does not fit the wireframe.
TakeStageResult read_take_result(const std::filesystem::path& dir, const nlohmann::json& record,
                                 const StandardWireframe& wireframe);

}  // namespace facecap::fusion
