#pragma once
// One operator at a time drives the rig (docs/console.md, "Security"): the first page that claims
// the rig holds it; every other page watches, and its requests to drive are refused until the
// holder releases it or goes quiet (its page closed: no request and no open event stream for
// `lapse`). A page names itself by a random client id it keeps for its tab.
//
// Threads: any thread.

#include <chrono>
#include <mutex>
#include <string>

namespace facecap::console {

class OperatorLock {
 public:
  using Clock = std::chrono::steady_clock;
  explicit OperatorLock(std::chrono::milliseconds lapse = std::chrono::seconds(20)) : lapse_(lapse) {}

  // Takes the rig for `client` when it is free, lapsed or already `client`'s; false otherwise.
  bool claim(const std::string& client, Clock::time_point now = Clock::now());
  // Gives it back when `client` holds it.
  void release(const std::string& client);
  // Whether `client` holds it now; a holder that is seen keeps it from lapsing.
  bool holds(const std::string& client, Clock::time_point now = Clock::now());
  // The client holding it, or empty.
  std::string holder(Clock::time_point now = Clock::now());

 private:
  bool lapsed(Clock::time_point now) const;

  std::chrono::milliseconds lapse_;
  std::mutex mutex_;
  std::string holder_;
  Clock::time_point last_seen_{};
};

}  // namespace facecap::console
