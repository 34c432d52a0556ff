// The planner service (thesis chapter 5): takes the task model (task_model, latched), turns it
// into sub-skill commands with the planner's session (core/session.cpp: the logic), publishes
// the whole plan on skill_plan (latched) and sends the commands one at a time on skill_command,
// each only when the executor has reported the one before it succeeded (skill_status). The
// first command brings the grasped object from wherever the robot holds it to the plan's start,
// just short of the first contact. A failed sub-skill ends the plan: the robot does not go on
// from a state it is not in. How the plan ended goes out once on plan_outcome (latched).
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
#include "mitori/planner/session.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::planner {

struct PlannerConfig {
  SessionConfig session;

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
  // Acts on what a step of the session says: the plan, a command, the notes.
  void act(const SessionOutputs& out, const std::string& frame_id);
  void publish_outcome();  // on plan_outcome, latched

  Session session_;
  std::optional<mesh::Reader<mitori_task_TaskModel>> models_;
  std::optional<mesh::Reader<mitori_skill_SubSkillStatus>> statuses_;
  std::optional<mesh::Writer<mitori_skill_SkillPlan>> plan_writer_;
  std::optional<mesh::Writer<mitori_skill_SubSkillCommand>> commands_;
  std::optional<mesh::Writer<mitori_skill_PlanOutcome>> outcome_writer_;
  spdlog::logger* log_ = nullptr;

  mutable std::mutex mutex_;                        // the dispatcher's handlers and the tick share the session
  std::vector<mitori_skill_SubSkillCommand> sent_;  // the steps as sent (skill_plan borrows them)
  std::string frame_id_;                            // the environment object's, the commands' frame
  bool executor_ready_ = false;
  // When the executor's endpoints were first seen matched: it is ready a moment later (tick).
  std::optional<std::chrono::steady_clock::time_point> executor_seen_;
};

}  // namespace mitori::planner
