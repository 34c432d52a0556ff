#include "mitori/execution/cell.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mitori/robot/grasp.hpp"
#include "mitori/robot/kinematics.hpp"

namespace mitori::execution {

namespace {

// The arm service's session on its simulated driver, the joints put where the tool centre point
// holds the peg at its start.
std::unique_ptr<arm::ArmSession> arm_session(const CellOptions& o, const Eigen::Isometry3d& base_T_tcp) {
  const robot::ArmModel model = robot::ArmModel::pa10(o.tool_length_m);
  robot::IkOptions far;
  far.max_iterations = 3000;
  const robot::IkResult ik = robot::inverse(model, base_T_tcp, model.preferred_rad, far);
  if (!ik.converged) throw std::invalid_argument("the start pose is out of the arm's reach");
  robot::SetpointTiming timing;
  timing.period_ns = static_cast<int64_t>(std::llround(o.period_s * 1e9));
  return arm::simulated_arm_session(model, timing, ik.q_rad, 0);
}

}  // namespace

Cell::Cell(const world::PegInHoleModels& models, const Scenario& scenario, const CellOptions& options,
           const Eigen::Isometry3d& block_T_peg_start)
    : options_(options),
      geometry_(models.geometry),
      hand_(robot::HandModel::right()),
      fingers_(hand_.fingers.size(), hand_.closed_rad),
      world_T_base_(Eigen::Translation3d(options.arm_base_m)),
      world_T_block_true_(Eigen::Translation3d(scenario.hole_shift_m.x(), scenario.hole_shift_m.y(), 0.0)),
      tcp_T_peg_believed_(robot::nominal_tcp_T_object(options.grasp_depth_m)),
      arm_(arm_session(options, world_T_base_.inverse() * block_T_peg_start * tcp_T_peg_believed_.inverse())) {
  const Eigen::Isometry3d world_T_tcp = block_T_peg_start * tcp_T_peg_believed_.inverse();
  physics_ = std::make_unique<world::ContactPhysics>(models, world_T_block_true_, options.physics);
  physics_->grasp(world_T_tcp, tcp_T_peg_believed_ * scenario.grasp_error());
  last_ = &physics_->step(world_T_tcp, options.period_s);
  sense(world_T_base_.inverse() * world_T_tcp);
}

void Cell::sense(const Eigen::Isometry3d& base_T_tcp) {
  const world::PhysicsStep& s = *last_;
  // The sensors feel the peg pushing on the fingers, shared among the fingertips as the world's
  // execution mode shares them for the hand service.
  sensed_.push_back({base_T_tcp, robot::share_among_fingertips(hand_, fingers_, -s.grasp_wrench_hand)});
  while (sensed_.size() > static_cast<size_t>(options_.sensor_delay_cycles) + 1) sensed_.pop_front();
  reading_.base_T_tcp = sensed_.front().base_T_tcp;
  reading_.fingertip_wrench = sensed_.front().fingertip_wrench;
  reading_.true_contact_force_n = s.peak_contact_force_n;
  reading_.true_block_T_peg = world_T_block_true_.inverse() * s.world_T_peg;
}

const CellReading& Cell::cycle(const Eigen::Isometry3d* task_T_tcp) {
  ++cycles_;
  const auto now_ns = static_cast<int64_t>(cycles_) * static_cast<int64_t>(std::llround(options_.period_s * 1e9));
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
  last_ = &physics_->step(world_T_base_ * step.base_T_tcp, options_.period_s);
  sense(step.base_T_tcp);
  return reading_;
}

void Cell::release() { physics_->release(); }

}  // namespace mitori::execution
