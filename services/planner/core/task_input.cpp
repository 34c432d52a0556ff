#include "mitori/planner/task_input.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mitori::planner {

TaskInput task_input(const std::vector<DemonstratedState>& states,
                     const std::vector<DemonstratedTransition>& transitions, double approach_m) {
  if (transitions.empty()) throw std::invalid_argument("the task model has no transitions");
  TaskInput in;
  for (const auto& s : states) in.states.push_back(s.relation);
  for (size_t i = 0; i < transitions.size(); ++i) {
    const auto& tr = transitions[i];
    if (tr.from_state >= states.size() || tr.to_state >= states.size())
      throw std::invalid_argument("transition " + std::to_string(i) + " names a state the model does not have");
    TaskTransition p;
    p.from_state = tr.from_state;
    p.to_state = tr.to_state;
    p.kind = tr.plan.sub_skill;
    p.direction = tr.plan.direction;
    p.rotation_axis = tr.plan.rotation_axis;
    p.axis_point_m = tr.plan.axis_point_m;
    const auto& from = states[tr.from_state].pose;
    const auto& to = states[tr.to_state].pose;
    if (to) {
      p.target_orientation = Eigen::Quaterniond(to->linear());
      p.target_position_m = to->translation();
    }
    if (from && to) {
      const Eigen::Vector3d moved = to->translation() - from->translation();
      // Transitions without a sub-skill have no direction of their own: the demonstration's.
      if (p.kind == contact::SubSkill::kNone && moved.norm() > 1e-9) p.direction = moved.normalized();
      p.demonstrated_distance_m = std::max(0.0, moved.dot(p.direction));
      // A turn's is its angle about the axis.
      if (p.direction.isZero() && p.rotation_axis.norm() > 0.5) {
        const Eigen::AngleAxisd turned(to->linear() * from->linear().transpose());
        p.demonstrated_distance_m = std::max(0.0, turned.angle() * turned.axis().dot(p.rotation_axis));
      }
    }
    in.transitions.push_back(p);
  }
  // A free state's pose is the camera's alone: nothing touches, so nothing corrected it (with
  // the fingers in the way it can be millimetres off). A move into one that leads on into a
  // contact state aims, across the direction the robot then goes in, where that contact state
  // began, whose pose its contacts corrected (the peg over the hole: where it then stood in it).
  for (size_t i = 0; i + 1 < transitions.size(); ++i) {
    TaskTransition& move = in.transitions[i];
    const size_t over = transitions[i].to_state;
    if (move.kind != contact::SubSkill::kNone || !move.target_position_m || !states[over].relation.contacts.empty())
      continue;
    const size_t next = transitions[i + 1].to_state;
    if (transitions[i + 1].from_state != over || !states[next].pose || states[next].relation.contacts.empty()) continue;
    // The way the robot then goes: the next make-contact's direction, else straight there.
    const Eigen::Vector3d across = states[next].pose->translation() - *move.target_position_m;
    Eigen::Vector3d onward = across;
    for (size_t k = i + 1; k < transitions.size() && k <= i + 2; ++k)
      if (transitions[k].plan.sub_skill == contact::SubSkill::kMakeContactTranslation) {
        onward = transitions[k].plan.direction;
        break;
      }
    if (onward.norm() < 1e-9) continue;
    const Eigen::Vector3d u = onward.normalized();
    *move.target_position_m += across - across.dot(u) * u;
    move.target_orientation = Eigen::Quaterniond(states[next].pose->linear());
  }
  // The robot starts approach_m back from where the demonstration made its first contact.
  in.transitions.front().demonstrated_distance_m = approach_m;
  in.first_contact_state = transitions.front().to_state;
  const DemonstratedState& contact_state = states[in.first_contact_state];
  if (!contact_state.pose) throw std::invalid_argument("the first contact's state has no demonstrated pose");
  // The demonstration came from far away, the robot starts just above the first contact: toward
  // it along the new contacts' normals, eq. 5.5's direction for a first contact (rank 0 -> 1),
  // not the person's long diagonal (along which the peg would slide on after touching).
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const auto& c : contact_state.relation.contacts) normal += c.element.normal;
  if (normal.norm() > 1e-9) in.transitions.front().direction = -normal.normalized();
  in.start_pose = *contact_state.pose;
  in.start_pose.translation() -= approach_m * in.transitions.front().direction;
  return in;
}

skill::SkillCommand move_to(const Eigen::Isometry3d& target, const Eigen::Vector3d& direction, double speed_m_s,
                            double timeout_s) {
  skill::SkillCommand c;
  c.kind = contact::SubSkill::kNone;
  c.direction = direction.normalized();
  c.target_position_m = target.translation();
  c.target_orientation = Eigen::Quaterniond(target.linear());
  c.speed_m_s = speed_m_s;
  c.timeout_s = timeout_s;
  c.starts_free = true;
  skill::definition(c.kind).conditions(skill::Thresholds{}, c);
  return c;
}

}  // namespace mitori::planner
