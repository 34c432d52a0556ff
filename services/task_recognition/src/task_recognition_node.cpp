#include "task_recognition_node.hpp"

#include "mitori/bridge/geometry.hpp"
#include "mitori/bridge/task.hpp"
#include "mitori/runtime/data_files.hpp"
#include "mitori/runtime/logging.hpp"

namespace mitori::task_recognition {

TaskRecognitionConfig TaskRecognitionConfig::from(runtime::ConfigMap& m) {
  TaskRecognitionConfig c;
  auto& s = c.session;
  c.parts_dir = runtime::read_parts(m);
  s.grasped_object = m.text("grasped_object", s.grasped_object, 32);
  s.environment_object = m.text("environment_object", s.environment_object, 32);
  auto& r = s.recognizer;
  r.contact_tolerance_m = m.number("contact_tolerance_m", r.contact_tolerance_m, 1e-5, 0.05);
  auto& f = r.filter;
  f.min_frames = static_cast<int>(m.integer("min_frames", f.min_frames, 1, 1000));
  f.window = static_cast<int>(m.integer("window", f.window, 1, 1000));
  f.override_frames = static_cast<int>(m.integer("override_frames", f.override_frames, 0, 10000));
  f.override_window = static_cast<int>(m.integer("override_window", f.override_window, 1, 10000));
  f.excursion_frames = static_cast<int>(m.integer("excursion_frames", f.excursion_frames, 0, 100000));
  if (const auto why = f.problem(); !why.empty()) throw runtime::ConfigError(m.source() + ": " + why);
  s.task_id = m.text("task_id", s.task_id, 32);
  s.end_after_idle_s = m.number("end_after_idle_s", s.end_after_idle_s, 0.0, 3600.0);
  if (s.grasped_object == s.environment_object)
    throw runtime::ConfigError(m.source() + ": grasped_object and environment_object are both '" + s.grasped_object +
                               "'");
  return c;
}

TaskRecognitionNode::Recognition::Recognition(contact::Polyhedron grasped, contact::Polyhedron environment,
                                              const SessionConfig& config)
    : grasped_model(std::move(grasped)),
      environment_model(std::move(environment)),
      session(grasped_model, environment_model, config) {}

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
  const auto& s = config_.session;
  ctx.log.info("recognising {} against {} (tolerance {:.1f} mm, states after {} frames, impossible after {})",
               s.grasped_object, s.environment_object, s.recognizer.contact_tolerance_m * 1e3,
               s.recognizer.filter.min_frames, s.recognizer.filter.override_frames);
}

bool TaskRecognitionNode::ensure_models() {
  return recognition_ || model_setup_.attempt(
                             [&] {
                               const auto& s = config_.session;
                               recognition_.emplace(contact::Polyhedron::load(config_.parts_dir / "peg.off"),
                                                    contact::Polyhedron::load(config_.parts_dir / "block.off"), s);
                             },
                             *log_, Clock::now());
}

void TaskRecognitionNode::reject(const std::string& why) {
  rejections_.report(*log_, "object pose", why, Clock::now());
}

void TaskRecognitionNode::on_pose(const mitori_perception_ObjectPose& p) {
  PoseInput in;
  in.object_id = p.object_id;
  in.seq = p.header.seq;
  in.stamp_ns = p.header.stamp_ns;
  in.fit_error_m = p.fit_error_m;
  if (const auto why = bridge::pose_problem(p.world_T_object))
    return reject(in.object_id + " seq " + std::to_string(in.seq) + " has " + *why);
  in.world_T_object = bridge::from_idl(p.world_T_object);
  if (!ensure_models()) return reject("no model: " + model_setup_.problem());
  handle(recognition_->session.step({.pose = &in}, Clock::now()));
}

