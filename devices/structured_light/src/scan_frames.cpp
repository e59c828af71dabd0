// The raw scan folder: sequence.json plus frames/NNN.png, or a bare OpenCV-layout capture.
#include "facecap/structured_light/scan_frames.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/core/parallel_tasks.h"

namespace facecap::structured_light {
namespace fs = std::filesystem;
namespace {

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".pgm" || ext == ".bmp";
}

// A frame as the decoder wants it: one channel, 8 or 16 bits.
cv::Mat as_grey(cv::Mat image, const fs::path& file) {
  if (image.depth() != CV_8U && image.depth() != CV_16U)
    throw Error(ErrorKind::malformed, file.string(), "is not an 8- or 16-bit image");
  if (image.channels() == 3) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2GRAY);
  else if (image.channels() != 1) throw Error(ErrorKind::malformed, file.string(), "has an unusable channel count");
  return image;
}

// Reads the frames on both cores (PNG decoding is most of reading a scan), then checks them in
// sequence order, so the frames and the error on a bad one are those of reading one by one: the
// first bad frame in the sequence is named, whichever thread met it first.
std::vector<cv::Mat> read_frames(const std::vector<fs::path>& files) {
  std::vector<cv::Mat> images(files.size());
  const std::vector<std::exception_ptr> failures = run_tasks_in_parallel(
      static_cast<int>(files.size()), [&](int i) {
        const fs::path& file = files[static_cast<std::size_t>(i)];
        images[static_cast<std::size_t>(i)] = as_grey(read_image(file), file);
      });
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (failures[i]) std::rethrow_exception(failures[i]);
    const cv::Mat& image = images[i];
    const cv::Mat& first = images.front();
    if (image.size() != first.size())
      throw Error(ErrorKind::inconsistent, files[i].string(),
                  "is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + " but " +
                      files.front().filename().string() + " is " + std::to_string(first.cols) + "x" +
                      std::to_string(first.rows));
    if (image.depth() != first.depth())
      throw Error(ErrorKind::inconsistent, files[i].string(), "has a bit depth other than the first frame's");
  }
  return images;
}

}  // namespace

std::string scan_frame_name(int i) {
  char name[32];
  std::snprintf(name, sizeof name, "%03d.png", i);
  return name;
}

ScanFrames read_scan_frames(const fs::path& dir, std::optional<cv::Size> projector) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(fs::exists(dir, ec) ? ErrorKind::malformed : ErrorKind::file_not_found, dir.string(),
                fs::exists(dir, ec) ? "is not a folder" : "does not exist");
  ScanFrames scan;
  const fs::path seq_file = dir / "sequence.json";
  if (fs::exists(seq_file, ec)) {
    scan.sequence = read_sequence(seq_file);
    scan.exposure = read_sequence_exposure(seq_file);
    if (projector && (projector->width != scan.sequence.width() || projector->height != scan.sequence.height()))
      throw Error(ErrorKind::inconsistent, seq_file.string(),
                  "says the projector is " + std::to_string(scan.sequence.width()) + "x" +
                      std::to_string(scan.sequence.height()) + " but " + std::to_string(projector->width) + "x" +
                      std::to_string(projector->height) + " was given");
    const fs::path frames = dir / "frames";
    for (int i = 0; i < scan.sequence.size(); ++i) {
      const fs::path f = frames / scan_frame_name(i);
      if (!fs::exists(f, ec))
        throw Error(ErrorKind::inconsistent, f.string(),
                    "is missing: sequence.json lists " + std::to_string(scan.sequence.size()) + " frames");
      scan.files.push_back(f);
    }
    if (fs::exists(frames / scan_frame_name(scan.sequence.size()), ec))
      throw Error(ErrorKind::inconsistent, (frames / scan_frame_name(scan.sequence.size())).string(),
                  "is one frame more than the " + std::to_string(scan.sequence.size()) + " sequence.json lists");
  } else {
    if (!projector)
      throw Error(ErrorKind::usage, "--projector",
                  "is needed: " + dir.string() + " has no sequence.json, so it is read as OpenCV's Gray-code layout");
    scan.sequence = opencv_graycode_layout(projector->width, projector->height);
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.is_regular_file() && is_image_file(entry.path())) scan.files.push_back(entry.path());
    std::sort(scan.files.begin(), scan.files.end());
    if (static_cast<int>(scan.files.size()) != scan.sequence.size())
      throw Error(ErrorKind::inconsistent, dir.string(),
                  "holds " + std::to_string(scan.files.size()) + " images, but OpenCV's Gray-code layout for a " +
                      std::to_string(projector->width) + "x" + std::to_string(projector->height) +
                      " projector followed by white and black has " + std::to_string(scan.sequence.size()));
  }
  scan.images = read_frames(scan.files);
  return scan;
}

void write_scan_frames(const fs::path& dir, const PatternSequence& sequence, const std::vector<cv::Mat>& images,
                       const std::optional<SequenceExposure>& exposure) {
  if (static_cast<int>(images.size()) != sequence.size())
    throw Error(ErrorKind::inconsistent, dir.string(),
                std::to_string(images.size()) + " frames for a sequence of " + std::to_string(sequence.size()));
  for (const cv::Mat& m : images)
    if (m.size() != images.front().size() || m.type() != images.front().type())
      throw Error(ErrorKind::inconsistent, dir.string(), "frames of different sizes or types");
  ensure_directory(dir / "frames");
  for (std::size_t i = 0; i < images.size(); ++i) write_image(dir / "frames" / scan_frame_name(static_cast<int>(i)), images[i]);
  // sequence.json last: a folder with it is complete.
  write_sequence(sequence, dir / "sequence.json", exposure);
}

}  // namespace facecap::structured_light
