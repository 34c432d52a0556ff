// The planner service without DDS: the first task model (or the one named) is planned into
// sub-skill commands, the first a free move to the plan's start; once the executor is on the
// mesh the commands go one at a time, each when the one before succeeded; a failed or aborted
// sub-skill, or one without a final status long past its timeout, ends the plan. The node
// converts what it takes and publishes what a step says; the logic and its texts are here.
// Pure: no clock (now is given).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "mitori/planner/plan.hpp"
#include "mitori/planner/task_input.hpp"
#include "mitori/session/note.hpp"
#include "mitori/skill/command.hpp"
#include "mitori/skill/status.hpp"

namespace mitori::planner {

using Clock = std::chrono::steady_clock;

struct SessionConfig {
  std::string task_id;  // the task model to plan; empty: the first one that comes
  PlannerOptions options;
  double approach_m = 0.015;         // the start: this far short of the first contact
  double approach_speed_m_s = 0.03;  // the free move to the start
  double approach_timeout_s = 30.0;
  // Past a command's own timeout by this much without a final status, the executor is gone.
  double status_grace_s = 5.0;
};

enum class Stage { kWaitingForModel, kWaitingForExecutor, kRunning, kSucceeded, kFailed };

struct ModelInput {
  std::string task_id;
  uint64_t seq = 0;
  DemonstratedTask task;
  uint64_t first_command_id = 0;  // ids of its commands count up from here (unique per run)
};

struct SessionInputs {
  const ModelInput* model = nullptr;      // a task model came
  const skill::Status* status = nullptr;  // the executor reported
  bool executor_ready = false;            // a reader of the commands and a writer of statuses are on the mesh
};

using session::Note;

struct SessionOutputs {
  bool plan_ready = false;     // publish the plan (steps()) now
  std::optional<size_t> send;  // send this step now
  bool finished = false;       // the plan ended now: stage() and outcome() say how
  session::Notes notes;        // to log
};

class Session {
 public:
  explicit Session(SessionConfig config);

  const SessionOutputs& step(const SessionInputs& in, Clock::time_point now);

  Stage stage() const { return stage_; }
  const std::string& outcome() const { return outcome_; }
  const std::string& task_id() const { return task_id_; }
  const std::vector<skill::SkillCommand>& steps() const { return steps_; }
  uint64_t command_id(size_t step) const { return first_command_id_ + step; }
  size_t current() const { return current_; }
  // Since the first command went out; zero before.
  double running_s(Clock::time_point now) const {
    return started_at_ == Clock::time_point{} ? 0.0 : std::chrono::duration<double>(now - started_at_).count();
  }
  const SessionConfig& config() const { return config_; }

 private:
  void on_model(const ModelInput& m);
  void on_status(const skill::Status& s, Clock::time_point now);
  void send(size_t step, Clock::time_point now);
  void finish(Stage stage, std::string outcome);

  SessionConfig config_;
  SessionOutputs out_;
  Stage stage_ = Stage::kWaitingForModel;
  std::string task_id_;
  std::vector<skill::SkillCommand> steps_;
  uint64_t first_command_id_ = 0;
  size_t current_ = 0;
  Clock::time_point sent_at_{}, started_at_{};
  bool waiting_noted_ = false;
  std::string outcome_ = "waiting for a task model";
};

}  // namespace mitori::planner
