#include "cell_node.hpp"

#include <algorithm>
#include <cmath>

#include "mitori/bridge/geometry.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/robot/grasp.hpp"
#include "mitori/runtime/data_files.hpp"

namespace mitori::world {

namespace {

// A pose moves this far, or turns this much, before its placement is logged again.
constexpr double kLogStepM = 0.0005;
constexpr double kLogTurnRad = 0.2 * M_PI / 180.0;
constexpr uint64_t kLogEverySteps = 500;  // a second of 2 ms arm cycles

bool moved(const PegPlacement& a, const PegPlacement& b) {
  return std::abs(a.depth_error_m - b.depth_error_m) > kLogStepM ||
         std::abs(a.lateral_error_m - b.lateral_error_m) > kLogStepM || std::abs(a.tilt_rad - b.tilt_rad) > kLogTurnRad;
}

}  // namespace

CellConfig CellConfig::from(runtime::ConfigMap& m) {
  CellConfig c;
  c.world_id = m.text("world_id", c.world_id, 32);
  c.models_dir = m.text("models_dir", "", 4096);
  c.arm_id = static_cast<uint32_t>(m.integer("arm_id", c.arm_id, 0, 15));
  c.hand_id = static_cast<uint32_t>(m.integer("hand_id", c.hand_id, 0, 1));
  const auto base =
      m.triple("arm_base", {c.world_p_arm_base_m.x(), c.world_p_arm_base_m.y(), c.world_p_arm_base_m.z()}, -10, 10);
  c.world_p_arm_base_m = Eigen::Vector3d(base[0], base[1], base[2]);
  const double x = m.number("block_x_m", 0.0, -10, 10), y = m.number("block_y_m", 0.0, -10, 10);
  const double yaw = m.number("block_yaw_rad", 0.0, -M_PI, M_PI);
  c.world_T_block_believed = Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  c.seed = static_cast<uint64_t>(m.integer("seed", 1, 0, INT64_MAX));
  c.errors.hole_m = m.number("hole_error_m", c.errors.hole_m, 0.0, 0.02);
  c.errors.grasp_offset_m = m.number("grasp_offset_error_m", c.errors.grasp_offset_m, 0.0, 0.02);
  c.errors.grasp_angle_rad =
      m.number("grasp_angle_error_deg", c.errors.grasp_angle_rad * 180 / M_PI, 0.0, 20.0) * M_PI / 180;
  c.grasp_depth_m = m.number("grasp_depth_m", c.grasp_depth_m, 0.0, 0.3);
  c.rate_hz = m.number("rate_hz", c.rate_hz, 1.0, 1000.0);
  return c;
}

CellNode::CellNode(CellConfig config)
    : config_(std::move(config)),
      models_(PegInHoleModels::load(config_.models_dir.empty() ? runtime::models_dir() : config_.models_dir)),
      scenario_(draw_scenario(config_.seed, config_.errors)),
      // The hole's error is where the block truly stands against where the task model has it.
      world_T_block_(Eigen::Translation3d(scenario_.hole_shift_m.x(), scenario_.hole_shift_m.y(), 0.0) *
                     config_.world_T_block_believed),
      world_T_base_(Eigen::Translation3d(config_.world_p_arm_base_m)),
      hand_(config_.hand_id == 0 ? robot::HandModel::right() : robot::HandModel::left()),
      physics_(models_, world_T_block_, config_.physics),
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
  objects_[1].world_T_object = bridge::to_idl(world_T_block_);
  objects_[0].in_view = objects_[1].in_view = true;
  truth_.objects._buffer = objects_;
  truth_.objects._length = truth_.objects._maximum = 2;
  truth_.objects._release = false;
  idl::copy_bounded(placement_sample_.world_id, config_.world_id);
  idl::copy_bounded(placement_sample_.header.frame_id, objects_[1].object_id);
}

void CellNode::configure(runtime::Context& ctx) {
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
      config_.world_id, config_.arm_id, config_.hand_id, config_.seed, scenario_.describe());
}

std::chrono::nanoseconds CellNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(1e9 / config_.rate_hz)));
}

