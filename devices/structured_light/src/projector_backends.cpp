// Registration of the structured-light projector backends: x11:// and dlpc350://.
#include "facecap/structured_light/projector_backends.h"

#include "facecap/core/error.h"
#include "facecap/structured_light/dlpc350.h"

namespace facecap::structured_light {

std::unique_ptr<devices::Backend> make_x11_backend();  // x11_projector.cpp

namespace {

// dlpc350:// lists attached LightCrafter 4500s. The DLPC350 shows bit planes of images that arrive
// on its video port (or sit in its flash), so as a Projector it is paired with an x11:// display on
// that port: opening it here alone is refused with that explanation.
class Dlpc350Backend final : public devices::Backend {
 public:
  std::string scheme() const override { return "dlpc350"; }
  std::vector<devices::DeviceListing> enumerate() override {
    std::vector<devices::DeviceListing> out;
    for (const std::string& serial : dlpc350::Dlpc350Device::list())
      out.push_back({"dlpc350://" + serial, devices::DeviceRole::projector,
                     "TI DLPC350 (DLP LightCrafter 4500) pattern controller" + (serial.empty() ? "" : ", serial " + serial)});
    return out;
  }
  std::unique_ptr<devices::Projector> open_projector(const devices::DeviceUri& uri) override {
    dlpc350::Dlpc350Device probe(uri.id);  // device_not_found / device_busy when absent or held
    throw Error(ErrorKind::unsupported_setting, uri.to_string(),
                "a DLPC350 projects the images of its video port: open the x11:// display on that port");
  }
};

}  // namespace

void register_projector_backends() {
  devices::register_backend(make_x11_backend());
  devices::register_backend(std::make_unique<Dlpc350Backend>());
}

}  // namespace facecap::structured_light
