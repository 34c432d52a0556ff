#include "mitori/execution/execution_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mitori::execution {

namespace {

// Judges where the peg ended, after the hand let go and it settled.
void judge(Cell& cell, const ExecutionOptions& o, ExecutionResult& r) {
  cell.release();
  const auto settle = static_cast<int>(o.settle_s / o.cell.period_s);
  for (int i = 0; i < settle; ++i) {
    cell.cycle(nullptr);
    r.settle_peak_force_n = std::max(r.settle_peak_force_n, cell.reading().true_contact_force_n);
  }
  const auto& g = cell.geometry();
  const Eigen::Isometry3d& p = cell.reading().true_block_T_peg;
  r.depth_error_m = p.translation().z() - g.hole_bottom_z_m;
  r.lateral_error_m = (p.translation().head<2>() - g.hole_centre_m).norm();
  r.tilt_rad = std::acos(std::clamp(p.linear().col(2).z(), -1.0, 1.0));
  const bool at_bottom = std::abs(r.depth_error_m) <= o.depth_tolerance_m && r.tilt_rad <= o.tilt_tolerance_rad &&
                         r.lateral_error_m <= std::max(g.hole_half_x_m, g.hole_half_y_m);
  char buf[160];
  std::snprintf(buf, sizeof buf, "peg %.1f mm above the hole's bottom, %.1f mm off its axis, tilted %.1f deg",
                r.depth_error_m * 1e3, r.lateral_error_m * 1e3, r.tilt_rad * 180 / M_PI);
  if (r.verdict.empty()) r.verdict = buf;
  else r.verdict += std::string("; ") + buf;
  r.success = r.success && at_bottom;
  r.duration_s = cell.time_s();
  r.setpoints_rejected = cell.rejected();
}

}  // namespace

PlannedTask planned_task(const task_recognition::TaskModel& model, double frame_rate_hz, double approach_m) {
  PlannedTask t;
  for (const auto& s : model.states) t.states.push_back(s.relation);
  for (const auto& tr : model.transitions) {
    planner::TaskTransition p;
    p.from_state = tr.from_state;
    p.to_state = tr.to_state;
    p.kind = tr.plan.sub_skill;
    p.direction = tr.plan.direction;
    p.rotation_axis = tr.plan.rotation_axis;
    p.axis_point_m = tr.plan.axis_point_m;
    p.target_orientation = Eigen::Quaterniond(model.states.at(tr.to_state).world_T_grasped.linear());
    const Eigen::Vector3d moved = model.states.at(tr.to_state).world_T_grasped.translation() -
                                  model.states.at(tr.from_state).world_T_grasped.translation();
    // Transitions without a sub-skill have no direction of their own: the demonstration's.
    if (p.kind == contact::SubSkill::kNone && moved.norm() > 1e-9) p.direction = moved.normalized();
    p.demonstrated_distance_m = std::max(0.0, moved.dot(p.direction));
    p.target_position_m = model.states.at(tr.to_state).world_T_grasped.translation();
    t.transitions.push_back(p);
  }
  if (t.transitions.empty()) throw std::invalid_argument("the task model has no transitions");
  // The robot starts approach_m back from where the demonstration made its first contact.
  t.transitions.front().demonstrated_distance_m = approach_m;
  const auto& first = model.transitions.front();
  const auto& contact_state = model.states.at(first.to_state);
  // The demonstration came from far away, the robot starts just above the first contact: toward
  // it along the new contacts' normals, eq. 5.5's direction for a first contact (rank 0 -> 1),
  // not the person's long diagonal (along which the peg would slide on after touching).
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const auto& c : contact_state.relation.contacts) normal += c.element.normal;
  if (normal.norm() > 1e-9) t.transitions.front().direction = -normal.normalized();
  t.block_T_peg_start = contact_state.world_T_grasped;
  t.block_T_peg_start.translation() -= approach_m * t.transitions.front().direction;
  t.demonstration_start_s = static_cast<double>(contact_state.first_frame) / frame_rate_hz;
  return t;
}

ExecutionResult execute_plan(const world::PegInHoleModels& models, const planner::Plan& plan, const PlannedTask& task,
                             const Scenario& scenario, const ExecutionOptions& o, const TraceHook& trace) {
  Cell cell(models, scenario, o.cell, task.block_T_peg_start);
  ExecutionResult r;
  r.success = true;
  executor::RunnerOptions runner = o.runner;
  runner.period_s = o.cell.period_s;
  for (const planner::SkillCommand& command : plan.steps) {
    executor::SkillRunner skill(command, runner, cell.tcp_T_peg_believed());
    skill.start(cell.reading().measurement);
    executor::CycleOutput out;
    do {
      out = skill.cycle(cell.reading().measurement);
      cell.cycle(&out.task_T_tcp_setpoint);
      if (cell.reading().true_contact_force_n > r.peak_force_n) {
        r.peak_force_n = cell.reading().true_contact_force_n;
        r.peak_in_skill = r.skills.size();
        r.peak_depth_m = cell.reading().true_block_T_peg.translation().z() - cell.geometry().hole_bottom_z_m;
      }
      if (trace) trace(r.skills.size(), cell, out.task_T_tcp_setpoint);
    } while (out.outcome == executor::Outcome::kRunning);
    r.skills.push_back({planner::describe(command), out.outcome, skill.reason(), skill.elapsed_s(), skill.peak_force_n()});
    r.sensed_peak_force_n = std::max(r.sensed_peak_force_n, skill.peak_force_n());
    if (out.outcome == executor::Outcome::kFailed) {
      r.success = false;
      r.verdict = std::string(contact::to_string(command.kind)) + " failed: " + skill.reason();
      break;
    }
  }
  judge(cell, o, r);
  return r;
}

ExecutionResult replay_position_only(const world::PegInHoleModels& models, const world::Demonstration& demonstration,
                                     const PlannedTask& task, const Scenario& scenario, const ExecutionOptions& o) {
  Cell cell(models, scenario, o.cell, task.block_T_peg_start);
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
