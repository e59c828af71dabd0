#include "facecap/sim/backend.h"

#include <charconv>
#include <memory>

#include "facecap/core/error.h"
#include "facecap/core/image_size.h"
#include "facecap/devices/backend.h"
#include "facecap/sim/world.h"

namespace facecap::sim {
namespace {

using devices::DeviceUri;

std::uint64_t parse_number(const std::string& key, const std::string& value) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
  if (r.ec != std::errc() || r.ptr != value.data() + value.size()) throw Error(ErrorKind::usage, key, "not a number: " + value);
  return v;
}

// What a sim://rig URI asks for: the rig's options and what stands in front of it.
struct SimRequest {
  SimOptions options;
  std::string target = "face";
  std::string expression = "neutral";
};

SimRequest parse_request(const DeviceUri& uri) {
  const std::string text = uri.to_string();
  SimRequest r;
  for (const auto& [key, value] : uri.params) {
    if (key == "seed") {
      r.options.seed = parse_number(key, value);
    } else if (key == "size") {
      const cv::Size size = parse_image_size(value, text + " size", 16, 8192);
      r.options.rig.set_camera_size(size.width, size.height);
    } else if (key == "target") {
      if (value != "face" && value != "plane" && value != "board")
        throw Error(ErrorKind::usage, text, "target must be face, plane or board");
      r.target = value;
    } else if (key == "expression") {
      r.expression = value;
    } else if (key == "skin") {
      r.options.skin = parse_skin_type(value, text + " skin");
    } else if (key == "noise") {
      if (value != "0" && value != "1") throw Error(ErrorKind::usage, text, "noise must be 0 or 1");
      r.options.set_noise(value == "1");
    } else if (key == "disconnect_after") {
      r.options.range_disconnect_after = parse_number(key, value);
    } else {
      throw Error(ErrorKind::usage, text,
                  "unknown option '" + key + "' (seed, size, target, expression, skin, noise, disconnect_after)");
    }
  }
  return r;
}

// The world of one URI, with its target staged (an unknown expression fails here, at open).
std::shared_ptr<SimWorld> open_world(const DeviceUri& uri) {
  if (uri.id != "rig") throw Error(ErrorKind::device_not_found, uri.to_string(), "the sim backend has only sim://rig");
  const SimRequest request = parse_request(uri);
  auto world = std::make_shared<SimWorld>(std::make_unique<VirtualRig>(request.options), uri.to_string());
  VirtualRig& rig = world->rig();
  if (request.target == "plane") {
    world->stage(rig.plane_surface());
  } else if (request.target == "board") {
    world->stage(rig.board_surface(rig.board_poses().front(), 0));
  } else {
    const Subject& s = rig.subject();
    world->stage(s.surface(s.face(request.expression), rig.head_pose(0, false)));
  }
  return world;
}

class SimBackend : public devices::Backend {
 public:
  std::string scheme() const override { return "sim"; }
  std::vector<devices::DeviceListing> enumerate() override {
    return {{"sim://rig", devices::DeviceRole::camera, "facecap virtual still camera"},
            {"sim://rig", devices::DeviceRole::range_finder, "facecap virtual range finder (camera + projector)"},
            {"sim://rig", devices::DeviceRole::projector, "facecap virtual projector"}};
  }
  std::unique_ptr<devices::Camera> open_camera(const DeviceUri& uri) override {
    return open_sim_photo_camera(open_world(uri));
  }
  std::unique_ptr<devices::Projector> open_projector(const DeviceUri& uri) override {
    return open_sim_projector(open_world(uri));
  }
  devices::RangeFinderDevices open_range_finder(const DeviceUri& uri) override {
    return open_sim_range_finder(open_world(uri));
  }
};

}  // namespace

SimOptions sim_options_from_uri(const std::string& uri) {
  const DeviceUri parsed = devices::parse_device_uri(uri);
  if (parsed.backend != "sim" || parsed.id != "rig")
    throw Error(ErrorKind::device_not_found, uri, "the sim backend has only sim://rig");
  return parse_request(parsed).options;
}

void register_sim_backend() { devices::register_backend(std::make_unique<SimBackend>()); }

}  // namespace facecap::sim
