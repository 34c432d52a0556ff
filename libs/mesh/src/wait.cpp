#include "mitori/mesh/wait.hpp"

#include <thread>

namespace mitori::mesh {

bool wait_until(const std::function<bool()>& condition, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (condition()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace mitori::mesh
