#include "facecap/fusion/session_build_options.h"

namespace facecap::fusion {

bool BuildOptions::IsValid(std::string* error) const {
  std::string why;
  if (!registration.IsValid(&why)) why = "registration: " + why;
  else if (!fitting.IsValid(&why)) why = "fitting: " + why;
  else if (!texture.IsValid(&why)) why = "texture: " + why;
  else if (!parts.IsValid(&why)) why = "parts: " + why;
  else if (const std::string w = wrinkles.validate(); !w.empty()) why = "wrinkles: " + w;
  if (error) *error = why;
  return why.empty();
}

nlohmann::json BuildOptions::to_json() const {
  return {{"rig", rig_file ? rig_file->string() : std::string("session calibration")},
          {"landmarks_dir", landmarks_dir ? landmarks_dir->string() : std::string()},
          {"texture_size", texture.texture_size},
          {"fit_rounds", fitting.rounds},
          {"max_wrinkle_regions", wrinkles.max_regions}};
}

}  // namespace facecap::fusion
