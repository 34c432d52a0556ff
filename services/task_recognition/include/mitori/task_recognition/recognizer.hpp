// Task recognition of one demonstration, frame by frame, as the service does it without DDS:
// the contact relation at the measured poses (within a tolerance as large as vision's error),
// the grasped object's pose corrected by that relation (3.4), the relation at the corrected
// pose (exact, so that the filter sees the contacts the correction made hold, not the ones a
// tolerance admits), and the transition filter (3.5). The service and the scoring against
// truth run this one path. Pure: Eigen and libs/contact.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "mitori/contact/detection.hpp"
#include "mitori/contact/polyhedron.hpp"
#include "mitori/task_recognition/pose_correction.hpp"
#include "mitori/task_recognition/task_model.hpp"
#include "mitori/task_recognition/transition_filter.hpp"

namespace mitori::task_recognition {

// The relation at a corrected pose is detected within this beyond the fit's play:
// rounding, not vision.
inline constexpr double kExactToleranceM = 1e-4;

struct RecognizerOptions {
  // Perception is off by tenths of a millimetre: 1 mm finds the contacts without taking a face
  // 2 mm away (the block's side, under a peg put down near its edge) for one. The correction
  // then makes them exact.
  double contact_tolerance_m = 0.001;
  // After a correction, features this close join the relation and the pose is corrected again
  // (at most this many times): the correction's own better pose finds the contacts vision missed.
  double growth_tolerance_m = 0.0005;
  int growth_rounds = 3;
  // Grasped faces this close to parallel with an environment face lie on it (recognizer.cpp):
  // more than vision's tilt error (tenths of a degree), less than any deliberate tilt.
  double snap_angle_rad = 0.02;
  // Edge-edge elements between edges closer to parallel than this are dropped (recognizer.cpp).
  double min_edge_angle_rad = 0.1;
  TransitionFilterOptions filter;
};

// Relations and the states are in the environment object's frame (see recognizer.cpp); the
// corrected pose is in the world.
struct RecognizedFrame {
  contact::ContactRelation measured;       // at the measured pose, within the tolerance
  contact::ContactRelation exact;          // at the corrected pose: what the filter was given
  PoseCorrection correction;               // world_T_grasped: the corrected pose, world
  std::vector<AcceptedState> new_states;   // usually none; an implied one and the one seen at most
  std::vector<uint64_t> new_states_began;  // the caller's seq of the frame each one's vote began in
};

class Recognizer {
 public:
  // The models must outlive the recognizer.
  Recognizer(const contact::Polyhedron& grasped, const contact::Polyhedron& environment,
             RecognizerOptions options = {});

  // One frame's poses; `seq` identifies the frame to the caller. Throws what libs/contact
  // throws on a relation it cannot analyse.
  RecognizedFrame add(const Eigen::Isometry3d& world_T_grasped, const Eigen::Isometry3d& world_T_environment,
                      uint64_t seq);

  const std::vector<AcceptedState>& states() const { return filter_.states(); }
  // The corrected pose of the grasped object where each state began, in the environment
  // object's frame, like the states' relations and so the task model.
  const std::vector<Eigen::Isometry3d>& state_poses() const { return state_poses_; }
  // The task model of the states so far, brief excursions left out (without_excursions()).
  TaskModel model() const;
  const FilterCounts& counts() const { return filter_.counts(); }
  void reset();

 private:
  struct Recent {
    uint64_t filter_frame;
    uint64_t seq;
    Eigen::Isometry3d environment_T_grasped;  // corrected
  };
  const contact::Polyhedron& grasped_;
  const contact::Polyhedron& environment_;
  RecognizerOptions options_;
  // The fit's play (parts::fit_play_m): both tolerances are beyond it, as the truth's.
  double play_m_;
  TransitionFilter filter_;
  // The models' motions onto themselves, and the poses (environment in the world, grasped in
  // the environment's frame) of the last frame whose relation was the current state's.
  std::vector<Eigen::Isometry3d> grasped_symmetries_, environment_symmetries_;
  std::optional<Eigen::Isometry3d> environment_reference_, grasped_reference_;
  std::deque<Recent> recent_;  // enough frames back to find where a run began
  std::vector<Eigen::Isometry3d> state_poses_;
};

}  // namespace mitori::task_recognition
