#include "mitori/planner/session.hpp"

#include <cstdio>
#include <stdexcept>

namespace mitori::planner {

namespace {

double seconds_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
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

Session::Session(SessionConfig config) : config_(std::move(config)) {}

void Session::finish(Stage stage, std::string outcome) {
  stage_ = stage;
  outcome_ = std::move(outcome);
  out_.finished = true;
  out_.notes.push_back({stage == Stage::kSucceeded ? Note::kInfo : Note::kError, outcome_});
}

void Session::on_model(const ModelInput& m) {
  if (!config_.task_id.empty() && m.task_id != config_.task_id) return;
  if (stage_ != Stage::kWaitingForModel) {
    out_.notes.push_back(
        {Note::kInfo, "task model " + m.task_id + " (seq " + std::to_string(m.seq) + ") ignored: a plan is " +
                          (stage_ == Stage::kRunning || stage_ == Stage::kWaitingForExecutor ? "running" : "done")});
    return;
  }
  std::vector<skill::SkillCommand> steps;
  try {
    if (const auto why = model_problem(m.task)) throw std::invalid_argument(*why);
    const TaskInput input = task_input(m.task.states, m.task.transitions, config_.approach_m);
    const Plan plan = plan_task(input.states, input.transitions, config_.options);
    steps.push_back(move_to(input.start_pose, input.transitions.front().direction, config_.approach_speed_m_s,
                            config_.approach_timeout_s));
    steps.insert(steps.end(), plan.steps.begin(), plan.steps.end());
  } catch (const std::invalid_argument& e) {
    task_id_ = m.task_id;
    finish(Stage::kFailed, "task model " + m.task_id + " cannot be planned: " + e.what());
    return;
  }
  task_id_ = m.task_id;
  steps_ = std::move(steps);
  first_command_id_ = m.first_command_id;
  out_.notes.push_back({Note::kInfo, "task model " + m.task_id + ": " + std::to_string(m.task.states.size()) +
                                         " states, " + std::to_string(m.task.transitions.size()) +
                                         " transitions; plan of " + std::to_string(steps_.size()) + " sub-skills:"});
  for (size_t i = 0; i < steps_.size(); ++i)
    out_.notes.push_back({Note::kInfo, "  " + std::to_string(i + 1) + ". " + (i == 0 ? "to the start, free: " : "") +
                                           skill::describe(steps_[i])});
  out_.plan_ready = true;
  stage_ = Stage::kWaitingForExecutor;
  outcome_ = "plan of " + std::to_string(steps_.size()) + " sub-skills waiting for the executor";
}

void Session::send(size_t step, Clock::time_point now) {
  current_ = step;
  sent_at_ = now;
  out_.send = step;
  outcome_ = "running sub-skill " + std::to_string(step + 1) + " of " + std::to_string(steps_.size());
}

void Session::on_status(const skill::Status& s, Clock::time_point now) {
  if (stage_ != Stage::kRunning || s.command_id != command_id(current_)) return;
  const std::string step = std::to_string(current_ + 1) + "/" + std::to_string(steps_.size());
  switch (s.state) {
    case skill::State::kAccepted:
    case skill::State::kRunning:
      out_.notes.push_back({Note::kDebug, "sub-skill " + step + " " + skill::to_string(s.state)});
      return;
    case skill::State::kSucceeded: {
      char buf[64];
      std::snprintf(buf, sizeof buf, " succeeded in %.2f s: ", seconds_between(sent_at_, now));
      out_.notes.push_back({Note::kInfo, "sub-skill " + step + buf + s.reason});
      if (current_ + 1 < steps_.size()) {
        send(current_ + 1, now);
        return;
      }
      char done[160];
      std::snprintf(done, sizeof done, "plan finished: all %zu sub-skills succeeded in %.1f s", steps_.size(),
                    seconds_between(started_at_, now));
      finish(Stage::kSucceeded, done);
      return;
    }
    case skill::State::kFailed:
    case skill::State::kAborted:
      finish(Stage::kFailed, "plan finished: sub-skill " + step + " (" + contact::to_string(steps_[current_].kind) +
                                 ") " + skill::to_string(s.state) + ": " + s.reason);
      return;
  }
}

const SessionOutputs& Session::step(const SessionInputs& in, Clock::time_point now) {
  out_ = {};
  if (in.model) on_model(*in.model);
  if (in.status) on_status(*in.status, now);
  if (stage_ == Stage::kWaitingForExecutor) {
    // Sent only once the executor listens and answers: a command nobody reads is not lost with
    // reliable QoS, but its timeout would be.
    if (in.executor_ready) {
      started_at_ = now;
      stage_ = Stage::kRunning;
      send(0, now);
    } else if (!waiting_noted_) {
      out_.notes.push_back(
          {Note::kInfo, "waiting for the executor (a reader of skill_command and a writer of skill_status)"});
      waiting_noted_ = true;
    }
  } else if (stage_ == Stage::kRunning && !out_.send) {
    const double waited_s = seconds_between(sent_at_, now);
    if (waited_s > steps_[current_].timeout_s + config_.status_grace_s) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "plan finished: no final status for sub-skill %zu/%zu after %.1f s (its timeout %.1f s)",
                    current_ + 1, steps_.size(), waited_s, steps_[current_].timeout_s);
      finish(Stage::kFailed, buf);
    }
  }
  return out_;
}

}  // namespace mitori::planner