void TaskRecognitionNode::on_event(const mitori_sim_DemonstrationEvent& e) {
  EventInput in;
  if (e.kind == mitori_sim_DEMONSTRATION_STARTED)
    in.kind = EventInput::kStarted;
  else if (e.kind == mitori_sim_DEMONSTRATION_ENDED)
    in.kind = EventInput::kEnded;
  else
    return;
  in.demonstration_id = e.demonstration_id;
  if (recognition_) handle(recognition_->session.step({.event = &in}, Clock::now()));
}

void TaskRecognitionNode::handle(const SessionOutputs& out) {
  if (out.rejected) reject(*out.rejected);
  if (out.failed) ++failures_;
  runtime::log_notes(*log_, out.notes);
  for (const auto& s : out.states) publish_state(s);
  if (out.model) publish_model(*out.model);
}

void TaskRecognitionNode::publish_state(const NewState& state) {
  const auto& s = config_.session;
  mitori_task_ContactState msg{};
  idl::copy_bounded(msg.grasped_object_id, s.grasped_object);
  idl::copy_bounded(msg.environment_object_id, s.environment_object);
  msg.header.stamp_ns = state.began_stamp_ns;
  msg.header.seq = state.began_seq;
  idl::copy_bounded(msg.header.frame_id, s.environment_object);  // the recognizer's frame
  msg.state_index = static_cast<uint32_t>(state.index);
  bridge::AnalysisStorage storage;
  if (!bridge::to_idl(state.state.relation, state.analysis, storage, msg.analysis))
    log_->warn("state {}: only the first {} of {} contacts published", state.index, storage.elements.size(),
               state.state.relation.contacts.size());
  if (auto st = state_writer_->write(msg); !st) {
    ++failures_;
    log_->warn("contact_state write failed: {}", st.message());
  } else {
    ++states_published_;
  }
}

void TaskRecognitionNode::publish_model(const ModelOutput& model) {
  const auto& s = config_.session;
  mitori_task_TaskModel msg{};
  idl::copy_bounded(msg.task_id, s.task_id);
  idl::copy_bounded(msg.grasped_object_id, s.grasped_object);
  idl::copy_bounded(msg.environment_object_id, s.environment_object);
  msg.header.stamp_ns = dds_time();
  msg.header.seq = models_published_ + 1;
  idl::copy_bounded(msg.header.frame_id, s.environment_object);  // the recognizer's frame
  bridge::TaskModelStorage storage;
  if (!bridge::to_idl(model.model, storage, msg)) log_->warn("task model truncated to the IDL bounds");
  msg.world_T_environment = bridge::to_idl(model.world_T_environment);
  const auto st = model_writer_->write(msg);
  recognition_->session.model_written(static_cast<bool>(st));
  if (!st) {
    ++failures_;
    log_->warn("task_model write failed: {}", st.message());
    return;
  }
  ++models_published_;
}

void TaskRecognitionNode::tick(Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  // A fixed model file is picked up without waiting for a pose.
  if (ensure_models()) handle(recognition_->session.step({}, now));
}

runtime::ServiceHealth TaskRecognitionNode::health() const {
  const std::lock_guard lock(mutex_);
  // The model problem first (the detail is bounded), and named once.
  const std::string no_model = "no model: " + model_setup_.problem();
  std::string detail = model_setup_.problem().empty() ? "" : no_model + "; ";
  const std::string last = rejections_.last() == no_model ? "no model" : rejections_.last();
  const auto rejected = rejections_.count();
  const size_t pairs = recognition_ ? recognition_->session.pairs() : 0;
  const size_t states = recognition_ ? recognition_->session.state_count() : 0;
  detail += std::to_string(pairs) + " pose pairs, " + std::to_string(states) + " states, " + std::to_string(rejected) +
            " rejected" + (rejected > 0 ? " (last: " + last + ")" : "") + ", " +
            (recognition_ ? recognition_->session.correction_summary() : std::string("no contacts yet")) + ", " +
            std::to_string(models_published_) + " task models published";
  if (failures_ > 0) detail += ", " + std::to_string(failures_) + " failures";
  return {rejected > 0 || failures_ > 0 || !model_setup_.problem().empty(), detail};
}

}  // namespace mitori::task_recognition
