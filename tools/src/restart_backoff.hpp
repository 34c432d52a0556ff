// When to restart a service that ended, by its restart policy: exponential back-off over
// crashes in a row, started over after a run long enough to count as healthy.
#pragma once

#include <chrono>
#include <optional>

#include "mitori/deploy/deployment.hpp"

namespace mitori::tools {

class RestartBackoff {
 public:
  explicit RestartBackoff(deploy::Restart restart) : restart_(restart) {}

  // Called when the service ended after running for `ran`: the delay before starting it
  // again, or nothing when the policy says to leave it ended (or it crashed too often).
  std::optional<std::chrono::milliseconds> on_exit(bool failed, std::chrono::milliseconds ran);

  int crashes_in_a_row() const { return crashes_in_a_row_; }
  bool gave_up() const { return gave_up_; }

 private:
  deploy::Restart restart_;
  int crashes_in_a_row_ = 0;
  bool gave_up_ = false;
};

}  // namespace mitori::tools
