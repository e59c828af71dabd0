#pragma once
// What the batch tests share: sessions for the stand-in of facecap's stages
// (stand_in_facecap.sh), a LIST file naming them, and reading a model folder's stage runs.

#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace facecap::test {

// The stand-in's path (tests/batch/stand_in_facecap.sh).
std::filesystem::path stand_in_facecap();

// Writes stand-in sessions named NAME under `root` with the neutral and `takes`, and a LIST file
// root/sessions.txt naming them; returns the list's path.
std::filesystem::path write_stand_in_sessions(const std::filesystem::path& root, const std::vector<std::string>& names,
                                              const std::vector<std::string>& takes, double stage_seconds = 0);

// How often the stand-in ran a stage of the model at `model` ("neutral", "take-smile", "assemble").
int stage_runs(const std::filesystem::path& model, const std::string& stage);

}  // namespace facecap::test
