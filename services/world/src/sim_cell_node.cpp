#include "sim_cell_node.hpp"

#include <cmath>

#include "mitori/bridge/geometry.hpp"
#include "mitori/cell/geometry.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/runtime/data_files.hpp"
#include "mitori/runtime/logging.hpp"

namespace mitori::world {

SimCellConfig SimCellConfig::from(runtime::ConfigMap& m) {
  SimCellConfig c;
  auto& cell = c.cell;
  c.world_id = m.text("world_id", c.world_id, 32);
  c.parts_dir = runtime::read_parts(m);
  c.arm_id = static_cast<uint32_t>(m.integer("arm_id", c.arm_id, 0, 15));
  c.hand_id = static_cast<uint32_t>(m.integer("hand_id", c.hand_id, 0, 1));
  // The arm's base, and the block where the task model (and the executor) believe it to be.
  const cell::CellGeometry geometry =
      cell::load_cell_geometry(cell::configured_file(m.text("cell", "", 4096), m.source(), cell::kCellFile));
  c.world_p_arm_base_m = geometry.world_p_arm_base_m;
  cell.world_T_block_believed = geometry.world_T_environment();
  c.seed = static_cast<uint64_t>(m.integer("seed", 1, 0, INT64_MAX));
  c.errors.hole_m = m.number("hole_error_m", c.errors.hole_m, 0.0, 0.02);
  c.errors.grasp_offset_m = m.number("grasp_offset_error_m", c.errors.grasp_offset_m, 0.0, 0.02);
  c.errors.grasp_angle_rad =
      m.number("grasp_angle_error_deg", c.errors.grasp_angle_rad * 180 / M_PI, 0.0, 20.0) * M_PI / 180;
  cell.grasp_depth_m = m.number("grasp_depth_m", cell.grasp_depth_m, 0.0, 0.3);
  c.rate_hz = m.number("rate_hz", c.rate_hz, 1.0, 1000.0);
  return c;
}

SimCellNode::SimCellNode(SimCellConfig config)
    : config_(std::move(config)),
      models_(PegInHoleModels::load(config_.parts_dir)),
      hand_(config_.hand_id == 0 ? robot::HandModel::right() : robot::HandModel::left()),
      world_T_base_(Eigen::Translation3d(config_.world_p_arm_base_m)),
      cell_(models_, draw_scenario(config_.seed, config_.errors), hand_, config_.cell),
      fingers_(hand_.fingers.size()) {
  touch_.hand_id = config_.hand_id;
  touch_.finger_count = static_cast<uint8_t>(hand_.fingers.size());
  hand_sample_.hand_id = config_.hand_id;
  idl::copy_bounded(truth_.world_id, config_.world_id);
  idl::copy_bounded(truth_.header.frame_id, "world");
  truth_.seed = config_.seed;
  truth_.phase = mitori_sim_PHASE_WAITING;
  idl::copy_bounded(objects_[0].object_id, "peg");
  idl::copy_bounded(objects_[1].object_id, "holed_block");
  objects_[1].world_T_object = bridge::to_idl(cell_.world_T_block());
  objects_[0].in_view = objects_[1].in_view = true;
  truth_.objects._buffer = objects_;
  truth_.objects._length = truth_.objects._maximum = 2;
  truth_.objects._release = false;
  idl::copy_bounded(placement_sample_.world_id, config_.world_id);
  idl::copy_bounded(placement_sample_.header.frame_id, objects_[1].object_id);
}

void SimCellNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  arm_states_.emplace(ctx.participant, "arm_state");
  hand_states_.emplace(ctx.participant, "hand_state");
  touch_writer_.emplace(ctx.participant, "hand_contact");
  truth_writer_.emplace(ctx.participant, "world_truth");
  placement_writer_.emplace(ctx.participant, "peg_placement");
  ctx.dispatcher.on_data<mitori_control_ArmState>(*arm_states_,
                                                  [this](const auto& s, const auto&) { on_arm_state(s); });
  ctx.log.info(
      "robot cell {} (arm {}, hand {}), initial errors of seed {}: {}; the peg is grasped at the first "
      "arm_state and stepped with every one",
      config_.world_id, config_.arm_id, config_.hand_id, config_.seed, cell_.scenario().describe());
}

