#include "planner_node.hpp"

#include <cstdio>
#include <stdexcept>

#include "mitori/bridge/skill.hpp"
#include "mitori/bridge/task.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/planner/task_input.hpp"

namespace mitori::planner {

namespace {

using Clock = std::chrono::steady_clock;

const char* to_string(mitori_skill_SkillState s) {
  switch (s) {
    case mitori_skill_SKILL_ACCEPTED: return "accepted";
    case mitori_skill_SKILL_RUNNING: return "running";
    case mitori_skill_SKILL_SUCCEEDED: return "succeeded";
    case mitori_skill_SKILL_FAILED: return "failed";
    case mitori_skill_SKILL_ABORTED: return "aborted";
  }
  return "unknown";
}

// Why the model cannot be planned from, before the core sees it.
std::optional<std::string> model_problem(const DemonstratedTask& task) {
  for (size_t i = 0; i < task.states.size(); ++i)
    for (const auto& c : task.states[i].relation.contacts)
      if (const auto why = contact::element_problem(c.element)) return "state " + std::to_string(i) + ": " + *why;
  for (size_t i = 0; i < task.transitions.size(); ++i) {
    const auto& p = task.transitions[i].plan;
    if (!p.direction.allFinite() || !p.rotation_axis.allFinite() || !p.axis_point_m.allFinite())
      return "transition " + std::to_string(i) + ": a direction or axis that is not finite";
  }
  return std::nullopt;
}

}  // namespace

PlannerConfig PlannerConfig::from(runtime::ConfigMap& m) {
  PlannerConfig c;
  c.task_id = m.text("task_id", c.task_id, 32);
  auto& o = c.options;
  o.press_force_n = m.number("press_force_n", o.press_force_n, 0.1, 99.0);
  o.speed_m_s = m.number("speed_m_s", o.speed_m_s, 0.0001, 0.1);
  o.end_force_n = m.number("end_force_n", o.end_force_n, 0.1, 99.0);
  o.end_drag_fraction = m.number("end_drag_fraction", o.end_drag_fraction, 0.01, 0.99);
  o.timeout_s = m.number("timeout_s", o.timeout_s, 0.1, 3600.0);
  o.min_move_m = m.number("min_move_m", o.min_move_m, 0.0, 0.1);
  c.approach_m = m.number("approach_m", c.approach_m, 0.001, 0.2);
  c.approach_speed_m_s = m.number("approach_speed_m_s", c.approach_speed_m_s, 0.001, 0.1);
  c.approach_timeout_s = m.number("approach_timeout_s", c.approach_timeout_s, 0.1, 3600.0);
  c.status_grace_s = m.number("status_grace_s", c.status_grace_s, 0.1, 600.0);
  return c;
}

PlannerNode::PlannerNode(PlannerConfig config) : config_(std::move(config)) {}

void PlannerNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  models_.emplace(ctx.participant, "task_model");
  statuses_.emplace(ctx.participant, "skill_status");
  plan_writer_.emplace(ctx.participant, "skill_plan");
  commands_.emplace(ctx.participant, "skill_command");
  outcome_writer_.emplace(ctx.participant, "plan_outcome");
  ctx.dispatcher.on_data<mitori_task_TaskModel>(*models_, [this](const auto& m, const auto&) { on_model(m); });
  ctx.dispatcher.on_data<mitori_skill_SubSkillStatus>(*statuses_, [this](const auto& s, const auto&) { on_status(s); });
  ctx.log.info("planning {}: press {:.1f} N, {:.1f} mm/s, ends at {:.1f} N counter-force; start {:.0f} mm short of "
               "the first contact, reached at {:.0f} mm/s",
               config_.task_id.empty() ? std::string("the first task model") : "task " + config_.task_id,
               config_.options.press_force_n, config_.options.speed_m_s * 1e3, config_.options.end_force_n,
               config_.approach_m * 1e3, config_.approach_speed_m_s * 1e3);
}

