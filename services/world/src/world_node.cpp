#include "world_node.hpp"

#include <cmath>

#include "mitori/bridge/geometry.hpp"
#include "mitori/cell/geometry.hpp"
#include "mitori/runtime/data_files.hpp"

namespace mitori::world {

namespace {

mitori_sim_DemonstrationPhase to_idl(Phase p) {
  switch (p) {
    case Phase::kApproach: return mitori_sim_PHASE_APPROACH;
    case Phase::kPutDown: return mitori_sim_PHASE_PUT_DOWN;
    case Phase::kSlide: return mitori_sim_PHASE_SLIDE;
    case Phase::kTurn: return mitori_sim_PHASE_TURN;
    case Phase::kInsert: return mitori_sim_PHASE_INSERT;
    case Phase::kPush: return mitori_sim_PHASE_PUSH;
    case Phase::kRelease: return mitori_sim_PHASE_RELEASE;
  }
  return mitori_sim_PHASE_WAITING;
}

}  // namespace

WorldConfig WorldConfig::from(runtime::ConfigMap& m) {
  WorldConfig c;
  c.world_id = m.text("world_id", c.world_id, 32);
  c.parts_dir = runtime::read_parts(m);
  c.seed = static_cast<uint64_t>(m.integer("seed", 1, 0, INT64_MAX));
  c.rate_hz = m.number("rate_hz", c.rate_hz, 1.0, 1000.0);
  c.wait_for_observers_s = m.number("wait_for_observers_s", c.wait_for_observers_s, 0.0, 600.0);
  c.empty_scene_s = m.number("empty_scene_s", c.empty_scene_s, 0.0, 60.0);
  c.lead_in_s = m.number("lead_in_s", c.lead_in_s, 0.0, 60.0);
  c.time_scale = m.number("time_scale", c.time_scale, 0.01, 100.0);
  c.show_hand = m.flag("show_hand", c.show_hand);
  // The holed block stands where the cell file puts the environment object.
  const cell::CellGeometry geometry =
      cell::load_cell_geometry(cell::configured_file(m.text("cell", "", 4096), m.source(), cell::kCellFile));
  c.demonstration.block_position_m = geometry.world_p_environment_m;
  c.demonstration.block_yaw_rad = geometry.environment_yaw_rad;
  c.demonstration.tremor_peak_m = m.number("tremor_peak_m", c.demonstration.tremor_peak_m, 0.0, 0.005);
  c.demonstration.timing_variation = m.number("timing_variation", c.demonstration.timing_variation, 0.0, 0.5);
  try {
    c.demonstration.way = parse_way(m.text("way", std::string(to_string(c.demonstration.way)), 16));
  } catch (const std::invalid_argument& e) {
    throw runtime::ConfigError(m.source() + ": way: " + e.what());
  }
  if (const auto why = c.demonstration.problem(); !why.empty()) throw runtime::ConfigError(m.source() + ": " + why);
  return c;
}

WorldNode::WorldNode(WorldConfig config)
    : config_(std::move(config)),
      models_(PegInHoleModels::load(config_.parts_dir)),
      demonstration_(config_.demonstration, config_.seed, models_.geometry) {
  idl::copy_bounded(truth_.world_id, config_.world_id);
  idl::copy_bounded(truth_.header.frame_id, "world");
  truth_.seed = config_.seed;
  idl::copy_bounded(objects_[0].object_id, "peg");
  idl::copy_bounded(objects_[1].object_id, "holed_block");
  truth_.objects._buffer = objects_;
  truth_.objects._length = 2;
  truth_.objects._maximum = 2;
  truth_.objects._release = false;
}

void WorldNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  truth_writer_.emplace(ctx.participant, "world_truth");
  event_writer_.emplace(ctx.participant, "demonstration_events");
  if (config_.wait_for_observers_s > 0) discovery_.emplace(ctx.participant);
  ctx.log.info(
      "demonstration seed {} ({} way): {:.1f} s after {:.1f} s of empty table and {:.1f} s of the block alone, "
      "truth at {} Hz (time x{})",
      config_.seed, to_string(config_.demonstration.way), demonstration_.duration_s(), config_.empty_scene_s,
      config_.lead_in_s, config_.rate_hz, config_.time_scale);
}

void WorldNode::activate() { activated_ = std::chrono::steady_clock::now(); }

