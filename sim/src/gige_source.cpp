// GigeServedRig (gige_source.h): the sim:// devices behind a FakeGigeServer's frame source.
#include "facecap/sim/gige_source.h"

#include <mutex>

#include "facecap/core/error.h"
#include "facecap/devices/backend.h"
#include "facecap/sim/backend.h"

namespace facecap::sim {

struct GigeServedRig::Scene {
  std::mutex lock;  // held while a frame renders and while the projector changes its pattern
  std::string uri;
  std::unique_ptr<devices::Camera> camera;
  std::unique_ptr<devices::Projector> projector;  // null for the photo camera
  std::function<cv::Mat()> lit;                    // the light of a projector elsewhere, or empty

  // The photo camera renders grey for a grey client (the sim's own mono8, which converts before
  // the sensor's noise, not after) and colour for the rest, which the server mosaics or reorders.
  cv::Mat render(devices::PixelFormat client_format) {
    std::lock_guard<std::mutex> hold(lock);
    if (!projector) {
      const bool grey = client_format == devices::PixelFormat::mono8 || client_format == devices::PixelFormat::mono16;
      camera->set_pixel_format(grey ? devices::PixelFormat::mono8 : devices::PixelFormat::bgr8);
    } else if (lit) {
      // The pattern's index is the client's business: a paired range finder tags frames itself.
      projector->show(lit(), -1);
    }
    // Free running: the sim camera renders on demand; the GigE side does the triggering.
    return camera->next_frame(std::chrono::milliseconds(10000)).image;
  }
};

namespace {

class LockedProjector final : public devices::Projector {
 public:
  explicit LockedProjector(std::shared_ptr<GigeServedRig::Scene> scene) : scene_(std::move(scene)) {}
  devices::ProjectorInfo info() const override { return scene_->projector->info(); }
  void show(const cv::Mat& pattern, int pattern_index) override {
    std::lock_guard<std::mutex> hold(scene_->lock);
    scene_->projector->show(pattern, pattern_index);
  }
  int current_pattern() const override {
    std::lock_guard<std::mutex> hold(scene_->lock);
    return scene_->projector->current_pattern();
  }
  void blank() override {
    std::lock_guard<std::mutex> hold(scene_->lock);
    scene_->projector->blank();
  }

 private:
  std::shared_ptr<GigeServedRig::Scene> scene_;
};

}  // namespace

GigeServedRig::GigeServedRig(const std::string& sim_uri, ServedCamera which, devices::FakeGigeOptions options)
    : scene_(std::make_shared<Scene>()) {
  const devices::DeviceUri parsed = devices::parse_device_uri(sim_uri);
  if (parsed.backend != "sim") throw Error(ErrorKind::usage, sim_uri, "is not a sim:// URI");
  register_sim_backend();
  scene_->uri = sim_uri;
  if (which == ServedCamera::range) {
    auto devices = devices::open_range_finder(sim_uri);
    scene_->camera = std::move(devices.camera);
    scene_->projector = std::move(devices.projector);
  } else {
    scene_->camera = devices::open_camera(sim_uri);
  }
  const devices::CameraInfo info = scene_->camera->info();
  options.width = info.sensor_width;
  options.height = info.sensor_height;
  scene_->camera->start(1);
  // Sets up the scene's geometry now, not while a client waits (gige_source.h).
  scene_->render(devices::PixelFormat::mono8);
  std::shared_ptr<Scene> scene = scene_;
  server_ = std::make_unique<devices::FakeGigeServer>(
      options, [scene](const devices::FakeGigeRequest& r) { return scene->render(r.pixel_format); });
}

GigeServedRig::~GigeServedRig() {
  server_.reset();  // no frame renders after this
  if (scene_->camera) scene_->camera->stop();
}

std::unique_ptr<devices::Projector> GigeServedRig::projector() const {
  if (!scene_->projector)
    throw Error(ErrorKind::unsupported_setting, scene_->uri, "the photo camera is served: there is no projector");
  return std::make_unique<LockedProjector>(scene_);
}

void GigeServedRig::light_from(std::function<cv::Mat()> lit) {
  if (!scene_->projector)
    throw Error(ErrorKind::unsupported_setting, scene_->uri, "the photo camera is served: there is no projector to light");
  std::lock_guard<std::mutex> hold(scene_->lock);
  scene_->lit = std::move(lit);
}

}  // namespace facecap::sim
