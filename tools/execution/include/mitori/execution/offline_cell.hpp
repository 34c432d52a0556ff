// The robot cell of the thesis's execution experiment in one process, without DDS: the PA10 (the
// arm service's own ArmSession: safety checks, inverse kinematics, limits, its simulated driver)
// carrying the right hand, and the simulated cell (world::CellSimulation, what mitori-sim-cell
// steps with every arm_state): the holed block on the table, the peg in the fingers, the contact
// physics and what the fingertip sensors feel. The executor's view is kept apart from the truth:
// it believes the block where the task model put it and the peg where the hand holds it
// nominally; the truth has the scenario's errors (the hole shifted, the peg off in the grasp).
// Deterministic for a scenario, and as fast as the machine runs.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "mitori/arm/arm_session.hpp"
#include "mitori/robot/hand_model.hpp"
#include "mitori/spatial/spatial.hpp"
#include "mitori/world/cell_simulation.hpp"
#include "mitori/world/execution_scenario.hpp"

namespace mitori::execution {

using world::draw_scenario;
using world::ErrorBounds;
using world::Scenario;

struct OfflineCellOptions {
  double period_s = 0.002;                      // the arm's cycle
  double tool_length_m = 0.15;                  // flange to grasp centre (the arm service's default)
  Eigen::Vector3d arm_base_m{-0.55, 0.0, 0.0};  // world; the believed block stands at the origin
  double grasp_depth_m = 0.055;                 // the peg's origin (bottom face) beyond the grasp centre
  world::PhysicsOptions physics;
  double grasp_force_n = 10.0;
  // Cycles between what the arm and the fingertips sense and the executor seeing it: 0 in one
  // process; over DDS each of arm_state, hand_contact and hand_state waits for the next
  // service's tick (about 3 cycles in all on the fingertips' path).
  int sensor_delay_cycles = 3;
};

// What the arm and hand services report in one cycle, as late as the executor sees them, and
// the truth beside it.
struct OfflineCellReading {
  Eigen::Isometry3d base_T_tcp = Eigen::Isometry3d::Identity();  // the arm's tool pose, as delayed
  std::vector<spatial::Wrench> fingertip_wrench;                 // each in its fingertip frame, as delayed
  double true_contact_force_n = 0;                               // the physics' peak over the cycle
  Eigen::Isometry3d true_block_T_peg = Eigen::Isometry3d::Identity();
};

class OfflineCell {
 public:
  // The peg starts at `block_T_peg_start` as the executor believes it (the believed block frame).
  OfflineCell(const world::PegInHoleModels& models, const Scenario& scenario, const OfflineCellOptions& options,
              const Eigen::Isometry3d& block_T_peg_start);

  // One arm cycle: the Cartesian setpoint of the tool centre point in the believed block frame
  // goes through the arm controller (null: no setpoint this cycle, the arm's watchdog counts),
  // the arm moves, the cell steps, the fingertips are read.
  const OfflineCellReading& cycle(const Eigen::Isometry3d* task_T_tcp_setpoint);
  void release();

  const OfflineCellReading& reading() const { return reading_; }
  const std::vector<robot::FingerJoints>& fingers() const { return fingers_; }
  const Eigen::Vector3d& arm_base_m() const { return options_.arm_base_m; }
  const Eigen::Isometry3d& tcp_T_peg_believed() const { return tcp_T_peg_believed_; }
  const world::PairGeometry& geometry() const { return geometry_; }
  double time_s() const { return static_cast<double>(cycles_) * options_.period_s; }
  const std::string& last_rejection() const { return why_; }
  uint64_t rejected() const { return arm_->controller().guard().rejected(); }

 private:
  // The next period of the cell, the tool at `world_T_tcp` (`base_T_tcp` in the arm's frame).
  void step_cell(const Eigen::Isometry3d& world_T_tcp, const Eigen::Isometry3d& base_T_tcp);

  OfflineCellOptions options_;
  world::PairGeometry geometry_;
  robot::HandModel hand_;
  std::vector<robot::FingerJoints> fingers_;
  Eigen::Isometry3d world_T_base_;
  Eigen::Isometry3d tcp_T_peg_believed_;
  std::unique_ptr<arm::ArmSession> arm_;  // the arm service's own, on its simulated driver
  world::CellSimulation cell_;            // mitori-sim-cell's own
  int64_t period_ns_;
  int64_t cell_stamp_ns_ = 0;
  OfflineCellReading reading_;
  struct Sensed {
    Eigen::Isometry3d base_T_tcp;
    std::vector<spatial::Wrench> fingertip_wrench;
  };
  std::deque<Sensed> sensed_;  // the last sensor_delay_cycles + 1 readings, newest last
  uint64_t cycles_ = 0;
  std::string why_;
};

}  // namespace mitori::execution
