// The planner service (thesis chapter 5): takes the task model (task_model, latched), turns it
// into sub-skill commands with the planner's core, publishes the whole plan on skill_plan
// (latched) and sends the commands one at a time on skill_command, each only when the executor
// has reported the one before it succeeded (skill_status). The first command brings the
// grasped object from wherever the robot holds it to the plan's start, just short of the first
// contact. A failed sub-skill ends the plan: the robot does not go on from a state it is not in.
// How the plan ended goes out once on plan_outcome (latched).
#pragma once

#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mitori/idl/skill.h"
#include "mitori/idl/task.h"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/planner/plan.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::planner {

struct PlannerConfig {
  std::string task_id;                 // the task model to plan; empty: the first one that comes
  PlannerOptions options;
  double approach_m = 0.015;           // the start: this far short of the first contact
  double approach_speed_m_s = 0.03;    // the free move to the start
  double approach_timeout_s = 30.0;
  // Past a command's own timeout by this much without a final status, the executor is gone.
  double status_grace_s = 5.0;

  static PlannerConfig from(runtime::ConfigMap& map);
};

class PlannerNode final : public runtime::Service {
 public:
  explicit PlannerNode(PlannerConfig config);

  void configure(runtime::Context& ctx) override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override { return std::chrono::milliseconds(20); }
  runtime::ServiceHealth health() const override;

 private:
  enum class Stage { kWaitingForModel, kWaitingForExecutor, kRunning, kSucceeded, kFailed };

  void on_model(const mitori_task_TaskModel& model);
  void on_status(const mitori_skill_SubSkillStatus& status);
  void send(size_t step);
  void finish(Stage stage, const std::string& outcome);
  void publish_outcome(Stage stage, const std::string& outcome);  // on plan_outcome, latched

  PlannerConfig config_;
  std::optional<mesh::Reader<mitori_task_TaskModel>> models_;
  std::optional<mesh::Reader<mitori_skill_SubSkillStatus>> statuses_;
  std::optional<mesh::Writer<mitori_skill_SkillPlan>> plan_writer_;
  std::optional<mesh::Writer<mitori_skill_SubSkillCommand>> commands_;
  std::optional<mesh::Writer<mitori_skill_PlanOutcome>> outcome_writer_;
  spdlog::logger* log_ = nullptr;

  mutable std::mutex mutex_;  // the dispatcher's handlers and the tick
  Stage stage_ = Stage::kWaitingForModel;
  std::string task_id_;
  std::vector<skill::SkillCommand> steps_;
  std::vector<mitori_skill_SubSkillCommand> sent_;  // the steps as sent (skill_plan borrows them)
  size_t current_ = 0;
  std::chrono::steady_clock::time_point sent_at_{}, started_at_{};
  bool waiting_logged_ = false;
  std::string outcome_ = "waiting for a task model";
};

}  // namespace mitori::planner
