// FakeGigeServer (fake_gige_server.h): ArvGvFakeCamera with a fill-pattern callback that encodes
// the source's image in the client's pixel format into the outgoing buffer.
#include "facecap/devices/fake_gige_server.h"

#include <arv.h>

#include <algorithm>
#include <cstring>
#include <spdlog/spdlog.h>

#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/pixel_encode.h"
#include "arv_pixel_formats.h"

namespace facecap::devices {
namespace fs = std::filesystem;

bool FakeGigeOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) return fail("width and height must be 1..16384");
  if (!(frame_rate_hz > 0 && frame_rate_hz <= 1000)) return fail("frame rate must be in (0, 1000] Hz");
  if (!(lost_packet_ratio >= 0 && lost_packet_ratio < 1)) return fail("lost packet ratio must be in [0, 1)");
  if (serial.empty() || serial.size() > 15) return fail("serial must be 1..15 characters");
  if (interface_address.empty()) return fail("no interface address");
  return true;
}

FakeGigeServer::FakeGigeServer(const FakeGigeOptions& options, FrameSource source)
    : options_(options), source_(std::move(source)) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error(ErrorKind::usage, "fake GigE camera", why);
  ArvGvFakeCamera* gv = arv_gv_fake_camera_new(options_.interface_address.c_str(), options_.serial.c_str());
  if (gv == nullptr || !arv_gv_fake_camera_is_running(gv)) {
    if (gv) g_object_unref(gv);
    throw Error(ErrorKind::device_busy, options_.interface_address,
                "cannot serve a GigE Vision camera here (GVCP port 3956 taken, or no such interface)");
  }
  camera_ = gv;
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(gv);
  // The stream thread reads these registers for every frame; set them before anyone connects.
  const auto w = static_cast<guint32>(options_.width), h = static_cast<guint32>(options_.height);
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, std::max<guint32>(w, ARV_FAKE_CAMERA_SENSOR_WIDTH));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, std::max<guint32>(h, ARV_FAKE_CAMERA_SENSOR_HEIGHT));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, w);
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_HEIGHT, h);
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_ACQUISITION_FRAME_PERIOD_US,
                                 static_cast<guint32>(1e6 / options_.frame_rate_hz));
  arv_fake_camera_set_trigger_frequency(fake, options_.frame_rate_hz);
  arv_fake_camera_set_fill_pattern(fake, &FakeGigeServer::fill, this);
  if (options_.lost_packet_ratio > 0) {
    g_object_set(gv, "gvsp-lost-ratio", options_.lost_packet_ratio, nullptr);
  }
}

FakeGigeServer::~FakeGigeServer() {
  if (camera_ == nullptr) return;
  auto* gv = static_cast<ArvGvFakeCamera*>(camera_);
  // Back to Aravis's own pattern before the callback's owner goes away.
  arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(gv), nullptr, nullptr);
  g_object_unref(gv);
}

void FakeGigeServer::fill(ArvBuffer* buffer, void* self_ptr, unsigned, unsigned, unsigned arv_format) {
  auto* self = static_cast<FakeGigeServer*>(self_ptr);
  size_t size = 0;
  auto* data = static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, &size)));
  const int width = arv_buffer_get_image_width(buffer);
  const int height = arv_buffer_get_image_height(buffer);
  // arv_buffer_get_data() reports the bytes received so far, 0 on the camera side; the fake
  // camera has already checked that the buffer holds width x height pixels of this format
  // (else it marks it SIZE_MISMATCH and does not call us).
  const std::size_t bytes = static_cast<std::size_t>(width) * height * ARV_PIXEL_FORMAT_BIT_PER_PIXEL(arv_format) / 8;
  if (data == nullptr || width <= 0 || height <= 0 || (size != 0 && bytes > size)) return;
  std::memset(data, 0, bytes);
  const auto format = aravis_formats::from_arv(static_cast<ArvPixelFormat>(arv_format));
  if (!format || !can_encode(*format)) {
    spdlog::warn("fake GigE camera: a client chose pixel format {:#x}, which it cannot send; sending black",
                 arv_format);
    return;
  }
  FakeGigeRequest request;
  request.index = self->served_++;
  request.block_id = arv_buffer_get_frame_id(buffer);
  request.pixel_format = *format;
  cv::Mat encoded;
  try {
    encoded = encode_image(self->source_(request), *format);
  } catch (const std::exception& e) {
    spdlog::warn("fake GigE camera: frame source failed: {}", e.what());
    return;
  }
  const cv::Mat out(height, width, encoded.type(), data);
  const cv::Rect common(0, 0, std::min(width, encoded.cols), std::min(height, encoded.rows));
  encoded(common).copyTo(out(common));
}

FrameSource png_folder_source(const fs::path& dir, cv::Size* size) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(ErrorKind::file_not_found, dir.string(), "no such folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".png") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(ErrorKind::file_not_found, dir.string(), "holds no .png frames");
  auto images = std::make_shared<std::vector<cv::Mat>>();
  for (const auto& f : files) {
    cv::Mat image = read_image(f);
    if (image.type() != CV_8UC1 && image.type() != CV_16UC1 && image.type() != CV_8UC3) {
      throw Error(ErrorKind::malformed, f.string(), "a served frame must be 8- or 16-bit grey or 8-bit colour");
    }
    if (!images->empty() && (image.size() != images->front().size() || image.type() != images->front().type())) {
      throw Error(ErrorKind::inconsistent, f.string(), "differs in size or bit depth from " + files.front().string());
    }
    images->push_back(std::move(image));
  }
  if (size) *size = images->front().size();
  return [images](const FakeGigeRequest& r) { return (*images)[r.index % images->size()]; };
}

}  // namespace facecap::devices
