// One sub-skill as the planner commands it and the executor runs it (thesis chapter 5): the
// motion (direction, speed, the demonstrated target), the hybrid position/force selection per
// task-frame axis (eq. 5.2), and its end and failure conditions as values. The planner and the
// executor both use this and neither uses the other. Pure: Eigen only.
//
// Frames: everything is in the environment object's frame (the task frame).
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "mitori/contact/transitions.hpp"
#include "mitori/skill/conditions.hpp"
#include "mitori/spatial/spatial.hpp"

namespace mitori::skill {

enum class AxisKind { kMaintaining, kDetachingPlus, kDetachingMinus, kConstraining };

// Position or force on each axis. An axis along which the contacts let the object move both
// ways is maintaining and position-controlled; one it can leave one way only is detaching and
// force-controlled, pressed back the way it would leave; one blocked both ways is constraining
// and force-controlled with zero force.
struct AxisSelection {
  spatial::AxisPair<AxisKind> kinds;
  spatial::AxisPair<bool> force_controlled;
  spatial::Wrench desired;  // on the force-controlled axes: N, and N m about the compliance centre

  // The translation axes pressed with a force: their force toward the desired one in `f`, and
  // the desired force in all.
  double pressed_n(const spatial::Wrench& f) const;
  double wanted_n() const;
  // Per translation axis, the way the contact pushes back on a pressed axis (+1 or -1, the
  // desired force's sign), 0 on the others.
  Eigen::Vector3d pressed_signs() const;
  // `v` summed over the pressed axes, each the way its contact pushes back.
  double along_pressed(const Eigen::Vector3d& v) const;
};

struct SkillCommand {
  size_t transition_index = 0;
  size_t from_state = 0;
  size_t to_state = 0;
  contact::SubSkill kind = contact::SubSkill::kNone;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_axis = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_point_m = Eigen::Vector3d::Zero();
  std::optional<Eigen::Quaterniond> target_orientation;  // of the grasped object
  // The ideal trajectory runs to this position of the grasped object's origin on the
  // position-controlled axes: relative moves would add up every error of the ends before them.
  std::optional<Eigen::Vector3d> target_position_m;
  AxisSelection axes;
  double speed_m_s = 0;
  // How far the demonstration moved in this sub-skill (0: unknown): "early" is before half of it.
  // For a turn, speed and distance are about the axis, in rad/s and rad.
  double expected_distance_m = 0;
  double timeout_s = 0;
  // The grasped object touches nothing at the start: what the fingertips feel then is its
  // weight, the executor's tare.
  bool starts_free = false;
  std::vector<EndCondition> ends;
  std::vector<FailCondition> failures;

  // A make-contact's motion: it slows as the counter-force grows, and centres on a hole's rim.
  bool presses_into_contact() const;
  // Its motion is a turn about `rotation_axis` through `axis_point_m` at `speed_m_s` rad/s.
  bool turns() const;
  // Why the executor must not run this command (the field and what is wrong), or empty.
  std::string problem() const;
};

// "slide in translation along (-1.00, 0.00, 0.00) at 10.0 mm/s: T x pos y pos z F+5.0 | R ...;
//  ends at normal drag below 2.0 N, or ...; fails at ..."
std::string describe(const SkillCommand& c);

}  // namespace mitori::skill
