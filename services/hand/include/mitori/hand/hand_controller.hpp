// The hand service's cycle, without DDS or a clock, with the arm's safety rules (libs/robot
// SetpointGuard): every finger joint target finite and within range, the finger count the
// hand's own, a grasp force within the hand's maximum. Position mode follows the targets;
// grasp closes each finger until its fingertip touches (then that finger stays, pressing with
// the grasp force); release opens. After 3 cycles without a valid setpoint it holds: the fingers
// stay where they are, so a dead commander never drops the part.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "mitori/robot/hand_model.hpp"
#include "mitori/robot/setpoint_guard.hpp"

namespace mitori::hand {

inline constexpr size_t kMaxFingers = 5;
using FingerArray = std::array<robot::FingerJoints, kMaxFingers>;

enum class Mode : uint8_t { kHold, kPosition, kGrasp, kRelease, kUnknown };

struct Setpoint {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  int64_t valid_until_ns = 0;
  Mode mode = Mode::kHold;
  uint32_t finger_count = 0;
  FingerArray q_rad{};
  double grasp_force_n = 0;
};

// Bits of the state's limit flags (the IDL's LIMIT_* values that apply to a hand).
enum StateBits : uint32_t {
  kFlagAtPositionLimit = 0x01,
  kFlagVelocityLimited = 0x02,
  kFlagHolding = 0x10,
  kFlagRejected = 0x20,
};

struct CycleResult {
  FingerArray command{};
  Mode mode = Mode::kHold;
  double grasp_force_n = 0;
  uint32_t flags = 0;
  robot::Rejection rejection = robot::Rejection::kNone;
  bool accepted = false;
};

class HandController {
 public:
  HandController(robot::HandModel model, robot::SetpointTiming timing);

  void start(const FingerArray& measured);
  // `touching[i]`: finger i's fingertip is in contact (from the driver).
  CycleResult cycle(const Setpoint* received, int64_t now_ns, const std::array<bool, kMaxFingers>& touching,
                    std::string& why);

  const robot::HandModel& model() const { return model_; }
  const robot::SetpointGuard& guard() const { return guard_; }
  uint64_t following_seq() const { return following_seq_; }
  size_t fingers() const { return model_.fingers.size(); }

 private:
  robot::Rejection check(const Setpoint& s, int64_t now_ns, std::string& why) const;

  robot::HandModel model_;
  robot::SetpointGuard guard_;
  FingerArray command_{};
  FingerArray velocity_{};
  FingerArray target_{};
  Mode mode_ = Mode::kHold;
  double grasp_force_n_ = 0;
  uint64_t following_seq_ = 0;
  uint32_t sticky_flags_ = 0;
};

}  // namespace mitori::hand
