#pragma once
// A GigE Vision camera served by this process on a local interface, built on Aravis's own
// ArvGvFakeCamera: it answers discovery and GVCP on port 3956 and streams GVSP exactly as a real
// camera does, so that aravis:// clients (the range finder, capture sessions, tests) run end to
// end over the real protocol. The pixels come from a FrameSource: a folder of PNGs
// (png_folder_source), or any callback, e.g. one that renders the virtual rig.
//
// Threads: Aravis calls the source on its camera thread, one frame at a time. Ownership: the
// server owns the fake camera; destroying it stops serving.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "facecap/devices/frame.h"

typedef struct _ArvBuffer ArvBuffer;  // Aravis's buffer type, as arvtypes.h declares it

namespace facecap::devices {

struct FakeGigeRequest {
  std::uint64_t index = 0;     // frames served before this one (0, 1, 2, ...)
  std::uint64_t block_id = 0;  // the GVSP block id the frame goes out with (16 bit, wraps to 1)
  // The format the client chose (GenICam PixelFormat): the source may render to suit it, e.g. a
  // grey render for mono8, but need not; the server converts either way.
  PixelFormat pixel_format = PixelFormat::mono8;
};

// Returns the frame to send: of the server's size, CV_8UC1, CV_16UC1 or CV_8UC3 (BGR). The server
// encodes it in the client's pixel format (pixel_encode.h): Mono8, Mono16, RGB8 or one of the four
// Bayer 8 mosaics, the formats Aravis's fake camera advertises in its GenICam. A frame of another
// size is cropped or zero-padded at its top-left corner.
using FrameSource = std::function<cv::Mat(const FakeGigeRequest&)>;

struct FakeGigeOptions {
  std::string interface_address = "127.0.0.1";
  std::string serial = "FCSIM01";  // the device id becomes "Aravis-Fake-" + serial
  int width = 640;
  int height = 480;
  double frame_rate_hz = 25;
  double lost_packet_ratio = 0;  // 0..1, GVSP packets dropped on purpose (fault injection)

  bool IsValid(std::string* error) const;
};

class FakeGigeServer {
 public:
  // Throws facecap::Error: usage (invalid options), device_busy (the GVCP port is taken).
  FakeGigeServer(const FakeGigeOptions& options, FrameSource source);
  ~FakeGigeServer();
  FakeGigeServer(const FakeGigeServer&) = delete;
  FakeGigeServer& operator=(const FakeGigeServer&) = delete;

  std::string device_id() const { return "Aravis-Fake-" + options_.serial; }
  std::string uri() const { return "aravis://" + device_id(); }
  std::uint64_t frames_served() const { return served_; }

 private:
  // Aravis's ArvFakeCameraFillPattern, exactly: called on the fake camera's thread.
  static void fill(ArvBuffer* buffer, void* self, unsigned exposure_us, unsigned gain, unsigned pixel_format);

  FakeGigeOptions options_;
  FrameSource source_;
  void* camera_ = nullptr;  // ArvGvFakeCamera*
  std::atomic<std::uint64_t> served_{0};
};

// Every PNG in `dir` (8- or 16-bit grey, or 8-bit colour), in file-name order, all of one size and
// type, served in turn (frame i is image i % count). Throws facecap::Error: file_not_found,
// malformed, inconsistent.
FrameSource png_folder_source(const std::filesystem::path& dir, cv::Size* size = nullptr);

}  // namespace facecap::devices
