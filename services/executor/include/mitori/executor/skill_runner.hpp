// The skill executor's core (thesis 5.1-5.7): one sub-skill run as the hybrid force/position
// loop of eq. 5.2, once per arm cycle,
//     pr_{t+1} = pr_t + (pi_{t+1} - pi_t) + K (f - f_d),
// with the ideal trajectory pi a line along the command's direction at its speed on the
// position-controlled axes and the force term on the force-controlled ones (the selection is the
// planner's). On the torque-controlled rotation axes the term is a compliance instead, the hand
// turned from the ideal orientation in proportion to the torque: friction keeps a torque on a
// sliding peg, and integrating it as eq. 5.2 does turned the hand, and the peg, without end. f is the wrench the environment exerts on the grasped object, measured through
// the fingertip sensors: when it falls short of f_d on a pressed axis the hand moves in, when it
// exceeds it the hand gives way; the fingers' low stiffness is the spring between (5.1).
// It ends the sub-skill by the command's own end conditions (libs/skill: 5.5 counter-force, 5.6
// normal drag, the demonstrated end, the contact gone, ...) and fails it by the command's
// failure conditions (5.7: a pressed contact lost, an unexpected counter-force) and by the
// executor's own: a force above the safety limit, a timeout.
// Pure: Eigen only; no clock (the period is given), no allocation in a cycle that goes on.
//
// Frames: the task frame is the environment object's (the plan's); poses are of the tool centre
// point (the grasp centre); torques are about it.
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <string>

#include "mitori/skill/command.hpp"
#include "mitori/skill/conditions.hpp"
#include "mitori/spatial/spatial.hpp"

namespace mitori::executor {

struct RunnerOptions {
  double period_s = 0.002;
  // K of eq. 5.2 per cycle: a fraction of the inverse grasp stiffness, so the force error
  // closes over some ten cycles without ringing (3000 N/m, 3 N m/rad fingers: 0.1 / k).
  double force_gain_m_per_n = 1e-5;
  // The hand's turn per N m on torque-controlled axes. 0.02 did best with the sensors read in the
  // same cycle; with the 2-3 cycles they are late over DDS it rocked the peg in the hole until it
  // wedged (23 of 30 at the bottom); 0.005 is good either way (95 and 99 of seeds 31-130).
  double torque_compliance_rad_per_nm = 0.005;
  double max_compliance_rad = 0.05;
  double max_step_m = 0.0002;    // per cycle (0.1 m/s), whatever the force error says
  double turn_rate_rad_s = 0.3;  // toward the command's target orientation, position-controlled axes
  double max_force_n = 60.0;     // above it the sub-skill fails and the hand stops
  int confirm_cycles = 5;        // an end or an error must hold this long (sensor noise)
  // A make-contact slows as its counter-force grows and stops advancing at this one.
  double press_limit_n = 10.0;
  // Per cycle, the sideways step per N m of torque about the compliance centre on zero-force axes.
  double centring_gain_m_per_nm = 2e-3;

  std::string problem() const;
};

struct Measurement {
  Eigen::Isometry3d task_T_tcp = Eigen::Isometry3d::Identity();
  spatial::Wrench contact_wrench;  // on the grasped object; task frame, torque about the tcp
};

enum class Outcome { kRunning, kSucceeded, kFailed };

struct CycleOutput {
  Eigen::Isometry3d task_T_tcp_setpoint = Eigen::Isometry3d::Identity();
  Outcome outcome = Outcome::kRunning;
  double travelled_m = 0;  // along the direction, by the ideal trajectory
  double progress = 0;     // 0..1: of the demonstrated travel, or of the way to the target
};

class SkillRunner {
 public:
  // `tcp_T_object`: where the grasped object is believed to sit in the hand (the command's
  // target orientation is the object's). Forces are controlled at the object's origin (the
  // peg's bottom face, where it meets the hole), not at the grasp: a remote centre of compliance,
  // so that a sideways force at the tip moves the tip sideways instead of swinging the peg about
  // it in the fingers (Whitney's answer to jamming and wedging).
  SkillRunner(skill::SkillCommand command, RunnerOptions options,
              const Eigen::Isometry3d& tcp_T_object = Eigen::Isometry3d::Identity());

  // The ideal trajectory starts where the hand is.
  void start(const Measurement& m);
  CycleOutput cycle(const Measurement& m);

  const std::string& reason() const { return reason_; }  // why it failed, or how it ended
  const skill::SkillCommand& command() const { return command_; }
  double elapsed_s() const { return static_cast<double>(cycles_) * options_.period_s; }
  double peak_force_n() const { return peak_force_n_; }

 private:
  Outcome fail(std::string why);
  double progress() const;
  void search_for_the_drop(const spatial::Wrench& f, double pressed_n, double wanted_n);

  // The press has followed its face in this far: the peg is going down the mouth.
  static constexpr double kDropStartedM = 0.0005;

  skill::SkillCommand command_;
  RunnerOptions options_;
  skill::ConditionMonitor monitor_;
  std::optional<Eigen::Matrix3d> target_tcp_rotation_;
  Eigen::Vector3d tcp_p_control_ = Eigen::Vector3d::Zero();     // the compliance centre, tcp frame
  Eigen::Isometry3d setpoint_ = Eigen::Isometry3d::Identity();  // of the compliance centre (tcp axes)
  double travelled_m_ = 0;
  double pressed_in_m_ = 0;  // how far the pressed axes have moved into their contacts
  long cycles_ = 0;
  bool pressed_established_ = false;
  bool at_target_ = false;
  double target_tolerance_m_ = skill::AtTarget{}.tolerance_m;
  double start_to_target_m_ = 0;
  double to_target_m_ = 0;
  // A sub-skill that drops at its target (skill::KindDefinition): where the press pushes back
  // from (unit, task frame), and how far the rim's support has moved the target.
  bool drops_at_target_ = false;
  bool turns_ = false;  // the command's motion is a turn about its axis (travelled_m_ in rad)
  Eigen::Vector3d press_reaction_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d search_offset_m_ = Eigen::Vector3d::Zero();
  bool dropped_short_ = false;
  int over_count_ = 0, settle_count_ = 0;
  double peak_force_n_ = 0;
  std::string reason_;
};

}  // namespace mitori::executor
