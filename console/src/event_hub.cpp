#include "facecap/console/event_hub.h"

namespace facecap::console {

std::string format_sse(const ConsoleEvent& event) {
  // dump() escapes newlines inside strings, so the data is one line as the format needs.
  return "id: " + std::to_string(event.id) + "\nevent: " + event.type + "\ndata: " + event.data.dump() + "\n\n";
}

std::uint64_t EventHub::publish(std::string type, nlohmann::json data) {
  std::uint64_t id = 0;
  {
    std::lock_guard lock(mutex_);
    id = next_id_++;
    events_.push_back({id, std::move(type), std::move(data)});
    while (events_.size() > kept_) events_.pop_front();
  }
  changed_.notify_all();
  return id;
}

std::vector<ConsoleEvent> EventHub::wait_after(std::uint64_t last_id, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || (!events_.empty() && events_.back().id > last_id); });
  std::vector<ConsoleEvent> out;
  if (closed_) return out;
  for (const ConsoleEvent& e : events_)
    if (e.id > last_id) out.push_back(e);
  return out;
}

std::optional<ConsoleEvent> EventHub::latest(const std::string& type) const {
  std::lock_guard lock(mutex_);
  for (auto it = events_.rbegin(); it != events_.rend(); ++it)
    if (it->type == type) return *it;
  return std::nullopt;
}

std::uint64_t EventHub::last_id() const {
  std::lock_guard lock(mutex_);
  return next_id_ - 1;
}

void EventHub::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool EventHub::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

}  // namespace facecap::console