void CellNode::on_arm_state(const mitori_control_ArmState& s) {
  if (s.arm_id != config_.arm_id) return;
  const auto now = runtime::RejectionLog::Clock::now();
  const std::lock_guard lock(mutex_);
  if (const auto why = bridge::pose_problem(s.base_T_tcp)) {
    rejections_.report(*log_, "arm_state", "tool pose: " + *why, now);
    return;
  }
  mesh::SampleInfo info{};
  if (hand_states_->take_latest_into(hand_sample_, info, &hand_sample_)) have_hand_ = true;
  const Eigen::Isometry3d world_T_tcp = world_T_base_ * bridge::from_idl(s.base_T_tcp);
  if (!grasped_once_) {
    physics_.grasp(world_T_tcp, robot::nominal_tcp_T_object(config_.grasp_depth_m) * scenario_.grasp_error());
    grasped_once_ = true;
    last_stamp_ns_ = s.stamp.stamp_ns;
    log_->info("the peg is in the fingers");
  }
  const double dt_s = static_cast<double>(s.stamp.stamp_ns - last_stamp_ns_) * 1e-9;
  if (dt_s <= 0) return;  // a repeated or older state: the physics has been there
  last_stamp_ns_ = s.stamp.stamp_ns;
  if (have_hand_ && hand_sample_.mode == mitori_control_HAND_RELEASE && physics_.grasped()) {
    physics_.release();
    log_->info("the hand let go of the peg");
  }
  // A long silence (the arm restarted) is not a fast move: the hand is taken to have jumped.
  const PhysicsStep& step = physics_.step(world_T_tcp, std::min(dt_s, 0.02));
  ++steps_;
  if (physics_.grasped()) peak_force_n_ = std::max(peak_force_n_, step.peak_contact_force_n);
  placement_ = placement(models_.geometry, world_T_block_.inverse() * step.world_T_peg);
  if (have_hand_) {
    for (size_t i = 0; i < hand_.fingers.size(); ++i)
      for (size_t j = 0; j < robot::kFingerJoints; ++j) fingers_[i][j] = hand_sample_.fingers[i].joint_position_rad[j];
    // The sensors feel the peg pushing on the fingers.
    publish_touch(robot::share_among_fingertips(hand_, fingers_, -step.grasp_wrench_hand));
  }
  // Logged and published when it reaches or leaves the bottom, and at most once a second while
  // it moves.
  const bool changed = !logged_any_ || placement_.at_bottom != logged_.at_bottom;
  if (changed || (steps_ - logged_step_ >= kLogEverySteps && moved(placement_, logged_))) {
    log_->info("{}{}", placement_.describe(), placement_.at_bottom ? " (at the bottom)" : "");
    publish_placement(false);
    logged_ = placement_;
    logged_step_ = steps_;
    logged_any_ = true;
  }
}

void CellNode::publish_touch(const std::vector<spatial::Wrench>& fingertips) {
  touch_.stamp.stamp_ns = dds_time();
  ++touch_.stamp.seq;
  for (size_t i = 0; i < hand_.fingers.size(); ++i) {
    touch_.fingertip_wrench[i] = bridge::to_idl(fingertips[i]);
    touch_.in_contact[i] = physics_.grasped();
  }
  if (auto st = touch_writer_->write(touch_); !st && write_failures_++ == 0)
    log_->warn("hand_contact write failed: {}", st.message());
}

void CellNode::publish_placement(bool ended) {
  auto& p = placement_sample_;
  p.header.stamp_ns = dds_time();
  ++p.header.seq;
  p.grasped = grasped_once_;
  p.held = physics_.grasped();
  p.at_bottom = grasped_once_ && placement_.at_bottom;
  p.height_above_bottom_m = placement_.depth_error_m;
  p.off_axis_m = placement_.lateral_error_m;
  p.tilt_rad = placement_.tilt_rad;
  p.peak_contact_force_n = peak_force_n_;
  p.ended = ended;
  if (auto st = placement_writer_->write(p); !st && write_failures_++ == 0)
    log_->warn("peg_placement write failed: {}", st.message());
}

void CellNode::tick(std::chrono::steady_clock::time_point) {
  const std::lock_guard lock(mutex_);
  truth_.header.stamp_ns = dds_time();
  ++truth_.header.seq;
  objects_[0].world_T_object = bridge::to_idl(physics_.world_T_peg());
  objects_[0].grasped = physics_.grasped();
  if (auto st = truth_writer_->write(truth_); !st && write_failures_++ == 0)
    log_->warn("truth write failed: {}", st.message());
}

std::string CellNode::summary() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "; peak contact force while held %.1f N; %llu physics steps", peak_force_n_,
                static_cast<unsigned long long>(steps_));
  return (grasped_once_ ? placement_.describe() + (placement_.at_bottom ? " (at the bottom)" : " (not at the bottom)")
                        : std::string("no arm_state yet, the peg not grasped")) +
         buf;
}

void CellNode::deactivate() {
  const std::lock_guard lock(mutex_);
  log_->info("final: {}", summary());
  publish_placement(true);
}

runtime::ServiceHealth CellNode::health() const {
  const std::lock_guard lock(mutex_);
  std::string detail = summary();
  if (rejections_.count() > 0) detail += "; " + std::to_string(rejections_.count()) + " arm states rejected";
  return {write_failures_ > 0 || !grasped_once_, detail};
}

}  // namespace mitori::world
