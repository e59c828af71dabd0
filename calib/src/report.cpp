// The HTML report. Pictures are inline SVG so the page is one file that opens anywhere.
#include "format_number.h"
#include "facecap/calib/report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::calib {
namespace {

using detail::fmt;

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

// Blue (0) to red (1).
std::string colour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const int r = static_cast<int>(255 * t), b = static_cast<int>(255 * (1 - t)), g = static_cast<int>(80 * (1 - std::abs(2 * t - 1)));
  std::ostringstream s;
  s << "rgb(" << r << "," << g << "," << b << ")";
  return s.str();
}

constexpr double kPictureWidth = 480;

std::string residual_vectors(const ReportDevice& d) {
  const double k = kPictureWidth / d.width;
  std::vector<double> norms;
  for (const auto& r : d.residuals) norms.push_back(r.residual.norm());
  double typical = 0;
  if (!norms.empty()) {
    std::nth_element(norms.begin(), norms.begin() + static_cast<long>(norms.size() / 2), norms.end());
    typical = norms[norms.size() / 2];
  }
  // Vectors drawn so that a median residual is 8 display pixels long.
  const double gain = typical > 0 ? 8.0 / (typical * k) : 1.0;
  std::ostringstream s;
  s << "<figure><svg width='" << kPictureWidth << "' height='" << d.height * k << "' style='background:#f4f4f4'>";
  for (const auto& r : d.residuals) {
    const double x = r.pixel.x() * k, y = r.pixel.y() * k;
    s << "<line x1='" << fmt(x, 1) << "' y1='" << fmt(y, 1) << "' x2='" << fmt(x + r.residual.x() * gain * k, 1)
      << "' y2='" << fmt(y + r.residual.y() * gain * k, 1) << "' stroke='#c00' stroke-width='1'/>";
  }
  s << "</svg><figcaption>residual vectors per corner (x" << fmt(gain, 0) << "; median "
    << fmt(typical, 3) << " px)</figcaption></figure>";
  return s.str();
}

std::string histogram(const ReportDevice& d) {
  constexpr int kBins = 30;
  double top = 0;
  for (const auto& r : d.residuals) top = std::max(top, r.residual.norm());
  if (top <= 0) top = 1;
  std::vector<int> bins(kBins, 0);
  for (const auto& r : d.residuals) ++bins[static_cast<size_t>(std::min(kBins - 1, static_cast<int>(r.residual.norm() / top * kBins)))];
  const int most = std::max(1, *std::max_element(bins.begin(), bins.end()));
  std::ostringstream s;
  s << "<figure><svg width='300' height='160' style='background:#f4f4f4'>";
  for (int i = 0; i < kBins; ++i) {
    const double h = 140.0 * bins[static_cast<size_t>(i)] / most;
    s << "<rect x='" << i * 10 << "' y='" << fmt(150 - h, 1) << "' width='9' height='" << fmt(h, 1) << "' fill='#36c'/>";
  }
  s << "</svg><figcaption>|residual| histogram, 0 to " << fmt(top, 3) << " px</figcaption></figure>";
  return s.str();
}

std::string pose_rms(const ReportDevice& d) {
  double top = 0;
  for (double v : d.pose_rms_px)
    if (std::isfinite(v)) top = std::max(top, v);
  if (top <= 0) top = 1;
  const double bar = std::max(4.0, std::min(30.0, 300.0 / std::max<size_t>(1, d.pose_rms_px.size())));
  std::ostringstream s;
  s << "<figure><svg width='" << fmt(bar * d.pose_rms_px.size() + 10, 0) << "' height='160' style='background:#f4f4f4'>";
  for (size_t i = 0; i < d.pose_rms_px.size(); ++i) {
    if (!std::isfinite(d.pose_rms_px[i])) continue;
    const double h = 140.0 * d.pose_rms_px[i] / top;
    s << "<rect x='" << fmt(i * bar, 1) << "' y='" << fmt(150 - h, 1) << "' width='" << fmt(bar - 1, 1) << "' height='"
      << fmt(h, 1) << "' fill='#393'><title>pose " << i << ": " << fmt(d.pose_rms_px[i], 3) << " px</title></rect>";
  }
  s << "</svg><figcaption>RMS per pose (max " << fmt(top, 3) << " px)</figcaption></figure>";
  return s.str();
}

