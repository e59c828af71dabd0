#pragma once
// The options of a session's build (fusion/session_build.h): what `facecap build`'s flags set, and
// what each build stage records among its inputs (build_stage_inputs.h).

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "facecap/fusion/eyes_and_mouth.h"
#include "facecap/fusion/fitting.h"
#include "facecap/fusion/registration.h"
#include "facecap/fusion/texture_bake.h"
#include "facecap/fusion/wrinkle_regions.h"

namespace facecap::fusion {

struct BuildOptions {
  std::optional<std::filesystem::path> rig_file;       // else the session's own calibration
  std::optional<std::filesystem::path> landmarks_dir;  // operators' landmark files, NAME.pts / NAME.json
  RegistrationOptions registration;
  FitOptions fitting;
  TextureBakeOptions texture;     // texture_size: 1024 by default
  EyesAndMouthOptions parts;
  WrinkleFinderOptions wrinkles;  // its mask and area names are the build's own
  std::string facecap_version;    // recorded in the provenance
  bool IsValid(std::string* error) const;
  // The options a provenance records: what differs between builds of one session.
  nlohmann::json to_json() const;
};

}  // namespace facecap::fusion
