// The detector's and the build's view of a photo (face_box.h's grey8 / bgr8): every depth and
// channel count a PNG reader gives, grey with alpha included, becomes 8-bit grey or BGR.
#include <gtest/gtest.h>

#include "facecap/fusion/face_box.h"

namespace facecap::fusion {
namespace {

TEST(PhotoConversion, EveryChannelCountAndDepthBecomesGreyOrBgr) {
  for (const int type : {CV_8UC1, CV_8UC2, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC2, CV_16UC3, CV_16UC4}) {
    const bool sixteen = CV_MAT_DEPTH(type) == CV_16U;
    cv::Mat photo(4, 5, type, cv::Scalar::all(sixteen ? 257 * 100 : 100));
    const cv::Mat grey = grey8(photo), bgr = bgr8(photo);
    EXPECT_EQ(grey.type(), CV_8UC1) << type;
    EXPECT_EQ(bgr.type(), CV_8UC3) << type;
    EXPECT_EQ(grey.size(), photo.size());
    // A uniform level stays that level (the alpha of grey + alpha is not mixed in).
    EXPECT_EQ(grey.at<std::uint8_t>(2, 3), 100) << type;
    EXPECT_EQ(bgr.at<cv::Vec3b>(2, 3), cv::Vec3b(100, 100, 100)) << type;
  }
}

}  // namespace
}  // namespace facecap::fusion