std::string coverage(const ReportDevice& d) {
  const double k = kPictureWidth / d.width;
  constexpr int kCols = 16, kRows = 12;
  std::vector<int> cells(kCols * kRows, 0);
  for (const auto& r : d.residuals) {
    const int cx = std::clamp(static_cast<int>(r.pixel.x() / d.width * kCols), 0, kCols - 1);
    const int cy = std::clamp(static_cast<int>(r.pixel.y() / d.height * kRows), 0, kRows - 1);
    ++cells[static_cast<size_t>(cy * kCols + cx)];
  }
  const int most = std::max(1, *std::max_element(cells.begin(), cells.end()));
  int empty = 0;
  std::ostringstream s;
  s << "<figure><svg width='" << kPictureWidth << "' height='" << d.height * k << "'>";
  for (int y = 0; y < kRows; ++y)
    for (int x = 0; x < kCols; ++x) {
      const int n = cells[static_cast<size_t>(y * kCols + x)];
      empty += n == 0;
      const int grey = 255 - static_cast<int>(200.0 * n / most);
      s << "<rect x='" << fmt(x * kPictureWidth / kCols, 1) << "' y='" << fmt(y * d.height * k / kRows, 1) << "' width='"
        << fmt(kPictureWidth / kCols, 1) << "' height='" << fmt(d.height * k / kRows, 1) << "' fill='rgb(" << grey << ","
        << grey << ",255)' stroke='#ddd'/>";
    }
  for (const auto& r : d.residuals)
    s << "<circle cx='" << fmt(r.pixel.x() * k, 1) << "' cy='" << fmt(r.pixel.y() * k, 1) << "' r='1' fill='#000'/>";
  s << "</svg><figcaption>coverage: corners over the image, " << empty << " of " << kCols * kRows
    << " cells empty</figcaption></figure>";
  return s.str();
}

std::string uncertainty(const ReportDevice& d) {
  if (!d.model || !d.covariance) return "<p>projection uncertainty: no covariance for this device</p>";
  constexpr int kCols = 16, kRows = 12;
  const double k = kPictureWidth / d.width;
  std::vector<double> sigma;
  double top = 0;
  for (int y = 0; y < kRows; ++y)
    for (int x = 0; x < kCols; ++x) {
      const Eigen::Vector2d p((x + 0.5) * d.width / kCols, (y + 0.5) * d.height / kRows);
      sigma.push_back(projection_sigma_px(*d.model, *d.covariance, p));
      if (std::isfinite(sigma.back())) top = std::max(top, sigma.back());
    }
  if (top <= 0) top = 1;
  std::ostringstream s;
  s << "<figure><svg width='" << kPictureWidth << "' height='" << d.height * k << "'>";
  for (int y = 0; y < kRows; ++y)
    for (int x = 0; x < kCols; ++x) {
      const double v = sigma[static_cast<size_t>(y * kCols + x)];
      s << "<rect x='" << fmt(x * kPictureWidth / kCols, 1) << "' y='" << fmt(y * d.height * k / kRows, 1) << "' width='"
        << fmt(kPictureWidth / kCols, 1) << "' height='" << fmt(d.height * k / kRows, 1) << "' fill='"
        << (std::isfinite(v) ? colour(v / top) : std::string("#000")) << "'><title>" << fmt(v, 3) << " px</title></rect>";
    }
  s << "</svg><figcaption>1-sigma projection uncertainty from the intrinsics' covariance (blue 0, red "
    << fmt(top, 3) << " px; board-pose uncertainty not included)</figcaption></figure>";
  return s.str();
}

}  // namespace

ReportDevice report_device(const RigDeviceReport& solved) {
  ReportDevice d;
  d.name = solved.device.name;
  d.width = solved.device.model.width();
  d.height = solved.device.model.height();
  d.residuals = solved.residuals;
  d.pose_rms_px = solved.pose_rms_px;
  d.model = solved.device.model;
  d.covariance = solved.covariance;
  return d;
}

