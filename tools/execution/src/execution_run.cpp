#include "mitori/execution/execution_run.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mitori::execution {

namespace {

// Judges where the peg ended, after the hand let go and it settled.
void judge(OfflineCell& cell, const ExecutionOptions& o, ExecutionResult& r) {
  cell.release();
  const auto settle = static_cast<int>(o.settle_s / o.cell.period_s);
  for (int i = 0; i < settle; ++i) {
    cell.cycle(nullptr);
    r.settle_peak_force_n = std::max(r.settle_peak_force_n, cell.reading().true_contact_force_n);
  }
  const world::PegPlacement end = world::placement(cell.geometry(), cell.reading().true_block_T_peg, o.at_bottom);
  r.depth_error_m = end.depth_error_m;
  r.lateral_error_m = end.lateral_error_m;
  r.tilt_rad = end.tilt_rad;
  if (r.verdict.empty())
    r.verdict = end.describe();
  else
    r.verdict += "; " + end.describe();
  r.success = r.success && end.at_bottom;
  r.duration_s = cell.time_s();
  r.setpoints_rejected = cell.rejected();
}

}  // namespace

PlannedTask planned_task(const task_recognition::TaskModel& model, double frame_rate_hz, double approach_m) {
  std::vector<planner::DemonstratedState> states;
  for (const auto& s : model.states) states.push_back({s.relation, s.environment_T_grasped});
  std::vector<planner::DemonstratedTransition> transitions;
  for (const auto& tr : model.transitions) transitions.push_back({tr.from_state, tr.to_state, tr.plan});
  planner::TaskInput in = planner::task_input(states, transitions, approach_m);
  PlannedTask t;
  t.states = std::move(in.states);
  t.transitions = std::move(in.transitions);
  t.block_T_peg_start = in.start_pose;
  t.demonstration_start_s = static_cast<double>(model.states.at(in.first_contact_state).first_frame) / frame_rate_hz;
  return t;
}

ExecutionResult execute_plan(const world::PegInHoleModels& models, const planner::Plan& plan, const PlannedTask& task,
                             const Scenario& scenario, const ExecutionOptions& o, const TraceHook& trace) {
  OfflineCell cell(models, scenario, o.cell, task.block_T_peg_start);
  // The executor service's own session, as it runs over DDS: its queue, its tare when a
  // sub-skill starts free, the tool pose and fingertips of the arm and hand services (as late as
  // the cell delivers them); the task frame is the cell's world (the believed block).
  executor::SessionConfig sc;
  sc.world_p_arm_base_m = cell.arm_base_m();
  sc.tcp_T_object = cell.tcp_T_peg_believed();
  sc.hand = robot::HandModel::right();
  sc.runner = o.runner;
  sc.runner.period_s = o.cell.period_s;
  executor::Session session(sc);
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(std::llround(o.cell.period_s * 1e9)));
  executor::Clock::time_point now{};
  for (size_t i = 0; i < plan.steps.size(); ++i) session.accept(i, plan.steps[i], now);
  ExecutionResult r;
  r.success = true;
  while (r.skills.size() < plan.steps.size()) {
    now += period;
    const OfflineCellReading& seen = cell.reading();
    const executor::HandReading hand{cell.fingers(), seen.fingertip_wrench};
    executor::SessionInputs in;
    in.arm_base_T_tcp = &seen.base_T_tcp;
    in.hand = &hand;
    const executor::SessionOutputs& out = session.step(in, now);
    std::optional<Eigen::Isometry3d> task_T_tcp;
    if (out.base_T_tcp_setpoint) task_T_tcp = Eigen::Translation3d(cell.arm_base_m()) * *out.base_T_tcp_setpoint;
    cell.cycle(task_T_tcp ? &*task_T_tcp : nullptr);
    if (cell.reading().true_contact_force_n > r.peak_force_n) {
      r.peak_force_n = cell.reading().true_contact_force_n;
      r.peak_in_skill = r.skills.size();
      r.peak_depth_m = cell.reading().true_block_T_peg.translation().z() - cell.geometry().hole_bottom_z_m;
    }
    if (trace && task_T_tcp) trace(r.skills.size(), cell, session, *task_T_tcp);
    bool failed = false;
    for (const auto& status : out.statuses) {
      if (!skill::is_final(status.state)) continue;
      const skill::SkillCommand& command = plan.steps.at(status.command_id);
      const bool ok = status.state == skill::State::kSucceeded;
      r.skills.push_back({skill::describe(command), ok ? executor::Outcome::kSucceeded : executor::Outcome::kFailed,
                          status.reason, session.last_elapsed_s(), session.last_peak_force_n()});
      r.sensed_peak_force_n = std::max(r.sensed_peak_force_n, session.last_peak_force_n());
      if (!ok) {
        r.success = false;
        r.verdict = std::string(contact::to_string(command.kind)) + " failed: " + status.reason;
        failed = true;
      }
    }
    if (failed) break;
  }
  judge(cell, o, r);
  return r;
}

ExecutionResult replay_position_only(const world::PegInHoleModels& models, const world::Demonstration& demonstration,
                                     const PlannedTask& task, const Scenario& scenario, const ExecutionOptions& o) {
  OfflineCell cell(models, scenario, o.cell, task.block_T_peg_start);
  ExecutionResult r;
  r.success = true;
  const Eigen::Isometry3d peg_T_tcp = cell.tcp_T_peg_believed().inverse();
  const double dt = o.cell.period_s;
  // The approach: a straight line at the planner's speed to where the demonstration made contact.
  const Eigen::Isometry3d from = task.block_T_peg_start;
  const Eigen::Isometry3d to = demonstration.at(task.demonstration_start_s).block_T_peg;
  const double approach_s = (to.translation() - from.translation()).norm() / o.planner.speed_m_s;
  const double end_s = demonstration.phase_starts_s().at(static_cast<size_t>(world::Phase::kRelease));
  const Eigen::Quaterniond q_from(from.linear()), q_to(to.linear());
  for (double t = 0; t < approach_s + (end_s - task.demonstration_start_s); t += dt) {
    Eigen::Isometry3d peg;
    if (t < approach_s) {
      const double a = t / approach_s;
      peg = Eigen::Isometry3d::Identity();
      peg.linear() = q_from.slerp(a, q_to).toRotationMatrix();
      peg.translation() = (1 - a) * from.translation() + a * to.translation();
    } else {
      peg = demonstration.at(task.demonstration_start_s + t - approach_s).block_T_peg;
    }
    const Eigen::Isometry3d tcp = peg * peg_T_tcp;
    cell.cycle(&tcp);
    r.peak_force_n = std::max(r.peak_force_n, cell.reading().true_contact_force_n);
  }
  judge(cell, o, r);
  return r;
}

}  // namespace mitori::execution
