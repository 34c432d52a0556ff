// `mitori outcome`: waits on the mesh for how a run went and says so, for a person and in the
// exit code: the task model (task_model), the plan (skill_plan) and the result (plan_outcome,
// each sub-skill's final skill_status, and where the peg ended on peg_placement). Scripts and
// tests judge a run by this instead of reading the services' logs.
#pragma once

#include <ostream>
#include <string>

#include "live.hpp"
#include "mitori/idl/sim.h"
#include "mitori/idl/skill.h"
#include "mitori/idl/task.h"

namespace mitori::tools {

struct OutcomeOptions {
  LiveOptions live;
  bool task_model = false;  // wait for the task model and print its sub-skills
  bool plan = false;        // wait for the plan and print its steps
  bool result = false;      // wait for the plan's outcome (the default when none is asked)
  std::string task_id;      // only this task (empty: the first that comes)
  double timeout_s = 0;     // for everything asked together; 0: no limit
  double settle_s = 0.5;    // after plan_outcome, for the last statuses and placement to arrive
};

// Exit codes: 0 everything asked came and, with the result, the plan succeeded and the peg is
// at the bottom of the hole; 3 the plan ended without that; 1 the timeout or Ctrl-C came first.
inline constexpr int kOutcomeReached = 0;
inline constexpr int kOutcomeMissed = 3;
inline constexpr int kOutcomeTimedOut = 1;

int outcome(const OutcomeOptions& options, std::ostream& out, std::ostream& err);

// What outcome prints, one function per sample (no DDS: tested directly).
std::string describe_task_model(const mitori_task_TaskModel& model);
std::string describe_plan(const mitori_skill_SkillPlan& plan);
std::string describe_outcome(const mitori_skill_PlanOutcome& outcome);
std::string describe_placement(const mitori_sim_PegPlacement& placement);
// The run's verdict: the plan succeeded and the peg is at the bottom of the hole.
bool run_succeeded(const mitori_skill_PlanOutcome& outcome, const mitori_sim_PegPlacement* placement);

}  // namespace mitori::tools
