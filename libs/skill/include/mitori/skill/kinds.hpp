// The sub-skill kinds (thesis 2.9) and what each means to the robot: whether it is executed,
// and the end and failure conditions a command of the kind gets from what the demonstration
// showed. Adding a kind is one definition in src/kinds.cpp (and its value in idl/task.idl's
// SubSkillKind with its row in the IDL bridge).
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <span>

#include "mitori/contact/transitions.hpp"
#include "mitori/skill/command.hpp"

namespace mitori::skill {

// The planner's thresholds for the conditions; the defaults of the condition types are the
// executor's defaults.
struct Thresholds {
  double end_force_n = CounterForce{}.force_n;
  double end_drag_n = NormalDrag{}.force_n;
  double early_contact_n = EarlyContact{}.force_n;
  double against_motion_n = AgainstMotion{}.force_n;
  double contact_left_n = ContactLeft{}.force_n;
  double press_gave_way_m = PressGaveWay{}.distance_m;
  double press_lost_fraction = PressLost{}.fraction;
  double end_torque_nm = CounterTorque{}.torque_nm;
};

enum class Motion {
  kTranslation,     // along `direction`
  kRotation,        // about `rotation_axis` through `axis_point_m`
  kAsDemonstrated,  // no sub-skill of its own: move as the demonstration did
};

struct KindDefinition {
  contact::SubSkill kind;
  Motion motion;
  bool executed;  // false: recognised and planned, refused by the executor (slide in rotation)
  // Its ideal trajectory runs to where the demonstration's grasped object was when the state it
  // makes began (slides and moves); a make-contact runs on until it meets the contact instead.
  bool runs_to_target;
  // Class 2 out of a true singular maintaining state (Figure 2.19: the peg slid over the hole's
  // mouth, aligned with it only at one place): the direction is the motion the press makes
  // when the face gives way, so the command keeps the selection of the state it starts from
  // (its regular contacts: the top face pressed, the slide's axes by position), runs those to
  // the target, and there follows the rim's support across the press until it gives way.
  bool drops_at_target;
  // Fills `c.ends` and `c.failures` for a command whose motion, selection and demonstrated
  // target are set (for a rotation, `t.end_torque_nm` the counter-torque of its contact).
  void (*conditions)(const Thresholds& t, SkillCommand& c);
};

// Every kind, once.
std::span<const KindDefinition> kinds();
// Throws std::logic_error for a kind without a definition (a bug: every kind has one).
const KindDefinition& definition(contact::SubSkill kind);

}  // namespace mitori::skill
