#include "task_recognition_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mitori/contact/transitions.hpp"
#include "mitori/bridge/geometry.hpp"
#include "mitori/runtime/data_files.hpp"
#include "mitori/task_recognition/pose_correction.hpp"
#include "mitori/task_recognition/task_model.hpp"
#include "mitori/bridge/task.hpp"

namespace mitori::task_recognition {

namespace {

constexpr auto kPairTimeout = std::chrono::seconds(2);
constexpr size_t kMaxPending = 64;
constexpr size_t kMaxRmsHistory = 1000;

std::string text(const Eigen::Vector3d& v) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return buf;
}

std::string text(const contact::DofCounts& d) {
  return std::to_string(d.maintaining) + "/" + std::to_string(d.detaching) + "/" + std::to_string(d.constraining);
}

}  // namespace

TaskRecognitionConfig TaskRecognitionConfig::from(runtime::ConfigMap& m) {
  TaskRecognitionConfig c;
  c.models_dir = m.text("models_dir", "", 4096);
  c.grasped_object = m.text("grasped_object", c.grasped_object, 32);
  c.environment_object = m.text("environment_object", c.environment_object, 32);
  c.contact_tolerance_m = m.number("contact_tolerance_m", c.contact_tolerance_m, 1e-5, 0.05);
  auto& f = c.filter;
  f.min_frames = static_cast<int>(m.integer("min_frames", f.min_frames, 1, 1000));
  f.window = static_cast<int>(m.integer("window", f.window, 1, 1000));
  f.override_frames = static_cast<int>(m.integer("override_frames", f.override_frames, 0, 10000));
  f.override_window = static_cast<int>(m.integer("override_window", f.override_window, 1, 10000));
  f.excursion_frames = static_cast<int>(m.integer("excursion_frames", f.excursion_frames, 0, 100000));
  if (const auto why = f.problem(); !why.empty()) throw runtime::ConfigError(m.source() + ": " + why);
  c.task_id = m.text("task_id", c.task_id, 32);
  c.end_after_idle_s = m.number("end_after_idle_s", c.end_after_idle_s, 0.0, 3600.0);
  if (c.grasped_object == c.environment_object)
    throw runtime::ConfigError(m.source() + ": grasped_object and environment_object are both '" + c.grasped_object +
                               "'");
  return c;
}

TaskRecognitionNode::Recognition::Recognition(contact::Polyhedron grasped, contact::Polyhedron environment,
                                              const RecognizerOptions& options)
    : grasped_model(std::move(grasped)),
      environment_model(std::move(environment)),
      recognizer(grasped_model, environment_model, options) {}

TaskRecognitionNode::TaskRecognitionNode(TaskRecognitionConfig config) : config_(std::move(config)) {}

void TaskRecognitionNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  pose_reader_.emplace(ctx.participant, "object_poses");
  event_reader_.emplace(ctx.participant, "demonstration_events");
  state_writer_.emplace(ctx.participant, "contact_state");
  model_writer_.emplace(ctx.participant, "task_model");
  ctx.dispatcher.on_data<mitori_perception_ObjectPose>(*pose_reader_, [this](const auto& p, const auto&) {
    const std::lock_guard lock(mutex_);
    on_pose(p);
  });
  ctx.dispatcher.on_data<mitori_sim_DemonstrationEvent>(*event_reader_, [this](const auto& e, const auto&) {
    const std::lock_guard lock(mutex_);
    on_event(e);
  });
  {
    const std::lock_guard lock(mutex_);
    ensure_models();
  }
  ctx.log.info("recognising {} against {} (tolerance {:.1f} mm, states after {} frames, impossible after {})",
               config_.grasped_object, config_.environment_object, config_.contact_tolerance_m * 1e3,
               config_.filter.min_frames, config_.filter.override_frames);
}

bool TaskRecognitionNode::ensure_models() {
  return recognition_ ||
         model_setup_.attempt(
             [&] {
               RecognizerOptions options;
               options.contact_tolerance_m = config_.contact_tolerance_m;
               options.filter = config_.filter;
               recognition_.emplace(
                   contact::Polyhedron::load(runtime::model_file(config_.models_dir, config_.grasped_object)),
                   contact::Polyhedron::load(runtime::model_file(config_.models_dir, config_.environment_object)),
                   options);
             },
             *log_, Clock::now());
}

