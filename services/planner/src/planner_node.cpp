#include "planner_node.hpp"

#include <cstdio>
#include <stdexcept>

#include "mitori/bridge/skill.hpp"
#include "mitori/bridge/task.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/planner/task_input.hpp"
#include "mitori/runtime/logging.hpp"

namespace mitori::planner {

PlannerConfig PlannerConfig::from(runtime::ConfigMap& m) {
  PlannerConfig c;
  auto& s = c.session;
  s.task_id = m.text("task_id", s.task_id, 32);
  auto& o = s.options;
  o.press_force_n = m.number("press_force_n", o.press_force_n, 0.1, 99.0);
  o.drop_press_force_n = m.number("drop_press_force_n", o.drop_press_force_n, 0.1, 99.0);
  o.speed_m_s = m.number("speed_m_s", o.speed_m_s, 0.0001, 0.1);
  o.turn_speed_rad_s = m.number("turn_speed_rad_s", o.turn_speed_rad_s, 0.001, 1.0);
  o.end_torque_fraction = m.number("end_torque_fraction", o.end_torque_fraction, 0.01, 0.99);
  o.end_force_n = m.number("end_force_n", o.end_force_n, 0.1, 99.0);
  o.end_drag_fraction = m.number("end_drag_fraction", o.end_drag_fraction, 0.01, 0.99);
  o.timeout_s = m.number("timeout_s", o.timeout_s, 0.1, 3600.0);
  o.min_move_m = m.number("min_move_m", o.min_move_m, 0.0, 0.1);
  s.approach_m = m.number("approach_m", s.approach_m, 0.001, 0.2);
  s.approach_speed_m_s = m.number("approach_speed_m_s", s.approach_speed_m_s, 0.001, 0.1);
  s.approach_timeout_s = m.number("approach_timeout_s", s.approach_timeout_s, 0.1, 3600.0);
  s.status_grace_s = m.number("status_grace_s", s.status_grace_s, 0.1, 600.0);
  return c;
}

PlannerNode::PlannerNode(PlannerConfig config) : session_(std::move(config.session)) {}

void PlannerNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  models_.emplace(ctx.participant, "task_model");
  statuses_.emplace(ctx.participant, "skill_status");
  plan_writer_.emplace(ctx.participant, "skill_plan");
  commands_.emplace(ctx.participant, "skill_command");
  outcome_writer_.emplace(ctx.participant, "plan_outcome");
  ctx.dispatcher.on_data<mitori_task_TaskModel>(*models_, [this](const mitori_task_TaskModel& m, const auto&) {
    ModelInput in{m.task_id, m.header.seq, bridge::from_idl(m), static_cast<uint64_t>(dds_time())};
    const std::lock_guard lock(mutex_);
    SessionInputs inputs;
    inputs.model = &in;
    inputs.executor_ready = executor_ready_;
    frame_id_ = m.environment_object_id;
    act(session_.step(inputs, Clock::now()), frame_id_);
  });
  ctx.dispatcher.on_data<mitori_skill_SubSkillStatus>(*statuses_, [this](const auto& s, const auto&) {
    skill::Status status;
    if (const auto why = bridge::from_idl(s, status)) {
      log_->warn("skill_status of command {} ignored: {}", s.command_id, *why);
      return;
    }
    const std::lock_guard lock(mutex_);
    SessionInputs inputs;
    inputs.status = &status;
    inputs.executor_ready = executor_ready_;
    act(session_.step(inputs, Clock::now()), frame_id_);
  });
  const auto& c = session_.config();
  ctx.log.info(
      "planning {}: press {:.1f} N, {:.1f} mm/s, ends at {:.1f} N counter-force; start {:.0f} mm short of "
      "the first contact, reached at {:.0f} mm/s",
      c.task_id.empty() ? std::string("the first task model") : "task " + c.task_id, c.options.press_force_n,
      c.options.speed_m_s * 1e3, c.options.end_force_n, c.approach_m * 1e3, c.approach_speed_m_s * 1e3);
}

