#include "mitori/skill/command.hpp"

#include <cmath>
#include <cstdio>

#include "mitori/skill/kinds.hpp"
#include "mitori/skill/status.hpp"

namespace mitori::skill {

Eigen::Vector3d AxisSelection::pressed_signs() const {
  Eigen::Vector3d signs = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const double d = desired.force_n[k];
    if (force_controlled.translation[static_cast<size_t>(k)] && d != 0.0) signs[k] = d > 0 ? 1.0 : -1.0;
  }
  return signs;
}

double AxisSelection::pressed_n(const spatial::Wrench& f) const { return along_pressed(f.force_n); }

double AxisSelection::along_pressed(const Eigen::Vector3d& v) const {
  const Eigen::Vector3d signs = pressed_signs();
  double sum = 0;
  for (int k = 0; k < 3; ++k)
    if (signs[k] != 0.0) sum += v[k] * signs[k];
  return sum;
}

double AxisSelection::wanted_n() const {
  double wanted = 0;
  for (int k = 0; k < 3; ++k)
    if (force_controlled.translation[static_cast<size_t>(k)]) wanted += std::abs(desired.force_n[k]);
  return wanted;
}

bool SkillCommand::presses_into_contact() const {
  for (const auto& e : ends)
    if (std::holds_alternative<CounterForce>(e)) return true;
  return false;
}

bool SkillCommand::turns() const { return definition(kind).motion == Motion::kRotation; }

std::string SkillCommand::problem() const {
  if (target_orientation &&
      (!target_orientation->coeffs().allFinite() || std::abs(target_orientation->norm() - 1.0) > 1e-3))
    return "target_orientation is not a unit quaternion";
  if (target_position_m && !target_position_m->allFinite()) return "target_position_m is not finite";
  for (double v : {speed_m_s, timeout_s, expected_distance_m})
    if (!std::isfinite(v) || v < 0) return "a speed, distance or timeout that is negative or not finite";
  if (!axes.desired.all_finite()) return "a desired wrench that is not finite";
  const KindDefinition& k = definition(kind);
  if (!k.executed) return std::string("a ") + contact::to_string(kind) + " (not executed yet)";
  if (k.motion == Motion::kRotation) {
    if (!rotation_axis.allFinite() || std::abs(rotation_axis.norm() - 1.0) > 1e-3)
      return "a rotation axis that is not a unit vector";
    if (!axis_point_m.allFinite()) return "an axis point that is not finite";
    if (!(speed_m_s > 0 && speed_m_s <= 1.0)) return "a turning speed outside (0, 1] rad/s";
  } else {
    if (!direction.allFinite() || std::abs(direction.norm() - 1.0) > 1e-3)
      return "a direction that is not a unit vector";
    if (!(speed_m_s > 0 && speed_m_s <= 0.1)) return "a speed outside (0, 0.1] m/s";
  }
  if (!(timeout_s > 0)) return "no timeout";
  for (const auto& e : ends)
    if (auto p = skill::problem(e); !p.empty()) return p;
  for (const auto& f : failures)
    if (auto p = skill::problem(f); !p.empty()) return p;
  for (const auto& e : ends)
    if (std::holds_alternative<AtTarget>(e) && !target_position_m)
      return "ends at its target but has no target_position_m";
  return {};
}

std::string describe(const SkillCommand& c) {
  static const char* kAxis[] = {"x", "y", "z"};
  std::string s = c.kind == contact::SubSkill::kNone ? std::string(c.starts_free ? "move" : "move as demonstrated")
                                                     : std::string(contact::to_string(c.kind));
  char buf[128];
  if (c.turns())
    std::snprintf(buf, sizeof buf, " about (%.2f, %.2f, %.2f) through (%.1f, %.1f, %.1f) mm at %.1f deg/s: T",
                  c.rotation_axis.x(), c.rotation_axis.y(), c.rotation_axis.z(), c.axis_point_m.x() * 1e3,
                  c.axis_point_m.y() * 1e3, c.axis_point_m.z() * 1e3, c.speed_m_s * 180.0 / M_PI);
  else
    std::snprintf(buf, sizeof buf, " along (%.2f, %.2f, %.2f) at %.1f mm/s: T", c.direction.x(), c.direction.y(),
                  c.direction.z(), c.speed_m_s * 1e3);
  s += buf;
  for (int part = 1; part >= 0; --part) {
    if (part == 0) s += " | R";
    const auto& force = part == 1 ? c.axes.force_controlled.translation : c.axes.force_controlled.rotation;
    const Eigen::Vector3d& desired = part == 1 ? c.axes.desired.force_n : c.axes.desired.torque_nm;
    for (int k = 0; k < 3; ++k) {
      if (force[static_cast<size_t>(k)])
        std::snprintf(buf, sizeof buf, " %s F%+.1f", kAxis[k], desired[k]);
      else
        std::snprintf(buf, sizeof buf, " %s pos", kAxis[k]);
      s += buf;
    }
  }
  if (c.target_position_m && !c.ends.empty()) {
    std::snprintf(buf, sizeof buf, "; to (%.1f, %.1f, %.1f) mm", c.target_position_m->x() * 1e3,
                  c.target_position_m->y() * 1e3, c.target_position_m->z() * 1e3);
    s += buf;
  }
  for (size_t i = 0; i < c.ends.size(); ++i) s += (i == 0 ? "; ends at " : ", or ") + describe(c.ends[i]);
  if (c.ends.empty()) s += "; ends by its timeout only";
  for (size_t i = 0; i < c.failures.size(); ++i) s += (i == 0 ? "; fails at " : ", or ") + describe(c.failures[i]);
  return s;
}

}  // namespace mitori::skill

namespace mitori::skill {

const char* to_string(State s) {
  switch (s) {
    case State::kAccepted: return "accepted";
    case State::kRunning: return "running";
    case State::kSucceeded: return "succeeded";
    case State::kFailed: return "failed";
    case State::kAborted: return "aborted";
  }
  return "unknown";
}

}  // namespace mitori::skill