// Perception learns the empty table from the first frames it gets: a timeline that ran before
// the camera rendered it and perception read it (services come up slowly under load) would put
// the block into that background, and nothing would ever be recognised.
bool WorldNode::observed(std::chrono::steady_clock::time_point now) {
  if (started_) return true;
  bool watched = event_writer_->matched_readers() > 0;
  if (watched && discovery_) {
    discovery_->update();
    // Perception is the reader of depth_frames that also writes object_poses: a recorder or an
    // `echo` reading the frames first is no one learning the empty table.
    bool camera = false, frame_reader = false;
    for (const auto& e : discovery_->endpoints("depth_frames"))
      (e.side == mesh::Side::kWriter ? camera : frame_reader) = true;
    watched = camera && frame_reader && !discovery_->writers("object_poses").empty();
  }
  const double waited = std::chrono::duration<double>(now - activated_).count();
  if (!watched && waited < config_.wait_for_observers_s) return false;
  started_ = now;
  discovery_.reset();
  if (watched)
    log_->info(
        "observed after {:.1f} s (a depth camera, perception and task recognition): the empty table for {:.1f} s",
        waited, config_.empty_scene_s);
  else
    log_->warn("no depth camera, perception or task recognition after {:.1f} s: starting unobserved", waited);
  return true;
}

std::chrono::nanoseconds WorldNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(1e9 / config_.rate_hz)));
}

void WorldNode::publish_event(mitori_sim_DemonstrationEventKind kind) {
  mitori_sim_DemonstrationEvent e{};
  idl::copy_bounded(e.demonstration_id, config_.world_id + "-" + std::to_string(config_.seed));
  e.header.stamp_ns = dds_time();
  e.header.seq = kind == mitori_sim_DEMONSTRATION_STARTED ? 1 : 2;
  idl::copy_bounded(e.header.frame_id, "world");
  e.kind = kind;
  if (auto st = event_writer_->write(e); !st)
    log_->warn("demonstration event write failed: {}", st.message());
  else
    log_->info("demonstration {}", kind == mitori_sim_DEMONSTRATION_STARTED ? "started" : "ended");
}

void WorldNode::tick(std::chrono::steady_clock::time_point now) {
  const double since_start =
      observed(now) ? std::chrono::duration<double>(now - *started_).count() * config_.time_scale : 0.0;
  const bool empty_table = since_start < config_.empty_scene_s;
  const double t = since_start - config_.empty_scene_s - config_.lead_in_s;
  const Sample s = demonstration_.at(std::max(0.0, t));
  const bool waiting = t < 0.0;
  const bool done = t > demonstration_.duration_s();
  if (!waiting && !announced_start_) {
    publish_event(mitori_sim_DEMONSTRATION_STARTED);
    announced_start_ = true;
  }
  if (done && !announced_end_) {
    publish_event(mitori_sim_DEMONSTRATION_ENDED);
    announced_end_ = true;
  }
  truth_.header.stamp_ns = dds_time();
  ++truth_.header.seq;
  truth_.demonstration_time_s = t;
  truth_.phase = waiting ? mitori_sim_PHASE_WAITING : done ? mitori_sim_PHASE_DONE : to_idl(s.phase);
  objects_[0].world_T_object = bridge::to_idl(s.world_T_peg);
  objects_[0].grasped = s.grasped && !waiting;
  objects_[0].in_view = !waiting;
  objects_[1].world_T_object = bridge::to_idl(s.world_T_block);
  objects_[1].grasped = false;
  objects_[1].in_view = !empty_table;
  truth_.world_T_occluder = bridge::to_idl(s.hand.world_T_box);
  truth_.occluder_size_m = bridge::to_idl(s.hand.size_m);
  truth_.occluder_in_view = config_.show_hand && !waiting && !done;
  if (auto st = truth_writer_->write(truth_); !st) {
    if (write_failures_++ == 0) log_->warn("truth write failed: {}", st.message());
    return;
  }
  ++written_;
}

runtime::ServiceHealth WorldNode::health() const {
  return {write_failures_ > 0, std::to_string(written_) + " truth samples, " + std::to_string(write_failures_) +
                                   " failed; demonstration " +
                                   (announced_end_     ? "ended"
                                    : announced_start_ ? "running"
                                                       : "in lead-in")};
}

}  // namespace mitori::world
