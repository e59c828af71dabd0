#include "facecap/fusion/take_landmarks.h"

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace fs = std::filesystem;

namespace {

std::optional<TakeLandmarkFile> find_file(const session::Session& session, const std::string& take,
                                          const std::optional<fs::path>& landmarks_dir) {
  if (landmarks_dir)
    if (const auto path = take_landmark_file(*landmarks_dir, take)) return TakeLandmarkFile{*path, "--landmarks", {}};
  const auto edits = session.edits_for(take);
  for (const char* name : {"landmarks.json", "landmarks.pts"})
    if (const auto it = edits.find(name); it != edits.end()) return TakeLandmarkFile{it->second, "session edit", {}};
  return std::nullopt;
}

}  // namespace

std::optional<TakeLandmarkFile> take_landmark_overrides(const session::Session& session, const std::string& take,
                                                        const std::optional<fs::path>& landmarks_dir) {
  try {
    std::optional<TakeLandmarkFile> file = find_file(session, take, landmarks_dir);
    if (file) file->points = read_landmark_file(file->path);
    return file;
  } catch (const Error& e) {
    throw Error(e.kind(), "take " + take, e.what());
  }
}

}  // namespace facecap::fusion