ReportDevice report_device(const std::string& name, const CameraCalibrationSummary& solved) {
  ReportDevice d;
  d.name = name;
  d.width = solved.model.width();
  d.height = solved.model.height();
  // The report's pose axis is the input views' order; a view left out has no RMS (NaN).
  std::vector<double> sum2;
  std::vector<int> count;
  for (const auto& r : solved.residuals) {
    d.residuals.push_back({r.view, r.pixel, r.residual});
    const size_t v = static_cast<size_t>(r.view);
    if (v >= sum2.size()) sum2.resize(v + 1, 0), count.resize(v + 1, 0);
    sum2[v] += r.residual.squaredNorm();
    ++count[v];
  }
  for (size_t v = 0; v < sum2.size(); ++v)
    d.pose_rms_px.push_back(count[v] ? std::sqrt(sum2[v] / count[v]) : std::numeric_limits<double>::quiet_NaN());
  d.model = solved.model;
  d.covariance = solved.covariance;
  return d;
}

ReportDevice report_device(const DeviceCheck& checked, const RigDevice& device) {
  ReportDevice d;
  d.name = checked.name;
  d.width = checked.width;
  d.height = checked.height;
  d.residuals = checked.residuals;
  d.pose_rms_px = checked.pose_rms_px;
  d.model = device.model;
  // A rig file keeps only the sigmas: the map then ignores the correlations between parameters.
  if (device.params_stddev) {
    std::array<double, 81> c{};
    for (int i = 0; i < 9; ++i) c[static_cast<size_t>(i * 10)] = (*device.params_stddev)[static_cast<size_t>(i)] * (*device.params_stddev)[static_cast<size_t>(i)];
    d.covariance = c;
  }
  return d;
}

double projection_sigma_px(const CameraModel& model, const std::array<double, 81>& covariance,
                           const Eigen::Vector2d& pixel) {
  const auto ray = model.unproject(pixel);
  if (!ray) return std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix<double, 2, 9> j;
  for (int i = 0; i < 9; ++i) {
    CameraModel::Params lo = model.params(), hi = model.params();
    const double h = 1e-6 * std::max(1.0, std::abs(lo[static_cast<size_t>(i)]));
    lo[static_cast<size_t>(i)] -= h;
    hi[static_cast<size_t>(i)] += h;
    double a[2] = {0, 0}, b[2] = {0, 0};
    CameraModel::project(lo.data(), ray->data(), a);
    CameraModel::project(hi.data(), ray->data(), b);
    j(0, i) = (b[0] - a[0]) / (2 * h);
    j(1, i) = (b[1] - a[1]) / (2 * h);
  }
  const Eigen::Map<const Eigen::Matrix<double, 9, 9, Eigen::RowMajor>> c(covariance.data());
  const Eigen::Matrix2d s = j * c * j.transpose();
  return std::sqrt(std::max(0.0, s.trace() / 2));
}

void write_report(const std::filesystem::path& dir, const std::string& title, const std::string& summary_text,
                  const std::vector<ReportDevice>& devices) {
  std::ostringstream h;
  h << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>" << escape(title)
    << "</title><style>body{font-family:sans-serif;margin:2em}figure{display:inline-block;margin:0.5em;vertical-align:top}"
       "pre{background:#f4f4f4;padding:1em}</style></head><body><h1>"
    << escape(title) << "</h1><pre>" << escape(summary_text) << "</pre>";
  for (const ReportDevice& d : devices) {
    h << "<h2>" << escape(d.name) << " (" << d.width << "x" << d.height << ", " << d.residuals.size()
      << " corners)</h2>";
    h << residual_vectors(d) << histogram(d) << pose_rms(d) << coverage(d) << uncertainty(d);
  }
  h << "</body></html>\n";
  ensure_directory(dir);
  write_file_atomic(dir / "report.html", h.str());
}

}  // namespace facecap::calib