size_t TaskRecognitionNode::state_count() const { return recognition_ ? recognition_->recognizer.states().size() : 0; }

void TaskRecognitionNode::reject(const std::string& why) {
  rejections_.report(*log_, "object pose", why, Clock::now());
}

void TaskRecognitionNode::on_pose(const mitori_perception_ObjectPose& p) {
  const std::string id = p.object_id;
  const bool grasped = id == config_.grasped_object;
  if (!grasped && id != config_.environment_object) return reject("unknown object id '" + id + "'");
  if (const auto why = bridge::pose_problem(p.world_T_object))
    return reject(id + " seq " + std::to_string(p.header.seq) + " has " + *why);
  if (!std::isfinite(p.fit_error_m) || p.fit_error_m < 0)
    return reject(id + " seq " + std::to_string(p.header.seq) + " has fit error " + std::to_string(p.fit_error_m));
  if (!ensure_models()) return reject("no model: " + model_setup_.problem());

  const auto now = Clock::now();
  std::erase_if(pending_, [&](const auto& e) { return now - e.second.arrived > kPairTimeout; });
  auto [it, inserted] = pending_.try_emplace(p.header.seq);
  if (inserted) it->second.arrived = now;
  (grasped ? it->second.grasped : it->second.environment) = bridge::from_idl(p.world_T_object);
  it->second.stamp_ns = p.header.stamp_ns;
  if (it->second.grasped && it->second.environment) {
    const uint64_t seq = it->first;
    const PendingPair pair = it->second;
    pending_.erase(pending_.begin(), std::next(it));  // older frames will never complete
    on_pair(seq, pair);
  } else if (pending_.size() > kMaxPending) {
    pending_.erase(pending_.begin());
  }
}

void TaskRecognitionNode::on_pair(uint64_t seq, const PendingPair& pair) {
  ++pairs_;
  world_T_environment_ = *pair.environment;
  last_pair_ = Clock::now();
  try {
    recent_stamps_.emplace_back(seq, pair.stamp_ns);
    if (recent_stamps_.size() > kMaxPending) recent_stamps_.pop_front();
    const auto frame = recognition_->recognizer.add(*pair.grasped, *pair.environment, seq);
    if (!frame.measured.contacts.empty()) {
      rms_before_m_.push_back(frame.correction.rms_before_m);
      if (rms_before_m_.size() > kMaxRmsHistory) rms_before_m_.pop_front();
    }
    for (size_t i = 0; i < frame.new_states.size(); ++i) on_new_state(frame.new_states[i], frame.new_states_began[i]);
  } catch (const std::exception& e) {
    ++failures_;
    log_->warn("frame seq {}: {}", seq, e.what());
  }
}

void TaskRecognitionNode::on_new_state(const AcceptedState& state, uint64_t began_seq) {
  const auto stamp =
      std::find_if(recent_stamps_.begin(), recent_stamps_.end(), [&](const auto& r) { return r.first == began_seq; });
  const int64_t began_stamp_ns = stamp != recent_stamps_.end() ? stamp->second : recent_stamps_.back().second;
  model_current_ = false;
  const auto analysis = contact::analyze_relation(state.relation);
  const size_t index = state_count() - 1;
  log_->info("state {} from frame seq {}: {} contacts{}{}, translation m/d/c {}, rotation {}, motion {}", index,
             began_seq, state.relation.contacts.size(), analysis.singular ? ", singular" : "",
             state.implied ? ", implied (not seen: the common contacts of its neighbours)" : "",
             text(analysis.dofs.translation), text(analysis.dofs.rotation), text(analysis.dofs.motion));

  mitori_task_ContactState msg{};
  idl::copy_bounded(msg.grasped_object_id, config_.grasped_object);
  idl::copy_bounded(msg.environment_object_id, config_.environment_object);
  msg.header.stamp_ns = began_stamp_ns;
  msg.header.seq = began_seq;
  idl::copy_bounded(msg.header.frame_id, config_.environment_object);  // the recognizer's frame
  msg.state_index = static_cast<uint32_t>(index);
  bridge::AnalysisStorage storage;
  if (!bridge::to_idl(state.relation, analysis, storage, msg.analysis))
    log_->warn("state {}: only the first {} of {} contacts published", index, storage.elements.size(),
               state.relation.contacts.size());
  if (auto st = state_writer_->write(msg); !st) {
    ++failures_;
    log_->warn("contact_state write failed: {}", st.message());
  } else {
    ++states_published_;
  }
}

