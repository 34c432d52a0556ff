// From a task model to what plan_task() takes, and where the robot is to start: the part of
// planning that is the same whether the model comes from the mesh (the planner service) or
// from an offline run (tools/execution). Pure.
//
// Frames: the environment object's (the task frame); `pose` is where the grasped object was
// when the state began in the demonstration.
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "mitori/contact/detection.hpp"
#include "mitori/contact/transitions.hpp"
#include "mitori/planner/plan.hpp"

namespace mitori::planner {

struct DemonstratedState {
  contact::ContactRelation relation;
  std::optional<Eigen::Isometry3d> pose;
};

struct DemonstratedTransition {
  size_t from_state = 0;
  size_t to_state = 0;
  contact::TransitionPlan plan;
};

// A task model as the planner's core takes it, wherever it came from.
struct DemonstratedTask {
  std::vector<DemonstratedState> states;
  std::vector<DemonstratedTransition> transitions;
};

struct TaskInput {
  std::vector<contact::ContactRelation> states;
  std::vector<TaskTransition> transitions;
  // approach_m back from where the demonstration made its first contact, along the direction
  // of the first make-contact.
  Eigen::Isometry3d start_pose = Eigen::Isometry3d::Identity();
  size_t first_contact_state = 0;
};

// Throws std::invalid_argument when the model has no transition, a transition names a state
// it does not have, or the first contact's state has no pose.
TaskInput task_input(const std::vector<DemonstratedState>& states,
                     const std::vector<DemonstratedTransition>& transitions, double approach_m);

// A free-space move of the grasped object to `target` (task frame) on position control alone,
// at `speed_m_s`, the grasped object touching nothing at its start: how the robot gets to the
// plan's start pose from wherever it is.
skill::SkillCommand move_to(const Eigen::Isometry3d& target, const Eigen::Vector3d& direction, double speed_m_s,
                            double timeout_s);

}  // namespace mitori::planner
