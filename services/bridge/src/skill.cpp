#include "mitori/bridge/skill.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "mitori/bridge/geometry.hpp"
#include "mitori/idl/traits.hpp"
#include "enum_table.hpp"

namespace mitori::bridge {

namespace {

// The geometry conversions beside this file's own overloads, which would hide them.
using bridge::from_idl;
using bridge::to_idl;

using contact::SubSkill;

// The one map of the sub-skill kinds to the data model.
constexpr std::pair<SubSkill, mitori_task_SubSkillKind> kKinds[] = {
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

constexpr std::pair<skill::State, mitori_skill_SkillState> kStates[] = {
    {skill::State::kAccepted, mitori_skill_SKILL_ACCEPTED},   {skill::State::kRunning, mitori_skill_SKILL_RUNNING},
    {skill::State::kSucceeded, mitori_skill_SKILL_SUCCEEDED}, {skill::State::kFailed, mitori_skill_SKILL_FAILED},
    {skill::State::kAborted, mitori_skill_SKILL_ABORTED},
};

// A condition's variant alternative and its data-model kind, with its one value.
mitori_skill_Condition to_idl(const skill::EndCondition& c) {
  return std::visit(
      [](const auto& x) -> mitori_skill_Condition {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, skill::CounterForce>)
          return {mitori_skill_END_COUNTER_FORCE, x.force_n};
        else if constexpr (std::is_same_v<T, skill::NormalDrag>)
          return {mitori_skill_END_NORMAL_DRAG, x.force_n};
        else if constexpr (std::is_same_v<T, skill::PressGaveWay>)
          return {mitori_skill_END_PRESS_GAVE_WAY, x.distance_m};
        else if constexpr (std::is_same_v<T, skill::AtTarget>)
          return {mitori_skill_END_AT_TARGET, x.tolerance_m};
        else if constexpr (std::is_same_v<T, skill::Travelled>)
          return {mitori_skill_END_TRAVELLED, x.distance_m};
        else if constexpr (std::is_same_v<T, skill::CounterTorque>)
          return {mitori_skill_END_COUNTER_TORQUE, x.torque_nm};
        else
          return {mitori_skill_END_CONTACT_LEFT, x.force_n};
      },
      c);
}

mitori_skill_Condition to_idl(const skill::FailCondition& c) {
  return std::visit(
      [](const auto& x) -> mitori_skill_Condition {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, skill::EarlyContact>)
          return {mitori_skill_FAIL_EARLY_CONTACT, x.force_n};
        else if constexpr (std::is_same_v<T, skill::PressLost>)
          return {mitori_skill_FAIL_PRESS_LOST, x.fraction};
        else
          return {mitori_skill_FAIL_AGAINST_MOTION, x.force_n};
      },
      c);
}

// Into `ends` or `failures`; false for a kind no enumerator has.
bool from_idl(const mitori_skill_Condition& c, skill::SkillCommand& out) {
  switch (c.kind) {
    case mitori_skill_END_COUNTER_FORCE: out.ends.push_back(skill::CounterForce{c.value}); return true;
    case mitori_skill_END_NORMAL_DRAG: out.ends.push_back(skill::NormalDrag{c.value}); return true;
    case mitori_skill_END_PRESS_GAVE_WAY: out.ends.push_back(skill::PressGaveWay{c.value}); return true;
    case mitori_skill_END_AT_TARGET: out.ends.push_back(skill::AtTarget{c.value}); return true;
    case mitori_skill_END_TRAVELLED: out.ends.push_back(skill::Travelled{c.value}); return true;
    case mitori_skill_END_CONTACT_LEFT: out.ends.push_back(skill::ContactLeft{c.value}); return true;
    case mitori_skill_END_COUNTER_TORQUE: out.ends.push_back(skill::CounterTorque{c.value}); return true;
    case mitori_skill_FAIL_EARLY_CONTACT: out.failures.push_back(skill::EarlyContact{c.value}); return true;
    case mitori_skill_FAIL_PRESS_LOST: out.failures.push_back(skill::PressLost{c.value}); return true;
    case mitori_skill_FAIL_AGAINST_MOTION: out.failures.push_back(skill::AgainstMotion{c.value}); return true;
  }
  return false;
}

bool is_end(mitori_skill_ConditionKind k) {
  return k <= mitori_skill_END_CONTACT_LEFT || k == mitori_skill_END_COUNTER_TORQUE;
}

}  // namespace

mitori_task_SubSkillKind to_idl(SubSkill kind) {
  if (const auto idl = idl_of(kKinds, kind)) return *idl;
  throw std::logic_error("sub-skill kind " + std::to_string(static_cast<int>(kind)) + " has no data-model value");
}

std::optional<SubSkill> from_idl(mitori_task_SubSkillKind kind) { return core_of(kKinds, kind); }

mitori_skill_SkillState to_idl(skill::State state) {
  return idl_of(kStates, state).value_or(mitori_skill_SKILL_ABORTED);
}
std::optional<skill::State> from_idl(mitori_skill_SkillState state) { return core_of(kStates, state); }