void TaskRecognitionNode::publish_model(const std::string& why) {
  if (state_count() < 2) {  // would replace a latched model with one that has no transition
    log_->warn("{} with {} contact state(s): no task model", why, state_count());
    return;
  }
  const TaskModel model = recognition_->recognizer.model();
  mitori_task_TaskModel msg{};
  idl::copy_bounded(msg.task_id, config_.task_id);
  idl::copy_bounded(msg.grasped_object_id, config_.grasped_object);
  idl::copy_bounded(msg.environment_object_id, config_.environment_object);
  msg.header.stamp_ns = dds_time();
  msg.header.seq = models_published_ + 1;
  idl::copy_bounded(msg.header.frame_id, config_.environment_object);  // the recognizer's frame
  bridge::TaskModelStorage storage;
  if (!bridge::to_idl(model, storage, msg)) log_->warn("task model truncated to the IDL bounds");
  msg.world_T_environment = bridge::to_idl(world_T_environment_);
  log_->info("{}: task model {} with {} states", why, config_.task_id, model.states.size());
  for (const auto& t : model.transitions) {
    const auto& p = t.plan;
    log_->info("  {} -> {}: {}, direction {}{}", t.from_state, t.to_state, contact::to_string(p.sub_skill),
               text(p.direction),
               p.rotation_axis.isZero() ? "" : ", axis " + text(p.rotation_axis) + " through " + text(p.axis_point_m));
  }
  if (auto st = model_writer_->write(msg); !st) {
    ++failures_;
    log_->warn("task_model write failed: {}", st.message());
    return;
  }
  ++models_published_;
  model_current_ = true;
}

void TaskRecognitionNode::reset() {
  if (recognition_) recognition_->recognizer.reset();
  recent_stamps_.clear();
  pending_.clear();
  last_pair_.reset();
  model_current_ = false;
}

void TaskRecognitionNode::on_event(const mitori_sim_DemonstrationEvent& e) {
  if (e.kind == mitori_sim_DEMONSTRATION_STARTED) {
    log_->info("demonstration {} started: {} earlier state(s) dropped", e.demonstration_id, state_count());
    reset();
  } else if (e.kind == mitori_sim_DEMONSTRATION_ENDED) {
    publish_model(std::string("demonstration ") + e.demonstration_id + " ended");
  }
}

void TaskRecognitionNode::tick(Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  ensure_models();  // a fixed model file is picked up without waiting for a pose
  if (config_.end_after_idle_s <= 0 || model_current_ || !last_pair_ || state_count() < 2) return;
  if (std::chrono::duration<double>(now - *last_pair_).count() < config_.end_after_idle_s) return;
  char why[64];
  std::snprintf(why, sizeof why, "no object poses for %.1f s", config_.end_after_idle_s);
  publish_model(why);
  model_current_ = true;  // also when it failed: once per idle spell, not every tick
}

runtime::ServiceHealth TaskRecognitionNode::health() const {
  const std::lock_guard lock(mutex_);
  std::string rms = "no contacts yet";
  if (!rms_before_m_.empty()) {
    std::vector<double> sorted(rms_before_m_.begin(), rms_before_m_.end());
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    char buf[96];
    std::snprintf(buf, sizeof buf, "correction rms %.2f mm last, %.2f mm median", rms_before_m_.back() * 1e3,
                  sorted[sorted.size() / 2] * 1e3);
    rms = buf;
  }
  // The model problem first (the detail is bounded), and named once.
  const std::string no_model = "no model: " + model_setup_.problem();
  std::string detail = model_setup_.problem().empty() ? "" : no_model + "; ";
  const std::string last = rejections_.last() == no_model ? "no model" : rejections_.last();
  const auto rejected = rejections_.count();
  detail += std::to_string(pairs_) + " pose pairs, " + std::to_string(state_count()) + " states, " +
            std::to_string(rejected) + " rejected" + (rejected > 0 ? " (last: " + last + ")" : "") + ", " + rms + ", " +
            std::to_string(models_published_) + " task models published";
  if (failures_ > 0) detail += ", " + std::to_string(failures_) + " failures";
  return {rejected > 0 || failures_ > 0 || !model_setup_.problem().empty(), detail};
}

}  // namespace mitori::task_recognition
