#include "mitori/execution/offline_cell.hpp"

#include <cmath>
#include <stdexcept>

#include "mitori/robot/grasp.hpp"
#include "mitori/robot/kinematics.hpp"

namespace mitori::execution {

namespace {

// The arm service's session on its simulated driver, the joints put where the tool centre point
// holds the peg at its start.
std::unique_ptr<arm::ArmSession> arm_session(const OfflineCellOptions& o, const Eigen::Isometry3d& base_T_tcp) {
  const robot::ArmModel model = robot::ArmModel::pa10(o.tool_length_m);
  robot::IkOptions far;
  far.max_iterations = 3000;
  const robot::IkResult ik = robot::inverse(model, base_T_tcp, model.preferred_rad, far);
  if (!ik.converged) throw std::invalid_argument("the start pose is out of the arm's reach");
  robot::SetpointTiming timing;
  timing.period_ns = static_cast<int64_t>(std::llround(o.period_s * 1e9));
  return arm::simulated_arm_session(model, timing, ik.q_rad, 0);
}

world::CellSimulationConfig cell_config(const OfflineCellOptions& o) {
  world::CellSimulationConfig c;  // the believed block stands at the world's origin
  c.grasp_depth_m = o.grasp_depth_m;
  c.physics = o.physics;
  return c;
}

}  // namespace

OfflineCell::OfflineCell(const world::PegInHoleModels& models, const Scenario& scenario,
                         const OfflineCellOptions& options, const Eigen::Isometry3d& block_T_peg_start)
    : options_(options),
      geometry_(models.geometry),
      hand_(robot::HandModel::right()),
      fingers_(hand_.fingers.size(), hand_.closed_rad),
      world_T_base_(Eigen::Translation3d(options.arm_base_m)),
      tcp_T_peg_believed_(robot::nominal_tcp_T_object(options.grasp_depth_m)),
      arm_(arm_session(options, world_T_base_.inverse() * block_T_peg_start * tcp_T_peg_believed_.inverse())),
      cell_(models, scenario, hand_, cell_config(options)),
      period_ns_(static_cast<int64_t>(std::llround(options.period_s * 1e9))) {
  const Eigen::Isometry3d world_T_tcp = block_T_peg_start * tcp_T_peg_believed_.inverse();
  cell_.step({.world_T_tcp = world_T_tcp, .stamp_ns = cell_stamp_ns_, .fingers = &fingers_});  // the grasp
  // The peg settles in the fingers for a period before the first cycle.
  step_cell(world_T_tcp, world_T_base_.inverse() * world_T_tcp);
}

void OfflineCell::step_cell(const Eigen::Isometry3d& world_T_tcp, const Eigen::Isometry3d& base_T_tcp) {
  cell_stamp_ns_ += period_ns_;
  const world::CellOutput& out =
      cell_.step({.world_T_tcp = world_T_tcp, .stamp_ns = cell_stamp_ns_, .fingers = &fingers_});
  sensed_.push_back({base_T_tcp, *out.fingertip_wrench});
  while (sensed_.size() > static_cast<size_t>(options_.sensor_delay_cycles) + 1) sensed_.pop_front();
  reading_.base_T_tcp = sensed_.front().base_T_tcp;
  reading_.fingertip_wrench = sensed_.front().fingertip_wrench;
  reading_.true_contact_force_n = out.contact_force_n;
  reading_.true_block_T_peg = cell_.block_T_peg();
}

const OfflineCellReading& OfflineCell::cycle(const Eigen::Isometry3d* task_T_tcp) {
  ++cycles_;
  const auto now_ns = static_cast<int64_t>(cycles_) * period_ns_;
  arm::Setpoint sp;
  if (task_T_tcp != nullptr) {
    const Eigen::Isometry3d base_T_tcp = world_T_base_.inverse() * *task_T_tcp;
    sp.seq = cycles_;
    sp.stamp_ns = now_ns - 100'000;
    sp.mode = arm::Mode::kCartesianPose;
    sp.base_p_tcp_m = base_T_tcp.translation();
    const Eigen::Quaterniond o(base_T_tcp.linear());
    sp.base_q_tcp_wxyz = Eigen::Vector4d(o.w(), o.x(), o.y(), o.z());
  }
  const arm::ArmStep& step = arm_->step(task_T_tcp != nullptr ? &sp : nullptr, now_ns);
  why_ = arm_->why();
  step_cell(world_T_base_ * step.base_T_tcp, step.base_T_tcp);
  return reading_;
}

void OfflineCell::release() { cell_.release(); }

}  // namespace mitori::execution
