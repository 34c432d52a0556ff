// The planner's core (thesis chapter 5): a task model's transitions turned into sub-skill
// commands with every parameter the skill executor needs. Pure: Eigen and libs/contact.
//
// Frames: everything is in the environment object's frame (the task frame; the task model's
// contacts and directions are expressed there), and the six axes are the twist's order:
// rotation about x, y, z, then translation along x, y, z.
//
// Position or force per axis (5.2), from the contacts of the state the sub-skill starts in
// (or, when that state is singular, the state it makes: the thesis leaves motion in singular
// relations out, and the state it aims at is what guides it): an axis along which the contacts
// let the object move both ways is maintaining and position-controlled; one along which they
// let it move one way only is detaching and force-controlled, pressing back against the way it
// would leave (the environment pushes the object that way with `press_force_n`); one blocked
// both ways is constraining and force-controlled with zero force. Rotation axes through the
// contacts' centroid are taken the same way, and every rotation axis that is not maintaining
// gets zero torque: the object turns to sit flat on what it touches (a type 1 detaching axis of
// 5.2, and constraining ones; the type 2 case, a positive torque about an edge, is not used).
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mitori/contact/detection.hpp"
#include "mitori/contact/transitions.hpp"
#include "mitori/skill/command.hpp"
#include "mitori/skill/kinds.hpp"

namespace mitori::planner {

// The selection for a state given by its contacts (environment frame).
skill::AxisSelection select_axes(const contact::ContactRelation& state, double press_force_n);

// One transition of the task model, as the planner needs it.
struct TaskTransition {
  size_t from_state = 0;
  size_t to_state = 0;
  contact::SubSkill kind = contact::SubSkill::kNone;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit, or zero
  Eigen::Vector3d rotation_axis = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_point_m = Eigen::Vector3d::Zero();
  // The grasped object's orientation where the state it makes began in the demonstration, when
  // known: the ideal trajectory turns to it on the position-controlled rotation axes (the
  // person turned the peg to the hole's orientation while sliding it).
  std::optional<Eigen::Quaterniond> target_orientation;
  // How far the demonstration moved along `direction` in the state the transition leaves (for
  // a rotation sub-skill, the angle in radians it turned about `rotation_axis`), or 0 when
  // unknown: the length of the ideal trajectory.
  double demonstrated_distance_m = 0;
  // Where the grasped object's origin was when the state the transition makes began, task frame,
  // when known: the end of the ideal trajectory.
  std::optional<Eigen::Vector3d> target_position_m;
};

struct PlannerOptions {
  double press_force_n = 5.0;  // pushed against a detaching direction
  // The press of a drop from the rim (singular maintaining to constraining). Lighter: its
  // friction, the press's share times the grasp's lever, turns the peg in the fingers as it
  // slides over the mouth, and a peg tilted a few degrees tips in edge first and wedges (at
  // 5 N, 16 of 20 tuning runs reached the bottom; at 2 N, 20).
  double drop_press_force_n = 2.0;
  double speed_m_s = 0.01;        // along the direction, position-controlled
  double turn_speed_rad_s = 0.1;  // about the axis of a rotation sub-skill, position-controlled
  // A make-contact in rotation ends when the face it turns onto pushes back this share of the
  // press times the face's mean distance from the axis (what it pushes back once it is on it).
  double end_torque_fraction = 0.5;
  double end_force_n = 4.0;        // make-contact ends at this counter-force (5.5)
  double end_drag_fraction = 0.4;  // a slide ends when the normal drag falls below this share of the press force (5.6)
  // The other conditions' thresholds (end_force_n and the drag above set theirs).
  skill::Thresholds thresholds;
  double timeout_s = 20.0;
  // A transition without a sub-skill becomes a move as demonstrated when the demonstration moved
  // at least this far in it.
  double min_move_m = 0.001;

  std::string problem() const;
};

struct Plan {
  std::vector<skill::SkillCommand> steps;
};

// Each command's end and failure conditions come from its kind's definition (libs/skill).
// A transition without a sub-skill (contact::SubSkill::kNone) becomes a move along the
// demonstrated displacement, as far, when that is known and long enough, else no command: the
// next one passes through its state. Throws std::invalid_argument naming the transition that cannot be planned (no direction for
// a translation sub-skill, a state index out of range, a rotation sub-skill: not executed yet).
Plan plan_task(const std::vector<contact::ContactRelation>& states, const std::vector<TaskTransition>& transitions,
               const PlannerOptions& options = {});

}  // namespace mitori::planner
