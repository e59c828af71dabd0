#pragma once
// The virtual rig served over real GigE Vision: a FakeGigeServer (devices/fake_gige_server.h)
// whose frames are the virtual rig's, so that aravis:// clients (the range finder, capture
// sessions, tests) run against the simulator end to end through Aravis.
//
//   range  the range camera watching whatever the virtual projector lights on the URI's target;
//          projector() is that projector (pair it with the aravis:// camera through
//          devices::pair_range_finder). A frame is rendered when the fake camera sends it, so in
//          software-trigger mode it shows the pattern lit when the trigger arrived.
//   photo  the still camera, in the pixel format the client chose: Mono8 (the default) and Mono16
//          are the sim's grey photo, RGB8 and the Bayer 8 mosaics its colour photo, encoded by the
//          server (fake_gige_server.h).
//
// Frames are the sim:// camera's own (same URI, same seeds), rendered in the order they are sent:
// the n-th frame sent is the one the sim:// camera would give as its n-th. The server renders
// one frame before it starts answering (the scene's geometry takes a second or more to set up,
// longer than a GigE Vision client waits for a register answer); so the first frame sent is the
// sim:// camera's frame 1.
//
// A projector in another process (`facecap capture` with `aravis://ID?projector=x11://...`):
// light_from() makes the served scene lit by what that projector shows, read before each range
// frame renders (a test reads the display an x11:// projector draws on), as a real range camera
// sees whatever its neighbour projector lights. projector() is then not to be used.
//
// Threads: frames render on Aravis's fake-camera thread; the projector may be used from another
// thread (a lock keeps the lit pattern and the rendering apart). Ownership: the object owns the
// server and the sim devices; the projector handle shares them, so it may outlive the object
// (frames then stop).

#include <functional>
#include <memory>
#include <string>

#include "facecap/devices/fake_gige_server.h"
#include "facecap/devices/projector.h"

namespace facecap::sim {

enum class ServedCamera { photo, range };

class GigeServedRig {
 public:
  // `sim_uri`: sim://rig with its options (seed, size, target, expression, noise). The server's
  // size is the camera's (options.width/height are replaced). Throws facecap::Error as
  // devices::open_range_finder and FakeGigeServer do.
  GigeServedRig(const std::string& sim_uri, ServedCamera which, devices::FakeGigeOptions options);
  ~GigeServedRig();
  GigeServedRig(const GigeServedRig&) = delete;
  GigeServedRig& operator=(const GigeServedRig&) = delete;

  std::string camera_uri() const { return server_->uri(); }  // aravis://Aravis-Fake-SERIAL
  const devices::FakeGigeServer& server() const { return *server_; }
  // The virtual projector whose pattern the range frames show (a new handle each call). Throws
  // facecap::Error (unsupported_setting) when serving the photo camera.
  std::unique_ptr<devices::Projector> projector() const;
  // Before each range frame renders, the virtual projector shows `lit()` (8-bit grey of the
  // projector's size, projector().info()). Call before a client connects. Throws facecap::Error
  // (unsupported_setting) when serving the photo camera.
  void light_from(std::function<cv::Mat()> lit);

  struct Scene;  // the sim devices and the lock between the projector and the renderer

 private:
  std::shared_ptr<Scene> scene_;
  std::unique_ptr<devices::FakeGigeServer> server_;
};

}  // namespace facecap::sim