void PlannerNode::on_model(const mitori_task_TaskModel& model) {
  const std::string id = model.task_id;
  const std::lock_guard lock(mutex_);
  if (!config_.task_id.empty() && id != config_.task_id) return;
  if (stage_ != Stage::kWaitingForModel) {
    log_->info("task model {} (seq {}) ignored: a plan is {}", id, model.header.seq,
               stage_ == Stage::kRunning || stage_ == Stage::kWaitingForExecutor ? "running" : "done");
    return;
  }
  const DemonstratedTask task = bridge::from_idl(model);
  std::vector<skill::SkillCommand> steps;
  try {
    if (const auto why = model_problem(task)) throw std::invalid_argument(*why);
    const TaskInput input = task_input(task.states, task.transitions, config_.approach_m);
    const Plan plan = plan_task(input.states, input.transitions, config_.options);
    steps.push_back(move_to(input.start_pose, input.transitions.front().direction, config_.approach_speed_m_s,
                            config_.approach_timeout_s));
    steps.insert(steps.end(), plan.steps.begin(), plan.steps.end());
  } catch (const std::invalid_argument& e) {
    task_id_ = id;  // plan_outcome names the task that could not be planned
    finish(Stage::kFailed, "task model " + id + " cannot be planned: " + e.what());
    return;
  }
  task_id_ = id;
  steps_ = std::move(steps);
  // Unique per planner run and increasing: the executor's statuses name them.
  const auto base = static_cast<uint64_t>(dds_time());
  sent_.assign(steps_.size(), {});
  for (size_t i = 0; i < steps_.size(); ++i) {
    auto& c = sent_[i];
    c.command_id = base + i;
    idl::copy_bounded(c.task_id, task_id_);
    idl::copy_bounded(c.header.frame_id, model.environment_object_id);
    c.header.seq = i + 1;
    bridge::to_idl(steps_[i], c);
  }
  log_->info("task model {}: {} states, {} transitions; plan of {} sub-skills:", id, model.states._length,
             model.transitions._length, steps_.size());
  for (size_t i = 0; i < steps_.size(); ++i)
    log_->info("  {}. {}", i + 1, i == 0 ? "to the start, free: " + skill::describe(steps_[i]) : skill::describe(steps_[i]));
  mitori_skill_SkillPlan plan{};
  idl::copy_bounded(plan.task_id, task_id_);
  plan.header.stamp_ns = dds_time();
  plan.header.seq = 1;
  idl::copy_bounded(plan.header.frame_id, model.environment_object_id);
  idl::borrow_sequence(plan.steps, std::span<mitori_skill_SubSkillCommand>(sent_));
  if (auto st = plan_writer_->write(plan); !st) log_->warn("skill_plan write failed: {}", st.message());
  stage_ = Stage::kWaitingForExecutor;
  outcome_ = "plan of " + std::to_string(steps_.size()) + " sub-skills waiting for the executor";
}

void PlannerNode::send(size_t step) {
  current_ = step;
  auto& c = sent_[step];
  c.header.stamp_ns = dds_time();
  sent_at_ = Clock::now();
  if (auto st = commands_->write(c); !st) {
    finish(Stage::kFailed, "skill_command write failed: " + st.message());
    return;
  }
  log_->info("sub-skill {}/{} sent (command {})", step + 1, steps_.size(), c.command_id);
  outcome_ = "running sub-skill " + std::to_string(step + 1) + " of " + std::to_string(steps_.size());
}

