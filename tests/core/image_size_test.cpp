// The one WxH parser: what it accepts, and that everything else is a usage error naming the subject.
#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/core/image_size.h"

namespace facecap {
namespace {

TEST(ImageSize, ReadsWidthThenHeight) {
  const cv::Size s = parse_image_size("1024x768", "--projector", 2, 16384);
  EXPECT_EQ(s.width, 1024);
  EXPECT_EQ(s.height, 768);
  EXPECT_EQ(parse_image_size("16x8192", "--size", 16, 8192), cv::Size(16, 8192));  // both limits included
}

TEST(ImageSize, RefusesAnythingElseAsUsageNamingTheSubject) {
  for (const std::string bad : {"", "1024", "1024x", "x768", "1024X768", "1024x768x", " 1024x768", "1024 x768",
                                "+1024x768", "-2x768", "1024x768 ", "1024x0768junk", "99999999999x2", "1x768",
                                "1024x16385", "12.5x10"}) {
    try {
      parse_image_size(bad, "--projector", 2, 16384);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::usage) << bad;
      EXPECT_EQ(std::string(e.what()).rfind("--projector: '" + bad + "'", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace facecap
