// x11:// display projector through Xlib (see projector_backends.h).
#include <charconv>
#include <cstring>
#include <mutex>
#include <thread>

#include "facecap/core/error.h"
#include "facecap/structured_light/projector_backends.h"

// Xlib last: its macros (None, Status, ...) would break the headers above.
#include <X11/Xlib.h>
#include <X11/Xutil.h>

namespace facecap::structured_light {
namespace {

// Xlib's default error handler exits the process; this one records the error for the caller.
std::mutex g_x_error_mutex;
int g_last_x_error = 0;
int record_x_error(Display*, XErrorEvent* e) {
  g_last_x_error = e->error_code;
  return 0;
}

int int_param(const devices::DeviceUri& uri, const std::string& key, int fallback, int lo, int hi) {
  const std::string v = uri.param(key);
  if (v.empty()) return fallback;
  int out = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (ec != std::errc() || end != v.data() + v.size() || out < lo || out > hi)
    throw Error(ErrorKind::usage, uri.to_string(), key + "=" + v + " is not a whole number in " + std::to_string(lo) +
                                                       " .. " + std::to_string(hi));
  return out;
}

class X11Projector final : public devices::Projector {
 public:
  explicit X11Projector(const devices::DeviceUri& uri) : uri_(uri.to_string()) {
    settle_ = std::chrono::milliseconds(int_param(uri, "settle_ms", 50, 0, 10000));
    const std::string name = uri.id.empty() ? std::string() : uri.id;
    {
      std::lock_guard<std::mutex> lock(g_x_error_mutex);
      XSetErrorHandler(record_x_error);
    }
    display_ = XOpenDisplay(name.empty() ? nullptr : name.c_str());
    if (!display_) throw Error(ErrorKind::device_not_found, uri_, "cannot open X display \"" + name + "\"");
    const int screen = int_param(uri, "screen", DefaultScreen(display_), 0, 255);
    if (screen >= ScreenCount(display_)) {
      XCloseDisplay(display_);
      throw Error(ErrorKind::device_not_found, uri_, "the display has no screen " + std::to_string(screen));
    }
    screen_ = screen;
    width_ = DisplayWidth(display_, screen_);
    height_ = DisplayHeight(display_, screen_);
    if (!XMatchVisualInfo(display_, screen_, 24, TrueColor, &visual_)) {
      XCloseDisplay(display_);
      throw Error(ErrorKind::unsupported_setting, uri_, "the screen has no 24-bit TrueColor visual");
    }
    XSetWindowAttributes attrs{};
    attrs.override_redirect = True;  // no window manager: no decorations, no placement, no scaling
    attrs.background_pixel = BlackPixel(display_, screen_);
    attrs.border_pixel = 0;
    attrs.colormap = XCreateColormap(display_, RootWindow(display_, screen_), visual_.visual, AllocNone);
    colormap_ = attrs.colormap;
    window_ = XCreateWindow(display_, RootWindow(display_, screen_), 0, 0, static_cast<unsigned>(width_),
                            static_cast<unsigned>(height_), 0, 24, InputOutput, visual_.visual,
                            CWOverrideRedirect | CWBackPixel | CWBorderPixel | CWColormap, &attrs);
    XStoreName(display_, window_, "facecap projector");
    gc_ = XCreateGC(display_, window_, 0, nullptr);
    XMapRaised(display_, window_);
    XSync(display_, False);
    buffer_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4);
    image_ = XCreateImage(display_, visual_.visual, 24, ZPixmap, 0, reinterpret_cast<char*>(buffer_.data()),
                          static_cast<unsigned>(width_), static_cast<unsigned>(height_), 32, width_ * 4);
    if (!image_ || image_->bits_per_pixel != 32) {
      close();
      throw Error(ErrorKind::unsupported_setting, uri_, "the server's 24-bit images are not 32 bits per pixel");
    }
    blank();
  }
  ~X11Projector() override { close(); }

  devices::ProjectorInfo info() const override {
    return {uri_, "X11 display " + std::string(DisplayString(display_)) + " screen " + std::to_string(screen_), width_,
            height_, std::chrono::duration_cast<std::chrono::microseconds>(settle_)};
  }

