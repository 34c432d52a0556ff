#include "mitori/execution/cell.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mitori/robot/grasp.hpp"
#include "mitori/robot/kinematics.hpp"

namespace mitori::execution {

Cell::Cell(const world::PegInHoleModels& models, const Scenario& scenario, const CellOptions& options,
           const Eigen::Isometry3d& block_T_peg_start)
    : options_(options),
      geometry_(models.geometry),
      hand_(robot::HandModel::right()),
      fingers_(hand_.fingers.size(), hand_.closed_rad),
      arm_(robot::ArmModel::pa10(options.tool_length_m),
           robot::SetpointTiming{static_cast<int64_t>(std::llround(options.period_s * 1e9)), 3, 2}),
      world_T_base_(Eigen::Translation3d(options.arm_base_m)),
      world_T_block_true_(Eigen::Translation3d(scenario.hole_shift_m.x(), scenario.hole_shift_m.y(), 0.0)),
      tcp_T_peg_believed_(robot::nominal_tcp_T_object(options.grasp_depth_m)) {
  const Eigen::Isometry3d world_T_tcp = block_T_peg_start * tcp_T_peg_believed_.inverse();
  robot::IkOptions far;
  far.max_iterations = 3000;
  const robot::IkResult ik = robot::inverse(arm_.model(), world_T_base_.inverse() * world_T_tcp,
                                            arm_.model().preferred_rad, far);
  if (!ik.converged) throw std::invalid_argument("the start pose is out of the arm's reach");
  q_ = ik.q_rad;
  robot::JointMotion start;
  start.q_rad = q_;
  arm_.start(start);
  physics_ = std::make_unique<world::ContactPhysics>(models, world_T_block_true_, options.physics);
  physics_->grasp(world_T_tcp, tcp_T_peg_believed_ * scenario.grasp_error());
  last_ = &physics_->step(world_T_tcp, options.period_s);
  // Tared while free: the sum of the fingertips is then the peg's weight alone.
  tare_ = on_fingers();
  sense();
}

spatial::Wrench Cell::on_fingers() const {
  // The sensors feel the peg pushing on the fingers; summed back at the grasp centre.
  return robot::sum_fingertips(hand_, fingers_,
                               robot::share_among_fingertips(hand_, fingers_, -last_->grasp_wrench_hand));
}

void Cell::sense() {
  const world::PhysicsStep& s = *last_;
  const Eigen::Isometry3d world_T_tcp = world_T_base_ * robot::forward(arm_.model(), q_);
  // Quasi-static: what the environment does to the peg is what the fingers feel, less the weight.
  const spatial::Wrench contact_hand = on_fingers() - tare_;
  executor::Measurement m;
  m.task_T_tcp = world_T_tcp;  // believed block frame = world
  m.contact_wrench = contact_hand.rotated(world_T_tcp.linear());
  sensed_.push_back(m);
  while (sensed_.size() > static_cast<size_t>(options_.sensor_delay_cycles) + 1) sensed_.pop_front();
  reading_.measurement = sensed_.front();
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
  why_.clear();
  const arm::CycleResult r = arm_.cycle(task_T_tcp != nullptr ? &sp : nullptr, now_ns, why_);
  q_ = r.command.q_rad;
  last_ = &physics_->step(world_T_base_ * robot::forward(arm_.model(), q_), options_.period_s);
  sense();
  return reading_;
}

void Cell::release() { physics_->release(); }

}  // namespace mitori::execution
