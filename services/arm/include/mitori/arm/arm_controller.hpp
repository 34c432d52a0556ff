// The arm service's cycle, without DDS or a clock: the newest setpoint of the cycle checked
// against every safety rule (libs/robot SetpointGuard, finite values, joint limits, the
// workspace and inverse kinematics), then one step toward the accepted target within the
// velocity and acceleration limits. After 3 cycles without a valid setpoint it holds: the joints
// stop where they are at once (as the PA10's brakes do), until a valid setpoint comes.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <string>

#include "mitori/robot/arm_model.hpp"
#include "mitori/robot/joint_motion.hpp"
#include "mitori/robot/kinematics.hpp"
#include "mitori/robot/setpoint_guard.hpp"

namespace mitori::arm {

enum class Mode : uint8_t { kHold, kJointPosition, kCartesianPose, kUnknown };

// A setpoint as it came from the network, not yet trusted.
struct Setpoint {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  int64_t valid_until_ns = 0;
  Mode mode = Mode::kHold;
  robot::Joints q_rad = robot::Joints::Zero();
  Eigen::Vector3d base_p_tcp_m = Eigen::Vector3d::Zero();
  Eigen::Vector4d base_q_tcp_wxyz = Eigen::Vector4d(1, 0, 0, 0);
};

// Bits of the state's limit flags (the IDL's LIMIT_* values).
enum StateBits : uint32_t {
  kFlagAtPositionLimit = 0x01,
  kFlagVelocityLimited = 0x02,
  kFlagAccelerationLimited = 0x04,
  kFlagOutOfWorkspace = 0x08,
  kFlagHolding = 0x10,
  kFlagRejected = 0x20,
};

struct CycleResult {
  robot::JointMotion command;                            // for the driver
  Mode mode = Mode::kHold;                               // what the arm did this cycle
  uint32_t flags = 0;                                    // StateBits
  robot::Rejection rejection = robot::Rejection::kNone;  // of this cycle's setpoint
  bool accepted = false;                                 // this cycle's setpoint became the target
};

class ArmController {
 public:
  ArmController(robot::ArmModel model, robot::SetpointTiming timing, robot::IkOptions ik = {});

  // Holds at `measured` until the first valid setpoint.
  void start(const robot::JointMotion& measured);
  // One cycle. `received` is the newest setpoint since the last cycle, or null. When it is
  // rejected, `why` says what was wrong with which value.
  CycleResult cycle(const Setpoint* received, int64_t now_ns, std::string& why);

  const robot::ArmModel& model() const { return model_; }
  const robot::SetpointGuard& guard() const { return guard_; }
  uint64_t following_seq() const { return following_seq_; }
  Mode following_mode() const { return following_mode_; }

 private:
  robot::Rejection check(const Setpoint& s, int64_t now_ns, std::string& why, robot::Joints& target);

  robot::ArmModel model_;
  robot::SetpointGuard guard_;
  robot::IkOptions ik_;
  robot::JointMotion command_;
  robot::Joints target_rad_ = robot::Joints::Zero();
  uint64_t following_seq_ = 0;
  Mode following_mode_ = Mode::kHold;
  uint32_t sticky_flags_ = 0;  // flags of the accepted setpoint that last until the next one
};

}  // namespace mitori::arm