void PlannerNode::act(const SessionOutputs& out, const std::string& frame_id) {
  if (out.plan_ready) {
    const auto& steps = session_.steps();
    sent_.assign(steps.size(), {});
    for (size_t i = 0; i < steps.size(); ++i) {
      auto& c = sent_[i];
      c.command_id = session_.command_id(i);
      idl::copy_bounded(c.task_id, session_.task_id());
      idl::copy_bounded(c.header.frame_id, frame_id);
      c.header.seq = i + 1;
      bridge::to_idl(steps[i], c);
    }
  }
  runtime::log_notes(*log_, out.notes);
  if (out.plan_ready) {
    mitori_skill_SkillPlan plan{};
    idl::copy_bounded(plan.task_id, session_.task_id());
    plan.header.stamp_ns = dds_time();
    plan.header.seq = 1;
    idl::copy_bounded(plan.header.frame_id, frame_id);
    idl::borrow_sequence(plan.steps, std::span<mitori_skill_SubSkillCommand>(sent_));
    if (auto st = plan_writer_->write(plan); !st) log_->warn("skill_plan write failed: {}", st.message());
  }
  if (out.finished) publish_outcome();
  if (out.send) {
    auto& c = sent_[*out.send];
    c.header.stamp_ns = dds_time();
    if (auto st = commands_->write(c); !st) {
      log_->error("skill_command write failed: {}", st.message());
      return;
    }
    log_->info("sub-skill {}/{} sent (command {})", *out.send + 1, sent_.size(), c.command_id);
  }
}

void PlannerNode::publish_outcome() {
  constexpr std::string_view kPrefix = "plan finished: ";
  const auto& steps = session_.steps();
  const size_t current = session_.current();
  mitori_skill_PlanOutcome o{};
  idl::copy_bounded(o.task_id, session_.task_id());
  o.header.stamp_ns = dds_time();
  o.header.seq = 1;
  o.succeeded = session_.stage() == Stage::kSucceeded;
  o.step_count = static_cast<uint32_t>(steps.size());
  // Steps run one after the other: the ones before the current have succeeded.
  o.steps_succeeded = static_cast<uint32_t>(o.succeeded ? steps.size() : current);
  o.has_failed_step = !o.succeeded && current < steps.size();
  if (o.has_failed_step) {
    o.failed_step = static_cast<uint32_t>(current);
    o.failed_kind = bridge::to_idl(steps[current].kind);
  }
  o.duration_s = session_.running_s(Clock::now());
  const std::string& outcome = session_.outcome();
  idl::copy_bounded(o.reason, outcome.starts_with(kPrefix) ? std::string_view(outcome).substr(kPrefix.size())
                                                           : std::string_view(outcome));
  if (auto st = outcome_writer_->write(o); !st) log_->warn("plan_outcome write failed: {}", st.message());
}

void PlannerNode::tick(std::chrono::steady_clock::time_point now) {
  const std::lock_guard lock(mutex_);
  // Ready a moment after the executor is seen: discovery has settled by then, so whatever was
  // on the mesh before the two of them (a recorder, say) has matched the commands and the
  // executor's statuses and misses neither the first command nor the first status.
  constexpr auto kDiscoverySettle = std::chrono::seconds(1);
  if (commands_->matched_readers() == 0 || statuses_->matched_writers() == 0)
    executor_seen_.reset();
  else if (!executor_seen_)
    executor_seen_ = now;
  executor_ready_ = executor_seen_ && now - *executor_seen_ >= kDiscoverySettle;
  SessionInputs inputs;
  inputs.executor_ready = executor_ready_;
  act(session_.step(inputs, now), frame_id_);
}

runtime::ServiceHealth PlannerNode::health() const {
  const std::lock_guard lock(mutex_);
  return {session_.stage() == Stage::kFailed, session_.outcome()};
}

}  // namespace mitori::planner
