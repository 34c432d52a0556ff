#pragma once

#include <chrono>
#include <functional>

namespace mitori::mesh {

// Re-checks `condition` every millisecond until it holds or `timeout` passes. For set-up
// waits (discovery, matching) that have no DDS condition of their own to block on without
// consuming statuses another part of the program is watching.
bool wait_until(const std::function<bool()>& condition, std::chrono::nanoseconds timeout);

}  // namespace mitori::mesh
