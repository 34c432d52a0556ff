// Collects status events from a Dispatcher and lets a test wait for one by condition.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "mitori/mesh/status.hpp"

namespace mitori::testing {

class EventLog {
 public:
  void operator()(const mesh::StatusEvent& e) {
    std::lock_guard lock(mutex_);
    events_.push_back(e);
    cv_.notify_all();
  }

  auto handler() {
    return [this](const mesh::StatusEvent& e) { (*this)(e); };
  }

  // The first event of type E that satisfies `pred`, waiting up to `timeout`.
  template <class E>
  std::optional<E> wait_for(
      std::chrono::milliseconds timeout, const std::function<bool(const E&)>& pred = [](const E&) { return true; }) {
    std::unique_lock lock(mutex_);
    std::optional<E> found;
    cv_.wait_for(lock, timeout, [&] {
      for (const auto& e : events_) {
        if (const E* x = std::get_if<E>(&e); x != nullptr && pred(*x)) {
          found = *x;
          return true;
        }
      }
      return false;
    });
    return found;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<mesh::StatusEvent> events_;
};

}  // namespace mitori::testing