void to_idl(const skill::SkillCommand& c, mitori_skill_SubSkillCommand& out) {
  out.transition_index = static_cast<uint32_t>(c.transition_index);
  out.kind = to_idl(c.kind);
  out.direction = to_idl(c.direction);
  out.rotation_axis = to_idl(c.rotation_axis);
  out.axis_point_m = to_idl(c.axis_point_m);
  // The data model's axis order is the twist's: rotation x, y, z, then translation x, y, z.
  for (size_t k = 0; k < 3; ++k) {
    out.force_controlled[k] = c.axes.force_controlled.rotation[k];
    out.force_controlled[k + 3] = c.axes.force_controlled.translation[k];
    out.desired_wrench[k] = c.axes.desired.torque_nm[static_cast<int>(k)];
    out.desired_wrench[k + 3] = c.axes.desired.force_n[static_cast<int>(k)];
  }
  out.speed_m_s = c.speed_m_s;
  out.timeout_s = c.timeout_s;
  if (c.ends.size() + c.failures.size() > mitori_skill_MAX_CONDITIONS)
    throw std::length_error("a sub-skill command with " + std::to_string(c.ends.size() + c.failures.size()) +
                            " conditions, more than the data model's " + std::to_string(mitori_skill_MAX_CONDITIONS));
  size_t n = 0;
  for (const auto& e : c.ends) out.conditions[n++] = to_idl(e);
  for (const auto& f : c.failures) out.conditions[n++] = to_idl(f);
  out.condition_count = static_cast<uint8_t>(n);
  out.has_target_position = c.target_position_m.has_value();
  out.target_position_m = to_idl(c.target_position_m.value_or(Eigen::Vector3d::Zero()));
  out.has_target_orientation = c.target_orientation.has_value();
  out.target_orientation = to_idl(c.target_orientation.value_or(Eigen::Quaterniond::Identity()));
  out.expected_distance_m = c.expected_distance_m;
  out.starts_free = c.starts_free;
}

std::optional<std::string> from_idl(const mitori_skill_SubSkillCommand& c, skill::SkillCommand& out) {
  const auto kind = from_idl(c.kind);
  if (!kind) return "kind " + std::to_string(static_cast<int>(c.kind)) + " is no sub-skill";
  out.kind = *kind;
  out.transition_index = c.transition_index;
  out.direction = from_idl(c.direction);
  out.rotation_axis = from_idl(c.rotation_axis);
  out.axis_point_m = from_idl(c.axis_point_m);
  for (size_t k = 0; k < 3; ++k) {
    out.axes.force_controlled.rotation[k] = c.force_controlled[k];
    out.axes.force_controlled.translation[k] = c.force_controlled[k + 3];
    out.axes.desired.torque_nm[static_cast<int>(k)] = c.desired_wrench[k];
    out.axes.desired.force_n[static_cast<int>(k)] = c.desired_wrench[k + 3];
  }
  out.speed_m_s = c.speed_m_s;
  out.timeout_s = c.timeout_s;
  out.expected_distance_m = c.expected_distance_m;
  out.starts_free = c.starts_free;
  out.target_position_m.reset();
  out.target_orientation.reset();
  if (c.has_target_position) out.target_position_m = from_idl(c.target_position_m);
  if (c.has_target_orientation) out.target_orientation = from_idl(c.target_orientation);
  out.ends.clear();
  out.failures.clear();
  if (c.condition_count > mitori_skill_MAX_CONDITIONS)
    return "condition_count " + std::to_string(c.condition_count) + " is above " +
           std::to_string(mitori_skill_MAX_CONDITIONS);
  bool failures_begun = false;
  for (size_t i = 0; i < c.condition_count; ++i) {
    const auto& cond = c.conditions[i];
    if (!from_idl(cond, out))
      return "condition " + std::to_string(i) + " has kind " + std::to_string(static_cast<int>(cond.kind)) +
             ", which is none";
    if (!is_end(cond.kind))
      failures_begun = true;
    else if (failures_begun)
      return "condition " + std::to_string(i) + ": an end after a failure (the ends come first)";
  }
  if (auto p = out.problem(); !p.empty()) return p;
  return std::nullopt;
}

void to_idl(const skill::Status& s, mitori_skill_SubSkillStatus& out) {
  out.command_id = s.command_id;
  out.state = to_idl(s.state);
  out.progress = s.progress;
  out.measured_wrench = to_idl(s.measured_wrench);
  idl::copy_bounded(out.reason, s.reason);
}

std::optional<std::string> from_idl(const mitori_skill_SubSkillStatus& in, skill::Status& out) {
  const auto state = from_idl(in.state);
  if (!state) return "state " + std::to_string(static_cast<int>(in.state)) + " is none";
  if (!std::isfinite(in.progress) || in.progress < 0 || in.progress > 1) return std::string("progress outside [0, 1]");
  out.command_id = in.command_id;
  out.state = *state;
  out.progress = in.progress;
  out.measured_wrench = from_idl(in.measured_wrench);
  out.reason.assign(in.reason, strnlen(in.reason, sizeof in.reason));  // a foreign writer may not end it
  return std::nullopt;
}

std::optional<std::string> from_idl(const mitori_skill_SkillPlan& in, std::vector<skill::SkillCommand>& out) {
  out.assign(in.steps._length, {});
  for (uint32_t i = 0; i < in.steps._length; ++i)
    if (auto why = from_idl(in.steps._buffer[i], out[i])) return "step " + std::to_string(i) + ": " + *why;
  return std::nullopt;
}

}  // namespace mitori::bridge
