#pragma once
// facecap's pixel formats (frame.h) and Aravis's names for them: one table for the aravis://
// backend, which reads what a camera sends, and the fake GigE server, which sends what a client
// chose. Private to devices/aravis/.

#include <arv.h>

#include <optional>

#include "facecap/devices/frame.h"

namespace facecap::devices::aravis_formats {

struct PixelFormatPair {
  PixelFormat ours;
  ArvPixelFormat theirs;
};

inline constexpr PixelFormatPair kPixelFormats[] = {
    {PixelFormat::mono8, ARV_PIXEL_FORMAT_MONO_8},          {PixelFormat::mono16, ARV_PIXEL_FORMAT_MONO_16},
    {PixelFormat::rgb8, ARV_PIXEL_FORMAT_RGB_8_PACKED},     {PixelFormat::bgr8, ARV_PIXEL_FORMAT_BGR_8_PACKED},
    {PixelFormat::yuyv, ARV_PIXEL_FORMAT_YUV_422_YUYV_PACKED}, {PixelFormat::bayer_rg8, ARV_PIXEL_FORMAT_BAYER_RG_8},
    {PixelFormat::bayer_gr8, ARV_PIXEL_FORMAT_BAYER_GR_8},  {PixelFormat::bayer_gb8, ARV_PIXEL_FORMAT_BAYER_GB_8},
    {PixelFormat::bayer_bg8, ARV_PIXEL_FORMAT_BAYER_BG_8},
};

inline std::optional<PixelFormat> from_arv(ArvPixelFormat format) {
  for (const auto& p : kPixelFormats)
    if (p.theirs == format) return p.ours;
  return std::nullopt;
}

inline std::optional<ArvPixelFormat> to_arv(PixelFormat format) {
  for (const auto& p : kPixelFormats)
    if (p.ours == format) return p.theirs;
  return std::nullopt;
}

}  // namespace facecap::devices::aravis_formats
