// Finding the shipped run-time assets (core/assets.h).
#include <gtest/gtest.h>

#include <string>

#include "facecap/core/assets.h"
#include "facecap/core/error.h"
#include "scoped_env.h"
#include "test_support.h"

namespace facecap {
namespace {

namespace fs = std::filesystem;

TEST(Assets, TheVirtualSubjectsFilesAreFoundFromABuildTree) {
  ScopedEnv none("FACECAP_ASSETS", "");
  for (const char* name : {"face/leeperrysmith-head/LeePerrySmith.glb", "face/leeperrysmith-head/Map-COL.jpg",
                           "face/leeperrysmith-head/reference_landmarks.pts"}) {
    const fs::path found = asset_path(name);
    EXPECT_TRUE(fs::is_regular_file(found)) << found;
    EXPECT_GT(fs::file_size(found), 0u) << found;
  }
}

TEST(Assets, TheEnvironmentOverrideComesFirst) {
  test::ScratchDir dir("assets-env");
  test::write_text(dir / "face/leeperrysmith-head/reference_landmarks.pts", "version: 1\n");
  ScopedEnv env("FACECAP_ASSETS", dir.path().string());
  EXPECT_EQ(asset_search_dirs().front(), dir.path());
  EXPECT_EQ(asset_path("face/leeperrysmith-head/reference_landmarks.pts"), dir / "face/leeperrysmith-head/reference_landmarks.pts");
  // An asset the override lacks is still found in the folders after it.
  EXPECT_TRUE(fs::is_regular_file(asset_path("face/leeperrysmith-head/LeePerrySmith.glb")));
}

TEST(Assets, AMissingAssetIsFileNotFoundNamingItAndWhereItLooked) {
  test::ScratchDir dir("assets-missing");
  ScopedEnv env("FACECAP_ASSETS", dir.path().string());
  try {
    asset_path("face/no-such-asset.glb");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::file_not_found);
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("face/no-such-asset.glb: ", 0), 0u) << message;
    for (const fs::path& searched : asset_search_dirs())
      EXPECT_NE(message.find(searched.string()), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Assets, TheSetupCacheIsSearchedLast) {
  test::ScratchDir cache("assets-cache");
  test::write_text(cache / "facecap/face-api-1.7.15/LICENSE", "MIT\n");
  ScopedEnv none("FACECAP_ASSETS", "");
  ScopedEnv xdg("XDG_CACHE_HOME", cache.path().string());
  EXPECT_EQ(asset_search_dirs().back(), cache / "facecap");
  EXPECT_EQ(asset_path("face-api-1.7.15/LICENSE"), cache / "facecap/face-api-1.7.15/LICENSE");
  // A shipped asset is still found in the source tree before the cache.
  EXPECT_NE(asset_path("face/leeperrysmith-head/reference_landmarks.pts").string().find("assets"), std::string::npos);
}

}  // namespace
}  // namespace facecap
