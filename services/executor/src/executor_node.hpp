// The skill executor service: sub-skill commands in (skill_command, one at a time), each run by
// the SkillRunner at the arm's rate against the arm and hand services: arm_state gives the tool
// pose, hand_state the fingertip wrenches (summed and tared for the grasped object's weight),
// arm_setpoint takes the Cartesian setpoint (exclusive ownership: the executor is one
// commander). skill_status reports accepted, running, succeeded or failed with the reason. A
// running sub-skill fails when arm_state stops for 3 liveliness leases (the arm is gone).
#pragma once

#include <Eigen/Geometry>

#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mitori/executor/skill_runner.hpp"
#include "mitori/idl/control.h"
#include "mitori/idl/skill.h"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/robot/hand_model.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::executor {

struct ExecutorConfig {
  uint32_t arm_id = 0;
  uint32_t hand_id = 0;
  double period_ms = 2.0;
  Eigen::Vector3d world_p_arm_base_m{-0.55, 0.0, 0.0};
  Eigen::Isometry3d world_T_task = Eigen::Isometry3d::Identity();  // the environment object, believed
  double grasp_depth_m = 0.055;         // the grasped object's origin beyond the grasp centre
  double arm_lost_after_ms = 60.0;      // 3 leases of arm_state's 20 ms liveliness
  double first_arm_state_ms = 5000.0;   // a command before any arm_state waits this long for one
  RunnerOptions runner;

  static ExecutorConfig from(runtime::ConfigMap& map);
};

class ExecutorNode final : public runtime::Service {
 public:
  explicit ExecutorNode(ExecutorConfig config);

  void configure(runtime::Context& ctx) override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override;
  runtime::ServiceHealth health() const override;

 private:
  struct Pending {
    uint64_t id;
    skill::SkillCommand command;
    std::chrono::steady_clock::time_point accepted{};
  };
  void report(uint64_t id, mitori_skill_SkillState state, const std::string& reason);
  std::optional<Measurement> measure();

  ExecutorConfig config_;
  robot::HandModel hand_;
  Eigen::Isometry3d tcp_T_object_;
  std::optional<mesh::Reader<mitori_skill_SubSkillCommand>> commands_;
  std::optional<mesh::Reader<mitori_control_ArmState>> arm_states_;
  std::optional<mesh::Reader<mitori_control_HandState>> hand_states_;
  std::optional<mesh::Writer<mitori_control_ArmSetpoint>> setpoints_;
  std::optional<mesh::Writer<mitori_skill_SubSkillStatus>> statuses_;
  spdlog::logger* log_ = nullptr;

  mutable std::mutex mutex_;            // the dispatcher's thread queues, the tick takes
  std::deque<Pending> queue_;

  mitori_control_ArmState arm_{};
  mitori_control_HandState hand_sample_{};
  std::chrono::steady_clock::time_point arm_seen_{};
  bool have_arm_ = false, have_hand_ = false, tared_ = false;
  spatial::Wrench tare_ = spatial::Wrench::zero();      // the grasped object's weight, hand frame
  spatial::Wrench on_fingers_ = spatial::Wrench::zero(); // the fingertips summed, last reading
  std::vector<robot::FingerJoints> finger_q_;
  std::vector<spatial::Wrench> finger_w_;
  std::optional<SkillRunner> running_;
  uint64_t running_id_ = 0;
  mitori_control_ArmSetpoint setpoint_{};
  uint64_t succeeded_ = 0, failed_ = 0;
  std::string last_outcome_ = "no sub-skill yet";
};

}  // namespace mitori::executor
