// libcamera://: the camera manager starts (or fails soft) within its bound, lists what it has
// (nothing here), and unknown ids are typed errors; a still where a camera exists.
#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/devices/libcamera_backend.h"
#include "test_support.h"

namespace facecap::devices {
namespace {

using namespace std::chrono_literals;
using facecap::test::thrown_kind;

TEST(Libcamera, EnumeratesWithoutErrorWithinTheManagersStartBound) {
  auto backend = make_libcamera_backend();
  const auto t0 = std::chrono::steady_clock::now();
  const auto found = backend->enumerate();
  // The manager's start is bounded at 2 s; anything far beyond that is a hang.
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s);
  for (const auto& d : found) EXPECT_EQ(d.uri.rfind("libcamera://", 0), 0u);
  EXPECT_EQ(backend->enumerate().size(), found.size());  // a second call reuses the manager
}

TEST(Libcamera, UnknownIdIsNotFound) {
  EXPECT_EQ(thrown_kind([&] {
              make_libcamera_backend()->open_camera(parse_device_uri("libcamera:///base/no/such/camera"));
            }),
            ErrorKind::device_not_found);
}

TEST(LibcameraHardware, CapturesAStillFromTheFirstCamera) {
  auto backend = make_libcamera_backend();
  const auto found = backend->enumerate();
  if (found.empty()) GTEST_SKIP() << "libcamera sees no camera on this machine";
  auto camera = backend->open_camera(parse_device_uri(found.front().uri));
  const Frame f = camera->capture(5000ms);
  EXPECT_FALSE(f.image.empty());
}

}  // namespace
}  // namespace facecap::devices