std::chrono::nanoseconds SimCellNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(1e9 / config_.rate_hz)));
}

void SimCellNode::on_arm_state(const mitori_control_ArmState& s) {
  if (s.arm_id != config_.arm_id) return;
  const auto now = runtime::RejectionLog::Clock::now();
  const std::lock_guard lock(mutex_);
  if (const auto why = bridge::pose_problem(s.base_T_tcp)) {
    rejections_.report(*log_, "arm_state", "tool pose: " + *why, now);
    return;
  }
  mesh::SampleInfo info{};
  if (hand_states_->take_latest_into(hand_sample_, info, &hand_sample_)) have_hand_ = true;
  if (have_hand_)
    for (size_t i = 0; i < hand_.fingers.size(); ++i)
      for (size_t j = 0; j < robot::kFingerJoints; ++j) fingers_[i][j] = hand_sample_.fingers[i].joint_position_rad[j];
  CellInput in;
  in.world_T_tcp = world_T_base_ * bridge::from_idl(s.base_T_tcp);
  in.stamp_ns = s.stamp.stamp_ns;
  in.fingers = have_hand_ ? &fingers_ : nullptr;
  in.release = have_hand_ && hand_sample_.mode == mitori_control_HAND_RELEASE;
  const CellOutput& out = cell_.step(in);
  runtime::log_notes(*log_, out.notes);
  if (out.fingertip_wrench) publish_touch(*out.fingertip_wrench);
  if (out.placement_changed) publish_placement(false);
}

void SimCellNode::publish_touch(const std::vector<spatial::Wrench>& fingertips) {
  touch_.stamp.stamp_ns = dds_time();
  ++touch_.stamp.seq;
  for (size_t i = 0; i < hand_.fingers.size(); ++i) {
    touch_.fingertip_wrench[i] = bridge::to_idl(fingertips[i]);
    touch_.in_contact[i] = cell_.grasped();
  }
  if (auto st = touch_writer_->write(touch_); !st && write_failures_++ == 0)
    log_->warn("hand_contact write failed: {}", st.message());
}

void SimCellNode::publish_placement(bool ended) {
  const PegPlacement& placement = cell_.placement();
  auto& p = placement_sample_;
  p.header.stamp_ns = dds_time();
  ++p.header.seq;
  p.grasped = cell_.grasped_once();
  p.held = cell_.grasped();
  p.at_bottom = cell_.grasped_once() && placement.at_bottom;
  p.height_above_bottom_m = placement.depth_error_m;
  p.off_axis_m = placement.lateral_error_m;
  p.tilt_rad = placement.tilt_rad;
  p.peak_contact_force_n = cell_.peak_force_n();
  p.ended = ended;
  if (auto st = placement_writer_->write(p); !st && write_failures_++ == 0)
    log_->warn("peg_placement write failed: {}", st.message());
}

void SimCellNode::tick(std::chrono::steady_clock::time_point) {
  const std::lock_guard lock(mutex_);
  truth_.header.stamp_ns = dds_time();
  ++truth_.header.seq;
  objects_[0].world_T_object = bridge::to_idl(cell_.world_T_peg());
  objects_[0].grasped = cell_.grasped();
  if (auto st = truth_writer_->write(truth_); !st && write_failures_++ == 0)
    log_->warn("truth write failed: {}", st.message());
}

void SimCellNode::deactivate() {
  const std::lock_guard lock(mutex_);
  log_->info("final: {}", cell_.summary());
  publish_placement(true);
}

runtime::ServiceHealth SimCellNode::health() const {
  const std::lock_guard lock(mutex_);
  std::string detail = cell_.summary();
  if (rejections_.count() > 0) detail += "; " + std::to_string(rejections_.count()) + " arm states rejected";
  return {write_failures_ > 0 || !cell_.grasped_once(), detail};
}

}  // namespace mitori::world
