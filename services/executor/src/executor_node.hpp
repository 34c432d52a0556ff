// The skill executor service: sub-skill commands in (skill_command, checked by the bridge and
// queued), run one at a time by the executor's Session at the arm's rate against the arm and
// hand services: arm_state gives the tool pose, hand_state the fingertip wrenches, arm_setpoint
// takes the Cartesian setpoint (exclusive ownership: the executor is one commander).
// skill_status reports accepted, running (with progress and the measured wrench), succeeded or
// failed with the reason. The node only takes, converts and publishes; the logic is the Session's.
#pragma once

#include <Eigen/Geometry>

#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mitori/executor/session.hpp"
#include "mitori/idl/control.h"
#include "mitori/idl/skill.h"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::executor {

struct ExecutorConfig {
  uint32_t arm_id = 0;
  uint32_t hand_id = 0;
  double period_ms = 2.0;
  double grasp_depth_m = 0.055;  // the grasped object's origin beyond the grasp centre
  SessionConfig session;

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
  struct Accepted {
    uint64_t id;
    skill::SkillCommand command;
    Clock::time_point at;
  };
  void publish(const skill::Status& status);

  ExecutorConfig config_;
  Session session_;
  std::optional<mesh::Reader<mitori_skill_SubSkillCommand>> commands_;
  std::optional<mesh::Reader<mitori_control_ArmState>> arm_states_;
  std::optional<mesh::Reader<mitori_control_HandState>> hand_states_;
  std::optional<mesh::Writer<mitori_control_ArmSetpoint>> setpoints_;
  std::optional<mesh::Writer<mitori_skill_SubSkillStatus>> statuses_;
  spdlog::logger* log_ = nullptr;

  std::mutex mutex_;  // the dispatcher's thread queues, the tick takes
  std::deque<Accepted> accepted_;

  mitori_control_ArmState arm_{};
  mitori_control_HandState hand_sample_{};
  std::vector<robot::FingerJoints> finger_q_;
  std::vector<spatial::Wrench> finger_w_;
  mitori_control_ArmSetpoint setpoint_{};
  mitori_skill_SubSkillStatus status_{};
  std::string summary_ = "no sub-skill yet";  // the tick's, for health from another thread
  bool no_arm_ = true;
  unsigned seen_ = ~0u;  // the session's arm / hand / tare flags the summary was built with
  mutable std::mutex summary_mutex_;
};

}  // namespace mitori::executor
