// Rasterising and printing boards. Both draw board_black_rects(): the raster by exact box-filter
// coverage (separable for axis-aligned rectangles), the vector prints through cairo.
#include "facecap/calib/board_render.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"

namespace facecap::calib {
namespace {

constexpr double kPrintMarginM = 0.015;
constexpr double kScaleBarM = 0.05;
constexpr double kPointsPerMetre = 72.0 / 0.0254;

// Calls f(i, overlap) for every pixel i in [0, limit) whose span [i, i + 1) overlaps [a, b)
// (edge coordinates: pixel i covers [i, i + 1)).
template <typename F>
void for_each_overlap(double a, double b, int limit, F&& f) {
  const int first = std::max(0, static_cast<int>(std::floor(a)));
  const int last = std::min(limit - 1, static_cast<int>(std::ceil(b)) - 1);
  for (int i = first; i <= last; ++i) {
    const double overlap = std::min(b, i + 1.0) - std::max(a, static_cast<double>(i));
    if (overlap > 0) f(i, overlap);
  }
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void write_vector_print(const BoardSpec& spec, const std::filesystem::path& path, bool pdf) {
  const double page_w = (spec.width_m() + 2 * kPrintMarginM) * kPointsPerMetre;
  const double page_h = (spec.height_m() + 2 * kPrintMarginM) * kPointsPerMetre;
  std::string bytes;
  cairo_surface_t* surface = pdf ? cairo_pdf_surface_create_for_stream(append_to_string, &bytes, page_w, page_h)
                                 : cairo_svg_surface_create_for_stream(append_to_string, &bytes, page_w, page_h);
  if (pdf) cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, describe_board(spec).c_str());
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  // Draw in metres from the pattern's origin.
  cairo_save(cr);
  cairo_scale(cr, kPointsPerMetre, kPointsPerMetre);
  cairo_translate(cr, kPrintMarginM, kPrintMarginM);
  for (const BoardRect& r : board_black_rects(spec)) cairo_rectangle(cr, r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
  cairo_fill(cr);
  // Scale bar below the pattern: 50 mm long, 1 mm thick.
  cairo_rectangle(cr, 0, spec.height_m() + kPrintMarginM * 0.4, kScaleBarM, 0.001);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 8);
  cairo_move_to(cr, kPrintMarginM * kPointsPerMetre, kPrintMarginM * 0.6 * kPointsPerMetre);
  cairo_show_text(cr, describe_board(spec).c_str());
  cairo_move_to(cr, (kPrintMarginM + kScaleBarM + 0.003) * kPointsPerMetre,
                (spec.height_m() + kPrintMarginM * 1.4 + 0.001) * kPointsPerMetre);
  cairo_show_text(cr, "50 mm: print at 100 % (no fit-to-page) and check with a ruler");
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw Error(ErrorKind::io, path.string(), std::string("cairo could not draw the print: ") + cairo_status_to_string(status));
  write_file_atomic(path, bytes);
}

void write_raster_print(const BoardSpec& spec, const std::filesystem::path& path, double dpi) {
  const double ppm = dpi / 0.0254;
  const int margin = static_cast<int>(std::lround(kPrintMarginM * ppm));
  cv::Mat image = render_board(spec, ppm, margin);
  const double scale = std::max(0.3, margin / 120.0);
  const int thickness = std::max(1, static_cast<int>(std::lround(scale * 1.5)));
  cv::putText(image, describe_board(spec), cv::Point(margin, margin * 6 / 10), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(0), thickness, cv::LINE_AA);
  const int bar_y = margin + static_cast<int>(std::lround(spec.height_m() * ppm + kPrintMarginM * 0.4 * ppm));
  const int bar_len = static_cast<int>(std::lround(kScaleBarM * ppm));
  const int bar_h = std::max(1, static_cast<int>(std::lround(0.001 * ppm)));
  cv::rectangle(image, cv::Rect(margin, bar_y, bar_len, bar_h), cv::Scalar(0), cv::FILLED);
  std::ostringstream note;
  note << "50 mm at " << dpi << " dpi";
  cv::putText(image, note.str(), cv::Point(margin + bar_len + margin / 5, bar_y + bar_h), cv::FONT_HERSHEY_SIMPLEX,
              scale * 0.8, cv::Scalar(0), thickness, cv::LINE_AA);
  write_image(path, image);
}

}  // namespace

cv::Mat render_board(const BoardSpec& spec, double pixels_per_metre, int margin_px) {
  if (!(pixels_per_metre > 0) || margin_px < 0)
    throw Error(ErrorKind::usage, "render_board", "pixels per metre must be positive and the margin not negative");
  const double w = std::ceil(spec.width_m() * pixels_per_metre - 1e-9) + 2.0 * margin_px;
  const double h = std::ceil(spec.height_m() * pixels_per_metre - 1e-9) + 2.0 * margin_px;
  if (!(w >= 1 && h >= 1) || w * h > double(1 << 28))
    throw Error(ErrorKind::usage, "render_board", "the image would be " + std::to_string(w) + "x" + std::to_string(h) + " px");
  const int width = static_cast<int>(w), height = static_cast<int>(h);
  cv::Mat black(height, width, CV_64F, cv::Scalar(0));
  for (const BoardRect& r : board_black_rects(spec)) {
    const double x0 = margin_px + r.x0 * pixels_per_metre, x1 = margin_px + r.x1 * pixels_per_metre;
    const double y0 = margin_px + r.y0 * pixels_per_metre, y1 = margin_px + r.y1 * pixels_per_metre;
    for_each_overlap(y0, y1, height, [&](int v, double cover_v) {
      double* row = black.ptr<double>(v);
      for_each_overlap(x0, x1, width, [&](int u, double cover_u) { row[u] += cover_u * cover_v; });
    });
  }
  cv::Mat out;
  black.convertTo(out, CV_8U, -255.0, 255.0);  // saturating: coverage 1 -> 0, 0 -> 255
  return out;
}

std::string describe_board(const BoardSpec& spec) {
  std::ostringstream s;
  s << to_string(spec.type) << ": ";
  if (spec.type == BoardType::aprilgrid) {
    s << spec.tag_cols << "x" << spec.tag_rows << " tags of " << spec.tag_size * 1000 << " mm, gap "
      << spec.tag_spacing * spec.tag_size * 1000 << " mm (spacing " << spec.tag_spacing << "), " << spec.dictionary;
  } else {
    s << spec.squares_x << "x" << spec.squares_y << " squares of " << spec.square_size * 1000 << " mm";
    if (spec.type != BoardType::chessboard) s << ", markers " << spec.marker_size * 1000 << " mm " << spec.dictionary;
  }
  s << "; pattern " << spec.width_m() * 1000 << " x " << spec.height_m() * 1000 << " mm";
  return s.str();
}

void write_board_print(const BoardSpec& spec, const std::filesystem::path& path, double dpi) {
  if (!(dpi >= 50 && dpi <= 2400)) throw Error(ErrorKind::usage, "--dpi", "must be between 50 and 2400");
  const std::string ext = lower_extension(path);
  if (ext == ".png") write_raster_print(spec, path, dpi);
  else if (ext == ".svg") write_vector_print(spec, path, false);
  else if (ext == ".pdf") write_vector_print(spec, path, true);
  else throw Error(ErrorKind::usage, path.string(), "the print must be .png, .svg or .pdf");
}

}  // namespace facecap::calib