void PlannerNode::on_status(const mitori_skill_SubSkillStatus& s) {
  const std::lock_guard lock(mutex_);
  if (stage_ != Stage::kRunning || s.command_id != sent_[current_].command_id) return;
  const std::string reason = s.reason;
  const std::string step = std::to_string(current_ + 1) + "/" + std::to_string(steps_.size());
  switch (s.state) {
    case mitori_skill_SKILL_ACCEPTED:
    case mitori_skill_SKILL_RUNNING: log_->debug("sub-skill {} {}", step, to_string(s.state)); return;
    case mitori_skill_SKILL_SUCCEEDED: {
      const double s_elapsed = std::chrono::duration<double>(Clock::now() - sent_at_).count();
      log_->info("sub-skill {} succeeded in {:.2f} s: {}", step, s_elapsed, reason);
      if (current_ + 1 < steps_.size()) {
        send(current_ + 1);
        return;
      }
      char buf[160];
      std::snprintf(buf, sizeof buf, "plan finished: all %zu sub-skills succeeded in %.1f s", steps_.size(),
                    std::chrono::duration<double>(Clock::now() - started_at_).count());
      finish(Stage::kSucceeded, buf);
      return;
    }
    case mitori_skill_SKILL_FAILED:
    case mitori_skill_SKILL_ABORTED:
      finish(Stage::kFailed, "plan finished: sub-skill " + step + " (" + contact::to_string(steps_[current_].kind) + ") " +
                                 to_string(s.state) + ": " + reason);
      return;
  }
}

void PlannerNode::finish(Stage stage, const std::string& outcome) {
  stage_ = stage;
  outcome_ = outcome;
  (stage == Stage::kSucceeded ? log_->info("{}", outcome) : log_->error("{}", outcome));
  publish_outcome(stage, outcome);
}

void PlannerNode::publish_outcome(Stage stage, const std::string& outcome) {
  constexpr std::string_view kPrefix = "plan finished: ";
  mitori_skill_PlanOutcome o{};
  idl::copy_bounded(o.task_id, task_id_);
  o.header.stamp_ns = dds_time();
  o.header.seq = 1;
  o.succeeded = stage == Stage::kSucceeded;
  o.step_count = static_cast<uint32_t>(steps_.size());
  // Steps run one after the other: the ones before the current have succeeded.
  o.steps_succeeded = static_cast<uint32_t>(o.succeeded ? steps_.size() : current_);
  o.has_failed_step = !o.succeeded && current_ < steps_.size();
  if (o.has_failed_step) {
    o.failed_step = static_cast<uint32_t>(current_);
    o.failed_kind = bridge::to_idl(steps_[current_].kind);
  }
  if (started_at_ != Clock::time_point{}) o.duration_s = std::chrono::duration<double>(Clock::now() - started_at_).count();
  idl::copy_bounded(o.reason, outcome.starts_with(kPrefix) ? std::string_view(outcome).substr(kPrefix.size()) : outcome);
  if (auto st = outcome_writer_->write(o); !st) log_->warn("plan_outcome write failed: {}", st.message());
}

void PlannerNode::tick(std::chrono::steady_clock::time_point now) {
  const std::lock_guard lock(mutex_);
  if (stage_ == Stage::kWaitingForExecutor) {
    // Sent only once the executor listens and answers: a command nobody reads is not lost with
    // reliable QoS, but its timeout would be.
    if (commands_->matched_readers() > 0 && statuses_->matched_writers() > 0) {
      started_at_ = now;
      stage_ = Stage::kRunning;
      send(0);
    } else if (!waiting_logged_) {
      log_->info("waiting for the executor (a reader of skill_command and a writer of skill_status)");
      waiting_logged_ = true;
    }
    return;
  }
  if (stage_ != Stage::kRunning) return;
  const double waited_s = std::chrono::duration<double>(now - sent_at_).count();
  if (waited_s > steps_[current_].timeout_s + config_.status_grace_s) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "plan finished: no final status for sub-skill %zu/%zu after %.1f s (its timeout %.1f s)",
                  current_ + 1, steps_.size(), waited_s, steps_[current_].timeout_s);
    finish(Stage::kFailed, buf);
  }
}

runtime::ServiceHealth PlannerNode::health() const {
  const std::lock_guard lock(mutex_);
  return {stage_ == Stage::kFailed, outcome_};
}

}  // namespace mitori::planner
