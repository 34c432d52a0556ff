// The robot cell of the thesis's execution experiment, simulated: the holed block stands where
// the task model believes it, shifted by the scenario's hole error; the peg is taken into the
// fingers at the first tool pose, off by the scenario's grasp error; every later tool pose (each
// arm cycle) steps the contact physics, and the fingertips feel the peg pushing on the fingers.
// The world's sim-cell service steps this with every arm_state and the offline execution with
// every cycle of its in-process arm, so both see one cell. Pure: no clock (the arm's stamps).
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mitori/robot/hand_model.hpp"
#include "mitori/session/note.hpp"
#include "mitori/spatial/spatial.hpp"
#include "mitori/world/contact_physics.hpp"
#include "mitori/world/execution_scenario.hpp"

namespace mitori::world {

struct CellSimulationConfig {
  Eigen::Isometry3d world_T_block_believed = Eigen::Isometry3d::Identity();
  double grasp_depth_m = 0.055;  // the peg's origin (bottom face) beyond the grasp centre
  PhysicsOptions physics;
  // A longer silence between tool poses (the arm restarted) is not a fast move: the hand is
  // taken to have jumped, and the physics steps this long.
  double max_step_s = 0.02;
  // The placement is given out again when the peg moved this far (or turned this much) since
  // the last one given, at most once per `placement_every_steps` steps; and always when it
  // reaches or leaves the bottom.
  double placement_step_m = 0.0005;
  double placement_turn_rad = 0.2 * M_PI / 180.0;
  uint64_t placement_every_steps = 500;  // a second of 2 ms arm cycles
};

struct CellInput {
  Eigen::Isometry3d world_T_tcp = Eigen::Isometry3d::Identity();  // the arm's tool pose, in the world
  int64_t stamp_ns = 0;                                           // when the arm was there
  // The hand's joints, once a hand state is known (null: the fingertips are not computed).
  const std::vector<robot::FingerJoints>* fingers = nullptr;
  bool release = false;  // the hand is opening
};

struct CellOutput {
  bool stepped = false;  // false: the first pose (the grasp), or one no newer than the last
  // Each fingertip's wrench in its own frame, when the hand's joints are known.
  std::optional<std::vector<spatial::Wrench>> fingertip_wrench;
  double contact_force_n = 0;      // the physics' peak over the step
  bool placement_changed = false;  // placement() is worth logging and publishing now
  session::Notes notes;
};

class CellSimulation {
 public:
  CellSimulation(const PegInHoleModels& models, const Scenario& scenario, const robot::HandModel& hand,
                 CellSimulationConfig config);

  // The result is valid until the next call.
  const CellOutput& step(const CellInput& in);
  void release();  // the hand lets go now

  const Eigen::Isometry3d& world_T_block() const { return world_T_block_; }  // the truth
  Eigen::Isometry3d world_T_peg() const { return physics_.world_T_peg(); }
  Eigen::Isometry3d block_T_peg() const { return world_T_block_.inverse() * physics_.world_T_peg(); }
  bool grasped() const { return physics_.grasped(); }
  bool grasped_once() const { return grasped_once_; }
  const PegPlacement& placement() const { return placement_; }
  double peak_force_n() const { return peak_force_n_; }  // the contact's, while held
  uint64_t steps() const { return steps_; }
  const Scenario& scenario() const { return scenario_; }
  // Where the peg stands (or that it was never grasped), the peak force and the steps.
  std::string summary() const;

 private:
  CellSimulationConfig config_;
  PairGeometry geometry_;
  Scenario scenario_;
  robot::HandModel hand_;
  Eigen::Isometry3d world_T_block_;
  ContactPhysics physics_;
  CellOutput out_;
  int64_t last_stamp_ns_ = 0;
  bool grasped_once_ = false;
  uint64_t steps_ = 0;
  double peak_force_n_ = 0;
  PegPlacement placement_;
  std::optional<PegPlacement> given_;  // the placement last given out
  uint64_t given_step_ = 0;
};

}  // namespace mitori::world
