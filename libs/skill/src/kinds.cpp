#include "mitori/skill/kinds.hpp"

#include <stdexcept>
#include <string>

namespace mitori::skill {

namespace {

using contact::SubSkill;

// A command whose selection presses a face fails when that face is gone.
void fail_if_press_lost(const Thresholds& t, SkillCommand& c) {
  if (c.axes.wanted_n() > 0) c.failures.push_back(PressLost{t.press_lost_fraction});
}

// To the demonstrated end: its position when known, else as far as the demonstration went.
void end_as_demonstrated(SkillCommand& c, double demonstrated_m) {
  if (c.target_position_m)
    c.ends.push_back(AtTarget{});
  else if (demonstrated_m > 0)
    c.ends.push_back(Travelled{demonstrated_m});
}

void make_contact(const Thresholds& t, SkillCommand& c) {
  c.ends.push_back(CounterForce{t.end_force_n});
  if (c.expected_distance_m > 0) c.failures.push_back(EarlyContact{t.early_contact_n});
  fail_if_press_lost(t, c);
}

// Turned about the axis until the face it turns onto pushes back; its edge stays pressed.
void make_contact_in_rotation(const Thresholds& t, SkillCommand& c) {
  c.ends.push_back(CounterTorque{t.end_torque_nm});
  fail_if_press_lost(t, c);
}

void slide(const Thresholds& t, SkillCommand& c) {
  // At a known target the slide ends there; otherwise by 5.6's drag, by the pressed face giving
  // way, or where the demonstrated one ended: with a hole a few millimetres from where it is
  // believed, the peg then rests on a narrow strip of the face and tips in, which the drag
  // alone does not see.
  if (c.target_position_m) {
    c.ends.push_back(AtTarget{});
  } else {
    if (c.expected_distance_m > 0) c.ends.push_back(Travelled{c.expected_distance_m});
    c.ends.push_back(NormalDrag{t.end_drag_n});
    c.ends.push_back(PressGaveWay{t.press_gave_way_m});
  }
  c.failures.push_back(AgainstMotion{t.against_motion_n});
}

// Done when the peg has dropped past the rim. Neither the press nor its loss tells a failure:
// the press pushes back along the direction by design, and it is lost at the drop itself; the
// executor's timeout ends a search that finds no mouth.
void drop(const Thresholds& t, SkillCommand& c) { c.ends.push_back(PressGaveWay{t.press_gave_way_m}); }

void detach(const Thresholds& t, SkillCommand& c) {
  c.ends.push_back(ContactLeft{t.contact_left_n});
  fail_if_press_lost(t, c);
}

void as_demonstrated(const Thresholds& t, SkillCommand& c) {
  end_as_demonstrated(c, c.expected_distance_m);
  fail_if_press_lost(t, c);
}

void not_executed(const Thresholds&, SkillCommand&) {}

constexpr KindDefinition kKinds[] = {
    {SubSkill::kNone, Motion::kAsDemonstrated, true, true, false, as_demonstrated},
    {SubSkill::kMakeContactTranslation, Motion::kTranslation, true, false, false, make_contact},
    {SubSkill::kMakeContactRotation, Motion::kRotation, true, false, false, make_contact_in_rotation},
    {SubSkill::kSlideTranslation, Motion::kTranslation, true, true, false, slide},
    {SubSkill::kSlideRotation, Motion::kRotation, false, false, false, not_executed},
    {SubSkill::kSingularMaintainingToConstraining, Motion::kTranslation, true, true, true, drop},
    // The other singular transitions make their contact as a make-contact does: along the
    // direction until the counter-force of the state they reach (pushed into the mouth from
    // a singular detaching state, Figure 2.20, the peg is already over the hole).
    {SubSkill::kSingularDetachingToConstraining, Motion::kTranslation, true, false, false, make_contact},
    {SubSkill::kSingularMaintainingToDetaching, Motion::kTranslation, true, false, false, make_contact},
    {SubSkill::kDetach, Motion::kTranslation, true, false, false, detach},
};

}  // namespace

std::span<const KindDefinition> kinds() { return kKinds; }

const KindDefinition& definition(contact::SubSkill kind) {
  for (const auto& k : kKinds)
    if (k.kind == kind) return k;
  throw std::logic_error("sub-skill kind " + std::to_string(static_cast<int>(kind)) + " has no definition");
}

}  // namespace mitori::skill
