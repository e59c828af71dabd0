// Xvfb (xvfb.h): fork and exec, reading the display number it chose from a pipe.
#include "xvfb.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace facecap::test {

bool Xvfb::installed() { return access("/usr/bin/Xvfb", X_OK) == 0; }

Xvfb::Xvfb(int width, int height) {
  int fds[2];
  if (pipe(fds) != 0) return;
  const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
  pid_ = fork();
  if (pid_ == 0) {
    close(fds[0]);
    const std::string fd = std::to_string(fds[1]);
    execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", screen.c_str(), "-nolisten", "tcp", "-noreset",
           static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  char buf[32] = {};
  std::size_t got = 0;
  while (got < sizeof buf - 1) {
    const ssize_t n = read(fds[0], buf + got, sizeof buf - 1 - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
    if (buf[got - 1] == '\n') break;
  }
  close(fds[0]);
  if (got > 0) display_ = ":" + std::string(buf, got - 1);
}

Xvfb::~Xvfb() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }
}

}  // namespace facecap::test
