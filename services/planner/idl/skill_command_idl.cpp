#include "skill_command_idl.hpp"

#include <cmath>

#include "mitori/idl/geometry.hpp"

namespace mitori::planner {

namespace {

using contact::SubSkill;

struct KindPair {
  SubSkill kind;
  mitori_task_SubSkillKind idl;
};

constexpr KindPair kKinds[] = {
    {SubSkill::kNone, mitori_task_SKILL_NONE},
    {SubSkill::kMakeContactTranslation, mitori_task_SKILL_MAKE_CONTACT_TRANSLATION},
    {SubSkill::kMakeContactRotation, mitori_task_SKILL_MAKE_CONTACT_ROTATION},
    {SubSkill::kSlideTranslation, mitori_task_SKILL_SLIDE_TRANSLATION},
    {SubSkill::kSlideRotation, mitori_task_SKILL_SLIDE_ROTATION},
    {SubSkill::kSingularMaintainingToConstraining, mitori_task_SKILL_SINGULAR_MAINTAINING_TO_CONSTRAINING},
    {SubSkill::kSingularDetachingToConstraining, mitori_task_SKILL_SINGULAR_DETACHING_TO_CONSTRAINING},
    {SubSkill::kSingularMaintainingToDetaching, mitori_task_SKILL_SINGULAR_MAINTAINING_TO_DETACHING},
    {SubSkill::kDetach, mitori_task_SKILL_DETACH},
};

}  // namespace

mitori_task_SubSkillKind to_idl(SubSkill kind) {
  for (const auto& k : kKinds)
    if (k.kind == kind) return k.idl;
  return mitori_task_SKILL_NONE;
}

SubSkill from_idl(mitori_task_SubSkillKind kind) {
  for (const auto& k : kKinds)
    if (k.idl == kind) return k.kind;
  return SubSkill::kNone;
}

void to_idl(const SkillCommand& c, mitori_skill_SubSkillCommand& out) {
  out.transition_index = static_cast<uint32_t>(c.transition_index);
  out.kind = to_idl(c.kind);
  out.direction = idl::to_idl(c.direction);
  out.rotation_axis = idl::to_idl(c.rotation_axis);
  out.axis_point_m = idl::to_idl(c.axis_point_m);
  for (size_t i = 0; i < 6; ++i) {
    out.force_controlled[i] = c.axes.force_controlled[i];
    out.desired_wrench[i] = c.axes.desired_wrench[i];
  }
  out.speed_m_s = c.speed_m_s;
  out.end_force_n = c.end_force_n;
  out.end_drag_n = c.end_drag_n;
  out.timeout_s = c.timeout_s;
  out.has_target_position = c.target_position_m.has_value();
  out.target_position_m = idl::to_idl(c.target_position_m.value_or(Eigen::Vector3d::Zero()));
  out.has_target_orientation = c.target_orientation.has_value();
  const Eigen::Quaterniond q = c.target_orientation.value_or(Eigen::Quaterniond::Identity());
  out.target_orientation = {q.w(), q.x(), q.y(), q.z()};
  out.expected_distance_m = c.expected_distance_m;
  out.end_distance_m = c.end_distance_m;
  out.starts_free = c.starts_free;
}

std::optional<std::string> from_idl(const mitori_skill_SubSkillCommand& c, SkillCommand& out) {
  out.kind = from_idl(c.kind);
  out.transition_index = c.transition_index;
  out.direction = idl::from_idl(c.direction);
  out.rotation_axis = idl::from_idl(c.rotation_axis);
  out.axis_point_m = idl::from_idl(c.axis_point_m);
  for (size_t i = 0; i < 6; ++i) {
    out.axes.force_controlled[i] = c.force_controlled[i];
    out.axes.desired_wrench[i] = c.desired_wrench[i];
  }
  out.speed_m_s = c.speed_m_s;
  out.end_force_n = c.end_force_n;
  out.end_drag_n = c.end_drag_n;
  out.timeout_s = c.timeout_s;
  out.expected_distance_m = c.expected_distance_m;
  out.end_distance_m = c.end_distance_m;
  out.starts_free = c.starts_free;
  if (c.has_target_position) out.target_position_m = idl::from_idl(c.target_position_m);
  if (c.has_target_orientation) {
    const auto& q = c.target_orientation;
    const Eigen::Quaterniond o(q.w, q.x, q.y, q.z);
    if (!o.coeffs().allFinite() || std::abs(o.norm() - 1.0) > 1e-3) return std::string("target_orientation is not a unit quaternion");
    out.target_orientation = o;
  }
  if (out.target_position_m && !out.target_position_m->allFinite()) return std::string("target_position_m is not finite");
  const double numbers[] = {out.speed_m_s, out.end_force_n, out.end_drag_n, out.timeout_s, out.expected_distance_m,
                            out.end_distance_m};
  for (double v : numbers)
    if (!std::isfinite(v) || v < 0) return std::string("a speed, threshold, distance or timeout that is negative or not finite");
  for (double v : out.axes.desired_wrench)
    if (!std::isfinite(v)) return std::string("a desired wrench that is not finite");
  if (!out.direction.allFinite() || std::abs(out.direction.norm() - 1.0) > 1e-3)
    return std::string("a direction that is not a unit vector");
  if (!(out.speed_m_s > 0 && out.speed_m_s <= 0.1)) return std::string("a speed outside (0, 0.1] m/s");
  if (!(out.timeout_s > 0)) return std::string("no timeout");
  if (out.kind == SubSkill::kMakeContactRotation || out.kind == SubSkill::kSlideRotation)
    return std::string("a rotation sub-skill (not executed yet)");
  return std::nullopt;
}

}  // namespace mitori::planner
