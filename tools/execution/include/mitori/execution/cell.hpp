// The robot cell of the thesis's execution experiment, simulated in one process without DDS: the
// PA10 (the arm service's ArmController: safety checks, inverse kinematics, limits) carrying the
// right hand, whose fingertip sensors read the world's contact physics (world::ContactPhysics),
// the holed block on the table and the peg in the fingers. The executor's view is kept apart
// from the truth: it believes the block where the task model put it and the peg where the hand
// holds it nominally; the truth has the scenario's errors (the hole shifted, the peg off in the
// grasp). Deterministic for a scenario, and as fast as the machine runs.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>

#include "mitori/arm/arm_controller.hpp"
#include "mitori/executor/skill_runner.hpp"
#include "mitori/robot/hand_model.hpp"
#include "mitori/world/contact_physics.hpp"
#include "mitori/world/execution_scenario.hpp"

namespace mitori::execution {

using world::ErrorBounds;
using world::Scenario;
using world::draw_scenario;

struct CellOptions {
  double period_s = 0.002;                       // the arm's cycle
  double tool_length_m = 0.15;                   // flange to grasp centre (the arm service's default)
  Eigen::Vector3d arm_base_m{-0.55, 0.0, 0.0};   // world; the believed block stands at the origin
  double grasp_depth_m = 0.055;                  // the peg's origin (bottom face) beyond the grasp centre
  world::PhysicsOptions physics;
  double grasp_force_n = 10.0;
  // Cycles between what the arm and the fingertips sense and the executor seeing it: 0 in one
  // process; over DDS each of arm_state, hand_contact and hand_state waits for the next
  // service's tick (about 3 cycles in all on the fingertips' path).
  int sensor_delay_cycles = 3;
};

// What the executor can know in one cycle, and the truth beside it.
struct CellReading {
  executor::Measurement measurement;             // the executor's view, task (believed block) frame, as delayed
  double true_contact_force_n = 0;               // the physics' peak over the cycle
  Eigen::Isometry3d true_block_T_peg = Eigen::Isometry3d::Identity();
};

class Cell {
 public:
  // The peg starts at `block_T_peg_start` as the executor believes it (the believed block frame).
  Cell(const world::PegInHoleModels& models, const Scenario& scenario, const CellOptions& options,
       const Eigen::Isometry3d& block_T_peg_start);

  // One arm cycle: the Cartesian setpoint of the tool centre point in the believed block frame
  // goes through the arm controller (null: no setpoint this cycle, the arm's watchdog counts),
  // the arm moves, the world steps, the fingertips are read.
  const CellReading& cycle(const Eigen::Isometry3d* task_T_tcp_setpoint);
  void release();

  const CellReading& reading() const { return reading_; }
  const Eigen::Isometry3d& tcp_T_peg_believed() const { return tcp_T_peg_believed_; }
  const world::PegInHoleGeometry& geometry() const { return geometry_; }
  double time_s() const { return static_cast<double>(cycles_) * options_.period_s; }
  const std::string& last_rejection() const { return why_; }
  uint64_t rejected() const { return arm_.guard().rejected(); }

 private:
  void sense();
  spatial::Wrench on_fingers() const;

  CellOptions options_;
  world::PegInHoleGeometry geometry_;
  robot::HandModel hand_;
  std::vector<robot::FingerJoints> fingers_;
  arm::ArmController arm_;
  Eigen::Isometry3d world_T_base_;
  Eigen::Isometry3d world_T_block_true_;
  Eigen::Isometry3d tcp_T_peg_believed_;
  std::unique_ptr<world::ContactPhysics> physics_;
  const world::PhysicsStep* last_ = nullptr;     // valid until the next step
  robot::Joints q_ = robot::Joints::Zero();
  spatial::Wrench tare_ = spatial::Wrench::zero();   // the fingertips' sum while free: the peg's weight
  CellReading reading_;
  std::deque<executor::Measurement> sensed_;  // the last sensor_delay_cycles + 1 measurements, newest last
  uint64_t cycles_ = 0;
  std::string why_;
};

}  // namespace mitori::execution
