#include "mitori/world/cell_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mitori/robot/grasp.hpp"

namespace mitori::world {

CellSimulation::CellSimulation(const PegInHoleModels& models, const Scenario& scenario, const robot::HandModel& hand,
                               CellSimulationConfig config)
    : config_(std::move(config)),
      geometry_(models.geometry),
      scenario_(scenario),
      hand_(hand),
      // The hole's error is where the block truly stands against where the task model has it.
      world_T_block_(Eigen::Translation3d(scenario.hole_shift_m.x(), scenario.hole_shift_m.y(), 0.0) *
                     config_.world_T_block_believed),
      physics_(models, world_T_block_, config_.physics) {}

const CellOutput& CellSimulation::step(const CellInput& in) {
  out_ = {};
  const Eigen::Isometry3d& world_T_tcp = in.world_T_tcp;
  if (!grasped_once_) {
    physics_.grasp(world_T_tcp, robot::nominal_tcp_T_object(config_.grasp_depth_m) * scenario_.grasp_error());
    grasped_once_ = true;
    last_stamp_ns_ = in.stamp_ns;
    out_.notes.push_back({session::Note::kInfo, "the peg is in the fingers"});
    return out_;
  }
  // Divided, not multiplied by 1e-9: a period of whole nanoseconds gives the period exactly.
  const double dt_s = static_cast<double>(in.stamp_ns - last_stamp_ns_) / 1e9;
  if (dt_s <= 0) return out_;  // a repeated or older pose: the physics has been there
  last_stamp_ns_ = in.stamp_ns;
  if (in.release && physics_.grasped()) release();
  const PhysicsStep& step = physics_.step(world_T_tcp, std::min(dt_s, config_.max_step_s));
  ++steps_;
  out_.stepped = true;
  out_.contact_force_n = step.peak_contact_force_n;
  if (physics_.grasped()) peak_force_n_ = std::max(peak_force_n_, step.peak_contact_force_n);
  placement_ = world::placement(geometry_, world_T_block_.inverse() * step.world_T_peg);
  // The sensors feel the peg pushing on the fingers.
  if (in.fingers != nullptr)
    out_.fingertip_wrench = robot::share_among_fingertips(hand_, *in.fingers, -step.grasp_wrench_hand);
  const auto moved = [&](const PegPlacement& a, const PegPlacement& b) {
    return std::abs(a.depth_error_m - b.depth_error_m) > config_.placement_step_m ||
           std::abs(a.lateral_error_m - b.lateral_error_m) > config_.placement_step_m ||
           std::abs(a.tilt_rad - b.tilt_rad) > config_.placement_turn_rad;
  };
  if (!given_ || placement_.at_bottom != given_->at_bottom ||
      (steps_ - given_step_ >= config_.placement_every_steps && moved(placement_, *given_))) {
    out_.placement_changed = true;
    out_.notes.push_back(
        {session::Note::kInfo, placement_.describe() + (placement_.at_bottom ? " (at the bottom)" : "")});
    given_ = placement_;
    given_step_ = steps_;
  }
  return out_;
}

void CellSimulation::release() {
  if (!physics_.grasped()) return;
  physics_.release();
  out_.notes.push_back({session::Note::kInfo, "the hand let go of the peg"});
}

std::string CellSimulation::summary() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "; peak contact force while held %.1f N; %llu physics steps", peak_force_n_,
                static_cast<unsigned long long>(steps_));
  return (grasped_once_ ? placement_.describe() + (placement_.at_bottom ? " (at the bottom)" : " (not at the bottom)")
                        : std::string("no arm_state yet, the peg not grasped")) +
         buf;
}

}  // namespace mitori::world
