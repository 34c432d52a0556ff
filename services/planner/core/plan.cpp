#include "mitori/planner/plan.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mitori/contact/motion_dofs.hpp"

namespace mitori::planner {

namespace {

// Allowed motion u for row a: a . u >= 0. Below this a component counts as zero.
constexpr double kEps = 1e-6;

using skill::AxisKind;

AxisKind classify(const std::vector<Eigen::Vector3d>& rows, const Eigen::Vector3d& axis) {
  bool involved = false, plus = true, minus = true;
  for (const auto& a : rows) {
    const double c = a.dot(axis) / std::max(a.norm(), 1e-12);
    if (std::abs(c) > kEps) involved = true;
    if (c < -kEps) plus = false;
    if (c > kEps) minus = false;
  }
  if (!involved) return AxisKind::kMaintaining;
  if (plus) return AxisKind::kDetachingPlus;
  if (minus) return AxisKind::kDetachingMinus;
  return AxisKind::kConstraining;
}

// A singular state's contacts without its singular alternatives: what holds the object while
// it stays in the state (the top face under a peg that slides over the hole's mouth).
contact::ContactRelation regular_part(const contact::ContactRelation& state) {
  contact::ContactRelation r = state;
  std::erase_if(r.contacts, [](const contact::DetectedContact& c) { return c.singular_group >= 0; });
  return r;
}

// How far the contacts of `state` lie from the axis, on average: the lever the press acts on
// once a turn has made them (its counter-torque is the press times this).
double mean_distance_from_axis(const contact::ContactRelation& state, const Eigen::Vector3d& axis,
                               const Eigen::Vector3d& point) {
  if (state.contacts.empty()) return 0;
  double sum = 0;
  for (const auto& c : state.contacts) {
    const Eigen::Vector3d r = c.element.point - point;
    sum += (r - r.dot(axis) * axis).norm();
  }
  return sum / static_cast<double>(state.contacts.size());
}

// Directions within this of each other are one way.
constexpr double kSameWayRad = 20.0 * M_PI / 180.0;

}  // namespace

skill::AxisSelection select_axes(const contact::ContactRelation& state, double press_force_n) {
  std::vector<Eigen::Vector3d> translation, rotation;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& c : state.contacts) centroid += c.element.point;
  if (!state.contacts.empty()) centroid /= static_cast<double>(state.contacts.size());
  for (const auto& c : state.contacts) {
    const Eigen::Matrix<double, 1, 6> row = contact::twist_row(c.element);
    const Eigen::Vector3d n = row.tail<3>().transpose();
    translation.push_back(n);
    // The rotation row about the centroid: (p - c) x n = p x n - c x n.
    rotation.push_back(row.head<3>().transpose() - centroid.cross(n));
  }
  skill::AxisSelection s;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d::Unit(k);
    const AxisKind r = classify(rotation, axis);
    const AxisKind t = classify(translation, axis);
    const auto i = static_cast<size_t>(k);
    s.kinds.rotation[i] = r;
    s.kinds.translation[i] = t;
    s.force_controlled.rotation[i] = r != AxisKind::kMaintaining;
    s.force_controlled.translation[i] = t != AxisKind::kMaintaining;
    s.desired.torque_nm[k] = 0.0;
    s.desired.force_n[k] = t == AxisKind::kDetachingPlus    ? press_force_n
                           : t == AxisKind::kDetachingMinus ? -press_force_n
                                                            : 0.0;
  }
  return s;
}

std::string PlannerOptions::problem() const {
  if (!(press_force_n > 0 && press_force_n < 100)) return "press_force_n must be in (0, 100)";
  if (!(drop_press_force_n > 0 && drop_press_force_n < 100)) return "drop_press_force_n must be in (0, 100)";
  if (!(turn_speed_rad_s > 0 && turn_speed_rad_s <= 1)) return "turn_speed_rad_s must be in (0, 1]";
  if (!(end_torque_fraction > 0 && end_torque_fraction < 1)) return "end_torque_fraction must be in (0, 1)";
  if (!(speed_m_s > 0 && speed_m_s <= 0.1)) return "speed_m_s must be in (0, 0.1]";
  if (!(end_force_n > 0 && end_force_n < 100)) return "end_force_n must be in (0, 100)";
  if (!(end_drag_fraction > 0 && end_drag_fraction < 1)) return "end_drag_fraction must be in (0, 1)";
  if (!(timeout_s > 0)) return "timeout_s must be positive";
  if (!(min_move_m >= 0)) return "min_move_m must not be negative";
  return {};
}

