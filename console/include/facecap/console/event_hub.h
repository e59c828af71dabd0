#pragma once
// The console's live events (Server-Sent Events, docs/console.md): what the capture flow and the
// server publish, numbered, kept for a short while so that a page that reconnects (EventSource
// sends the last id it saw) misses nothing, and handed to every page that waits for them. A page
// waits on an open stream; nothing polls.
//
// Threads: any thread may publish and wait.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace facecap::console {

struct ConsoleEvent {
  std::uint64_t id = 0;  // 1, 2, ... in the order published
  std::string type;      // "state", "progress", "operator"
  nlohmann::json data;
};

// One event in the text/event-stream format.
std::string format_sse(const ConsoleEvent& event);

class EventHub {
 public:
  explicit EventHub(std::size_t kept = 256) : kept_(kept) {}

  std::uint64_t publish(std::string type, nlohmann::json data);
  // The events after `last_id` still kept, waiting up to `timeout` for one; empty when none came
  // or the hub is closed.
  std::vector<ConsoleEvent> wait_after(std::uint64_t last_id, std::chrono::milliseconds timeout);
  // The latest event of `type`, if one is kept (a new page's first picture of the state).
  std::optional<ConsoleEvent> latest(const std::string& type) const;
  // The id of the latest event published, 0 before the first.
  std::uint64_t last_id() const;
  // Wakes every waiter for good: the server is stopping.
  void close();
  bool closed() const;

 private:
  std::size_t kept_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<ConsoleEvent> events_;
  std::uint64_t next_id_ = 1;
  bool closed_ = false;
};

}  // namespace facecap::console
