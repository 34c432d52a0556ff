// What the executor reports of a command: its state, how far along it is, the wrench it
// measured, and why it ended as it did.
#pragma once

#include <cstdint>
#include <string>

#include "mitori/spatial/spatial.hpp"

namespace mitori::skill {

enum class State { kAccepted, kRunning, kSucceeded, kFailed, kAborted };

const char* to_string(State s);
inline bool is_final(State s) { return s == State::kSucceeded || s == State::kFailed || s == State::kAborted; }

struct Status {
  uint64_t command_id = 0;
  State state = State::kAccepted;
  double progress = 0;              // 0..1
  spatial::Wrench measured_wrench;  // on the grasped object, task frame, torque about the tool centre point
  std::string reason;               // how it ended or why it failed; empty while it runs
  bool operator==(const Status&) const = default;
};

}  // namespace mitori::skill
