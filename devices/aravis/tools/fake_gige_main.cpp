// facecap-fake-gige: serve a folder of PNG frames as a GigE Vision camera (fake_gige_server.h).
//   facecap-fake-gige --images DIR [--interface 127.0.0.1] [--serial FCSIM01] [--frame-rate 25]
//                     [--lost-per-thousand N]
// Prints the camera's URI on stdout once it is answering, then serves until SIGINT or SIGTERM.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "facecap/core/error.h"
#include "facecap/devices/fake_gige_server.h"

int main(int argc, char** argv) {
  using namespace facecap;
  std::string images;
  devices::FakeGigeOptions options;
  double lost_per_thousand = 0;
  CLI::App app{"serve a folder of PNG frames (8/16-bit grey or 8-bit colour, one size) as a GigE Vision camera, "
               "frame i = image i % N",
               "facecap-fake-gige"};
  app.add_option("--images", images, "folder of PNG frames, served in file-name order")->required();
  app.add_option("--interface", options.interface_address, "address to serve on")->capture_default_str();
  app.add_option("--serial", options.serial, "serial number; the device id is Aravis-Fake-SERIAL")->capture_default_str();
  app.add_option("--frame-rate", options.frame_rate_hz, "frames per second")->capture_default_str();
  app.add_option("--lost-per-thousand", lost_per_thousand, "GVSP packets to drop per thousand (fault injection)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  // Block the stop signals before Aravis starts its threads, so that only sigwait() sees them.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  try {
    cv::Size size;
    auto source = devices::png_folder_source(images, &size);
    options.width = size.width;
    options.height = size.height;
    options.lost_packet_ratio = lost_per_thousand / 1000.0;
    devices::FakeGigeServer server(options, std::move(source));
    std::cout << server.uri() << std::endl;
    int signal = 0;
    sigwait(&stop, &signal);
    std::cerr << "facecap-fake-gige: served " << server.frames_served() << " frames" << std::endl;
    return 0;
  } catch (const Error& e) {
    std::cerr << "facecap-fake-gige: error: " << e.what() << std::endl;
    return exit_code_for(e.kind());
  }
}