  void show(const cv::Mat& pattern, int pattern_index) override {
    if (pattern.type() != CV_8UC1 || pattern.cols != width_ || pattern.rows != height_)
      throw Error(ErrorKind::inconsistent, uri_,
                  "shows 8-bit grey images of exactly " + std::to_string(width_) + "x" + std::to_string(height_) +
                      " (no scaling)");
    // Grey g to the TrueColor pixel (g, g, g) through the visual's masks: exact, no colour management.
    const unsigned long rm = visual_.red_mask, gm = visual_.green_mask, bm = visual_.blue_mask;
    auto shift_of = [](unsigned long mask) {
      int s = 0;
      while (mask && !(mask & 1)) {
        mask >>= 1;
        ++s;
      }
      return s;
    };
    const int rs = shift_of(rm), gs = shift_of(gm), bs = shift_of(bm);
    for (int y = 0; y < height_; ++y) {
      const std::uint8_t* src = pattern.ptr<std::uint8_t>(y);
      for (int x = 0; x < width_; ++x) {
        const unsigned long g = src[x];
        XPutPixel(image_, x, y, ((g << rs) & rm) | ((g << gs) & gm) | ((g << bs) & bm));
      }
    }
    {
      std::lock_guard<std::mutex> lock(g_x_error_mutex);
      g_last_x_error = 0;
      XPutImage(display_, window_, gc_, image_, 0, 0, 0, 0, static_cast<unsigned>(width_),
                static_cast<unsigned>(height_));
      XSync(display_, False);  // the server has drawn it when this returns
      if (g_last_x_error != 0)
        throw Error(ErrorKind::disconnected, uri_, "X error " + std::to_string(g_last_x_error) + " drawing a pattern");
    }
    current_ = pattern_index;
    if (settle_.count() > 0) std::this_thread::sleep_for(settle_);
  }

  int current_pattern() const override { return current_; }

  void blank() override {
    show(cv::Mat(height_, width_, CV_8UC1, cv::Scalar(0)), -1);
    current_ = -1;
  }

 private:
  void close() {
    if (!display_) return;
    if (image_) {
      image_->data = nullptr;  // the buffer is ours, XDestroyImage must not free it
      XDestroyImage(image_);
      image_ = nullptr;
    }
    if (gc_) XFreeGC(display_, gc_);
    if (window_) XDestroyWindow(display_, window_);
    if (colormap_) XFreeColormap(display_, colormap_);
    XCloseDisplay(display_);
    display_ = nullptr;
  }

  std::string uri_;
  Display* display_ = nullptr;
  int screen_ = 0, width_ = 0, height_ = 0;
  XVisualInfo visual_{};
  Window window_ = 0;
  Colormap colormap_ = 0;
  GC gc_ = nullptr;
  XImage* image_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  std::chrono::milliseconds settle_{50};
  int current_ = -1;
};

class X11Backend final : public devices::Backend {
 public:
  std::string scheme() const override { return "x11"; }
  std::vector<devices::DeviceListing> enumerate() override {
    // Only the display this process is told about ($DISPLAY): X has no discovery of others.
    std::vector<devices::DeviceListing> out;
    const char* name = std::getenv("DISPLAY");
    if (!name || !*name) return out;
    Display* d = XOpenDisplay(name);
    if (!d) return out;
    for (int s = 0; s < ScreenCount(d); ++s)
      out.push_back({"x11://" + std::string(name) + "?screen=" + std::to_string(s), devices::DeviceRole::projector,
                     "X11 display " + std::string(name) + " screen " + std::to_string(s) + " (" +
                         std::to_string(DisplayWidth(d, s)) + "x" + std::to_string(DisplayHeight(d, s)) + ")"});
    XCloseDisplay(d);
    return out;
  }
  std::unique_ptr<devices::Projector> open_projector(const devices::DeviceUri& uri) override {
    return open_x11_projector(uri);
  }
};

}  // namespace

std::unique_ptr<devices::Projector> open_x11_projector(const devices::DeviceUri& uri) {
  return std::make_unique<X11Projector>(uri);
}

std::unique_ptr<devices::Backend> make_x11_backend() { return std::make_unique<X11Backend>(); }

}  // namespace facecap::structured_light
