#include "batch_test_support.h"

#include <fstream>
#include <sstream>

namespace facecap::test {
namespace fs = std::filesystem;

fs::path stand_in_facecap() { return fs::path(FACECAP_BATCH_TEST_DIR) / "stand_in_facecap.sh"; }

fs::path write_stand_in_sessions(const fs::path& root, const std::vector<std::string>& names,
                                 const std::vector<std::string>& takes, double stage_seconds) {
  std::string list = "# stand-in sessions\n";
  for (const auto& name : names) {
    const fs::path folder = root / "sessions" / name;
    fs::create_directories(folder);
    std::string lines = "neutral\n";
    for (const auto& t : takes) lines += t + "\n";
    write_text(folder / "takes.txt", lines);
    if (stage_seconds > 0) write_text(folder / "sleep", std::to_string(stage_seconds));
    list += folder.string() + "\n";
  }
  write_text(root / "sessions.txt", list + "\n");
  return root / "sessions.txt";
}

int stage_runs(const fs::path& model, const std::string& stage) {
  std::ifstream in(model / ("runs-" + stage));
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

}  // namespace facecap::test
