// The thesis's execution experiment offline: a task model planned (the planner's core) and run
// sub-skill by sub-skill (the executor's core) in the simulated cell with a scenario's initial
// errors; beside it the baseline the issue asks for, the demonstrated trajectory replayed with
// position control only. Both are judged by the truth: the peg at the bottom of the hole.
#pragma once

#include <Eigen/Geometry>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "mitori/execution/offline_cell.hpp"
#include "mitori/executor/session.hpp"
#include "mitori/planner/plan.hpp"
#include "mitori/planner/task_input.hpp"
#include "mitori/task_recognition/task_model.hpp"
#include "mitori/world/demonstration.hpp"

namespace mitori::execution {

struct ExecutionOptions {
  OfflineCellOptions cell;
  planner::PlannerOptions planner;
  executor::RunnerOptions runner;
  double approach_m = 0.015;            // the start: this far back along the first make-contact's direction
  double settle_s = 0.3;                // after the release, before the peg is judged
  world::PlacementTolerance at_bottom;  // how close to the hole's bottom, how upright, is there
};

// What the planner gets from a task model (its states and transitions, in the block frame: the
// demonstration's block stands at the world origin unturned), and where the robot starts.
struct PlannedTask {
  std::vector<contact::ContactRelation> states;
  std::vector<planner::TaskTransition> transitions;
  Eigen::Isometry3d block_T_peg_start = Eigen::Isometry3d::Identity();
  double demonstration_start_s = 0;  // when the first make-contact's state began in the demonstration
};
PlannedTask planned_task(const task_recognition::TaskModel& model, double frame_rate_hz, double approach_m);

struct SkillRecord {
  std::string description;
  executor::Outcome outcome = executor::Outcome::kRunning;
  std::string reason;
  double duration_s = 0;
  double peak_force_n = 0;  // measured by the fingertips
};

struct ExecutionResult {
  bool success = false;
  std::string verdict;  // where the peg ended, or why the run stopped
  std::vector<SkillRecord> skills;
  double peak_force_n = 0;         // the truth's largest contact force while the robot held the peg
  double settle_peak_force_n = 0;  // ... after it let go (the peg settling, or falling)
  size_t peak_in_skill = 0;        // which sub-skill the peak came in (index into skills)
  double peak_depth_m = 0;         // the peg's height above the hole's bottom at the peak
  double sensed_peak_force_n = 0;  // the largest contact force the fingertips measured
  double duration_s = 0;           // simulated
  double depth_error_m = 0, lateral_error_m = 0, tilt_rad = 0;  // the peg's end, true block frame
  uint64_t setpoints_rejected = 0;
};

// Called every cycle with the sub-skill's index, the cell, the executor's session (what it
// measured) and the setpoint sent.
using TraceHook = std::function<void(size_t skill, const OfflineCell& cell, const executor::Session& session,
                                     const Eigen::Isometry3d& task_T_tcp_setpoint)>;

ExecutionResult execute_plan(const world::PegInHoleModels& models, const planner::Plan& plan, const PlannedTask& task,
                             const Scenario& scenario, const ExecutionOptions& options, const TraceHook& trace = {});

// The demonstration's peg poses from `task.demonstration_start_s` to the end of its push,
// approached from the same start, sent as the arm's setpoints: position control only.
ExecutionResult replay_position_only(const world::PegInHoleModels& models, const world::Demonstration& demonstration,
                                     const PlannedTask& task, const Scenario& scenario,
                                     const ExecutionOptions& options);

}  // namespace mitori::execution
