// The task model of a demonstration (thesis 2.9, 3.5, chapter 5's input): its contact states
// in order, each with its motion-DOF analysis, and between each pair the sub-skill that makes
// the transition with its direction or rotation axis, taken from the demonstrated motion.
#pragma once

#include <Eigen/Geometry>

#include <vector>

#include "mitori/contact/detection.hpp"
#include "mitori/contact/transitions.hpp"
#include "mitori/task_recognition/transition_filter.hpp"

namespace mitori::task_recognition {

struct RecognisedState {
  contact::ContactRelation relation;
  contact::RelationAnalysis analysis;
  // Where the state began, in the environment object's frame (as the relation).
  Eigen::Isometry3d environment_T_grasped = Eigen::Isometry3d::Identity();
  uint64_t first_frame = 0;
  bool after_impossible = false;
  bool implied = false;  // not seen (transition_filter.hpp)
};

struct RecognisedTransition {
  size_t from_state = 0;
  size_t to_state = 0;
  contact::TransitionPlan plan;
};

struct TaskModel {
  std::vector<RecognisedState> states;
  std::vector<RecognisedTransition> transitions;
};

// `poses[i]` is the (corrected) pose of the grasped object when states[i] began. Successive
// states whose relations are nested and allow the same motions are one state (the fuller
// relation, from where the first began): vision saw it less completely for a while.
TaskModel build_task_model(const std::vector<AcceptedState>& states, const std::vector<Eigen::Isometry3d>& poses);

}  // namespace mitori::task_recognition
