// The session folder: write, read back, resume, and catch damaged files.
#include <gtest/gtest.h>

#include "facecap/capture/session.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "test_support.h"

namespace facecap::capture {
namespace {

TEST(Session, CommittedTakesReadBackAndVerify) {
  test::ScratchDir dir("session_roundtrip");
  {
    SessionWriter w(dir.path(), "subject-1", {"neutral", "brow_raise"});
    write_file_atomic(w.take_dir("neutral") / "photo.png", "photo bytes");
    write_file_atomic(w.take_dir("neutral") / "scan" / "frames" / "000.png", "frame bytes");
    w.commit_take("neutral");
  }
  const SessionManifest m = read_session(dir.path());
  EXPECT_EQ(m.subject, "subject-1");
  ASSERT_EQ(m.takes.size(), 1u);
  EXPECT_EQ(m.takes[0].photo, "takes/neutral/photo.png");
  ASSERT_EQ(m.takes[0].files.size(), 2u);
  // SHA-256 of "photo bytes" (sha256sum).
  EXPECT_EQ(m.takes[0].files[0].path, "takes/neutral/photo.png");
  EXPECT_EQ(m.takes[0].files[0].sha256, "2a6927613ddc903379f3e02145f22074ccf048c7753cfa1ed8ee26c746682997");
  EXPECT_TRUE(verify_session(dir.path()).empty());
  // Resume with the same plan keeps the take; a different plan is refused.
  SessionWriter again(dir.path(), "subject-1", {"neutral", "brow_raise"});
  EXPECT_NE(again.manifest().find("neutral"), nullptr);
  EXPECT_THROW(SessionWriter(dir.path(), "subject-1", {"neutral"}), Error);
}

TEST(Session, DamagedOrMissingFilesAreReported) {
  test::ScratchDir dir("session_damage");
  SessionWriter w(dir.path(), "s", {"neutral"});
  write_file_atomic(w.take_dir("neutral") / "photo.png", "photo bytes");
  write_file_atomic(w.take_dir("neutral") / "scan" / "sequence.json", "{}");
  w.commit_take("neutral");
  write_file_atomic(dir / "takes/neutral/photo.png", "photo bytez");
  std::filesystem::remove(dir / "takes/neutral/scan/sequence.json");
  const auto problems = verify_session(dir.path());
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("photo.png"), std::string::npos);
  EXPECT_NE(problems[1].find("sequence.json"), std::string::npos);
}

TEST(Session, MalformedManifestsAreRefusedWithTheRightKind) {
  test::ScratchDir dir("session_bad");
  test::write_text(dir / "session.json", "{\"format\": \"facecap-session\", \"version\": 2}");
  try {
    read_session(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::unsupported_version);
  }
  test::write_text(dir / "session.json", "not json");
  EXPECT_THROW(read_session(dir.path()), Error);
  test::write_text(dir / "session.json",
                   R"({"format": "facecap-session", "version": 1, "subject": "s", "plan": [], "takes": [)"
                   R"({"name": "x", "photo": "p", "scan": "s", "files": [{"path": "../../etc/passwd", "bytes": 1, "sha256": "0"}]}]})");
  try {
    read_session(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed);
  }
}

}  // namespace
}  // namespace facecap::capture
