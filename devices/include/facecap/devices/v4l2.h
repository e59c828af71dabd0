#pragma once
// v4l2:// — UVC webcams and V4L2 capture devices through libv4l2 (devices/v4l2/).
//
// URI: v4l2://PATH[?format=GREY|YUYV|MJPG|RGB3&width=N&height=N], PATH a /dev/v4l/by-id/... name
// (stable across reboots and ports; what enumerate() lists when udev made one) or /dev/videoN.
// Without `format`, the first of GREY, YUYV, MJPG, RGB3 the device offers is negotiated, at the
// largest size it offers in that format unless width/height are given. Frames come through mmap
// streaming; libv4l2's own format emulation is switched off (V4L2_DISABLE_CONVERSION) so that the
// conversion is facecap's, tested, and the same as for other backends (pixel_convert.h).
// Software trigger is emulated: the frame returned is the first one exposed after the trigger.

#include <filesystem>
#include <memory>
#include <string>

#include "facecap/devices/backend.h"

namespace facecap::devices {

std::unique_ptr<Backend> make_v4l2_backend();

// What enumerate() does, on any folders: the capture devices among `dev_dir`/video*, each under
// its by-id name from `by_id_dir` when one links to it. Missing folders are an empty list.
std::vector<DeviceListing> enumerate_v4l2(const std::filesystem::path& dev_dir = "/dev",
                                          const std::filesystem::path& by_id_dir = "/dev/v4l/by-id");

// The V4L2 fourcc ("GREY", "YUYV", "MJPG", "RGB3") for a pixel format; empty when V4L2 has none
// facecap negotiates.
std::string v4l2_fourcc_name(PixelFormat format);

}  // namespace facecap::devices
