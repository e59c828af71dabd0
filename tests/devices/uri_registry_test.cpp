#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/devices/backend.h"
#include "facecap/devices/uri.h"

namespace facecap::devices {
namespace {

TEST(DeviceUri, ParsesBackendIdAndQuery) {
  const DeviceUri uri = parse_device_uri("aravis://Aravis-Fake-GV01?packet_size=1400&resend=on");
  EXPECT_EQ(uri.backend, "aravis");
  EXPECT_EQ(uri.id, "Aravis-Fake-GV01");
  EXPECT_EQ(uri.param("packet_size"), "1400");
  EXPECT_EQ(uri.param("resend"), "on");
  EXPECT_EQ(uri.param("absent", "x"), "x");
}

TEST(DeviceUri, KeepsPathsAndDecodesEscapes) {
  EXPECT_EQ(parse_device_uri("replay:///data/session 1").id, "/data/session 1");
  EXPECT_EQ(parse_device_uri("v4l2:///dev/v4l/by-id/usb-Cam%20X-video-index0").id, "/dev/v4l/by-id/usb-Cam X-video-index0");
  const DeviceUri uri = parse_device_uri("sim://rig?noise=0.5");
  EXPECT_EQ(parse_device_uri(uri.to_string()).param("noise"), "0.5");
  EXPECT_EQ(parse_device_uri(parse_device_uri("replay:///a b?k=v w").to_string()).id, "/a b");
}

TEST(DeviceUri, RefusesMalformedUrisAsUsageErrors) {
  for (const char* bad : {"", "sim", "://rig", "sim://", "SIM://rig", "sim://rig?flag", "sim://rig?=x", "v4l2://%zz"}) {
    try {
      parse_device_uri(bad);
      FAIL() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::usage) << bad;
    }
  }
}

class NullBackend : public Backend {
 public:
  std::string scheme() const override { return "nulltest"; }
  std::vector<DeviceListing> enumerate() override { return {{"nulltest://one", DeviceRole::camera, "nothing"}}; }
};

TEST(Registry, UnknownSchemeIsDeviceNotFoundAndRolesAreChecked) {
  register_backend(std::make_unique<NullBackend>());
  try {
    open_camera("nosuchbackend://x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::device_not_found);
    EXPECT_EQ(exit_code_for(e.kind()), 4);
  }
  try {
    open_projector("nulltest://one");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::unsupported_setting);
  }
  bool listed = false;
  for (const auto& d : list_devices()) listed |= d.uri == "nulltest://one";
  EXPECT_TRUE(listed);
}

}  // namespace
}  // namespace facecap::devices