Plan plan_task(const std::vector<contact::ContactRelation>& states, const std::vector<TaskTransition>& transitions,
               const PlannerOptions& o) {
  if (const auto p = o.problem(); !p.empty()) throw std::invalid_argument("planner options: " + p);
  skill::Thresholds thresholds = o.thresholds;
  thresholds.end_force_n = o.end_force_n;
  thresholds.end_drag_n = o.end_drag_fraction * o.press_force_n;
  Plan plan;
  double carried_m = 0;  // demonstrated travel of moves the next make-contact makes as well
  for (size_t i = 0; i < transitions.size(); ++i) {
    const TaskTransition& t = transitions[i];
    const std::string where = "transition " + std::to_string(i) + " (" + contact::to_string(t.kind) + ")";
    if (t.from_state >= states.size() || t.to_state >= states.size())
      throw std::invalid_argument(where + ": state index out of range");
    // No sub-skill of its own (2.9's rules give none: out of a singular state, such as the peg's
    // edge on the rim while it crosses over the hole): where the demonstration moved, the robot
    // moves the same way and as far, guided by the selection of the state it makes; where it
    // hardly moved, the next sub-skill passes through the state on its way.
    const bool demonstrated_move = t.kind == contact::SubSkill::kNone && t.demonstrated_distance_m >= o.min_move_m;
    if (t.kind == contact::SubSkill::kNone && !demonstrated_move) continue;
    // A move straight on into the next make-contact (the peg dropping into the hole's mouth
    // before it goes down the hole) is the start of that make-contact: by position alone it
    // would push the peg into the rim wherever the hole is not quite where it was.
    if (demonstrated_move && i + 1 < transitions.size() &&
        transitions[i + 1].kind == contact::SubSkill::kMakeContactTranslation &&
        t.direction.dot(transitions[i + 1].direction) > std::cos(kSameWayRad)) {
      carried_m += t.demonstrated_distance_m;
      continue;
    }
    const skill::KindDefinition& kind = skill::definition(t.kind);
    if (!kind.executed) throw std::invalid_argument(where + ": not executed yet");
    const bool turns = kind.motion == skill::Motion::kRotation;
    if (turns && !(std::abs(t.rotation_axis.norm() - 1.0) < 1e-6))
      throw std::invalid_argument(where + ": no rotation axis");
    if (!turns && !(std::abs(t.direction.norm() - 1.0) < 1e-6))
      throw std::invalid_argument(where + ": no translation direction");
    skill::SkillCommand c;
    c.transition_index = i;
    c.from_state = t.from_state;
    c.to_state = t.to_state;
    c.kind = t.kind;
    c.direction = t.direction;
    c.rotation_axis = t.rotation_axis;
    c.axis_point_m = t.axis_point_m;
    c.target_orientation = t.target_orientation;
    const auto& start = states[t.from_state];
    if (kind.drops_at_target) {
      c.axes = select_axes(regular_part(start), o.drop_press_force_n);
    } else {
      c.axes = select_axes(start.singular() ? states[t.to_state] : start, o.press_force_n);
      // The commanded direction (or the axis turned about) moves by position: it is the motion
      // the sub-skill makes.
      for (int k = 0; k < 3; ++k) {
        const auto axis = static_cast<size_t>(k);
        if (std::abs(t.direction[k]) > 0.5) {
          c.axes.force_controlled.translation[axis] = false;
          c.axes.desired.force_n[k] = 0.0;
        }
        if (turns && std::abs(t.rotation_axis[k]) > 0.5) {
          c.axes.force_controlled.rotation[axis] = false;
          c.axes.desired.torque_nm[k] = 0.0;
        }
      }
    }
    c.speed_m_s = turns ? o.turn_speed_rad_s : o.speed_m_s;
    c.timeout_s = o.timeout_s;
    c.starts_free = start.contacts.empty();
    if (kind.runs_to_target) c.target_position_m = t.target_position_m;
    c.expected_distance_m = t.demonstrated_distance_m + carried_m;
    skill::Thresholds command_thresholds = thresholds;
    if (turns)
      command_thresholds.end_torque_nm = o.end_torque_fraction * o.press_force_n *
                                         mean_distance_from_axis(states[t.to_state], t.rotation_axis, t.axis_point_m);
    kind.conditions(command_thresholds, c);
    plan.steps.push_back(c);
    carried_m = 0;
  }
  return plan;
}

}  // namespace mitori::planner
