#include "facecap/console/operator_lock.h"

namespace facecap::console {

bool OperatorLock::lapsed(Clock::time_point now) const { return holder_.empty() || now - last_seen_ > lapse_; }

bool OperatorLock::claim(const std::string& client, Clock::time_point now) {
  if (client.empty()) return false;
  std::lock_guard lock(mutex_);
  if (holder_ != client && !lapsed(now)) return false;
  holder_ = client;
  last_seen_ = now;
  return true;
}

void OperatorLock::release(const std::string& client) {
  std::lock_guard lock(mutex_);
  if (holder_ == client) holder_.clear();
}

bool OperatorLock::holds(const std::string& client, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (client.empty() || holder_ != client || lapsed(now)) return false;
  last_seen_ = now;
  return true;
}

std::string OperatorLock::holder(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  return lapsed(now) ? std::string() : holder_;
}

}  // namespace facecap::console
